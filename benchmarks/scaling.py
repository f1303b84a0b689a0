#!/usr/bin/env python
"""Cost growth with model size (issue 17): a chain of N bodies and a rotor with N flap-hinged blades.

Run by hand from the repository root::

    .venv/bin/python benchmarks/scaling.py                    # N = 2, 4, 8, 16, 32 (build + VM timing)
    .venv/bin/python benchmarks/scaling.py --n 2 4 8 --compile --figure docs/figures/scaling.png
    .venv/bin/python benchmarks/scaling.py --quick            # smoke run, N = 2, 4

Per model, N and evaluation of m^S (``--mass-matrix``: ``vtm``, the products H_Sᵀ m^H H_S of the
velocity transformation method, and ``recursive``, composite-rigid-body inertias along the tree;
both by default) it prints: build time of the graph (``Model(spec)``, no cache), graph size (CasADi
instructions of ``xdot``, of m^S alone and of ``reduced`` = (m^S, f^S)), µs per ẋ evaluation in the
CasADi VM (best of a few, N stacked evaluations of ``xdot.map``), and with ``--compile`` the first
compile of ``xdot`` with gcc (code generation + gcc at rotorlab's size-dependent -O level) and µs
per compiled evaluation. It fits the growth exponent p of instructions ~ N^p by least squares over
the three largest N. With ``--compile`` it also compiles a ``--compile-chain``-body chain (default
30; target ≤ 30 s with optimisation, ``ROTORLAB_OPTIMIZE=speed``) and the single-rotor-helicopter
preset (the real-world check: instructions and compile time per evaluation of m^S). It is a
measurement: it exits 0 whatever the figures.

Models: ``chain``: N uniform rods (1 kg, 1 m) hanging from the world, each on a revolute joint about
x at the previous rod's tip (N DOF, a planar N-link pendulum). ``rotor``: a free fuselage, a hub at a
prescribed speed and N blades on spring-damped flap hinges with blade-lift loads (the
flapping-rotor-demo with N blades: 6 + N DOF).
"""

from __future__ import annotations

import argparse
import math
import os
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_report import Table, run_and_exit  # noqa: E402
from rotorlab.model import Model  # noqa: E402
from rotorlab.spec.io import spec_from_dict  # noqa: E402
from rotorlab.spec.vehicle import VehicleSpec  # noqa: E402


def chain_spec(n: int):
    rod = {"ixx": 1.0 / 12, "iyy": 1.0 / 12, "izz": 1e-4}
    bodies = [{"name": f"link{i}", "mass": 1.0, "inertia": rod, "points": {"top": [0, 0, -0.5], "tip": [0, 0, 0.5]}}
              for i in range(n)]
    joints = []
    for i in range(n):
        joints.append({"name": f"j{i}", "type": "revolute", "parent": "world" if i == 0 else f"link{i - 1}",
                       "child": f"link{i}", "parent_point": [0, 0, 0] if i == 0 else "tip", "child_point": "top",
                       "axis": "x", "initial": 0.1})
    return spec_from_dict({"name": f"chain-{n}", "gravity": 9.80665, "bodies": bodies, "joints": joints})


def rotor_spec(n: int):
    params = [{"name": "rho", "value": 1.225, "unit": "kg/m^3"}, {"name": "k_flap", "value": 20.0, "unit": "N m/rad"},
              {"name": "c_flap", "value": 0.05, "unit": "N m s/rad"}]
    bodies = [{"name": "fuselage", "mass": 4.0, "inertia": {"ixx": 0.08, "iyy": 0.2, "izz": 0.2},
               "points": {"hub": [0, 0, -0.25]}},
              {"name": "hub", "mass": 0.3, "inertia": {"ixx": 0.001, "iyy": 0.001, "izz": 0.0015}}]
    joints = [{"name": "base", "type": "free", "parent": "world", "child": "fuselage"},
              {"name": "shaft", "type": "prescribed", "parent": "fuselage", "child": "hub", "parent_point": "hub",
               "motions": [{"kind": "rotation", "axis": "z", "coordinate": "azimuth",
                            "signal": {"type": "input_rate", "rate": "rotor_speed", "accel": "rotor_accel"}}]}]
    loads = []
    for i in range(n):
        az = 360.0 * i / n
        bodies.append({"name": f"blade{i}", "mass": 0.6 / n,
                       "inertia": {"ixx": 3.125e-05, "iyy": 0.006125, "izz": 0.006125},
                       "points": {"hinge": [-0.35, 0, 0], "three_quarter_span": [0.1625, 0, 0]}})
        joints.append({"name": f"flap{i}", "type": "revolute", "parent": "hub", "child": f"blade{i}",
                       "parent_point": [0.05 * math.cos(math.radians(az)), 0.05 * math.sin(math.radians(az)), 0],
                       "parent_rotation": [{"axis": "z", "angle_deg": az}], "child_point": "hinge", "axis": "y",
                       "spring": {"stiffness": "k_flap", "damping": "c_flap"}})
        loads.append({"type": "blade_lift", "name": f"lift{i}", "body": f"blade{i}", "point": "three_quarter_span",
                      "span_axis": "x", "lift_axis": "-z", "area": 0.035 * 4 / n, "lift_slope": 5.7,
                      "pitch": "theta_0", "density": "rho"})
    return spec_from_dict({
        "name": f"rotor-{n}", "gravity": 9.80665, "parameters": params,
        "inputs": [{"name": "rotor_speed", "default": 120.0, "unit": "rad/s"},
                   {"name": "rotor_accel", "default": 0.0, "unit": "rad/s^2"},
                   {"name": "theta_0", "default": 0.0215, "unit": "rad"}],
        "bodies": bodies, "joints": joints, "loads": loads})


