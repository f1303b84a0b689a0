r"""A linear mode as motion of the bodies: the states over one period of the mode, for pictures.

For the mode with eigenvalue λ and right eigenvector v of a linear model (reduced states ξ, see
:mod:`rotorlab.analysis.linearization`), the reduced deviation drawn at time t is

.. math::
    \delta\xi(t) = a\,\mathrm{Re}\big(v\,e^{i\omega t}\big), \quad 0 \le t \le 2\pi/\omega
    \quad\text{(oscillatory, } \omega = \mathrm{Im}\,\lambda > 0\text{)}, \qquad
    \delta\xi(t) = a\,v \sin(2\pi t/T) \quad\text{(real } \lambda\text{, shown over } T = 2\text{ s)}

with the growth or decay e^{Re λ t} left out (the shape and the phases of the mode, not its
envelope). The full state is x = φ(ξ0 + δξ): a joint coordinate or rate adds its component, a
free joint's attitude is q0 ⊗ exp(δθ) (the reduction of the linearization, exact, so the drawn
attitude stays a rotation at any amplitude); prescribed coordinates (a rotor's azimuth) keep
their value at the point. The scale a makes the largest displacement of any body equal to the
``amplitude`` asked for, with a body's displacement measured as the move of its reference point
plus the angle it turns times its size r_b (the farthest point of its display shapes from its
origin), an upper bound on the move of every point of its picture, plus the largest deflection of a
bending shape (a flexible body or a flapping disc, :mod:`rotorlab.analysis.deformation`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ..errors import SpecError
from .poses import BodyPoses, poses_at

__all__ = ["ModeMotion", "mode_motion", "reduced_to_full"]

#: the real (non-oscillatory) modes are shown over this many seconds
REAL_MODE_PERIOD = 2.0


@dataclass(frozen=True)
class ModeMotion:
    """One mode drawn as motion: ``time`` (N,) [s], the full states ``X`` (N, nx), inputs ``U``
    (N, nu) and parameters ``p`` for the model's functions, the body ``poses``, the scale ``scale``
    of the eigenvector and the largest body displacement ``displacement`` [m] that it gives."""

    index: int
    mode: object
    time: np.ndarray
    X: np.ndarray
    U: np.ndarray
    p: np.ndarray
    poses: BodyPoses
    scale: float
    displacement: float
    period: float


def _quat_mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array([aw * bw - ax * bx - ay * by - az * bz, aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx, aw * bz + ax * by - ay * bx + az * bw])


def _quat_exp(d: np.ndarray) -> np.ndarray:
    th = float(np.linalg.norm(d))
    if th < 1e-12:
        return np.array([1.0, 0.5 * d[0], 0.5 * d[1], 0.5 * d[2]]) / np.sqrt(1.0 + 0.25 * th * th)
    return np.concatenate([[np.cos(th / 2)], np.sin(th / 2) * d / th])


def reduced_to_full(model, lin, dxi: np.ndarray) -> np.ndarray:
    """The full state x = φ(ξ0 + δξ) of ``model`` for a reduced deviation ``dxi`` (n,) of ``lin``."""
    x = np.asarray(lin.x0, float).copy()
    index = {n: k for k, n in enumerate(model.state_names)}
    quats = {j: qi + 3 for j, _c, qi in model.free_joints}
    for k, name in enumerate(lin.state_names):
        if name in index:
            x[index[name]] += dxi[k]
        elif name.endswith(".dtheta_x") and name[:-len(".dtheta_x")] in quats:
            i = quats[name[:-len(".dtheta_x")]]
            x[i:i + 4] = _quat_mul(x[i:i + 4], _quat_exp(np.asarray(dxi[k:k + 3], float)))
    return x


def _body_sizes(shapes, bodies: list[str]) -> np.ndarray:
    """r_b: the farthest point of each body's display shapes from its origin [m]."""
    r = np.zeros(len(bodies))
    where = {b: k for k, b in enumerate(bodies)}
    for s in shapes:
        if s.body in where:
            k = where[s.body]
            r[k] = max(r[k], float(np.linalg.norm(s.center)) + 0.5 * float(np.linalg.norm(s.size)))
    return r


def _displacement(poses: BodyPoses, ref: BodyPoses, sizes: np.ndarray, bending: float = 0.0) -> float:
    """max over time and bodies of |Δp_b| + r_b·(angle of R_b R_b,ref^T) + the largest deflection of
    a flexible shape (``bending``)."""
    dp = np.linalg.norm(poses.positions - ref.positions[:1], axis=2)
    rel = np.einsum("nbij,bkj->nbik", poses.rotations, ref.rotations[0])
    cos = np.clip(0.5 * (np.trace(rel, axis1=2, axis2=3) - 1.0), -1.0, 1.0)
    return float(np.max(dp + sizes[None, :] * np.arccos(cos), initial=0.0)) + bending


