"""Description of fuselage aerodynamics from tables or polynomials in the angles of attack and sideslip.

``fuselage_aero``: force and moment coefficients C(α, β) about a reference point, as published
fuselage data come (wind-tunnel tables in degrees, or fitted polynomials), in wind or body axes
(``rotorlab.aero.fuselage``). The flat plate ``fuselage_drag`` stays the simplest case.
"""

from __future__ import annotations

from typing import Literal, Union

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from .loads import LoadSpecBase, RotorWakeSpec, register_load_spec
from .scalars import Scalar, Vec3, require_positive

__all__ = ["CoefficientSpec", "FuselageCoefficientsSpec", "FuselageAeroLoadSpec"]


class CoefficientSpec(BaseModel):
    """One coefficient: a table over ``alpha`` and/or ``beta`` breakpoints (linear, bilinear for
    both; constant beyond the ends), or a polynomial Σ c_ij α^i β^j (``polynomial[i][j]``), angles in
    the load's ``angle_unit``."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    alpha: Union[list[float], None] = Field(None, description="Breakpoints in α, strictly increasing")
    beta: Union[list[float], None] = Field(None, description="Breakpoints in β, strictly increasing")
    values: Union[list[float], list[list[float]], None] = Field(
        None, description="Table values: one per breakpoint (alpha or beta), or values[i][j] at (alpha[i], beta[j])")
    polynomial: Union[list[list[float]], None] = Field(None, description="c[i][j] of Σ c_ij α^i β^j")

    @field_validator("alpha", "beta")
    @classmethod
    def _increasing(cls, value, info):
        if value is None:
            return value
        if len(value) < 1:
            raise ValueError(f"{info.field_name}: needs at least one breakpoint")
        for k in range(1, len(value)):
            if not value[k] > value[k - 1]:
                raise ValueError(f"{info.field_name} breakpoints must be strictly increasing, got "
                                 f"{value[k - 1]} then {value[k]} at index {k}")
        return value

    @model_validator(mode="after")
    def _shape(self):
        table = self.values is not None
        if table == (self.polynomial is not None):
            raise ValueError("give either a table (alpha and/or beta with values) or a polynomial")
        if self.polynomial is not None:
            if self.alpha is not None or self.beta is not None:
                raise ValueError("a polynomial takes no breakpoints (alpha, beta)")
            if not self.polynomial or any(not row for row in self.polynomial):
                raise ValueError("polynomial: needs at least one coefficient per row")
            return self
        axes = [a for a in (self.alpha, self.beta) if a is not None]
        if not axes:
            raise ValueError("a table needs breakpoints alpha, beta or both")
        if len(axes) == 1:
            if any(isinstance(v, list) for v in self.values) or len(self.values) != len(axes[0]):
                raise ValueError(f"values: a 1-D table needs {len(axes[0])} numbers (one per breakpoint), got "
                                 f"{self.values}")
        else:
            rows = self.values
            if len(rows) != len(self.alpha) or any(not isinstance(r, list) or len(r) != len(self.beta) for r in rows):
                raise ValueError(f"values: a 2-D table needs {len(self.alpha)} rows (alpha) of {len(self.beta)} "
                                 "values (beta)")
        return self


class FuselageCoefficientsSpec(BaseModel):
    """Force coefficients (wind axes: drag, side, lift; body axes: x, y, z) and moment coefficients
    (roll, pitch, yaw, body axes about the load's point); absent ones are 0."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    drag: Union[CoefficientSpec, None] = None
    side: Union[CoefficientSpec, None] = None
    lift: Union[CoefficientSpec, None] = None
    x: Union[CoefficientSpec, None] = None
    y: Union[CoefficientSpec, None] = None
    z: Union[CoefficientSpec, None] = None
    roll: Union[CoefficientSpec, None] = None
    pitch: Union[CoefficientSpec, None] = None
    yaw: Union[CoefficientSpec, None] = None


@register_load_spec
class FuselageAeroLoadSpec(LoadSpecBase):
    """Fuselage forces and moments from coefficients in α = atan2(w, u) and β = asin(v/V) (Padfield,
    Helicopter Flight Dynamics, 2007, sec. 3.4.1), V the velocity of ``point`` relative to the local
    air (rotor wakes included):

        F = q S (−C_D x_w + C_Y y_w − C_L z_w)  or  q S (C_X, C_Y, C_Z) in body axes,
        M = q S l (C_l, C_m, C_n) about the point, q = ½ ρ V².

    With S = l = 1 m (the defaults) the coefficients are the D/q [m²] and M/q [m³] of published data.
    """

    type: Literal["fuselage_aero"]
    body: str
    point: Union[str, Vec3] = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                    description="Reference point of the data (body axes) [m]")
    axes: Literal["wind", "body"] = Field("wind", description="Axes of the force coefficients")
    angle_unit: Literal["deg", "rad"] = Field("deg", description="Unit of the breakpoints and polynomial angles")
    reference_area: Scalar = Field(1.0, description="Reference area S [m^2], > 0")
    reference_length: Scalar = Field(1.0, description="Reference length l of the moments [m], > 0")
    coefficients: FuselageCoefficientsSpec
    wakes: list[RotorWakeSpec] = Field(default_factory=list, description="Rotor wakes reaching the fuselage "
                                                                          "(downwash at low speed)")
    density: Union[Scalar, None] = Field(None, description="Air density [kg/m^3]; default: the atmosphere at the point")

    @model_validator(mode="after")
    def _consistent(self):
        for name in ("reference_area", "reference_length"):
            require_positive(getattr(self, name), name)
        wrong = ("x", "y", "z") if self.axes == "wind" else ("drag", "side", "lift")
        for name in wrong:
            if getattr(self.coefficients, name) is not None:
                raise ValueError(f"coefficients.{name}: not a force coefficient of axes {self.axes!r} "
                                 f"(wind: drag, side, lift; body: x, y, z)")
        return self

    def referenced_loads(self) -> list[tuple[str, str]]:
        return [(f"wakes[{k}].rotor", w.rotor) for k, w in enumerate(self.wakes)]
