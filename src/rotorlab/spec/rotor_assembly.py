"""Rotors as assemblies: a rotor described once (``rotors:`` of a vehicle) expands into its hub joint,
blade bodies and ``rotor_blade`` loads before the vehicle is validated.

Hub types (the hub frame H: origin on the shaft at ``hub_point``, z_H down the shaft, oriented by
``parent_rotation`` like a joint's J_P; ``spin`` is the sense of Ω about +z_H):

* ``teetering`` (seed 000, Figs. 6-7): one rotor body on a universal joint whose first axis is the
  prescribed azimuth about ±z_H and whose second is the teeter about the rotor's x axis (spring and
  damper ``hub.spring``); two blades along ±y of the rotor, each a ``rotor_blade`` load on the rotor body.
* ``articulated``: a hub body on a prescribed rotation, one blade body per blade on a revolute flap
  hinge at ``hinge_offset`` R from the shaft (axis along the chord, positive flap lifts the tip;
  spring and damper ``hub.spring``), each blade body carrying its ``rotor_blade`` load.
* ``rigid``: hub and blades are one body on a prescribed rotation (a hingeless, rigid rotor).

Blade k (k = 1..N) lies at φ_k = 90° + s·360°(k − 1)/N about z_H from x_H (blade 1 along +y_H, the
following blades ahead of it in the direction of rotation), normalised to (−180°, 180°].

Names (deterministic, from the rotor's ``name`` n): the rotor (teetering, rigid) or hub (articulated)
body ``n``; the hub joint ``hub.joint`` (default ``n_hub``) with coordinates ``azimuth`` (and ``flap``
for a teetering hub); the articulated blade bodies ``n_blade<k>`` on joints ``n_hinge<k>`` with the
coordinate ``flap``; the blade loads ``na``, ``nb``, ... (blade A, B, ...; e.g. ``rotor1a``).

Mass properties (unless ``mass``/``inertia`` are given, which replace them): each blade is a uniform
slender plate of mass per length μ from ``blade.start`` R to R (chord c(r) wide, mass centred on the
span axis, no thickness). About the shaft point, in blade axes (x span, y chord, z down the shaft),

    m_b = μ (R − r_s),   S_1 = μ (R² − r_s²)/2,   I_flap = μ (R³ − r_s³)/3,   I_chord = ∫ μ c²/12 dy,
    J = diag(I_chord, I_flap, I_flap + I_chord)

(I_flap is the slender rod from r_s to R about the shaft, m_b (R³ − r_s³)/(3 (R − r_s)): the rod's
m L²/12 about its centre moved by the parallel-axis theorem; the chord term is the thin plate's,
and I_lag = I_flap + I_chord the perpendicular-axis theorem). The hub is a point mass on the shaft, or a
solid cylinder about the shaft (I_z = m r²/2, I_x = I_y = m (3r² + h²)/12) or a given inertia. The
rotor body's inertia is Σ_k R_z(φ_k) J R_z(φ_k)ᵀ plus the hub's, moved to the common centre of mass
by the parallel-axis theorem (J_G = J_O − M (|d|² 1 − d dᵀ)); an articulated blade's is J about its own
centre of mass at y_c = S_1/m_b.
"""

from __future__ import annotations

import math
import re
from typing import Any, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from .body import OptionalInertiaInput
from .joints import AxisAngle, SpringSpec, rotation_matrix
from .rotor import RotorSpec
from .rotor_loads import InflowDistribution
from .scalars import NAME_PATTERN, Scalar, Vec3

__all__ = ["HubSpec", "BladeMassSpec", "RotorAssemblySpec", "MassProperties", "expand_rotors",
           "rotor_mass_properties", "blade_mass_properties", "blade_azimuths", "blade_letter", "assembly_names",
           "locate_in_rotors"]

