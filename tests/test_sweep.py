"""Sweeps: the same numbers as a direct loop on every executor (serial, process pool, local Dask cluster),
physics across a grid, failed points, resuming an interrupted sweep, NetCDF, and the command line.

The model is a rod (m = 1 kg, I_cm = 1/12 kg m² about the hinge axis) hanging from a hinge at
``joint_z`` on its body z axis (NED: negative is above the centre of mass, d = −joint_z), the hinge
on a cart shaken along x by x_c = A sin(2π f t), with hinge damping c.
"""

from __future__ import annotations

import concurrent.futures as cf
import math
import os
import subprocess
import sys
import time
import uuid
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import yaml
from typer.testing import CliRunner

import rotorlab
from rotorlab.cli.app import app
from rotorlab.spec import spec_from_dict
from rotorlab.sweeps import Simulate, SweepFileMismatch

ROOT = Path(__file__).resolve().parents[1]
G = 9.80665
I_CM = 1.0 / 12.0
SPEC = {
    "name": "shaken-pendulum",
    "parameters": [
        {"name": "f", "value": 0.5, "unit": "Hz", "description": "Shaking frequency of the cart"},
        {"name": "A", "value": 0.002, "unit": "m", "description": "Shaking amplitude of the cart"},
        {"name": "joint_z", "value": -0.25, "unit": "m", "description": "Hinge on the rod, body z from the centre of mass"},
        {"name": "c", "value": 0.15, "unit": "N m s/rad", "description": "Hinge damping"},
    ],
    "bodies": [{"name": "cart", "mass": 1.0, "inertia": [0.01, 0.01, 0.01]},
               {"name": "rod", "mass": 1.0, "inertia": [I_CM, I_CM, 1e-4]}],
    "joints": [
        {"name": "shaker", "type": "prescribed", "parent": "world", "child": "cart",
         "motions": [{"kind": "translation", "axis": "x", "coordinate": "s",
                      "signal": {"type": "sine", "amplitude": "A", "frequency_hz": "f"}}]},
        {"name": "pivot", "type": "revolute", "parent": "cart", "child": "rod", "axis": "y",
         "child_point": [0, 0, "joint_z"], "spring": {"stiffness": 0.0, "damping": "c"}},
    ],
}
METRICS = ["amplitude:pivot.angle", "final:pivot.angle_rate"]


@pytest.fixture(scope="module")
def pendulum():
    return rotorlab.build_model(spec_from_dict(SPEC))


@pytest.fixture(scope="module")
def dask_client():
    """A local Dask cluster of two worker processes, one thread each (closed after the module)."""
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = distributed.Client(cluster)
    yield client
    client.close()
    cluster.close()


def direct(model, grid: dict, duration: float, fixed: dict):
    """The sweep's numbers computed by hand: one ``simulate`` per point, the reductions written out."""
    names = list(grid)
    shape = tuple(len(v) for v in grid.values())
    amp, rate = np.full(shape, np.nan), np.full(shape, np.nan)
    for index in np.ndindex(*shape):
        p = {**fixed, **{n: float(grid[n][i]) for n, i in zip(names, index)}}
        r = model.simulate(duration, p=p)
        t, y = r.time, r["pivot.angle"]
        tail = y[t >= t[-1] - 0.25 * (t[-1] - t[0])]
        amp[index] = 0.5 * (np.max(tail) - np.min(tail))
        rate[index] = r["pivot.angle_rate"][-1]
    return amp, rate


def forced_amplitude(f, d, A, c):
    """Steady amplitude of I_O θ̈ + c θ̇ + m g d θ = m d A ω² sin ωt (base-shaken pendulum, linearised):
    θ_0 = m d A ω² / sqrt((m g d − I_O ω²)² + (c ω)²), I_O = I_cm + m d², m = 1 kg."""
    w = 2 * np.pi * np.asarray(f)
    I_O = I_CM + d * d
    return d * A * w**2 / np.sqrt((G * d - I_O * w**2) ** 2 + (c * w) ** 2)


# ----------------------------------------------------------------------------- the same numbers everywhere
GRID = {"f": [0.4, 0.6, 0.9], "joint_z": [-0.15, -0.3]}


