"""Static first-harmonic (linear) inflow of the rotor loads, ``inflow_distribution``:
λ_i(r, ψ_w) = λ_0 (1 + k_x r cos ψ_w + k_y r sin ψ_w), ψ_w from the downstream direction.

Physics checked: the coefficients against Drees' printed form and hand values, k → 0 in hover
(hover loads identical to uniform inflow), the disc-mean inflow unchanged, the nose-up pitch of a
single rigid rotor in edgewise flight against an independent numpy blade-element quadrature, its
independence of the rotation sense (the roll flips), the azimuth reference following the in-plane
wind, blade-resolved loads averaging to the disc loads, and the refused combination."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import brentq

import rotorlab
from rotorlab.aero.inflow import linear_inflow_harmonics, linear_inflow_slopes
from rotorlab.errors import SpecError
from rotorlab.spec import spec_from_dict

RHO, OMEGA, THETA, V = 1.2, 90.0, 0.12, 12.0
ROTOR = {"blades": 3, "radius": 1.1, "root_cutout": 0.15, "chord": 0.07, "twist": 0.0, "rotation": 1,
         "airfoil": {"lift_slope": 5.8, "cd0": 0.012, "cd2": 0.5}}
N_R, N_PSI = 6, 24


def rig(velocity=(0.0, 0.0), distribution="uniform", rotation=1, **extra):
    """A carrier moving at constant ``velocity`` (world x, y) 50 m up, rigid rotor_disc on top
    (shaft = body z, down), uniform momentum inflow."""
    rotor = {**ROTOR, "rotation": rotation}
    motions = [{"kind": "translation", "axis": ax, "coordinate": f"s{ax}", "signal": {"type": "ramp", "rate": v}}
               for ax, v in zip("xy", velocity)]
    return rotorlab.build_model(spec_from_dict({
        "name": "linear-inflow-rig", "gravity": 0.0,
        "bodies": [{"name": "carrier", "mass": 10.0, "inertia": [1, 1, 1]}],
        "joints": [{"name": "track", "type": "prescribed", "parent": "world", "child": "carrier",
                    "parent_point": [0, 0, -50.0], "motions": motions}],
        "loads": [{"type": "rotor_disc", "body": "carrier", "rotor": rotor, "rotor_speed": OMEGA,
                   "collective": THETA, "density": RHO, "inflow": "uniform", "inflow_distribution": distribution,
                   "azimuth_points": N_PSI, "radial_points": N_R, **extra}],
    }))


def disc_loads(model):
    return model.applied_wrenches(0.0, model.default_state())["carrier"]


# --------------------------------------------------------------- independent numpy blade elements
def hand_inflow(mu, theta=THETA):
    """λ_0 from Glauert's momentum balance with the linear blade-element thrust (brentq, 200 Gauss
    points): C_T = (σa/2) ∫ [θ (r² + μ²/2) − λ r] dr = 2 λ √(μ² + λ²)."""
    x, w = np.polynomial.legendre.leggauss(200)
    r0 = ROTOR["root_cutout"]
    r, w = 0.5 * (1 - r0) * x + 0.5 * (1 + r0), 0.5 * (1 - r0) * w
    sigma = ROTOR["blades"] * ROTOR["chord"] / (math.pi * ROTOR["radius"])
    a = ROTOR["airfoil"]["lift_slope"]
    return brentq(lambda lam: 0.5 * sigma * a * np.sum(w * (theta * (r * r + mu * mu / 2) - lam * r))
                  - 2 * lam * math.hypot(mu, lam), 1e-9, 0.3)


def hand_drees(mu, lam):
    """Drees' coefficients as printed (Leishman 2006, sec. 3.5): χ = atan(μ/λ)."""
    chi = math.atan2(mu, lam)
    return 4 / 3 * (1 - math.cos(chi) - 1.8 * mu**2) / math.sin(chi), -2 * mu


