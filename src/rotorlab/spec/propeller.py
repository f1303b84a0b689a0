"""Description of a propeller load: thrust k_f ω² and drag torque k_m ω² from a rotor speed.

The load of a small multirotor's fixed-pitch propellers as most flight simulators write it (the
rotor speed ω an input or a parameter, the thrust and torque coefficients identified on a test
stand). The physics is in :mod:`rotorlab.aero.propeller`.
"""

from __future__ import annotations

from typing import Literal, Union

from pydantic import Field, model_validator

from .loads import LoadSpecBase, register_load_spec
from .scalars import Axis, Scalar, Vec3

__all__ = ["PropellerLoadSpec"]


@register_load_spec
class PropellerLoadSpec(LoadSpecBase):
    """T = k_f ω² along ``axis`` at ``point``; Q = k_m ω² about ``axis``, opposing the spin
    (``spin`` +1: the propeller turns right-handed about ``axis``, i.e. counterclockwise seen from
    where the thrust points)."""

    type: Literal["propeller"]
    body: str
    point: Union[str, Vec3] = Field(description="Hub: named point or coordinates in body axes [m]")
    axis: Axis = Field(default_factory=lambda: [0.0, 0.0, -1.0],
                       description="Thrust direction in body axes (default -z: up in FRD axes)")
    speed: Scalar = Field(description="Rotor speed ω [rad/s] (an input, a parameter or a number)")
    thrust_coefficient: Scalar = Field(description="k_f [N/(rad/s)^2], > 0")
    torque_coefficient: Scalar = Field(0.0, description="k_m [N m/(rad/s)^2], >= 0")
    spin: Literal[1, -1] = Field(description="+1: right-handed about axis (CCW seen from where the thrust points), "
                                             "-1: the other way")

    @model_validator(mode="after")
    def _physical(self):
        if isinstance(self.thrust_coefficient, float) and not self.thrust_coefficient > 0:
            raise ValueError(f"thrust_coefficient must be > 0 N/(rad/s)^2, got {self.thrust_coefficient}")
        if isinstance(self.torque_coefficient, float) and self.torque_coefficient < 0:
            raise ValueError(f"torque_coefficient must be >= 0 N m/(rad/s)^2, got {self.torque_coefficient}")
        return self