def _sample_points(shape) -> np.ndarray:
    """Points of a shape in body axes: along its axes and at its corners (a disc: its rim)."""
    c, R = np.asarray(shape.center, float), np.asarray(shape.rotation, float)
    if shape.kind == "disc":
        a = np.linspace(0.0, 2 * np.pi, 16, endpoint=False)
        local = shape.size[0] * np.column_stack([np.cos(a), np.sin(a), np.zeros_like(a)])
    else:
        h = 0.5 * np.asarray(shape.size, float)
        u = np.linspace(-1.0, 1.0, 13)
        local = np.vstack([np.outer(u, e) * h for e in np.eye(3)]
                          + [np.array([[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)]) * h])
    return c + local @ R.T


def _bending(model, shapes, t, X, U, p) -> float:
    """The largest move of a point of a deforming shape (flexible body, flapping disc) [m]."""
    from .deformation import shape_deformations
    worst = 0.0
    for k, deform in shape_deformations(model, shapes, t, X, U, p).items():
        pts = _sample_points(shapes[k])
        worst = max(worst, float(np.max(np.linalg.norm(deform(pts) - pts[None], axis=2), initial=0.0)))
    return worst


def mode_motion(model, lin, table, index: int, *, amplitude: float | None = None, frames: int = 48,
                shapes=None) -> ModeMotion:
    """Mode ``index`` of the mode table ``table`` (of ``lin``, a linearization of ``model``) as motion
    over one period at ``frames`` frames; ``amplitude`` [m] is the largest body displacement
    (default: 15 % of the vehicle's size, from its display ``shapes``)."""
    n = len(table)
    if not isinstance(index, (int, np.integer)) or not 0 <= index < n:
        raise SpecError(f"--animate {index}: no such mode; the modes are numbered 0 to {n - 1}"
                        if n else f"--animate {index}: the linear model has no modes")
    mode = table[index]
    v = mode.eigenvector
    if v is None:
        raise SpecError(f"mode {index} has no eigenvector (a mode table of a bare matrix?)")
    if amplitude is not None and not (np.isfinite(amplitude) and amplitude > 0):
        raise SpecError(f"--amplitude {amplitude}: must be a displacement > 0 [m]")
    if shapes is None:
        from .display_geometry import display_geometry
        shapes = display_geometry(model.spec, dict(zip(model.parameter_names, np.asarray(lin.p, float).tolist())))
    oscillatory = bool(mode.pair)
    period = 2 * np.pi / mode.eigenvalue.imag if oscillatory else REAL_MODE_PERIOD
    t = np.linspace(0.0, period, int(frames) + 1)
    wave = np.exp(1j * 2 * np.pi * t / period) if oscillatory else np.sin(2 * np.pi * t / period) + 0j
    U = np.tile(np.asarray(lin.u0, float), (t.size, 1))
    p = np.asarray(lin.p, float)

    def motion(a: float):
        X = np.array([reduced_to_full(model, lin, a * np.real(v * w)) for w in wave])
        return X, replace(poses_at(model, lin.t + t, X, U, p), time=t)

    def measure(a: float):
        X, poses = motion(a)
        return X, poses, _displacement(poses, ref, sizes, _bending(model, shapes, lin.t + t, X, U, p))

    ref = poses_at(model, np.array([lin.t]), np.asarray(lin.x0, float)[None, :], U[:1], p)
    sizes = _body_sizes(shapes, ref.bodies)
    if amplitude is None:
        vehicle = float(np.max(np.linalg.norm(ref.positions[0] - ref.positions[0].mean(axis=0), axis=1)
                               + sizes, initial=0.0))
        amplitude = 0.15 * max(vehicle, 0.05)
    probe = 1e-4 / max(float(np.max(np.abs(v))), 1e-300)
    d = measure(probe)[2]
    if not d > 1e-12 * probe:
        states = ", ".join(nm for nm, _w in mode.dominant_states)
        raise SpecError(f"mode {index} ({states}) moves no body: nothing to animate")
    scale = probe * amplitude / d
    for _ in range(30):              # the poses are nonlinear in the scale: correct it to the amplitude
        X, poses, d = measure(scale)
        if abs(d / amplitude - 1.0) < 1e-10:
            break
        scale *= amplitude / d
    return ModeMotion(index, mode, t, X, U, p, poses, float(scale), d, float(period))
