"""The seed-003 report model (``simple-helicopter-report``): the report's equations, as written.

The reference here is an independent numpy transcription of the report's MATLAB function
``helicopter_dynamics`` (seed 003, eqs. (1)-(22) as numbered in docs/seed-003-report-model.md), with
Euler-angle states; the model under test is rotorlab's Newton-Euler free body plus the load
``report_helicopter_loads`` (quaternion states).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import yaml
from scipy.integrate import solve_ivp

import rotorlab
from rotorlab.errors import RotorlabWarning, SpecError
from rotorlab.model import euler_to_quaternion
from rotorlab.spec import spec_from_dict
from rotorlab.studies import report_helicopter as rh
from rotorlab.vehicles import preset_path

# the report's constants (seed 003, MATLAB code, "% Constants")
MASS, IXX, IYY, IZZ, IXZ = 500.0, 1000.0, 1200.0, 800.0, 100.0
G, RHO, CD, CL, CHORD = 9.81, 1.225, 0.25, 1.25, 0.4


def report_forces_moments(x, controls):
    """X, Y, Z, Mx, My, Mz and the report's (p_dot, q_dot, r_dot), eqs. (1)-(10), (14)-(16)."""
    u, v, w, p, q, r = x[:6]
    collective, cyclic_lat, cyclic_lon, yaw_pitch = controls
    V = np.sqrt(u**2 + v**2 + w**2) + 1e-6
    D = 0.5 * CHORD * RHO * V**2 * CD
    L = CL * CHORD * 0.5 * RHO * V**2 * np.sin(collective)
    total_lift = 2 * L
    X = -D * u / V + total_lift * np.sin(cyclic_lat)
    Y = -D * v / V + total_lift * np.sin(cyclic_lon)
    Z = -total_lift
    Mx = IXX * p * q + IXZ * r * q + cyclic_lat
    My = IYY * q * r + cyclic_lon
    Mz = IZZ * r * p + IXZ * p * q + yaw_pitch
    p_dot = (IYY - IZZ) / IXX * q * r / collective - IXZ / IXX * r**2 / collective \
        + IXZ / IXX * q**2 / collective + Mx / IXX
    q_dot = (IZZ - IXX) / IYY * p * r / collective + IXZ / IYY * p * q / collective \
        - IXZ / IYY * r * q / collective + My / IYY
    r_dot = (IXX - IYY) / IZZ * p * q / collective + IXZ / IZZ * p * r / collective \
        - IXZ / IZZ * q * p / collective + Mz / IZZ
    return np.array([X, Y, Z]), np.array([Mx, My, Mz]), np.array([p_dot, q_dot, r_dot])


def report_rhs(x, controls):
    """The report's 12-state right-hand side (its MATLAB ``helicopter_dynamics``), eqs. (11)-(22)."""
    u, v, w, p, q, r, phi, theta, psi = x[:9]
    (X, Y, Z), _, (p_dot, q_dot, r_dot) = report_forces_moments(x, controls)
    sin, cos, tan = np.sin, np.cos, np.tan
    u_dot = r * v - q * w - G * sin(theta) + X / MASS
    v_dot = p * w - r * u + G * sin(phi) * cos(theta) + Y / MASS
    w_dot = q * u - p * v + G * cos(phi) * cos(theta) + Z / MASS
    phi_dot = p + q * sin(phi) * tan(theta) + r * cos(phi) * tan(theta)
    theta_dot = q * cos(phi) - r * sin(phi)
    psi_dot = q * sin(phi) / cos(theta) + r * cos(phi) / cos(theta)
    x_dot = u * cos(theta) * cos(psi) + v * (sin(phi) * sin(theta) * cos(psi) - cos(phi) * sin(psi)) \
        + w * (cos(phi) * sin(theta) * cos(psi) + sin(phi) * sin(psi))
    y_dot = u * cos(theta) * sin(psi) + v * (sin(phi) * sin(theta) * sin(psi) + cos(phi) * cos(psi)) \
        + w * (cos(phi) * sin(theta) * sin(psi) - sin(phi) * cos(psi))
    z_dot = -u * sin(theta) + v * sin(phi) * cos(theta) + w * cos(phi) * cos(theta)
    return np.array([u_dot, v_dot, w_dot, p_dot, q_dot, r_dot, phi_dot, theta_dot, psi_dot, x_dot, y_dot, z_dot])


