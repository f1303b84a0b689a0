"""Batches of vehicles: each vehicle of a batch equals its single run; divergence stops one vehicle only;
Monte Carlo draws are seeded."""

from __future__ import annotations

import json

import numpy as np
import pytest

from rotorlab.errors import DimensionError, SpecError
from rotorlab.sim import monte_carlo


def test_batch_equals_single_runs(double_pendulum):
    m = double_pendulum
    rng = np.random.default_rng(7)
    N = 4
    X0 = np.tile(m.default_state(), (N, 1))
    angles = [k for k, n in enumerate(m.state_names) if n.endswith((".angle_x", ".angle_y"))]
    X0[:, angles] += rng.uniform(-0.3, 0.3, (N, len(angles)))
    g = rng.uniform(3.0, 12.0, N)                       # each vehicle its own gravity
    ds = m.simulate_batch(0.3, x0=X0, parameters={"g": g}, dt=1e-3, output_dt=0.01, compiled=False)
    assert ds.sizes["vehicle"] == N and bool(ds["success"].all())
    for i in range(N):
        single = m.simulate(0.3, x0=X0[i], p={"g": g[i]}, dt=1e-3, output_dt=0.01, compiled=False)
        np.testing.assert_allclose(ds["time"].values, single.time, rtol=0, atol=1e-15)
        batch_states = np.column_stack([ds[name].values[i] for name in m.state_names])
        assert np.abs(batch_states - single.states).max() <= 1e-12
        assert float(ds["parameter.g"][i]) == g[i]


def test_a_diverging_vehicle_stops_alone(free_body):
    m = free_body
    # vehicle 1 falls so fast that |x| passes max_state; vehicle 0 stays in bounds
    X0 = np.tile(m.make_state({"base.z": -10.0}), (2, 1))
    X0[1, m.state_names.index("base.vz")] = 900.0
    ds = m.simulate_batch(1.5, x0=X0, dt=1e-2, max_state=1e3, compiled=False)
    assert list(ds["success"].values) == [True, False]
    assert "diverged" in str(ds["message"].values[1])
    # vehicle 1 passes z = 1000 m (z = -10 + 900 t + g t²/2) at t = 1.1147 s: its last sample is before
    t_cross = (-900 + np.sqrt(900 ** 2 + 4 * 0.5 * 9.80665 * 1010)) / 9.80665
    assert t_cross - 0.01 <= float(ds["stop_time"][1]) < t_cross
    z0 = ds["base.z"].values[0]
    t = ds["time"].values
    np.testing.assert_allclose(z0, -10 + 0.5 * 9.80665 * t ** 2, atol=1e-9)      # the other goes on
    assert np.isnan(ds["base.z"].values[1, -1])


def test_monte_carlo_is_seeded_and_draws_the_distribution(free_body):
    m = free_body
    dist = {"mass": ("uniform", 1.0, 2.0), "base.vz": ("normal", 0.0, 1.0)}
    a = monte_carlo(m, 0.2, 64, dist, seed=3, dt=1e-3, output_dt=0.01, compiled=False)
    b = monte_carlo(m, 0.2, 64, dist, seed=3, dt=1e-3, output_dt=0.01, compiled=False)
    np.testing.assert_array_equal(a["base.z"].values, b["base.z"].values)
    mass = a["parameter.mass"].values
    assert mass.min() >= 1.0 and mass.max() <= 2.0 and np.unique(mass).size == 64
    # free fall with initial vz: z(t) = vz t + g t²/2 (no drag, the mass does not matter; the body
    # spins at 3 rad/s, so RK4's truncation error ~ (ω dt)^4 |z| stays below 1e-10 at dt = 1 ms)
    t = a["time"].values
    expect = a["initial.base.vz"].values[:, None] * t + 0.5 * 9.80665 * t ** 2
    np.testing.assert_allclose(a["base.z"].values, expect, atol=1e-10)


def test_batch_bad_input_is_a_clear_error(free_body):
    with pytest.raises(DimensionError, match=r"x0 must have shape \(N, 13\)"):
        free_body.simulate_batch(0.1, x0=np.zeros((2, 5)), compiled=False)
    with pytest.raises(SpecError, match="give n="):
        free_body.simulate_batch(0.1, compiled=False)
    with pytest.raises(SpecError, match="neither a parameter"):
        monte_carlo(free_body, 0.1, 3, {"masss": ("normal", 1, 0.1)}, compiled=False)
    with pytest.raises(SpecError, match="mass"):
        free_body.simulate_batch(0.1, parameters={"mass": [1.0, -1.0]}, compiled=False)


