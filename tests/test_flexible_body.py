"""Flexible (modal) bodies in the engine: conservation laws, an independent derivation of the mass
matrix, static deflection, centrifugal stiffening, the stiff and rigid limits, and bad input."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from numpy.polynomial import legendre as npleg

import rotorlab
from rotorlab.errors import BuildError, SpecError
from rotorlab.mbd.beam_modes import BeamProperties, beam_modes
from rotorlab.mbd.modal_integrals import modal_integrals, plane_modes
from rotorlab.spec import spec_from_dict

FREE_BEAM = {"length": 0.3, "mass_per_length": 0.1, "bending_stiffness_z": 0.05, "bending_stiffness_y": 0.08,
             "modes_z": 2, "modes_y": 1, "tip_mass": 0.02, "tip_inertia": [1e-5, 2e-5, 3e-5],
             "polar_inertia_per_length": 1e-5}


def _free_beam_spec(**beam):
    return spec_from_dict({
        "name": "free-beam", "parameters": [{"name": "g", "value": 0.0}], "gravity": "g",
        "bodies": [{"name": "beam", "beam": {**FREE_BEAM, **beam}}],
        "joints": [{"name": "base", "type": "free", "parent": "world", "child": "beam"}]})


@pytest.fixture(scope="module")
def free_beam():
    return rotorlab.build_model(_free_beam_spec())


def _spinning_blade_spec(omega: float, hub_radius: float, **beam):
    """A hub driven at Ω about z with one blade clamped at radius e, bending along z (flap)."""
    blade = {"length": 0.12, "mass_per_length": 0.05, "bending_stiffness_z": 0.4, "modes_z": 1,
             "foreshortening": True, **beam}
    return spec_from_dict({
        "name": "spinning-blade", "gravity": 0.0,
        "inputs": [{"name": "omega", "default": omega}],
        "bodies": [{"name": "hub", "mass": 0.1, "inertia": [1e-4, 1e-4, 2e-4], "points": {"root": [hub_radius, 0, 0]}},
                   {"name": "blade", "beam": blade}],
        "joints": [{"name": "shaft", "type": "prescribed", "parent": "world", "child": "hub",
                    "motions": [{"kind": "rotation", "axis": "z", "coordinate": "azimuth",
                                 "signal": {"type": "input_rate", "rate": "omega"}}]},
                   {"name": "clamp", "type": "fixed", "parent": "hub", "child": "blade", "parent_point": "root"}]})


def test_free_flexible_body_conserves_energy_and_momenta(free_beam):
    """No gravity, no damping: T + ½fᵀK f, the linear momentum and the angular momentum about the
    world origin are invariants of the floating-frame equations. DOP853 at rtol = atol = 1e-12 over
    0.3 s (about 5 periods of the slowest mode, 2 of its spin): all three to 1e-9 relative
    (measured about 1e-12)."""
    x0 = free_beam.make_state({"base.wx": 0.4, "base.wy": 2.0, "base.wz": -0.7, "base.vx": 1.0,
                               "beam.z1": 0.01, "beam.y1": -0.005, "beam.z2_rate": 0.3})
    r = free_beam.simulate(0.3, dt=0.01, x0=x0, method="adaptive", rtol=1e-12, atol=1e-12, compiled=False)
    assert r.success
    E = r["energy.total"]
    P = np.column_stack([r[f"momentum.linear_{a}"] for a in "xyz"])
    L = np.column_stack([r[f"momentum.angular_{a}"] for a in "xyz"])
    assert np.max(np.abs(E - E[0])) <= 1e-9 * E[0]
    assert np.max(np.linalg.norm(P - P[0], axis=1)) <= 1e-9 * np.linalg.norm(P[0])
    assert np.max(np.linalg.norm(L - L[0], axis=1)) <= 1e-9 * np.linalg.norm(L[0])
    # the body really deforms and tumbles
    assert np.ptp(r["beam.z1"]) > 5e-3 and np.ptp(r["beam.y1"]) > 5e-3 and np.ptp(r["base.wy"]) > 1.0


def test_mass_matrix_is_the_gram_matrix_of_the_deformed_beam(free_beam):
    """m^S of a free beam equals ∫ Aᵀ A dm, A = [I, −r̃, ∂r/∂f], r = X + Φ f − ½ e_x fᵀ G(x) f,
    summed here by a 40-point Gauss rule over the span (plus the tip point mass and the tip body),
    from the mode shapes alone."""
    beam = _free_beam_spec().bodies[0].beam
    data = modal_integrals(beam)
    mz, my = plane_modes(beam, "z"), plane_modes(beam, "y")

    def shapes(x):
        """Φ (…, 3, n) and the slopes (…, 3, n) of the modes z1, z2, y1 at stations x."""
        x = np.asarray(x, dtype=float)
        phi = np.zeros(x.shape + (3, 3))
        dphi = np.zeros(x.shape + (3, 3))
        phi[..., 2, 0:2], phi[..., 1, 2] = mz.shape(x), my.shape(x)[..., 0]
        dphi[..., 2, 0:2], dphi[..., 1, 2] = mz.slope(x), my.slope(x)[..., 0]
        return phi, dphi
    f = np.array([0.012, -0.002, 0.007])
    x0 = free_beam.make_state({"beam.z1": f[0], "beam.z2": f[1], "beam.y1": f[2]})
    m_S = np.array(free_beam.functions["reduced"](0, x0, free_beam.inputs(), free_beam.parameters())[0])
    s, w = npleg.leggauss(40)
    L = beam.length
    xs = list(0.5 * L * (s + 1)) + [L]
    dms = list(0.5 * L * w * beam.mass_per_length) + [beam.tip_mass]
    M = np.zeros((9, 9))
    ex = np.array([1.0, 0, 0])
    sg, wg = npleg.leggauss(30)
    for x, dm in zip(xs, dms):
        phi = shapes(x)[0]
        # G(x) = ∫₀ˣ Φ'ᵀΦ' from the mode slopes, by its own Gauss rule
        slopes = shapes(0.5 * x * (sg + 1))[1]
        G = np.einsum("p,pai,paj->ij", 0.5 * x * wg, slopes, slopes)
        r = np.array([x, 0, 0]) + phi @ f - 0.5 * ex * (f @ G @ f)
        skew = np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])
        A = np.hstack([np.eye(3), -skew, phi - np.outer(ex, G @ f)])
        M += dm * A.T @ A
    # the tip body turns with the tip slopes: about −y by w_z', about +z by w_y'
    psi_tip = np.vstack([np.zeros(3), -shapes(L)[1][2], shapes(L)[1][1]])
    np.testing.assert_allclose(psi_tip, data.psi_tip, atol=1e-12)
    tip = np.hstack([np.zeros((3, 3)), np.eye(3), psi_tip])
    M += tip.T @ np.diag(beam.tip_inertia) @ tip
    M[3:6, 3:6] += beam.polar_inertia_per_length * L * np.diag([1.0, 0.5, 0.5])
    np.testing.assert_allclose(m_S, M, rtol=1e-10, atol=1e-12 * np.max(np.abs(M)))


def test_mass_matrix_of_a_blade_on_a_spinning_hub_matches_sympy():
    """Independent derivation: a hub turning by ψ about z carries a blade clamped at radius e with
    one flap mode φ(x) f; its points are at R_z(ψ)[(e + x − ½ f² ∫₀ˣ φ'²) e_x + φ f e_z]. Sympy
    forms T = ½ J_hub ψ̇² + ½ ∫ μ |ṙ|² dx + ½ m_t |ṙ(L)|² and its Hessian in (ψ̇, ḟ) — the
    engine's m^S for the same blade on a free revolute hub joint, at several deflections."""
    e, L, mu, mt, J_hub = 0.02, 0.12, 0.05, 0.004, 2e-4
    blade = {"length": L, "mass_per_length": mu, "bending_stiffness_z": 0.4, "modes_z": 1, "tip_mass": mt,
             "ritz_functions": 5}
    spec = spec_from_dict({
        "name": "hub-blade", "gravity": 0.0,
        "bodies": [{"name": "hub", "mass": 0.1, "inertia": [1e-4, 1e-4, J_hub], "points": {"root": [e, 0, 0]}},
                   {"name": "blade", "beam": blade}],
        "joints": [{"name": "shaft", "type": "revolute", "axis": "z", "parent": "world", "child": "hub"},
                   {"name": "clamp", "type": "fixed", "parent": "hub", "child": "blade", "parent_point": "root"}]})
    model = rotorlab.build_model(spec)
    # the mode shape as an exact polynomial (the engine's own modes are checked against the
    # frequency equations in tests/validation/test_beam_modes.py)
    modes = beam_modes(BeamProperties(L, 0.4, mu, tip_mass=mt), 1, 5)
    xs = np.linspace(0, L, 40)
    coef = np.polynomial.polynomial.polyfit(xs / L, modes.shape(xs)[:, 0], 6) / L ** np.arange(7)
    x, f, psi, psid, fd = sp.symbols("x f psi psidot fdot", real=True)
    phi = sum(sp.Float(c, 30) * x ** k for k, c in enumerate(coef))
    t = sp.symbols("t")
    xi = sp.symbols("xi")
    G = sp.integrate(sp.diff(phi, x).subs(x, xi) ** 2, (xi, 0, x))
    ft, pt = sp.Function("f")(t), sp.Function("psi")(t)

    def position(xv, Gv, phiv):
        radial = e + xv - sp.Rational(1, 2) * ft ** 2 * Gv
        return sp.Matrix([sp.cos(pt) * radial, sp.sin(pt) * radial, phiv * ft])

    def speed2(r):
        rd = r.diff(t).subs({ft.diff(t): fd, pt.diff(t): psid}).subs({ft: f, pt: psi})
        return sp.expand((rd.T * rd)[0])

    dens = speed2(position(x, G, phi))
    T = sp.Rational(1, 2) * J_hub * psid ** 2 + sp.Rational(1, 2) * mu * sp.integrate(dens, (x, 0, L))
    T += sp.Rational(1, 2) * mt * speed2(position(L, G.subs(x, L), phi.subs(x, L)))
    H = sp.hessian(T, (psid, fd))
    for fv in (0.0, 0.006, -0.011):
        expected = np.array(H.subs({f: fv, psi: 0.3}).evalf(20), dtype=float)
        m_S = np.array(model.functions["reduced"](0, model.make_state({"shaft.angle": 0.3, "blade.z1": fv}),
                                                  model.inputs(), model.parameters())[0])
        np.testing.assert_allclose(m_S, expected, rtol=2e-9)


@pytest.mark.parametrize("hub_radius", [0.0, 0.03])
def test_spinning_blade_flap_frequency_has_centrifugal_stiffening(hub_radius):
    """Linearized about steady spin, the engine's flap frequency equals the rotating-beam
    eigenvalue of its basis mode (Rayleigh quotient with the axial force N(x) of a hub offset e),
    at Ω = 1500 rad/s more than 2.5 times the non-rotating one; without foreshortening it stays the non-rotating one."""
    omega = 1500.0
    beam_data = dict(length=0.12, bending_stiffness=0.4, mass_per_length=0.05, hub_radius=hub_radius)
    rotating = beam_modes(BeamProperties(**beam_data, spin_rate=omega), 1, 16).frequencies[0]
    still = beam_modes(BeamProperties(**beam_data), 1, 16).frequencies[0]
    for foreshortening, expected in ((True, rotating), (False, still)):
        model = rotorlab.build_model(_spinning_blade_spec(omega, hub_radius, mode_spin_rate=omega,
                                                          mode_hub_radius=hub_radius, foreshortening=foreshortening)
                                     if foreshortening else _spinning_blade_spec(omega, hub_radius, foreshortening=False))
        k = model.state_names.index("blade.z1")
        h = 1e-6
        fs = []
        for sgn in (1, -1):
            x = model.default_state()
            x[k] = sgn * h
            m_S, f_S = model.functions["reduced"](0, x, model.inputs(), model.parameters())
            fs.append(float(f_S[0]))
        stiffness = -(fs[0] - fs[1]) / (2 * h)
        assert np.sqrt(stiffness / float(m_S[0, 0])) == pytest.approx(expected, rel=1e-7)
    assert rotating / still > 2.5


def test_static_tip_load_gives_the_cantilever_deflection():
    """A tip force F on a clamped beam: w(L) = F L³/(3 EI) (Euler-Bernoulli). The modal
    truncation converges slowly for a point load (measured error 4.6e-3 with 2 modes, 1.9e-4 with
    6): 2 modes within 1 %, 6 within 5e-4."""
    L, EI, F = 0.25, 0.9, 0.2
    errors = []
    for n in (2, 6):
        spec = spec_from_dict({
            "name": "cantilever", "gravity": 0.0,
            "bodies": [{"name": "beam", "beam": {"length": L, "mass_per_length": 0.1, "bending_stiffness_z": EI,
                                                 "modes_z": n, "foreshortening": False},
                        "points": {"tip": [L, 0, 0]}}],
            "joints": [{"name": "clamp", "type": "fixed", "parent": "world", "child": "beam"}],
            "loads": [{"type": "force", "body": "beam", "point": "tip", "force": [0, 0, F]}]})
        model = rotorlab.build_model(spec)
        x = model.default_state()
        f_S0 = np.array(model.functions["reduced"](0, x, model.inputs(), model.parameters())[1]).ravel()
        K = np.zeros((n, n))
        for k in range(n):
            xk = x.copy()
            xk[k] = 1e-3
            K[:, k] = -(np.array(model.functions["reduced"](0, xk, model.inputs(),
                                                             model.parameters())[1]).ravel() - f_S0) / 1e-3
        tip = np.linalg.solve(K, f_S0).sum()             # modes are tip-normalized: w(L) = Σ f_k
        errors.append(abs(tip / (F * L ** 3 / (3 * EI)) - 1))
    assert errors[0] < 1e-2 and errors[1] < 5e-4


def test_rigid_beam_body_matches_the_equivalent_rigid_body():
    """With flexible: false a beam body is the rigid body of its mass distribution (frame at the
    root): a free tumbling beam follows the same motion as a rigid body with m = μL + m_t, its
    centre of mass at (μL²/2 + m_t L)/m and the rod's inertia about it, from the same initial state."""
    L, mu, mt, ip = 0.3, 0.1, 0.02, 1e-4
    m = mu * L + mt
    xc = (mu * L ** 2 / 2 + mt * L) / m
    Iyy = mu * L ** 3 / 3 + mt * L ** 2 - m * xc ** 2 + ip * L / 2
    rigid = spec_from_dict({
        "name": "rod", "gravity": 0.0,
        "bodies": [{"name": "rod", "mass": m, "inertia": [ip * L, Iyy, Iyy]}],
        "joints": [{"name": "base", "type": "free", "parent": "world", "child": "rod"}]})
    beam = spec_from_dict({
        "name": "rod-beam", "gravity": 0.0,
        "bodies": [{"name": "rod", "beam": {"length": L, "mass_per_length": mu, "tip_mass": mt, "flexible": False,
                                            "polar_inertia_per_length": ip, "modes_z": 0}}],
        "joints": [{"name": "base", "type": "free", "parent": "world", "child": "rod"}]})
    a, b = rotorlab.build_model(rigid), rotorlab.build_model(beam)
    w = np.array([0.3, 1.5, -2.0])
    v_root = np.array([0.5, 0.0, 0.0])
    # the rigid body's frame is at the centre of mass: v_c = v_root + ω × (xc, 0, 0)
    v_c = v_root + np.cross(w, [xc, 0, 0])
    xa = a.make_state({**{f"base.v{c}": v_c[i] for i, c in enumerate("xyz")},
                       **{f"base.w{c}": w[i] for i, c in enumerate("xyz")}, "base.x": xc})
    xb = b.make_state({**{f"base.v{c}": v_root[i] for i, c in enumerate("xyz")},
                       **{f"base.w{c}": w[i] for i, c in enumerate("xyz")}})
    ra = a.simulate(1.0, dt=1e-3, x0=xa, compiled=False)
    rb = b.simulate(1.0, dt=1e-3, x0=xb, compiled=False)
    for c in "xyz":
        np.testing.assert_allclose(rb[f"base.w{c}"], ra[f"base.w{c}"], atol=1e-10)
    np.testing.assert_allclose(rb["energy.kinetic"], ra["energy.kinetic"], rtol=1e-10)


def test_stiff_beam_tends_to_the_rigid_beam():
    """EI × 1e6: the tumbling beam's rates differ from the rigid beam's by less than 1e-5 rad/s
    over 0.05 s (the deflection scales with 1/EI; RK4 at 5 µs resolves the stiff modes, up to
    1.1e5 rad/s)."""
    rigid = rotorlab.build_model(_free_beam_spec(flexible=False))
    stiff = rotorlab.build_model(_free_beam_spec(bending_stiffness_z=0.05e6, bending_stiffness_y=0.08e6))
    init = {"base.wx": 0.4, "base.wy": 2.0, "base.wz": -0.7, "base.vx": 1.0}
    ra = rigid.simulate(0.05, dt=5e-6, x0=rigid.make_state(init), compiled=False)
    rb = stiff.simulate(0.05, dt=5e-6, x0=stiff.make_state(init), compiled=False)
    for c in "xyz":
        assert np.max(np.abs(rb[f"base.w{c}"] - ra[f"base.w{c}"])) < 1e-5
    assert np.ptp(ra["base.wy"]) > 0.01          # the rates change (measured 0.015 rad/s)


@pytest.mark.parametrize("beam,message", [
    ({"bending_stiffness_z": -1.0}, "bending_stiffness_z"),
    ({"length": 0.0}, "length"),
    ({"mass_per_length": -0.1}, "mass_per_length"),
    ({"modes_z": 0, "modes_y": 0}, "at least one mode"),
    ({"modes_y": 2, "bending_stiffness_y": None}, "needs bending_stiffness_y"),
    ({"tip_mass": -0.01}, "tip_mass"),
    ({"tip_inertia": [0, -1e-6, 0]}, "tip_inertia"),
    ({"modes_z": 5, "ritz_functions": 4}, "exceeds ritz_functions"),
])
def test_bad_beam_data_is_an_error_naming_the_field(beam, message):
    with pytest.raises(SpecError, match=message):
        _free_beam_spec(**beam)


def test_flexible_body_attached_off_its_root_is_an_error():
    spec = _spinning_blade_spec(10.0, 0.0)
    data = spec.model_dump(mode="json", by_alias=True, serialize_as_any=True)
    data["joints"][1]["child_point"] = [0.01, 0, 0]
    with pytest.raises(BuildError, match="clamped root"):
        rotorlab.build_model(spec_from_dict(data))


def _clamped_beam(n_modes: int, gravity: float, **beam):
    return rotorlab.build_model(spec_from_dict({
        "name": "clamped-beam", "gravity": gravity,
        "bodies": [{"name": "beam", "beam": {"length": 0.25, "mass_per_length": 0.1, "bending_stiffness_z": 0.9,
                                             "modes_z": n_modes, "foreshortening": False, **beam}}],
        "joints": [{"name": "clamp", "type": "fixed", "parent": "world", "child": "beam"}]}))


def test_cantilever_sags_under_its_own_weight_by_mu_g_L4_over_8EI():
    """A horizontal cantilever under its weight q = μ g (NED: gravity along +z, the sag is +z):
    w(L) = q L⁴/(8 EI) (Euler-Bernoulli, uniform load). Static modal solution K f = Q_g from the
    engine's reduced forces at f = 0 (Q_g) and their finite-difference slope (K); modes are
    tip-normalized, so w(L) = Σ f_k. A distributed load converges fast: measured error −9.1e-4
    with 2 modes, −4.2e-5 with 4; asserted 2e-3 and 1e-4."""
    L, mu, EI, g = 0.25, 0.1, 0.9, 9.80665
    errors = []
    for n in (2, 4):
        model = _clamped_beam(n, g)
        x = model.default_state()
        fn = model.functions["reduced"]
        f0 = np.array(fn(0, x, model.inputs(), model.parameters())[1]).ravel()
        K = np.zeros((n, n))
        for k in range(n):
            xk = x.copy()
            xk[k] = 1e-3
            K[:, k] = -(np.array(fn(0, xk, model.inputs(), model.parameters())[1]).ravel() - f0) / 1e-3
        errors.append(np.linalg.solve(K, f0).sum() / (mu * g * L ** 4 / (8 * EI)) - 1)
    assert abs(errors[0]) < 2e-3 and abs(errors[1]) < 1e-4, errors


def test_modal_damping_gives_the_damping_ratio_of_the_clamped_beam():
    """damping {type: modal, ratio: ζ}: the linearized clamped beam's eigenvalues are
    −ζω_n ± iω_n√(1 − ζ²) with ω_n = (β_n L)² √(EI/(μL⁴)), β₁L = 1.875104, β₂L = 4.694091 (roots of
    1 + cos βL cosh βL = 0): |λ| is ω_n to 1e-6 (measured 7e-8, the precision of the printed roots) and
    the damping ratio −Re λ/|λ| is ζ to 1e-9 (measured 4e-11)."""
    from rotorlab.analysis import linearize

    zeta, L, mu, EI = 0.05, 0.25, 0.1, 0.9
    model = _clamped_beam(2, 0.0, damping={"type": "modal", "ratio": zeta})
    lam = np.linalg.eigvals(np.asarray(linearize(model, model.default_state()).A))
    lam = lam[lam.imag > 0]
    lam = lam[np.argsort(np.abs(lam))]
    omega = np.array([1.875104, 4.694091]) ** 2 * np.sqrt(EI / (mu * L ** 4))
    np.testing.assert_allclose(np.abs(lam), omega, rtol=1e-6)
    np.testing.assert_allclose(-lam.real / np.abs(lam), zeta, rtol=1e-9)
