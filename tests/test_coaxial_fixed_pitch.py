"""The coaxial-fixed-pitch preset against seed 001 (fixed-pitch coaxial helicopter, section III).

The paper's objects are rebuilt here with numpy from its printed formulas, independently of the
engine: the velocity transformation (21)-(22), the reduced mass matrix (23) with (27), and the
body-axis velocity of the mission unit (19) from differentiating the position constraint (16).
Geometry in rotorlab's NED body axes (docs/coaxial-fixed-pitch.md): R_AC = [0, 0, l],
R_BC = [x_shift, y_shift, -d], C_BA = Ry(tilt_pitch) Rx(tilt_roll), Ω'_BA in A axes.
"""

from __future__ import annotations

import numpy as np
import pytest

import rotorlab
from rotorlab.analysis.trim import TrimTarget, trim

PRESET = "coaxial-fixed-pitch"


@pytest.fixture(scope="module")
def model():
    return rotorlab.load(PRESET)


@pytest.fixture
def rng():
    return np.random.default_rng(1001)


# ------------------------------------------------------------------ the paper's formulas in numpy
def skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def quat_matrix(q):
    """R_WB of a Hamilton unit quaternion (w, x, y, z)."""
    w, x, y, z = q / np.linalg.norm(q)
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def expm_so3(w):
    """Rotation matrix exp(w̃) (Rodrigues)."""
    a = np.linalg.norm(w)
    if a < 1e-15:
        return np.eye(3)
    K = skew(w / a)
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K


class Config:
    """One configuration and motion of the two-body system, in the paper's symbols."""

    def __init__(self, model, x, u, p):
        s = dict(zip(model.state_names, x))
        ui = dict(zip(model.input_names, u))
        pi = dict(zip(model.parameter_names, p))
        self.l, self.d = pi["l"], pi["d"]
        self.M_A, self.M_B, self.J_A, self.J_B = pi["m_A"], pi["m_B"], pi["J_A"], pi["J_B"]
        self.R_OB = np.array([s["base.x"], s["base.y"], s["base.z"]])
        self.C_OB = quat_matrix(np.array([s["base.qw"], s["base.qx"], s["base.qy"], s["base.qz"]]))
        self.theta, self.phi = s["C.tilt_pitch"], s["C.tilt_roll"]
        self.shift = np.array([s["C.x_shift"], s["C.y_shift"]])
        self.theta_dot, self.phi_dot = ui["tilt_pitch_rate"], ui["tilt_roll_rate"]
        self.V_BC = np.array([ui["x_shift_rate"], ui["y_shift_rate"], 0.0])          # V'_BC, B axes
        self.V_OB = np.array([s["base.vx"], s["base.vy"], s["base.vz"]])
        self.W_OB = np.array([s["base.wx"], s["base.wy"], s["base.wz"]])
        self.C_BA = rot_y(self.theta) @ rot_x(self.phi)
        self.C_AB = self.C_BA.T
        self.C_OA = self.C_OB @ self.C_BA
        self.R_BC = np.array([*self.shift, -self.d])                                 # eq. (17)
        self.R_AC = np.array([0.0, 0.0, self.l])
        # Ω'_BA in A axes: Ω̃'_BA = C_ABᵀ... = C_BAᵀ dC_BA/dt for C_BA = Ry(θ) Rx(φ)
        self.W_BA = np.array([self.phi_dot, np.cos(self.phi) * self.theta_dot, -np.sin(self.phi) * self.theta_dot])

    def R_tilde(self):                                                               # eq. (27)
        return skew(self.R_AC) @ self.C_AB - self.C_AB @ skew(self.R_BC)

    def H_S(self, printed=False):                                                    # eq. (21)
        top_right = (skew(self.R_AC) @ self.C_AB - self.C_OB @ skew(self.R_BC) if printed else self.R_tilde())
        Z, I = np.zeros((3, 3)), np.eye(3)
        return np.block([[self.C_AB, top_right], [Z, self.C_AB], [I, Z], [Z, I]])

    def H_Sbar(self):                                                                # eq. (22)
        return np.concatenate([self.C_AB @ self.V_BC + skew(self.R_AC) @ self.W_BA, self.W_BA,
                               np.zeros(3), np.zeros(3)])

    def m_S(self):                                                                   # eq. (23)
        Rt = self.R_tilde()
        M_A, M_B = self.M_A * np.eye(3), self.M_B * np.eye(3)
        J_A, J_B = self.J_A * np.eye(3), self.J_B * np.eye(3)
        return np.block([[M_A + M_B, self.C_AB.T @ M_A @ Rt],
                         [Rt.T @ M_A @ self.C_AB, Rt.T @ M_A @ Rt + self.C_AB.T @ J_A @ self.C_AB + J_B]])

    def R_OA_after(self, h):
        """Position of A's centre of mass by eq. (16) after moving for h seconds at the current
        rates (body rates constant in body axes, mechanism rates constant)."""
        C_OB = self.C_OB @ expm_so3(self.W_OB * h)
        R_OB = self.R_OB + self.C_OB @ (expm_so3(self.W_OB * h / 2) @ self.V_OB) * h   # midpoint, O(h³)
        C_BA = rot_y(self.theta + self.theta_dot * h) @ rot_x(self.phi + self.phi_dot * h)
        R_BC = self.R_BC + self.V_BC * h
        return R_OB + C_OB @ R_BC - C_OB @ C_BA @ self.R_AC