def model_state(x12):
    """rotorlab state [x, y, z, qw, qx, qy, qz, vx, vy, vz, wx, wy, wz] of a report state."""
    return np.concatenate([x12[9:12], euler_to_quaternion(*x12[6:9]), x12[0:6]])


def weight_B(x12):
    phi, theta = x12[6], x12[7]
    return MASS * G * np.array([-np.sin(theta), np.sin(phi) * np.cos(theta), np.cos(phi) * np.cos(theta)])


def random_report_state(rng):
    x = np.empty(12)
    x[0:3] = rng.uniform(-60, 60, 3)          # m/s
    x[3:6] = rng.uniform(-0.5, 0.5, 3)        # rad/s
    x[6:9] = rng.uniform([-1.2, -1.2, -3.0], [1.2, 1.2, 3.0])   # rad, away from θ = ±90°
    x[9:12] = rng.uniform(-100, 100, 3)       # m
    return x


def random_controls(rng):
    return np.concatenate([rng.choice([-1, 1]) * rng.uniform(0.03, 0.4, 1), rng.uniform(-0.2, 0.2, 3)])


@pytest.fixture(scope="module")
def report_model():
    return rotorlab.load("simple-helicopter-report")


def variant(**load_changes):
    data = yaml.safe_load(preset_path("simple-helicopter-report").read_text(encoding="utf-8"))
    data["loads"][0].update(load_changes)
    return spec_from_dict(data, "variant")


@pytest.fixture(scope="module")
def newton_euler_model():
    return rotorlab.build_model(variant(rotational_equations="newton_euler"))


@pytest.fixture(scope="module")
def pipeline(report_model, tmp_path_factory):
    with pytest.warns(RotorlabWarning, match="diverged"):
        return rh.report_pipeline(report_model, out_dir=tmp_path_factory.mktemp("report"))