def test_batch_events_stop_each_vehicle_as_its_single_run(free_body):
    """Ground contact per vehicle: each vehicle's event time, event state and samples are bit for bit
    those of its single run with the same event; free fall is quadratic in t, so RK4 and the step's
    cubic Hermite interpolant are exact and the contact time is the closed form to 1e-9 s."""
    from rotorlab.sim import Event
    m = free_body
    g = 9.80665
    z0 = np.array([-10.0, -5.0, -20.0, -500.0])                     # the last one stays in the air
    vz0 = np.array([0.0, -3.0, 1.0, 0.0])                           # NED: -3 m/s is climbing
    X0 = np.array([m.make_state({"base.z": z, "base.vz": v}) for z, v in zip(z0, vz0)])   # at rest, no spin
    events = [Event(state="base.z", value=0.0, direction=+1, name="ground"),
              Event(state="base.z", value=-4.0, direction=+1, terminal=False, name="below 4 m")]
    ds = m.simulate_batch(2.5, x0=X0, dt=0.01, output_dt=0.05, events=events, compiled=False)
    hit = (-vz0 + np.sqrt(vz0 ** 2 - 2 * g * z0)) / g               # g t²/2 + vz0 t + z0 = 0
    np.testing.assert_allclose(ds["event_time"].values[:3], hit[:3], rtol=0, atol=1e-9)
    assert list(ds["event"].values) == ["ground", "ground", "ground", ""]
    assert np.isnan(float(ds["event_time"][3])) and bool(ds["success"].all())
    assert float(ds["stop_time"][3]) == pytest.approx(2.5)
    recorded = json.loads(ds.attrs["metadata"])["events"]
    for i in range(3):
        single = m.simulate(2.5, x0=X0[i], dt=0.01, output_dt=0.05, events=events, compiled=False)
        assert single.metadata["events"] == recorded[i]
        assert [e["name"] for e in recorded[i]] == ["below 4 m", "ground"]
        n = single.time.size - 1                                    # grid samples before the event
        batch_states = np.column_stack([ds[name].values[i, :n] for name in m.state_names])
        np.testing.assert_array_equal(batch_states, single.states[:n])
        np.testing.assert_array_equal(ds["event_state"].values[i], single.states[-1])
        assert single.time[-1] == float(ds["event_time"][i])
        assert np.isnan(ds["base.z"].values[i, n:]).all()
        assert abs(float(ds["event_state"].sel(state="base.z")[i])) < 1e-9


def test_threaded_batches_equal_the_serial_loop(free_body):
    """The CasADi VM's threads and the gcc OpenMP loop over the vehicles give the serial results
    (the VM's threads bit for bit; compiled code against the VM to rounding)."""
    from rotorlab.sim.compiled import compiler_available
    m = free_body
    rng = np.random.default_rng(11)
    X0 = np.tile(m.default_state(), (3, 1))
    X0[:, m.state_names.index("base.wx")] += rng.uniform(-1, 1, 3)
    kw = {"x0": X0, "dt": 1e-2, "output_dt": 0.1, "parameters": {"mass": [1.0, 2.0, 3.0]}}
    serial = m.simulate_batch(0.5, compiled=False, **kw)
    thread = m.simulate_batch(0.5, compiled=False, parallelization="thread", **kw)
    names = list(m.state_names)
    np.testing.assert_array_equal(thread[names].to_array().values, serial[names].to_array().values)
    if compiler_available() is None:
        pytest.skip("no C compiler")
    omp = m.simulate_batch(0.5, compiled=True, parallelization="openmp", threads=2, **kw)
    assert json.loads(omp.attrs["metadata"])["threads"] == 2
    np.testing.assert_allclose(omp[names].to_array().values, serial[names].to_array().values, rtol=0, atol=1e-12)


def test_fixed_step_event_time_converges_at_fourth_order(free_body):
    """A body spinning at ω = 3 rad/s about its principal y axis has q_w = cos(ω t / 2): q_w crosses 0
    at t = π/3. RK4 with the steps' Hermite interpolant locates it with an error falling 16x per
    halving of the step (order 4) and ends the run there."""
    from rotorlab.sim import Event
    x0 = free_body.make_state({"base.wy": 3.0})
    errors = []
    for dt in (0.02, 0.01):
        r = free_body.simulate(1.5, x0=x0, dt=dt, compiled=False,
                               events=Event(state="base.qw", value=0.0, direction=-1))
        te = r.metadata["events"][0]["time"]
        errors.append(abs(te - np.pi / 3))
        assert r.time[-1] == te and abs(r["base.qw"][-1]) < 1e-12
    assert errors[0] < 1e-8 and 12 < errors[0] / errors[1] < 20