def random_point(model, rng):
    """Random attitude, mechanism positions and rates, body velocities, joint distances and masses."""
    x = model.default_state()
    names = model.state_names
    q = rng.standard_normal(4)
    x[names.index("base.qw"):names.index("base.qw") + 4] = q / np.linalg.norm(q)
    x[names.index("base.x"):names.index("base.x") + 3] = rng.uniform(-5, 5, 3)
    for n in ("C.tilt_pitch", "C.tilt_roll"):
        x[names.index(n)] = rng.uniform(-0.5, 0.5)
    for n in ("C.x_shift", "C.y_shift"):
        x[names.index(n)] = rng.uniform(-0.2, 0.2)
    v0 = names.index("base.vx")
    x[v0:v0 + 3] = rng.uniform(-10, 10, 3)
    x[v0 + 3:v0 + 6] = rng.uniform(-2, 2, 3)
    u = model.default_input()
    for k, n in enumerate(model.input_names):
        if n != "rotor_speed":
            u[k] = rng.uniform(-1, 1)
    p = model.default_parameters()
    pn = model.parameter_names
    for n, lo, hi in (("l", 0.05, 0.9), ("d", 0.05, 0.9), ("m_A", 30, 120), ("m_B", 30, 120),
                      ("J_A", 10, 80), ("J_B", 10, 80)):
        p[pn.index(n)] = rng.uniform(lo, hi)
    return x, u, p


def engine_rows(model):
    """Row permutation taking the engine's H (bodies in model.body_names order) to the paper's
    H = [V'_OA; Ω'_OA; V'_OB; Ω'_OB] (eq. 12)."""
    block = {name: k for k, name in enumerate(model.body_names)}
    return np.concatenate([np.arange(6) + 6 * block["mission"], np.arange(6) + 6 * block["frame"]])


# ----------------------------------------------------------------------------------- the tests
def test_corrected_eq_19_is_the_derivative_of_the_position_constraint_16(model, rng):
    """V'_OA from a central difference of R_OA(t) by eq. (16), expressed in A axes, equals eq. (19)
    with C_AB R̃_BC (not the printed C_OB R̃_BC): the seed's typo, verified by derivation. The
    difference is O(h²) ≈ 1e-8 relative at h = 1e-4 s."""
    h = 1e-4
    for _ in range(5):
        x, u, p = random_point(model, rng)
        c = Config(model, x, u, p)
        V_OA_O = (c.R_OA_after(h) - c.R_OA_after(-h)) / (2 * h)
        V_OA = c.C_OA.T @ V_OA_O
        W_OA = c.C_AB @ c.W_OB + c.W_BA                                               # eq. (15)
        S = np.concatenate([c.V_OB, c.W_OB])
        corrected = c.H_S() @ S + c.H_Sbar()
        printed = c.H_S(printed=True) @ S + c.H_Sbar()
        scale = np.abs(V_OA).max()
        np.testing.assert_allclose(corrected[:3], V_OA, rtol=0, atol=1e-6 * scale)
        np.testing.assert_allclose(corrected[3:6], W_OA, rtol=0, atol=1e-12)
        assert np.abs(printed[:3] - V_OA).max() > 1e-2 * scale


def test_engine_velocity_transformation_equals_seed_001_eqs_21_22(model, rng):
    """The engine's H_S and H_S̄ (exact Jacobian of its recursive body velocities) equal the
    paper's (21) and (22) at random states, inputs, joint distances and masses, to round-off."""
    rows = engine_rows(model)
    for _ in range(10):
        x, u, p = random_point(model, rng)
        H_S, H_Sbar = model.velocity_transformation(0.0, x, u, p)
        c = Config(model, x, u, p)
        np.testing.assert_allclose(H_S[rows], c.H_S(), rtol=0, atol=1e-12)
        np.testing.assert_allclose(H_Sbar[rows], c.H_Sbar(), rtol=0, atol=1e-12)


