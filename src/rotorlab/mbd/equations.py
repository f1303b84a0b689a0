"""Tajima's velocity transformation method (seed 000 and 001, section III.A).

With H the stacked body velocities [V'_1; Ω'_1; ...; V'_n; Ω'_n] in body axes and S the
generalized velocities v,

    H = H_S S + H_S̄                                   (seed 000, eq. 6)
    m^H Ḣ = f^H,   m^H = diag(M_i I, J_i),
    f^H_i = [F'_i − M_i Ω̃'_i V'_i ;  N'_i − Ω̃'_i J_i Ω'_i]        (eqs. 10-16; the seed's (16)
                                                          prints J V' for J Ω': a typo)
    m^S = H_Sᵀ m^H H_S                                 (eq. 8)
    f^S = H_Sᵀ (f^H − m^H (Ḣ_S S + Ḣ_S̄))              (eq. 9)

H_S = ∂H/∂S exactly (H is affine in S), and Ḣ_S S + Ḣ_S̄ is one exact directional derivative of
the graph along (q̇, ṡ, s̈) of the configuration and the prescribed signals, S held fixed.

``mass_matrix='recursive'`` evaluates the same m^S and f^S along the tree instead of by the dense
products (:mod:`rotorlab.mbd.recursive`); H_S, H_S̄, m^H, f^H are formed either way.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import casadi as ca

from ..errors import BuildError
from .derived import derived_signals
from .linsolve import ldl_solve
from .loads import BodyWrench, LoadContext
from .recursive import composite_rigid_body_mass_matrix, recursive_generalized_forces
from .tree import KinematicTree

__all__ = ["VTMEquations", "velocity_transformation_equations", "MASS_MATRIX_EVALUATIONS"]

MASS_MATRIX_EVALUATIONS = ("vtm", "recursive")


@dataclass
class VTMEquations:
    """The seeds' objects as SX expressions of (t, q, v, u, p)."""

    H: ca.SX
    H_S: ca.SX
    H_Sbar: ca.SX
    Hdot_terms: ca.SX        # Ḣ_S S + Ḣ_S̄
    m_H: ca.SX
    f_H: ca.SX
    m_S: ca.SX
    f_S: ca.SX
    qdot: ca.SX
    vdot: ca.SX
    wrenches: dict            # body -> (F'_B, N'_B) applied loads in body axes
    z: ca.SX                  # auxiliary states of load models
    zdot: ca.SX
    aux_states: list
    mass_matrix: str = "vtm"  # how m^S, f^S were evaluated: 'vtm' (H_Sᵀ m^H H_S) or 'recursive'


def _total_wrenches(tree: KinematicTree, environment: Any, load_functions: Mapping[str, Callable]) -> tuple[dict, list]:
    spec = tree.spec
    g = tree.scalar(spec.effective_gravity)
    air_density = wind = None
    if environment is not None:
        air_density = lambda p_W: environment.state_at(p_W).density    # noqa: E731
        wind = None if environment.still_air else environment.wind_velocity
    ctx = LoadContext(t=tree.t, scalar=tree.scalar, point=tree.point, bodies=tree.bodies, gravity=g, states=[],
                      air_density=air_density, wind=wind)
    # gravity along world +z (NED) on every body (seed 000, eqs. 26-27; seed 002, eq. 13)
    wrenches: list[BodyWrench] = [tree.bodies[name].gravity_wrench(g) for name in tree.body_order]
    wrenches.extend(tree.joint_wrenches)
    tree.derived = derived_signals(tree, ctx)
    for k, load in enumerate(spec.loads):
        fn = load_functions.get(load.type)
        if fn is None:
            raise BuildError(f"loads[{k}]: no load function for type {load.type!r} was passed to the equation builder")
        wrenches.extend(fn(load, ctx))
    tree.load_outputs = list(ctx.outputs or [])
    total = {n: [ca.SX.zeros(3), ca.SX.zeros(3), ca.SX.zeros(tree.bodies[n].n_modes)] for n in tree.body_order}
    for w in wrenches:
        total[w.body][0] = total[w.body][0] + w.force_B
        total[w.body][1] = total[w.body][1] + w.torque_B
        if w.modal is not None:
            total[w.body][2] = total[w.body][2] + w.modal
    for st in ctx.states:
        if st.rate is None:
            raise ValueError(f"auxiliary state {st.name!r} has no rate")
    return total, ctx.states


