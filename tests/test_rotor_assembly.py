"""Rotors described once (``rotors:``) expand into the same bodies, joints and blade loads as the long
form, and their derived mass properties are those of the blades' and hub's mass distribution.

Evidence: the long form of the intermeshing preset as shipped before the short form (tests/data, with its
provenance line), the hand computations documented for the presets (docs/intermeshing-quadrotor.md, the
flapping-rotor-demo blade comments), the rod formula I = m (R³ − r₀³)/(3 (R − r₀)), and an independent
Gauss-Legendre quadrature of J = ∫ (|r|² 1 − r rᵀ) dm over the blades written here (numpy).
"""

from __future__ import annotations

import copy
import math
from pathlib import Path

import numpy as np
import pytest

from rotorlab.errors import SpecError
from rotorlab.spec import load_spec, spec_from_dict
from rotorlab.spec.rotor_assembly import blade_azimuths, rotor_mass_properties
from rotorlab.vehicles import load_preset

DATA = Path(__file__).parent / "data"


def test_short_form_intermeshing_preset_is_the_long_form():
    short = load_preset("intermeshing-quadrotor")
    long = load_spec(DATA / "intermeshing-quadrotor-long-form.yaml")
    assert len(short.rotors) == 4 and not long.rotors
    assert short.model_dump() == long.model_dump()
    assert short.spec_hash() == long.spec_hash()
    # the dump is the long form: reading it back expands nothing twice
    again = spec_from_dict(short.model_dump(mode="json", by_alias=True, serialize_as_any=True))
    assert again.spec_hash() == short.spec_hash() and not again.rotors


def test_intermeshing_rotor_data_derive_the_documented_inertias():
    """docs/intermeshing-quadrotor.md: I_x = 2 m_b R²/3 + m_h (3r² + h²)/12 = 0.0101022,
    I_y = 2 m_b c²/12 + m_h (3r² + h²)/12 = 5.369e-5, I_z = 2 m_b R²/3 + 2 m_b c²/12 + m_h r²/2 = 0.0101454."""
    spec = load_preset("intermeshing-quadrotor")
    values = {p.name: p.value for p in spec.parameters}
    for rotor in spec.rotors:
        props = rotor_mass_properties(rotor)
        assert props.mass == pytest.approx(values["m_rotor"], rel=1e-12)
        assert props.center == [0.0, 0.0, 0.0]
        fields = props.inertia_fields()
        for axis in ("xx", "yy", "zz"):          # the parameters carry 6 significant digits
            assert fields[f"i{axis}"] == pytest.approx(values[f"I{axis}_rotor"], rel=1e-5)
        assert fields["ixy"] == fields["ixz"] == fields["iyz"] == 0.0


BASE = {
    "name": "rotor-rig",
    "inputs": [{"name": "omega", "default": 100.0}, {"name": "omega_dot"}, {"name": "theta", "default": 0.1}],
    "bodies": [{"name": "stand", "mass": 10.0, "inertia": [1.0, 1.0, 1.0], "points": {"top": [0, 0, -1.0]}}],
    "joints": [{"name": "ground", "type": "fixed", "parent": "world", "child": "stand"}],
    "rotors": [{"name": "main", "parent": "stand", "hub_point": "top", "rotor_speed": "omega",
                "hub": {"type": "rigid", "mass": 0.4, "radius": 0.04, "height": 0.05},
                "blades": 2,
                "geometry": {"radius": 0.8, "root_cutout": 0.2, "chord": 0.06},
                "blade": {"mass": 0.3, "start": 0.1},
                "collective": "theta", "density": 1.2, "radial_points": 4}],
}


def rig(**changes):
    data = copy.deepcopy(BASE)
    for key, value in changes.items():
        entry = data["rotors"][0]
        *path, last = key.split("__")
        for part in path:
            entry = entry[part]
        if value is None:
            entry.pop(last, None)
        else:
            entry[last] = value
    return data


