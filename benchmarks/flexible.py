"""Cost of the flexible XSF quadrotor (issue 15, item 7): build, state derivative, real-time factor.

Run: ``.venv/bin/python benchmarks/flexible.py [--quick] [--vm]`` (``--vm``: the CasADi VM, no gcc). For ``xsf-flexible-quadrotor`` (2
modes per arm and per blade: 24 modal coordinates) and its rigid twin ``xsf-rigid-quadrotor``:
model build time, graph size, µs per state derivative (gcc-compiled, ``Function.map`` over N
states), and the real-time factor of a hover flight with the compiled fixed-step RK4 (simulated
time / wall time of a warm ``simulate``; 10 s, ``--quick`` 0.05 s). The step is 1e-4 s for the
flexible model: its fastest mode (second blade flap, 1102 Hz at the hover 1566 rad/s) needs
ω Δt < 2.8 for RK4; the rigid twin runs at the same step and at 1e-3 s. The issue's target is
>= 20x real time compiled; the script prints figures only. The Lagrange-multiplier formulation
(``formulation='lagrange'``, docs/formulations.md: every body free, 96 joint constraints) of the
flexible XSF has the row ``xsf-flexible-quadrotor [lagrange]``, at the same step.

Cheaper paths, each a row: ``[1 blade mode]`` keeps one flap mode per blade (the 327 Hz rotating
first flap; the 1102 Hz second mode, which sets the 1e-4 s step, is dropped) and runs RK4 at
2e-4 s (20 steps per revolution, the resolution the 1/rev blade loads need); ``[cvodes]`` is the
full flexible model with CVODES BDF (CasADi VM and its exact Jacobian, no gcc; rtol 1e-6), which
steps over the damped elastic modes but still follows the 1/rev and 2/rev rotor loads (its flight
is at most 0.2 s, run twice: the CasADi integrator is built for one output grid).
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_report import us_per_evaluation  # noqa: E402


def _per_eval(model, n: int, native: bool = True) -> float:
    """µs per ẋ of ``model`` at its default point, n stacked evaluations (gcc unless ``native`` is off)."""
    cols = [np.zeros((1, n)), np.tile(model.default_state()[:, None], (1, n)),
            np.tile(model.inputs()[:, None], (1, n)), np.tile(model.parameters()[:, None], (1, n))]
    return us_per_evaluation(model.functions["xdot"], cols, n, compile=native)


def _one_blade_mode(name: str):
    """The XSF description with one flap mode per blade (modes_z: 1 on every blade beam)."""
    import rotorlab
    from rotorlab.spec import spec_from_dict
    data = rotorlab.load_vehicle_spec(name).model_dump(exclude_none=True)
    for body in data["bodies"]:
        if body.get("beam") and body["name"].startswith("rotor"):
            body["beam"] = {**body["beam"], "modes_z": 1}
    return rotorlab.build_model(spec_from_dict(data))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short flight and few evaluations (smoke run)")
    parser.add_argument("--vm", action="store_true", help="the CasADi VM instead of gcc (a smoke run without compiling)")
    args = parser.parse_args()
    compiled = False if args.vm else None
    os.environ.setdefault("ROTORLAB_CACHE", tempfile.mkdtemp(prefix="rotorlab-bench-"))
    import rotorlab
    duration = 0.05 if args.quick else 10.0
    n_eval = 100 if args.quick else 2000
    rows = []
    cases = (("xsf-flexible-quadrotor", "tree", (1e-4,)), ("xsf-rigid-quadrotor", "tree", (1e-4, 1e-3)),
             ("xsf-flexible-quadrotor", "lagrange", (1e-4,)), ("xsf-flexible-quadrotor", "1 blade mode", (2e-4,)),
             ("xsf-flexible-quadrotor", "cvodes", (None,)))
    for name, variant, dts in cases:
        t0 = time.perf_counter()
        model = (_one_blade_mode(name) if variant == "1 blade mode" else
                 rotorlab.load(name, formulation=variant if variant in ("tree", "lagrange") else None))
        build = time.perf_counter() - t0
        if variant != "tree":
            name = f"{name} [{variant}]"
        us = _per_eval(model, n_eval, native=not args.vm)
        for dt in dts:
            if dt is None:      # CVODES BDF on the VM: the integrator is built per flight length, so warm at it
                flight = min(duration, 0.2)
                options = {"method": "cvodes", "rtol": 1e-6, "atol": 1e-9, "output_dt": 1e-3}
                model.simulate(flight, **options)
            else:
                flight = duration
                options = {"dt": dt, "compiled": compiled}
                model.simulate(min(duration, 0.01), **options)    # compile and warm the RK4 chunk
            t0 = time.perf_counter()
            result = model.simulate(flight, **options)
            wall = time.perf_counter() - t0
            rows.append((name, build, model.nq, model.nv, model.functions["xdot"].n_instructions(), us, dt,
                         flight / wall, result.success))
    print(f"{'model':48s} {'build [s]':>9s} {'nq':>4s} {'nv':>4s} {'instr.':>8s} {'us/xdot':>8s} {'dt [s]':>7s} "
          f"{'real-time factor':>17s}")
    for name, build, nq, nv, ins, us, dt, rtf, ok in rows:
        step = "BDF" if dt is None else f"{dt:7.0e}"
        print(f"{name:48s} {build:9.2f} {nq:4d} {nv:4d} {ins:8d} {us:8.2f} {step:>7s} {rtf:16.2f}x"
              + ("" if ok else "  (run failed)"))
    print(f"flight: {duration} s hover at the default inputs, {'CasADi VM' if args.vm else 'compiled'} RK4; "
          f"target >= 20x real time (compiled)")


if __name__ == "__main__":
    main()
