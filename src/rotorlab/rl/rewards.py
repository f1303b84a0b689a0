r"""Reward helpers for the learning environments: hovering at a point and tracking a trajectory.

Both act on a free joint of the vehicle (default ``base``): position p (world, NED) [m], attitude
quaternion q (w, x, y, z) of R_WB, body-axis velocity v_B [m/s] and rate ω_B [rad/s]
(docs/conventions.md), and on the normalized action a ∈ [-1, 1]^k (for physical actions, the same
mapping (u − centre) / half-range is applied first). Per step, evaluated after the step:

* hover, :class:`HoverReward`:

  .. math:: r = c - w_p\|p - p^*\|^2 - w_q\,\varphi^2 - w_v\|v_B\|^2 - w_\omega\|\omega_B\|^2 - w_a\|a - a^*\|^2,
            \qquad \varphi = 2\arccos\min(1, |q\cdot q^*|)

  with p*, q* the target position and attitude (default: those of the episode's nominal start, the
  hover trim), φ the angle of the rotation from q* to q [rad] and a* the action of the trim input;
* tracking, :class:`TrackingReward`:

  .. math:: r = c - w_p\|p - p_r(t)\|^2 - w_v\|R_{WB} v_B - v_r(t)\|^2 - w_\omega\|\omega_B\|^2 - w_a\|a - a^*\|^2

  with p_r(t) the reference position and v_r(t) its velocity (given, or the central difference
  (p_r(t + δ) − p_r(t − δ)) / 2δ, δ = 1 ms); the errors p_r − p and v_r − R_WB v_B are appended to
  the observation, so a policy sees where it should go.

c (``alive``) rewards every step the vehicle stays within bounds. ``max_distance`` [m] ends the episode
(terminated) once ‖p − p*‖ (or ‖p − p_r(t)‖) exceeds it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError

__all__ = ["HoverReward", "TrackingReward", "rotation_matrices"]


def rotation_matrices(q: np.ndarray) -> np.ndarray:
    """R_WB of unit quaternions (w, x, y, z), shape (..., 4) -> (..., 3, 3) (Hamilton, scalar first)."""
    w, x, y, z = (q[..., k] for k in range(4))
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], axis=-1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], axis=-1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], axis=-1),
    ], axis=-2)


def _joint_indices(model, joint: str) -> dict[str, object]:
    joints = [j for j, _c, _q in model.free_joints]
    if joint not in joints:
        raise SpecError(f"reward: {model.name} has no free joint {joint!r} (free joints: {', '.join(joints) or 'none'}); "
                        f"the hover and tracking rewards need one, or pass reward= a function (t, x, u) -> float")
    index = {n: k for k, n in enumerate(model.state_names)}
    out = {}
    for key, parts in (("p", ("x", "y", "z")), ("q", ("qw", "qx", "qy", "qz")), ("v", ("vx", "vy", "vz")),
                       ("w", ("wx", "wy", "wz"))):
        cols = [index[f"{joint}.{c}"] for c in parts]
        contiguous = cols == list(range(cols[0], cols[0] + len(cols)))
        out[key] = slice(cols[0], cols[-1] + 1) if contiguous else np.array(cols)     # a slice is a view
    return out


def _weight(value, what: str) -> float:
    v = float(value)
    if not (np.isfinite(v) and v >= 0):
        raise SpecError(f"reward: {what} must be a finite number >= 0, got {value!r}")
    return v


@dataclass(frozen=True)
class HoverReward:
    """Hold a point: the hover reward of the module docstring. Weights in SI: w_p [1/m²], w_q
    [1/rad²], w_v [s²/m²], w_ω [s²/rad²], w_a [1]; ``target`` (x, y, z) [m] (default: the start
    position), ``attitude`` (w, x, y, z) (default: the start attitude)."""

    alive: float = 1.0
    position: float = 1.0
    attitude_weight: float = 1.0
    velocity: float = 0.1
    rate: float = 0.1
    action: float = 0.01
    target: tuple[float, float, float] | None = None
    attitude: tuple[float, float, float, float] | None = None
    max_distance: float | None = None
    joint: str = "base"

    def bind(self, model, x_start: np.ndarray, a_trim: np.ndarray) -> _BoundHover:
        idx = _joint_indices(model, self.joint)
        for name in ("position", "attitude_weight", "velocity", "rate", "action"):
            _weight(getattr(self, name), name)
        p_star = np.asarray(x_start[idx["p"]] if self.target is None else self.target, dtype=float).reshape(3)
        q_star = np.asarray(x_start[idx["q"]] if self.attitude is None else self.attitude, dtype=float).reshape(4)
        if not np.linalg.norm(q_star) > 0:
            raise SpecError("reward: the target attitude must be a non-zero quaternion (w, x, y, z)")
        return _BoundHover(self, idx, p_star, q_star / np.linalg.norm(q_star), np.asarray(a_trim, dtype=float))


class _BoundHover:
    extra_names: list[str] = []
    extra_units: list[str] = []

    def __init__(self, cfg: HoverReward, idx, p_star, q_star, a_star):
        self.cfg, self.idx, self.p_star, self.q_star, self.a_star = cfg, idx, p_star, q_star, a_star

    def distance(self, t, X):
        return np.linalg.norm(X[:, self.idx["p"]] - self.p_star, axis=1)

    def __call__(self, t, X, A, U=None) -> np.ndarray:
        c = self.cfg
        ep = X[:, self.idx["p"]] - self.p_star
        dot = np.abs(X[:, self.idx["q"]] @ self.q_star)
        phi = 2.0 * np.arccos(np.minimum(1.0, dot))
        v, w = X[:, self.idx["v"]], X[:, self.idx["w"]]
        da = A - self.a_star
        return (c.alive - c.position * np.sum(ep**2, axis=1) - c.attitude_weight * phi**2
                - c.velocity * np.sum(v**2, axis=1) - c.rate * np.sum(w**2, axis=1) - c.action * np.sum(da**2, axis=1))

    def failed(self, t, X) -> np.ndarray:
        if self.cfg.max_distance is None:
            return np.zeros(X.shape[0], dtype=bool)
        return self.distance(t, X) > self.cfg.max_distance

    def extra(self, t, X) -> np.ndarray:
        return np.zeros((X.shape[0], 0))


@dataclass(frozen=True)
class TrackingReward:
    """Follow ``reference``: a function of the episode time t [s] returning the position (x, y, z)
    [m, world NED], or position and velocity (6 values); ``velocity`` optionally a separate function
    t -> (vx, vy, vz) [m/s, world]. Weights as :class:`HoverReward` (w_v on the world velocity error)."""

    reference: Callable[[float], object]
    velocity_reference: Callable[[float], object] | None = None
    alive: float = 1.0
    position: float = 1.0
    velocity: float = 0.1
    rate: float = 0.1
    action: float = 0.01
    max_distance: float | None = None
    joint: str = "base"

    def bind(self, model, x_start: np.ndarray, a_trim: np.ndarray) -> _BoundTracking:
        if not callable(self.reference):
            raise SpecError(f"TrackingReward: reference must be a function t -> (x, y, z), got "
                            f"{type(self.reference).__name__}")
        for name in ("position", "velocity", "rate", "action"):
            _weight(getattr(self, name), name)
        bound = _BoundTracking(self, _joint_indices(model, self.joint), np.asarray(a_trim, dtype=float))
        bound.references(np.zeros(1))                        # a wrong reference fails here, not mid-episode
        return bound


class _BoundTracking:
    extra_names = ["ref_error.x", "ref_error.y", "ref_error.z", "ref_error.vx", "ref_error.vy", "ref_error.vz"]
    extra_units = ["m", "m", "m", "m/s", "m/s", "m/s"]
    _DELTA = 1e-3

    def __init__(self, cfg: TrackingReward, idx, a_star):
        self.cfg, self.idx, self.a_star = cfg, idx, a_star

    def _ref(self, t: float) -> np.ndarray:
        r = np.asarray(self.cfg.reference(float(t)), dtype=float).reshape(-1)
        if r.size not in (3, 6) or not np.all(np.isfinite(r)):
            raise SpecError(f"TrackingReward: reference({float(t):g}) must give 3 finite values (position) or 6 "
                            f"(position, velocity), got {r.size}: {r[:6]}")
        return r

    def references(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(p_r, v_r), each (N, 3), at the times t (N,)."""
        P, V = np.empty((t.size, 3)), np.empty((t.size, 3))
        for k, tk in enumerate(t):
            r = self._ref(tk)
            P[k] = r[:3]
            if self.cfg.velocity_reference is not None:
                V[k] = np.asarray(self.cfg.velocity_reference(float(tk)), dtype=float).reshape(3)
            elif r.size == 6:
                V[k] = r[3:]
            else:
                d = self._DELTA
                V[k] = (self._ref(tk + d)[:3] - self._ref(tk - d)[:3]) / (2 * d)
        return P, V

    def _errors(self, t, X):
        P, V = self.references(np.broadcast_to(np.asarray(t, dtype=float), (X.shape[0],)))
        R = rotation_matrices(X[:, self.idx["q"]])
        v_world = np.einsum("nij,nj->ni", R, X[:, self.idx["v"]])
        return P - X[:, self.idx["p"]], V - v_world

    def __call__(self, t, X, A, U=None) -> np.ndarray:
        c = self.cfg
        ep, ev = self._errors(t, X)
        w = X[:, self.idx["w"]]
        da = A - self.a_star
        return (c.alive - c.position * np.sum(ep**2, axis=1) - c.velocity * np.sum(ev**2, axis=1)
                - c.rate * np.sum(w**2, axis=1) - c.action * np.sum(da**2, axis=1))

    def failed(self, t, X) -> np.ndarray:
        if self.cfg.max_distance is None:
            return np.zeros(X.shape[0], dtype=bool)
        ep, _ = self._errors(t, X)
        return np.linalg.norm(ep, axis=1) > self.cfg.max_distance

    def extra(self, t, X) -> np.ndarray:
        ep, ev = self._errors(t, X)
        return np.hstack([ep, ev])


class _BoundFunction:
    """A user's reward function (t, x, u) -> float of one vehicle, applied row by row."""

    extra_names: list[str] = []
    extra_units: list[str] = []

    def __init__(self, fn):
        self.fn = fn

    def __call__(self, t, X, A, U=None):
        t = np.broadcast_to(np.asarray(t, dtype=float), (X.shape[0],))
        return np.array([float(self.fn(float(t[k]), X[k], U[k])) for k in range(X.shape[0])])

    def failed(self, t, X):
        return np.zeros(X.shape[0], dtype=bool)

    def extra(self, t, X):
        return np.zeros((X.shape[0], 0))