def quadrature_mass_properties(blades, spin, R, pieces, chord, mu, m_hub, hub_J, n=12):
    """Mass, centre and inertia about the centre of a rotor: J = ∫ (|r|² 1 − r rᵀ) dm by Gauss-Legendre
    quadrature over each blade, a plate of mass mu per span from piece to piece of r = y/R (the chord c(r)
    linear on each, so the rule is exact), mass centred on the span axis, plus a hub on the shaft."""
    xs, ws = np.polynomial.legendre.leggauss(n)
    mass, first, J = m_hub, np.zeros(3), np.array(hub_J, dtype=float)
    for k in range(blades):
        phi = math.radians(90.0 + spin * 360.0 * k / blades)
        e_span = np.array([math.cos(phi), math.sin(phi), 0.0])
        e_chord = np.array([-math.sin(phi), math.cos(phi), 0.0])
        for a, b in pieces:
            for x, w in zip(xs, ws):
                y = R * (0.5 * (a + b) + 0.5 * (b - a) * x)
                c = chord(y / R)
                for u, v in zip(xs, ws):               # across the chord, uniform
                    dm = mu * 0.5 * R * (b - a) * w * 0.5 * v
                    r = y * e_span + 0.5 * c * u * e_chord
                    mass += dm
                    first += dm * r
                    J += dm * (r @ r * np.eye(3) - np.outer(r, r))
    d = first / mass
    return mass, d, J - mass * (d @ d * np.eye(3) - np.outer(d, d))     # parallel-axis theorem to the centre


def tensor(fields):
    return np.array([[fields["ixx"], -fields["ixy"], -fields["ixz"]],
                     [-fields["ixy"], fields["iyy"], -fields["iyz"]],
                     [-fields["ixz"], -fields["iyz"], fields["izz"]]])


def test_rigid_two_bladed_rotor_mass_and_shaft_inertia():
    spec = spec_from_dict(rig())
    body = next(b for b in spec.bodies if b.name == "main")
    m_b, m_h, R, r0, c, r_h, h = 0.3, 0.4, 0.8, 0.08, 0.06, 0.04, 0.05
    assert body.mass == pytest.approx(2 * m_b + m_h, rel=1e-14)
    rod = m_b * (R ** 3 - r0 ** 3) / (3 * (R - r0))            # a rod from r0 to R about the shaft
    hub_z, hub_x = m_h * r_h ** 2 / 2, m_h * (3 * r_h ** 2 + h ** 2) / 12
    # blades along ±y: about x (the flap axis of both) the rods alone; about the shaft also the chord width
    assert body.inertia.ixx == pytest.approx(2 * rod + hub_x, rel=1e-12)
    assert body.inertia.izz == pytest.approx(2 * rod + 2 * m_b * c ** 2 / 12 + hub_z, rel=1e-12)
    assert body.inertia.iyy == pytest.approx(2 * m_b * c ** 2 / 12 + hub_x, rel=1e-12)


@pytest.mark.parametrize("blades,spin", [(1, 1), (3, -1), (4, 1)])
def test_derived_mass_properties_match_a_quadrature_of_the_mass_distribution(blades, spin):
    stations = [[0.1, 0.09], [0.5, 0.06], [1.0, 0.03]]             # a tapered chord table
    spec = spec_from_dict(rig(blades=blades, spin=spin, geometry__chord=stations,
                              blade={"mass_per_length": 0.5, "start": 0.1}))
    body = next(b for b in spec.bodies if b.name == "main")

    def chord(r):
        return float(np.interp(r, [s[0] for s in stations], [s[1] for s in stations]))

    hub_J = np.diag([0.4 * (3 * 0.04 ** 2 + 0.05 ** 2) / 12] * 2 + [0.4 * 0.04 ** 2 / 2])    # solid cylinder
    mass, d, J = quadrature_mass_properties(blades, spin, 0.8, [(0.1, 0.5), (0.5, 1.0)], chord, 0.5, 0.4, hub_J)
    assert body.mass == pytest.approx(mass, rel=1e-12)
    assert np.allclose(tensor(body.inertia.model_dump()), J, rtol=0, atol=1e-12 * np.trace(J))
    # the body frame sits at the centre of mass: the shaft (hub joint, blade roots) at −d
    joint = next(j for j in spec.joints if j.name == "main_hub")
    assert np.allclose(np.array(joint.child_point, dtype=float), -d, atol=1e-15)
    loads = [ld for ld in spec.loads if ld.body == "main"]
    assert [ld.name for ld in loads] == [f"main{chr(97 + k)}" for k in range(blades)]
    assert all(np.allclose(np.array(ld.root_point, dtype=float), -d, atol=1e-15) for ld in loads)
    # blade k at 90° + s·360°(k − 1)/N from x, in (−180°, 180°]
    for k, ld in enumerate(loads):
        phi = ld.blade_rotation[0].angle_deg
        want = math.radians(90.0 + spin * 360.0 * k / blades)
        assert -180.0 < phi <= 180.0
        assert (math.cos(math.radians(phi)), math.sin(math.radians(phi))) == pytest.approx(
            (math.cos(want), math.sin(want)), abs=1e-14)
    assert blade_azimuths(2, 1) == [90.0, -90.0] == blade_azimuths(2, -1)


