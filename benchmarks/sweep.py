"""Wall time of a 240-point sweep on 2 cores: serial vs local process pool vs local Dask cluster.

Run: ``.venv/bin/python benchmarks/sweep.py [--quick]``.

The issue's benchmark is the Fig. 12 study — 30 frequencies × 8 joint positions of the coaxial
helicopter preset, target <= 30 s wall time on 2 cores, the three executors giving identical results.
That preset does not exist yet; **the Fig. 12 study itself comes with the coaxial preset.** Until then
this script runs a stand-in study of the same size and shape on a model built here: a uniform rod
(1 kg, 1 m) hanging from a hinge at ``joint_z`` along its axis (the joint position, 8 values), the
hinge on a cart shaken along x by a ``sine`` prescribed translation of amplitude 1 cm at
``frequency_hz = f`` (30 values, 0.2-1.2 Hz), hinge damping 0.1 N m s/rad. Each point is a 30 s RK4
simulation at 1 ms; the metric is the steady-state amplitude of the swing angle (half peak-to-peak
over the last quarter of the run, ``amplitude:pivot.angle``).

Printed: the warm wall time of each executor (model compiled and cached; the Dask cluster's start-up
listed apart), whether the three Datasets are identical, the cost of the first run of a new model
(fresh compile cache) with and without the warm-up point in the calling process, the per-point
cost of the CasADi VM (``compiled=False``) against native code, and the resonance found against the
closed-form natural frequency of each joint position (a physics check of the numbers).
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

import numpy as np

from bench_report import timed

TARGET_S = 30.0
I_CM = 1.0 / 12.0
G = 9.80665
SPEC = {
    "name": "shaken-pendulum-bench",
    "parameters": [
        {"name": "f", "value": 0.5, "unit": "Hz", "description": "Shaking frequency of the cart"},
        {"name": "joint_z", "value": -0.25, "unit": "m", "description": "Hinge on the rod, body z from the centre of mass"},
    ],
    "bodies": [{"name": "cart", "mass": 1.0, "inertia": [0.01, 0.01, 0.01]},
               {"name": "rod", "mass": 1.0, "inertia": [I_CM, I_CM, 1e-4]}],
    "joints": [
        {"name": "shaker", "type": "prescribed", "parent": "world", "child": "cart",
         "motions": [{"kind": "translation", "axis": "x", "coordinate": "s",
                      "signal": {"type": "sine", "amplitude": 0.01, "frequency_hz": "f"}}]},
        {"name": "pivot", "type": "revolute", "parent": "cart", "child": "rod", "axis": "y",
         "child_point": [0, 0, "joint_z"], "spring": {"stiffness": 0.0, "damping": 0.1}},
    ],
}
METRIC = "amplitude:pivot.angle"


def _fresh_model():
    """A new Model object (nothing compiled in memory), not the cached one."""
    from rotorlab.model import Model
    from rotorlab.spec import spec_from_dict
    from rotorlab.sweeps import tasks as sweep_module
    sweep_module._MODELS.clear()          # the per-process cache of sweep workers (forked workers inherit it)
    return Model(spec_from_dict(SPEC))



def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a 4 x 2 grid of 2 s runs (smoke run)")
    parser.add_argument("--repeat", type=int, default=3, help="timed runs per warm executor; the best counts")
    args = parser.parse_args()
    rep = 1 if args.quick else max(1, args.repeat)
    os.environ.setdefault("ROTORLAB_CACHE", tempfile.mkdtemp(prefix="rotorlab-bench-"))
    from dask.distributed import Client, LocalCluster

    import rotorlab
    from rotorlab.sweeps import Simulate

    n_f, n_j, duration = (4, 2, 2.0) if args.quick else (30, 8, 30.0)
    grid = {"f": np.linspace(0.2, 1.2, n_f), "joint_z": np.linspace(-0.40, -0.05, n_j)}
    n = n_f * n_j
    scenario = Simulate(duration=duration, dt=1e-3)
    workers = 2
    print(f"stand-in for the Fig. 12 study: {n_f} frequencies x {n_j} joint positions = {n} points, "
          f"{duration:g} s RK4 at 1 ms each, {os.cpu_count()} cores, {workers} workers; warm figures: best of {rep}")

    # imports (xarray, netCDF4, rich) paid here, not by the first timed run
    rotorlab.sweep(_fresh_model(), {"f": [0.5]}, Simulate(duration=0.01, compiled=False), METRIC, "serial",
                   progress=False)

    # -- cold: first run of a new model, fresh compile cache, warm-up point in this process or not
    cold = {}
    for warm_up in (True, False):
        os.environ["ROTORLAB_CACHE"] = tempfile.mkdtemp(prefix="rotorlab-bench-cold-")
        model = _fresh_model()
        _, cold[warm_up] = timed(lambda m=model, w=warm_up: rotorlab.sweep(
            m, grid, scenario, METRIC, workers=workers, warm_up=w, progress=False))

    # -- warm: compiled and cached; the three executors
    model = rotorlab.build_model(_fresh_model().spec)
    rotorlab.sweep(model, {"f": [0.5]}, scenario, METRIC, "serial", progress=False)          # compile once
    runs, wall = {}, {}
    runs["serial"], wall["serial"] = timed(lambda: rotorlab.sweep(model, grid, scenario, METRIC, "serial",
                                                                   progress=False), rep)
    runs["pool"], wall["pool"] = timed(lambda: rotorlab.sweep(model, grid, scenario, METRIC, workers=workers,
                                                               progress=False), rep)
    t0 = time.perf_counter()
    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        start_up = time.perf_counter() - t0
        runs["dask-first"], wall["dask-first"] = timed(lambda: rotorlab.sweep(model, grid, scenario, METRIC, client,
                                                                               progress=False))
        runs["dask"], wall["dask"] = timed(lambda: rotorlab.sweep(model, grid, scenario, METRIC, client,
                                                                   progress=False), rep)
        runs["dask-chunked"], wall["dask-chunked"] = timed(lambda: rotorlab.sweep(
            model, grid, scenario, METRIC, client, chunk_size=max(1, n // (8 * workers)), progress=False), rep)
    # the first Dask sweep includes the workers' imports of rotorlab and their model builds
    ref = runs["serial"][METRIC].values
    identical = {k: bool(np.array_equal(ds[METRIC].values, ref) and (ds["status"] == "ok").all())
                 for k, ds in runs.items()}

    # -- native code vs the CasADi VM, per point (a subset of the grid)
    sub = {"f": grid["f"][: min(n_f, 10)], "joint_z": grid["joint_z"][:1]}
    vm = Simulate(duration=duration, dt=1e-3, compiled=False)
    ds_vm, t_vm = timed(lambda: rotorlab.sweep(model, sub, vm, METRIC, "serial", progress=False))
    ds_nat, t_nat = timed(lambda: rotorlab.sweep(model, sub, scenario, METRIC, "serial", progress=False))
    n_sub = ds_vm[METRIC].size
    vm_diff = float(np.max(np.abs(ds_vm[METRIC].values - ds_nat[METRIC].values)))

    print()
    print(f"{'executor':<38} {'wall [s]':>9} {'per point [ms]':>15} {'speed-up':>9} {'identical':>10}")
    chunk = max(1, n // (8 * workers))
    names = {"serial": "serial (calling process)", "pool": f"process pool ({workers} workers)",
             "dask-first": f"local Dask ({workers} procs x 1 thread), 1st",
             "dask": "local Dask, 2nd sweep (warm workers)",
             "dask-chunked": f"local Dask, {chunk} points per task"}
    for k in ("serial", "pool", "dask-first", "dask", "dask-chunked"):
        print(f"{names[k]:<38} {wall[k]:>9.2f} {1e3 * wall[k] / n:>15.1f} {wall['serial'] / wall[k]:>8.2f}x "
              f"{'yes' if identical[k] else 'NO':>10}")
    print(f"{'local Dask cluster start-up':<38} {start_up:>9.2f}")
    print()
    print(f"first run of a new model (fresh compile cache), process pool of {workers}:")
    print(f"  warm-up point in the calling process (default): {cold[True]:6.2f} s")
    print(f"  no warm-up (each worker compiles):              {cold[False]:6.2f} s")
    print(f"per point, {duration:g} s run: native {1e3 * t_nat / n_sub:.1f} ms, CasADi VM (compiled=False) "
          f"{1e3 * t_vm / n_sub:.1f} ms (max metric difference {vm_diff:.1e} rad)")
    best = min(wall["pool"], wall["dask-first"])
    verdict = "meets" if best <= TARGET_S else "misses"
    print(f"target <= {TARGET_S:g} s on 2 cores: best parallel {best:.2f} s ({verdict} it; the Fig. 12 study on the "
          f"coaxial preset is still to be measured)")
    print(f"results identical across executors: {'yes' if all(identical.values()) else 'NO'}")

    d = -grid["joint_z"]
    f_n = np.sqrt(G * d / (I_CM + d**2)) / (2 * np.pi)
    f_peak = grid["f"][np.argmax(ref, axis=0)]
    print()
    print("resonance per joint position: " + ", ".join(f"d={di:.2f} m: peak {fp:.2f} Hz (f_n {fi:.2f})"
                                                       for di, fp, fi in zip(d, f_peak, f_n)))
    if not all(identical.values()):
        raise SystemExit("executors disagree")


if __name__ == "__main__":
    main()