def with_mass_matrix(spec: VehicleSpec, mass_matrix: str) -> VehicleSpec:
    """The same description with ``mass_matrix`` set (docs/method.md)."""
    data = spec.model_dump(mode="json", by_alias=True, serialize_as_any=True)
    return VehicleSpec.model_validate({**data, "mass_matrix": mass_matrix})


def _us_per_eval(fn, model, n_eval: int, repeats: int) -> float:
    x = np.tile(model.default_state()[:, None], (1, n_eval))
    args = [ca.DM(np.zeros((1, n_eval))), ca.DM(x), ca.DM(np.tile(model.default_input()[:, None], (1, n_eval))),
            ca.DM(model.default_parameters())]
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn(*args)
        best = min(best, time.perf_counter() - t0)
    return best / n_eval * 1e6


def _mass_matrix_ops(model) -> int:
    """CasADi instructions of m^S alone (the first output of ``reduced``)."""
    reduced = model.functions["reduced"]
    args = reduced.sx_in()
    return ca.Function("m_S", args, [reduced(*args)[0]]).n_instructions()


def _compile(fn, label: str) -> dict:
    """First gcc compile of ``fn`` (code generation + gcc) and the optimisation flags used."""
    from rotorlab.sim.compiled import compile_function, optimisation_flags, source_size
    t0 = time.perf_counter()
    native = compile_function(fn, label)
    seconds = time.perf_counter() - t0
    size = source_size(fn)                   # the generation compile_function just did (memoised)
    return {"compile_s": seconds, "native": native, "c_bytes": size, "flags": " ".join(optimisation_flags(size))}


def measure_model(kind: str, n: int, spec: VehicleSpec, mass_matrix: str, compile_: bool) -> dict:
    spec = with_mass_matrix(spec, mass_matrix)
    t0 = time.perf_counter()
    model = Model(spec)
    build_s = time.perf_counter() - t0
    xdot = model.functions["xdot"]
    row = {"kind": kind, "N": n, "mm": model.mass_matrix, "dof": model.nv, "build_s": build_s,
           "xdot_ops": xdot.n_instructions(), "mS_ops": _mass_matrix_ops(model),
           "reduced_ops": model.functions["reduced"].n_instructions()}
    n_eval = 200
    row["vm_us"] = _us_per_eval(xdot.map(n_eval), model, n_eval, 3)
    if compile_:
        c = _compile(xdot.map(n_eval), f"scaling_{kind}{n}_{mass_matrix}")
        native = c.pop("native")
        row.update(c)
        row["native_us"] = _us_per_eval(native, model, n_eval, 5) if native is not None else math.nan
    return row


def measure(kind: str, n: int, compile_: bool, mass_matrix: str = "vtm") -> dict:
    spec = (chain_spec if kind == "chain" else rotor_spec)(n)
    return measure_model(kind, n, spec, mass_matrix, compile_)


def growth_exponent(rows: list[dict], key: str) -> tuple[float, list[int]]:
    """Least-squares slope of log(key) against log N over the three largest N (two if fewer)."""
    pts = sorted(rows, key=lambda r: r["N"])[-3:]
    ns = np.log([r["N"] for r in pts])
    ys = np.log([r[key] for r in pts])
    return float(np.polyfit(ns, ys, 1)[0]), [r["N"] for r in pts]


