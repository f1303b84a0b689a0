"""Sensors and estimators (issue 14): readings against hand-derived physics, filters against
textbook implementations and chi-square consistency, convergence from a wrong initial state.

The test vehicle tests/data/hover-body.yaml is one rigid body with a world-frame force and a body
torque as inputs: its translation is an exact double integrator, so independent solutions are short.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import rotorlab
from rotorlab.analysis import linearize
from rotorlab.control import LQR
from rotorlab.control.closed_loop import fly
from rotorlab.errors import SpecError
from rotorlab.estimation import (
    ComplementaryFilter,
    ExtendedKalmanFilter,
    KalmanFilter,
    SensorSuite,
    UnscentedKalmanFilter,
    chi2_bounds,
)

HOVER_BODY = Path(__file__).parent / "data" / "hover-body.yaml"
MASS, J = 1.5, np.diag([0.02, 0.03, 0.04])


@pytest.fixture(scope="module")
def body():
    return rotorlab.load(str(HOVER_BODY))


@pytest.fixture(scope="module")
def hover_lin(body):
    return linearize(body, body.default_state())


def _rot(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = map(lambda f: f, (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                                               math.cos(yaw), math.sin(yaw)))
    Rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    Ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    Rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    return Rz @ Ry @ Rx


def test_imu_readings_equal_rigid_body_kinematics_at_the_mounting_point(body):
    """f_B = R^T F/m + α×r + ω×(ω×r) (world force F; α = J⁻¹(τ − ω×Jω)), gyro R_BSᵀ ω, GPS p + R r."""
    r = np.array([0.1, 0.0, -0.05])                      # the body's gps_antenna point
    suite = SensorSuite(body, [
        {"type": "accelerometer", "name": "acc", "rate_hz": 100, "point": "gps_antenna"},
        {"type": "rate_gyro", "name": "gyro", "rate_hz": 100, "orientation": [0.0, 0.0, math.pi / 2]},
        {"type": "gps", "name": "gps", "rate_hz": 10, "point": [0.1, 0.0, -0.05]},
        {"type": "attitude", "name": "ahrs", "rate_hz": 10},
        {"type": "magnetometer", "name": "mag", "rate_hz": 10, "field": [0.2, 0.05, 0.45]},
    ])
    roll, pitch, yaw = 0.3, -0.2, 1.1
    w = np.array([0.4, -0.7, 2.0])
    vB = np.array([1.0, -2.0, 0.5])
    x = body.make_state({"base.roll": roll, "base.pitch": pitch, "base.yaw": yaw, "base.x": 3.0, "base.z": -7.0,
                         "base.wx": w[0], "base.wy": w[1], "base.wz": w[2],
                         "base.vx": vB[0], "base.vy": vB[1], "base.vz": vB[2]})
    F, tau = np.array([3.0, -1.0, -12.0]), np.array([0.01, -0.02, 0.03])
    u = {"fx": F[0], "fy": F[1], "fz": F[2], "tx": tau[0], "ty": tau[1], "tz": tau[2]}
    y = suite.measure(0.0, x, u)
    R = _rot(roll, pitch, yaw)
    alpha = np.linalg.solve(J, tau - np.cross(w, J @ w))
    f_expected = R.T @ F / MASS + np.cross(alpha, r) + np.cross(w, np.cross(w, r))
    assert np.allclose([y["acc.x"], y["acc.y"], y["acc.z"]], f_expected, atol=1e-12)
    R_BS = _rot(0.0, 0.0, math.pi / 2)
    assert np.allclose([y["gyro.x"], y["gyro.y"], y["gyro.z"]], R_BS.T @ w, atol=1e-12)
    p = np.array([3.0, 0.0, -7.0]) + R @ r
    v = R @ (vB + np.cross(w, r))
    assert np.allclose([y[f"gps.{c}"] for c in ("n", "e", "d", "vn", "ve", "vd")], np.r_[p, v], atol=1e-12)
    assert np.allclose([y["ahrs.roll"], y["ahrs.pitch"], y["ahrs.yaw"]], [roll, pitch, yaw], atol=1e-12)
    assert np.allclose([y["mag.x"], y["mag.y"], y["mag.z"]], R.T @ np.array([0.2, 0.05, 0.45]), atol=1e-12)
    # at rest, level: the accelerometer reads -g along body z (specific force, NED body axes)
    y0 = suite.measure(0.0, body.default_state())
    assert y0["acc.z"] == pytest.approx(-9.80665, abs=1e-12)


def test_barometer_uses_the_vehicle_atmosphere_on_mars():
    """NASA GRC Mars model, h < 7000 m: p = 0.699 exp(−0.00009 h) kPa (written here, not the library's)."""
    import yaml

    from rotorlab.spec import spec_from_dict
    data = yaml.safe_load(HOVER_BODY.read_text())
    data.update(name="hover-body-mars", environment={"preset": "mars"})
    data.pop("gravity")
    mars = rotorlab.build_model(spec_from_dict(data))
    suite = SensorSuite(mars, [{"type": "barometer", "name": "baro", "rate_hz": 10, "output": "pressure"},
                               {"type": "accelerometer", "name": "acc", "rate_hz": 10}])
    y = suite.measure(0.0, mars.make_state({"base.z": -250.0}), {"fz": -MASS * 3.71})
    assert y["baro"] == pytest.approx(699.0 * math.exp(-0.00009 * 250.0), rel=1e-9)
    assert y["acc.z"] == pytest.approx(-3.71, abs=1e-12)        # Mars gravity


def test_sensor_error_model_bias_scale_quantisation_saturation_and_latency(body):
    """meas = sat(q round(((1+s) y + b)/q)); a 10 Hz GPS with 0.1 s latency delivers the position
    sampled one period earlier; same seed, same readings."""
    sensors = [
        {"type": "rate_gyro", "name": "gyro", "rate_hz": 50, "bias": [0.01, -0.02, 0.0], "scale_error": 0.1,
         "resolution": 0.004, "limits": [-0.05, 0.05]},
        {"type": "gps", "name": "gps", "rate_hz": 10, "latency": 0.1},
    ]
    lin = linearize(body, body.default_state())
    ctrl = LQR(lin, Q=1.0, R=1.0, period=0.02)
    x0 = body.make_state({"base.z": -10.0, "base.wx": 0.02, "base.wy": 0.3, "base.vx": 1.0})
    run = fly(body, 1.0, controller=ctrl, sensors=sensors, x0=x0, compiled=False, dt=0.01)
    t, T0 = run.time[:-1], run.metadata["tick"]       # the last sample (t = 1 s, the end) has no reading
    assert run.time[-1] == pytest.approx(1.0) and np.isnan(run["meas.gyro.x"][-1])
    for axis, b, i in (("x", 0.01, "base.wx"), ("y", -0.02, "base.wy")):
        # the reading at tick k is the one sampled at the last 50 Hz sample time <= t_k
        k = (np.floor(t / 0.02 + 1e-9) * 0.02 / T0).round().astype(int)
        w = run[i][k]
        expected = np.clip(0.004 * np.round((1.1 * w + b) / 0.004), -0.05, 0.05)
        assert np.allclose(run[f"meas.gyro.{axis}"][:-1], expected, atol=1e-12)
    assert np.nanmax(np.abs(run["meas.gyro.y"])) == pytest.approx(0.05)      # saturated at the start
    late = t >= 0.1
    sample_tick = (np.floor((t[late] - 0.1) / 0.1 + 1e-9) * 0.1 / T0).round().astype(int)
    assert np.allclose(run["meas.gps.n"][:-1][late], run["base.x"][sample_tick], atol=1e-12)
    noisy = [{**sensors[1], "noise_std": 0.5, "bias_std": 1.0, "bias_walk": 0.1}]
    a, b2, c = (fly(body, 0.5, controller=ctrl, sensors=noisy, x0=x0, compiled=False, dt=0.01, seed=s) for s in (3, 3, 4))
    assert np.array_equal(a["meas.gps.n"], b2["meas.gps.n"], equal_nan=True)
    assert not np.allclose(a["meas.gps.n"][:-1], c["meas.gps.n"][:-1])


def test_sensor_on_unknown_body_or_point_is_a_clear_error(body):
    with pytest.raises(SpecError, match=r"sensor 'imu': unknown body 'fuselage'"):
        SensorSuite(body, [{"type": "rate_gyro", "name": "imu", "rate_hz": 100, "body": "fuselage"}])
    with pytest.raises(SpecError, match=r"sensor 'acc': body 'body' has no point 'nose'"):
        SensorSuite(body, [{"type": "accelerometer", "name": "acc", "rate_hz": 100, "point": "nose"}])
    with pytest.raises(SpecError, match=r"sensors\[0\]\.rate_hz"):
        SensorSuite(body, [{"type": "rate_gyro", "name": "g", "rate_hz": -1}])
    with pytest.raises(SpecError, match=r"signal 'rotor_rpm' is not a state, input or parameter"):
        SensorSuite(body, [{"type": "rotor_speed", "name": "rpm", "rate_hz": 10, "signal": "rotor_rpm"}])


def _gps_suite(body, **extra):
    return SensorSuite(body, [
        {"type": "gps", "name": "gps", "rate_hz": 10, "noise_std": [0.3, 0.3, 0.5, 0.05, 0.05, 0.05], **extra},
        {"type": "rate_gyro", "name": "gyro", "rate_hz": 10, "noise_std": 0.01},
        {"type": "attitude", "name": "ahrs", "rate_hz": 10, "noise_std": 0.02},
    ])


@pytest.fixture(scope="module")
def slider():
    """A 2 kg cart on a rail driven by a force: x'' = F/m, the small linear system for Monte Carlo."""
    m = rotorlab.load(str(HOVER_BODY.parent / "slider.yaml"))
    return m, linearize(m, m.default_state())


def _slider_suite(model):
    return SensorSuite(model, [{"type": "gps", "name": "gps", "rate_hz": 10, "noise_std": [0.5, 0.1, 0.1, 0.2, 0.1, 0.1]},
                               {"type": "barometer", "name": "baro", "rate_hz": 10, "noise_std": 0.3}])


def test_linear_kf_discretisation_and_update_equal_a_textbook_filter(slider):
    """F = e^{AT} = [[1, T], [0, 1]], G = [T²/2m, T/m] (double integrator, by hand); then x⁺ = Fx + Gu,
    P⁺ = FPFᵀ + Q; K = PHᵀ(HPHᵀ+R)⁻¹, x += K(y − y0 − Hx), P = (I − KH)P."""
    model, lin = slider
    suite = _slider_suite(model)
    T, m = 0.1, 2.0
    kf = KalmanFilter(lin, suite, period=T, Q=[0.0, 0.04], P0=1.0)
    assert np.allclose(kf.F, [[1, T], [0, 1]], atol=1e-14)
    assert np.allclose(kf.G, [[T**2 / (2 * m)], [T / m]], atol=1e-14)
    H = np.zeros((6, 2))
    H[0, 0], H[3, 1] = 1.0, 1.0                          # gps.n = x, gps.vn = x'
    assert np.allclose(kf.H[:6], H, atol=1e-14)
    rng = np.random.default_rng(7)
    R = suite.measurement_covariance(["gps"])
    Qd = np.diag([0.0, 0.04 * T])
    x_t, P_t = np.zeros(2), np.eye(2)
    x_k, P_k = np.zeros(2), np.eye(2)
    for _ in range(20):
        F_in = rng.normal()
        x_t, P_t = kf.F @ x_t + kf.G[:, 0] * F_in, kf.F @ P_t @ kf.F.T + Qd
        x_k, P_k = kf.predict(x_k, P_k, [F_in])
        y = rng.normal(size=6)
        K = P_t @ H.T @ np.linalg.inv(H @ P_t @ H.T + R)
        x_t = x_t + K @ (y - H @ x_t)
        P_t = (np.eye(2) - K @ H) @ P_t
        x_k, P_k, _ = kf.update(x_k, P_k, y, "gps")
        assert np.allclose(x_k, x_t, atol=1e-11) and np.allclose(P_k, P_t, atol=1e-11)


def test_kalman_filter_nees_and_nis_inside_chi_square_bounds_over_50_runs(slider):
    """Bar-Shalom et al. (2001) sec. 5.4: truth drawn from the linear-Gaussian model (written here);
    the run-averaged NEES (2 dof) and NIS (GPS 6, baro 1 dof) at each step lie inside their 95 %
    bounds at >= 90 % of the steps (95 % expected). (A grand mean over all steps would need
    independent samples; successive steps of one run are correlated.)"""
    model, lin = slider
    suite = _slider_suite(model)
    T, q = 0.1, 0.04
    kf = KalmanFilter(lin, suite, period=T, Q=[0.0, q], P0=[4.0, 1.0])
    F = np.array([[1, T], [0, 1]])
    # truth process noise: velocity increments of variance q T (the filter's Q_d = Q T; the exact
    # white-acceleration discretisation q [[T³/3, T²/2], [T²/2, T]] would differ at O(T²))
    H = np.zeros((6, 2))
    H[0, 0], H[3, 1] = 1.0, 1.0
    R = suite.measurement_covariance(["gps"])
    sb = 0.3
    runs, steps = 50, 40
    predict, updates = kf.functions()
    predict, upd_g, upd_b = predict.map(runs), updates["gps"].map(runs), updates["baro"].map(runs)  # all runs at once
    rng = np.random.default_rng(2026)
    nees, nis_g, nis_b = (np.zeros((runs, steps)) for _ in range(3))
    x = rng.normal(size=(2, runs)) * np.sqrt([[4.0], [1.0]])
    xh, P = np.zeros((2, runs)), np.tile(kf.P0, (1, runs))
    p, t = np.zeros((0, runs)), np.zeros((1, runs))
    for k in range(steps):
        x = F @ x + np.vstack([np.zeros(runs), rng.normal(size=runs) * math.sqrt(q * T)])
        xh, P = predict(xh, P, np.zeros((1, runs)), t, p)
        yg = H @ x + rng.normal(size=(6, runs)) * np.sqrt(np.diag(R))[:, None]
        xh, P, nis_g[:, k] = (np.asarray(v) for v in upd_g(xh, P, yg, np.zeros((1, runs)), t, p))
        xh, P, nis_b[:, k] = (np.asarray(v) for v in upd_b(xh, P, rng.normal(size=(1, runs)) * sb,
                                                           np.zeros((1, runs)), t, p))   # altitude 0 on the rail
        e = (x - xh).T                                                  # (runs, 2)
        Pb = P.reshape(2, runs, 2).transpose(1, 0, 2)                   # (runs, 2, 2)
        nees[:, k] = np.einsum("ri,ri->r", e, np.linalg.solve(Pb, e[:, :, None])[:, :, 0])
    for values, dof in ((nees, 2), (nis_g, 6), (nis_b, 1)):
        lo, hi = chi2_bounds(dof, runs)
        avg = values.mean(0)
        assert np.mean((avg >= lo) & (avg <= hi)) >= 0.9, (dof, avg)


def test_ekf_covariance_prediction_is_the_textbook_double_integrator_one(slider):
    """EKF predict on the cart ẍ = F/m (T = 0.1 s): its Jacobian A = [[0, 1], [0, 0]] is nilpotent, so
    the transition is exactly Φ = I + A T = [[1, T], [0, 1]] and P⁺ = Φ P Φᵀ + Q T (Bar-Shalom et al.
    2001, sec. 10.3), x⁺ = Φ x + [T²/2m, T/m] F; here with a full (correlated) P."""
    model, _lin = slider
    T, m, q = 0.1, 2.0, 0.04
    ekf = ExtendedKalmanFilter(model, _slider_suite(model), period=T, Q=[0.0, q], P0=1.0)
    P = np.array([[2.0, 0.3], [0.3, 0.5]])
    x = model.make_state({"rail.position": 0.4, "rail.position_rate": -1.0})
    x1, P1 = ekf.predict(x, P, [3.0])
    Phi = np.array([[1.0, T], [0.0, 1.0]])
    np.testing.assert_allclose(P1, Phi @ P @ Phi.T + np.diag([0.0, q * T]), rtol=1e-12, atol=1e-14)
    np.testing.assert_allclose(x1, Phi @ [0.4, -1.0] + np.array([T**2 / (2 * m), T / m]) * 3.0, rtol=1e-12)


@pytest.mark.parametrize("kind", ["ekf", "ukf"])
def test_ekf_and_ukf_converge_from_a_wrong_initial_state(body, hover_lin, kind):
    """Start 3 m, 2 m, −2 m off in position, 0.4 rad off in heading, 0.5 m/s off in speed; after 4 s
    of noisy GPS + gyro + attitude at 10 Hz the error is a small fraction of the initial one and within
    4 σ of the filter's own covariance."""
    suite = _gps_suite(body)
    Q = np.r_[np.full(6, 1e-4), np.full(6, 1e-2)]
    cls = ExtendedKalmanFilter if kind == "ekf" else UnscentedKalmanFilter
    est = cls(body, suite, period=0.1, Q=Q, P0=np.r_[np.full(3, 9.0), np.full(3, 0.25), np.full(6, 1.0)])
    ctrl = LQR(hover_lin, Q=1.0, R=1.0, period=0.1)
    x0 = body.default_state()
    xhat0 = body.make_state({"base.x": 3.0, "base.y": 2.0, "base.z": -12.0, "base.yaw": 0.4, "base.vx": 0.5})
    run = fly(body, 4.0, controller=ctrl, estimator=est, feedback="truth", x0=x0, xhat0=xhat0, seed=5,
              compiled=False, dt=0.02)
    for name, start in (("base.x", 3.0), ("base.y", 2.0), ("base.z", 2.0)):
        err = abs(run[f"est.{name}"][-1] - run[name][-1])
        assert err < 0.15 * start and err < 4 * run[f"std.{name}"][-1], (name, err)
    yaw_err = abs(run["est.base.yaw"][-1] - run["base.yaw"][-1]) if "est.base.yaw" in run else None
    assert yaw_err is None or yaw_err < 0.05
    nees = run["nees"]
    assert np.nanmean(nees[run.time > 2.0]) < 3 * 12           # consistent to within a small factor


@pytest.mark.parametrize("crossover", [0.5, 2.0])
def test_complementary_filter_steady_error_from_gyro_bias_is_bias_over_crossover(body, hover_lin, crossover):
    """Roll estimate of a level, hovering body with a gyro bias b: Φ⁺ = (1 − kT)(Φ + T b) + kT·0 → the
    steady error b (1 − ω_c T)/ω_c (→ b/ω_c as T → 0)."""
    b, T = 0.01, 0.01
    suite = SensorSuite(body, [{"type": "rate_gyro", "name": "gyro", "rate_hz": 100, "bias": [b, 0.0, 0.0]},
                               {"type": "accelerometer", "name": "acc", "rate_hz": 100}])
    cf = ComplementaryFilter(suite, period=T, gyro="gyro", accelerometer="acc", crossover=crossover)
    run = fly(body, 10.0 / crossover + 0.5, controller=LQR(hover_lin, Q=1.0, R=1.0, period=T), estimator=cf,
              feedback="truth", compiled=False, dt=T)
    err = run["est.base.roll"][-1] - run["base.roll"][-1]
    assert err == pytest.approx(b * (1 - crossover * T) / crossover, rel=1e-3)
    assert abs(run["base.roll"][-1]) < 1e-12                      # the truth stays level


def test_delayed_gps_is_compared_with_the_estimate_of_its_sample_time(slider):
    """A cart coasting at 1 m/s (x = t), a GPS whose reading arrives 3 filter periods (0.3 s) late,
    y_k = (t_k − 0.3, 0, 0, 1, 0, 0), an exact model (Q = 0) and an exact initial estimate: with the
    delay the reading is compared with the buffered estimate of its sample time, every innovation is
    0 and the estimate stays x̂ = t; treated as current (no delay) each innovation is −0.3 m."""
    model, lin = slider
    suite = SensorSuite(model, [{"type": "gps", "name": "gps", "rate_hz": 10, "latency": 0.3, "noise_std": 0.01}])
    T = 0.1
    for delay in (3, 0):
        kf = KalmanFilter(lin, suite, period=T, Q=[0.0, 0.0], P0=1e-12)
        kf.set_delays([delay])
        step = kf.step_function()
        z = kf.initial_state(np.array([0.0, 1.0]))
        worst_err, worst_nis = 0.0, 0.0
        for k in range(1, 21):
            t = k * T
            y = np.array([t - 0.3, 0.0, 0.0, 1.0, 0.0, 0.0])
            z, xhat, _P, nis = (np.asarray(v).reshape(-1) for v in step(z, t, [0.0], y, [float(k >= 3)], kf.p))
            worst_err = max(worst_err, abs(xhat[0] - t))
            if k >= 3:
                worst_nis = max(worst_nis, float(nis[0]))
        if delay:
            assert worst_err < 1e-12 and worst_nis < 1e-18
        else:
            assert worst_nis > 0.3**2 / 0.01**2 * 0.5              # (0.3 m)² / σ², P ≈ 0


def test_ekf_with_a_held_jacobian_is_exact_for_a_constant_jacobian(slider):
    """``jacobian_every = 5``: on the cart (A constant) the held transition is the fresh one, so the
    filter equals the every-step EKF step for step (driven by hand with the same readings, one sensor
    every other step); a period count below 1 is refused."""
    model, _lin = slider
    suite = _slider_suite(model)
    ref = ExtendedKalmanFilter(model, suite, period=0.1, Q=[0.0, 0.04], P0=1.0)
    held = ExtendedKalmanFilter(model, suite, period=0.1, Q=[0.0, 0.04], P0=1.0, jacobian_every=5)
    assert held.n_extra == 2 * 2 + 1 and ref.n_extra == 0
    rng = np.random.default_rng(8)
    za, zb = ref.initial_state(np.array([0.5, 0.0])), held.initial_state(np.array([0.5, 0.0]))
    for k in range(1, 13):
        y = np.r_[0.1 * k + rng.normal(0, 0.3), 0.0, 0.0, 1.0, 0.0, 0.0, rng.normal(0, 0.3)]
        outs = [[np.asarray(v).reshape(-1) for v in f.step_function()(z, 0.1 * k, [0.5], y, [1.0, float(k % 2)], f.p)]
                for f, z in ((ref, za), (held, zb))]
        za, zb = outs[0][0], outs[1][0]
        for a, b in zip(outs[0][1:], outs[1][1:]):
            np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-14, equal_nan=True)
    with pytest.raises(SpecError, match="jacobian_every must be a whole number"):
        ExtendedKalmanFilter(model, suite, period=0.1, Q=0.1, P0=1.0, jacobian_every=0)
