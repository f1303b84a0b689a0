"""Cost of one rotor-load evaluation for each inflow model (issue: rotor aerodynamics, item 6).

Run: ``.venv/bin/python benchmarks/aero.py [--quick]``. For each model the loads function (the
applied wrenches of a one-body rig carrying the rotor, i.e. exactly what enters f^H) is compiled
with gcc and evaluated on N stacked states by ``Function.map``; the figure is wall time / N.
Also: BEMT hover performance (50 annuli, 25 loss iterations) and the coaxial BEMT, per operating
point. The issue names no baseline, so the script prints figures only.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_report import us_per_evaluation  # noqa: E402


def _rig(inflow: str, mode: str = "disc"):
    import rotorlab
    from rotorlab.spec import spec_from_dict
    rotor = {"blades": 4, "radius": 0.75, "root_cutout": 0.1, "chord": 0.05, "twist": -0.1,
             "airfoil": {"lift_slope": 5.7, "cd0": 0.011, "cd2": 1.0}}
    load = {"type": "rotor_disc", "body": "carrier", "rotor": rotor, "rotor_speed": "omega", "collective": "theta",
            "inflow": inflow} if mode == "disc" else \
        {"type": "rotor_blade", "body": "carrier", "rotor": rotor, "rotor_speed": "omega", "collective": "theta",
         "inflow": inflow, "root_point": [-0.4, 0, 0]}
    return rotorlab.build_model(spec_from_dict({
        "name": f"bench-{mode}-{inflow}", "gravity": 0.0,
        "inputs": [{"name": "omega", "default": 120.0}, {"name": "theta", "default": 0.1}],
        "bodies": [{"name": "carrier", "mass": 5.0, "inertia": [0.1, 0.2, 0.2]}],
        "joints": [{"name": "base", "type": "free", "parent": "world", "child": "carrier"}],
        "loads": [load],
    }))


def _per_eval(fn, args, n):
    return us_per_evaluation(fn, args, n, compile=True), fn.n_instructions()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer evaluations (smoke run)")
    args = parser.parse_args()
    os.environ.setdefault("ROTORLAB_CACHE", tempfile.mkdtemp(prefix="rotorlab-bench-"))
    n = 200 if args.quick else 5000
    # the smoke run keeps the BEMT graphs small: 50 annuli x 25 iterations of the coaxial pair is 2.2 MB
    # of C, which gcc takes minutes to compile
    annuli, iterations = (8, 5) if args.quick else (50, 25)
    rows = []
    rng = np.random.default_rng(1)
    for mode, inflow in (("disc", "none"), ("disc", "uniform"), ("disc", "pitt_peters"), ("blade", "uniform")):
        try:
            model = _rig(inflow, mode)
        except Exception as err:          # an inflow model not available in this version
            rows.append((f"rotor_{mode}, inflow {inflow}", "unavailable", str(err).splitlines()[0][:60]))
            continue
        x = np.tile(model.default_state(), (n, 1))
        x[:, 7:10] = rng.uniform(-5, 5, (n, 3))          # body velocities: forward flight and climb
        fn = model.functions["wrenches"]
        us, ops = _per_eval(fn, [np.zeros((1, n)), x.T, np.tile(model.default_input(), (n, 1)).T, np.zeros((0, n))], n)
        rows.append((f"rotor_{mode}, inflow {inflow}" + (" (one blade)" if mode == "blade" else ""),
                     f"{us:.2f} µs", f"{ops} SX instructions"))
    from rotorlab.aero.bemt import bemt_function
    from rotorlab.aero.coaxial import coaxial_function
    from rotorlab.spec.rotor_io import load_rotor_file
    spec = load_rotor_file("harrington-rotor-2")
    f = bemt_function(spec.rotor, annuli, iterations)
    us, ops = _per_eval(f, [np.full((1, n), 0.12), np.zeros((1, n))], n)
    rows.append((f"BEMT hover, {annuli} annuli, {iterations} loss iterations", f"{us:.2f} µs", f"{ops} SX instructions"))
    g = coaxial_function(spec.rotor, spec.coaxial, annuli, iterations)
    us, ops = _per_eval(g, [np.full((1, n), 0.12), np.full((1, n), 0.14), np.zeros((1, n))], n)
    rows.append((f"coaxial BEMT (upper + lower), {annuli} annuli", f"{us:.2f} µs", f"{ops} SX instructions"))
    width = max(len(r[0]) for r in rows)
    print(f"{'rotor load evaluation (compiled, per call)':<{width}}  cost        graph")
    for name, cost, note in rows:
        print(f"{name:<{width}}  {cost:<11} {note}")


if __name__ == "__main__":
    main()
