#!/usr/bin/env python
"""Animation benchmark: time to write the HTML animation of 10 s of ``intermeshing-quadrotor`` and
the page's size (issue 18: targets <= 10 s and <= 15 MB); the GIF and MP4 of the same run and the
animation of its lowest oscillatory mode at hover trim (no targets: figures).

Run by hand from the repository root::

    .venv/bin/python benchmarks/animation.py            # 10 s of flight
    .venv/bin/python benchmarks/animation.py --quick    # 1 s

The simulation (default state and inputs of the preset, its own dt) is not timed; the timed part
is ``rotorlab.plots.animation.animate_result`` at 25 frames per second (body poses through the
model's ``poses`` function, display geometry, JSON, atomic write), best of 3; the GIF and MP4
(matplotlib 3-D axes, Pillow / ffmpeg writers) once each; the mode animation as hover trim plus
linearization (one figure) and ``mode_motion`` plus the HTML page (another). MP4 needs
``pip install 'rotorlab[video]'`` (else its row says so). Prints one table and exits 0 whatever the
verdicts (a measurement, not a test).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import rotorlab
from rotorlab.errors import SpecError
from rotorlab.plots.animation import animate_result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="1 s of flight instead of 10 s")
    args = parser.parse_args()
    duration = 1.0 if args.quick else 10.0
    model = rotorlab.load("intermeshing-quadrotor")
    t0 = time.perf_counter()
    result = model.simulate(duration)
    sim = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "intermeshing.html"
        best = float("inf")
        for _ in range(3):
            t0 = time.perf_counter()
            animate_result(model, result, out)
            best = min(best, time.perf_counter() - t0)
        size = out.stat().st_size / 1e6
        frames = {}
        for suffix in (".gif", ".mp4"):
            path = Path(tmp) / f"intermeshing{suffix}"
            t0 = time.perf_counter()
            try:
                animate_result(model, result, path)
                frames[suffix] = (f"{time.perf_counter() - t0:.1f}", f"{path.stat().st_size / 1e6:.2f}")
            except SpecError as err:
                frames[suffix] = ("n/a", str(err)[:40])
        t0 = time.perf_counter()
        from rotorlab.analysis import TrimTarget, linearize, modes, trim
        from rotorlab.analysis.mode_shapes import mode_motion
        from rotorlab.plots.animation import animate_mode
        hover = trim(model, TrimTarget(), strict=True)
        lin = linearize(model, hover.x, hover.u)
        table = modes(lin)
        linear_time = time.perf_counter() - t0
        index = next(k for k, m in enumerate(table) if m.pair)
        t0 = time.perf_counter()
        animate_mode(model, mode_motion(model, lin, table, index), Path(tmp) / "mode.html")
        mode_time = time.perf_counter() - t0
        mode_size = (Path(tmp) / "mode.html").stat().st_size / 1e6
    rows = [("simulated time [s]", f"{duration:g}", "", "info"),
            ("samples in the result", f"{len(result)}", "", "info"),
            ("simulation wall time [s] (not timed)", f"{sim:.1f}", "", "info"),
            ("write HTML animation [s]", f"{best:.2f}", "<= 10", "PASS" if best <= 10 else "FAIL"),
            ("HTML size [MB]", f"{size:.2f}", "<= 15", "PASS" if size <= 15 else "FAIL"),
            ("write GIF animation [s]", frames[".gif"][0], "", "info"),
            ("GIF size [MB]", frames[".gif"][1], "", "info"),
            ("write MP4 animation [s]", frames[".mp4"][0], "", "info"),
            ("MP4 size [MB]", frames[".mp4"][1], "", "info"),
            ("hover trim + linearization [s]", f"{linear_time:.1f}", "", "info"),
            (f"mode {index} animation, HTML [s]", f"{mode_time:.2f}", "", "info"),
            ("mode animation size [MB]", f"{mode_size:.2f}", "", "info")]
    print(f"{'quantity':40s} | {'measured':>9s} | {'target':>7s} | result")
    for name, value, target, verdict in rows:
        print(f"{name:40s} | {value:>9s} | {target:>7s} | {verdict}")


if __name__ == "__main__":
    main()
