"""The kinematic tree: coordinates, symbols and the body kinematics of a vehicle description.

Coordinate layout (documented in docs/conventions.md):
  q = per joint in tree order — free: [x, y, z, qw, qx, qy, qz]; other joints: their free motion
      coordinates, then the integrated coordinates of their ``input_rate`` prescribed motions;
  v = S of the seeds — free: [vx, vy, vz, wx, wy, wz] (V', Ω' in child axes); other joints: the
      rates of their free motions.
A flexible (beam) child adds its modal coordinates f (tip deflections [m]) to q right after its
joint's coordinates, and their rates ḟ to v (the modal rates in S, seed 002).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca

from ..errors import BuildError
from ..spec.flexible import FlexibleBodySpec
from ..spec.joints import rotation_matrix
from ..spec.vehicle import VehicleSpec
from ..units import rate_unit
from .bodies import ModalBody
from .joints import motion_chain
from .loads import BodyKinematics, BodyWrench
from .modal_integrals import modal_integrals
from .rotations import quat_rate, quat_to_rotation

__all__ = ["Coordinate", "Signal", "Link", "KinematicTree", "build_tree", "body_kinematics", "signal_expressions"]


@dataclass(frozen=True)
class Coordinate:
    """One entry of q or v: its name, unit and owner."""

    name: str
    unit: str
    joint: str
    description: str = ""


@dataclass
class Signal:
    """A prescribed motion's value, rate and acceleration: placeholder symbols and their expressions."""

    name: str
    pos: ca.SX
    rate: ca.SX
    acc: ca.SX
    pos_expr: ca.SX
    rate_expr: ca.SX
    acc_expr: ca.SX


@dataclass
class Link:
    """A body's place in the tree for the recursive evaluation (:mod:`rotorlab.mbd.recursive`).

    With H_P, H_C the parent's and the child's [V'; Ω'] (frame origins, own axes),

        H_C = X_CP H_P + S ṡ + (prescribed motion),   X_CP = [[Rᵀ, −Rᵀ r̃], [0, Rᵀ]],

    R = R_PC (child axes to parent axes) and r = r_PC (child origin from the parent origin, parent
    axes): the spatial motion transform of Featherstone, *Rigid Body Dynamics Algorithms* (2008),
    ch. 2, in the engine's [linear; angular] order. ``S`` (6 × k, child axes) are the joint's motion
    subspace columns of its free rates ``v_index``; ``parent`` None for a root (a joint to the world
    or a free joint, whose child's velocity is its own coordinates: S = I). A flexible child's modal
    rates are its own columns too (identity rows under the twist), and on a flexible parent the
    child's [V'; Ω'] also depends on the parent's modal rates through the deformed attachment frame:
    H_C = [X_CP, W] H_P + S ṡ + ...."""

    body: str
    parent: str | None
    R_PC: ca.SX | None
    r_PC: ca.SX | None
    v_index: list[int]
    S: ca.SX
    W: ca.SX | None = None      # ∂[V'_C; Ω'_C]/∂ḟ_P (6 × n_P) on a flexible parent, else None


@dataclass
class KinematicTree:
    spec: VehicleSpec
    t: ca.SX
    q: ca.SX
    v: ca.SX
    u: ca.SX
    p: ca.SX
    q_coords: list[Coordinate]
    v_coords: list[Coordinate]
    bodies: dict[str, BodyKinematics]
    body_order: list[str]
    qdot: ca.SX                               # q̇ = N(q) v + n(signals)
    signals: list[Signal]
    joint_wrenches: list[BodyWrench] = field(default_factory=list)
    free_joints: list[tuple[str, str, int]] = field(default_factory=list)  # (joint, child, q index)
    symbol_values: dict[str, ca.SX] = field(default_factory=dict)
    spring_energy: ca.SX = field(default_factory=lambda: ca.SX(0))
    derived: dict[str, ca.SX] = field(default_factory=dict)   # derived signals, set with the loads
    links: dict[str, Link] = field(default_factory=dict)     # per body, for mbd/recursive.py

    def substitute_signals(self, exprs: list) -> list:
        """Replace the prescribed-signal placeholders by their expressions in (t, q, u, p)."""
        if not self.signals:
            return list(exprs)
        ph = ca.vertcat(*[s.pos for s in self.signals], *[s.rate for s in self.signals],
                        *[s.acc for s in self.signals])
        val = ca.vertcat(*[s.pos_expr for s in self.signals], *[s.rate_expr for s in self.signals],
                         *[s.acc_expr for s in self.signals])
        return ca.substitute(list(exprs), [ph], [val])

    def scalar(self, value) -> ca.SX:
        """SX of a scalar field: number, parameter name or input name."""
        if isinstance(value, str):
            return self.symbol_values[value]
        return ca.SX(float(value))

    def point(self, body: str, pt) -> ca.SX:
        """A body point (name or coordinates) as SX(3) in body axes, from the centre of mass."""
        if isinstance(pt, str):
            return self.bodies[body].points[pt] if body in self.bodies else None
        return ca.vertcat(*[self.scalar(c) for c in pt])


