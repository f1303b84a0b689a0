"""Batched simulation against the peers: rotorlab's x-quadrotor batch vs RotorPy's batched simulator.

Run: ``.venv/bin/python benchmarks/batch.py [--quick]`` (RotorPy: ``pip install -e .[peers]`` with a CPU
torch; without it the RotorPy column is skipped with a message).

Both sides simulate the same vehicle: the ``x-quadrotor`` preset (Crazyflie 2.0 numbers) and
RotorPy 3's ``BatchedMultirotor`` (``rotorpy.vehicles.multirotor``, PyTorch) given the same mass,
inertia, rotor positions, k_f, k_m and spin directions, aerodynamics off (``aero=False``), motor
speeds commanded directly (``cmd_motor_speeds``) and held constant at the motors' initial speeds
(so RotorPy's first-order motor lag stays at rest and both integrate the same rigid-body ODE), RK4
at the same step (RotorPy: torchdiffeq's fixed-grid ``rk4``, one step per ``step`` call; rotorlab:
classical RK4 in one compiled loop), gravity 9.81 m/s² (RotorPy's constant). Frames: RotorPy is
z-up (world and body FLU), rotorlab NED/FRD; the states are mapped by the 180° rotation about x.

Printed: drone-steps per second (vehicles x steps / warm wall time) at N = 1, 100, 1000, 10000 for
rotorlab (serial loop and the OpenMP loop on 2 threads) and RotorPy (torch's default threads), the
ratio at N = 1000 against the target ≥ 10x, the first-call cost (graph + gcc) of each rotorlab
batch size, RotorPy's vehicle setup (its per-drone parameter tensors; outside its timing, while
rotorlab's timing is whole ``simulate_batch`` calls with their setup and result Dataset), the largest difference between the two simulators' final states on one case (the runs
are comparable), also with torch's default dtype set to float64 (RotorPy assembles its state
derivative in ``torch.zeros(...)`` tensors of the default dtype, float32), and the
flapping-rotor-demo batch with 1 and 2 threads.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from bench_report import Table, run_and_exit, timed

TARGET_RATIO = 10.0
G_ROTORPY = 9.81
S = np.array([1.0, -1.0, -1.0])             # NED/FRD <-> z-up (180 deg about x), both directions


def _quad():
    import rotorlab
    return rotorlab.load("x-quadrotor")


def _cases(model, n: int, seed: int = 5):
    """n random near-hover states and constant motor speeds (rotorlab layout)."""
    rng = np.random.default_rng(seed)
    X0 = np.tile(model.default_state(), (n, 1))
    idx = {k: model.state_names.index(k) for k in model.state_names}
    for k in ("base.x", "base.y"):
        X0[:, idx[k]] = rng.uniform(-1, 1, n)
    X0[:, idx["base.z"]] = rng.uniform(-2, -1, n)
    att = rng.uniform(-0.2, 0.2, (n, 3))                   # roll, pitch, yaw [rad]
    for i in range(n):
        q = _quat_from_euler(*att[i])
        X0[i, idx["base.qw"]:idx["base.qz"] + 1] = q
    for k in ("base.vx", "base.vy", "base.vz"):
        X0[:, idx[k]] = rng.uniform(-0.5, 0.5, n)
    for k in ("base.wx", "base.wy", "base.wz"):
        X0[:, idx[k]] = rng.uniform(-1, 1, n)
    U = 1788.0 + rng.uniform(-20, 20, (n, 4))              # rad/s around hover
    return X0, U


def _quat_from_euler(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (np.cos(roll / 2), np.sin(roll / 2), np.cos(pitch / 2), np.sin(pitch / 2),
                              np.cos(yaw / 2), np.sin(yaw / 2))
    return np.array([cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                     cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy])


def _rotation(q):
    w, x, y, z = q.T
    return np.stack([np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
                     np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
                     np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1)], -2)


def _rotorlab_run(model, X0, U, duration, dt, parallelization="serial", threads=None):
    p = {"g": G_ROTORPY}
    return model.simulate_batch(duration, x0=X0, inputs=U, parameters=p, dt=dt, output_dt=duration,
                                parallelization=parallelization, threads=threads)


def _rotorlab_final(model, ds):
    """(N, 13) final [x, v (world), q (w, x, y, z), w (body)] in the z-up frames."""
    X = np.column_stack([ds[k].values[:, -1] for k in model.state_names])
    pos = X[:, 0:3] * S
    q = X[:, 3:7]
    v_world = np.einsum("nij,nj->ni", _rotation(q), X[:, 7:10]) * S
    q_up = q * np.array([1.0, 1.0, -1.0, -1.0])
    w_up = X[:, 10:13] * S
    return np.column_stack([pos, v_world, q_up, w_up])


# ---------------------------------------------------------------------------------------- RotorPy
def rotorpy_available() -> str | None:
    """None when RotorPy's batched simulator imports, else the reason."""
    try:
        import roma  # noqa: F401
        import torch  # noqa: F401
        import torchdiffeq  # noqa: F401
        from rotorpy.vehicles.multirotor import BatchedMultirotor, BatchedMultirotorParams  # noqa: F401
    except Exception as err:               # ImportError, or a broken torch
        return f"{type(err).__name__}: {err}"
    return None


