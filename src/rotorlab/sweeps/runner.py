"""Parameter sweeps: one scenario run at every point of a full-factorial grid, reduced to metrics.

A sweep evaluates ``metric(scenario(model, point))`` at every point of the grid
``G = A_1 × A_2 × … × A_n``, each axis ``A_k`` a list of values of one parameter, (constant) input or
initial state of the model, and collects the numbers in an :class:`xarray.Dataset` with one dimension
per axis::

    import rotorlab
    ds = rotorlab.sweep("spherical-double-pendulum", {"g": [3.71, 9.80665], "shoulder.angle_x": [0.1, 0.2, 0.4]},
                        rotorlab.sweeps.Simulate(duration=5.0), ["max:elbow.angle_x", "rms:shoulder.angle_y"],
                        out="pendulum-sweep.nc")

The points run on any :class:`concurrent.futures.Executor` (default: a local process pool with one
worker per core), on a Dask cluster (a ``dask.distributed.Client`` or a scheduler address
``"tcp://host:port"``), or in the calling process (``executor="serial"``).

* **Workers rebuild the model.** CasADi functions are not reliably picklable, so every task carries the
  description as canonical JSON and its hash; each worker process builds the model once and keeps it
  in a per-process cache keyed by the hash (:func:`worker_model`).
* **Warm-up.** The first pending point runs in the calling process before any task is sent
  (``warm_up=True``): it compiles the model's native code once and leaves it in the on-disk cache
  (``$ROTORLAB_CACHE``), so local workers load the shared library instead of each running gcc, and
  forked workers inherit the compiled functions outright. ``benchmarks/sweep.py`` measures the choice.
* **Failures stay points.** An exception in the scenario or a metric, or an outcome with
  ``success=False`` (a diverging simulation, a failed trim), marks that point ``failed`` with the
  error text; its metrics are NaN and the other points carry on.
* **Resumable.** With ``out=path`` the Dataset is written to NetCDF every ``checkpoint_interval``
  seconds and at the end, through a temporary file and an atomic rename; an interrupted sweep
  (Ctrl-C, an exception, a killed machine) keeps its finished points. Run again with the same file,
  it recomputes only the points that are not ``ok`` — provided the file was made by the same sweep
  (description hash, grid, scenario and metric descriptions); otherwise it refuses to touch the file.

Dataset layout: coordinates = the grid axes (attrs ``kind``: parameter/input/state, ``units``); one
float variable per metric output (attrs ``units``, ``description``); ``status`` ('ok', 'failed',
'pending'), ``error`` (empty if ok) and ``wall_time_s`` per point; attrs ``model``, ``spec_hash``,
``rotorlab_version``, ``scenario``, ``metrics``, ``grid`` (JSON), ``created``, ``updated``,
``executor``, ``points_*`` counts and ``computed_last_run``.

Built-in scenarios (:data:`SCENARIOS`): ``simulate`` (:class:`Simulate`) and ``trim`` (:class:`Trim`).
Built-in metrics (:data:`METRICS`), named ``kind:channel[:fraction]`` — the fraction of the run, at its
end, that the reduction looks at: ``final``, ``max``, ``min``, ``max-abs``, ``mean``, ``rms``,
``amplitude`` (steady-state half peak-to-peak, default fraction 0.25), ``period`` (mean spacing of
upward mean crossings, default 0.5), and ``trim-residual`` (max |r_i| of a trim).
"""


from __future__ import annotations

import json
import math
import pickle
import time
from collections import deque
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Union

import numpy as np

from ..atomic_write import deferred_interrupt
from ..errors import SpecError
from .executors import _dispatch, _Runner
from .metrics import Metric, as_metrics
from .points import _RESERVED, STATUS_OK, _axis_attrs, _describe, _grid_axes
from .scenarios import as_scenario
from .store import _load_matching, _save, _Table
from .tasks import _MODELS, _error_text, _run_task, _Task

__all__ = ["sweep"]

_MAX_BATCH = 64           # points per batched task by default (a checkpoint saves whole tasks)


# ------------------------------------------------------------------------------------ progress
class _Progress:
    def __init__(self, enabled: bool, total: int):
        self.bar = None
        self.failed = 0
        if enabled and total:
            from rich.console import Console
            from rich.progress import (
                BarColumn,
                MofNCompleteColumn,
                Progress,
                TextColumn,
                TimeElapsedColumn,
                TimeRemainingColumn,
            )
            self.bar = Progress(TextColumn("sweep"), BarColumn(), MofNCompleteColumn(),
                                TextColumn("{task.fields[failed]} failed"), TimeElapsedColumn(),
                                TimeRemainingColumn(), console=Console(stderr=True))
            self.task = self.bar.add_task("sweep", total=total, failed=0)

    def start(self):
        if self.bar is not None:
            self.bar.start()

    def advance(self, n: int, failed: int) -> None:
        self.failed += failed
        if self.bar is not None:
            self.bar.update(self.task, advance=n, failed=self.failed)

    def stop(self):
        if self.bar is not None:
            self.bar.stop()