def test_sweep_equals_direct_loop_serially_in_a_process_pool_and_on_a_local_dask_cluster(pendulum, dask_client):
    """Every executor gives bit-for-bit the numbers of a plain loop: workers rebuild the model from its
    description (same graph, same compiled code), so nothing may differ, not even rounding."""
    amp, rate = direct(pendulum, GRID, 6.0, {"c": 0.15})
    scenario = Simulate(duration=6.0, parameters={"c": 0.15})
    with cf.ProcessPoolExecutor(max_workers=2) as pool:
        runs = {name: rotorlab.sweep(pendulum, GRID, scenario, METRICS, executor, progress=False)
                for name, executor in (("serial", "serial"), ("pool", pool), ("dask", dask_client))}
    for name, ds in runs.items():
        assert ds["status"].dims == ("f", "joint_z") and ds["f"].values.tolist() == GRID["f"], name
        assert (ds["status"] == "ok").all(), (name, ds["error"].values)
        np.testing.assert_array_equal(ds["amplitude:pivot.angle"].values, amp, err_msg=name)
        np.testing.assert_array_equal(ds["final:pivot.angle_rate"].values, rate, err_msg=name)
    assert runs["dask"].attrs["executor"].startswith("dask")
    assert runs["serial"]["amplitude:pivot.angle"].attrs["units"] == "rad"


def test_batched_tasks_give_the_numbers_of_one_simulation_per_point(pendulum, monkeypatch):
    """A task's points run as one batch (rk4): the same metrics bit for bit as one ``simulate`` per
    point (``chunk_size=1``), a diverging point (c < 0) failing alone with the same message; a task
    shorter than the batch is padded (one compiled batch size)."""
    grid = {"f": [0.4, 0.9, 1.3], "c": [0.15, -50.0]}
    scenario = Simulate(duration=0.5, compiled=False)
    single = rotorlab.sweep(pendulum, grid, scenario, METRICS, "serial", chunk_size=1, progress=False)
    sizes = []
    run_batch = Simulate.run_batch

    def counted(self, model, points, size=None):
        outcomes = run_batch(self, model, points, size)
        sizes.append((len(points), size))
        return outcomes
    monkeypatch.setattr(Simulate, "run_batch", counted)
    batched = rotorlab.sweep(pendulum, grid, scenario, METRICS, "serial", chunk_size=4, progress=False)
    assert sizes == [(4, 4), (2, 4)]
    for name in (*METRICS, "status", "error"):
        np.testing.assert_array_equal(batched[name].values, single[name].values, err_msg=name)
    assert (batched["status"].values[:, 0] == "ok").all() and (batched["status"].values[:, 1] == "failed").all()
    assert "diverged" in batched["error"].values[0, 1]


# ----------------------------------------------------------------------------- physics across the grid
def test_small_angle_period_follows_the_physical_pendulum_formula_across_joint_positions(pendulum):
    """Unshaken, undamped: T = 2π sqrt(I_O / (m g d)) (1 + θ0²/16), I_O = I_cm + m d², for every hinge
    position (the amplitude correction is 6.25e-6 at θ0 = 0.01 rad and is resolved; the next term,
    11 θ0⁴/3072, is 4e-11). RK4 at 1 ms and the interpolated mean crossings stay below 1e-7."""
    d = np.array([0.05, 0.1, 0.2, 0.3, 0.45])
    theta0 = 0.01
    ds = rotorlab.sweep(pendulum, {"joint_z": -d}, Simulate(duration=12.0, parameters={"A": 0.0, "c": 0.0},
                                                            initial={"pivot.angle": theta0}),
                        "period:pivot.angle:1", "serial", progress=False)
    expected = 2 * np.pi * np.sqrt((I_CM + d**2) / (G * d)) * (1 + theta0**2 / 16)
    np.testing.assert_allclose(ds["period:pivot.angle:1"].values, expected, rtol=1e-7)
    assert ds["period:pivot.angle:1"].attrs["units"] == "s"


