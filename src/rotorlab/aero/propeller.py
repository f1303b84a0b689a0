"""Propeller thrust and drag torque from the rotor speed: the quadratic law of small multirotors.

    T = k_f ω²  along the thrust axis t̂, applied at the hub,
    Q = k_m ω²  on the airframe about −s t̂ (the reaction to the drag torque on a propeller
               spinning with sense s = ±1 about t̂),

ω the rotor speed [rad/s], k_f [N/(rad/s)²] and k_m [N m/(rad/s)²] the static thrust and torque
coefficients (e.g. J. Förster, "System identification of the Crazyflie 2.0 nano quadrocopter",
BSc thesis, ETH Zürich, 2015). Body axes; no inflow, no rotor inertia (no gyroscopic moment), no
blade flapping or H-force: the hover-and-near-hover model of RotorPy's ``cmd_motor_speeds``
vehicle with its aerodynamics switched off. ω enters squared, so a negative speed also pushes
along t̂. Outputs ``<name>.thrust`` [N] and ``<name>.torque`` [N m] when the load has a name.
"""

from __future__ import annotations

import casadi as ca

from ..mbd.loads import BodyWrench, force_at_point, sum_wrenches
from ..spec.propeller import PropellerLoadSpec

__all__ = ["propeller_load"]


def propeller_load(spec: PropellerLoadSpec, ctx) -> list[BodyWrench]:
    """The wrench of one propeller on its body about the centre of mass (body axes)."""
    body = ctx.bodies[spec.body]
    axis = ca.DM(spec.axis)
    omega = ctx.scalar(spec.speed)
    thrust = ctx.scalar(spec.thrust_coefficient) * omega ** 2
    torque = ctx.scalar(spec.torque_coefficient) * omega ** 2
    hub = ctx.point(spec.body, spec.point)
    push = force_at_point(body, thrust * axis, hub)
    reaction = body.torque_wrench(-spec.spin * torque * axis, hub)
    if spec.name:
        ctx.add_output(f"{spec.name}.thrust", "N", thrust)
        ctx.add_output(f"{spec.name}.torque", "N m", torque)
    return [sum_wrenches(body.name, [push, reaction])]
