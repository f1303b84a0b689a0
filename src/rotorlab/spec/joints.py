"""Joint descriptions. Every joint compiles to a chain of elementary motions.

A joint places a frame J_P on the parent (``parent_point``, ``parent_rotation``) and a frame J_C on
the child (``child_point``, ``child_rotation``); the joint's relative motion takes J_P to J_C as a
chain of elementary rotations about and translations along axes fixed in the current frame, each
either a degree of freedom (q̇ = v) or prescribed by a signal. So a revolute joint is one free
rotation, a universal joint two orthogonal rotations (seed 000, Fig. 6: flap about x and spin
about z, the spin prescribed), a prescribed joint any chain of driven motions (seed 001's tilting
and shifting mechanisms). The free joint (6-DOF floating base) is the one exception: position and
unit quaternion (w, x, y, z) of the child in the world, body-axis velocities as in seeds 000/001.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal, Union

from pydantic import BaseModel, ConfigDict, Field, model_validator

from .scalars import NAME_PATTERN, Axis, Scalar, Vec3
from .signals import SignalSpec

__all__ = [
    "SpringSpec",
    "AxisAngle",
    "Motion",
    "FreeJointSpec",
    "RevoluteJointSpec",
    "PrismaticJointSpec",
    "UniversalJointSpec",
    "FixedJointSpec",
    "SphericalJointSpec",
    "PrescribedJointSpec",
    "JointSpec",
    "UniversalAxisSpec",
    "PrescribedMotionSpec",
]

_STRICT = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class SpringSpec(BaseModel):
    """Linear spring and damper on a joint coordinate: τ = -k (s - s_0) - c ṡ."""

    model_config = _STRICT
    stiffness: Scalar = Field(0.0, description="k [N m/rad] or [N/m]")
    damping: Scalar = Field(0.0, description="c [N m s/rad] or [N s/m]")
    rest: Scalar = Field(0.0, description="s_0, unloaded coordinate [rad] or [m]")


class AxisAngle(BaseModel):
    """A fixed rotation by ``angle_deg`` about ``axis`` (applied in order, intrinsic)."""

    model_config = _STRICT
    axis: Axis
    angle_deg: float = Field(description="Rotation angle [deg]")


class Motion(BaseModel):
    """One elementary motion of a joint chain (internal, built from the joint types)."""

    model_config = _STRICT
    kind: Literal["rotation", "translation"]
    axis: Axis
    name: str
    signal: SignalSpec | None = None
    spring: SpringSpec | None = None
    initial: float = 0.0

    @property
    def is_free(self) -> bool:
        return self.signal is None


class _Joint(BaseModel):
    model_config = _STRICT
    name: str = Field(pattern=NAME_PATTERN, description="Unique joint name")
    parent: str = Field(description="Parent body name, or 'world'")
    child: str = Field(description="Child body name")
    parent_point: Union[str, Vec3] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0],
        description="Joint location on the parent: a named point or coordinates in parent axes [m]",
    )
    parent_rotation: list[AxisAngle] = Field(
        default_factory=list, description="Orientation of the joint frame J_P in the parent"
    )
    child_point: Union[str, Vec3] = Field(
        default_factory=lambda: [0.0, 0.0, 0.0],
        description="Joint location on the child: a named point or coordinates in child axes [m]",
    )
    child_rotation: list[AxisAngle] = Field(
        default_factory=list, description="Orientation of the joint frame J_C in the child"
    )
    description: str = ""

    def motions(self) -> list[Motion]:
        raise NotImplementedError


class FreeJointSpec(_Joint):
    """6-DOF floating base. q = [x, y, z, qw, qx, qy, qz] (world position of the child's centre of
    mass, NED; unit quaternion w-x-y-z of R_WC); v = [vx, vy, vz, wx, wy, wz] (linear and angular
    velocity of the child in child axes, V' and Ω' of the seeds)."""

    type: Literal["free"]

    @model_validator(mode="after")
    def _world_parent(self):
        if self.parent != "world":
            raise ValueError(f"a free joint must have parent 'world', got {self.parent!r}")
        return self

    def motions(self) -> list[Motion]:
        return []


class RevoluteJointSpec(_Joint):
    """One rotation about ``axis`` (in J_P). Coordinate [rad], rate [rad/s]."""

    type: Literal["revolute"]
    axis: Axis
    coordinate: str = Field("angle", pattern=NAME_PATTERN)
    spring: SpringSpec | None = None
    initial: float = Field(0.0, description="Initial angle [rad]")

    def motions(self) -> list[Motion]:
        return [Motion(kind="rotation", axis=self.axis, name=self.coordinate,
                       spring=self.spring, initial=self.initial)]


class PrismaticJointSpec(_Joint):
    """One translation along ``axis`` (in J_P). Coordinate [m], rate [m/s]."""

    type: Literal["prismatic"]
    axis: Axis
    coordinate: str = Field("position", pattern=NAME_PATTERN)
    spring: SpringSpec | None = None
    initial: float = Field(0.0, description="Initial position [m]")

    def motions(self) -> list[Motion]:
        return [Motion(kind="translation", axis=self.axis, name=self.coordinate,
                       spring=self.spring, initial=self.initial)]


class UniversalAxisSpec(BaseModel):
    """One axis of a universal joint; ``prescribed`` makes it a driven motion (e.g. rotor spin)."""

    model_config = _STRICT
    axis: Axis
    coordinate: str = Field(pattern=NAME_PATTERN)
    spring: SpringSpec | None = None
    prescribed: SignalSpec | None = None
    initial: float = Field(0.0, description="Initial angle [rad]")

    @model_validator(mode="after")
    def _spring_needs_dof(self):
        if self.prescribed is not None and self.spring is not None:
            raise ValueError("a prescribed axis cannot carry a spring (it is not a degree of freedom)")
        return self


class UniversalJointSpec(_Joint):
    """Two rotations about orthogonal axes: the first fixed in J_P, the second in the frame the
    first rotation produces (Hooke's joint; seed 000, Fig. 6; seed 001, joint C)."""

    type: Literal["universal"]
    axes: list[UniversalAxisSpec] = Field(min_length=2, max_length=2)

    @model_validator(mode="after")
    def _orthogonal(self):
        a, b = self.axes[0].axis, self.axes[1].axis
        dot = sum(x * y for x, y in zip(a, b))
        if abs(dot) > 1e-9:
            raise ValueError(
                f"universal joint axes must be orthogonal, got {a} and {b} (cos = {dot:.3g})"
            )
        if self.axes[0].coordinate == self.axes[1].coordinate:
            raise ValueError(f"the two axes need distinct coordinate names, got {self.axes[0].coordinate!r} twice")
        return self

    def motions(self) -> list[Motion]:
        return [Motion(kind="rotation", axis=ax.axis, name=ax.coordinate, signal=ax.prescribed,
                       spring=ax.spring, initial=ax.initial) for ax in self.axes]


class FixedJointSpec(_Joint):
    """Rigid attachment: J_C coincides with J_P."""

    type: Literal["fixed"]

    def motions(self) -> list[Motion]:
        return []


class SphericalJointSpec(_Joint):
    """Ball joint: the joint points coincide, the relative rotation is free (3 rotational DOF).
    Only the Lagrange-multiplier formulation (``formulation: lagrange``) has it: a kinematic tree
    would need a quaternion per joint (use two or three revolutes, or a universal joint, there)."""

    type: Literal["spherical"]

    def motions(self) -> list[Motion]:
        return []


class PrescribedMotionSpec(BaseModel):
    """One driven rotation or translation of a prescribed joint."""

    model_config = _STRICT
    kind: Literal["rotation", "translation"]
    axis: Axis
    coordinate: str = Field(pattern=NAME_PATTERN)
    signal: SignalSpec


class PrescribedJointSpec(_Joint):
    """A chain of driven motions whose value, rate and acceleration come from time functions or
    inputs. Contributes no degree of freedom; ``input_rate`` signals add a coordinate to q."""

    type: Literal["prescribed"]
    motions_: list[PrescribedMotionSpec] = Field(alias="motions", min_length=1)

    model_config = ConfigDict(extra="forbid", frozen=True, populate_by_name=True, allow_inf_nan=False)

    @model_validator(mode="after")
    def _unique(self):
        names = [m.coordinate for m in self.motions_]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"coordinate names must be unique within a joint, got {sorted(dup)}")
        return self

    def motions(self) -> list[Motion]:
        initial = {}
        for m in self.motions_:
            initial[m.coordinate] = getattr(m.signal, "initial", 0.0)
        return [Motion(kind=m.kind, axis=m.axis, name=m.coordinate, signal=m.signal,
                       initial=initial[m.coordinate]) for m in self.motions_]


JointSpec = Annotated[
    Union[FreeJointSpec, RevoluteJointSpec, PrismaticJointSpec, UniversalJointSpec,
          FixedJointSpec, SphericalJointSpec, PrescribedJointSpec],
    Field(discriminator="type"),
]


def rotation_matrix(rotations: list[AxisAngle]) -> list[list[float]]:
    """Numeric rotation matrix of a list of fixed axis-angle rotations (intrinsic order)."""
    R = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    for rot in rotations:
        x, y, z = rot.axis
        a = math.radians(rot.angle_deg)
        c, s, C = math.cos(a), math.sin(a), 1.0 - math.cos(a)
        Rk = [[c + x * x * C, x * y * C - z * s, x * z * C + y * s],
              [y * x * C + z * s, c + y * y * C, y * z * C - x * s],
              [z * x * C - y * s, z * y * C + x * s, c + z * z * C]]
        R = [[sum(R[i][k] * Rk[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    # snap round-off (cos 90° = 6e-17) so that the graph keeps exact structural zeros and ones
    return [[0.0 if abs(v) < 1e-14 else (math.copysign(1.0, v) if abs(abs(v) - 1) < 1e-14 else v) for v in row]
            for row in R]
