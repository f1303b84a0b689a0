"""The ``intermeshing-quadrotor`` presets (seed 000): the paper's equations (22), (15)-(16), (26)-(27)
in the engine, hover trim, the control mixing of eqs. (31)-(34), gyroscopic teeter response, and
blade-resolved against disc mode (docs/intermeshing-quadrotor.md explains the physics).

Conventions: NED, body rates (p, q, r) = (wx, wy, wz); rotors 1 front left, 2 front right, 3 rear
left, 4 rear right; shafts inclined 12° outward (left rotors about −x, right about +x); rotors 1, 4
turn about +z of their shaft (clockwise seen from above, s = +1), rotors 2, 3 about −z (s = −1).
Rotor frame r_i = shaft · Rz(s ψ) · Rx(β): x the teeter axis, the blades along ±y.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import rotorlab
from rotorlab.analysis import TrimTarget, trim
from rotorlab.control import rate_feedback_gains
from rotorlab.sim.inputs import inputs_from_csv
from rotorlab.spec import spec_from_dict
from rotorlab.studies.intermeshing import INTERMESHING_RATE_LOOPS
from rotorlab.vehicles import load_preset

NAME, DISC = "intermeshing-quadrotor", "intermeshing-quadrotor-disc"
CHANNELS = ["aileron", "elevator", "rudder", "pitch"]
HUBS = np.array([[0.42, -0.10, -0.20], [0.42, 0.10, -0.20], [-0.42, -0.10, -0.20], [-0.42, 0.10, -0.20]])
TILT = np.radians([-12.0, 12.0, -12.0, 12.0])
SENSE = np.array([1, -1, -1, 1])
# eqs. (31)-(34): rows rotors 1-4, columns aileron, elevator, rudder, pitch
MIXING = np.array([[1, 1, -1, 1], [-1, 1, 1, 1], [1, -1, 1, 1], [-1, -1, -1, 1]])


def Rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def quat_matrix(q):
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def skew(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


@pytest.fixture(scope="module")
def blade():
    return rotorlab.load(NAME)


@pytest.fixture(scope="module")
def disc():
    return rotorlab.load(DISC)


@pytest.fixture(scope="module")
def par(blade):
    return dict(zip(blade.parameter_names, blade.default_parameters()))


@pytest.fixture(scope="module")
def hover(blade):
    return trim(blade, TrimTarget(), free_inputs=CHANNELS, x_guess={"base.z": -10.0})


@pytest.fixture(scope="module")
def hover_disc(disc):
    return trim(disc, TrimTarget(), free_inputs=CHANNELS, x_guess={"base.z": -10.0})


def random_state(model, rng):
    x = model.default_state()
    n = model.state_names
    q = rng.standard_normal(4)
    x[n.index("base.qw"): n.index("base.qw") + 4] = q / np.linalg.norm(q)
    for k in range(1, 5):
        x[n.index(f"hub{k}.flap")] = rng.uniform(-0.3, 0.3)
        x[n.index(f"hub{k}.azimuth")] = rng.uniform(0, 2 * math.pi)
        x[n.index(f"hub{k}.flap_rate")] = rng.uniform(-5, 5)
    for c in ("vx", "vy", "vz"):
        x[n.index(f"base.{c}")] = rng.uniform(-3, 3)
    for c in ("wx", "wy", "wz"):
        x[n.index(f"base.{c}")] = rng.uniform(-2, 2)
    return x


def rotor_angles(model, x):
    n = model.state_names
    return ([x[n.index(f"hub{k}.azimuth")] for k in range(1, 5)], [x[n.index(f"hub{k}.flap")] for k in range(1, 5)],
            [x[n.index(f"hub{k}.flap_rate")] for k in range(1, 5)])


def C_rB(k, psi, beta):
    """C_{r_i B}: components in B -> rotor axes, built from the layout (not from the model)."""
    return (Rx(TILT[k]) @ Rz(SENSE[k] * psi) @ Rx(beta)).T


# ------------------------------------------------------------------ the paper's equations
def test_velocity_transformation_has_the_structure_of_eq_22(blade, rng):
    """H_S and H_S̄ of the engine equal eq. (22) built independently from eqs. (17)-(21) at random
    states: identity blocks of the fuselage, C_riB and −C_riB R̃_Bri in the rotor's V' rows, C_riB and
    E_x (its own flap column) in its Ω' rows; H_S̄ is zero except the spin of each rotor. The exact
    spin term is s_i Rx(β_i)ᵀ E_z Ω (the spin axis seen in the teetered rotor frame); the printed
    E_z Ω of eq. (22) equals it at β = 0, which is checked too."""
    omega = 188.49556
    for _ in range(4):
        x = random_state(blade, rng)
        psi, beta, _ = rotor_angles(blade, x)
        H_S, H_Sbar = blade.velocity_transformation(0.0, x)
        assert H_S.shape == (30, 10)
        E = np.zeros((30, 10))
        Ebar = np.zeros(30)
        E[0:6, 0:6] = np.eye(6)
        for k in range(4):
            C = C_rB(k, psi[k], beta[k])
            row = 6 * (k + 1)
            E[row:row + 3, 0:3] = C
            E[row:row + 3, 3:6] = -C @ skew(HUBS[k])
            E[row + 3:row + 6, 3:6] = C
            E[row + 3:row + 6, 6 + k] = [1.0, 0.0, 0.0]                  # E_x
            Ebar[row + 3:row + 6] = SENSE[k] * Rx(beta[k]).T @ [0, 0, omega]
        np.testing.assert_allclose(H_S, E, rtol=0, atol=1e-12)
        np.testing.assert_allclose(H_Sbar, Ebar, rtol=0, atol=1e-10)
    # at zero teeter the printed E_z Ω of eq. (22) is exact
    x = random_state(blade, rng)
    for k in range(1, 5):
        x[blade.state_names.index(f"hub{k}.flap")] = 0.0
    _, H_Sbar = blade.velocity_transformation(0.0, x)
    for k in range(4):
        np.testing.assert_allclose(H_Sbar[6 * (k + 1) + 3: 6 * (k + 2)], [0, 0, SENSE[k] * omega], atol=1e-10)


def test_mass_matrix_and_body_forces_are_eqs_15_and_16(blade, par, rng):
    """m^H = diag(M_B I, J_B, M_r I, J_r, …) (eq. 15) and f^H = [F' − M Ω̃' V'; N' − Ω̃' J Ω'] per
    body (eq. 16, with the Euler term Ω̃' J Ω' of eq. 11) with F', N' the applied wrenches. Without
    air (ρ = 0) the applied wrenches are exactly eqs. (26)-(27): weight C_OBᵀ[0, 0, m g] on every
    body, the teeter spring-damper [−k β − c β̇, 0, 0] on each rotor and Σ C_Bri [k β + c β̇, 0, 0] on
    the fuselage."""
    M_B, M_r, g = par["m_fuselage"], par["m_rotor"], par["g"]
    J_B = np.diag([0.04797, 0.35325, 0.34497])
    J_r = np.diag([par["Ixx_rotor"], par["Iyy_rotor"], par["Izz_rotor"]])
    masses, inertias = [M_B] + [M_r] * 4, [J_B] + [J_r] * 4
    k_r, c_r = par["k_r"], par["c_r"]
    for _ in range(3):
        x = random_state(blade, rng)
        u = blade.default_input() + np.r_[0.0, 0.02 * rng.standard_normal(4)]
        m_H, f_H = blade.unconstrained_equations(0.0, x, u)
        expected_m = np.zeros((30, 30))
        for i, (m, J) in enumerate(zip(masses, inertias)):
            expected_m[6 * i:6 * i + 3, 6 * i:6 * i + 3] = m * np.eye(3)
            expected_m[6 * i + 3:6 * i + 6, 6 * i + 3:6 * i + 6] = J
        np.testing.assert_allclose(m_H, expected_m, rtol=0, atol=1e-15)
        H = blade.body_velocities(0.0, x, u)
        wrenches = blade.applied_wrenches(0.0, x, u)
        for i, name in enumerate(blade.body_names):
            V, W = H[6 * i:6 * i + 3], H[6 * i + 3:6 * i + 6]
            F, N = wrenches[name]
            np.testing.assert_allclose(f_H[6 * i:6 * i + 3], F - masses[i] * np.cross(W, V), atol=1e-10)
            np.testing.assert_allclose(f_H[6 * i + 3:6 * i + 6], N - np.cross(W, inertias[i] @ W), atol=1e-10)
        # eqs. (26)-(27) without aerodynamics
        w0 = blade.applied_wrenches(0.0, x, u, p={"rho": 0.0})
        n = blade.state_names
        C_OB = quat_matrix(x[n.index("base.qw"):n.index("base.qw") + 4])
        psi, beta, dbeta = rotor_angles(blade, x)
        N_B = np.zeros(3)
        for k in range(4):
            C = C_rB(k, psi[k], beta[k])
            spring = k_r * beta[k] + c_r * dbeta[k]
            F_r, N_r = w0[f"rotor{k + 1}"]
            np.testing.assert_allclose(F_r, (C_OB @ C.T).T @ [0, 0, M_r * g], atol=1e-12)
            np.testing.assert_allclose(N_r, [-spring, 0, 0], atol=1e-12)
            N_B += C.T @ [spring, 0, 0]
        F_B, N_Bm = w0["fuselage"]
        np.testing.assert_allclose(F_B, C_OB.T @ [0, 0, M_B * g], atol=1e-12)
        np.testing.assert_allclose(N_Bm, N_B, atol=1e-12)


# ----------------------------------------------------------------------------- hover trim
def hover_collective_closed_form(par, weight, rotor):
    """Collective of an untwisted rotor in hover from momentum theory and linear blade-element
    theory: C_T = (σa/2)[θ(1 − r_0³)/3 − λ(1 − r_0²)/2], λ = √(C_T/2), thrust W/(4 cos 12°) per rotor."""
    rotor = rotor.with_values(par.__getitem__)          # the lift slope is a parameter of the preset
    R, c, a, r0 = rotor.radius, rotor.chord, rotor.airfoil.lift_slope, rotor.root_cutout
    omega = 188.49556
    T = weight / (4 * math.cos(math.radians(12.0)))
    ct = T / (par["rho"] * math.pi * R**2 * (omega * R) ** 2)
    sigma = rotor.blades * c / (math.pi * R)
    lam = math.sqrt(ct / 2)
    return (2 * ct / (sigma * a) + lam * (1 - r0**2) / 2) * 3 / (1 - r0**3), T, lam


def test_blade_resolved_hover_is_an_equilibrium_at_every_rotor_azimuth(blade, par, hover):
    """Hover trim of the blade-resolved model: ẋ = 0 to 1e-9 (measured 5e-15) with the pilot channels
    aileron, elevator, rudder at 0, level attitude and zero teeter; in hover a teetering rotor at
    β = 0 spins about a principal axis in axisymmetric inflow, so its loads do not depend on azimuth
    and ẋ stays 0 at random azimuths (a true equilibrium, not only a rotor average). The collective
    (7.07°) is within 2 % of momentum + linear blade-element theory (the quadrature keeps the exact
    inflow angle and the profile drag, which the closed form leaves out)."""
    assert hover.success and hover.residual_norm < 1e-9
    v = hover.values
    for name in ("aileron", "elevator", "rudder", "base.roll", "base.pitch", *(f"hub{k}.flap" for k in range(1, 5))):
        assert abs(v[name]) < 1e-9
    rng = np.random.default_rng(3)
    for _ in range(3):
        x = hover.x.copy()
        for k in range(1, 5):
            x[blade.state_names.index(f"hub{k}.azimuth")] = rng.uniform(0, 2 * math.pi)
        assert np.abs(blade.state_derivative(0.0, x, hover.u)[blade.nq:]).max() < 1e-9
    theta = par["theta_trim"] + par["servo_scale"] * v["pitch"]
    rotor = load_preset(NAME).loads[0].rotor
    theta_cf, _, _ = hover_collective_closed_form(par, 6.4 * par["g"], rotor)
    assert theta == pytest.approx(theta_cf, rel=0.02)
    assert 0.10 < theta < 0.14


def test_yaw_torques_of_the_counter_rotating_rotors_cancel_in_hover(blade, par, hover):
    """In symmetric hover each rotor's aerodynamic torque about its shaft is about 0.53 N m (within
    5 % of blade-element theory Q = N_b ½ρcΩ²R⁴[C_D(1 − r_0⁴)/4 + aλ(θ(1 − r_0³)/3 − λ(1 − r_0²)/2)],
    eq. (25) for untwisted blades), opposing each rotor's spin (rotors 1, 4 about +z, 2, 3 about −z),
    and the fuselage has no yaw acceleration: the pairs cancel."""
    w = blade.applied_wrenches(0.0, hover.x, hover.u)
    rotor = load_preset(NAME).loads[0].rotor
    theta = par["theta_trim"] + v_pitch(hover)
    _, _, lam = hover_collective_closed_form(par, 6.4 * par["g"], rotor)
    rotor = rotor.with_values(par.__getitem__)          # the lift slope is a parameter of the preset
    R, c, a, r0 = rotor.radius, rotor.chord, rotor.airfoil.lift_slope, rotor.root_cutout
    omega = 188.49556
    Q = 2 * 0.5 * par["rho"] * c * omega**2 * R**4 * (rotor.airfoil.cd0 * (1 - r0**4) / 4
                                                      + a * lam * (theta * (1 - r0**3) / 3 - lam * (1 - r0**2) / 2))
    torques = np.array([w[f"rotor{k}"][1][2] for k in range(1, 5)])     # about each rotor's z
    np.testing.assert_allclose(-SENSE * torques, Q, rtol=0.05)
    assert abs(torques.sum()) < 1e-12 * Q
    xd = blade.state_derivative(0.0, hover.x, hover.u)
    assert abs(xd[blade.state_names.index("base.wz")]) < 1e-12


def v_pitch(result):
    return result.values["pitch"]


# ------------------------------------------------------------------------- control mixing
@pytest.mark.parametrize("mode", ["blade", "disc"])
def test_pilot_channels_move_their_own_axis_first(mode, blade, disc, hover, hover_disc):
    """From hover, a 0.01 rad step on one channel of eqs. (31)-(34), feedback off: Pitch accelerates
    the vehicle up (−z) with no angular acceleration; Aileron rolls right (ṗ > 0), Elevator pitches
    nose up (q̇ > 0), Rudder yaws nose right (ṙ > 0), each with the other two angular accelerations
    below 1e-9 of its own (the layout is symmetric: the off-axis moments cancel exactly)."""
    model, op = (blade, hover) if mode == "blade" else (disc, hover_disc)
    n = model.state_names
    idx = [n.index(f"base.{c}") for c in ("wx", "wy", "wz")]
    for j, ch in enumerate(CHANNELS):
        u = op.u.copy()
        u[model.input_names.index(ch)] += 0.01
        xd = model.state_derivative(0.0, op.x, u)
        wdot = xd[idx]
        if ch == "pitch":
            assert xd[n.index("base.vz")] < -0.5
            assert np.abs(wdot).max() < 1e-9
            assert abs(xd[n.index("base.vx")]) < 1e-9 and abs(xd[n.index("base.vy")]) < 1e-9
        else:
            assert wdot[j] > 0.5
            others = np.delete(wdot, j)
            assert np.abs(others).max() < 1e-9 * wdot[j]


def test_mixing_feeds_the_collectives_of_eqs_31_to_34(disc, par):
    """The derived collectives are θ_ri = θ_trim + servo_scale u_ri with u_r = mixing · (A, E, R, P),
    eqs. (31)-(34): each rotor alone, driven through the flight control block by random pilot
    channels, gives the same force as the rotor driven by the collective computed here."""
    spec = load_preset(DISC)
    assert [ld.collective for ld in spec.loads] == ["theta_r1", "theta_r2", "theta_r3", "theta_r4"]
    d = spec.model_dump(mode="json", exclude_none=True)
    x = disc.make_state({"base.z": -10.0})
    rng = np.random.default_rng(5)
    pilot = 0.02 * rng.standard_normal(4)
    # a single-rotor copy per rotor gives that rotor's thrust as a function of the channels
    for k in range(4):
        dk = {**d, "loads": [d["loads"][k]], "name": f"iq-rotor{k + 1}"}
        mk = rotorlab.build_model(spec_from_dict(dk))
        u = mk.default_input()
        for j, ch in enumerate(CHANNELS):
            u[mk.input_names.index(ch)] = pilot[j]
        theta_expected = par["theta_trim"] + par["servo_scale"] * MIXING[k] @ pilot
        # the same rotor driven directly by its collective (the derived signal replaced by a constant)
        dd = {**dk, "derived": [e if e["name"] != f"theta_r{k + 1}" else
                                {"name": e["name"], "offset": float(theta_expected)} for e in d["derived"]]}
        md = rotorlab.build_model(spec_from_dict(dd))
        Fa = mk.applied_wrenches(0.0, x, u)["fuselage"][0]
        Fb = md.applied_wrenches(0.0, x, u)["fuselage"][0]
        np.testing.assert_allclose(Fa, Fb, rtol=1e-12, atol=1e-12)


# ------------------------------------------------------------------ gyroscopic teeter response
def rate_rig(rate_axis, rate):
    """The blade-resolved preset with the fuselage turning at a constant rate about its own
    ``rate_axis`` through hub 1 (a prescribed joint), all collectives θ_trim."""
    d = load_preset(NAME).model_dump(mode="json", exclude_none=True)
    d["joints"][0] = {"name": "base", "type": "prescribed", "parent": "world", "child": "fuselage",
                      "parent_point": [0, 0, -20.0], "child_point": "hub1",
                      "motions": [{"kind": "rotation", "axis": rate_axis, "coordinate": "angle",
                                   "signal": {"type": "ramp", "rate": rate}}]}
    d["derived"] = [{"name": f"theta_r{k}", "offset": "theta_trim"} for k in range(1, 5)]
    d["simulation"]["initial_state"] = {}
    d["simulation"]["plot"] = []            # the free joint's channels are gone
    return rotorlab.build_model(spec_from_dict(d))


def teeter_response(k, w_B, par, aero_damping=0.0):
    """Steady teeter β(ψ) = Re[B e^{iψ'}] of rotor k (ψ' = s ψ its rotation about +z_S) for a constant
    body rate w_B, from Euler's equation about the teeter axis linearised in β and the rates:

        I_x β̈ + (c + C_a) β̇ + [k + (I_z − I_y) Ω'²] β = −b [I_x s Ω + (I_z − I_y) Ω'] − C_a a,
        a = p cos ψ' + q sin ψ',  b = −p sin ψ' + q cos ψ',  Ω' = s Ω + r

    ((p, q, r) the shaft-frame rate; a the rate about the teeter axis, b about the span; C_a the
    aerodynamic damping of the rotor's rotation about the teeter axis). Returns B."""
    Ix, Iy, Iz = par["Ixx_rotor"], par["Iyy_rotor"], par["Izz_rotor"]
    omega, s = 188.49556, SENSE[k]
    p, q, r = Rx(TILT[k]).T @ w_B
    Om = s * omega + r
    G = Ix * s * omega + (Iz - Iy) * Om
    K = par["k_r"] + (Iz - Iy) * Om**2
    P = p - 1j * q
    wf = s * omega
    return (-1j * G - aero_damping) * P / (K - Ix * wf**2 + 1j * (par["c_r"] + aero_damping) * wf)


@pytest.mark.parametrize("axis,rate", [("x", 0.1), ("y", 0.1)])
def test_teeter_under_a_constant_body_rate_matches_the_gyroscopic_spring_response(axis, rate, par):
    """Without air (ρ = 0): started on the analytic steady teeter orbit, every rotor (both senses,
    both tilts) stays on it for 0.1 s (3 revolutions) to 1 % of its amplitude. The 1/rev forcing is
    the gyroscopic moment 2 I Ω × rate of the spinning rotor; near the 1/rev resonance the spring k_r
    sets the amplitude (≈ 0.17 rad per rad/s), so a wrong forcing or stiffness would show as a beat
    at |ν − 1| Ω ≈ 5 rad/s. Near resonance the neglected softening of the centrifugal stiffness,
    (I_z − I_y) Ω² (sin β cos β − β) ≈ −(2/3) β³ I Ω², is amplified by I Ω²/|K − I_x Ω² + i c Ω| ≈ 16,
    i.e. an amplitude error ≈ 11 β²: the rate is kept at 0.1 rad/s (β ≈ 0.02 rad, 0.4 %); the
    O(rate²) terms are 1e-5 (measured error 0.11 %; at 0.3 rad/s, β = 0.05, 1 %)."""
    model = rate_rig(axis, rate)
    w_B = np.array([rate if axis == "x" else 0.0, rate if axis == "y" else 0.0, 0.0])
    x0 = model.default_state()
    n = model.state_names
    Bs = []
    for k in range(4):
        B = teeter_response(k, w_B, par)
        psi0 = x0[n.index(f"hub{k + 1}.azimuth")]
        e = np.exp(1j * SENSE[k] * psi0)
        x0[n.index(f"hub{k + 1}.flap")] = (B * e).real
        x0[n.index(f"hub{k + 1}.flap_rate")] = (1j * SENSE[k] * 188.49556 * B * e).real
        Bs.append(B)
    res = model.simulate(0.1, dt=5e-5, x0=x0, p={"rho": 0.0}, compiled=False, output_dt=1e-3)
    t = res.time
    for k in range(4):
        psi = np.asarray(res[f"hub{k + 1}.azimuth"])
        expected = (Bs[k] * np.exp(1j * SENSE[k] * psi)).real
        assert 0.01 < abs(Bs[k]) < 0.03
        assert np.abs(np.asarray(res[f"hub{k + 1}.flap"]) - expected).max() < 0.01 * abs(Bs[k]), k
    assert t[-1] == pytest.approx(0.1)


def test_teeter_with_aerodynamic_damping_matches_lock_theory(par):
    """With air, rotor 1 (its hub on the rotation axis, so no hub velocity) under a roll rate of
    0.3 rad/s: the blades damp the rotor's rotation about the teeter axis with
    C_a = ρ c a Ω R⁴(1 − r_0⁴)/4 (linear blade-element theory, two blades), which lowers the
    amplitude (0.052 → 0.012 rad) and turns the phase; started on that orbit the rotor stays within
    3 % of its amplitude over 0.1 s (measured 0.24 %). The tolerance covers what linear theory leaves
    out: the inflow angle (φ c_l / a ≈ 1-2 %) and the profile drag (C_D / a < 1 %)."""
    rotor = load_preset(NAME).loads[0].rotor.with_values(par.__getitem__)     # lift slope: a parameter
    R, c, a, r0 = rotor.radius, rotor.chord, rotor.airfoil.lift_slope, rotor.root_cutout
    C_a = par["rho"] * c * a * 188.49556 * R**4 * (1 - r0**4) / 4
    model = rate_rig("x", 0.3)
    w_B = np.array([0.3, 0.0, 0.0])
    B = teeter_response(0, w_B, par, aero_damping=C_a)
    B0 = teeter_response(0, w_B, par)
    assert abs(B) < 0.8 * abs(B0)                       # the air damps the near-resonant response
    x0 = model.default_state()
    n = model.state_names
    x0[n.index("hub1.flap")] = B.real
    x0[n.index("hub1.flap_rate")] = (1j * 188.49556 * B).real
    res = model.simulate(0.1, dt=5e-5, x0=x0, compiled=False, output_dt=1e-3)
    psi = np.asarray(res["hub1.azimuth"])
    expected = (B * np.exp(1j * psi)).real
    err = np.abs(np.asarray(res["hub1.flap"]) - expected).max()
    assert err < 0.03 * abs(B)


# -------------------------------------------------------------------------- blade vs disc
def test_blade_resolved_and_disc_modes_agree_on_hover_trim(blade, disc, par, hover, hover_disc):
    """Both modes trim hover level with zero differential channels; their collectives differ by
    9.6e-5 rad = 0.0055° (0.08 %, measured), inside the stated 0.5 %: the disc's blades flap independently and cone
    (β_0 ≈ γ(θ/8 − λ/6)/ν² ≈ 0.8°, an estimate, which the teetering rotor cannot) and its quasi-steady flapping has
    no 2/rev; the thrust is otherwise the same blade-element model with the same momentum inflow
    (integrated in closed form, second order in the small angles: 4.3e-5 rad of the 9.6e-5, see the
    next test)."""
    assert hover_disc.success and hover_disc.residual_norm < 1e-9
    tb = par["theta_trim"] + hover.values["pitch"]
    td = par["theta_trim"] + hover_disc.values["pitch"]
    assert td == pytest.approx(tb, rel=5e-3)
    for name in ("aileron", "elevator", "rudder", "base.roll", "base.pitch"):
        assert abs(hover_disc.values[name]) < 1e-9


def quadrature_disc_spec():
    """The disc preset with the rotors' blade-element integrals by quadrature (12 azimuth × 8 radial
    points, four flap/inflow steps) instead of ``integration: closed_form`` (one step)."""
    spec = load_preset(DISC)
    loads = [ld.model_copy(update={"integration": "quadrature", "radial_points": 8, "azimuth_points": 12,
                                   "flapping": ld.flapping.model_copy(update={"iterations": 4})})
             for ld in spec.loads]
    return spec.model_copy(update={"loads": loads})


@pytest.mark.equivalence
@pytest.mark.regression_guard           # besides comparing the two paths, it pins their measured numbers
def test_closed_form_and_quadrature_disc_rotors_agree(disc, hover_disc):
    """The preset's closed-form disc loads (second-order small-angle theory) against the same rotors
    by quadrature, measured (docs/intermeshing-quadrotor.md, "Disc mode"): hover collective
    9.63e-5 vs 5.35e-5 rad above θ_trim (4.3e-5 rad apart; thrust 16.04 N per rotor in both);
    L_p −17.625 vs −17.748, M_q −4.9775 vs −4.9970, N_r −0.52913 vs −0.52876 1/s; the control
    derivatives B_ωδ 0.3-0.4 % apart; over the 2 s aileron doublet of the stick record with the same
    gains (RK4, 10 ms) the body rates differ by at most 8.6e-4 rad/s (0.4 % of the 0.214 rad/s peak).
    Tolerances ≈ 3× the measured differences, at least 1e-3 1/s (the pins' resolution). L_p differs
    most (0.7 %); N_r only by 0.07 %, as the closed form counts the yaw rate over Ω as of order one
    (the blades' speed Ω + s r), keeping the profile and induced torque's change with r. The
    quadrature numbers are those the preset had before it switched (pinned)."""
    quad = rotorlab.build_model(quadrature_disc_spec())
    assert {ld.integration for ld in quad.spec.loads} == {"quadrature"}
    hover_quad = trim(quad, TrimTarget(), free_inputs=CHANNELS, x_guess={"base.z": -10.0})
    assert hover_quad.success and hover_quad.residual_norm < 1e-9
    p_cf, p_q = hover_disc.values["pitch"], hover_quad.values["pitch"]   # collective − θ_trim [rad]
    # regression guard: pinned from the model's own output (no independent estimate)
    assert p_cf == pytest.approx(9.626e-5, abs=1e-8) and p_q == pytest.approx(5.345e-5, abs=1e-8)
    assert abs(p_cf - p_q) < 1.3e-4                                  # measured 4.28e-5 rad
    d_cf, d_q = (rate_feedback_gains(m, h.operating_point, -20.0, loops=INTERMESHING_RATE_LOOPS) for m, h in ((disc, hover_disc), (quad, hover_quad)))
    # regression guard: pinned from the model's own output (no independent estimate)
    assert d_q.damping == pytest.approx({"K_pr": -17.748, "K_pp": -4.997, "K_py": -0.529}, abs=1e-3)
    measured = {"K_pr": 0.123, "K_pp": 0.0195, "K_py": 3.8e-4}       # |A_cf − A_quad| [1/s]
    for k, diff in measured.items():
        assert abs(d_cf.damping[k] - d_q.damping[k]) < max(3 * diff, 1e-3)
        assert d_cf.control[k] == pytest.approx(d_q.control[k], rel=1.2e-2)   # measured ≤ 0.39 %
    # the aileron doublet (1-2 s) flown by both with the closed form's gains
    sticks = inputs_from_csv(Path(__file__).resolve().parents[1] / "examples" / "data" / "intermeshing-sticks.csv",
                             disc.input_names)
    rates = {}
    for label, m, h in (("cf", disc, hover_disc), ("quad", quad, hover_quad)):
        res = m.simulate(2.0, dt=0.01, x0=h.x, inputs=sticks, p=d_cf.gains, output_dt=0.01, compiled=False)
        assert res.success
        rates[label] = np.column_stack([np.asarray(res[f"base.{c}"]) for c in ("wx", "wy", "wz")])
    assert np.abs(rates["cf"][:, 0]).max() == pytest.approx(0.2136, abs=1e-3)  # regression guard: pinned from the model's own output (no independent estimate)
    assert np.abs(rates["cf"] - rates["quad"]).max() < 3e-3                # measured 8.6e-4 rad/s


def test_four_gauss_points_per_blade_reproduce_eight_in_hover(blade, hover):
    """The preset's 4 radial Gauss points per blade (a speed choice, docs/presets.md) against the
    default 8: the hover trim collective differs by 2.2e-7 rad (measured); required below 1e-6 rad,
    with the differential channels still zero."""
    from rotorlab.model import Model
    spec = blade.spec
    loads = [ld.model_copy(update={"radial_points": 8}) if ld.type == "rotor_blade" else ld for ld in spec.loads]
    assert all(ld.radial_points == 4 for ld in spec.loads if ld.type == "rotor_blade")
    eight = Model(spec.model_copy(update={"loads": loads}))
    fine = trim(eight, TrimTarget(), free_inputs=CHANNELS, x_guess={"base.z": -10.0})
    assert fine.success
    assert abs(fine.values["pitch"] - hover.values["pitch"]) < 1e-6
    for name in ("aileron", "elevator", "rudder"):
        assert abs(fine.values[name]) < 1e-9