def symmetric_congruence(B: ca.SX, M: ca.SX) -> ca.SX:
    """Bᵀ M B for symmetric M, forming each off-diagonal entry once (half the graph of Bᵀ @ M @ B)."""
    MB = M @ B
    n = B.size2()
    cols = [B[:, j] for j in range(n)]
    out = ca.SX.zeros(n, n)
    for i in range(n):
        for j in range(i + 1):
            e = ca.dot(cols[i], MB[:, j])
            if not e.is_zero():
                out[i, j] = e
                out[j, i] = e
    return out


def velocity_transformation_equations(tree: KinematicTree, environment: Any = None,
                                      load_functions: Mapping[str, Callable] | None = None,
                                      mass_matrix: str = "vtm") -> VTMEquations:
    """Assemble m^S Ṡ = f^S for a kinematic tree (all loads included).

    ``mass_matrix`` 'vtm' forms m^S = H_Sᵀ m^H H_S and f^S = H_Sᵀ (f^H − m^H (Ḣ_S S + Ḣ_S̄)) as
    products; 'recursive' the same two by composite-rigid-body inertias and a backward force pass
    along the tree (:mod:`rotorlab.mbd.recursive`), the same values.

    ``environment`` (an object with ``state_at(p_W)``, ``wind_velocity(t, p_W)`` and ``still_air``,
    e.g. :class:`rotorlab.aero.atmosphere.Environment`; None when no load reads it) and
    ``load_functions`` (load type name -> ``fn(spec, ctx) -> list[BodyWrench]``) come from
    :func:`rotorlab.build_model`; the engine imports no load model itself.
    """
    order = tree.body_order
    bodies = [tree.bodies[n] for n in order]
    H = ca.vertcat(*[b.velocity() for b in bodies])       # the body interface: [V'; Ω'] (+ ḟ)
    H_S = ca.jacobian(H, tree.v)
    H_Sbar = ca.substitute(H, tree.v, ca.SX.zeros(tree.v.shape))

    # total time derivative with S fixed: through q (q̇) and through the prescribed signals
    sig_pos = ca.vertcat(*[s.pos for s in tree.signals]) if tree.signals else ca.SX(0, 1)
    sig_rate = ca.vertcat(*[s.rate for s in tree.signals]) if tree.signals else ca.SX(0, 1)
    sig_acc = ca.vertcat(*[s.acc for s in tree.signals]) if tree.signals else ca.SX(0, 1)
    wrt = ca.vertcat(tree.q, sig_pos, sig_rate)
    direction = ca.vertcat(tree.qdot, sig_rate, sig_acc)
    Hdot_terms = ca.jtimes(H, wrt, direction)

    wrenches, aux = _total_wrenches(tree, environment, load_functions or {})
    z = ca.vertcat(*[st.symbol for st in aux]) if aux else ca.SX(0, 1)
    zdot = ca.vertcat(*[st.rate for st in aux]) if aux else ca.SX(0, 1)
    m_blocks, f_blocks = [], []
    for b, name in zip(bodies, order):
        F, N, Q = wrenches[name]
        m_blocks.append(b.mass_matrix())
        f_blocks.append(b.forces(F, N, Q))
        wrenches[name] = [F, N]
    m_H = ca.diagcat(*m_blocks)
    f_H = ca.vertcat(*f_blocks)

    if mass_matrix not in MASS_MATRIX_EVALUATIONS:
        raise BuildError(f"mass_matrix must be one of {', '.join(MASS_MATRIX_EVALUATIONS)}, got {mass_matrix!r}")
    if mass_matrix == "recursive":
        m_S = composite_rigid_body_mass_matrix(tree, m_blocks)
        sizes = [M.size1() for M in m_blocks]
        starts = [sum(sizes[:k]) for k in range(len(sizes))]
        g_blocks = [f_blocks[k] - m_blocks[k] @ Hdot_terms[starts[k]: starts[k] + sizes[k]] for k in range(len(sizes))]
        f_S = recursive_generalized_forces(tree, g_blocks)
    else:
        m_S = symmetric_congruence(H_S, m_H)
        f_S = H_S.T @ (f_H - m_H @ Hdot_terms)
    vdot = ldl_solve(m_S, f_S)

    # replace the signal placeholders by their expressions in (t, q, u, p)
    exprs = tree.substitute_signals([H, H_S, H_Sbar, Hdot_terms, m_H, f_H, m_S, f_S, tree.qdot, vdot, zdot])
    for name in order:
        wrenches[name] = tree.substitute_signals(wrenches[name])
    H, H_S, H_Sbar, Hdot_terms, m_H, f_H, m_S, f_S, qdot, vdot, zdot = exprs
    return VTMEquations(H, H_S, H_Sbar, Hdot_terms, m_H, f_H, m_S, f_S, qdot, vdot, wrenches, z, zdot, aux,
                        mass_matrix)