def _unit(kind: str, rate: bool) -> str:
    base = "rad" if kind == "rotation" else "m"
    return rate_unit(base) if rate else base


def signal_expressions(sig, t, lookup_input, scalar, q_pos):
    """(s, ṡ, s̈) expressions of a signal description."""
    kind = sig.type
    zero = ca.densify(ca.SX(1, 1))
    if kind == "input_rate":
        acc = lookup_input(sig.accel) if sig.accel else zero
        return q_pos, lookup_input(sig.rate), acc
    if kind == "input_position":
        rate = lookup_input(sig.rate) if sig.rate else zero
        acc = lookup_input(sig.accel) if sig.accel else zero
        return lookup_input(sig.position), rate, acc
    tau = ca.SX.sym("tau")
    if kind == "constant":
        s = scalar(sig.value) + 0 * tau
    elif kind == "ramp":
        s = scalar(sig.initial) + scalar(sig.rate) * tau
    elif kind == "sine":
        s = scalar(sig.offset) + scalar(sig.amplitude) * ca.sin(
            2 * ca.pi * scalar(sig.frequency_hz) * tau + scalar(sig.phase))
    elif kind == "polynomial":
        s = sum(scalar(c) * tau ** k for k, c in enumerate(sig.coefficients))
    else:  # pragma: no cover - the description's union admits no other type
        raise BuildError(f"unknown signal type {kind!r}")
    sd = ca.jacobian(s, tau)
    sdd = ca.jacobian(sd, tau)
    # the coefficients may be parameters or inputs: substitute time rather than closing a Function
    return tuple(ca.substitute([ca.densify(e) for e in (s, sd, sdd)], [tau], [t]))


def body_kinematics(b, R_WB, p_W, v_B, w_B, scalar, modal=None):
    """The body of the engine for description ``b``: a :class:`ModalBody` when ``modal`` = (modal
    integrals, f, ḟ) is given for a flexible body, else a rigid body (``scalar`` resolves names)."""
    if isinstance(b, FlexibleBodySpec):
        data, f, fdot = modal
        pts = {k: ca.vertcat(*[float(c) for c in xyz]) for k, xyz in b.points.items()}
        return ModalBody(b.name, data, R_WB, p_W, v_B, w_B, f, fdot, pts)
    I = b.inertia
    ixx, iyy, izz = scalar(I.ixx), scalar(I.iyy), scalar(I.izz)
    ixy, ixz, iyz = scalar(I.ixy), scalar(I.ixz), scalar(I.iyz)
    J = ca.vertcat(ca.horzcat(ixx, -ixy, -ixz), ca.horzcat(-ixy, iyy, -iyz), ca.horzcat(-ixz, -iyz, izz))
    pts = {k: ca.vertcat(*[scalar(c) for c in xyz]) for k, xyz in b.points.items()}
    return BodyKinematics(b.name, scalar(b.mass), J, R_WB, p_W, v_B, w_B, pts)


