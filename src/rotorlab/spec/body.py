"""Rigid body descriptions: mass, inertia about the centre of mass in body axes, named points."""

from __future__ import annotations

from typing import Annotated, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field, field_validator

from .scalars import NAME_PATTERN, Scalar, Vec3, require_positive

__all__ = ["BodySpec", "InertiaSpec", "InertiaInput", "OptionalInertiaInput"]


class InertiaSpec(BaseModel):
    """Inertia about the centre of mass in body axes [kg m^2].

    Products of inertia follow the flight-dynamics convention I_xy = ∫ x y dm, so that the
    tensor is J = [[Ixx, -Ixy, -Ixz], [-Ixy, Iyy, -Iyz], [-Ixz, -Iyz, Izz]].
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    ixx: Scalar = Field(description="Moment of inertia about body x [kg m^2]")
    iyy: Scalar = Field(description="Moment of inertia about body y [kg m^2]")
    izz: Scalar = Field(description="Moment of inertia about body z [kg m^2]")
    ixy: Scalar = Field(0.0, description="Product of inertia ∫xy dm [kg m^2]")
    ixz: Scalar = Field(0.0, description="Product of inertia ∫xz dm [kg m^2]")
    iyz: Scalar = Field(0.0, description="Product of inertia ∫yz dm [kg m^2]")


def _inertia(value):
    """Accept [Ixx, Iyy, Izz], a 3x3 symmetric tensor, or a mapping of InertiaSpec fields."""
    if isinstance(value, InertiaSpec) or isinstance(value, dict):
        return value
    if isinstance(value, (list, tuple)) and len(value) == 3:
        if all(isinstance(r, (list, tuple)) for r in value):
            rows = [list(r) for r in value]
            if any(len(r) != 3 for r in rows):
                raise ValueError(f"an inertia tensor must be 3x3, got {value!r}")
            for i, j in ((0, 1), (0, 2), (1, 2)):
                if rows[i][j] != rows[j][i]:
                    raise ValueError(
                        f"an inertia tensor must be symmetric, got J[{i}][{j}]={rows[i][j]!r} "
                        f"and J[{j}][{i}]={rows[j][i]!r}"
                    )

            def flip(s):
                if isinstance(s, (int, float)) and not isinstance(s, bool):
                    return -float(s)
                raise ValueError(
                    f"off-diagonal tensor entries must be numbers (use the ixy/ixz/iyz form for "
                    f"symbolic products of inertia), got {s!r}"
                )
            return {"ixx": rows[0][0], "iyy": rows[1][1], "izz": rows[2][2],
                    "ixy": flip(rows[0][1]), "ixz": flip(rows[0][2]), "iyz": flip(rows[1][2])}
        return {"ixx": value[0], "iyy": value[1], "izz": value[2]}
    raise ValueError(
        f"expected [Ixx, Iyy, Izz], a 3x3 tensor or a mapping with ixx, iyy, izz, got {value!r}"
    )


#: An inertia field of a description: [Ixx, Iyy, Izz], a symmetric 3x3 tensor or InertiaSpec's mapping
InertiaInput = Annotated[InertiaSpec, BeforeValidator(_inertia)]
#: The same, optional (None: not given)
OptionalInertiaInput = Annotated[Union[InertiaSpec, None], BeforeValidator(lambda v: v if v is None else _inertia(v))]


class BodySpec(BaseModel):
    """A rigid body. Its frame has its origin at the centre of mass."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)
    name: str = Field(pattern=NAME_PATTERN, description="Unique body name")
    mass: Scalar = Field(description="Mass m [kg], > 0")
    inertia: InertiaInput = Field(description="Inertia about the centre of mass, body axes [kg m^2]")
    points: dict[str, Vec3] = Field(
        default_factory=dict,
        description="Named points, positions from the centre of mass in body axes [m]",
    )
    description: str = ""

    @field_validator("mass")
    @classmethod
    def _mass_positive(cls, value):
        require_positive(value, "mass", "kg")
        return value


Point = Union[str, Vec3]