def hand_rotor(speed, k_x, k_y, rotation, n_r=N_R, n_psi=N_PSI):
    """Thrust, roll and pitch moment about the hub [N, N m] (body axes x forward, z down) of the
    rigid rotor moving at ``speed`` along +x, by blade-element strips in scalar form: at azimuth ψ
    (from aft, in the rotation sense; ψ_w = ψ for flight along +x) the section at y = rR sees
    U_T = Ωy + V sin ψ and U_P = ΩR λ_0 (1 + k_x r cos ψ + k_y r sin ψ) down through the disc;
    φ = atan(U_P/U_T), α = θ − φ, dL = ½ρ(U_T² + U_P²) c a α, dD = ½ρ(U_T² + U_P²) c (c_d0 + c_d2 α²),
    dT = dL cos φ − dD sin φ. The section lies at (x, y) = (−y cos ψ, −s y sin ψ): pitch Σ x dT,
    roll −Σ y_body dT."""
    R, c, a = ROTOR["radius"], ROTOR["chord"], ROTOR["airfoil"]["lift_slope"]
    cd0, cd2 = ROTOR["airfoil"]["cd0"], ROTOR["airfoil"]["cd2"]
    x, w = np.polynomial.legendre.leggauss(n_r)
    r0 = ROTOR["root_cutout"]
    r, w = (0.5 * (1 - r0) * x + 0.5 * (1 + r0))[:, None], (0.5 * (1 - r0) * w)[:, None]
    psi = (2 * np.pi * np.arange(n_psi) / n_psi)[None, :]
    lam0 = hand_inflow(speed / (OMEGA * R))
    y = r * R
    U_T = OMEGA * y + speed * np.sin(psi)
    U_P = OMEGA * R * lam0 * (1 + k_x * r * np.cos(psi) + k_y * r * np.sin(psi))
    phi = np.arctan2(U_P, U_T)
    alpha = THETA - phi
    q = 0.5 * RHO * (U_T**2 + U_P**2) * c
    dT = (q * a * alpha * np.cos(phi) - q * (cd0 + cd2 * alpha**2) * np.sin(phi)) * w * R * ROTOR["blades"] / n_psi
    x_b, y_b = -y * np.cos(psi), -rotation * y * np.sin(psi)
    return dT.sum(), -(y_b * dT).sum(), (x_b * dT).sum(), lam0


# ------------------------------------------------------------------------------------ coefficients
def test_drees_coefficients_equal_the_printed_form_and_hand_values():
    """(4/3)(tan(χ/2) − 1.8 μ V_T) is Drees' (4/3)(1 − cos χ − 1.8μ²)/sin χ; hand values (4 digits,
    computed from the printed form): μ = 0.1, λ = 0.05: χ = 63.43°, k_x = 0.7972; μ = 0.2, λ = 0.03:
    χ = 81.47°, k_x = 1.0512; μ = 0.05, λ = 0.06: χ = 39.81°, k_x = 0.4734. Coleman k_x = tan(χ/2),
    Pitt-Peters static (15π/32) tan(χ/2); k_y = −2μ (Drees), 0 (the others)."""
    for mu, lam, k_hand in [(0.1, 0.05, 0.7972), (0.2, 0.03, 1.0512), (0.05, 0.06, 0.4734)]:
        kx_mu, ky_mu = linear_inflow_slopes("drees", mu, lam)
        k_x, k_y = hand_drees(mu, lam)
        assert kx_mu * mu == pytest.approx(k_x, rel=1e-10)
        assert kx_mu * mu == pytest.approx(k_hand, abs=1e-4)
        assert ky_mu * mu == pytest.approx(k_y, rel=1e-12)
        half = math.tan(math.atan2(mu, lam) / 2)
        assert linear_inflow_slopes("coleman", mu, lam)[0] * mu == pytest.approx(half, rel=1e-10)
        assert linear_inflow_slopes("pitt_peters_static", mu, lam)[0] * mu == pytest.approx(
            15 * math.pi / 32 * half, rel=1e-10)


