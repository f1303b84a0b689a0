"""Rotor load models in the engine graph: closed-form blade-element integrals, momentum
consistency, ground effect, and blade-resolved against disc mode."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorlab
from rotorlab.aero.rotor_loads import ground_effect_factor
from rotorlab.spec import spec_from_dict

RHO, OMEGA, THETA, V = 1.2, 90.0, 0.1, 12.0
ROTOR = {"blades": 3, "radius": 1.1, "root_cutout": 0.15, "chord": 0.07, "twist": 0.0, "rotation": 1,
         "airfoil": {"lift_slope": 5.8, "cd0": 0.012, "cd2": 0.0}}


def rig(speed=0.0, inflow="none", rotation=1, ground_effect=False, height=50.0, azimuth_points=8):
    """A body carried at constant velocity ``speed`` along world x at a fixed height, rotor on top."""
    rotor = {**ROTOR, "rotation": rotation}
    return rotorlab.build_model(spec_from_dict({
        "name": "rotor-rig", "gravity": 0.0,
        "bodies": [{"name": "carrier", "mass": 10.0, "inertia": [1, 1, 1]}],
        "joints": [{"name": "track", "type": "prescribed", "parent": "world", "child": "carrier",
                    "parent_point": [0, 0, -height],
                    "motions": [{"kind": "translation", "axis": "x", "coordinate": "s",
                                 "signal": {"type": "ramp", "rate": speed}}]}],
        "loads": [{"type": "rotor_disc", "body": "carrier", "rotor": rotor, "rotor_speed": OMEGA,
                   "collective": THETA, "density": RHO, "inflow": inflow, "ground_effect": ground_effect,
                   "azimuth_points": azimuth_points, "radial_points": 6}],
    }))


def disc_loads(model):
    F, M = model.applied_wrenches(0.0, model.default_state())["carrier"]
    return F, M


def closed_form(speed, rotation):
    """Rigid rotor, no induced inflow (φ = 0 exactly), constant chord and pitch, c_d constant:
    blade-element integrals over y and ψ in closed form (the quadrature is exact for them)."""
    Nb, R, c, a = ROTOR["blades"], ROTOR["radius"], ROTOR["chord"], ROTOR["airfoil"]["lift_slope"]
    cd = ROTOR["airfoil"]["cd0"]
    y0 = ROTOR["root_cutout"] * R
    k = 0.5 * RHO * c
    T = Nb * k * a * THETA * (OMEGA**2 * (R**3 - y0**3) / 3 + speed**2 / 2 * (R - y0))
    roll = rotation * Nb * k * a * THETA * OMEGA * speed * (R**3 - y0**3) / 3
    H = -Nb * k * cd * OMEGA * speed * (R**2 - y0**2) / 2
    Q = -rotation * Nb * k * cd * (OMEGA**2 * (R**4 - y0**4) / 4 + speed**2 * (R**2 - y0**2) / 4)
    return T, roll, H, Q


@pytest.mark.parametrize("rotation", [1, -1])
@pytest.mark.parametrize("speed", [0.0, V])
def test_disc_loads_match_closed_form_blade_element_integrals(speed, rotation):
    """Thrust, the rolling moment of the advancing-side lift asymmetry, the profile H-force and the
    torque of the disc model equal the analytic integrals to 1e-10 (Gauss and trapezoid rules are
    exact for these polynomials in y and trigonometric polynomials in ψ)."""
    F, M = disc_loads(rig(speed, rotation=rotation))
    T, roll, H, Q = closed_form(speed, rotation)
    np.testing.assert_allclose([-F[2], M[0], F[0], M[2]], [T, roll, H, Q], rtol=1e-10, atol=1e-9)
    assert abs(F[1]) < 1e-9 and abs(M[1]) < 1e-9           # no lateral force, no pitch moment here


def test_uniform_inflow_is_consistent_with_momentum_theory_in_hover():
    """With the joint momentum/BET inflow, the quadrature thrust equals 2 ρ A v_i² to 2 %: the
    quadrature keeps the exact inflow angle and the profile drag, which the closed-form coupling
    (linear lift, small angles) leaves out."""
    model = rig(0.0, inflow="uniform")
    F, _ = disc_loads(model)
    T = -F[2]
    T_no_inflow = closed_form(0.0, 1)[0]
    assert T < T_no_inflow                                   # inflow reduces the angle of attack
    # induced velocity implied by momentum theory at this thrust
    A = math.pi * ROTOR["radius"] ** 2
    v_i = math.sqrt(T / (2 * RHO * A))
    # BET with that uniform inflow, small angles: T = N_b ½ρca ∫ (θ Ω²y² − Ω y v_i) dy
    Nb, R, c, a = ROTOR["blades"], ROTOR["radius"], ROTOR["chord"], ROTOR["airfoil"]["lift_slope"]
    y0 = ROTOR["root_cutout"] * R
    T_bet = Nb * 0.5 * RHO * c * a * (THETA * OMEGA**2 * (R**3 - y0**3) / 3 - OMEGA * v_i * (R**2 - y0**2) / 2)
    assert T == pytest.approx(T_bet, rel=0.02)


def test_ground_effect_increases_thrust_at_constant_pitch():
    """Cheeseman-Bennett: v_i,IGE = v_i (1 − (R/4h)²); at h = R the induced velocity falls by 6.25 %
    and the thrust at the same collective rises."""
    assert float(ground_effect_factor(1.1, 1.1)) == pytest.approx(1 - 1 / 16)
    far = disc_loads(rig(0.0, "uniform", ground_effect=True, height=50.0))[0][2]
    near = disc_loads(rig(0.0, "uniform", ground_effect=True, height=1.1))[0][2]
    off = disc_loads(rig(0.0, "uniform", ground_effect=False, height=1.1))[0][2]
    assert -near > -far
    assert far == pytest.approx(off, rel=1e-3)


def blade_resolved_rig(speed, inflow, *, rotor=ROTOR, collective=THETA, radial_points=6, **load_options):
    """The same rotor as three blade bodies fixed to a hub spinning at OMEGA (prescribed); the
    keywords set the rotor_blade loads (also used by tests/test_linear_inflow.py)."""
    blades, joints, loads = [], [], []
    R = rotor["radius"]
    for k in range(3):
        blades.append({"name": f"b{k}", "mass": 0.1, "inertia": [1e-4, 1e-3, 1e-3]})
        # blade frame: x along the span, y towards the leading edge; the hub turns about +z
        joints.append({"name": f"root{k}", "type": "fixed", "parent": "hub", "child": f"b{k}",
                       "parent_rotation": [{"axis": "z", "angle_deg": 120 * k}], "child_point": [-R / 2, 0, 0]})
        loads.append({"type": "rotor_blade", "body": f"b{k}", "rotor": rotor, "rotor_speed": OMEGA,
                      "collective": collective, "density": RHO, "inflow": inflow, "root_point": [-R / 2, 0, 0],
                      "radial_points": radial_points, **load_options})
    return rotorlab.build_model(spec_from_dict({
        "name": "blade-rig", "gravity": 0.0,
        "bodies": [{"name": "carrier", "mass": 10.0, "inertia": [1, 1, 1]},
                   {"name": "hub", "mass": 1.0, "inertia": [0.01, 0.01, 0.02]}, *blades],
        "joints": [{"name": "track", "type": "prescribed", "parent": "world", "child": "carrier",
                    "parent_point": [0, 0, -50.0],
                    "motions": [{"kind": "translation", "axis": "x", "coordinate": "s",
                                 "signal": {"type": "ramp", "rate": speed}}]},
                   {"name": "shaft", "type": "prescribed", "parent": "carrier", "child": "hub",
                    "motions": [{"kind": "rotation", "axis": "z", "coordinate": "psi",
                                 "signal": {"type": "ramp", "rate": OMEGA}}]},
                   *joints],
        "loads": loads,
    }))


@pytest.mark.parametrize("inflow", ["none", "uniform", "bemt"])
def test_blade_resolved_loads_average_to_disc_loads(inflow):
    """Blade wrenches carried to the hub centre and averaged over azimuth (24 instants of one
    revolution, 72 blade azimuths) equal the disc model's loads (24 azimuth points), to 1e-9
    relative. With inflow the loads are not trigonometric polynomials in ψ; with 8 disc azimuths
    the trapezoid rule is off by 3e-6, with 24 far below 1e-9."""
    model = blade_resolved_rig(V, inflow)
    disc = rig(V, inflow=inflow, azimuth_points=24)
    F_disc, M_disc = disc_loads(disc)
    period = 2 * math.pi / OMEGA
    F_sum, M_sum = np.zeros(3), np.zeros(3)
    n = 24
    for j in range(n):
        t = period * j / n
        x = model.default_state()
        w = model.applied_wrenches(t, x)
        for k in range(3):
            F_b, M_b = w[f"b{k}"]
            psi = OMEGA * t + 2 * math.pi * k / 3
            Rz = np.array([[math.cos(psi), -math.sin(psi), 0], [math.sin(psi), math.cos(psi), 0], [0, 0, 1]])
            r_cg = Rz @ np.array([ROTOR["radius"] / 2, 0, 0])          # blade centre of mass from the hub
            F_c = Rz @ F_b
            F_sum += F_c
            M_sum += Rz @ M_b + np.cross(r_cg, F_c)
    F_sum /= n
    M_sum /= n
    # the disc's azimuth origin is aft (−x): a blade along +x at ψ_blade = 0 is the disc's ψ = 180°,
    # and both average over the same set of azimuths, so the averages agree
    np.testing.assert_allclose(F_sum, F_disc, rtol=1e-9, atol=1e-9 * np.abs(F_disc).max())
    np.testing.assert_allclose(M_sum, M_disc, rtol=1e-9, atol=1e-9 * np.abs(M_disc).max())


@pytest.mark.parametrize("collective", [0.02, 0.1])
def test_uniform_inflow_is_consistent_for_a_twisted_blade(collective):
    """Twisted blade (θ = θ_0 − 0.15 (r − 0.75)), root cut-out: the disc thrust with the joint
    inflow satisfies BET with the momentum inflow of that thrust, to 2 % of the no-inflow thrust
    (small-angle BET; at low thrust T is a small difference of two large terms, so the tolerance is
    set on the scale of those terms). A spurious negative-inflow root would miss by 200 %."""
    rotor = {**ROTOR, "twist": -0.15}
    model = rotorlab.build_model(spec_from_dict({
        "name": "twisted-rig", "gravity": 0.0,
        "bodies": [{"name": "carrier", "mass": 10.0, "inertia": [1, 1, 1]}],
        "joints": [{"name": "fix", "type": "fixed", "parent": "world", "child": "carrier", "parent_point": [0, 0, -50]}],
        "loads": [{"type": "rotor_disc", "body": "carrier", "rotor": rotor, "rotor_speed": OMEGA,
                   "collective": collective, "density": RHO, "inflow": "uniform"}],
    }))
    F, _ = disc_loads(model)
    T = -F[2]
    Nb, R, c, a = ROTOR["blades"], ROTOR["radius"], ROTOR["chord"], ROTOR["airfoil"]["lift_slope"]
    v_i = math.sqrt(T / (2 * RHO * math.pi * R**2))
    y = np.linspace(ROTOR["root_cutout"] * R, R, 4001)
    theta = collective - 0.15 * (y / R - 0.75)
    T_bet = Nb * 0.5 * RHO * c * a * np.trapezoid(theta * OMEGA**2 * y**2 - OMEGA * y * v_i, y)
    T_0 = Nb * 0.5 * RHO * c * a * np.trapezoid(theta * OMEGA**2 * y**2, y)
    assert T > 0
    assert abs(T - T_bet) < 0.02 * T_0


def test_fuselage_drag_is_quadratic_and_opposes_the_relative_wind():
    """F = −½ ρ |V| f∘V in body axes; with a head wind the air speed adds to the ground speed."""
    def drag_model(wind):
        return rotorlab.build_model(spec_from_dict({
            "name": "drag-rig", "gravity": 0.0,
            "environment": {"atmosphere": {"model": "constant", "density": 1.1},
                            "wind": {"type": "constant", "velocity": list(wind)}},
            "bodies": [{"name": "fuselage", "mass": 100.0, "inertia": [10, 20, 20]}],
            "joints": [{"name": "base", "type": "free", "parent": "world", "child": "fuselage"}],
            "loads": [{"type": "fuselage_drag", "body": "fuselage", "flat_plate_area": [1.5, 4.0, 6.0]}],
        }))
    v = np.array([20.0, -3.0, 2.0])
    for wind in ((0.0, 0.0, 0.0), (-5.0, 0.0, 0.0)):
        model = drag_model(wind)
        x = model.make_state({"base.vx": v[0], "base.vy": v[1], "base.vz": v[2]})
        F, M = model.applied_wrenches(0.0, x)["fuselage"]
        rel = v - np.array(wind)
        expected = -0.5 * 1.1 * np.linalg.norm(rel) * np.array([1.5, 4.0, 6.0]) * rel
        np.testing.assert_allclose(F, expected, rtol=1e-9)
        np.testing.assert_allclose(M, 0.0, atol=1e-9)


def test_uniform_inflow_ground_effect_is_solved_jointly_with_thrust():
    """In ground effect the induced velocity is k_G times the out-of-ground-effect value *at the
    thrust produced*: the disc thrust satisfies small-angle BET with v_i = k_G sqrt(T/(2ρA)) (to 2 %
    of the no-inflow thrust), not the OGE inflow scaled afterwards (which over-predicts the gain)."""
    R = ROTOR["radius"]
    T = -disc_loads(rig(0.0, "uniform", ground_effect=True, height=R))[0][2]
    k = 1 - (R / (4 * R)) ** 2
    v_i = k * math.sqrt(T / (2 * RHO * math.pi * R**2))
    Nb, c, a = ROTOR["blades"], ROTOR["chord"], ROTOR["airfoil"]["lift_slope"]
    y0 = ROTOR["root_cutout"] * R
    T_bet = Nb * 0.5 * RHO * c * a * (THETA * OMEGA**2 * (R**3 - y0**3) / 3 - OMEGA * v_i * (R**2 - y0**2) / 2)
    T_0 = Nb * 0.5 * RHO * c * a * THETA * OMEGA**2 * (R**3 - y0**3) / 3
    assert abs(T - T_bet) < 0.02 * T_0


def bemt_rig(mode, inflow="bemt", radial_points=30):
    """Hover rig with the Harrington-like rotor (tip and root losses on): disc or one blade."""
    rotor = {"blades": 2, "radius": 3.81, "root_cutout": 0.2, "chord": 0.4548, "twist": -0.1,
             "airfoil": {"lift_slope": 5.73, "cd0": 0.011, "cd2": 1.0}}
    if mode == "disc":
        load = {"type": "rotor_disc", "body": "c", "rotor": rotor, "rotor_speed": 28.8, "collective": 0.12,
                "density": RHO, "inflow": inflow, "radial_points": radial_points, "azimuth_points": 4}
    else:
        load = {"type": "rotor_blade", "body": "c", "rotor": rotor, "rotor_speed": 28.8, "collective": 0.12,
                "density": RHO, "inflow": inflow, "radial_points": radial_points, "root_point": [0.0, 0.0, 0.0]}
    return rotorlab.build_model(spec_from_dict({
        "name": f"bemt-{mode}", "gravity": 0.0,
        "bodies": [{"name": "c", "mass": 10.0, "inertia": [1, 1, 1]}],
        "joints": [{"name": "fix", "type": "fixed", "parent": "world", "child": "c", "parent_point": [0, 0, -50]}],
        "loads": [load]}))


def test_bemt_inflow_in_the_disc_load_matches_the_bemt_performance_model():
    """inflow: bemt in the engine (Gauss stations) and the BEMT performance function (400 midpoint
    annuli) solve the same annular momentum with Prandtl losses: hover thrust and torque agree to
    0.5 % (different radial quadratures; the engine keeps the exact inflow angle)."""
    from rotorlab.aero.bemt import bemt_function
    from rotorlab.spec.rotor import RotorSpec
    model = bemt_rig("disc")
    F, M = model.applied_wrenches(0.0, model.default_state())["c"]
    rotor = RotorSpec.model_validate(model.spec.loads[0].rotor.model_dump())
    ct, cp = (float(v) for v in bemt_function(rotor, 400, 25)(0.12, 0.0)[:2])
    q = RHO * math.pi * 3.81**2 * (28.8 * 3.81) ** 2
    assert -F[2] == pytest.approx(ct * q, rel=5e-3)
    assert -M[2] == pytest.approx(cp * q * 3.81, rel=5e-3)
    # the tip loss costs thrust against the uniform-inflow model
    F_u, _ = bemt_rig("disc", inflow="uniform").applied_wrenches(0.0, model.default_state())["c"]
    assert -F[2] < -F_u[2]


def spinning_blade_rig(axis, rotation, blade_rotation, speed_y=V):
    """One rigid body spinning at OMEGA about ``axis`` of a carrier that moves sideways (world y)
    at ``speed_y``, carrying one rotor_blade load with its root on the spin axis."""
    rotor = {**ROTOR, "rotation": rotation}
    return rotorlab.build_model(spec_from_dict({
        "name": "spinning-blade", "gravity": 0.0,
        "bodies": [{"name": "carrier", "mass": 10.0, "inertia": [1, 1, 1]},
                   {"name": "rotor", "mass": 1.0, "inertia": [0.01, 0.01, 0.02]}],
        "joints": [{"name": "track", "type": "prescribed", "parent": "world", "child": "carrier",
                    "parent_point": [0, 0, -50.0],
                    "motions": [{"kind": "translation", "axis": "y", "coordinate": "s",
                                 "signal": {"type": "ramp", "rate": speed_y}}]},
                   {"name": "shaft", "type": "prescribed", "parent": "carrier", "child": "rotor",
                    "motions": [{"kind": "rotation", "axis": axis, "coordinate": "psi",
                                 "signal": {"type": "ramp", "rate": OMEGA}}]}],
        "loads": [{"type": "rotor_blade", "body": "rotor", "rotor": rotor, "rotor_speed": OMEGA,
                   "collective": THETA, "density": RHO, "inflow": "uniform", "root_point": [0, 0, 0],
                   "radial_points": 6, "blade_rotation": blade_rotation}],
    }))


def test_blade_rotation_and_rotation_sense_of_rotor_blade_loads():
    """``blade_rotation`` only re-labels the body axes: a blade along +y of its body (z 90°) a
    quarter revolution earlier carries, in the body's axes, the default blade's wrench rotated by
    Rz(90°). ``rotation: -1`` turns the leading edge to −y_b: the same blade spinning about −z is
    the mirror image (x -> −x) of the +z blade, so F = (−F_x, F_y, F_z) and M = (M_x, −M_y, −M_z)
    (the torque reverses with the sense; the flight is sideways, along the mirror plane)."""
    default = spinning_blade_rig("z", 1, [])
    turned = spinning_blade_rig("z", 1, [{"axis": "z", "angle_deg": 90}])
    mirror = spinning_blade_rig("-z", -1, [{"axis": "z", "angle_deg": 90}])
    quarter = (math.pi / 2) / OMEGA
    Rz90 = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
    for t in (0.0, 0.013, 0.04):
        F_a, M_a = default.applied_wrenches(t + quarter, default.default_state())["rotor"]
        F_b, M_b = turned.applied_wrenches(t, turned.default_state())["rotor"]
        np.testing.assert_allclose(F_b, Rz90 @ F_a, rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(M_b, Rz90 @ M_a, rtol=1e-10, atol=1e-9)
        F_c, M_c = mirror.applied_wrenches(t, mirror.default_state())["rotor"]
        np.testing.assert_allclose(F_c, F_b * [-1, 1, 1], rtol=1e-10, atol=1e-9)
        np.testing.assert_allclose(M_c, M_b * [1, -1, -1], rtol=1e-10, atol=1e-9)
        assert F_b[2] < 0 and abs(M_b[2]) > 0                 # lift up; a torque to reverse
