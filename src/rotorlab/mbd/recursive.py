"""Recursive evaluation of the reduced mass matrix m^S and forces f^S along the kinematic tree.

The velocity transformation method forms m^S = H_Sᵀ m^H H_S and f^S = H_Sᵀ (f^H − m^H a) with
a = Ḣ_S S + Ḣ_S̄ (seed 000, eqs. 8-9; :mod:`rotorlab.mbd.equations`). On a tree H_S has the
structure H_S[i] = X_{i,p(i)} H_S[p(i)] + S_i E_i (:class:`~rotorlab.mbd.tree.Link`), so both
products can be accumulated from the leaves to the root, each subtree once (Featherstone, *Rigid
Body Dynamics Algorithms*, Springer 2008: ch. 6, the composite-rigid-body algorithm, and ch. 5,
the backward pass of recursive Newton-Euler):

    I^c_i = M_i + Σ_{c child of i} X_ciᵀ I^c_c X_ci              (composite inertias, leaves first)
    m^S[i, i] = S_iᵀ I^c_i S_i,   F = I^c_i S_i,
    m^S[i, j] = Fᵀ S_j with F ← X_{k,p(k)}ᵀ F walking k = i, p(i), ... up to j = p(k)
    G_i = (f^H_i − M_i a_i) + Σ_c X_ciᵀ G_c,   f^S[i] = S_iᵀ G_i      (f^S: one backward pass)

The body-velocity accelerations a (Ḣ_S S + Ḣ_S̄, the forward pass of Newton-Euler) are the VTM's own
directional derivative of the recursive graph of H, O(N) already. I^c is held as (m, h, Ī): mass,
first moment and inertia about the frame origin, matrix [[m 1, −h̃], [h̃, Ī]] in the engine's
[linear; angular] order; X_CPᵀ I X_CP = the same body seen from the parent:

    h_P = m r + R h,   Ī_P = R Ī Rᵀ + (m r·r + 2 r·R h) 1 − m r rᵀ − r (R h)ᵀ − (R h) rᵀ

(the parallel-axis theorem about a point off the centre of mass; Featherstone ch. 2, spatial
inertia under a change of frame).

Flexible (modal) bodies: a body's velocity block is y = [V'; Ω'; ḟ] and its modal rates are its own
columns of S. A child's [V'; Ω'] depends on its parent's y through [X, W] (W = ∂[V'; Ω']/∂ḟ_P, the
deformed attachment frame), never the child's ḟ on its parent, so only the child's 6 × 6 rigid block
of I^c reaches the parent: I^c_P += [X, W]ᵀ I^c_C[0:6, 0:6] [X, W], and forces move up as
[X, W]ᵀ F[0:6]. The rigid block keeps the (m, h, Ī) form; the modal rows C (n × 6) and D (n × n) of
a flexible composite are held as matrices.

The result equals the VTM product to round-off; the graph grows as the number of (body, ancestor)
pairs instead of bodies² × rows of H_S.
"""

from __future__ import annotations

import casadi as ca

from .tree import KinematicTree

__all__ = ["composite_rigid_body_mass_matrix", "recursive_generalized_forces"]