def test_articulated_rotor_expands_into_hinged_blades_with_the_demo_blade_inertia():
    """flapping-rotor-demo's hand computation: a 0.15 kg blade from the hinge at e = 0.05 m to R = 0.75 m,
    chord 0.05 m: I_flap = m L²/12 = 0.006125, I_span = m c²/12 = 3.125e-05 about its centre of mass,
    the hinge 0.35 m inboard of it."""
    spec = spec_from_dict(rig(hub={"type": "articulated", "joint": "shaft", "hinge_offset": 0.05 / 0.75,
                                   "spring": {"stiffness": 20.0, "damping": 0.05},
                                   "mass": 0.3, "inertia": [0.001, 0.001, 0.0015]},
                              blades=4, geometry={"radius": 0.75, "root_cutout": 0.1, "chord": 0.05},
                              blade={"mass": 0.15}, rotor_accel="omega_dot", spin=-1, azimuth=0.3))
    names = [b.name for b in spec.bodies]
    assert names == ["stand", "main", "main_blade1", "main_blade2", "main_blade3", "main_blade4"]
    blade = spec.bodies[2]
    assert blade.mass == 0.15
    assert blade.inertia.iyy == pytest.approx(0.006125, rel=1e-12)
    assert blade.inertia.ixx == pytest.approx(3.125e-05, rel=1e-12)
    assert blade.inertia.izz == pytest.approx(0.006125 + 3.125e-05, rel=1e-12)    # thin plate: I_z = I_x + I_y
    hinges = [j for j in spec.joints if j.name.startswith("main_hinge")]
    assert [j.parent for j in hinges] == ["main"] * 4 and hinges[0].child_point == pytest.approx([-0.35, 0, 0])
    for j, phi in zip(hinges, blade_azimuths(4, -1)):
        # the hinge at e on the blade's radial line, its axis along the chord
        assert j.parent_point == pytest.approx([0.05 * math.cos(math.radians(phi)), 0.05 * math.sin(math.radians(phi)), 0],
                                               abs=1e-15)
        assert j.axis == [0.0, 1.0, 0.0] and j.spring.stiffness == 20.0
    shaft = next(j for j in spec.joints if j.name == "shaft")
    motion = shaft.motions_[0]
    assert shaft.type == "prescribed" and motion.axis == [0.0, 0.0, -1.0]          # spin -1: about -z
    assert (motion.signal.rate, motion.signal.accel, motion.signal.initial) == ("omega", "omega_dot", 0.3)
    # each blade load on its blade body, the shaft axis 0.4 m inboard of the blade's centre of mass
    loads = [ld for ld in spec.loads if ld.type == "rotor_blade"]
    assert [(ld.name, ld.body) for ld in loads] == [(f"main{c}", f"main_blade{k}") for k, c in enumerate("abcd", 1)]
    assert loads[0].root_point == pytest.approx([-0.4, 0, 0]) and loads[0].blade_rotation == []
    assert loads[0].rotor.blades == 4 and loads[0].rotor.rotation == -1 and loads[0].collective == "theta"