def test_shaken_pendulum_amplitude_follows_the_linear_forced_response_and_peaks_at_resonance(pendulum):
    """Default executor (a local process pool). Steady amplitude over the last quarter of 30 s against
    the linearised closed form: the start-up transient has decayed by exp(−c t / 2 I_O) < 1e-4 at
    22.5 s and the amplitudes stay below 0.016 rad (the neglected θ³ terms are ~θ²/8 < 4e-5), so 1e-3."""
    f = np.linspace(0.3, 1.0, 10)
    joint_z = np.array([-0.1, -0.3])
    ds = rotorlab.sweep(pendulum, {"f": f, "joint_z": joint_z}, Simulate(duration=30.0), "amplitude:pivot.angle",
                        progress=False)
    expected = forced_amplitude(f[:, None], -joint_z[None, :], 0.002, 0.15)
    measured = ds["amplitude:pivot.angle"].values
    np.testing.assert_allclose(measured, expected, rtol=1e-3)
    np.testing.assert_array_equal(np.argmax(measured, axis=0), np.argmax(expected, axis=0))
    omega_n = np.sqrt(G * -joint_z / (I_CM + joint_z**2)) / (2 * np.pi)      # natural frequencies [Hz]
    peak = f[np.argmax(measured, axis=0)]
    assert np.all(np.abs(peak - omega_n) <= (f[1] - f[0])), (peak, omega_n)
    assert ds.attrs["executor"].startswith("process pool")


# ----------------------------------------------------------------------------- failures do not sink the sweep
def fragile(model, point):
    """A scenario that raises at one hinge position (module level: it crosses to worker processes)."""
    if point.values["joint_z"] == -0.2:
        raise ValueError("no hinge at -0.2 m")
    return Simulate(duration=3.0)(model, point)


def test_failed_points_record_their_error_and_the_others_complete(pendulum, tmp_path):
    """A raising scenario and a diverging run (c < 0 pumps energy in) fail their points with the error
    text; metrics there are NaN; the other points hold the direct-loop numbers. A rerun retries only
    the failed points."""
    grid = {"joint_z": [-0.1, -0.2, -0.3], "c": [0.15, -50.0]}
    out = tmp_path / "fragile.nc"
    with cf.ProcessPoolExecutor(max_workers=2) as pool:
        ds = rotorlab.sweep(pendulum, grid, fragile, METRICS, pool, out=out, progress=False)
    status, error = ds["status"].values, ds["error"].values
    assert status.tolist() == [["ok", "failed"], ["failed", "failed"], ["ok", "failed"]]
    assert error[1, 0] == "ValueError: no hinge at -0.2 m" == error[1, 1]
    assert "diverged" in error[0, 1] and "diverged" in error[2, 1]
    assert error[0, 0] == "" and np.isnan(ds["amplitude:pivot.angle"].values[:, 1]).all()
    amp, _ = direct(pendulum, {"joint_z": [-0.1, -0.3], "c": [0.15]}, 3.0, {})
    np.testing.assert_array_equal(ds["amplitude:pivot.angle"].values[[0, 2], 0], amp[:, 0])
    assert ds.attrs["points_failed"] == 4 and ds.attrs["points_ok"] == 2
    again = rotorlab.sweep(pendulum, grid, fragile, METRICS, "serial", out=out, progress=False)
    assert again.attrs["computed_last_run"] == 4
    np.testing.assert_array_equal(again["amplitude:pivot.angle"].values, ds["amplitude:pivot.angle"].values)


def test_a_metric_that_raises_fails_only_its_point(pendulum):
    def needs_swing(result):
        if np.max(np.abs(result["pivot.angle"])) < 1e-3:
            raise ValueError("no swing")
        return {"peak": float(np.max(result["pivot.angle"]))}

    ds = rotorlab.sweep(pendulum, {"A": [0.0, 0.002]}, Simulate(duration=2.0), {"swing": needs_swing}, "serial",
                        progress=False)
    assert ds["status"].values.tolist() == ["failed", "ok"]
    assert ds["error"].values[0] == "metric swing: ValueError: no swing"
    assert np.isnan(ds["swing.peak"].values[0]) and ds["swing.peak"].values[1] > 0


# ----------------------------------------------------------------------------- resuming
@dataclass(frozen=True)
class CountingScenario:
    """Simulates and leaves one file per computed point in ``log_dir`` (a side channel across processes);
    with ``interrupt_after`` it raises KeyboardInterrupt once that many points are done, like Ctrl-C."""

    log_dir: str
    interrupt_after: int | None = None

    def describe(self) -> str:        # the same sweep whether or not it gets interrupted
        return "counting simulate 4 s"

    def __call__(self, model, point):
        if self.interrupt_after is not None and len(os.listdir(self.log_dir)) >= self.interrupt_after:
            raise KeyboardInterrupt
        Path(self.log_dir, f"{'-'.join(map(str, point.index))}.{uuid.uuid4().hex}").touch()
        return Simulate(duration=4.0)(model, point)