def _kernels() -> dict[str, ca.Function]:
    """The spatial-algebra steps as SX templates: calling one on SX arguments writes its operations
    into the caller's graph (constant zeros folded), one Python call per step instead of dozens."""
    R, r, h, f6, v6 = ca.SX.sym("R", 3, 3), ca.SX.sym("r", 3), ca.SX.sym("h", 3), ca.SX.sym("F", 6), ca.SX.sym("S", 6)
    m, Iv = ca.SX.sym("m"), ca.SX.sym("I", 6)            # Ī by its lower triangle [xx, yx, zx, yy, zy, zz]
    Ib = ca.vertcat(ca.horzcat(Iv[0], Iv[1], Iv[2]), ca.horzcat(Iv[1], Iv[3], Iv[4]), ca.horzcat(Iv[2], Iv[4], Iv[5]))
    # (m, h, Ī) of a child frame (origin at r, axes R = R_PC) as seen from the parent frame
    hR = R @ h
    RI = R @ Ib
    shift = (m * ca.dot(r, r) + 2 * ca.dot(r, hR)) * ca.SX.eye(3) - m * (r @ r.T) - r @ hR.T - hR @ r.T
    tri = [(0, 0), (1, 0), (2, 0), (1, 1), (2, 1), (2, 2)]
    I_P = ca.vertcat(*[ca.dot(RI[i, :].T, R[j, :].T) + shift[i, j] for i, j in tri])
    to_parent = ca.Function("inertia_to_parent", [m, h, Iv, R, r], [m * r + hR, I_P])
    # X_CPᵀ F for a spatial force F = [f; n] in child axes: [R f; r × R f + R n]
    fR = R @ f6[0:3]
    force = ca.Function("force_to_parent", [f6, R, r], [ca.vertcat(fR, ca.cross(r, fR) + R @ f6[3:6])])
    # [[m 1, −h̃], [h̃, Ī]] [v; ω]
    v, w = v6[0:3], v6[3:6]
    inertia = ca.Function("inertia_times", [m, h, Iv, v6], [ca.vertcat(m * v + ca.cross(w, h), ca.cross(h, v) + Ib @ w)])
    return {"to_parent": to_parent, "force": force, "inertia": inertia}


_KERNELS: dict[str, ca.Function] = {}


def _kernel(name: str) -> ca.Function:
    if not _KERNELS:
        _KERNELS.update(_kernels())
    return _KERNELS[name]


