r"""Shapes that change over a run: flexible bodies bent by their modal coordinates and rotor discs
tilted by their flapping. For pictures (``rotorlab.plots.animation``).

*Flexible bodies* (``rotorlab.spec.flexible``): a point of a shape on a beam body at undeformed
body coordinates (x, y, z) is drawn at (x, y, z) + Φ(x) f, with Φ(x) (3 × n) the mode shapes of
the body's modal basis (``rotorlab.mbd.modal_integrals``: deflection along z and y, each mode
normalized to a unit tip deflection, so a modal coordinate f_k is the tip deflection of its mode
[m]), x clamped to [0, L], and with ``foreshortening`` the axial shortening −½ fᵀ G(x) f of the
deflected centreline, G(x) = ∫₀ˣ Φ'ᵀ Φ' dξ (the kinematics of ``rotorlab.mbd.bodies.ModalBody``;
the sections' rotation is not applied to the thin display cross-section).

*Flapping rotor discs* (``rotor_disc`` with ``flapping``): the drawn disc is the tip-path cone
of the blades, the blade tip at azimuth ψ at

    r_S(ψ) = e R e_r(ψ) + (1 − e) R (cos β(ψ) e_r(ψ) − sin β(ψ) z_S),
    β(ψ) = β_0 + β_1c cos ψ + β_1s sin ψ,   e_r = (−cos ψ, −s sin ψ, 0)

in the shaft frame S (ψ from −x_S (aft) in the sense s of rotation, tip up = −z_S;
``rotorlab.aero.rotor_loads``), with β_0, β_1c, β_1s the load's outputs ``<name>.beta_0|1c|1s``
evaluated at each frame's state.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..spec.flexible import FlexibleBodySpec

__all__ = ["shape_deformations"]


def _outputs_at(model, t, X, U, p) -> np.ndarray:
    """Model outputs (N, ny) at the frames."""
    n = len(t)
    fn = model.functions["outputs"].map(n)
    U = np.asarray(U, float).reshape(n, model.nu)
    return np.asarray(fn(np.asarray(t, float)[None, :], np.asarray(X, float).T, U.T,
                         np.tile(np.asarray(p, float).reshape(-1, 1), (1, n)))).T.reshape(n, -1)


def _beam_fields(body: FlexibleBodySpec, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
    """Φ(x) (len(xs), 3, n) and, with foreshortening, G(x) = ∫₀ˣ Φ'ᵀΦ' (len(xs), n, n) at the spans
    ``xs``, from the modes of ``rotorlab.mbd.modal_integrals.plane_modes`` (the body's own basis, in
    the order z modes then y modes), vectorized over xs."""
    from numpy.polynomial import legendre as npleg

    from ..mbd.modal_integrals import plane_modes
    beam = body.beam
    planes = [(pl, m) for pl in ("z", "y") if (m := plane_modes(beam, pl, body.name)) is not None]
    n = sum(m.frequencies.size for _pl, m in planes)
    phi = np.zeros((xs.size, 3, n))
    G = np.zeros((xs.size, n, n)) if beam.foreshortening else None
    s, w = npleg.leggauss(2 * beam.ritz_functions + 3)
    nodes = np.outer(xs, 0.5 * (s + 1.0))                   # Gauss nodes of [0, x] for every x
    weights = np.outer(xs, 0.5 * w)
    col = 0
    for pl, m in planes:
        k = m.frequencies.size
        phi[:, 2 if pl == "z" else 1, col:col + k] = m.shape(xs)
        if G is not None:
            d = m.slope(nodes.reshape(-1)).reshape(xs.size, s.size, k)
            G[:, col:col + k, col:col + k] = np.einsum("xg,xgi,xgj->xij", weights, d, d)
        col += k
    return phi, G


_FIELDS: dict = {}          # (beam description, spans) -> (Φ, G): identical arms or blades share one


def _beam_deformation(body: FlexibleBodySpec, f: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    L = float(body.beam.length)

    def deform(verts: np.ndarray) -> np.ndarray:
        verts = np.asarray(verts, float)
        xs, where = np.unique(np.clip(verts[:, 0], 0.0, L), return_inverse=True)
        key = (body.beam.model_dump_json(), xs.tobytes())
        if key not in _FIELDS:
            if len(_FIELDS) >= 64:
                _FIELDS.pop(next(iter(_FIELDS)))
            _FIELDS[key] = _beam_fields(body, xs)
        phi, G = _FIELDS[key]
        out = verts[None] + np.einsum("xan,tn->txa", phi, f)[:, where]
        if G is not None:
            out[:, :, 0] -= 0.5 * np.einsum("ti,xij,tj->tx", f, G, f)[:, where]
        return out
    return deform


def _disc_deformation(shape, hinge: float, sense: float, beta: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    c = np.asarray(shape.center, float)
    R_shape = np.asarray(shape.rotation, float)
    radius = float(shape.size[0])

    def deform(verts: np.ndarray) -> np.ndarray:
        local = (np.asarray(verts, float) - c) @ R_shape           # shape (= shaft) axes
        a = np.arctan2(local[:, 1], local[:, 0])
        cos_psi, sin_psi = -np.cos(a), -sense * np.sin(a)           # e_r(ψ) = (cos a, sin a, 0)
        e_r = np.column_stack([np.cos(a), np.sin(a), np.zeros_like(a)])
        b = beta[:, :1] + beta[:, 1:2] * cos_psi[None] + beta[:, 2:3] * sin_psi[None]     # (N, nv)
        tip = (hinge * radius + (1 - hinge) * radius * np.cos(b))[..., None] * e_r[None] \
            - ((1 - hinge) * radius * np.sin(b))[..., None] * np.array([0.0, 0.0, 1.0])
        return c + tip @ R_shape.T
    return deform


def shape_deformations(model, shapes, t, X, U, p) -> dict[int, Callable[[np.ndarray], np.ndarray]]:
    """For each shape (index into ``shapes``) that changes over the frames (times ``t``, states
    ``X`` (N, nx), inputs ``U``, parameter vector ``p``), a map of its body-axis vertices (nv, 3)
    to their positions at every frame (N, nv, 3)."""
    spec = model.spec
    out: dict[int, Callable] = {}
    X = np.asarray(X, float)
    index = {n: k for k, n in enumerate(model.state_names)}
    flexible = {b.name: b for b in spec.bodies if isinstance(b, FlexibleBodySpec) and b.beam.flexible}
    from ..mbd.modal_integrals import modal_integrals
    for name, body in flexible.items():
        modes = modal_integrals(body.beam, name).mode_names
        cols = [index.get(f"{name}.{m}") for m in modes]
        if not modes or any(c is None for c in cols):
            continue
        deform = _beam_deformation(body, X[:, cols])
        for k, s in enumerate(shapes):
            if s.body == name:
                out[k] = deform
    flapping = [ld for ld in spec.loads if getattr(ld, "type", "") == "rotor_disc"
                and getattr(ld, "flapping", None) is not None and ld.name]
    if flapping and len(t):
        names = list(model.output_names)
        wanted = [[f"{ld.name}.beta_{h}" for h in ("0", "1c", "1s")] for ld in flapping]
        if all(w in names for ws in wanted for w in ws):
            y = _outputs_at(model, t, X, U, p)
            values = dict(zip(model.parameter_names, np.asarray(p, float).tolist()))
            for ld, ws in zip(flapping, wanted):
                beta = y[:, [names.index(w) for w in ws]]
                hinge = ld.flapping.hinge_offset
                hinge = float(values[hinge]) if isinstance(hinge, str) else float(hinge)
                for k, s in enumerate(shapes):
                    if s.kind == "disc" and s.body == ld.body and s.source == f"rotor {ld.name}":
                        out[k] = _disc_deformation(s, hinge, float(ld.rotor.rotation), beta)
    return out
