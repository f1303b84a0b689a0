"""What every benchmark script shares: best-of-n timing and the ``quantity | measured | target |
result`` table (imported as a sibling module: the scripts run as ``python benchmarks/<name>.py``)."""

from __future__ import annotations

import time


def timed(fn, repeat: int = 1):
    """(result, best wall time [s] of ``repeat`` calls): the machine is shared, the best is the cost."""
    best, out = float("inf"), None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return out, best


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
