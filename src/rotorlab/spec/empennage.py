"""Descriptions of the empennage loads: lifting surfaces (tailplane, fin) attached to a body point.

``lifting_surface``: a surface of area S with chord axis c and normal n (body axes) at a body
point; its lift and drag come from the local air velocity, including the body rates and the
downwash of named rotors (``rotorlab.aero.empennage``).
"""

from __future__ import annotations

import math
from typing import Literal, Union

from pydantic import Field, model_validator

from .loads import LoadSpecBase, RotorWakeSpec, register_load_spec
from .scalars import Axis, Scalar, Vec3, require_positive

__all__ = ["RotorWakeSpec", "LiftingSurfaceLoadSpec"]


@register_load_spec
class LiftingSurfaceLoadSpec(LoadSpecBase):
    """A lifting surface (horizontal tailplane, vertical fin, wing) at a body point.

    With v the velocity of ``point`` relative to the local air (body rates and rotor downwash
    included) and its components v_c = v·c, v_n = v·n in the surface's plane of symmetry (c the
    chord axis, towards the leading edge; n the normal, the direction of positive lift):

        α = atan2(−v_n, v_c) + i,   q = ½ ρ (v_c² + v_n²),   L = q S C_L(α),   D = q S C_D(α),

    lift normal to the in-plane velocity (towards n at α > 0) and drag against it. C_L = a α below
    the stall angle α_s, a α_s cos α / cos α_s beyond (to 0 at 90°); C_D = C_D0 + C_L²/(π e A)
    (with ``aspect_ratio``) plus C_D,90 (sin² α − sin² α_s) beyond the stall.
    """

    type: Literal["lifting_surface"]
    body: str
    point: Union[str, Vec3] = Field(description="Aerodynamic centre of the surface: named point or body-axis coordinates [m]")
    normal: Axis = Field(description="Direction of positive lift at positive α in body axes: -z for a tailplane, "
                                     "y or -y for a fin")
    chord: Axis = Field(default_factory=lambda: [1.0, 0.0, 0.0],
                        description="Chord direction towards the leading edge in body axes (default x, forward)")
    area: Scalar = Field(description="Planform area S [m^2], > 0")
    lift_slope: Union[Scalar, None] = Field(None, description="Lift-curve slope a [1/rad]; default from aspect_ratio "
                                                              "(Helmbold: a = a_0 A / (a_0/π + sqrt(A² + (a_0/π)²)))")
    aspect_ratio: Union[Scalar, None] = Field(None, description="Aspect ratio A = b²/S [-], > 0 (lift slope and "
                                                                "induced drag)")
    section_lift_slope: Scalar = Field(2 * math.pi, description="Section lift slope a_0 [1/rad] for Helmbold's formula")
    oswald: Scalar = Field(0.8, description="Span efficiency e of the induced drag C_L²/(π e A) [-]")
    incidence: Scalar = Field(0.0, description="Incidence i [rad] of the zero-lift line from the chord axis "
                                               "(number, parameter or input: a stabilator)")
    stall_angle: Scalar = Field(math.radians(15.0), description="Stall angle α_s [rad] of the linear lift, > 0")
    cd0: Scalar = Field(0.01, description="Zero-lift drag coefficient C_D0 [-]")
    cd90: Scalar = Field(1.2, description="Normal-force coefficient of the stalled surface at 90° [-] (flat plate)")
    efficiency: Scalar = Field(1.0, description="Dynamic-pressure ratio η_t at the surface [-] (fuselage wake)")
    wakes: list[RotorWakeSpec] = Field(default_factory=list,
                                       description="Rotors whose wakes reach the surface (main-rotor downwash, "
                                                   "tail-rotor blockage of a fin)")
    density: Union[Scalar, None] = Field(None, description="Air density [kg/m^3]; default: the atmosphere at the point")

    @model_validator(mode="after")
    def _physical(self):
        require_positive(self.area, "area", "m^2")
        if self.lift_slope is None and self.aspect_ratio is None:
            raise ValueError("lifting_surface needs lift_slope or aspect_ratio")
        if self.lift_slope is not None:
            require_positive(self.lift_slope, "lift_slope", "1/rad")
        if self.aspect_ratio is not None:
            require_positive(self.aspect_ratio, "aspect_ratio")
        require_positive(self.stall_angle, "stall_angle", "rad")
        if isinstance(self.stall_angle, float) and self.stall_angle >= math.pi / 2:
            raise ValueError(f"stall_angle must be < pi/2 rad, got {self.stall_angle}")
        require_positive(self.oswald, "oswald")
        require_positive(self.section_lift_slope, "section_lift_slope", "1/rad")
        for name in ("cd0", "cd90", "efficiency"):
            value = getattr(self, name)
            if isinstance(value, float) and value < 0:
                raise ValueError(f"{name} must be >= 0, got {value}")
        dot = sum(a * b for a, b in zip(self.normal, self.chord))
        if abs(dot) > 1e-6:
            raise ValueError(f"normal {list(self.normal)} must be perpendicular to chord {list(self.chord)} "
                             f"(dot product {dot:.3g})")
        return self

    def referenced_loads(self) -> list[tuple[str, str]]:
        """(field path, load name) of the rotor loads this surface needs (checked by the vehicle)."""
        return [(f"wakes[{k}].rotor", w.rotor) for k, w in enumerate(self.wakes)]
