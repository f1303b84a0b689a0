"""Where a sweep's points run: process pools, any concurrent.futures executor, Dask; Ctrl-C handling."""

from __future__ import annotations

import concurrent.futures as cf
import os
from collections import deque
from collections.abc import Callable

from ..errors import SpecError
from .points import STATUS_FAILED
from .tasks import _error_text, _run_task, _Task

__all__ = []


# ------------------------------------------------------------------------------------ executors
def _ignore_sigint() -> None:
    """Worker initializer: Ctrl-C interrupts the sweep in the calling process, which stops the workers."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _default_pool(n: int) -> cf.ProcessPoolExecutor:
    return cf.ProcessPoolExecutor(max_workers=n, initializer=_ignore_sigint)


def _is_dask_client(obj) -> bool:
    return type(obj).__module__.split(".")[0] == "distributed" and hasattr(obj, "get_executor") \
        and hasattr(obj, "scheduler_info")


class _Runner:
    """An executor in use: submit tasks, how many to keep in flight, what to close at the end."""

    def __init__(self, executor, workers: int | None):
        self.owned_pool = False
        self.client = None
        self.owned_client = False
        self.pickles = False           # tasks go through plain pickle (process pools)
        if executor is None:
            if workers is not None and int(workers) < 1:
                raise SpecError(f"workers must be at least 1, got {workers!r}")
            n = int(workers or os.cpu_count() or 1)
            self.executor = _default_pool(n)
            self.owned_pool, self.pickles, self.capacity = True, True, n
            self.description = f"process pool ({n} workers)"
            return
        if workers is not None:
            raise SpecError("workers applies to the default process pool only; size your own executor")
        if isinstance(executor, str):
            from dask.distributed import Client
            executor = Client(executor)
            self.owned_client = True
        if _is_dask_client(executor):
            self.client = executor
            self.executor = executor.get_executor(pure=False)
            nthreads = executor.nthreads() if hasattr(executor, "nthreads") else {}
            self.capacity = max(1, sum(nthreads.values()) if nthreads else 1)
            self.description = f"dask ({executor.scheduler.address}, {len(nthreads)} workers, {self.capacity} threads)"
            return
        if not isinstance(executor, cf.Executor):
            raise SpecError(f"executor must be None, 'serial', a Dask scheduler address, a dask.distributed.Client "
                            f"or a concurrent.futures.Executor, got {executor!r}")
        self.executor = executor
        self.pickles = isinstance(executor, cf.ProcessPoolExecutor)
        self.capacity = int(getattr(executor, "_max_workers", None) or os.cpu_count() or 1)
        self.description = f"{type(executor).__name__} ({self.capacity} workers)"

    def submit(self, task: _Task) -> cf.Future:
        return self.executor.submit(_run_task, task)

    def close(self, cancel: bool) -> None:
        if self.owned_pool:
            # the worker processes, taken before shutdown(), which forgets them (Python <= 3.13)
            processes = list((getattr(self.executor, "_processes", None) or {}).values())
            terminate = getattr(self.executor, "terminate_workers", None)          # Python >= 3.14
            if cancel and terminate is not None:
                terminate()
            self.executor.shutdown(wait=not cancel, cancel_futures=cancel)
            if cancel and terminate is None:   # interrupted: stop the points still running, don't wait
                for process in processes:
                    if process.is_alive():
                        process.terminate()
        if self.client is not None:
            self.executor.shutdown(wait=False)
            if self.owned_client:
                self.client.close()


def _dispatch(runner: _Runner, queue: deque, chunk_size: int, make_task, take, bar,
              check_interrupt: Callable[[], None] = lambda: None) -> None:
    """Keep about two tasks per worker in flight; record each finished chunk as it arrives;
    ``check_interrupt`` runs between waits (at least every 0.2 s)."""
    inflight: dict[cf.Future, list[int]] = {}

    def submit_more():
        while queue and len(inflight) < 2 * runner.capacity:
            points = [queue.popleft() for _ in range(min(chunk_size, len(queue)))]
            inflight[runner.submit(make_task(points))] = points

    submit_more()          # the first submit forks the default pool's workers, before the bar's thread starts
    bar.start()
    try:
        while inflight:
            check_interrupt()
            done, _ = cf.wait(list(inflight), timeout=0.2, return_when=cf.FIRST_COMPLETED)
            for fut in done:
                points = inflight.pop(fut)
                try:
                    records = fut.result()
                except Exception as err:   # noqa: BLE001 - a task that died (worker crash, transport) fails its points
                    text = f"task failed on the worker: {_error_text(err)}"
                    records = [(k, STATUS_FAILED, text, {}, float("nan")) for k in points]
                    if isinstance(err, cf.BrokenExecutor) and runner.owned_pool:
                        for other, pts in list(inflight.items()):
                            inflight.pop(other)
                            take([(k, STATUS_FAILED, text, {}, float("nan")) for k in pts], bar)
                        runner.executor.shutdown(wait=False, cancel_futures=True)
                        runner.executor = _default_pool(runner.capacity)
                take(records, bar)
            check_interrupt()
            submit_more()
    finally:
        for fut in inflight:
            fut.cancel()