def _figure(rows, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    keys = [("build_s", "build time [s]"), ("xdot_ops", "ẋ instructions"), ("mS_ops", "m^S instructions"),
            ("vm_us", "µs per ẋ (CasADi VM)")]
    if any("compile_s" in r for r in rows):
        keys += [("compile_s", "first compile [s]"), ("native_us", "µs per ẋ (gcc)")]
    fig, axes = plt.subplots(1, len(keys), figsize=(3.2 * len(keys), 3.3))
    for ax, (key, label) in zip(np.atleast_1d(axes), keys):
        for kind, marker in (("chain", "o"), ("rotor", "s")):
            for mm, style in (("vtm", "-"), ("recursive", "--")):
                pts = [(r["N"], r[key]) for r in rows if r["kind"] == kind and r["mm"] == mm and key in r]
                if pts:
                    ax.loglog(*zip(*pts), marker=marker, linestyle=style, label=f"{kind}, {mm}")
        ns = sorted({r["N"] for r in rows})
        ax.set_xticks(ns, [str(v) for v in ns])
        ax.minorticks_off()
        ax.set_xlabel("N")
        ax.set_title(label, fontsize=9)
        ax.grid(True, which="both", alpha=0.3)
    np.atleast_1d(axes)[0].legend(fontsize=7)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)


def _describe(r: dict) -> str:
    extra = ""
    if "compile_s" in r:
        extra = (f", compile {r['compile_s']:.1f} s ({r['c_bytes'] / 1e3:.0f} kB C, {r['flags']}), "
                 f"{r['native_us']:.2f} µs/ẋ gcc")
    return (f"build {r['build_s'] * 1e3:.0f} ms, ẋ {r['xdot_ops']} ops, m^S {r['mS_ops']} ops, "
            f"(m^S, f^S) {r['reduced_ops']} ops, {r['vm_us']:.1f} µs/ẋ VM{extra}")


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, nargs="+", default=[2, 4, 8, 16, 32], help="sizes N")
    ap.add_argument("--quick", action="store_true", help="smoke run: N = 2, 4 only")
    ap.add_argument("--models", nargs="+", default=["chain", "rotor"], choices=["chain", "rotor"])
    ap.add_argument("--mass-matrix", nargs="+", default=["vtm", "recursive"], choices=["vtm", "recursive"],
                    help="evaluations of m^S and f^S to compare")
    ap.add_argument("--compile", action="store_true", help="also gcc-compile ẋ (slow for large N), a "
                    "--compile-chain-body chain and the single-rotor-helicopter preset")
    ap.add_argument("--compile-chain", type=int, default=30, help="bodies of the chain compiled with --compile")
    ap.add_argument("--figure", type=Path, default=None, help="write a log-log figure (.png/.svg)")
    args = ap.parse_args(argv)
    if args.quick:
        args.n = [2, 4]
    if args.compile and "ROTORLAB_CACHE" not in os.environ:
        os.environ["ROTORLAB_CACHE"] = tempfile.mkdtemp(prefix="rotorlab-scaling-")   # a real first compile
    rows = []
    for kind in args.models:
        for n in args.n:
            for mm in args.mass_matrix:
                print(f"{kind} N = {n}, {mm} ...", flush=True)
                rows.append(measure(kind, n, args.compile, mm))
    table = Table()
    for kind in args.models:
        table.section(f"{kind} of N")
        for mm in args.mass_matrix:
            mine = [r for r in rows if r["kind"] == kind and r["mm"] == mm]
            for r in mine:
                table.add(f"N = {r['N']} ({r['dof']} DOF), {mm}", _describe(r))
            if len(mine) >= 2:
                p, ns = growth_exponent(mine, "xdot_ops")
                q, _ = growth_exponent(mine, "mS_ops")
                table.add(f"growth exponent, N = {', '.join(map(str, ns))}, {mm}",
                          f"ẋ ops ~ N^{p:.2f}, m^S ops ~ N^{q:.2f}", "<= 2 (m^S)", q <= 2.0 + 0.05)
    if args.compile:
        from rotorlab.vehicles import load_preset
        table.section(f"first compile with optimisation (ROTORLAB_OPTIMIZE={os.environ.get('ROTORLAB_OPTIMIZE', 'speed')})")
        n = args.compile_chain
        for mm in args.mass_matrix:
            print(f"chain N = {n}, {mm}, compile ...", flush=True)
            r = measure_model("chain", n, chain_spec(n), mm, True)
            table.add(f"chain of {n}, {mm}", _describe(r), "compile <= 30 s", r["compile_s"] <= 30.0)
        for mm in args.mass_matrix:
            print(f"single-rotor-helicopter, {mm}, compile ...", flush=True)
            r = measure_model("preset", 0, load_preset("single-rotor-helicopter"), mm, True)
            table.add(f"single-rotor-helicopter, {mm}", _describe(r))
    print()
    table.print()
    if args.figure is not None:
        _figure(rows, args.figure)
        print(f"figure: {args.figure}")
    return 0


if __name__ == "__main__":
    run_and_exit(main)