@pytest.mark.parametrize("changes,pattern", [
    ({"parent": "tower"}, r"rotors\[0\]\.parent: unknown body 'tower'"),
    ({"hub_point": "mast"}, r"rotors\[0\]\.hub_point: 'stand' has no point 'mast'"),
    ({"blades": 0}, r"rotors\[0\]\.blades: .*greater than or equal to 1"),
    ({"geometry__root_cutout": 1.2}, r"rotors\[0\]\.geometry.*root cut-out r_0 = 1\.2 must be < 1"),
    ({"blade": {"mass": -0.3}}, r"rotors\[0\]\.blade\.mass: .*greater than 0"),
    ({"mass": -1.0}, r"rotors\[0\]: mass: mass must be > 0 kg"),
    ({"blade": None}, r"rotors\[0\]: blade: without the blade's mass the rotor body's mass and inertia must be given"),
    ({"rotor_speed": "theta_dot"}, r"rotors\[0\]\.rotor_speed: 'theta_dot' is not a declared input"),
    ({"hub": {"type": "teetering"}, "blades": 3}, r"rotors\[0\]: blades: a teetering hub carries 2 blades, got 3"),
    ({"hub": {"type": "articulated", "hinge_offset": 0.3, "mass": 0.3, "radius": 0.05, "height": 0.05}},
     r"rotors\[0\]: hub.hinge_offset = 0\.3 lies outboard of the root cut-out"),
    ({"hub": {"type": "articulated", "mass": 0.3}}, r"rotors\[0\]: hub\.inertia: an articulated hub .* needs an inertia"),
    ({"geometry__blades": 2}, r"rotors\[0\]: geometry\.blades: give the rotor's blades on the rotor entry"),
    ({"collective": "pitch"}, r"rotors\[0\]\.collective: 'pitch' is neither .* \(in the generated load 'maina'\)"),
    ({"density": "rho"}, r"rotors\[0\]\.density: 'rho' is neither"),
    ({"name": "stand"}, r"bodies\[1\]\.name: duplicate name 'stand' \(generated as 'stand' by rotors\[0\] 'stand'\)"),
])
def test_bad_rotor_entries_name_the_entry_and_field(changes, pattern):
    with pytest.raises(SpecError, match=pattern):
        spec_from_dict(rig(**changes))


def test_articulated_blade_flaps_at_the_hinge_offset_frequency():
    """A uniform blade on a flap hinge at e R without spring, spinning at Ω in vacuum: the centrifugal
    stiffness gives ν² = 1 + e R S_β/I_β = 1 + 3e/(2(1 − e)) (I_β = m L²/3, S_β = m L/2 about the hinge,
    L = (1 − e) R; thin plate: I_lag − I_span = I_β; the rotating flap frequency with hinge offset of
    Leishman, *Principles of Helicopter Aerodynamics*, ch. 4). Checks the
    generated hinge position, blade frame and inertia together; one build, two graph evaluations."""
    import rotorlab

    e, omega = 0.1, 100.0
    data = rig(hub={"type": "articulated", "hinge_offset": e, "mass": 0.3, "inertia": [0.001, 0.001, 0.0015]},
               geometry={"radius": 0.75, "root_cutout": 0.15, "chord": 0.05}, blade={"mass": 0.15},
               density=0.0, inflow="none")
    data["gravity"] = 0.0
    model = rotorlab.build_model(spec_from_dict(data))
    names = model.state_names
    assert names == ["main_hub.azimuth", "main_hinge1.flap", "main_hinge2.flap",
                     "main_hinge1.flap_rate", "main_hinge2.flap_rate"]
    u = {"omega": omega, "theta": 0.0}
    beta = 1e-4
    at_rest = model.state_derivative(0.0, model.make_state({}), u)
    flapped = model.state_derivative(0.0, model.make_state({"main_hinge1.flap": beta}), u)
    k = names.index("main_hinge1.flap_rate")
    assert abs(at_rest[k]) < 1e-9
    nu_squared = -(flapped[k] - at_rest[k]) / beta / omega ** 2
    assert nu_squared == pytest.approx(1 + 1.5 * e / (1 - e), rel=1e-6)
