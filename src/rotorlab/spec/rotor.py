"""Rotor descriptions: blades, radius, root cut-out, chord and twist distributions, airfoil polar.

Geometry is non-dimensional in span, r = y/R ∈ [r_0, 1]. The pitch of a section is
θ(r) = θ_0 + θ_tw(r) with the twist given as a linear rate (``twist``, θ_tw = twist·(r − 0.75), so the
collective is the pitch at 3/4 radius) or as a table. Angles in rad, lengths in m.

In a vehicle, the radius, a constant chord, a linear twist rate and the lift-curve slope may name a
parameter (like every other scalar), so that they stay symbolic in the model's graph and can be
identified or swept without a rebuild; :meth:`RotorSpec.with_values` replaces the names by values
or graph symbols. The root cut-out (the integration domain) and chord/twist tables stay numbers.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, field_validator, model_validator

from .scalars import NAME_PATTERN, Scalar, SymbolRef, require_positive

__all__ = ["AirfoilSpec", "SpanStation", "RotorSpec", "CoaxialSpec", "RotorPerformanceSpec", "WakeContraction",
           "WAKE_CONTRACTION_OPTIONS"]

_STRICT = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

#: the named wake contractions accepted besides a number (rotorlab.aero.coaxial.wake_contraction_at)
WAKE_CONTRACTION_OPTIONS = ("actuator_disc",)


def _check_wake_contraction(value):
    if isinstance(value, str) and value not in WAKE_CONTRACTION_OPTIONS:
        raise ValueError(f"wake_contraction: {value!r} is not a wake contraction; give a number r_c in (0, 1] "
                         f"or one of {', '.join(repr(o) for o in WAKE_CONTRACTION_OPTIONS)}")
    if isinstance(value, (int, float)) and not isinstance(value, bool) and not 0 < value <= 1:
        raise ValueError(f"wake_contraction: r_c = {value} must lie in (0, 1] (or be "
                         f"{', '.join(repr(o) for o in WAKE_CONTRACTION_OPTIONS)})")
    return value


#: radius of the upper wake at the lower rotor: a number r_c = R_c/R, or ``actuator_disc`` for the
#: contraction of a uniformly loaded actuator disc's slipstream at the rotor spacing
#: (r_c = (1 + ζ/√(ζ² + 1))^(−1/2), ζ = z/R; docs/rotors.md)
WakeContraction = Annotated[Union[Annotated[float, Field(gt=0, le=1)], Literal["actuator_disc"]],
                            BeforeValidator(_check_wake_contraction)]


class AirfoilSpec(BaseModel):
    """Section aerodynamics: C_l = a (α − α_0) (capped at ±cl_max), C_d = cd0 + cd1 α + cd2 α²."""

    model_config = _STRICT
    lift_slope: Scalar = Field(5.73, description="Lift-curve slope a [1/rad], > 0 (a number, or in a vehicle a "
                                                 "parameter name)")
    alpha_zero_lift: float = Field(0.0, description="Zero-lift angle α_0 [rad]")
    cd0: float = Field(0.011, ge=0, description="Profile drag coefficient at α = 0 [-]")
    cd1: float = Field(0.0, description="Linear drag coefficient [1/rad]")
    cd2: float = Field(1.0, ge=0, description="Quadratic drag coefficient [1/rad^2]")
    cl_max: float | None = Field(None, gt=0, description="Maximum section lift coefficient [-] (no stall if omitted)")

    @field_validator("lift_slope")
    @classmethod
    def _lift_slope_positive(cls, value):
        require_positive(value, "lift_slope", "1/rad")
        return value


class SpanStation(BaseModel):
    """A value at a radial station r = y/R."""

    model_config = _STRICT
    r: float = Field(ge=0, le=1, description="Radial station y/R [-]")
    value: float = Field(description="Value at the station (chord [m] or twist [rad])")


def _table(value):
    if isinstance(value, (list, tuple)):
        rows = []
        for item in value:
            if isinstance(item, dict):
                rows.append(item)
            elif isinstance(item, (list, tuple)) and len(item) == 2:
                rows.append({"r": item[0], "value": item[1]})
            else:
                rows.append(item)
        return rows
    return value


class RotorSpec(BaseModel):
    """One rotor. ``rotation`` is the sense of Ω about the hub z axis (+1 right-handed)."""

    model_config = _STRICT
    name: str = Field("rotor", pattern=NAME_PATTERN)
    blades: int = Field(ge=1, description="Number of blades N_b")
    radius: Scalar = Field(description="Tip radius R [m], > 0 (a number, or in a vehicle a parameter name)")
    root_cutout: float = Field(0.0, ge=0, description="Root cut-out r_0 = y_0/R [-], 0 <= r_0 < 1")
    # tables are tuples: a rotor is frozen and hashable, so the aerodynamic functions built from it
    # can be cached per rotor (bemt_function, coaxial_function)
    chord: Union[Scalar, tuple[SpanStation, ...]] = Field(
        description="Chord c [m]: constant (a number or a parameter name), or a table over r")
    twist: Union[Scalar, tuple[SpanStation, ...]] = Field(
        0.0, description="Linear twist rate θ_tw [rad] (θ = θ_0 + θ_tw (r − 0.75); a number or a parameter name), "
                         "or a table of twist [rad] over r")
    airfoil: AirfoilSpec = Field(default_factory=AirfoilSpec)
    rotation: Literal[1, -1] = Field(1, description="Sense of rotation about the hub z axis")
    tip_loss: bool = Field(True, description="Prandtl tip-loss factor in BEMT")
    root_loss: bool = Field(True, description="Prandtl root-loss factor in BEMT")

    @field_validator("chord", "twist", mode="before")
    @classmethod
    def _tables(cls, value):
        return _table(value)

    @field_validator("radius")
    @classmethod
    def _radius_positive(cls, value):
        require_positive(value, "radius", "m")
        return value

    @field_validator("chord")
    @classmethod
    def _chord_positive(cls, value):
        if isinstance(value, str):
            return value
        if isinstance(value, float):
            if not value > 0:
                raise ValueError(f"chord must be > 0 m, got {value!r}")
        else:
            if len(value) < 2:
                raise ValueError("a chord table needs at least 2 stations")
            for i, st in enumerate(value):
                if not st.value > 0:
                    raise ValueError(f"chord[{i}]: chord must be > 0 m, got {st.value!r}")
        return value

    @model_validator(mode="after")
    def _geometry(self):
        if not self.root_cutout < 1.0:
            raise ValueError(f"root_cutout: the root cut-out r_0 = {self.root_cutout!r} must be < 1 (a fraction of the radius)")
        for name in ("chord", "twist"):
            table = getattr(self, name)
            if isinstance(table, tuple):
                rs = [st.r for st in table]
                if any(b <= a for a, b in zip(rs, rs[1:])):
                    raise ValueError(f"{name}: stations must have increasing r, got {rs}")
                if rs[0] > self.root_cutout + 1e-12 or rs[-1] < 1.0 - 1e-12:
                    raise ValueError(f"{name}: the table must cover r = {self.root_cutout} to 1, got {rs[0]} to {rs[-1]}")
        return self

    def symbolic_fields(self) -> list[str]:
        """Paths of the fields that name a parameter (e.g. ``['radius', 'airfoil.lift_slope']``)."""
        fields = [f for f in ("radius", "chord", "twist") if isinstance(getattr(self, f), SymbolRef)]
        return fields + (["airfoil.lift_slope"] if isinstance(self.airfoil.lift_slope, SymbolRef) else [])

    def with_values(self, value) -> RotorSpec:
        """This rotor with every parameter name replaced by ``value(name)`` (a number, or a graph
        symbol: the copy is not validated again). A rotor without names is returned itself, so
        caches keyed on numeric rotors keep working."""
        names = self.symbolic_fields()
        if not names:
            return self
        update = {f: value(getattr(self, f)) for f in names if "." not in f}
        if "airfoil.lift_slope" in names:
            update["airfoil"] = self.airfoil.model_copy(update={"lift_slope": value(self.airfoil.lift_slope)})
        return self.model_copy(update=update)

    # geometry helpers (numbers, or graph symbols after with_values; the aerodynamic functions
    # interpolate tables in the graph)
    def chord_at(self, r: float) -> float:
        return _interp(self.chord, r)

    def twist_at(self, r: float) -> float:
        if not isinstance(self.twist, tuple):
            return self.twist * (r - 0.75)
        return _interp(self.twist, r)

    @property
    def solidity(self) -> float:
        """Thrust-weighted solidity σ = N_b ∫ c r² dr / (π R ∫ r² dr) over the blade [-]."""
        if not isinstance(self.chord, tuple):
            return self.blades * self.chord / (math.pi * self.radius)
        n = 200
        r0 = self.root_cutout
        rs = [r0 + (1 - r0) * (k + 0.5) / n for k in range(n)]
        num = sum(self.chord_at(r) * r * r for r in rs)
        den = sum(r * r for r in rs)
        return self.blades * (num / den) / (math.pi * self.radius)

    def solidity_at(self, r: float) -> float:
        """Solidity of the blade element at r [-]: N_b c(r)/(π R) for a chord table; for a constant
        chord the rotor's :attr:`solidity` (the same number up to rounding)."""
        if not isinstance(self.chord, tuple):
            return self.solidity
        return self.blades * self.chord_at(r) / (math.pi * self.radius)

    def span_breaks(self) -> list[float]:
        """r_0, the stations of the chord and twist tables inside the blade, and 1: the pieces on
        which the blade's geometry is linear (integrate each with Gauss-Legendre to be exact)."""
        inner = {st.r for table in (self.chord, self.twist) if isinstance(table, tuple) for st in table
                 if self.root_cutout < st.r < 1.0}
        return [self.root_cutout, *sorted(inner), 1.0]

    @property
    def disk_area(self) -> float:
        return math.pi * self.radius ** 2