def test_engine_reduced_mass_matrix_equals_seed_001_eq_23_with_27(model, rng):
    """m^S of the engine equals eq. (23) with R̃ from eq. (27), at random states and parameters."""
    for _ in range(10):
        x, u, p = random_point(model, rng)
        m_S, _f_S = model.reduced_equations(0.0, x, u, p)
        expected = Config(model, x, u, p).m_S()
        np.testing.assert_allclose(m_S, expected, rtol=0, atol=1e-11 * np.abs(expected).max())


def test_default_inputs_are_a_hover_trim(model):
    """At the default state and inputs (rotor speed 63.46405 rad/s) the state derivative vanishes:
    thrust = 166 kg × g, no moments, torques balanced. The default speed is rounded to 1e-5 rad/s;
    with dT/dΩ = 2T/Ω ≈ 51 N s/rad that leaves ≤ 3e-6 m/s² (tolerance 1e-5). The trim solver
    finds the same speed."""
    x, u = model.default_state(), model.default_input()
    xdot = model.state_derivative(0.0, x, u)
    assert np.abs(xdot).max() < 1e-5
    res = trim(model, TrimTarget())
    assert res.success
    assert res.values["rotor_speed"] == pytest.approx(u[model.input_names.index("rotor_speed")], abs=1e-5)
    F_A, _ = model.applied_wrenches(0.0, x, u)["mission"]
    thrust = -(F_A[2] - 66.0 * 9.80665)
    assert thrust == pytest.approx(166.0 * 9.80665, rel=1e-6)          # 1e-5 m/s² × 166 kg / W


@pytest.mark.parametrize("tilt", [0.05, -0.05])
def test_tilt_pitches_the_vehicle_towards_the_tilt_by_the_closed_form_moment(model, tilt):
    """With the mission unit tilted by θ (C_BA = Ry(θ)) and the mechanism at rest, the thrust T acts
    along −z_A through C, which lies d m_B/M from the centre of mass along z_B; the moment about
    the centre of mass is (m_B d / M) T (z_B × z_A) = (m_B d / M) T sin θ about y. The locked
    system is one rigid body with pitch inertia J_A + J_B + μ |r_BA|², μ = m_A m_B / M,
    |r_BA|² = d² + l² + 2 d l cos θ, so the pitch acceleration of the frame unit is their ratio:
    tilting the rotor aft (θ > 0) pitches the vehicle nose-up, like aft cyclic."""
    x = model.make_state({"base.z": -20.0, "C.tilt_pitch": tilt})
    u = model.default_input()
    F_A, _ = model.applied_wrenches(0.0, x, u)["mission"]
    m_A, m_B, J, l, d = 66.0, 100.0, 50.0, 0.206, 0.693
    M = m_A + m_B
    C_BA = rot_y(tilt)
    thrust = np.linalg.norm(C_BA @ F_A - np.array([0.0, 0.0, m_A * 9.80665]))       # rotor force only
    inertia = 2 * J + m_A * m_B / M * (d * d + l * l + 2 * d * l * np.cos(tilt))
    expected = m_B * d / M * thrust * np.sin(tilt) / inertia
    wy_dot = model.state_derivative(0.0, x, u)[model.state_names.index("base.wy")]
    assert np.sign(wy_dot) == np.sign(tilt)
    assert wy_dot == pytest.approx(expected, rel=1e-9)


def test_tilting_the_rotor_forward_flies_the_vehicle_forward(model):
    """A smooth forward tilt of the rotor (θ from 0 to −0.03 rad in 1 s, rate and acceleration
    inputs consistent) from hover: the frame unit pitches nose-down and the vehicle accelerates
    forward (seed 001: the tilting mechanism 'directly tilts the rotor disc ... to generate the
    horizontal force'); while the tilt accelerates, the reaction pitches the frame unit the other way."""
    a, T = -0.03, 1.0

    def rate(t):          # θ(t) = a (t/T − sin(2π t/T)/(2π)) for t < T, then a
        return a / T * (1 - np.cos(2 * np.pi * t / T)) if t < T else 0.0

    def accel(t):
        return a / T * 2 * np.pi / T * np.sin(2 * np.pi * t / T) if t < T else 0.0

    res = model.simulate(2.0, dt=0.005, inputs={"tilt_pitch_rate": rate, "tilt_pitch_accel": accel},
                         compiled=False)
    assert res["C.tilt_pitch"][-1] == pytest.approx(a, abs=1e-6)
    assert res["base.pitch"][-1] < 0
    assert res["base.vx"][-1] > 0 and res["base.x"][-1] > 0
    early = res["base.pitch"][np.searchsorted(res.time, 0.1)]
    assert early > 0