def _to_parent(m: ca.SX, h: ca.SX, Iv: ca.SX, R: ca.SX, r: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
    """(m, h, Ī) of a child frame (origin at r, axes R = R_PC) as seen from the parent frame."""
    h_P, I_P = _kernel("to_parent")(m, h, Iv, R, r)
    return m, h_P, I_P


def _force_to_parent(F: ca.SX, R: ca.SX, r: ca.SX) -> ca.SX:
    """X_CPᵀ F for spatial forces F = [f; n] (6 × k, child axes): [R f; r × R f + R n]."""
    step = _kernel("force")
    return ca.horzcat(*[step(F[:, k], R, r) for k in range(F.size2())]) if F.size2() else ca.SX(6, 0)


def _inertia_times(m: ca.SX, h: ca.SX, Iv: ca.SX, S: ca.SX) -> ca.SX:
    """[[m 1, −h̃], [h̃, Ī]] S, column by column (S motions [v; ω])."""
    step = _kernel("inertia")
    return ca.horzcat(*[step(m, h, Iv, S[:, k]) for k in range(S.size2())]) if S.size2() else ca.SX(6, 0)


def _body_inertia(block: ca.SX) -> list:
    """[m, h, Ī, C, D] of a body mass block [[m 1, −h̃, C_Vᵀ], [h̃, Ī, C_Ωᵀ], [C_V, C_Ω, D]] (rigid: h = 0
    at the centre of mass, no modal rows), Ī by its lower triangle, C = [C_V, C_Ω] (n × 6), D (n × n)."""
    J = block[3:6, 3:6]
    n = block.size1() - 6
    return [block[0, 0], ca.vertcat(block[5, 1], block[3, 2], block[4, 0]),
            ca.vertcat(J[0, 0], J[1, 0], J[2, 0], J[1, 1], J[2, 1], J[2, 2]),
            block[6:, 0:6] if n else None, block[6:, 6:] if n else None]


def _rigid_block(m: ca.SX, h: ca.SX, Iv: ca.SX) -> ca.SX:
    """The 6 × 6 matrix [[m 1, −h̃], [h̃, Ī]]."""
    hx = ca.skew(h)
    Ib = ca.vertcat(ca.horzcat(Iv[0], Iv[1], Iv[2]), ca.horzcat(Iv[1], Iv[3], Iv[4]), ca.horzcat(Iv[2], Iv[4], Iv[5]))
    return ca.vertcat(ca.horzcat(m * ca.SX.eye(3), -hx), ca.horzcat(hx, Ib))


def _motion_transform(R: ca.SX, r: ca.SX) -> ca.SX:
    """X_CP = [[Rᵀ, −Rᵀ r̃], [0, Rᵀ]]."""
    return ca.vertcat(ca.horzcat(R.T, -R.T @ ca.skew(r)), ca.horzcat(ca.SX(3, 3), R.T))


def _times_inertia(comp: list, S: ca.SX) -> ca.SX:
    """I^c S for a composite [m, h, Ī, C, D] and motions S (6 + n rows)."""
    m, h, Iv, C, D = comp
    F = _inertia_times(m, h, Iv, S[0:6, :])
    if C is None:
        return F
    return ca.vertcat(F + C.T @ S[6:, :], C @ S[0:6, :] + D @ S[6:, :])


def _force_up(F: ca.SX, link) -> ca.SX:
    """[X_CP, W]ᵀ F[0:6]: a child's spatial forces (and modal rows, which stay with the child) moved
    to the parent's velocity coordinates [V'; Ω'; ḟ_P]."""
    F6 = F[0:6, :]
    up = _force_to_parent(F6, link.R_PC, link.r_PC)
    return up if link.W is None else ca.vertcat(up, link.W.T @ F6)


def composite_rigid_body_mass_matrix(tree: KinematicTree, m_blocks: list[ca.SX]) -> ca.SX:
    """m^S of a rigid tree by composite-rigid-body inertias (module docstring); ``m_blocks`` the
    bodies' 6 × 6 m^H blocks in ``tree.body_order``. SX nv × nv, the same entries as H_Sᵀ m^H H_S."""
    order = tree.body_order
    links = tree.links
    comp = {n: _body_inertia(M) for n, M in zip(order, m_blocks)}
    for n in reversed(order):             # children come after their parents in body_order
        link = links[n]
        if link.parent is None:
            continue
        m, h, Iv = comp[n][:3]            # only the child's [V'; Ω'] block reaches its parent
        mc, hc, Ic = _to_parent(m, h, Iv, link.R_PC, link.r_PC)
        parent = comp[link.parent]
        parent[0], parent[1], parent[2] = parent[0] + mc, parent[1] + hc, parent[2] + Ic
        if link.W is not None:            # a flexible parent: its modal rows see the child through W
            IX = _rigid_block(m, h, Iv) @ _motion_transform(link.R_PC, link.r_PC)
            IW = _rigid_block(m, h, Iv) @ link.W
            parent[3] = parent[3] + link.W.T @ IX
            parent[4] = parent[4] + link.W.T @ IW
    entries: dict[tuple[int, int], ca.SX] = {}

    def put(rows, cols, block, diagonal=False):
        for a, i in enumerate(rows):
            for b, j in enumerate(cols[: a + 1] if diagonal else cols):
                e = block[a, b]
                if not e.is_zero():
                    entries[(i, j)] = e
                    entries[(j, i)] = e

    for n in order:
        link = links[n]
        if not link.v_index:
            continue
        F = _times_inertia(comp[n], link.S)
        put(link.v_index, link.v_index, link.S.T @ F, diagonal=True)
        k = n
        while links[k].parent is not None:
            F = _force_up(F, links[k])
            k = links[k].parent
            if links[k].v_index:
                put(links[k].v_index, link.v_index, links[k].S.T @ F)
    nv = tree.v.numel()
    if not entries:
        return ca.SX(nv, nv)
    keys = sorted(entries, key=lambda ij: (ij[1], ij[0]))          # column-major, as CasADi stores it
    pattern = ca.Sparsity.triplet(nv, nv, [i for i, _ in keys], [j for _, j in keys])
    return ca.SX(pattern, ca.vertcat(*[entries[ij] for ij in keys]))


def recursive_generalized_forces(tree: KinematicTree, g_blocks: list[ca.SX]) -> ca.SX:
    """f^S = H_Sᵀ g by one backward pass; ``g_blocks`` the bodies' 6-vectors f^H_i − M_i a_i in
    ``tree.body_order``."""
    order = tree.body_order
    links = tree.links
    G = dict(zip(order, g_blocks))
    for n in reversed(order):
        link = links[n]
        if link.parent is not None:
            G[link.parent] = G[link.parent] + _force_up(G[n], link)
    f_S = [None] * tree.v.numel()
    for n in order:
        link = links[n]
        if link.v_index:
            proj = link.S.T @ G[n]
            for a, i in enumerate(link.v_index):
                f_S[i] = proj[a]
    return ca.vertcat(*f_S)