_STRICT = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class HubSpec(BaseModel):
    """The hub of a rotor assembly: its type, joint name, spring, hinge offset and mass."""

    model_config = _STRICT
    type: Literal["teetering", "articulated", "rigid"] = Field(
        description="teetering: universal joint (prescribed azimuth, sprung teeter), one rotor body, 2 blades; "
                    "articulated: prescribed hub body and a sprung flap hinge per blade; rigid: one body")
    joint: str | None = Field(None, pattern=NAME_PATTERN, description="Name of the hub joint (default '<rotor>_hub')")
    spring: SpringSpec | None = Field(None, description="Teeter spring and damper (teetering) or each flap "
                                                        "hinge's (articulated)")
    hinge_offset: float = Field(0.0, ge=0, lt=1, description="Flap hinge offset e as a fraction of R (articulated)")
    mass: float = Field(0.0, ge=0, description="Hub mass [kg] (a point mass on the shaft unless radius/height "
                                               "or inertia are given)")
    radius: float | None = Field(None, gt=0, description="Hub as a solid cylinder about the shaft: radius [m]")
    height: float | None = Field(None, gt=0, description="... and height along the shaft [m]")
    inertia: OptionalInertiaInput = Field(None, description="Hub inertia about its centre, hub axes [kg m^2] "
                                                          "(instead of radius/height)")

    @model_validator(mode="after")
    def _consistent(self):
        if (self.radius is None) != (self.height is None):
            raise ValueError("radius and height: give both (a solid cylinder hub) or neither")
        if self.radius is not None and self.inertia is not None:
            raise ValueError("inertia: give the hub's inertia or its radius and height, not both")
        if self.type != "articulated" and self.hinge_offset != 0.0:
            raise ValueError(f"hinge_offset: a {self.type} hub has no flap hinges (hinge_offset is for "
                             f"type: articulated)")
        if self.type == "rigid" and self.spring is not None:
            raise ValueError("spring: a rigid hub has no hinge to carry a spring")
        return self


class BladeMassSpec(BaseModel):
    """Mass of one blade, uniform along the span from ``start`` R to the tip."""

    model_config = _STRICT
    mass: float | None = Field(None, gt=0, description="Blade mass m_b [kg] (or mass_per_length)")
    mass_per_length: float | None = Field(None, gt=0, description="Mass per unit span μ [kg/m] (or mass)")
    start: float | None = Field(None, ge=0, lt=1, description="Where the blade's mass begins, fraction of R "
                                                              "(default: the hinge offset, 0 without hinges)")
    inertia: OptionalInertiaInput = Field(None, description="Articulated blades: inertia about the blade's centre "
                                                          "of mass in blade axes, replacing the derived one")

    @model_validator(mode="after")
    def _one_of(self):
        if (self.mass is None) == (self.mass_per_length is None):
            raise ValueError("give the blade's mass or its mass_per_length (exactly one)")
        return self