def test_coefficients_vanish_smoothly_in_hover():
    """χ → 0: k_x/μ → (4/3)(1/(2λ) − 1.8λ) finite, so k_x = μ (k_x/μ) → 0 linearly; the shaft
    harmonics are exactly 0 at μ = 0 (not NaN) and O(μ) nearby."""
    lam = 0.05
    for mu in (1e-4, 1e-6, 1e-9, 0.0):
        kx_mu, _ = linear_inflow_slopes("drees", mu, lam)
        assert kx_mu == pytest.approx(4 / 3 * (1 / (2 * lam) - 1.8 * lam), rel=1e-5)
    # the printed form, where it is not lost to cancellation (1 − cos χ ~ 1e-6)
    assert linear_inflow_slopes("drees", 1e-4, lam)[0] * 1e-4 == pytest.approx(hand_drees(1e-4, lam)[0], rel=1e-6)
    for dist in ("drees", "coleman", "pitt_peters_static"):
        assert linear_inflow_harmonics(dist, 0.0, 0.0, lam) == (0.0, 0.0)


def test_mean_inflow_over_the_disc_is_unchanged():
    """Area-weighted mean of λ_0 (1 + g_1c r cos ψ + g_1s r sin ψ) over the disc = λ_0 (the
    first harmonics integrate to zero over any annulus), on a fine polar grid, for a wind from
    any direction."""
    lam0 = 0.04
    r = np.linspace(0, 1, 401)[:, None]
    psi = np.linspace(0, 2 * np.pi, 361)[None, :-1]
    for mu_x, mu_y in [(0.1, 0.0), (0.07, -0.05), (-0.2, 0.1)]:
        g_1c, g_1s = (float(g) for g in linear_inflow_harmonics("drees", mu_x, mu_y, lam0 + 0.01))
        assert abs(g_1c) + abs(g_1s) > 0.1
        lam = lam0 * (1 + g_1c * r * np.cos(psi) + g_1s * r * np.sin(psi))
        mean = np.trapezoid((lam * r).mean(axis=1), r[:, 0]) / np.trapezoid(r[:, 0], r[:, 0])
        assert mean == pytest.approx(lam0, rel=1e-12)


# ------------------------------------------------------------------------------- loads of a rotor
@pytest.mark.parametrize("distribution", ["drees", "coleman", "pitt_peters_static"])
def test_hover_loads_are_identical_to_uniform_inflow(distribution):
    """In hover k_x = k_y = 0: the wrench equals the uniform-inflow wrench to round-off."""
    F_u, M_u = disc_loads(rig())
    F_d, M_d = disc_loads(rig(distribution=distribution))
    np.testing.assert_allclose(F_d, F_u, rtol=0, atol=1e-12 * np.abs(F_u).max())
    np.testing.assert_allclose(M_d, M_u, rtol=0, atol=1e-12 * np.abs(F_u).max())


