"""Linearization against finite differences, the equilibrium check, reduced attitude, and the
periodic-system tools (Floquet multipliers against a direct Mathieu monodromy, averaging)."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation

import rotorlab
from conftest import random_state
from rotorlab.analysis import (
    NotAnEquilibriumError,
    NotPeriodicError,
    azimuth_averaged,
    floquet,
    linearize,
    period_averaged,
)
from rotorlab.errors import RotorlabError, SpecError
from rotorlab.spec import spec_from_dict

G = 9.80665


def central_jacobian(fun, x0, h):
    cols = []
    for k in range(x0.size):
        e = np.zeros(x0.size)
        e[k] = h
        cols.append((fun(x0 + e) - fun(x0 - e)) / (2 * h))
    return np.column_stack(cols)


# ---------------------------------------------------------------------------------- Jacobians


@pytest.mark.parametrize("preset", ["free-rigid-body", "flapping-rotor-demo", "spherical-double-pendulum"])
def test_jacobians_equal_central_differences_at_random_state(preset, rng):
    """A, B, C, D of the full coordinates (reduce_attitude=False) equal central differences of
    model.state_derivative / model.outputs at a random state that is not an equilibrium. Step
    1e-6: truncation O(h²) ≈ 1e-12 relative, rounding ≈ eps/h ≈ 1e-10; tolerance 1e-6."""
    model = rotorlab.load(preset)
    x0 = random_state(model, rng)
    u0 = model.default_input() * (1 + 0.1 * rng.standard_normal(model.nu))
    outputs = [n for n in model.output_names if n.startswith(("energy.", "momentum.angular", "base."))]
    lin = linearize(model, x0, u0, outputs=outputs, allow_non_equilibrium=True, reduce_attitude=False)
    keep = [model.state_names.index(n) for n in lin.state_names]     # the azimuth is dropped
    assert lin.dropped_states == (("shaft.azimuth",) if preset == "flapping-rotor-demo" else ())

    def xdot(x):
        return model.state_derivative(0.0, x, u0)

    def y(x, u=u0):
        out = model.outputs(0.0, x, u)
        return np.array([out[n] for n in outputs])

    A_fd = central_jacobian(xdot, x0, 1e-6)[np.ix_(keep, keep)]
    np.testing.assert_allclose(lin.A, A_fd, rtol=0, atol=1e-6 * np.max(np.abs(A_fd)))
    C_fd = central_jacobian(y, x0, 1e-6)[:, keep]
    np.testing.assert_allclose(lin.C, C_fd, rtol=0, atol=1e-6 * np.max(np.abs(C_fd)))
    if model.nu:
        B_fd = central_jacobian(lambda u: model.state_derivative(0.0, x0, u), u0, 1e-6)[keep]
        np.testing.assert_allclose(lin.B, B_fd, rtol=0, atol=1e-6 * np.max(np.abs(B_fd)))
        D_fd = central_jacobian(lambda u: y(x0, u), u0, 1e-6)
        np.testing.assert_allclose(lin.D, D_fd, rtol=0, atol=1e-6 * max(1.0, np.max(np.abs(D_fd))))
    # the residual is the state derivative itself
    np.testing.assert_allclose(lin.xdot0, xdot(x0)[keep], rtol=1e-12, atol=1e-12)


@pytest.mark.parametrize("preset", ["free-rigid-body", "flapping-rotor-demo"])
def test_reduced_attitude_jacobian_equals_differences_through_exponential_map(preset, rng):
    """With q = q0 ⊗ exp(δθ) and δθ = Log(R0ᵀ R(q)) (scipy's rotation vector, an independent
    implementation of the chart), the reduced vector field ξ ↦ ξ̇ is differenced twice: in time
    for δθ̇ (step 1e-4 along ẋ), and in ξ for A (step 1e-4). Both central, so the error is
    O(h²) ≈ 1e-8 relative; tolerance 1e-6. Holds away from equilibrium (spinning body), where
    the derivative of the chart's rate map T contributes to A."""
    model = rotorlab.load(preset)
    x0 = random_state(model, rng)
    u0 = model.default_input()
    lin = linearize(model, x0, u0, allow_non_equilibrium=True)
    sl = model.quaternion_slices[0]
    joint = model.free_joints[0][0]
    R0 = Rotation.from_quat(np.r_[x0[sl][1:], x0[sl][0]])
    kept = [(k, model.state_names.index(n)) for k, n in enumerate(lin.state_names) if n in model.state_names]
    k_red, k_full = [k for k, _ in kept], [i for _, i in kept]
    k_att = [lin.state_index(f"{joint}.dtheta_{a}") for a in "xyz"]
    assert lin.nx == model.nx - 1 - len(lin.dropped_states)

    def phi(xi):
        x = x0.copy()
        x[k_full] = xi[k_red]
        q = (R0 * Rotation.from_rotvec(xi[k_att])).as_quat()
        x[sl] = np.r_[q[3], q[:3]]
        return x

    def log(x):
        q = x[sl]
        return (R0.inv() * Rotation.from_quat(np.r_[q[1:], q[0]])).as_rotvec()

    def reduced_rate(xi):
        x = phi(xi)
        xd = model.state_derivative(0.0, x, u0)
        out = np.zeros(lin.nx)
        out[k_red] = xd[k_full]
        out[k_att] = (log(x + 1e-4 * xd) - log(x - 1e-4 * xd)) / 2e-4
        return out

    xi0 = np.zeros(lin.nx)
    xi0[k_red] = x0[k_full]
    A_fd = central_jacobian(reduced_rate, xi0, 1e-4)
    np.testing.assert_allclose(lin.A, A_fd, rtol=0, atol=1e-6 * np.max(np.abs(A_fd)))
    np.testing.assert_allclose(lin.xdot0, reduced_rate(xi0), rtol=0, atol=1e-6 * np.max(np.abs(lin.xdot0)))