def _interp(table, r: float) -> float:
    if not isinstance(table, tuple):
        return table
    rs = [st.r for st in table]
    vs = [st.value for st in table]
    if r <= rs[0]:
        return vs[0]
    for (r1, v1), (r2, v2) in zip(zip(rs, vs), zip(rs[1:], vs[1:])):
        if r <= r2:
            return v1 + (v2 - v1) * (r - r1) / (r2 - r1)
    return vs[-1]


class CoaxialSpec(BaseModel):
    """A coaxial pair: the lower rotor works partly inside the upper rotor's contracted wake."""

    model_config = _STRICT
    lower: RotorSpec = Field(description="The lower rotor (turning opposite to the upper)")
    spacing: float = Field(gt=0, description="Vertical rotor spacing z/R [-]")
    wake_contraction: WakeContraction = Field(
        0.7071067811865476,
        description="Radius of the upper wake at the lower rotor, r_c = R_c/R [-] (ideal far wake 1/√2), or "
                    "'actuator_disc': the actuator-disc slipstream's radius at the spacing, "
                    "r_c = (1 + ζ/√(ζ² + 1))^(−1/2), ζ = z/R (docs/rotors.md)")


class RotorPerformanceSpec(BaseModel):
    """A rotor file for ``rotorlab rotor-performance``: the rotor, an optional coaxial partner,
    and the operating condition."""

    model_config = _STRICT
    name: str = Field(pattern=r"^[A-Za-z0-9_.\-]+$")
    description: str = ""
    rotor: RotorSpec
    coaxial: CoaxialSpec | None = None
    rotor_speed_rpm: float = Field(gt=0, description="Rotor speed [rpm]")
    density: float = Field(1.225, gt=0, description="Air density ρ [kg/m^3]")
    climb_speed: float = Field(0.0, description="Axial climb speed V_c [m/s], positive up")

    @model_validator(mode="after")
    def _numbers_only(self):
        rotors = [("rotor", self.rotor)] + ([("coaxial.lower", self.coaxial.lower)] if self.coaxial else [])
        for where, rotor in rotors:
            for path in rotor.symbolic_fields():
                value = rotor.airfoil.lift_slope if path == "airfoil.lift_slope" else getattr(rotor, path)
                raise ValueError(f"{where}.{path}: {str(value)!r} names a parameter, but a rotor file declares "
                                 f"no parameters; give a number")
        return self
