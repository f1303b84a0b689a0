"""Learning-environment throughput (issue 17, item 4): environment steps per second of rotorlab.rl.

intermeshing-quadrotor-disc, hover task, 50 Hz control (dt = 0.02 s, 10 RK4 steps of 2 ms per action),
random actions in [-1, 1]: one RotorlabEnv; RotorlabVectorEnv with N = 64 vehicles (one batched
graph); and for comparison Gymnasium's SyncVectorEnv of 64 single environments (a Python loop over
them). Steps per second count vehicle-steps (N per vector step). Compiled with gcc unless --vm.
The one-off build, trim and compilation are printed apart. Run by hand:

    PYTHONPATH=src python benchmarks/rl.py [--quick] [--vm] [--n 64]
"""

from __future__ import annotations

import argparse
import time

import numpy as np


def _rate(step, actions) -> float:
    t0 = time.perf_counter()
    for a in actions:
        step(a)
    return len(actions) / (time.perf_counter() - t0)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer steps (reduced size, for a loaded machine)")
    ap.add_argument("--vm", action="store_true", help="the CasADi VM instead of gcc-compiled code")
    ap.add_argument("--n", type=int, default=64, help="vehicles of the vector environment")
    args = ap.parse_args()
    import gymnasium as gym

    import rotorlab
    from rotorlab.rl import RotorlabEnv, RotorlabVectorEnv

    compiled = False if args.vm else None
    steps = 200 if args.quick else 2000
    n = args.n
    t0 = time.perf_counter()
    model = rotorlab.load("intermeshing-quadrotor-disc")
    t_build = time.perf_counter() - t0
    from rotorlab.analysis import TrimTarget, trim
    t0 = time.perf_counter()
    hover = trim(model, TrimTarget())
    options = {"compiled": compiled, "max_episode_time": None, "max_tilt": None, "initial_state": hover}
    env = RotorlabEnv(model, **options)
    env.reset(seed=0)
    env.step(np.zeros(5))
    t_single = time.perf_counter() - t0
    t0 = time.perf_counter()
    vec = RotorlabVectorEnv(n, model, **options)
    vec.reset(seed=0)
    vec.step(np.zeros((n, 5)))
    t_vec = time.perf_counter() - t0
    rng = np.random.default_rng(0)
    print(f"intermeshing-quadrotor-disc, dt = {env.setup.dt} s, {env.setup.n_sub} RK4 steps of {env.setup.h:g} s per "
          f"action, {'CasADi VM' if args.vm else 'gcc'}; build {t_build:.2f} s, single env setup (trim, compile) "
          f"{t_single:.2f} s, vector env setup {t_vec:.2f} s")
    single = _rate(env.step, rng.uniform(-1, 1, (steps, 5)))
    vector = _rate(vec.step, rng.uniform(-1, 1, (max(10, steps // 10), n, 5))) * n
    rows = [("RotorlabEnv", 1, single), ("RotorlabVectorEnv (one batched graph)", n, vector)]
    sync = gym.vector.SyncVectorEnv([lambda: RotorlabEnv(model, **options)
                                     for _ in range(n)])
    sync.reset(seed=0)
    rows.append((f"SyncVectorEnv of {n} RotorlabEnv", n, _rate(sync.step, rng.uniform(-1, 1, (max(5, steps // 40), n, 5)))
                 * n))
    print(f"{'environment':40s} {'N':>4s} {'vehicle-steps/s':>16s} {'x real time (all vehicles)':>28s}")
    for label, k, rate in rows:
        print(f"{label:40s} {k:4d} {rate:16.0f} {rate * env.setup.dt:28.1f}")


if __name__ == "__main__":
    main()