# ------------------------------------------------------------------------------------ sweep
def sweep(model_or_preset, grid: Mapping[str, Sequence[float]], scenario, metric, executor=None, *,
          out: Union[str, Path, None] = None, resume: bool = True, progress: bool = True,
          workers: int | None = None, chunk_size: int | None = None, warm_up: bool = True,
          checkpoint_interval: float = 5.0):
    """Evaluate ``metric(scenario(model, point))`` at every point of a full-factorial grid.

    Parameters
    ----------
    model_or_preset : Model, VehicleSpec, str or Path
        The model, its description, a preset name or a vehicle file.
    grid : mapping name -> sequence of float
        Axes of the grid: parameters, inputs (held constant over a run) or initial states of the
        model [SI]; values distinct. The Dataset has one dimension per axis, in this order.
    scenario : str or callable
        ``'simulate'`` / ``'trim'`` (defaults; see :class:`Simulate`, :class:`Trim`), or a callable
        ``scenario(model, point: SweepPoint) -> outcome``. For process pools it must be picklable (a
        module-level function or a dataclass instance); give it ``describe() -> str`` to control what
        a resumed file is matched against (default: its qualified name or repr).
    metric : str, callable, list or mapping
        ``'kind:channel[:fraction]'`` names (:data:`METRICS`), or callables ``outcome -> float`` or
        ``-> {name: float}``; a list of those, or a mapping output name -> one of those.
    executor : None, 'serial', str, dask.distributed.Client or concurrent.futures.Executor
        None: a process pool of ``workers`` (default ``os.cpu_count()``) processes, made and shut
        down here; ``'serial'``: the calling process; ``'tcp://host:port'``: a Dask scheduler
        (connected and closed here); a Client or an Executor: used as is, left open.
    out : str or Path, optional
        NetCDF file written every ``checkpoint_interval`` seconds [s] and at the end (also when
        interrupted). If it exists and ``resume`` is True it must come from the same sweep; its ``ok``
        points are kept and only the others computed. ``resume=False`` starts over and replaces it.
    progress : bool
        A progress bar on stderr (rich).
    chunk_size : int, optional
        Points per task (larger amortises the per-task cost of Dask for very short points). A
        scenario that can run its points as one batch (``Simulate`` with ``rk4``/``rk8``) runs each
        task's points through :func:`rotorlab.sim.batch.simulate_batch` (the same numbers as one
        ``simulate`` per point); default None: for such a scenario about two tasks per worker, at
        most 64 points each; else 1. ``chunk_size=1`` runs every point on its own.
    warm_up : bool
        Run the first pending point in this process before dispatching (compiles once; see module
        docstring).

    Returns
    -------
    xarray.Dataset
        Metric outputs, ``status``, ``error``, ``wall_time_s`` over the grid, with the attrs of the
        module docstring. Failed points have NaN metrics; they never raise.

    Raises
    ------
    SpecError
        Unknown grid names, metrics or scenario options (before any point runs).
    SweepFileMismatch
        ``out`` holds a different sweep.
    KeyboardInterrupt
        Passed on after saving the finished points.
    """
    from ..model import as_model
    from ..provenance import provenance, timestamp

    model = as_model(model_or_preset)
    spec_json = json.dumps(model.spec.model_dump(mode="json", by_alias=True, serialize_as_any=True), sort_keys=True)
    scenario = as_scenario(scenario)
    metrics = tuple(as_metrics(metric))
    extra = dict(scenario.axes(model)) if callable(getattr(scenario, "axes", None)) else {}
    axes, kinds = _grid_axes(model, grid, extra)
    from ..limits import check_memory
    n_points = math.prod(len(v) for v in axes.values())
    check_memory(8.0 * n_points * (len(metrics) + 4) * 2, f"a sweep grid of {n_points} points",
                 "use fewer points per axis")
    if hasattr(scenario, "check"):
        scenario.check(model, list(axes))
    if hasattr(scenario, "channels"):
        known = scenario.channels(model)
        for entry in metrics:
            channel = getattr(entry.fn, "channel", None)
            if isinstance(entry.fn, Metric) and channel is not None and channel not in known:
                raise SpecError(f"metric {entry.name}: no channel {channel!r}; channels: {', '.join(known)}")
    clash = sorted({e.name for e in metrics} & (set(axes) | set(_RESERVED)))
    if clash:
        raise SpecError(f"metric names {', '.join(clash)} clash with grid axes or {', '.join(_RESERVED)}")
    if chunk_size is not None and int(chunk_size) < 1:
        raise SpecError(f"chunk_size must be at least 1, got {chunk_size!r}")
    batchable = bool(getattr(scenario, "batchable", False)) and callable(getattr(scenario, "run_batch", None))
    serial = isinstance(executor, str) and executor == "serial"
    if serial and workers is not None:
        raise SpecError("workers applies to the default process pool, not to executor='serial'")

    header = {
        **provenance(model, created=False),
        "grid": json.dumps({k: v.tolist() for k, v in axes.items()}),
        "scenario": _describe(scenario),
        "metrics": json.dumps([_describe(e.fn) if e.name == _label(e.fn) else f"{e.name} = {_describe(e.fn)}"
                               for e in metrics]),
    }
    table = _Table(axes, kinds)
    created = timestamp()
    path = Path(out) if out is not None else None
    if path is not None and path.exists() and resume:
        old = _load_matching(path, header)
        table.load(old)
        created = str(old.attrs.get("created", created))
    for entry in metrics:
        if isinstance(entry.fn, Metric):
            table.attrs.setdefault(entry.name, {"units": entry.fn.unit(model), "description": entry.fn.description})
    axis_attrs = _axis_attrs(model, kinds, extra)
    pending = [int(k) for k in np.flatnonzero(table.status.reshape(-1) != STATUS_OK)]
    kinds_t = tuple(kinds.items())

    def point_of(flat: int):
        index = tuple(int(i) for i in np.unravel_index(flat, table.shape))
        return flat, index, tuple(float(axes[name][i]) for name, i in zip(axes, index))

    state = {"computed": 0, "saved": time.monotonic(),      # executor: replaced by the runner's description
             "executor": "serial (calling process)" if serial else "none (every point already ok)"}

    def dataset():
        attrs = {**header, "created": created, "updated": timestamp(), "executor": state["executor"],
                 "computed_last_run": state["computed"]}
        return table.to_dataset(attrs, axis_attrs)

    def take(records, bar):
        failed = 0
        for flat, status, error, values, wall in records:
            table.record(flat, status, error, values, wall)
            failed += status != STATUS_OK
        state["computed"] += len(records)
        bar.advance(len(records), failed)
        if path is not None and time.monotonic() - state["saved"] >= checkpoint_interval:
            _save(dataset(), path)
            state["saved"] = time.monotonic()

    _MODELS.setdefault(model.spec_hash, model)      # serial runs, warm-up and forked workers use this model
    runner = None
    complete = False
    queue = deque(pending)
    if not serial and queue:            # a bad executor or an unpicklable scenario: an error, no file written
        runner = _Runner(executor, workers)
        if runner.pickles:
            try:
                _check_picklable(scenario, metrics)
            except BaseException:
                runner.close(cancel=True)
                raise
        state["executor"] = runner.description
    bar = _Progress(progress, len(pending))
    if chunk_size is None:
        capacity = 1 if runner is None else runner.capacity
        # a power of two: few distinct batch sizes (each is compiled once) over sweeps and resumed runs
        chunk_size = min(_MAX_BATCH, 1 << max(0, math.ceil(len(pending) / (2 * capacity)) - 1).bit_length()) \
            if batchable else 1
    chunk_size = int(chunk_size)
    batch = chunk_size if batchable and chunk_size > 1 else 0

    def make_task(flats):
        return _Task(model.spec_hash, spec_json, scenario, metrics, kinds_t, tuple(point_of(k) for k in flats),
                     batch)

    try:
        if serial:
            bar.start()
            while queue:
                take(_run_task(make_task([queue.popleft() for _ in range(min(chunk_size, len(queue)))])), bar)
        elif queue:
            if warm_up:
                # the first point in this process: the native code is compiled once (and cached on disk)
                # before any worker starts; the bar starts after the default pool has forked its workers
                first = [queue.popleft() for _ in range(min(chunk_size if batch else 1, len(queue)))]
                take(_run_task(make_task(first)), bar)
            with deferred_interrupt() as check_interrupt:
                _dispatch(runner, queue, chunk_size, make_task, take, bar, check_interrupt)
        complete = True
    finally:
        bar.stop()
        if runner is not None:
            runner.close(cancel=not complete)
        with deferred_interrupt():      # Ctrl-C now waits until every finished point is on disk
            final = dataset()
            if path is not None and (state["computed"] or not path.exists() or not resume):
                _save(final, path)
    return final


def _label(fn) -> str:
    return getattr(fn, "name", "") or getattr(fn, "__name__", "") or type(fn).__name__


def _check_picklable(scenario, metrics) -> None:
    for what, obj in (("scenario", scenario), *(("metric " + e.name, e.fn) for e in metrics)):
        try:
            pickle.dumps(obj)
        except Exception as err:     # noqa: BLE001 - any pickling failure means the same advice
            raise SpecError(f"{what} {_describe(obj)} cannot be sent to worker processes ({_error_text(err)}); "
                            f"use a module-level function or a dataclass, a Dask client (cloudpickle), "
                            f"or executor='serial'") from None