class RotorAssemblySpec(BaseModel):
    """One rotor: hub, blades, geometry, mass and blade-element options; expands into bodies, joints
    and ``rotor_blade`` loads (module docstring)."""

    model_config = _STRICT
    name: str = Field(pattern=NAME_PATTERN, description="Rotor name: the rotor (or hub) body's name and the "
                                                        "prefix of every generated name")
    parent: str = Field(description="Body carrying the shaft, or 'world'")
    hub_point: Union[str, Vec3] = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                        description="Hub on the parent: a named point or coordinates [m]")
    parent_rotation: list[AxisAngle] = Field(default_factory=list,
                                             description="Orientation of the shaft frame in the parent (z_H down "
                                                         "the shaft)")
    spin: Literal[1, -1] = Field(1, description="Sense of rotation about +z_H (the blades' rotor.rotation)")
    rotor_speed: str = Field(pattern=NAME_PATTERN, description="Input giving Ω [rad/s]")
    rotor_accel: str | None = Field(None, pattern=NAME_PATTERN, description="Input giving dΩ/dt (0 if omitted)")
    azimuth: float = Field(0.0, description="Initial azimuth of the hub [rad]")
    hub: HubSpec
    blades: int = Field(ge=1, description="Number of blades N_b")
    geometry: RotorSpec = Field(description="Rotor geometry and airfoil (a rotor description without blades "
                                            "and rotation: they come from blades and spin)")
    blade: BladeMassSpec | None = Field(None, description="Blade mass (derives the mass properties)")
    mass: Scalar | None = Field(None, description="Teetering/rigid: mass of the rotor body [kg], replacing the "
                                                  "derived one")
    inertia: OptionalInertiaInput = Field(None, description="Teetering/rigid: inertia of the rotor body about its "
                                                          "centre of mass, rotor axes, replacing the derived one")
    collective: Scalar = Field(0.0, description="Collective pitch θ_0 at 3/4 radius [rad] (number, parameter, "
                                                "input or derived signal)")
    density: Scalar | None = Field(None, description="Air density [kg/m^3]; default: the atmosphere at the hub")
    inflow: Literal["uniform", "bemt", "none"] = "uniform"
    inflow_distribution: InflowDistribution = "uniform"
    ground_effect: bool = False
    radial_points: int = Field(8, ge=2, le=40, description="Gauss-Legendre points along each blade")

    @model_validator(mode="before")
    @classmethod
    def _geometry_from_entry(cls, data):
        """The geometry takes its blade count and sense of rotation from the entry (one place each)."""
        if isinstance(data, dict) and isinstance(data.get("geometry"), dict):
            geometry = dict(data["geometry"])
            for key, source in (("blades", "blades"), ("rotation", "spin")):
                if key in geometry:
                    raise ValueError(f"geometry.{key}: give the rotor's {source} on the rotor entry, not in its "
                                     f"geometry")
            blades, spin = data.get("blades"), data.get("spin", 1)
            geometry["blades"] = blades if isinstance(blades, int) and not isinstance(blades, bool) and blades >= 1 \
                else 1
            geometry["rotation"] = spin if spin in (1, -1) else 1
            data = {**data, "geometry": geometry}
        return data

    @model_validator(mode="after")
    def _consistent(self):
        hub, geo = self.hub, self.geometry
        if geo.blades != self.blades or geo.rotation != self.spin:
            raise ValueError(f"geometry: blades {geo.blades} and rotation {geo.rotation} differ from the entry's "
                             f"blades {self.blades} and spin {self.spin}")
        if hub.type == "teetering" and self.blades != 2:
            raise ValueError(f"blades: a teetering hub carries 2 blades, got {self.blades} (use articulated or rigid)")
        if hub.type == "articulated":
            if self.mass is not None or self.inertia is not None:
                raise ValueError("mass/inertia: an articulated rotor has a hub and blade bodies; give hub.mass and "
                                 "hub.inertia (or radius, height) and blade.mass (and blade.inertia)")
            if self.blade is None:
                raise ValueError("blade: an articulated rotor needs the blade's mass (blade: {mass: ...})")
            if not hub.mass > 0:
                raise ValueError(f"hub.mass: an articulated hub is a body of its own and needs a mass > 0 kg, "
                                 f"got {hub.mass}")
            if hub.inertia is None and hub.radius is None:
                raise ValueError("hub.inertia: an articulated hub is a body of its own and needs an inertia "
                                 "(give inertia, or radius and height)")
            r0 = geo.root_cutout
            if isinstance(r0, float) and hub.hinge_offset > r0 + 1e-12:
                raise ValueError(f"hub.hinge_offset = {hub.hinge_offset} lies outboard of the root cut-out "
                                 f"r_0 = {r0}: the aerodynamic blade must lie outboard of the hinge")
        else:
            if self.blade is not None and self.blade.inertia is not None:
                raise ValueError("blade.inertia: only articulated blades are bodies of their own; give the rotor "
                                 "body's inertia on the entry")
            if self.blade is None and (self.mass is None or self.inertia is None):
                missing = " and ".join(k for k in ("mass", "inertia") if getattr(self, k) is None)
                raise ValueError(f"blade: without the blade's mass the rotor body's {missing} must be given")
        if self.blade is not None:
            start = self._blade_start()
            if start < hub.hinge_offset - 1e-12:
                raise ValueError(f"blade.start = {start} lies inboard of the flap hinge at {hub.hinge_offset}: an "
                                 f"articulated blade's mass lies outboard of its hinge")
        if isinstance(self.mass, float) and not self.mass > 0:
            raise ValueError(f"mass: mass must be > 0 kg, got {self.mass!r}")
        return self

    def _blade_start(self) -> float:
        if self.blade is not None and self.blade.start is not None:
            return self.blade.start
        return self.hub.hinge_offset

    @property
    def hub_joint(self) -> str:
        return self.hub.joint or f"{self.name}_hub"