def test_rotation_error_rate_is_the_body_angular_velocity(free_body):
    """At δθ = 0 the chart's rate is δθ̇ = 2 vec(q0* ⊗ q̇) = ω_B: the reduced residual of a
    spinning body is its body angular velocity, whatever the attitude."""
    x0 = free_body.make_state({"base.roll": 0.4, "base.pitch": -0.3, "base.yaw": 2.0,
                               "base.wx": 0.3, "base.wy": -1.2, "base.wz": 0.7})
    lin = linearize(free_body, x0, None, p={"g": 0.0}, allow_non_equilibrium=True)
    rates = [lin.xdot0[lin.state_index(f"base.dtheta_{a}")] for a in "xyz"]
    np.testing.assert_allclose(rates, [0.3, -1.2, 0.7], atol=1e-14)


def test_euler_angle_outputs_equal_rotation_error_at_level_attitude(free_body):
    """At level attitude R_WB = I a small body rotation δθ is (roll, pitch, yaw) to first order:
    the C rows of the Euler-angle outputs are the identity on δθ."""
    lin = linearize(free_body, free_body.make_state({}), None, p={"g": 0.0},
                    outputs=["base.roll", "base.pitch", "base.yaw", "base.qx"])
    cols = [lin.state_index(f"base.dtheta_{a}") for a in "xyz"]
    np.testing.assert_allclose(lin.C[:3][:, cols], np.eye(3), atol=1e-14)
    np.testing.assert_allclose(np.delete(lin.C[:3], cols, axis=1), 0.0, atol=1e-14)
    # a full-state output: qx = δθx / 2
    np.testing.assert_allclose(lin.C[3, cols], [0.5, 0.0, 0.0], atol=1e-14)


def test_statespace_has_the_same_system_and_names(free_body):
    """python-control's StateSpace holds the same matrices and poles; '.' is not allowed in its
    signal names, so it becomes '_'."""
    lin = linearize(free_body, free_body.make_state({"base.wz": 0.0}), None, p={"g": 0.0})
    ss = lin.to_statespace()
    np.testing.assert_array_equal(ss.A, lin.A)
    np.testing.assert_array_equal(ss.C, lin.C)
    assert list(ss.state_labels) == [n.replace(".", "_") for n in lin.state_names]
    np.testing.assert_allclose(np.sort_complex(ss.poles()), lin.eigenvalues(), atol=1e-12)


# ---------------------------------------------------------------------------------- the equilibrium check


def test_not_an_equilibrium_error_names_the_offending_states(free_body, rotor_demo):
    """A free body at rest under gravity accelerates at g along +z (NED): the error carries the
    residual 9.80665 m/s² and names base.vz; the rotor demo at its default start names the
    flap rates."""
    with pytest.raises(NotAnEquilibriumError, match=r"base\.vz = 9\.81") as err:
        linearize(free_body, free_body.make_state({}), None)
    assert isinstance(err.value, RotorlabError) and isinstance(err.value, ValueError)
    assert err.value.worst[0][0] == "base.vz"
    assert err.value.worst[0][1] == pytest.approx(G, rel=1e-12)
    with pytest.raises(NotAnEquilibriumError, match=r"flap1\.angle_rate"):
        linearize(rotor_demo, rotor_demo.default_state(), None)