def test_an_interrupted_sweep_resumes_computing_only_the_missing_points(pendulum, tmp_path):
    grid = {"f": [0.4, 0.5, 0.6, 0.7], "joint_z": [-0.1, -0.2, -0.3]}
    log = tmp_path / "log"
    log.mkdir()
    out = tmp_path / "resume.nc"
    with pytest.raises(KeyboardInterrupt):
        rotorlab.sweep(pendulum, grid, CountingScenario(str(log), interrupt_after=5), METRICS, "serial", out=out,
                       progress=False)
    with xr.open_dataset(out) as partial:
        assert partial.attrs["points_ok"] == 5 and partial.attrs["points_pending"] == 7
    with cf.ProcessPoolExecutor(max_workers=2) as pool:
        ds = rotorlab.sweep(pendulum, grid, CountingScenario(str(log)), METRICS, pool, out=out, progress=False)
    computed = sorted(name.split(".")[0] for name in os.listdir(log))
    assert len(computed) == 12 and len(set(computed)) == 12          # every point exactly once over both runs
    assert ds.attrs["computed_last_run"] == 7 and (ds["status"] == "ok").all()
    fresh = rotorlab.sweep(pendulum, grid, Simulate(duration=4.0), METRICS, "serial", progress=False)
    np.testing.assert_array_equal(ds["amplitude:pivot.angle"].values, fresh["amplitude:pivot.angle"].values)
    with pytest.raises(SweepFileMismatch, match="grid differs"):
        rotorlab.sweep(pendulum, {"f": [0.4]}, CountingScenario(str(log)), METRICS, "serial", out=out, progress=False)


SWEEP_SCRIPT = """
import sys
import numpy as np
import rotorlab
from rotorlab.sweeps import Simulate
rotorlab.sweep(sys.argv[1], {"f": np.linspace(0.2, 1.2, 400), "A": [0.001, 0.002]}, Simulate(duration=2.0),
               "amplitude:pivot.angle", workers=2, out=sys.argv[2], checkpoint_interval=0.1, progress=False)
"""


