"""Turn a vehicle description into the CasADi functions of a :class:`~rotorlab.model.Model`."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import casadi as ca

from ..spec.vehicle import VehicleSpec
from .energies import energy_and_momentum_outputs
from .equations import velocity_transformation_equations
from .lagrange import build_lagrange_functions
from .rotations import rotation_to_euler_zyx
from .tree import build_tree

__all__ = ["build_functions"]


def build_functions(spec: VehicleSpec, *, environment: Any = None,
                    load_functions: Mapping[str, Callable] | None = None) -> tuple[dict[str, ca.Function], dict]:
    """All model functions of (t, x, u, p), plus layout information.

    ``environment`` and ``load_functions`` as :func:`~rotorlab.mbd.equations.velocity_transformation_equations`.

    ``spec.formulation`` 'lagrange' builds the Lagrange-multiplier formulation instead
    (:mod:`rotorlab.mbd.lagrange`: maximal coordinates; no ``velocity_transformation``, ``reduced``,
    ``hdot``; ``constraints`` and ``multipliers`` added).

    Functions: ``xdot``, ``velocity_transformation`` (H_S, H_S̄), ``reduced`` (m^S, f^S),
    ``unconstrained`` (m^H, f^H), ``hdot`` (Ḣ_S S + Ḣ_S̄), ``H`` (body velocities), ``outputs``.
    """
    if spec.formulation == "lagrange":
        return build_lagrange_functions(spec, environment=environment, load_functions=load_functions)
    tree = build_tree(spec)
    eq = velocity_transformation_equations(tree, environment, load_functions, mass_matrix=spec.mass_matrix)
    t, q, v, u, p = tree.t, tree.q, tree.v, tree.u, tree.p
    x = ca.vertcat(q, v, eq.z)
    args = [t, x, u, p]
    names = ["t", "x", "u", "p"]
    # common subexpressions (e.g. the inflow of blades sharing a hub) evaluated once: 4-14 % fewer ops
    xdot = ca.cse(ca.vertcat(eq.qdot, eq.vdot, eq.zdot))

    # outputs: attitude of free bodies, energies and momenta (world frame)
    out_names, out_units, out_exprs = [], [], []
    g = tree.scalar(spec.effective_gravity)
    for joint, child, _qi in tree.free_joints:
        eul = rotation_to_euler_zyx(tree.bodies[child].R_WB)
        for k, n in enumerate(("roll", "pitch", "yaw")):
            out_names.append(f"{joint}.{n}")
            out_units.append("rad")
            out_exprs.append(eul[k])
    for n, unit, e in energy_and_momentum_outputs(tree, eq.H, eq.m_H, g):
        out_names.append(n)
        out_units.append(unit)
        out_exprs.append(e)
    units = {d.name: d.unit for d in spec.derived}
    for name, value in tree.derived.items():
        out_names.append(name)
        out_units.append(units[name])
        out_exprs.append(value)
    for name, unit, value in getattr(tree, "load_outputs", []):     # channels of load models (rotor power, ...)
        out_names.append(name)
        out_units.append(unit)
        out_exprs.append(value)
    outputs = ca.vertcat(*tree.substitute_signals(out_exprs)) if out_exprs else ca.SX(0, 1)

    # per body, in body_order: p_WB_W and R_WB (column-major), shared by poses and kinematics
    blocks = tree.substitute_signals([ca.vertcat(tree.bodies[n].p_WB_W, ca.vec(tree.bodies[n].R_WB))
                                      for n in tree.body_order])
    # body poses for pictures: per body [p_WB_W (3); R_WB column-major (9)], the head of kinematics
    poses = ca.vertcat(*blocks)
    # body kinematics for sensors: per body p_WB_W, R_WB (column-major), then V', Ω' and their time
    # derivatives Ḣ = H_S v̇ + Ḣ_S S̄-terms (body-axis components), then the gravity scalar
    kinematics = ca.vertcat(*blocks, eq.H, eq.H_S @ eq.vdot + eq.Hdot_terms, g)

    fns = {
        "poses": ca.Function("poses", args, [poses], names, ["poses"]),
        "kinematics": ca.Function("kinematics", args, [kinematics], names, ["kinematics"]),
        "xdot": ca.Function("xdot", args, [xdot], names, ["xdot"]),
        "velocity_transformation": ca.Function("velocity_transformation", args, [eq.H_S, eq.H_Sbar],
                                               names, ["H_S", "H_Sbar"]),
        "reduced": ca.Function("reduced", args, [eq.m_S, eq.f_S], names, ["m_S", "f_S"]),
        "unconstrained": ca.Function("unconstrained", args, [eq.m_H, eq.f_H], names, ["m_H", "f_H"]),
        "hdot": ca.Function("hdot", args, [eq.Hdot_terms], names, ["Hdot_terms"]),
        "H": ca.Function("H", args, [eq.H], names, ["H"]),
        "outputs": ca.Function("outputs", args, [outputs], names, ["y"]),
        "wrenches": ca.Function("wrenches", args,
                                [ca.vertcat(*[ca.vertcat(*eq.wrenches[n]) for n in tree.body_order])],
                                names, ["wrenches"]),
    }
    info = {
        "q_coords": tree.q_coords,
        "v_coords": tree.v_coords,
        "body_order": tree.body_order,
        "output_names": out_names,
        "output_units": out_units,
        "free_joints": tree.free_joints,
        "xdot_expr": (args, xdot),
        "aux_states": [(st.name, st.unit, st.initial, st.description) for st in eq.aux_states],
        "mass_matrix": eq.mass_matrix,
    }
    return fns, info