def test_free_positions_drift_in_steady_flight_without_failing_the_check():
    """A body coasting at constant velocity in zero gravity is an equilibrium of the dynamic
    states; its world position changes at 3 m/s. The default check skips positions; checking
    every state raises and names base.x."""
    model = rotorlab.load("free-rigid-body")
    x0 = model.make_state({"base.vx": 3.0})
    lin = linearize(model, x0, None, p={"g": 0.0})
    assert lin.xdot0[lin.state_index("base.x")] == pytest.approx(3.0)
    assert set(lin.ignored_states) == {"base.x", "base.y", "base.z"}
    with pytest.raises(NotAnEquilibriumError, match=r"base\.x = 3"):
        linearize(model, x0, None, p={"g": 0.0}, ignore_states=[])


def test_operating_point_object_supplies_state_inputs_and_parameters(free_body):
    """An object with x0, u0, p, t (a trim OperatingPoint) is accepted in place of x0: its
    parameters apply, so a body at rest with g = 0 is an equilibrium, while explicit arguments
    override it (g default: it falls)."""
    point = SimpleNamespace(x0=free_body.make_state({}), u0=None, p={"g": 0.0}, t=0.0)
    lin = linearize(free_body, point)
    assert lin.p[free_body.parameter_names.index("g")] == 0.0
    with pytest.raises(NotAnEquilibriumError, match=r"base\.vz"):
        linearize(free_body, point, p={"g": G})


def rod(mass=1.3, length=0.8, radius=0.01):
    I = mass * (3 * radius**2 + length**2) / 12
    return {"mass": mass, "inertia": [I, I, mass * radius**2 / 2], "points": {"top": [0, 0, -length / 2]}}, I