def _rotorpy_params(model):
    p = dict(zip(model.parameter_names, model.parameters()))
    pts = model.spec.bodies[0].points
    pos = {f"r{k}": np.asarray(pts[f"rotor{k}"], dtype=float) * S for k in range(1, 5)}
    return {"mass": p["mass"], "Ixx": p["Ixx"], "Iyy": p["Iyy"], "Izz": p["Izz"], "Ixy": 0.0, "Iyz": 0.0,
            "Ixz": 0.0, "num_rotors": 4, "rotor_pos": pos, "rotor_directions": np.array([1, -1, 1, -1]),
            "rI": np.zeros(3), "c_Dx": 0.0, "c_Dy": 0.0, "c_Dz": 0.0, "k_eta": p["k_f"], "k_m": p["k_m"],
            "k_d": 0.0, "k_z": 0.0, "k_h": 0.0, "k_flap": 0.0, "tau_m": 0.005, "rotor_speed_min": 0.0,
            "rotor_speed_max": 2500.0, "motor_noise_std": 0.0, "k_w": 1.0, "k_v": 10.0, "kp_att": 3000.0,
            "kd_att": 360.0}


def _rotorpy_vehicle(model, X0, U):
    """RotorPy's batched vehicle, initial state and control for the rotorlab cases X0, U."""
    import torch
    from rotorpy.vehicles.multirotor import BatchedMultirotor, BatchedMultirotorParams
    n = X0.shape[0]
    dev = torch.device("cpu")
    params = BatchedMultirotorParams([_rotorpy_params(model)] * n, n, dev)
    q = X0[:, 3:7]
    state = {"x": X0[:, 0:3] * S, "v": np.einsum("nij,nj->ni", _rotation(q), X0[:, 7:10]) * S,
             "q": (q * np.array([1.0, 1.0, -1.0, -1.0]))[:, [1, 2, 3, 0]],            # RotorPy: [x, y, z, w]
             "w": X0[:, 10:13] * S, "wind": np.zeros((n, 3)), "rotor_speeds": U}
    state = {k: torch.tensor(v, dtype=torch.double, device=dev) for k, v in state.items()}
    vehicle = BatchedMultirotor(params, n, state, dev, control_abstraction="cmd_motor_speeds", aero=False,
                                integrator="rk4")
    control = {"cmd_motor_speeds": torch.tensor(U, dtype=torch.double, device=dev)}
    return vehicle, state, control