@pytest.mark.parametrize("rotation", [1, -1])
def test_rigid_rotor_pitches_nose_up_with_drees_inflow_and_matches_hand_quadrature(rotation):
    """Edgewise flight at 12 m/s (μ = 0.12): uniform inflow gives no pitch about the hub (the lift has
    no cos ψ harmonic); with Drees' inflow, more downwash at the rear, the front lifts more and the
    rotor pitches nose up (+y). Engine and the scalar numpy strips on the same grid (6 × 24) agree
    to 1e-8 of the thrust moment scale (same λ_0 from an independent brentq); on a fine grid
    (48 × 360) within 0.5 %. The counter-rotating rotor gives the same pitch (the fore-aft gradient
    does not depend on the rotation sense) and the opposite roll."""
    F_u, M_u = disc_loads(rig((V, 0.0), rotation=rotation))
    F_d, M_d = disc_loads(rig((V, 0.0), "drees", rotation=rotation))
    R = ROTOR["radius"]
    mu = V / (OMEGA * R)
    lam0 = hand_inflow(mu)
    k_x, k_y = hand_drees(mu, lam0)
    T, roll, pitch, _ = hand_rotor(V, k_x, k_y, rotation)
    scale = T * R
    assert abs(M_u[1]) < 1e-9 * scale
    assert M_d[1] > 0.01 * scale
    assert -F_d[2] == pytest.approx(T, rel=1e-8)
    assert M_d[0] == pytest.approx(roll, abs=1e-8 * scale)
    assert M_d[1] == pytest.approx(pitch, abs=1e-8 * scale)
    _T, _roll, pitch_fine, _ = hand_rotor(V, k_x, k_y, rotation, 48, 360)
    assert M_d[1] == pytest.approx(pitch_fine, rel=5e-3)
    if rotation == -1:
        _F, M_p = disc_loads(rig((V, 0.0), "drees", rotation=1))
        assert M_d[1] == pytest.approx(M_p[1], rel=1e-10)
        assert M_d[0] == pytest.approx(-M_p[0], rel=1e-10)


def test_azimuth_reference_follows_the_in_plane_wind():
    """Flight along +y (body right): the gradient is about the wind, not body x, so the moment is the
    forward-flight moment turned by 90° about z: a roll to the left (M_x < 0, the 'front' of the
    disc in the wind is the right side) with the same magnitude, and the pitch takes the roll of the
    forward-flight case (the rotor is axisymmetric, so turning the wind turns the moment)."""
    _F, M_fwd = disc_loads(rig((V, 0.0), "drees"))
    _F, M_side = disc_loads(rig((0.0, V), "drees"))
    # rotate the wind +x -> +y: body moment (M_x, M_y) -> (−M_y, M_x)
    assert M_side[0] == pytest.approx(-M_fwd[1], rel=1e-9)
    assert M_side[1] == pytest.approx(M_fwd[0], rel=1e-9)
    assert M_side[2] == pytest.approx(M_fwd[2], rel=1e-9)


def test_flapping_disc_with_drees_is_hover_identical_and_changes_forward_flight():
    """With quasi-steady flapping the distribution enters the harmonic balance: in hover the loads
    equal uniform inflow to round-off; edgewise the fore-aft lift difference of the gradient flaps
    the disc laterally (90° later), so the hub moment changes."""
    flap = {"flapping": {"hinge_offset": 0.05, "stiffness": 200.0, "blade_inertia": 0.02}}
    F_u, M_u = disc_loads(rig(**flap))
    F_d, M_d = disc_loads(rig(distribution="drees", **flap))
    np.testing.assert_allclose(F_d, F_u, rtol=0, atol=1e-12 * np.abs(F_u).max())
    np.testing.assert_allclose(M_d, M_u, rtol=0, atol=1e-11 * np.abs(F_u).max())
    _F, M_u = disc_loads(rig((V, 0.0), **flap))
    _F, M_d = disc_loads(rig((V, 0.0), "drees", **flap))
    assert abs(M_d[0] - M_u[0]) > 1e-3 * abs(M_u[0])


def blade_resolved_rig(speed, distribution):
    """The rotor as three blade bodies fixed to a hub spinning at OMEGA about body z (prescribed)."""
    from test_rotor_loads import blade_resolved_rig as rig_of_blades
    return rig_of_blades(speed, "uniform", rotor=ROTOR, collective=THETA, radial_points=N_R,
                         inflow_distribution=distribution)