# ------------------------------------------------------------------------------------------ mass properties
class MassProperties(BaseModel):
    """Mass, centre of mass and inertia of a rigid body (numbers)."""

    model_config = _STRICT
    mass: float = Field(description="[kg]")
    center: list[float] = Field(description="Centre of mass from the reference point [m]")
    inertia: list[list[float]] = Field(description="Inertia tensor about the centre of mass [kg m^2], rows")

    def inertia_fields(self) -> dict[str, float]:
        """The ``InertiaSpec`` fields (products I_xy = ∫xy dm, so the tensor entry is −I_xy)."""
        J = self.inertia
        return {"ixx": J[0][0], "iyy": J[1][1], "izz": J[2][2],
                "ixy": _clean(-J[0][1]), "ixz": _clean(-J[0][2]), "iyz": _clean(-J[1][2])}


def _clean(v: float) -> float:
    return v + 0.0          # no negative zero (the description's hash would differ)


def _number(value, path: str) -> float:
    if isinstance(value, str):
        raise ValueError(f"{path}: derived mass properties need a number, got the name {value!r} (give the "
                         f"masses and inertias explicitly to keep it symbolic)")
    return float(value)


def _chord_squared_integral(rotor: RotorSpec, start: float) -> float:
    """∫ c(r)² dr from ``start`` to 1 (r = y/R): Simpson's rule on each piece where the chord is linear
    (exact: c² is quadratic there)."""
    chord = rotor.chord
    if not isinstance(chord, tuple):
        return _number(chord, "geometry.chord") ** 2 * (1.0 - start)
    breaks = sorted({start, 1.0, *(st.r for st in chord if start < st.r < 1.0)})
    total = 0.0
    for a, b in zip(breaks, breaks[1:]):
        ca, cm, cb = rotor.chord_at(a), rotor.chord_at(0.5 * (a + b)), rotor.chord_at(b)
        total += (b - a) * (ca * ca + 4 * cm * cm + cb * cb) / 6.0
    return total


def blade_mass_properties(rotor: RotorSpec, blade: BladeMassSpec, start: float) -> tuple[float, float, list[float]]:
    """(m_b, S_1, [I_chord, I_flap, I_lag]) of one uniform blade from ``start`` R to R about the shaft
    point in blade axes (module docstring) [kg, kg m, kg m^2]."""
    R = _number(rotor.radius, "geometry.radius")
    r_s = start * R
    length = R - r_s
    mu = blade.mass_per_length if blade.mass_per_length is not None else blade.mass / length
    m_b = blade.mass if blade.mass is not None else mu * length
    s1 = mu * (R * R - r_s * r_s) / 2.0
    i_flap = mu * (R ** 3 - r_s ** 3) / 3.0
    i_chord = mu * R * _chord_squared_integral(rotor, start) / 12.0
    return m_b, s1, [i_chord, i_flap, i_flap + i_chord]


def blade_azimuths(blades: int, spin: int) -> list[float]:
    """φ_k [deg] of blade k about z_H from x_H: 90° + s·360°(k − 1)/N in (−180°, 180°]."""
    out = []
    for k in range(blades):
        phi = math.fmod(90.0 + spin * 360.0 * k / blades, 360.0)
        if phi > 180.0:
            phi -= 360.0
        elif phi <= -180.0:
            phi += 360.0
        out.append(phi + 0.0)
    return out