def _rotorpy_run(model, X0, U, duration, dt, setup=None):
    """RotorPy's step loop; ``setup`` (vehicle, state, control) made beforehand keeps its cost (the
    per-drone parameter tensors) out of the timing."""
    vehicle, state, control = setup or _rotorpy_vehicle(model, X0, U)
    idxs = np.arange(X0.shape[0])                  # as rotorpy.simulate.simulate_batch passes them
    for _ in range(int(round(duration / dt))):
        state = vehicle.step(state, control, dt, idxs)
    return state


def _rotorpy_final(state):
    st = {k: v.detach().numpy() for k, v in state.items()}
    q = st["q"][:, [3, 0, 1, 2]]
    return np.column_stack([st["x"], st["v"], q, st["w"]])


# ---------------------------------------------------------------------------------------- main
def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="N = 1, 100 and short runs (smoke run)")
    parser.add_argument("--repeat", type=int, default=2, help="timed runs per case; the best counts")
    parser.add_argument("--sizes", type=int, nargs="+", help="batch sizes N (default 1 100 1000 10000)")
    parser.add_argument("--steps", type=float, default=1.0, help="scale the number of steps per N (e.g. 0.2)")
    args = parser.parse_args()
    sizes = args.sizes or ([1, 100] if args.quick else [1, 100, 1000, 10000])
    dt = 0.002
    steps = {1: 500, 100: 500, 1000: 500, 10000: 250}          # per N: the setup of a call amortised
    if args.quick:
        steps = {1: 100, 100: 100}
    steps = {n: max(4, int(steps.get(n, max(10, 250_000 // n)) * args.steps)) for n in sizes}
    cores = os.cpu_count()
    print(f"x-quadrotor batches, RK4 dt = {dt * 1e3:g} ms, constant motor speeds near hover; {cores} cores, "
          f"load average {os.getloadavg()[0]:.1f} at the start")
    model = _quad()
    reason = rotorpy_available()
    if reason is not None:
        print(f"RotorPy column skipped: RotorPy's batched simulator is not importable ({reason}); "
              f"install it with pip install -e .[peers] (a CPU torch)")
    else:
        import torch
        print(f"RotorPy {__import__('rotorpy').__version__ if hasattr(__import__('rotorpy'), '__version__') else '3'}"
              f", torch {torch.__version__}, {torch.get_num_threads()} torch threads")
    table = Table()
    ratio_1000 = None
    for n in sizes:
        X0, U = _cases(model, n)
        dur = steps[n] * dt
        table.section(f"N = {n}, {steps[n]} steps")
        t0 = time.perf_counter()
        _rotorlab_run(model, X0, U, dt, dt)                    # graph and gcc (cached on disk afterwards)
        first = time.perf_counter() - t0
        _, serial = timed(lambda X0=X0, U=U, dur=dur: _rotorlab_run(model, X0, U, dur, dt), args.repeat)
        rate = n * steps[n] / serial
        table.add("rotorlab serial: drone-steps/s", f"{rate:.3g}")
        table.add("rotorlab serial: first call (build + gcc)", f"{first:.1f} s")
        best = rate
        if cores and cores > 1:
            _rotorlab_run(model, X0, U, dt, dt, "openmp", 2)
            _, omp = timed(lambda X0=X0, U=U, dur=dur: _rotorlab_run(model, X0, U, dur, dt, "openmp", 2),
                           args.repeat)
            rate_omp = n * steps[n] / omp
            best = max(best, rate_omp)
            table.add("rotorlab OpenMP 2 threads: drone-steps/s", f"{rate_omp:.3g}")
        if reason is None:
            rp_steps = max(2, steps[n] // (10 if n >= 1000 else 5))
            t0 = time.perf_counter()
            setup = _rotorpy_vehicle(model, X0, U)
            rp_setup = time.perf_counter() - t0
            _rotorpy_run(model, X0, U, 2 * dt, dt, setup)      # warm-up
            _, rp = timed(lambda X0=X0, U=U, k=rp_steps, su=setup: _rotorpy_run(model, X0, U, k * dt, dt, su),
                          args.repeat)
            rp_rate = n * rp_steps / rp
            table.add("RotorPy batched (torch): drone-steps/s", f"{rp_rate:.3g}")
            table.add("RotorPy: vehicle setup (not timed above)", f"{rp_setup:.2f} s")
            ratio = best / rp_rate
            if n == 1000:
                ratio_1000 = ratio
                table.add("rotorlab / RotorPy at N = 1000", f"{ratio:.1f}x", f">= {TARGET_RATIO:g}x",
                          ratio >= TARGET_RATIO)
            else:
                table.add("rotorlab / RotorPy", f"{ratio:.1f}x")
    if reason is None:
        n, dur = (8, 0.04) if args.quick else (100, 1.0)
        X0, U = _cases(model, n, seed=9)
        ours = _rotorlab_final(model, _rotorlab_run(model, X0, U, dur, dt))
        theirs = _rotorpy_final(_rotorpy_run(model, X0, U, dur, dt))
        table.section(f"same case on both: N = {n}, {dur:g} s, final states (z-up frames)")
        import torch
        default = torch.get_default_dtype()
        torch.set_default_dtype(torch.float64)     # RotorPy builds its state derivative with torch.zeros(...)
        try:
            theirs64 = _rotorpy_final(_rotorpy_run(model, X0, U, dur, dt))
        finally:
            torch.set_default_dtype(default)
        for label, sl, unit in (("position", slice(0, 3), "m"), ("velocity", slice(3, 6), "m/s"),
                                ("quaternion", slice(6, 10), ""), ("body rates", slice(10, 13), "rad/s")):
            diff = np.abs(ours[:, sl] - theirs[:, sl]).max()
            diff64 = np.abs(ours[:, sl] - theirs64[:, sl]).max()
            spread = np.abs(ours[:, sl]).max()
            table.add(f"max |rotorlab - RotorPy| {label}", f"{diff:.2e} {unit}".strip(),
                      f"of |value| <= {spread:.3g}")
            table.add("  the same, RotorPy with float64 default dtype", f"{diff64:.2e} {unit}".strip())
    # flapping-rotor-demo: scaling of the OpenMP batch with threads
    import rotorlab
    demo = rotorlab.load("flapping-rotor-demo")
    n, dur = (4, 0.02) if args.quick else (32, 0.5)
    X0 = np.tile(demo.default_state(), (n, 1))
    table.section(f"flapping-rotor-demo, {n} vehicles, RK4 1 ms, {dur:g} s")
    demo.simulate_batch(0.001, x0=X0, dt=1e-3, output_dt=0.001)
    _, t_serial = timed(lambda: demo.simulate_batch(dur, x0=X0, dt=1e-3, output_dt=dur), args.repeat)
    table.add("serial loop: vehicle-steps/s", f"{n * dur / 1e-3 / t_serial:.3g}")
    demo.simulate_batch(0.001, x0=X0, dt=1e-3, output_dt=0.001, parallelization="openmp", threads=1)
    for th in (1, 2):
        _, t = timed(lambda th=th: demo.simulate_batch(dur, x0=X0, dt=1e-3, output_dt=dur, parallelization="openmp",
                                                       threads=th), args.repeat)
        table.add(f"OpenMP {th} thread{'s' if th > 1 else ''}: vehicle-steps/s", f"{n * dur / 1e-3 / t:.3g}",
                  "" if th == 1 else f"speed-up {t_serial / t:.2f}x over serial")
    table.print()
    print(f"load average at the end: {os.getloadavg()[0]:.1f}")
    if ratio_1000 is None and not args.quick and reason is None:
        print("no N = 1000 ratio measured")
    return 0


if __name__ == "__main__":
    run_and_exit(main)
