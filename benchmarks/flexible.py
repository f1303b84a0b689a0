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
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np


def _per_eval(model, n: int, native: bool = True) -> float:
    import casadi as ca

    from rotorlab.sim.compiled import compile_function
    fn = model.functions["xdot"]
    mapped = (compile_function(fn.map(n)) if native else None) or fn.map(n)
    x = np.tile(model.default_state()[:, None], (1, n))
    args = [ca.DM.zeros(1, n), ca.DM(x), ca.DM(np.tile(model.inputs()[:, None], (1, n))),
            ca.DM(np.tile(model.parameters()[:, None], (1, n)))]
    mapped(*args)
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        mapped(*args)
        best = min(best, time.perf_counter() - t0)
    return best / n * 1e6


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
             ("xsf-flexible-quadrotor", "lagrange", (1e-4,)))
    for name, formulation, dts in cases:
        t0 = time.perf_counter()
        model = rotorlab.load(name, formulation=formulation)
        build = time.perf_counter() - t0
        if formulation != "tree":
            name = f"{name} [{formulation}]"
        us = _per_eval(model, n_eval, native=not args.vm)
        for dt in dts:
            model.simulate(min(duration, 0.01), dt=dt, compiled=compiled)    # compile and warm the RK4 chunk
            t0 = time.perf_counter()
            result = model.simulate(duration, dt=dt, compiled=compiled)
            wall = time.perf_counter() - t0
            rows.append((name, build, model.nq, model.nv, model.functions["xdot"].n_instructions(), us, dt,
                         duration / wall, result.success))
    print(f"{'model':35s} {'build [s]':>9s} {'nq':>4s} {'nv':>4s} {'instr.':>8s} {'us/xdot':>8s} {'dt [s]':>7s} "
          f"{'real-time factor':>17s}")
    for name, build, nq, nv, ins, us, dt, rtf, ok in rows:
        print(f"{name:35s} {build:9.2f} {nq:4d} {nv:4d} {ins:8d} {us:8.2f} {dt:7.0e} {rtf:16.2f}x"
              + ("" if ok else "  (run failed)"))
    print(f"flight: {duration} s hover at the default inputs, {'CasADi VM' if args.vm else 'compiled'} RK4; "
          f"target >= 20x real time (compiled)")


if __name__ == "__main__":
    main()