def graph_symbols(spec: VehicleSpec):
    """The symbols of a description's graph: (t, u, p, table, scalar), u the inputs and p the
    parameters in description order, ``table`` name -> symbol, ``scalar(value)`` a name's symbol or
    a number as SX."""
    params = [q.name for q in spec.parameters]
    inputs = [v.name for v in spec.inputs]
    t = ca.SX.sym("t")
    u = ca.SX.sym("u", len(inputs))
    p = ca.SX.sym("p", len(params))
    table = {n: p[i] for i, n in enumerate(params)}
    table.update({n: u[i] for i, n in enumerate(inputs)})

    def scalar(value):
        return table[value] if isinstance(value, str) else ca.SX(float(value))

    return t, u, p, table, scalar


def build_tree(spec: VehicleSpec) -> KinematicTree:
    """Coordinates, symbols and body kinematics (velocities in body axes) of ``spec``."""
    t, u, p, symbol_values, scalar = graph_symbols(spec)

    def lookup_input(name):
        return symbol_values[name]

    # joints in tree order: a joint comes after the joint that created its parent
    by_child = {j.child: j for j in spec.joints}
    order, placed = [], {"world"}
    pending = list(spec.joints)
    while pending:
        progressed = False
        for j in list(pending):
            if j.parent in placed:
                order.append(j)
                placed.add(j.child)
                pending.remove(j)
                progressed = True
        if not progressed:  # the description validator rejects this already
            raise BuildError(f"joints {[j.name for j in pending]} do not connect to the world")
    del by_child

    # ---- coordinates
    q_coords: list[Coordinate] = []
    v_coords: list[Coordinate] = []
    layout = {}
    for j in order:
        if j.type == "free":
            qi = len(q_coords)
            vi = len(v_coords)
            for n, unit in (("x", "m"), ("y", "m"), ("z", "m"), ("qw", "1"), ("qx", "1"), ("qy", "1"), ("qz", "1")):
                q_coords.append(Coordinate(f"{j.name}.{n}", unit, j.name))
            for n, unit in (("vx", "m/s"), ("vy", "m/s"), ("vz", "m/s"), ("wx", "rad/s"), ("wy", "rad/s"), ("wz", "rad/s")):
                v_coords.append(Coordinate(f"{j.name}.{n}", unit, j.name))
            layout[j.name] = (qi, vi)
            continue
        entries = []
        for m in j.motions():
            if m.is_free:
                entries.append(("free", m, len(q_coords), len(v_coords)))
                q_coords.append(Coordinate(f"{j.name}.{m.name}", _unit(m.kind, False), j.name))
                v_coords.append(Coordinate(f"{j.name}.{m.name}_rate", _unit(m.kind, True), j.name))
        for m in j.motions():
            if not m.is_free and m.signal.type == "input_rate":
                entries.append(("integrated", m, len(q_coords), None))
                q_coords.append(Coordinate(f"{j.name}.{m.name}", _unit(m.kind, False), j.name,
                                           "integrated from input " + m.signal.rate))
        layout[j.name] = entries

    # modal coordinates of flexible bodies, after their joint's coordinates
    specs = {b.name: b for b in spec.bodies}
    modal_data, modal_index = {}, {}
    for j in order:
        b = specs[j.child]
        if not isinstance(b, FlexibleBodySpec):
            continue
        data = modal_integrals(b.beam, b.name)
        modal_data[b.name] = data
        modal_index[b.name] = (len(q_coords), len(v_coords))
        for mode in data.mode_names:
            q_coords.append(Coordinate(f"{b.name}.{mode}", "m", b.name, f"tip deflection of mode {mode}"))
            v_coords.append(Coordinate(f"{b.name}.{mode}_rate", "m/s", b.name))

    q = ca.SX.sym("q", len(q_coords))
    v = ca.SX.sym("v", len(v_coords))
    qdot = [None] * len(q_coords)
    signals: list[Signal] = []
    bodies: dict[str, BodyKinematics] = {}
    joint_wrenches: list[BodyWrench] = []
    free_joints = []
    spring_energy = ca.SX(0)
    links: dict[str, Link] = {}

    def modal_columns(name) -> list[int]:
        if name not in modal_index:
            return []
        return list(range(modal_index[name][1], modal_index[name][1] + modal_data[name].n_modes))

    def make_body(name, R_WB, p_W, v_B, w_B) -> BodyKinematics:
        b = specs[name]
        if isinstance(b, FlexibleBodySpec):
            qi, vi = modal_index[name]
            n = modal_data[name].n_modes
            for k in range(n):
                qdot[qi + k] = v[vi + k]
            return body_kinematics(b, R_WB, p_W, v_B, w_B, scalar, (modal_data[name], q[qi: qi + n], v[vi: vi + n]))
        return body_kinematics(b, R_WB, p_W, v_B, w_B, scalar)

    def point_of(body_name, pt):
        if isinstance(pt, str):
            return bodies[body_name].points[pt]
        return ca.vertcat(*[scalar(c) for c in pt])

    for j in order:
        if j.type == "free":
            qi, vi = layout[j.name]
            def at_origin(pt):
                return not isinstance(pt, str) and all(c == 0.0 for c in pt)
            if not (at_origin(j.parent_point) and at_origin(j.child_point)) or j.parent_rotation or j.child_rotation:
                raise BuildError(f"joint {j.name!r}: a free joint places the child's centre of mass directly; "
                                 f"leave its parent/child points and rotations at their defaults")
            quat = q[qi + 3: qi + 7]
            R = quat_to_rotation(quat)
            vB, wB = v[vi: vi + 3], v[vi + 3: vi + 6]
            for k in range(3):
                qdot[qi + k] = (R @ vB)[k]
            qd = quat_rate(quat, wB)
            for k in range(4):
                qdot[qi + 3 + k] = qd[k]
            bodies[j.child] = make_body(j.child, R, q[qi: qi + 3], vB, wB)
            free_joints.append((j.name, j.child, qi))
            own = list(range(vi, vi + 6)) + modal_columns(j.child)
            links[j.child] = Link(j.child, None, None, None, own, ca.SX.eye(len(own)))
            continue

        # parent kinematics (the world is fixed)
        if j.parent == "world":
            R_WP, p_WP, vP, wP = ca.SX.eye(3), ca.SX.zeros(3), ca.SX.zeros(3), ca.SX.zeros(3)
            parent_body = None
        else:
            parent_body = bodies[j.parent]
            R_WP, p_WP, vP, wP = parent_body.R_WB, parent_body.p_WB_W, parent_body.v_B, parent_body.w_B
        p_PJ = point_of(j.parent, j.parent_point) if j.parent != "world" else ca.vertcat(*[scalar(c) for c in j.parent_point])
        # the attachment frame A on the parent (it moves and turns with a flexible parent's deformation)
        if parent_body is not None:
            r_A, R_PA, rdot_A, w_A = parent_body.frame_at(p_PJ)
        else:
            r_A, R_PA, rdot_A, w_A = p_PJ, ca.SX.eye(3), ca.SX.zeros(3), ca.SX.zeros(3)
        if isinstance(specs[j.child], FlexibleBodySpec) and (
                isinstance(j.child_point, str) or any(c != 0.0 for c in j.child_point) or j.child_rotation):
            raise BuildError(f"joint {j.name!r}: a flexible body is attached at its clamped root: leave child_point "
                             f"and child_rotation at their defaults")
        R_PJ = ca.DM(rotation_matrix(j.parent_rotation))
        R_CJ = ca.DM(rotation_matrix(j.child_rotation))
        p_CJ = ca.vertcat(*[scalar(c) for c in specs[j.child].points[j.child_point]]) \
            if isinstance(j.child_point, str) else ca.vertcat(*[scalar(c) for c in j.child_point])

        values, rates = [], []
        own_v: list[int] = []
        entry_for = {e[1].name: e for e in layout[j.name]}
        for m in j.motions():
            if m.is_free:
                _, _, qi, vi = entry_for[m.name]
                values.append(q[qi])
                rates.append(v[vi])
                own_v.append(vi)
                qdot[qi] = v[vi]
            else:
                tag = f"{j.name}.{m.name}"
                pos, rate, acc = ca.SX.sym(tag + ".s"), ca.SX.sym(tag + ".sd"), ca.SX.sym(tag + ".sdd")
                q_pos = q[entry_for[m.name][2]] if m.name in entry_for else None
                pe, re, ae = signal_expressions(m.signal, t, lookup_input, scalar, q_pos)
                signals.append(Signal(tag, pos, rate, acc, pe, re, ae))
                if m.name in entry_for:
                    qdot[entry_for[m.name][2]] = rate
                values.append(pos)
                rates.append(rate)
        chain = motion_chain(j.motions(), values, rates)

        R_AC = R_PJ @ chain.R @ R_CJ.T
        w_rel_C = R_CJ @ chain.w
        r_AC = R_PJ @ chain.t - R_AC @ p_CJ
        rdot_AC = R_PJ @ chain.tdot - R_AC @ ca.cross(w_rel_C, p_CJ)
        R_PC = R_PA @ R_AC
        r_PC = r_A + R_PA @ r_AC
        rdot_PC = rdot_A + R_PA @ (ca.cross(w_A, r_AC) + rdot_AC)
        w_C = R_PC.T @ wP + R_AC.T @ w_A + w_rel_C
        v_C = R_PC.T @ (vP + ca.cross(wP, r_PC) + rdot_PC)
        bodies[j.child] = make_body(j.child, R_WP @ R_PC, p_WP + R_WP @ r_PC, v_C, w_C)
        # the joint's own motion in child axes: Ω_rel = R_CJ ω, V_rel = R_PCᵀ R_PA ṙ_AC = R_ACᵀ ṙ_AC
        # = R_CJ Rᵀ ṫ − Ω_rel × p_CJ (R_ACᵀ R_PJ = R_CJ Rᵀ); then the child's own modal rates
        twist = ca.vertcat(R_CJ @ (chain.R.T @ chain.tdot) - ca.cross(w_rel_C, p_CJ), w_rel_C)
        S_cols = ca.jacobian(twist, ca.vertcat(*[v[i] for i in own_v])) if own_v else ca.SX(6, 0)
        modal = modal_columns(j.child)
        if modal:
            S_cols = ca.diagcat(S_cols, ca.SX.eye(len(modal)))
        W = None
        if parent_body is not None and parent_body.n_modes:
            W = ca.jacobian(ca.vertcat(v_C, w_C), parent_body.fdot)
        links[j.child] = Link(j.child, None if parent_body is None else j.parent, R_PC, r_PC, own_v + modal,
                              S_cols, W)

        # spring-dampers as equal and opposite wrenches on child and parent (seed 000, eqs. 26-27)
        for k, m in enumerate(j.motions()):
            if m.spring is None:
                continue
            sp = m.spring
            gen = -scalar(sp.stiffness) * (values[k] - scalar(sp.rest)) - scalar(sp.damping) * rates[k]
            spring_energy = spring_energy + 0.5 * scalar(sp.stiffness) * (values[k] - scalar(sp.rest)) ** 2
            dir_JP = chain.before[k] @ ca.DM(m.axis)          # axis in J_P axes
            dir_child = R_CJ @ chain.R.T @ dir_JP              # in child body axes
            child_body = bodies[j.child]
            if m.kind == "rotation":
                joint_wrenches.append(child_body.torque_wrench(dir_child * gen))
                if parent_body is not None:
                    joint_wrenches.append(parent_body.torque_wrench(-(R_PA @ R_PJ @ dir_JP) * gen, p_PJ))
            else:
                f_child = dir_child * gen
                joint_wrenches.append(child_body.wrench_at(f_child, p_CJ))
                if parent_body is not None:
                    f_parent = -(R_PA @ R_PJ @ dir_JP) * gen
                    offset = R_PA @ R_PJ @ chain.t       # the joint's point, from the attachment point
                    joint_wrenches.append(parent_body.wrench_at(f_parent, p_PJ))
                    joint_wrenches.append(parent_body.torque_wrench(ca.cross(offset, f_parent), p_PJ))

    return KinematicTree(
        spec=spec, t=t, q=q, v=v, u=u, p=p, q_coords=q_coords, v_coords=v_coords,
        bodies=bodies, body_order=[j.child for j in order], qdot=ca.vertcat(*qdot),
        signals=signals, joint_wrenches=joint_wrenches, free_joints=free_joints,
        symbol_values=symbol_values, spring_energy=spring_energy, links=links,
    )
