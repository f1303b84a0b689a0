"""What every benchmark script shares: best-of-n timing and the ``quantity | measured | target |
result`` table (imported as a sibling module: the scripts run as ``python benchmarks/<name>.py``)."""

from __future__ import annotations

import sys
import time
import traceback


def run_and_exit(main, cleanup=None):
    """Run ``main()`` and exit with its code: a benchmark is a measurement, so only a crash exits
    non-zero (after printing its traceback); ``cleanup()`` runs either way."""
    try:
        code = main()
    except Exception:
        traceback.print_exc()
        code = 1
    finally:
        if cleanup is not None:
            cleanup()
    sys.exit(code)


def timed(fn, repeat: int = 1):
    """(result, best wall time [s] of ``repeat`` calls): the machine is shared, the best is the cost."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


def us_per_evaluation(fn, args, n: int, repeats: int = 5, *, compile: bool = False) -> float:
    """Best µs per evaluation of ``fn`` mapped over ``n`` columns: ``fn`` a CasADi Function of one
    evaluation and ``args`` its inputs stacked column-wise (n columns each, or one column for a
    shared value); with ``compile`` the map is compiled with gcc first (the VM when that fails).
    One warm call, then the best of ``repeats``."""
    import casadi as ca

    mapped = fn.map(n)
    if compile:
        from rotorlab.sim.compiled import compile_function
        mapped = compile_function(mapped) or mapped
    dm = [ca.DM(a) for a in args]
    mapped(*dm)
    best = float("inf")
    for _ in range(repeats):
        t0 = time.perf_counter()
        mapped(*dm)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e6


class Table:
    """Rows of (quantity, measured, target, PASS/FAIL/info) and section headings, printed as one table."""

    def __init__(self):
        self.rows: list[tuple] = []

    def add(self, quantity, measured, target="", ok=None):
        verdict = "info" if ok is None else ("PASS" if ok else "FAIL")
        self.rows.append((quantity, measured, target or "-", verdict))

    def section(self, title):
        self.rows.append((title, None, None, None))

    def print(self):
        head = ("quantity", "measured", "target", "result")
        data = [r for r in self.rows if r[1] is not None]
        w = [max(len(head[i]), *(len(r[i]) for r in data)) for i in range(4)]
        line = "+-" + "-+-".join("-" * x for x in w) + "-+"
        print(line)
        print("| " + " | ".join(h.ljust(x) for h, x in zip(head, w, strict=True)) + " |")
        print(line.replace("-", "="))
        for r in self.rows:
            if r[1] is None:
                print("| " + f"[{r[0]}]".ljust(sum(w) + 3 * 3) + " |")
            else:
                print("| " + " | ".join(c.ljust(x) for c, x in zip(r, w, strict=True)) + " |")
        print(line)
