"""Single rigid body on a free joint: conservation laws, free fall, intermediate-axis instability."""

from __future__ import annotations

import numpy as np
import pytest


def test_torque_free_body_conserves_energy_and_angular_momentum(free_body):
    """Without gravity, T and the world-frame angular momentum L_W are invariants (Euler's
    equations). Adaptive DOP853 at rtol = atol = 3e-14 (scipy's floor is 100 eps) over 100 s: both hold to
    1e-9 relative (measured: T to 8e-13, L_W to 7e-10; L_W carries the accumulated attitude error)."""
    x0 = free_body.make_state({"base.wx": 0.4, "base.wy": 2.0, "base.wz": -0.7, "base.vx": 1.0,
                               "base.roll": 0.3, "base.pitch": -0.2, "base.yaw": 1.0})
    r = free_body.simulate(100.0, dt=0.5, x0=x0, p={"g": 0.0}, method="adaptive", rtol=3e-14, atol=3e-14)
    assert r.success
    T = r["energy.kinetic"]
    L = np.column_stack([r[f"momentum.angular_{a}"] for a in "xyz"])
    assert np.max(np.abs(T - T[0])) <= 1e-9 * T[0]
    assert np.max(np.linalg.norm(L - L[0], axis=1)) <= 1e-9 * np.linalg.norm(L[0])
    # the body really tumbles: its body-axis rates change by O(1)
    assert np.ptp(r["base.wx"]) > 0.1


def test_force_free_body_has_no_world_acceleration(free_body, rng):
    """Newton's first law for a tumbling body: with no force (g = 0) the centre of mass does not
    accelerate in the world, d(R v_B)/dt = R (v̇_B + ω × v_B) = 0, so the body-axis velocity turns
    at −ω × v_B (the m ω × v term of Newton's equation in body axes); with gravity the world
    acceleration is g e_z (NED). Five random states, to 1e-12 of |ω||v|."""
    for _ in range(5):
        x = free_body.default_state()
        x[3:7] = rng.standard_normal(4)
        x[3:7] /= np.linalg.norm(x[3:7])
        x[7:] = rng.standard_normal(6)
        v, w = x[7:10], x[10:13]
        for g in (0.0, 9.80665):
            xd = free_body.state_derivative(0.0, x, p={"g": g})
            a_B = xd[7:10] + np.cross(w, v)                    # world acceleration in body axes
            q0, q1, q2, q3 = x[3:7]
            R = np.array([[1 - 2 * (q2**2 + q3**2), 2 * (q1 * q2 - q0 * q3), 2 * (q1 * q3 + q0 * q2)],
                          [2 * (q1 * q2 + q0 * q3), 1 - 2 * (q1**2 + q3**2), 2 * (q2 * q3 - q0 * q1)],
                          [2 * (q1 * q3 - q0 * q2), 2 * (q2 * q3 + q0 * q1), 1 - 2 * (q1**2 + q2**2)]])
            np.testing.assert_allclose(R @ a_B, [0.0, 0.0, g], atol=1e-12 * max(np.linalg.norm(w) * np.linalg.norm(v), 1))


def test_free_fall_matches_closed_form(free_body):
    """z(t) = z0 + w0 t + g t²/2 and x(t) = x0 + u0 t in NED; RK4 integrates a quadratic exactly."""
    g = 9.80665
    x0 = free_body.make_state({"base.z": -100.0, "base.vz": -3.0, "base.vx": 2.0})
    r = free_body.simulate(3.0, dt=0.01, x0=x0)
    t = r.time
    np.testing.assert_allclose(r["base.z"], -100.0 - 3.0 * t + 0.5 * g * t**2, atol=1e-9)
    np.testing.assert_allclose(r["base.x"], 2.0 * t, atol=1e-12)
    # energy: kinetic + potential (−m g z) constant
    E = r["energy.total"]
    assert np.max(np.abs(E - E[0])) < 1e-9 * abs(E[0])


@pytest.mark.parametrize("axis,unstable", [("wx", False), ("wy", True), ("wz", False)])
def test_intermediate_axis_instability(free_body, axis, unstable):
    """I = (0.10, 0.20, 0.25): spin about the intermediate axis y is unstable (it flips), about the
    minor and major axes it is stable. Perturbation 1e-3 of a 3 rad/s spin; 20 s horizon: growth
    rate λ = Ω sqrt((I2-I1)(I3-I2)/(I1 I3)) = 3·sqrt(0.1·0.05/0.025) ≈ 1.34 1/s amplifies 1e-3 to O(1)."""
    values = {"base.wx": 1e-3, "base.wy": 1e-3, "base.wz": 1e-3}
    values[f"base.{axis}"] = 3.0
    r = free_body.simulate(20.0, dt=2e-3, x0=free_body.make_state(values), p={"g": 0.0})
    w = r[f"base.{axis}"]
    if unstable:
        assert w.min() < -2.5  # the spin axis turns over
    else:
        assert np.all(np.abs(w - 3.0) < 1e-3)


def test_rk4_keeps_quaternion_unit(free_body):
    x0 = free_body.make_state({"base.wx": 5.0, "base.wy": -4.0, "base.wz": 3.0})
    r = free_body.simulate(10.0, dt=0.01, x0=x0)
    qn = np.sqrt(sum(r[f"base.{c}"] ** 2 for c in ("qw", "qx", "qy", "qz")))
    assert np.max(np.abs(qn - 1.0)) < 1e-14


def test_quaternion_rate_preserves_norm(free_body, rng):
    """q̇ = ½ q ⊗ (0, ω) is orthogonal to q: d|q|²/dt = 0 at any state."""
    for _ in range(5):
        x = free_body.default_state()
        x[3:7] = rng.standard_normal(4)
        x[7:] = rng.standard_normal(6)
        xd = free_body.state_derivative(0.0, x)
        assert abs(np.dot(x[3:7], xd[3:7])) < 1e-14 * np.linalg.norm(x[3:7]) ** 2 * np.linalg.norm(x[10:13])