def test_blade_resolved_drees_loads_average_to_the_disc_loads():
    """rotor_blade with Drees' inflow: each blade finds its azimuth from the wind at its root; the
    blade wrenches carried to the hub and averaged over 8 instants × 3 blades (24 azimuths) equal
    the disc load on 24 azimuths to 1e-9, so the nose-up pitch is the same in both modes."""
    model = blade_resolved_rig(V, "drees")
    F_disc, M_disc = disc_loads(rig((V, 0.0), "drees"))
    period = 2 * math.pi / OMEGA
    F_sum, M_sum = np.zeros(3), np.zeros(3)
    n = 8
    for j in range(n):
        t = period * j / n
        w = model.applied_wrenches(t, model.default_state())
        for k in range(3):
            F_b, M_b = w[f"b{k}"]
            psi = OMEGA * t + 2 * math.pi * k / 3
            Rz = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0], [0, 0, 1]])
            F_c = Rz @ F_b
            F_sum += F_c
            M_sum += Rz @ M_b + np.cross(Rz @ np.array([ROTOR["radius"] / 2, 0, 0]), F_c)
    F_sum /= n
    M_sum /= n
    assert M_disc[1] > 0
    np.testing.assert_allclose(F_sum, F_disc, rtol=0, atol=1e-9 * np.abs(F_disc).max())
    np.testing.assert_allclose(M_sum, M_disc, rtol=0, atol=1e-9 * np.abs(M_disc).max())


@pytest.mark.parametrize("lower_inflow", ["two_zone", "single_stream_tube"])
def test_coaxial_preset_with_drees_is_hover_identical_and_pitches_up_more(lower_inflow):
    """rotor_coaxial (the coaxial-fixed-pitch preset's load, copied): in hover the wrench on the
    mission unit equals uniform inflow to round-off; at 10 m/s the nose-up moment grows (both
    rotors now pitch up about their hubs) and the thrust stays within 2 % (same mean inflows)."""
    base = rotorlab.load("coaxial-fixed-pitch")
    models = {}
    for dist in ("uniform", "drees"):
        d = base.spec.model_dump(mode="python")
        d["loads"][0].update(inflow_distribution=dist, lower_inflow=lower_inflow)
        models[dist] = rotorlab.build_model(type(base.spec).model_validate(d))
    u = base.default_input()

    def wrench(m, V):
        return m.applied_wrenches(0.0, m.make_state({"base.z": -20.0, "base.vx": V}), u)["mission"]

    (F_u, N_u), (F_d, N_d) = wrench(models["uniform"], 0.0), wrench(models["drees"], 0.0)
    np.testing.assert_allclose(F_d, F_u, rtol=0, atol=1e-12 * np.abs(F_u).max())
    np.testing.assert_allclose(N_d, N_u, rtol=0, atol=1e-12 * np.abs(F_u).max())
    (F_u, N_u), (F_d, N_d) = wrench(models["uniform"], 10.0), wrench(models["drees"], 10.0)
    assert N_d[1] > N_u[1] + 200.0
    assert F_d[2] == pytest.approx(F_u[2], rel=0.02)


# ---------------------------------------------------------------------------------------- bad input
@pytest.mark.parametrize("inflow", ["pitt_peters", "bemt", "none"])
def test_distribution_needs_uniform_inflow(inflow):
    """A distribution on top of Pitt-Peters states (which carry their own harmonics), BEMT or no
    inflow is refused with a one-line error naming the field."""
    data = {"name": "bad", "bodies": [{"name": "b", "mass": 1.0, "inertia": [1, 1, 1]}],
            "joints": [{"name": "j", "type": "free", "parent": "world", "child": "b"}],
            "loads": [{"type": "rotor_disc", "body": "b", "rotor": ROTOR, "rotor_speed": OMEGA,
                       "inflow": inflow, "inflow_distribution": "drees"}]}
    with pytest.raises(SpecError, match=r"inflow_distribution 'drees' needs inflow: uniform") as info:
        spec_from_dict(data)
    lines = str(info.value).strip().splitlines()          # the header and one line per error
    assert len(lines) == 2 and "inflow_distribution" in lines[1] and f"inflow: {inflow}" in lines[1]
    data["loads"][0]["inflow_distribution"] = "glauert"
    data["loads"][0]["inflow"] = "uniform"
    with pytest.raises(SpecError, match="inflow_distribution"):
        spec_from_dict(data)
