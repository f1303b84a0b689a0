#!/usr/bin/env python
"""Report benchmark: time to build and write the HTML report of a vehicle (``rotorlab report``), for
two presets, and the page's size (issue 18, item 9).

Run by hand from the repository root::

    .venv/bin/python benchmarks/report.py            # flapping-rotor-demo and intermeshing-quadrotor, 2 s runs
    .venv/bin/python benchmarks/report.py --quick    # flapping-rotor-demo and intermeshing-quadrotor-disc, 0.5 s

Timed per preset (best of ``--repeat``, default 1 as the report is long): the model build, then
``build_report`` (hover trim, linearization, modes, controllability, Bode of the main pairs, the
short simulation with gcc-compiled code unless ``--no-compile``) and ``write_html`` (figures as SVG,
the animation, the atomic write). The second and later repetitions reuse the in-process model graph.
Importing python-control and matplotlib (once per process, part of a ``rotorlab report`` run) is
timed on its own line, before the presets. Prints one table and exits 0 whatever the figures (a measurement, not a test; no targets are set
by the issue).
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_report import Table, run_and_exit  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="cheap presets and 0.5 s simulations")
    parser.add_argument("--repeat", type=int, default=1, help="repetitions per preset (best is reported)")
    parser.add_argument("--no-compile", action="store_true", help="simulate with the CasADi VM")
    args = parser.parse_args()
    import rotorlab
    from rotorlab.studies.vehicle_report import build_report
    presets = ("flapping-rotor-demo", "intermeshing-quadrotor-disc") if args.quick else \
        ("flapping-rotor-demo", "intermeshing-quadrotor")
    duration = 0.5 if args.quick else 2.0
    table = Table()
    t0 = time.perf_counter()
    import control  # noqa: F401  (the margins' library: imported once per process, timed on its own)
    import matplotlib.figure  # noqa: F401
    table.add("import python-control and matplotlib [s] (once per run)", f"{time.perf_counter() - t0:.2f}")
    with tempfile.TemporaryDirectory() as tmp:
        for name in presets:
            table.section(f"{name}, {duration:g} s simulation")
            t0 = time.perf_counter()
            model = rotorlab.load(name)
            table.add("model build [s]", f"{time.perf_counter() - t0:.2f}")
            best_build = best_page = float("inf")
            for _ in range(max(1, args.repeat)):
                t0 = time.perf_counter()
                rep = build_report(model, duration=duration, compiled=False if args.no_compile else None)
                t1 = time.perf_counter()
                path = rep.write_html(Path(tmp) / f"{name}.html")
                t2 = time.perf_counter()
                best_build, best_page = min(best_build, t1 - t0), min(best_page, t2 - t1)
            for step, seconds in rep.timings.items():
                table.add(f"  {step} [s]", f"{seconds:.2f}")
            table.add("build_report [s]", f"{best_build:.2f}")
            table.add("write_html (figures, animation) [s]", f"{best_page:.2f}")
            table.add("report total [s]", f"{best_build + best_page:.2f}")
            table.add("page size [MB]", f"{path.stat().st_size / 1e6:.2f}")
    table.print()
    return 0


if __name__ == "__main__":
    run_and_exit(main)