# ---------------------------------------------------------------------------- the load model
def test_load_forces_and_moments_equal_the_report_formulas(report_model, newton_euler_model, rng):
    """Force = (X, Y, Z) of eqs. (5)-(7) (+ the engine's weight); moment = J ω̇_report + ω × J ω
    (default) or (Mx, My, Mz) of eqs. (8)-(10) (newton_euler)."""
    J = np.array([[IXX, 0, -IXZ], [0, IYY, 0], [-IXZ, 0, IZZ]])
    for _ in range(20):
        x12, uc = random_report_state(rng), random_controls(rng)
        F, M, w_dot = report_forces_moments(x12, uc)
        w = x12[3:6]
        force, moment = report_model.applied_wrenches(0.0, model_state(x12), uc)["helicopter"]
        np.testing.assert_allclose(force - weight_B(x12), F, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(moment, J @ w_dot + np.cross(w, J @ w), rtol=1e-12, atol=1e-9)
        force, moment = newton_euler_model.applied_wrenches(0.0, model_state(x12), uc)["helicopter"]
        np.testing.assert_allclose(force - weight_B(x12), F, rtol=1e-12, atol=1e-9)
        np.testing.assert_allclose(moment, M, rtol=1e-12, atol=1e-12)


def test_total_equations_are_the_reports_12_state_equations(report_model, rng):
    """model.state_derivative (quaternion states) = the report's eqs. (11)-(22): body accelerations
    and ṗ_W directly, the quaternion rate as the derivative of q(φ, θ, ψ) along the report's Euler rates."""
    f12 = rh.euler_state_function(report_model)
    for _ in range(20):
        x12, uc = random_report_state(rng), random_controls(rng)
        ref = report_rhs(x12, uc)
        xdot = report_model.state_derivative(0.0, model_state(x12), uc)
        np.testing.assert_allclose(xdot[7:13], ref[0:6], rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(xdot[0:3], ref[9:12], rtol=1e-12, atol=1e-10)
        h = 1e-6
        dq = (euler_to_quaternion(*(x12[6:9] + h * ref[6:9])) - euler_to_quaternion(*(x12[6:9] - h * ref[6:9]))) / (2 * h)
        np.testing.assert_allclose(xdot[3:7], dq, atol=1e-8)      # central difference, O(h²) ≈ 1e-12 + rounding 1e-10
        pvec = report_model.default_parameters()
        np.testing.assert_allclose(np.asarray(f12(x12, uc, pvec)).ravel(), ref, rtol=1e-10, atol=1e-10)


def test_newton_euler_variant_differs_from_the_reports_rotational_equations(newton_euler_model, rng):
    """With (Mx, My, Mz) as physical moments the body follows J ω̇ = M − ω × Jω, not eqs. (14)-(16)."""
    J = np.array([[IXX, 0, -IXZ], [0, IYY, 0], [-IXZ, 0, IZZ]])
    x12, uc = random_report_state(rng), random_controls(rng)
    _, M, w_dot_report = report_forces_moments(x12, uc)
    w = x12[3:6]
    w_dot = newton_euler_model.state_derivative(0.0, model_state(x12), uc)[10:13]
    np.testing.assert_allclose(w_dot, np.linalg.solve(J, M - np.cross(w, J @ w)), rtol=1e-10, atol=1e-12)
    assert np.max(np.abs(w_dot - w_dot_report)) > 1e-3


# ---------------------------------------------------------------------------- the report's defects
def test_no_lift_in_hover_lift_scales_with_body_airspeed_squared(report_model, rng):
    """Defect: L ∝ V² of the body (eq. (3)), so at rest the aerodynamic force is zero for any
    collective and the body falls at g; doubling the airspeed quadruples the force."""
    for collective in (0.05, 0.3, 0.6):
        uc = [collective, 0.1, -0.1, 0.05]
        x12 = np.zeros(12)
        x12[3:6] = rng.uniform(-0.2, 0.2, 3)            # any rotation, no translation
        force, _ = report_model.applied_wrenches(0.0, model_state(x12), uc)["helicopter"]
        assert np.max(np.abs(force - weight_B(x12))) < 1e-10       # V = 1e-6: L ~ 1e-13 N
        at_rest = report_model.state_derivative(0.0, model_state(np.zeros(12)), uc)
        assert at_rest[9] == pytest.approx(G, rel=1e-12)        # ẇ = g: no hover possible
    x12 = np.zeros(12)
    x12[2] = -10.0                                              # climbing through the disc
    uc = [0.2, 0.0, 0.0, 0.0]
    f1 = report_model.applied_wrenches(0.0, model_state(x12), uc)["helicopter"][0] - weight_B(x12)
    x12[2] = -20.0
    f2 = report_model.applied_wrenches(0.0, model_state(x12), uc)["helicopter"][0] - weight_B(x12)
    assert f2[2] / f1[2] == pytest.approx(4.0, rel=1e-6)


def test_falls_to_the_closed_form_terminal_speed_in_the_report_hover_case(report_model):
    """The report's "hover case" (collective 5°, other inputs 0) from rest is a vertical fall with
    ẇ = g − k w², k = 2 C_l C ½ρ sin θ_col / m: w(t) = √(g/k) tanh(√(gk) t), z(t) = ln cosh(√(gk) t)/k."""
    collective = math.radians(5.0)
    res = report_model.simulate(100.0, dt=0.01, inputs={"collective": collective, "cyclic_lat": 0.0,
                                                        "cyclic_lon": 0.0, "yaw_pitch": 0.0})
    k = 2 * CL * CHORD * 0.5 * RHO * math.sin(collective) / MASS
    s = math.sqrt(G * k)
    t = res.time
    # tolerance: ε = 1e-6 m/s in V changes w by ~1e-6 relative; RK4 error at dt = 0.01 s is ~1e-10
    np.testing.assert_allclose(res["base.vz"], math.sqrt(G / k) * np.tanh(s * t), rtol=1e-5, atol=1e-6)
    np.testing.assert_allclose(res["base.z"], np.log(np.cosh(s * t)) / k, rtol=1e-5, atol=1e-6)
    assert np.max(np.abs(res["base.wx"])) == 0 and np.max(np.abs(res["base.roll"])) == 0
    assert math.sqrt(G / k) == pytest.approx(303.12, abs=0.01)          # m/s, "hover"


def test_zero_collective_is_rejected_with_an_error_naming_the_input(report_model):
    with pytest.raises(SpecError, match=r"input 'collective' = 0 rad.*divide by the collective"):
        rh.check_report_inputs(report_model, {"collective": 0.0})
    with pytest.raises(SpecError, match=r"input 'collective' = 0 rad at t = 10 s"):
        rh.check_report_inputs(report_model, {"collective": lambda t: 0.1 - 0.01 * t}, times=np.arange(0, 20, 0.5))
    with pytest.raises(SpecError, match=r"input 'collective'"):
        rh.simulate_report(report_model, 1.0, inputs=[0.0, 0.1, 0.1, 0.1])
    # the description's defaults (the report's simulation inputs) pass
    U = rh.check_report_inputs(report_model)
    np.testing.assert_allclose(U[0], rh.REPORT_SIMULATION_INPUT, rtol=1e-15)
    # a numeric collective below min_abs_collective is rejected when the description is read
    with pytest.raises(SpecError, match=r"collective = 0.0 rad.*min_abs_collective"):
        variant(collective=0.0)


def test_plain_simulate_with_zero_collective_stops_at_the_first_step_with_a_clear_message(report_model):
    """Without the check, 0/0 in eqs. (14)-(16) makes the state NaN in the first step; the engine's
    divergence check stops there and names the states (not a silent NaN history)."""
    with pytest.warns(RotorlabWarning, match="non-finite"):
        res = report_model.simulate(1.0, dt=0.01, inputs={"collective": 0.0})
    assert not res.success
    assert res.message.startswith("state became non-finite at t = 0.01 s (")
    assert len(res) == 1 and np.all(np.isfinite(res.states))


# ---------------------------------------------------------------------------- linearization and pipeline
def test_jacobians_equal_finite_differences_of_the_report_equations(report_model):
    """A, B (exact graph derivatives, Euler-angle states) at the report's point, eq. (23), against
    central differences of the independent 12-state transcription (h = 1e-6: truncation ~1e-12,
    rounding ~1e-16·|f|/h ≈ 1e-9) and against its complex-step derivatives (exact to rounding)."""
    jac = rh.report_jacobians(report_model)
    x0, u0 = rh.REPORT_OPERATING_STATE, rh.REPORT_OPERATING_INPUT
    h = 1e-6
    A_fd = np.column_stack([(report_rhs(x0 + h * e, u0) - report_rhs(x0 - h * e, u0)) / (2 * h) for e in np.eye(12)])
    B_fd = np.column_stack([(report_rhs(x0, u0 + h * e) - report_rhs(x0, u0 - h * e)) / (2 * h) for e in np.eye(4)])
    np.testing.assert_allclose(jac["A"], A_fd, rtol=1e-6, atol=1e-8)
    np.testing.assert_allclose(jac["B"], B_fd, rtol=1e-6, atol=1e-8)
    hc = 1e-30
    A_cs = np.column_stack([report_rhs(x0 + 1j * hc * e, u0).imag / hc for e in np.eye(12)])
    B_cs = np.column_stack([report_rhs(x0 + 0j, u0 + 1j * hc * e).imag / hc for e in np.eye(4)])
    np.testing.assert_allclose(jac["A"], A_cs, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(jac["B"], B_cs, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(jac["xdot12"], report_rhs(x0, u0), rtol=1e-12, atol=1e-14)
    assert jac["xdot12"][2] == pytest.approx(9.809, abs=1e-3)       # not an equilibrium: falling at ~g
    # the 13-state (quaternion) Jacobian against central differences of model.state_derivative
    x13, uf = jac["x"], jac["u"]
    Aq_fd = np.column_stack([(report_model.state_derivative(0, x13 + h * e, uf)
                              - report_model.state_derivative(0, x13 - h * e, uf)) / (2 * h) for e in np.eye(13)])
    np.testing.assert_allclose(jac["A_quaternion"], Aq_fd, rtol=1e-6, atol=1e-8)


def test_pipeline_verdicts_unstable_and_controllable(pipeline):
    """The report concludes "stable" and "controllable". Its own test all(Re λ < 0) fails: x, y, z and
    ψ enter no equation (four λ = 0) and the rotational block has Re λ = 0.0234 and 0.0069 ± 0.0155j
    [1/s]; rank ctrb(A, B) = 12 (PBH at every eigenvalue agrees)."""
    eig = pipeline.eigenvalues
    assert not pipeline.stable and pipeline.stability_verdict == "The system is unstable."
    assert pipeline.max_real_part > 0          # the measured roots: test_regression_guard_report_pipeline_eigenvalues
    assert np.sum(np.abs(eig) < 1e-12) == 4
    assert pipeline.controllability_rank == 12 and pipeline.controllable and pipeline.pbh_min_rank == 12
    assert pipeline.controllability_verdict == "The system is controllable."
    # the rotational block (rows/columns p, q, r) alone carries the unstable roots
    rot = np.linalg.eigvals(pipeline.A[3:6, 3:6])
    assert np.max(rot.real) == pytest.approx(pipeline.max_real_part, rel=1e-9)


def test_pipeline_simulation_follows_the_report_equations_then_diverges_at_173_s(pipeline):
    """The 500 s run (x0 = 0, u = (5°, 4°, 8°, 5°)) agrees with the transcription integrated by scipy
    (DOP853, rtol 1e-10) until it blows up in finite time at t ≈ 173.4 s: with w < 0 the lift −T
    (∝ V²) along −z has no drag to oppose it (eq. (7)), ẇ ≈ −k w²; the engine stops with a message."""
    res = pipeline.simulation
    assert not res.success and "diverged" in res.message
    assert 173.2 < res.time[-1] < 173.5
    u = rh.REPORT_SIMULATION_INPUT
    ref = solve_ivp(lambda t, x: report_rhs(x, u), (0, 150), np.zeros(12), method="DOP853", rtol=1e-10,
                    atol=1e-10, dense_output=True)
    hist = rh._euler_history(res)
    for t in (50.0, 100.0, 150.0):
        i = int(round(t / 0.01))
        assert res.time[i] == pytest.approx(t)
        # tolerance: RK4 (dt = 0.01 s) global error ~1e-9, amplified by exp(0.023 t) < 40
        np.testing.assert_allclose(hist[i], ref.sol(t), rtol=1e-5, atol=1e-5)
    # qualitative features: falls first (w > 0, z grows), then rolls past 90° and climbs away
    assert hist[int(30 / 0.01), 2] > 200 and hist[int(150 / 0.01), 6] > math.pi / 2
    assert hist[int(170 / 0.01), 2] < -2000                      # w ≈ −2760 m/s at 170 s
    for key in ("simulation", "states_plot", "trajectory_plot", "summary", "states_before_divergence_plot"):
        assert pipeline.files[key].is_file()
    assert pipeline.summary()["simulation"]["success"] is False


# --------------------------------------------------------------------- regression guards
# Numbers measured from the model's own output and pinned (docs/testing.md): a change means "look",
# not necessarily "bug".
@pytest.mark.regression_guard
def test_regression_guard_report_pipeline_eigenvalues(pipeline):
    """The report model's unstable rotational roots, Re λ = 0.023389 and 0.0068863 ± 0.0155j [1/s]."""
    assert pipeline.max_real_part == pytest.approx(0.023389, abs=1e-6)
    assert np.min(np.abs(pipeline.eigenvalues - (0.0068863 + 0.0155j))) < 1e-4