def _hub_inertia(hub: HubSpec) -> list[list[float]]:
    if hub.inertia is not None:
        f = {k: _number(getattr(hub.inertia, k), f"hub.inertia.{k}") for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
        return [[f["ixx"], -f["ixy"], -f["ixz"]], [-f["ixy"], f["iyy"], -f["iyz"]], [-f["ixz"], -f["iyz"], f["izz"]]]
    if hub.radius is not None:
        r, h, m = hub.radius, hub.height, hub.mass
        side = m * (3 * r * r + h * h) / 12.0
        return [[side, 0.0, 0.0], [0.0, side, 0.0], [0.0, 0.0, m * r * r / 2.0]]
    return [[0.0] * 3 for _ in range(3)]


def _snap(J: list[list[float]]) -> list[list[float]]:
    """Round-off of the blade sums (cos 90° = 6e-17) to exact zeros, relative to the trace."""
    scale = abs(J[0][0]) + abs(J[1][1]) + abs(J[2][2])
    return [[0.0 if abs(v) <= 1e-13 * scale else v for v in row] for row in J]


def rotor_mass_properties(rotor: RotorAssemblySpec) -> MassProperties:
    """Derived mass properties of the rotor body of a teetering or rigid rotor (blades and hub), in
    rotor axes about the centre of mass, centre from the hub point (module docstring)."""
    m_b, s1, (i_c, i_f, i_l) = blade_mass_properties(rotor.geometry, rotor.blade, rotor._blade_start())
    J_blade = [[i_c, 0.0, 0.0], [0.0, i_f, 0.0], [0.0, 0.0, i_l]]
    J = _hub_inertia(rotor.hub)
    first = [0.0, 0.0, 0.0]
    for phi in blade_azimuths(rotor.blades, rotor.spin):
        Rz = rotation_matrix([AxisAngle(axis="z", angle_deg=phi)])
        RJ = [[sum(Rz[i][k] * J_blade[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
        for i in range(3):
            for j in range(3):
                J[i][j] += sum(RJ[i][k] * Rz[j][k] for k in range(3))
            first[i] += s1 * Rz[i][0]
    mass = rotor.blades * m_b + rotor.hub.mass
    d = [0.0 if abs(v) <= 1e-13 * s1 * rotor.blades else v / mass for v in first]
    dd = sum(v * v for v in d)
    J_G = [[J[i][j] - mass * ((dd if i == j else 0.0) - d[i] * d[j]) for j in range(3)] for i in range(3)]
    return MassProperties(mass=mass, center=d, inertia=_snap(J_G))


def _articulated_blade(rotor: RotorAssemblySpec) -> tuple[float, float, list[list[float]]]:
    """(m_b, y_c, inertia about the blade's centre of mass in blade axes) of an articulated blade."""
    m_b, s1, (i_c, i_f, i_l) = blade_mass_properties(rotor.geometry, rotor.blade, rotor._blade_start())
    y_c = s1 / m_b
    return m_b, y_c, [[i_c, 0.0, 0.0], [0.0, i_f - m_b * y_c * y_c, 0.0], [0.0, 0.0, i_l - m_b * y_c * y_c]]


# ------------------------------------------------------------------------------------------ expansion
def blade_letter(k: int) -> str:
    """a, b, ..., z, aa, ab, ... for blade k = 0, 1, ..."""
    out = ""
    k += 1
    while k:
        k, rem = divmod(k - 1, 26)
        out = chr(97 + rem) + out
    return out


def assembly_names(rotor: RotorAssemblySpec) -> dict[str, list[str]]:
    """The names of the bodies, joints and loads a rotor expands into."""
    letters = [f"{rotor.name}{blade_letter(k)}" for k in range(rotor.blades)]
    if rotor.hub.type == "articulated":
        blades = range(1, rotor.blades + 1)
        return {"bodies": [rotor.name, *(f"{rotor.name}_blade{k}" for k in blades)],
                "joints": [rotor.hub_joint, *(f"{rotor.name}_hinge{k}" for k in blades)], "loads": letters}
    return {"bodies": [rotor.name], "joints": [rotor.hub_joint], "loads": letters}


def _blade_load(rotor: RotorAssemblySpec, name: str, body: str, root: list, rotation: list) -> dict:
    return {"type": "rotor_blade", "name": name, "body": body, "root_point": root, "blade_rotation": rotation,
            "rotor": rotor.geometry, "rotor_speed": rotor.rotor_speed, "collective": rotor.collective,
            "density": rotor.density, "inflow": rotor.inflow, "inflow_distribution": rotor.inflow_distribution,
            "ground_effect": rotor.ground_effect, "radial_points": rotor.radial_points}


def _expand_one(rotor: RotorAssemblySpec) -> tuple[list[dict], list[dict], list[dict]]:
    names = assembly_names(rotor)
    spin_axis = "z" if rotor.spin == 1 else "-z"
    signal = {"type": "input_rate", "rate": rotor.rotor_speed, "initial": rotor.azimuth}
    if rotor.rotor_accel is not None:
        signal["accel"] = rotor.rotor_accel
    common = {"name": rotor.hub_joint, "parent": rotor.parent, "child": rotor.name, "parent_point": rotor.hub_point,
              "parent_rotation": rotor.parent_rotation}
    phis = blade_azimuths(rotor.blades, rotor.spin)
    hub = rotor.hub
    if hub.type == "articulated":
        hub_body = {"name": rotor.name, "mass": hub.mass, "inertia": MassProperties(
            mass=hub.mass, center=[0.0] * 3, inertia=_hub_inertia(hub)).inertia_fields()}
        joint = {**common, "type": "prescribed", "motions": [
            {"kind": "rotation", "axis": spin_axis, "coordinate": "azimuth", "signal": signal}]}
        m_b, y_c, J_b = _articulated_blade(rotor)
        blade_mass = rotor.blade.mass if rotor.blade.mass is not None else m_b
        blade_inertia = rotor.blade.inertia.model_dump() if rotor.blade.inertia is not None else \
            MassProperties(mass=m_b, center=[y_c, 0.0, 0.0], inertia=J_b).inertia_fields()
        R = _number(rotor.geometry.radius, "geometry.radius")
        e = hub.hinge_offset * R
        bodies, joints, loads = [hub_body], [joint], []
        for k, phi in enumerate(phis):
            body, hinge = names["bodies"][k + 1], names["joints"][k + 1]
            rot = [{"axis": "z", "angle_deg": phi}]
            Rz = rotation_matrix([AxisAngle(axis="z", angle_deg=phi)])
            bodies.append({"name": body, "mass": blade_mass, "inertia": blade_inertia})
            joints.append({"name": hinge, "type": "revolute", "parent": rotor.name, "child": body,
                           "parent_point": [_clean(e * Rz[0][0]), _clean(e * Rz[1][0]), 0.0], "parent_rotation": rot,
                           "child_point": [_clean(e - y_c), 0.0, 0.0], "axis": "y", "coordinate": "flap",
                           **({"spring": hub.spring} if hub.spring is not None else {})})
            loads.append(_blade_load(rotor, names["loads"][k], body, [_clean(-y_c), 0.0, 0.0], []))
        return bodies, joints, loads
    if rotor.mass is not None and rotor.inertia is not None:
        mass, inertia, center = rotor.mass, rotor.inertia.model_dump(), [0.0, 0.0, 0.0]
        if rotor.blade is not None and rotor.blades == 1:       # 2 or more equal blades: centre on the shaft
            center = rotor_mass_properties(rotor).center
    else:
        props = rotor_mass_properties(rotor)
        mass = rotor.mass if rotor.mass is not None else props.mass
        inertia = rotor.inertia.model_dump() if rotor.inertia is not None else props.inertia_fields()
        center = props.center
    # the body's frame has its origin at the centre of mass: the shaft point is at −d
    shaft = [_clean(-c) for c in center]
    body = {"name": rotor.name, "mass": mass, "inertia": inertia}
    if hub.type == "teetering":
        flap = {"axis": "x", "coordinate": "flap", **({"spring": hub.spring} if hub.spring is not None else {})}
        joint = {**common, "type": "universal", "axes": [
            {"axis": spin_axis, "coordinate": "azimuth", "prescribed": signal}, flap]}
    else:
        joint = {**common, "type": "prescribed", "motions": [
            {"kind": "rotation", "axis": spin_axis, "coordinate": "azimuth", "signal": signal}]}
    if any(shaft):
        joint["child_point"] = shaft
    loads = [_blade_load(rotor, names["loads"][k], rotor.name, shaft, [{"axis": "z", "angle_deg": phi}])
             for k, phi in enumerate(phis)]
    return [body], [joint], loads


def _error(loc: tuple, message: str, value: Any = None) -> ValidationError:
    return ValidationError.from_exception_data("VehicleSpec", [
        {"type": "value_error", "loc": loc, "input": value, "ctx": {"error": ValueError(message)}}])


def _field(item, key: str, default=None):
    return item.get(key, default) if isinstance(item, dict) else getattr(item, key, default)


def expand_rotors(data: Any) -> Any:
    """A raw vehicle mapping with each ``rotors:`` entry validated and expanded: its bodies, joints and
    loads appended to the description's (in the order of the entries), the validated entries kept under
    ``rotors``. Errors name the entry and field (``rotors[1].parent: ...``)."""
    if not isinstance(data, dict) or not data.get("rotors"):
        return data
    raw = data["rotors"]
    if not isinstance(raw, (list, tuple)):
        raise _error(("rotors",), f"rotors must be a list, got {type(raw).__name__}", raw)
    bodies = list(data.get("bodies") or [])
    joints = list(data.get("joints") or [])
    loads = list(data.get("loads") or [])
    known = {_field(b, "name"): b for b in bodies if isinstance(_field(b, "name"), str)}
    inputs = {_field(u, "name") for u in (data.get("inputs") or [])}
    validated = []
    for i, item in enumerate(raw):
        if isinstance(item, RotorAssemblySpec):
            rotor = item
        else:
            try:
                rotor = RotorAssemblySpec.model_validate(item)
            except ValidationError as err:
                raise ValidationError.from_exception_data(err.title, [
                    {"type": e["type"], "loc": ("rotors", i, *e["loc"]), "input": e["input"],
                     **({"ctx": e["ctx"]} if "ctx" in e else {})} for e in err.errors()]) from None
        if rotor.parent != "world" and rotor.parent not in known:
            raise _error(("rotors", i, "parent"), f"unknown body {rotor.parent!r} (bodies: {sorted(known)})",
                         rotor.parent)
        if isinstance(rotor.hub_point, str):
            points = {} if rotor.parent == "world" else (_field(known[rotor.parent], "points") or {})
            if rotor.hub_point not in points:
                raise _error(("rotors", i, "hub_point"), f"{rotor.parent!r} has no point {rotor.hub_point!r} "
                             f"(points: {sorted(points)})", rotor.hub_point)
        for key in ("rotor_speed", "rotor_accel"):
            value = getattr(rotor, key)
            if value is not None and value not in inputs:
                raise _error(("rotors", i, key), f"{value!r} is not a declared input (inputs: {sorted(inputs)})",
                             value)
        try:
            new_bodies, new_joints, new_loads = _expand_one(rotor)
        except ValueError as err:
            raise _error(("rotors", i), str(err)) from None
        bodies += new_bodies
        joints += new_joints
        loads += new_loads
        validated.append(rotor)
    return {**data, "rotors": validated, "bodies": bodies, "joints": joints, "loads": loads}


#: fields of a generated blade load that come from a field of the rotor entry
_LOAD_FIELDS = {"collective": "collective", "density": "density", "rotor_speed": "rotor_speed", "rotor": "geometry"}


def locate_in_rotors(rotors: list[RotorAssemblySpec], spec, message: str) -> str:
    """Point a whole-vehicle error about a generated body, joint or load at the rotor entry that made it
    (the generated items follow the explicit ones, rotor by rotor): ``loads[3].collective: ...`` becomes
    ``rotors[1].collective: ... (in the generated load 'rotor2b')``."""
    match = re.match(r"(bodies|joints|loads)\[(\d+)\](?:\.(\w+))?", message)
    if not match or not rotors:
        return message
    kind, index, field = match.group(1), int(match.group(2)), match.group(3)
    counts = [len(assembly_names(rotor)[kind]) for rotor in rotors]
    first = len(getattr(spec, kind)) - sum(counts)
    for i, (rotor, count) in enumerate(zip(rotors, counts)):
        if first <= index < first + count:
            name = getattr(getattr(spec, kind)[index], "name", "")
            what = {"bodies": "body", "joints": "joint", "loads": "load"}[kind]
            if kind == "loads" and field in _LOAD_FIELDS:
                rest = message[match.end():]
                return f"rotors[{i}].{_LOAD_FIELDS[field]}{rest} (in the generated {what} {name!r})"
            return f"{message} (generated as {name!r} by rotors[{i}] {rotor.name!r})"
        first += count
    return message
