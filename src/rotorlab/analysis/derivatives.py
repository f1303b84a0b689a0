r"""Stability and control derivatives (X_u, M_q, ...) of a linear model, in Euler-angle body states.

The linear model's free-joint states are the body-axis velocities (u, v, w) = ``<joint>.vx/vy/vz``,
rates (p, q, r) = ``<joint>.wx/wy/wz`` and the body-axis rotation error δθ of
:math:`q = q_0 \otimes \exp(\delta\theta)`. With the 3-2-1 Euler angles Φ = (φ, θ, ψ) and
:math:`\omega = L(\varphi, \theta)\,\dot\Phi`,

.. math::
    L = \begin{bmatrix} 1 & 0 & -\sin\theta \\ 0 & \cos\varphi & \sin\varphi\cos\theta \\
        0 & -\sin\varphi & \cos\varphi\cos\theta \end{bmatrix}, \qquad
    \delta\theta = L(\varphi_0, \theta_0)\,\delta\Phi

to first order (R = R_0 exp([δθ]×) and R_0ᵀ Ṙ = [ω]×), so the force and moment rows against the
Euler angles are :math:`\partial\dot u/\partial\Phi = (\partial\dot u/\partial\delta\theta)\,L`, and the
kinematic rows are the closed-form Jacobian of :math:`\dot\Phi = L^{-1}\omega` (exact also where
Φ̇ ≠ 0, e.g. in a steady turn, where a plain change of states P A P⁻¹ would miss the curvature of
the map δθ -> Φ). The derivatives are entries of A_E and B_E in the convention of Padfield (Helicopter
Flight Dynamics, 2nd ed., 2007, sec. 4.2): force rows are divided by the mass
(X_u = ∂u̇/∂u [1/s]), moment rows are the rate equations ṗ, q̇, ṙ, i.e. already multiplied by the
inverse inertia including the products of inertia (Padfield's primed derivatives L'_p ...).

States of other degrees of freedom (rotor flapping, inflow, joints) are by default residualized
(quasi-static: their rate equations set to zero, :math:`A_{SS} - A_{SR} A_{RR}^{-1} A_{RS}`), which
gives the 6-DOF derivatives of flight-dynamics practice; ``residualize=False`` keeps the entries of
the full model. Positions do not enter (no derivative with respect to x, y, z).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from ..tables import TableResult

__all__ = ["StabilityDerivatives", "stability_derivatives", "euler_rate_matrix"]

_ROWS = (("X", "vx"), ("Y", "vy"), ("Z", "vz"), ("L", "wx"), ("M", "wy"), ("N", "wz"))
_COLS = (("u", "vx"), ("v", "vy"), ("w", "vz"), ("p", "wx"), ("q", "wy"), ("r", "wz"))
_ANGLES = ("phi", "theta", "psi")


def euler_rate_matrix(phi: float, theta: float) -> np.ndarray:
    """L of ω = L Φ̇ (body rates from 3-2-1 Euler-angle rates) [-]."""
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    return np.array([[1.0, 0.0, -st], [0.0, cf, sf * ct], [0.0, -sf, cf * ct]])


@dataclass(frozen=True)
class StabilityDerivatives(TableResult):
    """The derivative matrices of one free joint, Euler-angle states.

    Attributes
    ----------
    A : ndarray (9, 9)
        Rates of (u, v, w, p, q, r, φ, θ, ψ) against the same states.
    B : ndarray (9, m)
        Against the inputs.
    states, inputs : tuple of str
        ``u v w p q r phi theta psi`` and the input names.
    joint : str
    euler : tuple (φ0, θ0, ψ0) [rad]
    residualized : tuple of str
        The other states made quasi-static.
    """

    A: np.ndarray
    B: np.ndarray
    states: tuple
    inputs: tuple
    joint: str
    euler: tuple
    residualized: tuple

    def __getitem__(self, name: str) -> float:
        """``table["X_u"]``, ``table["M_q"]``, ``table["Z_theta"]``, ``table["M_theta_1c"]`` (an input)."""
        force, sep, wrt = name.partition("_")
        rows = {r: k for k, (r, _s) in enumerate(_ROWS)}
        if not sep or force not in rows:
            raise SpecError(f"unknown derivative {name!r}; e.g. X_u, M_q, Z_theta or X_<input>")
        if wrt in self.states:
            return float(self.A[rows[force], self.states.index(wrt)])
        if wrt in self.inputs:
            return float(self.B[rows[force], self.inputs.index(wrt)])
        raise SpecError(f"unknown derivative {name!r}: {wrt!r} is neither a state ({', '.join(self.states)}) "
                        f"nor an input ({', '.join(self.inputs) or 'none'})")

    def to_dataframe(self):
        """Rows X, Y, Z, L, M, N (and the kinematic rows φ, θ, ψ); columns states then inputs.
        Units: force rows [1/s] (velocity), [m/s/rad] (rate, angle); moment rows [1/(m s)],
        [1/s], [1/s²] (SI per unit of the column)."""
        import pandas as pd
        data = np.hstack([self.A, self.B])
        index = [r for r, _ in _ROWS] + [f"d{a}/dt" for a in _ANGLES]
        return pd.DataFrame(data, index=index, columns=list(self.states) + list(self.inputs))

    def __str__(self) -> str:
        df = self.to_dataframe().iloc[:6]
        return df.to_string(float_format=lambda v: f"{v:.4g}")

    def _repr_html_(self) -> str:
        return self.to_dataframe().iloc[:6].to_html(float_format=lambda v: f"{v:.4g}")


def stability_derivatives(lin, joint: str | None = None, *, residualize: bool = True) -> StabilityDerivatives:
    """Stability and control derivatives of ``lin`` (a :class:`~rotorlab.analysis.LinearModel`
    with reduced attitude) for the free joint ``joint`` (default: the first one)."""
    names = list(lin.state_names)
    joints = [n[: -len(".dtheta_x")] for n in names if n.endswith(".dtheta_x")]
    if not joints:
        raise SpecError("stability derivatives need a free joint with a reduced attitude (linearize with "
                        "reduce_attitude=True)")
    joint = joints[0] if joint is None else joint
    if joint not in joints:
        raise SpecError(f"unknown free joint {joint!r}; free joints: {', '.join(joints)}")
    body = [f"{joint}.{s}" for _c, s in _COLS] + [f"{joint}.dtheta_{a}" for a in "xyz"]
    idx = [names.index(n) for n in body]
    positions = {f"{joint}.{a}" for a in "xyz"}
    rest = [k for k, n in enumerate(names) if k not in idx and n not in positions]
    A, B = np.asarray(lin.A), np.asarray(lin.B)
    A_ss, B_s = A[np.ix_(idx, idx)], B[idx, :]
    used: list[int] = []
    if residualize and rest:
        A_rr = A[np.ix_(rest, rest)]
        if np.linalg.matrix_rank(A_rr) < len(rest):
            raise SpecError(f"cannot residualize {', '.join(names[k] for k in rest[:5])}: their block of A is "
                            f"singular; use residualize=False")
        A_sr, A_rs, B_r = A[np.ix_(idx, rest)], A[np.ix_(rest, idx)], B[rest, :]
        A_ss = A_ss - A_sr @ np.linalg.solve(A_rr, A_rs)
        B_s = B_s - A_sr @ np.linalg.solve(A_rr, B_r)
        used = rest
    roll, pitch, yaw = _euler_of_point(lin, joint)
    rates = _point_value(lin, [f"{joint}.w{a}" for a in "xyz"])
    L = euler_rate_matrix(roll, pitch)
    A_e, B_e = A_ss.copy(), B_s.copy()
    A_e[:6, 6:] = A_ss[:6, 6:] @ L                  # ∂(u̇..ṙ)/∂Φ = ∂(u̇..ṙ)/∂δθ · ∂δθ/∂Φ
    # kinematic rows: Φ̇ = L(Φ)⁻¹ ω differentiated in closed form (exact also where Φ̇ ≠ 0, e.g. a turn)
    A_e[6:, :] = 0.0
    A_e[6:, 3:6] = np.linalg.inv(L)
    A_e[6:, 6:] = _euler_kinematics_jacobian(roll, pitch, *rates)
    B_e[6:, :] = 0.0
    return StabilityDerivatives(A_e, B_e, tuple(c for c, _ in _COLS) + _ANGLES, tuple(lin.input_names), joint,
                                (roll, pitch, yaw), tuple(names[k] for k in used))


def _euler_kinematics_jacobian(phi: float, theta: float, p: float, q: float, r: float) -> np.ndarray:
    """∂Φ̇/∂Φ of φ̇ = p + (q sinφ + r cosφ) tanθ, θ̇ = q cosφ − r sinφ, ψ̇ = (q sinφ + r cosφ)/cosθ."""
    sf, cf, st, ct = math.sin(phi), math.cos(phi), math.sin(theta), math.cos(theta)
    a, b = q * sf + r * cf, q * cf - r * sf
    return np.array([[b * st / ct, a / ct**2, 0.0], [-a, 0.0, 0.0], [b / ct, a * st / ct**2, 0.0]])


def _point_value(lin, names: list[str]) -> list[float]:
    catalog = getattr(lin, "_catalog", {})
    try:
        return [float(catalog[n][2]) for n in names]
    except KeyError as err:
        raise SpecError(f"the linear model does not record {err.args[0]!r}") from None


def _euler_of_point(lin, joint: str) -> tuple[float, float, float]:
    """(φ0, θ0, ψ0) of the point: the model's own ``<joint>.roll/pitch/yaw`` outputs at y0."""
    catalog = getattr(lin, "_catalog", {})
    try:
        return tuple(float(catalog[f"{joint}.{a}"][2]) for a in ("roll", "pitch", "yaw"))
    except KeyError:
        raise SpecError(f"the linear model does not record the Euler angles of {joint!r}") from None
