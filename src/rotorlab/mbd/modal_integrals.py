"""Modal integrals of a beam body (seed 002, eqs. 5-8) from its modes, by exact quadrature.

The beam's modes along body z and body y come from :func:`~rotorlab.mbd.beam_modes.beam_modes`
(clamped-free, with the tip mass and the tip body's rotary inertia about the bending axis, and for
a blade the rotating-beam basis at ``mode_spin_rate``). Deflection along z turns a section about
−y by w_z', deflection along y about +z by w_y'. All integrands are polynomials in x: the
Gauss-Legendre rules below integrate them exactly.
"""

from __future__ import annotations

import numpy as np
from numpy.polynomial import legendre as npleg

from ..errors import BuildError
from ..spec.flexible import BeamSpec
from .beam_modes import BeamModes, BeamProperties, beam_modes
from .bodies import ModalIntegrals

__all__ = ["plane_modes", "modal_integrals"]


def plane_modes(beam: BeamSpec, plane: str, name: str = "") -> BeamModes | None:
    """The basis modes of ``beam`` for deflection along body ``plane`` ('z' or 'y'), or None."""
    n = getattr(beam, f"modes_{plane}")
    if not beam.flexible or n == 0:
        return None
    # rotary inertia about the bending axis: y for deflection along z, z for deflection along y
    j_tip = beam.tip_inertia[1] if plane == "z" else beam.tip_inertia[2]
    props = BeamProperties(beam.length, getattr(beam, f"bending_stiffness_{plane}"), beam.mass_per_length,
                           beam.tip_mass, j_tip, beam.mode_spin_rate, beam.mode_hub_radius, in_plane=(plane == "y"))
    try:
        return beam_modes(props, n, beam.ritz_functions)
    except BuildError as err:
        raise BuildError(f"body {name!r}: bending along {plane}: {err}") from None


_INTEGRALS: dict[str, ModalIntegrals] = {}
_MAX_CACHED = 64


def modal_integrals(beam: BeamSpec, name: str = "") -> ModalIntegrals:
    """Shabana's inertia invariants, K_ff and D_ff of a beam body (numbers, SI).

    Computed once per beam description (identical arms or blades, and both formulations of a
    vehicle, share one immutable result); ``name`` only labels error messages."""
    key = beam.model_dump_json()
    hit = _INTEGRALS.get(key)
    if hit is None:
        hit = _modal_integrals(beam, name)
        if len(_INTEGRALS) >= _MAX_CACHED:
            _INTEGRALS.pop(next(iter(_INTEGRALS)))
        _INTEGRALS[key] = hit
    return hit


def _modal_integrals(beam: BeamSpec, name: str = "") -> ModalIntegrals:
    L, mu = beam.length, beam.mass_per_length
    planes = [(p, plane_modes(beam, p, name)) for p in ("z", "y")]
    planes = [(p, m) for p, m in planes if m is not None]
    n = sum(m.frequencies.size for _, m in planes)
    names = tuple(f"{p}{k + 1}" for p, m in planes for k in range(m.frequencies.size))
    nf = beam.ritz_functions

    def shape_at(x: float):
        """Φ(x) (3×n), the rotation vector per unit f (3×n) and G(x) = ∫₀ˣ Φ'ᵀΦ' (n×n)."""
        phi = np.zeros((3, n))
        psi = np.zeros((3, n))
        G = np.zeros((n, n))
        s, w = npleg.leggauss(2 * nf + 3)
        xi, wi = 0.5 * x * (s + 1.0), 0.5 * x * w
        col = 0
        for p, m in planes:
            k = m.frequencies.size
            axis, rot, sign = (2, 1, -1.0) if p == "z" else (1, 2, 1.0)
            phi[axis, col:col + k] = m.shape(x)
            psi[rot, col:col + k] = sign * m.slope(x)
            if x > 0:
                d = m.slope(xi)
                G[col:col + k, col:col + k] = (d.T * wi) @ d
            col += k
        return phi, psi, G

    # quadrature over the span (exact for the degree-(4 nf + 2) integrands G G) plus the tip point mass
    s, w = npleg.leggauss(2 * nf + 3)
    xs = list(0.5 * L * (s + 1.0)) + [L]
    dms = list(0.5 * L * w * mu) + [beam.tip_mass]
    mass = mu * L + beam.tip_mass
    S0 = np.zeros(3)
    S_phi = np.zeros((3, n))
    G_bar = np.zeros((n, n))
    xG = np.zeros((n, n))
    J0 = np.zeros((3, 3))
    x_phi = np.zeros((3, n))
    phi_phi = np.zeros((n, n, 3, 3))
    phi_cross = np.zeros((n, n, 3))
    M_ff = np.zeros((n, n))
    G_phi = np.zeros((n, n, 3, n))
    GG = np.zeros((n, n, n, n))
    for x, dm in zip(xs, dms):
        if dm == 0.0:
            continue
        X = np.array([x, 0.0, 0.0])
        phi, _, G = shape_at(x)
        S0 += dm * X
        S_phi += dm * phi
        G_bar += dm * G
        xG += dm * x * G
        J0 += dm * (X @ X * np.eye(3) - np.outer(X, X))
        x_phi += dm * x * phi
        phi_phi += dm * np.einsum("ik,jl->klij", phi, phi)
        phi_cross += dm * np.cross(phi.T[:, None, :], phi.T[None, :, :])
        M_ff += dm * phi.T @ phi
        G_phi += dm * np.einsum("ij,ak->ijak", G, phi)
        GG += dm * np.einsum("ij,kl->ijkl", G, G)
    J0 += beam.polar_inertia_per_length * L * np.diag([1.0, 0.5, 0.5])

    # stiffness: EI ∫ φ_k'' φ_l'' per plane (K_ff); basis frequencies; damping
    K_ff = np.zeros((n, n))
    omegas = np.zeros(n)
    sg, wg = npleg.leggauss(nf + 2)
    xg, wx = 0.5 * L * (sg + 1.0), 0.5 * L * wg
    col = 0
    for _plane, m in planes:
        k = m.frequencies.size
        c = m.curvature(xg)
        K_ff[col:col + k, col:col + k] = m.beam.bending_stiffness * (c.T * wx) @ c
        omegas[col:col + k] = m.frequencies
        col += k
    _, psi_tip, _ = shape_at(L)
    J_tip = np.diag(beam.tip_inertia)
    M_full = M_ff + psi_tip.T @ J_tip @ psi_tip
    if beam.damping.type == "modal":
        D_ff = np.diag(2.0 * beam.damping.ratio * omegas * np.diag(M_full))
    else:
        D_ff = beam.damping.alpha * M_full + beam.damping.beta * K_ff
    return ModalIntegrals(mass=mass, S0=S0, S_phi=S_phi, G_bar=G_bar, xG=xG, J0=J0, x_phi=x_phi, phi_phi=phi_phi,
                          phi_cross=phi_cross, G_phi=G_phi, GG=GG, M_ff=M_ff, K_ff=K_ff, D_ff=D_ff, J_tip=J_tip, psi_tip=psi_tip,
                          frequencies=omegas, foreshortening=beam.foreshortening, length=L, mode_names=names,
                          shape_at=shape_at)