def test_ctrl_c_on_a_process_pool_sweep_keeps_the_finished_points_for_the_rerun(pendulum, tmp_path):
    """SIGINT to the whole process group, as Ctrl-C in a terminal: the sweep stops within seconds and
    saves; the rerun computes exactly the points the file lacks. (Before the interrupt was deferred
    to rotorlab's dispatch loop, 1 of 15 such interrupts on a loaded machine hung in the process
    pool's shutdown.)"""
    import signal
    vehicle, out = tmp_path / "pendulum.yaml", tmp_path / "interrupted.nc"
    vehicle.write_text(yaml.safe_dump(SPEC))
    proc = subprocess.Popen([sys.executable, "-c", SWEEP_SCRIPT, str(vehicle), str(out)], start_new_session=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        # interrupt once the pool is working: the first checkpoint is written (atomically, by rename)
        # after the pool has returned points, so its workers are forked (a SIGINT during fork() lands
        # in logging's at-fork hook, where Python ignores it). Only the file's existence is polled:
        # opening it with netCDF/HDF5 while it is being replaced is not needed here.
        deadline = time.monotonic() + 120
        while not out.exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert proc.poll() is None, "the sweep finished before it could be interrupted"
        os.killpg(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode != 0 and "KeyboardInterrupt" in err, err[-2000:]
    with xr.open_dataset(out) as partial:
        ok, pending = int(partial.attrs["points_ok"]), int(partial.attrs["points_pending"])
    assert ok > 0 and pending > 0 and ok + pending == 800
    ds = rotorlab.sweep(str(vehicle), {"f": np.linspace(0.2, 1.2, 400), "A": [0.001, 0.002]}, Simulate(duration=2.0),
                        "amplitude:pivot.angle", workers=2, out=out, progress=False)
    assert ds.attrs["computed_last_run"] == pending and ds.attrs["points_ok"] == 800


def test_netcdf_file_round_trips_the_dataset(pendulum, tmp_path):
    out = tmp_path / "sweep.nc"
    ds = rotorlab.sweep(pendulum, {"c": [0.15, -50.0], "f": [0.5, 0.8]}, Simulate(duration=2.0), METRICS, "serial",
                        out=out, progress=False)
    with xr.open_dataset(out, engine="netcdf4") as loaded:
        loaded = loaded.load()
    xr.testing.assert_identical(loaded.drop_vars(["status", "error"]), ds.drop_vars(["status", "error"]))
    assert loaded["status"].values.tolist() == ds["status"].values.tolist()
    assert loaded["error"].values.tolist() == ds["error"].values.tolist()
    assert loaded.attrs["spec_hash"] == pendulum.spec_hash and loaded["f"].attrs["units"] == "Hz"
    assert loaded["c"].attrs["kind"] == "parameter"


def test_unpicklable_scenario_for_a_process_pool_is_refused_before_any_point_runs(pendulum):
    with pytest.raises(rotorlab.SpecError, match="cannot be sent to worker processes"):
        rotorlab.sweep(pendulum, {"f": [0.5]}, lambda model, point: None, "max:pivot.angle", progress=False)


# ----------------------------------------------------------------------------- command line
runner = CliRunner()


def test_cli_sweep_saves_the_grid_and_exits_by_outcome(pendulum, tmp_path, dask_client):
    vehicle = tmp_path / "pendulum.yaml"
    vehicle.write_text(yaml.safe_dump(SPEC))
    common = ["sweep", str(vehicle), "--grid", "f=0.4:0.9:3", "--grid", "joint_z=-0.15,-0.3", "--duration", "6",
              "--set", "c=0.15", "--metric", METRICS[0], "--metric", METRICS[1], "--no-progress"]
    amp, _ = direct(pendulum, {"f": [0.4, 0.65, 0.9], "joint_z": [-0.15, -0.3]}, 6.0, {"c": 0.15})
    for i, extra in enumerate((["--serial"], ["--workers", "2"], ["--scheduler", dask_client.scheduler.address])):
        out = tmp_path / f"cli{i}.nc"
        r = runner.invoke(app, [*common, "--out", str(out), *extra])
        assert r.exit_code == 0, r.output
        with xr.open_dataset(out) as ds:
            np.testing.assert_array_equal(ds["amplitude:pivot.angle"].values, amp)
    assert "6/6 points ok" in r.output
    out = tmp_path / "diverging.nc"
    r = runner.invoke(app, ["sweep", str(vehicle), "--grid", "c=0.15,-50", "--duration", "2", "--metric",
                            "max:pivot.angle", "--out", str(out), "--serial", "--no-progress"])
    assert r.exit_code == 1 and "diverged" in r.output
    with xr.open_dataset(out) as ds:
        assert ds["status"].values.tolist() == ["ok", "failed"]
    for bad in (["--grid", "q=1"], ["--grid", "f=0:1"], ["--grid", "f=1", "--metric", "peak:pivot.angle"],
                ["--grid", "f=1", "--serial", "--workers", "2"]):
        args = ["sweep", str(vehicle), "--metric", "max:pivot.angle", "--out", str(tmp_path / "bad.nc"), *bad]
        r = runner.invoke(app, args)
        assert r.exit_code == 2, (bad, r.output)


def test_benchmark_quick_run_prints_its_table():
    env = {**os.environ, "PYTHONPATH": str(ROOT / "src")}
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "sweep.py"), "--quick"], capture_output=True,
                          text=True, env=env, timeout=600)
    assert proc.returncode == 0, proc.stdout[-2000:] + proc.stderr[-3000:]
    assert "identical across executors: yes" in proc.stdout and "local Dask" in proc.stdout, proc.stdout


def test_period_metric_needs_two_crossings():
    t = np.linspace(0, 1, 101)
    with pytest.raises(ValueError, match="fewer than two"):
        rotorlab.sweeps.METRICS["period"].reduce(t, t, 1.0)
    assert math.isclose(rotorlab.sweeps.METRICS["period"].reduce(t, np.sin(2 * np.pi * 4 * t), 1.0), 0.25,
                        rel_tol=1e-3)


def test_a_first_ctrl_c_waits_for_the_dispatch_loop_and_a_second_interrupts_at_once():
    import signal

    from rotorlab.atomic_write import deferred_interrupt
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        pytest.skip("SIGINT has a non-default handler in this test process")
    with pytest.raises(KeyboardInterrupt):          # the held-back interrupt is raised on leaving
        with deferred_interrupt() as check_interrupt:
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)                  # the handler has run: only a flag is set
            with pytest.raises(KeyboardInterrupt):
                check_interrupt()
            with pytest.raises(KeyboardInterrupt):
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(5)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
