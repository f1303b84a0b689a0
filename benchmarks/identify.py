#!/usr/bin/env python
"""Benchmark: output-error identification of 3 parameters of intermeshing-quadrotor-disc from 60 s of 100 Hz data.

Run by hand from the repository root::

    .venv/bin/python benchmarks/identify.py            # 60 s record (the issue's case)
    .venv/bin/python benchmarks/identify.py --quick    # 6 s record, the CasADi VM (smoke run)

Target (issue 16): identification <= 30 s on 2 cores. The record is synthetic: the disc preset
with the flap spring K_beta, the servo gain servo_scale and the pitch inertia Iyy perturbed
(12 N m/rad, 1.1, 0.65 kg m^2 against 10, 1, 0.5846), the paper's rate feedback on (K_pr = K_pp =
K_py = 0.02 rad s/rad, without it the hover diverges within seconds), a doublet on each pilot channel
every 10 s, RK4 at 2 ms, sampled at 100 Hz with the default sensor noise (seed 1). Identification:
start from the preset's values, 9 channels (body rates, Euler angles, body velocities), multiple
shooting with 2 s segments (their 9 initial states each estimated too: 30 segments, 273 unknowns),
RK4 at 10 ms (one step per sample).

It prints ``quantity | measured | target | result``. "identify, first call" includes building the
sensitivity graph and gcc (unless the library is in the disk cache, ``$ROTORLAB_CACHE``); "identify,
warm" is a second identical call in the same process (the compiled function reused), the figure the
target refers to. Exits 0 whatever the verdict (a measurement, not a test).
"""

from __future__ import annotations

import argparse
import importlib.util
import os
import time
from pathlib import Path

_EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "identify_intermeshing.py"
_spec = importlib.util.spec_from_file_location("identify_intermeshing", _EXAMPLE)
example = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(example)          # the record and the fit: one home, the shipped example ("disc" case)

TRUE = example.CASES["disc"][1]
TARGET_S = 30.0


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[1])
    parser.add_argument("--quick", action="store_true", help="6 s record on the CasADi VM")
    args = parser.parse_args()
    duration = 6.0 if args.quick else 60.0
    compiled = False if args.quick else None
    t0 = time.perf_counter()
    model, _true, log = example.record("disc", duration)
    t_log = time.perf_counter() - t0
    rows = [("synthetic record", f"{duration:g} s, {len(log)} samples, {len(log.columns)} columns", "", ""),
            ("record generation", f"{t_log:.1f} s", "", "")]
    results = []
    for label in ("first call", "warm"):
        t0, c0 = time.perf_counter(), time.process_time()
        res = example.fit(model, TRUE, log, "disc", compiled=compiled)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        results.append(res)
        verdict = "" if label == "first call" else ("PASS" if wall <= TARGET_S else "FAIL")
        rows.append((f"identify, {label}", f"{wall:.1f} s wall, {cpu:.1f} s CPU of this process "
                     f"({res.iterations} iterations, {res.message})", f"<= {TARGET_S:g} s" if label == "warm" else "",
                     verdict))
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    res = results[-1]
    for name, true in TRUE.items():
        est, se = res.estimates[name], res.std_errors[name]
        rows.append((f"{name}", f"{est:.5g} ± {se:.2g} (true {true:g}, {(est - true) / se:+.2f} σ)", "", ""))
    n_theta = len(TRUE) + len(res.initial_states) * len(res.metadata["initial_states_estimated"])
    rows.append(("unknowns", f"{n_theta} ({len(res.initial_states)} segments)", "", ""))
    rows.append(("cores, load average", f"{os.cpu_count()}, {load:.1f} (a load above the cores slows the wall "
                                          f"time, not the CPU time; gcc runs in a child process, not counted)", "", ""))
    width = [max(len(r[k]) for r in rows) for k in range(4)]
    print(" | ".join(h.ljust(w) for h, w in zip(("quantity", "measured", "target", "result"), width)))
    for r in rows:
        print(" | ".join(c.ljust(w) for c, w in zip(r, width)))


if __name__ == "__main__":
    main()
