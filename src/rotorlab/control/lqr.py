r"""Linear-quadratic regulators on a model's linearization, and gain scheduling between them.

On the reduced coordinates δξ of :func:`rotorlab.analysis.linearize` (rotation errors δθ for the
attitude) the law is

.. math:: u = u_0 + S\,\mathrm{sat}(-K(\psi(x; x_0) - \xi_{ref})), \qquad
          J = \int (\delta\xi^T Q \delta\xi + \delta u^T R \delta u)\,dt \ \text{(continuous)}, \quad
          \sum_k (\ldots) \ \text{(discrete)}

with ψ the chart of :mod:`rotorlab.estimation.manifold`, S the selection of the controlled inputs
(others stay at u₀) and ξ_ref the reference offsets of named reduced states (positions as absolute values, e.g. ``base.z`` = −12 m; the heading
``base.dtheta_z`` as an offset from the operating point). The Riccati equations are python-control's ``lqr`` (continuous, applied with a
zero-order hold at ``period``) and ``dlqr`` (on the exact ZOH discretisation at ``period``).

References
----------
.. [1] B. D. O. Anderson, J. B. Moore, Optimal Control: Linear Quadratic Methods (1990), ch. 2-3.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import casadi as ca
import numpy as np

from ..errors import DimensionError, SpecError
from ..estimation.kalman import discretize
from ..estimation.manifold import chart_of
from .signals import signal_expression

__all__ = ["LQR", "GainScheduledController", "weight_matrix", "subsystem"]


def subsystem(lin, states: Sequence[str] | None, what: str) -> tuple[list[int], np.ndarray, np.ndarray]:
    """(indices, A_ss, B_s) of the named reduced states of ``lin`` (all when None)."""
    names = list(lin.state_names)
    if states is None:
        idx = list(range(len(names)))
    else:
        unknown = [s for s in states if s not in names]
        if unknown:
            raise SpecError(f"{what} states: {unknown[0]!r} is not a state of the linear model ({', '.join(names)})")
        idx = [names.index(s) for s in states]
    A, B = np.asarray(lin.A), np.asarray(lin.B)
    return idx, A[np.ix_(idx, idx)], B[idx, :]


def weight_matrix(value, names: Sequence[str], what: str) -> np.ndarray:
    """A diagonal weight from a scalar, a list, a mapping name -> weight (others 0) or a full matrix."""
    n = len(names)
    if isinstance(value, Mapping):
        W = np.zeros((n, n))
        for k, v in value.items():
            if k not in names:
                raise SpecError(f"{what}: unknown state or input {k!r} (known: {', '.join(names)})")
            W[names.index(k), names.index(k)] = float(v)
        return W
    arr = np.asarray(value, float)
    if arr.ndim == 0 or arr.ndim == 1:
        arr = np.diag(np.broadcast_to(arr, (n,)).astype(float)) if arr.size in (1, n) else arr
    if arr.shape != (n, n):
        raise DimensionError(f"{what} must be a scalar, {n} weights, a mapping or an {n}x{n} matrix, got {arr.shape}")
    return arr


class LQR:
    """State-feedback regulator from a :class:`~rotorlab.analysis.LinearModel` (see the module docstring).

    Parameters
    ----------
    lin : LinearModel
    Q, R : weights on δξ and on the selected δu (scalar, list, mapping by name, or matrix).
    period : float
        Sample time [s] of the discrete law (ZOH).
    discrete : bool
        False: continuous Riccati (``control.lqr``); True: discrete (``control.dlqr``) at ``period``.
    inputs : list[str], optional
        Inputs the regulator drives (default all of ``lin``).
    states : list[str], optional
        Reduced states it regulates (default all): a block of (A, B) whose coupling to the other
        states is neglected (e.g. ``[base.x, base.vx]`` with ``fx``), for designs on a subsystem.
    references : list[str], optional
        Reduced state names whose reference offsets are inputs of the law (e.g. base.x, base.z).
    limits : mapping input -> (lower, upper), optional
        Saturation of the absolute command.
    """

    kind = "lqr"

    def __init__(self, lin, Q, R, *, period: float, discrete: bool = False, inputs: Sequence[str] | None = None,
                 references: Sequence[str] = (), limits: Mapping | None = None, model=None,
                 states: Sequence[str] | None = None):
        import control
        self.lin = lin.select(inputs=inputs) if inputs is not None else lin
        self.period = float(period)
        if not self.period > 0:
            raise SpecError(f"controller period must be > 0 s, got {period!r}")
        self.state_idx, A, B = subsystem(self.lin, states, "LQR")
        self.state_names = [self.lin.state_names[i] for i in self.state_idx]
        self.input_names = list(self.lin.input_names)
        self.Q = weight_matrix(Q, self.state_names, "LQR Q")
        self.R = weight_matrix(R, self.input_names, "LQR R")
        self.discrete = bool(discrete)
        if self.discrete:
            F, G = discretize(A, B, self.period)
            K, S, E = control.dlqr(F, G, self.Q, self.R)
        else:
            K, S, E = control.lqr(A, B, self.Q, self.R)
        self.K, self.S, self.poles = np.asarray(K), np.asarray(S), np.asarray(E).reshape(-1)
        self.model = model
        self.reference_names = list(references)
        for r in self.reference_names:
            if r not in self.state_names:
                raise SpecError(f"LQR reference {r!r} is not a state of the linear model "
                                f"(states: {', '.join(self.state_names)})")
        self.limits = dict(limits or {})
        for k in self.limits:
            if k not in self.input_names:
                raise SpecError(f"LQR limits: {k!r} is not a controlled input ({', '.join(self.input_names)})")
        self.nc = 0
        self.internal_names = []
        self._fn = None

    def bind(self, model) -> None:
        """Attach the model whose state the law reads (the closed loop does this)."""
        if chart_of(model, self.lin).names != list(self.lin.state_names):
            raise SpecError(f"LQR designed on states {list(self.lin.state_names)} cannot read {model.name}'s state "
                            f"(reduced states {chart_of(model, self.lin).names})")
        self.model = model
        self._fn = None

    def initial_state(self, x0) -> np.ndarray:
        return np.zeros(0)

    def law(self, x, r):
        """u(x, r) as a CasADi expression."""
        m = self.model
        ch = chart_of(m, self.lin)
        d = ch.local(x, ca.DM(self.lin.x0))[self.state_idx]
        ref = ca.DM.zeros(len(self.state_names))
        ref = ca.SX(ref)
        for k, name in enumerate(self.reference_names):
            ref[self.state_names.index(name)] = r[k] - self._ref_origin(name)
        du = -ca.DM(self.K) @ (d - ref)
        u = [ca.SX(v) for v in self.lin.u0] if len(self.lin.u0) == m.nu else [ca.SX(v) for v in m.default_input()]
        for j, name in enumerate(self.input_names):
            i = m.input_names.index(name)
            v = self.lin.u0[i] + du[j]
            if name in self.limits:
                lo, hi = self.limits[name]
                v = ca.fmin(ca.fmax(v, lo), hi)
            u[i] = v
        return ca.vertcat(*u)

    def _ref_origin(self, name: str) -> float:
        """A reference is the absolute value of a state (e.g. base.z = -12 m); rotation errors
        (``<joint>.dtheta_*``) are offsets from the operating point."""
        names = list(self.model.state_names) if self.model is not None else []
        return float(self.lin.x0[names.index(name)]) if name in names else 0.0

    def step_function(self) -> ca.Function:
        """(c, t, x, r, p) -> (u, c⁺, internals)."""
        if self._fn is None:
            if self.model is None:
                raise SpecError("LQR: no model bound (pass model= or fly it in a closed loop)")
            m = self.model
            c, t, x = ca.SX.sym("c", 0), ca.SX.sym("t"), ca.SX.sym("x", m.nx)
            r, p = ca.SX.sym("r", len(self.reference_names)), ca.SX.sym("p", m.np)
            self._fn = ca.Function("lqr_step", [c, t, x, r, p], [self.law(x, r), ca.SX(0, 1), ca.SX(0, 1)],
                                   ["c", "t", "x", "r", "p"], ["u", "c_next", "internals"])
        return self._fn

    def closed_loop_matrix(self) -> np.ndarray:
        """A − B K of the design (continuous) or F − G K (discrete)."""
        _, A, B = subsystem(self.lin, self.state_names, "LQR")
        if self.discrete:
            F, G = discretize(A, B, self.period)
            return F - G @ self.K
        return A - B @ self.K


class GainScheduledController:
    """Blend of regulators designed at operating points, by a scheduling signal.

    u = Σ_i w_i(s) u_i(x) with piecewise-linear hat weights over the sorted ``values`` (held at the
    ends), s = ``signal`` (a state or signal name, e.g. ``base.vx`` or ``base.z``). Each u_i is an
    :class:`LQR` (or any controller with a stateless ``law``) designed at s = values[i].
    """

    kind = "gain_scheduled"

    def __init__(self, controllers: Sequence, values: Sequence[float], *, signal: str, period: float | None = None):
        if len(controllers) != len(values) or len(values) < 2:
            raise SpecError("gain schedule: give at least two controllers and one scheduling value each")
        order = np.argsort(values)
        self.values = np.asarray(values, float)[order]
        if np.any(np.diff(self.values) <= 0):
            raise SpecError(f"gain schedule: scheduling values must be distinct, got {list(values)}")
        self.controllers = [controllers[i] for i in order]
        self.signal = signal
        self.period = float(period or self.controllers[0].period)
        refs = self.controllers[0].reference_names
        if any(c.reference_names != refs for c in self.controllers):
            raise SpecError("gain schedule: every controller needs the same references")
        self.reference_names = list(refs)
        self.nc = 0
        self.internal_names = ["schedule"]
        self.model = None
        self._fn = None

    def bind(self, model) -> None:
        for c in self.controllers:
            c.bind(model)
        self.model = model
        self._fn = None

    def initial_state(self, x0) -> np.ndarray:
        return np.zeros(0)

    def weights(self, s):
        v = self.values
        w = []
        for i in range(len(v)):
            left = 1.0 if i == 0 else ca.fmin(1, ca.fmax(0, (s - v[i - 1]) / (v[i] - v[i - 1])))
            right = 1.0 if i == len(v) - 1 else ca.fmin(1, ca.fmax(0, (v[i + 1] - s) / (v[i + 1] - v[i])))
            w.append(ca.fmin(left, right))
        return w

    def step_function(self) -> ca.Function:
        if self._fn is None:
            m = self.model
            c, t, x = ca.SX.sym("c", 0), ca.SX.sym("t"), ca.SX.sym("x", m.nx)
            r, p = ca.SX.sym("r", len(self.reference_names)), ca.SX.sym("p", m.np)
            s = signal_expression(m, self.signal, x, what="gain schedule signal")
            u = sum((wi * ci.law(x, r) for wi, ci in zip(self.weights(s), self.controllers)), ca.SX.zeros(m.nu))
            self._fn = ca.Function("scheduled_step", [c, t, x, r, p], [u, ca.SX(0, 1), s],
                                   ["c", "t", "x", "r", "p"], ["u", "c_next", "internals"])
        return self._fn