def test_integrated_prescribed_coordinate_is_dropped_and_the_pendulum_is_galilean():
    """A pendulum in a cart moving at a constant speed given as an input (``input_rate``: the
    cart position is integrated in q, ṡ = 1.5 m/s ≠ 0) is at equilibrium hanging down. The
    integrated coordinate is detected from the graph (zero row of ∂ẋ/∂x, rate = an input), left
    out of the check and of the model, and the eigenvalues are those of the pendulum at rest:
    ±i sqrt(m g l / I_O) (Galilean invariance)."""
    body, I = rod()
    m, l = 1.3, 0.4
    model = rotorlab.build_model(spec_from_dict({
        "name": "moving-cart-pendulum",
        "inputs": [{"name": "cart_speed", "unit": "m/s"}],
        "bodies": [{"name": "cart", "mass": 2.0, "inertia": [0.1, 0.1, 0.1]}, {"name": "rod", **body}],
        "joints": [
            {"name": "track", "type": "prescribed", "parent": "world", "child": "cart",
             "motions": [{"kind": "translation", "axis": "x", "coordinate": "s",
                          "signal": {"type": "input_rate", "rate": "cart_speed"}}]},
            {"name": "pivot", "type": "revolute", "parent": "cart", "child": "rod", "child_point": "top",
             "axis": "x"},
        ],
    }))
    lin = linearize(model, model.default_state(), {"cart_speed": 1.5})
    assert lin.dropped_states == ("track.s",)
    assert lin.state_names == ("pivot.angle", "pivot.angle_rate")
    w0 = math.sqrt(m * G * l / (I + m * l * l))
    np.testing.assert_allclose(lin.eigenvalues(), [-1j * w0, 1j * w0], rtol=1e-12, atol=1e-12)
    # kept as a state (an actuator position): ṡ = cart_speed, and s does not act on the pendulum
    kept = linearize(model, model.default_state(), {"cart_speed": 1.5}, keep_coordinates=["track.s"])
    assert kept.state_names == ("track.s", "pivot.angle", "pivot.angle_rate") and kept.dropped_states == ()
    np.testing.assert_allclose(kept.B.ravel(), [1.0, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(kept.A[:, 0], 0.0, atol=1e-12)
    np.testing.assert_allclose(kept.A[1:, 1:], lin.A, atol=1e-12)
    with pytest.raises(SpecError, match="keep_coordinates: 'pivot.angle' is not an integrated prescribed"):
        linearize(model, model.default_state(), {"cart_speed": 1.5}, keep_coordinates=["pivot.angle"])


# ---------------------------------------------------------------------------------- Floquet analysis


def shaken_pendulum(amplitude, frequency_hz, damping, length=0.8, mass=1.3):
    """A rod on a revolute pivot (about x) whose pivot is shaken along world z (down) by the
    prescribed translation s = a sin(2π f t): the Kapitza / Mathieu pendulum."""
    body, I = rod(mass, length)
    return rotorlab.build_model(spec_from_dict({
        "name": "shaken-pendulum",
        "bodies": [{"name": "slider", "mass": 1.0, "inertia": [0.01, 0.01, 0.01]}, {"name": "rod", **body}],
        "joints": [
            {"name": "shaker", "type": "prescribed", "parent": "world", "child": "slider",
             "motions": [{"kind": "translation", "axis": "z", "coordinate": "s",
                          "signal": {"type": "sine", "amplitude": amplitude, "frequency_hz": frequency_hz}}]},
            {"name": "pivot", "type": "revolute", "parent": "slider", "child": "rod", "child_point": "top",
             "axis": "x", "spring": {"damping": damping}},
        ],
    })), I


def mathieu_monodromy(k0, k1, wf, damping_rate, sign=1.0):
    """Monodromy of θ̈ + δ θ̇ + sign·(k0 + k1 sin ωf t) θ = 0 over 2π/ωf (scipy, rtol 1e-12)."""
    def rhs(t, y):
        k = sign * (k0 + k1 * math.sin(wf * t))
        P = y.reshape(2, 2)
        return (np.array([[0.0, 1.0], [-k, -damping_rate]]) @ P).ravel()
    sol = solve_ivp(rhs, (0.0, 2 * math.pi / wf), np.eye(2).ravel(), method="DOP853", rtol=1e-12, atol=1e-14)
    return sol.y[:, -1].reshape(2, 2)


def test_floquet_multipliers_of_shaken_pendulum_match_mathieu_equation():
    """Hanging, the shaken pendulum linearises to the damped Mathieu equation (Lagrange, z down,
    pivot at s(t)): I_O θ̈ + c θ̇ + m l (g − s̈) θ = 0 with s̈ = −a ωf² sin ωf t. Excited at
    ωf = 2 ω0 with depth a ωf²/g = 0.3 and light damping it is in the first instability tongue
    (parametric resonance): one multiplier beyond −1. RK4 with 400 steps per period against a
    DOP853 monodromy at rtol 1e-12: agreement 1e-8 ((h ω)⁴ ≈ 1e-9)."""
    m, L, c = 1.3, 0.8, 0.02
    l = L / 2
    I = m * (3e-4 + L**2) / 12
    IO = I + m * l * l
    w0 = math.sqrt(m * G * l / IO)
    wf = 2 * w0
    a = 0.3 * G / wf**2
    model, _ = shaken_pendulum(a, wf / (2 * math.pi), c)
    result = floquet(model, model.default_state(), None, 2 * math.pi / wf, n_steps=400)
    M = mathieu_monodromy(m * l * G / IO, m * l * a * wf**2 / IO, wf, c / IO)
    np.testing.assert_allclose(result.monodromy, M, atol=1e-8)
    np.testing.assert_allclose(np.sort_complex(result.multipliers), np.sort_complex(np.linalg.eigvals(M)), atol=1e-8)
    assert not result.stable and result.multipliers[0].real < -1.1
    # exponents: principal log, Re λ = ln|μ| / T, Im λ = π / T for a negative real multiplier
    T = 2 * math.pi / wf
    np.testing.assert_allclose(result.exponents.real, np.log(np.abs(result.multipliers)) / T, rtol=1e-12)
    np.testing.assert_allclose(np.abs(result.exponents.imag), math.pi / T, rtol=1e-12)
    # the period-averaged model only sees ω0 and the damping: stable, it misses the resonance
    avg = period_averaged(model, model.default_state(), None, T, n=16)
    s = c / IO / 2
    np.testing.assert_allclose(avg.eigenvalues(), [-s - 1j * math.sqrt(w0**2 - s**2), -s + 1j * math.sqrt(w0**2 - s**2)],
                               rtol=1e-10)


def test_fast_vertical_shaking_stabilises_the_inverted_pendulum():
    """Kapitza: the inverted rod is stable when a² ωf² > 2 g I_O / (m l) (averaged effective
    potential). At twice that margin the Floquet multipliers lie inside the unit circle; without
    shaking the inverted pendulum has a multiplier exp(sqrt(m g l/I_O) T) > 1. The multipliers
    match the inverted Mathieu equation (sign −1)."""
    m, L, c = 1.3, 0.8, 0.02
    l = L / 2
    IO = m * (3e-4 + L**2) / 12 + m * l * l
    f = 60.0
    wf = 2 * math.pi * f
    a = math.sqrt(2 * 2 * G * IO / (m * l)) / wf
    model, _ = shaken_pendulum(a, f, c)
    x_top = model.make_state({"pivot.angle": math.pi})
    result = floquet(model, x_top, None, 1 / f, n_steps=600)
    assert result.stable
    M = mathieu_monodromy(m * l * G / IO, m * l * a * wf**2 / IO, wf, c / IO, sign=-1.0)
    np.testing.assert_allclose(np.sort_complex(result.multipliers), np.sort_complex(np.linalg.eigvals(M)), atol=1e-7)
    still, _ = shaken_pendulum(0.0, f, c)
    unstable = floquet(still, still.make_state({"pivot.angle": math.pi}), None, 1 / f, n_steps=100)
    assert not unstable.stable and abs(unstable.multipliers[0]) > 1.0


def test_floquet_of_intermediate_axis_spin_gives_euler_growth_rate(free_body):
    """Torque-free spin ω about the intermediate axis (I1 < I2 < I3, spin about 2): a periodic
    orbit of period 2π/ω (attitude back to the same rotation, q → −q). Linearised Euler
    equations: growth rate λ = ω sqrt((I2 − I1)(I3 − I2)/(I1 I3)), so the multipliers
    exp(±λ T); all others are 1 (neutral translation, spin rate and heading). Exercises the
    reduced-attitude projection of the monodromy. RK4, 1000 steps: 1e-7."""
    I1, I2, I3, w = 0.10, 0.20, 0.25, 3.0
    T = 2 * math.pi / w
    result = floquet(free_body, free_body.make_state({"base.wy": w}), None, T, p={"g": 0.0}, n_steps=1000)
    lam = w * math.sqrt((I2 - I1) * (I3 - I2) / (I1 * I3))
    assert result.monodromy.shape == (12, 12)
    np.testing.assert_allclose(result.multipliers[0], math.exp(lam * T), rtol=1e-7)
    np.testing.assert_allclose(result.multipliers[-1], math.exp(-lam * T), rtol=1e-7)
    np.testing.assert_allclose(result.multipliers[1:-1], 1.0, atol=1e-6)


def test_floquet_refuses_a_point_off_the_periodic_orbit(free_body):
    """A spin with a wobble does not close after 2π/ω: NotPeriodicError unless allowed."""
    x0 = free_body.make_state({"base.wy": 3.0, "base.wx": 0.2})
    with pytest.raises(NotPeriodicError, match="not on a periodic orbit"):
        floquet(free_body, x0, None, 2 * math.pi / 3.0, p={"g": 0.0}, n_steps=200)
    result = floquet(free_body, x0, None, 2 * math.pi / 3.0, p={"g": 0.0}, n_steps=200, allow_non_periodic=True)
    assert result.periodicity_defect > 1e-3


def test_azimuth_average_of_pendulum_on_a_horizontal_spinning_hub():
    """A hub spins at Ω (``input_rate``, ψ̇ = Ω) about the horizontal world x axis; a rod hangs
    from it on a hinge parallel to the spin axis, with a spring k to the hub. Its absolute angle is
    ψ + θ, so I_O θ̈ = −k θ − m g l sin(ψ + θ): frozen at azimuth ψ the stiffness is k + m g l cos ψ,
    and its azimuth average is k alone (gravity averages out): eigenvalues ±i sqrt(k/I_O).
    Eight azimuths integrate the first harmonic exactly."""
    body, I = rod()
    m, l, k = 1.3, 0.4, 30.0
    IO = I + m * l * l
    model = rotorlab.build_model(spec_from_dict({
        "name": "spinning-hub-pendulum",
        "inputs": [{"name": "rotor_speed", "default": 20.0, "unit": "rad/s"}],
        "bodies": [{"name": "hub", "mass": 0.5, "inertia": [0.01, 0.01, 0.01]}, {"name": "rod", **body}],
        "joints": [
            {"name": "shaft", "type": "prescribed", "parent": "world", "child": "hub",
             "motions": [{"kind": "rotation", "axis": "x", "coordinate": "azimuth",
                          "signal": {"type": "input_rate", "rate": "rotor_speed"}}]},
            {"name": "hinge", "type": "revolute", "parent": "hub", "child": "rod", "child_point": "top",
             "axis": "x", "spring": {"stiffness": k}},
        ],
    }))
    frozen = linearize(model, model.default_state(), None, allow_non_equilibrium=True)
    assert frozen.dropped_states == ("shaft.azimuth",)
    np.testing.assert_allclose(frozen.eigenvalues().imag[1], math.sqrt((k + m * G * l) / IO), rtol=1e-12)
    avg = azimuth_averaged(model, model.default_state(), None, n=8)
    np.testing.assert_allclose(avg.eigenvalues(), [-1j * math.sqrt(k / IO), 1j * math.sqrt(k / IO)], rtol=1e-12)
