r"""Nonlinear model-predictive control: multiple shooting on the model's own graph, solved by IPOPT.

With the model's RK4 step Φ_T (:func:`rotorlab.sim.runge_kutta.rk_step_function`, the plant's own
integrator, ``substeps`` steps per controller period T) and the reduced chart ψ of
:mod:`rotorlab.estimation.manifold` at the operating point x₀ (e = ψ(x; x₀) − ξ_ref):

.. math::
    \min_{X_0..X_N,\ U_0..U_{N-1}}\ \sum_{k=0}^{N-1} (e_k^T Q e_k + \delta u_k^T R\, \delta u_k) + e_N^T P e_N
    \quad \text{s.t.}\ X_0 = x,\ X_{k+1} = \Phi_T(X_k, u_0 + S\,\delta u_k),\
        u_{min} \le u_0 + \delta u_k \le u_{max},\ \xi_{min} \le \xi_{ref} + e_k \le \xi_{max}\ (k = 1..N)

with P the discrete Riccati solution at x₀ (as :class:`~rotorlab.control.LinearMPC`), so that on a
linear plant with no bound active the first move equals the discrete LQR's. Input and state bounds
are hard (IPOPT with ``bound_relax_factor`` 0: a returned move is inside its bounds). Each period the
previous solution shifted by one step (states, inputs and multipliers) is IPOPT's initial guess. A
solve that fails raises :class:`~rotorlab.errors.ControlError` with the time.

References
----------
.. [1] M. Diehl, H. G. Bock, J. P. Schlöder, R. Findeisen, Z. Nagy, F. Allgöwer, "Real-time
   optimization and nonlinear model predictive control of processes governed by differential-algebraic
   equations", J. Process Control 12 (2002) (multiple shooting, shifted initialisation).
.. [2] A. Wächter, L. T. Biegler, "On the implementation of an interior-point filter line-search
   algorithm for large-scale nonlinear programming", Math. Programming 106 (2006) (IPOPT).
"""

from __future__ import annotations

import time as _time
from collections.abc import Mapping, Sequence

import casadi as ca
import numpy as np

from ..errors import ControlError, SpecError
from ..estimation.kalman import discretize
from ..estimation.manifold import chart_of
from .lqr import weight_matrix

__all__ = ["NonlinearMPC"]


class NonlinearMPC:
    """See the module docstring. A Python controller: ``step(t, x, r) -> u`` (absolute inputs).

    Parameters
    ----------
    model : rotorlab.Model
        Prediction model (the vehicle without the plant's wind).
    lin : LinearModel
        Linearization at the operating point (x₀, u₀): the chart's origin, the trim inputs and the
        terminal cost.
    Q, R : weights on the reduced states and the driven inputs (as :class:`~rotorlab.control.LQR`).
    period : float
        T [s]; horizon : int N; substeps : RK4 steps per period.
    inputs : driven inputs (default all); input_bounds, state_bounds, references : as LinearMPC
        (state bounds hard).
    solver_options : passed to ``nlpsol('ipopt')`` (e.g. ``{"ipopt.tol": 1e-10}``).
    """

    kind = "nmpc"

    def __init__(self, model, lin, Q, R, *, period: float, horizon: int, inputs: Sequence[str] | None = None,
                 input_bounds: Mapping | None = None, state_bounds: Mapping | None = None,
                 references: Sequence[str] = (), substeps: int = 1, solver_options: Mapping | None = None):
        import control
        self.period = float(period)
        if not self.period > 0:
            raise SpecError(f"controller period must be > 0 s, got {period!r}")
        self.N = int(horizon)
        if self.N < 1:
            raise SpecError(f"NMPC horizon must be >= 1 step, got {horizon!r}")
        if int(substeps) < 1:
            raise SpecError(f"NMPC substeps must be >= 1, got {substeps!r}")
        self.substeps = int(substeps)
        self.model = model
        self.chart = chart_of(model, lin)
        if list(lin.state_names) != self.chart.names:
            raise SpecError("NonlinearMPC needs the full reduced linearization of its model "
                            f"(states {self.chart.names}), got {list(lin.state_names)}")
        self.lin = lin.select(inputs=inputs) if inputs is not None else lin
        self.state_names = list(self.chart.names)
        self.input_names = list(self.lin.input_names)
        for name in self.input_names:
            if name not in model.input_names:
                raise SpecError(f"NMPC input {name!r} is not an input of {model.name}")
        self.n, self.m = len(self.state_names), len(self.input_names)
        self.Q = weight_matrix(Q, self.state_names, "NMPC Q")
        self.R = weight_matrix(R, self.input_names, "NMPC R")
        F, G = discretize(np.asarray(self.lin.A), np.asarray(self.lin.B), self.period)
        self.P = np.asarray(control.dare(F, G, self.Q, self.R)[0])
        self.reference_names = list(references)
        for r in self.reference_names:
            if r not in self.state_names:
                raise SpecError(f"NMPC reference {r!r} is not a reduced state ({', '.join(self.state_names)})")
        self.input_bounds = {k: (float(lo), float(hi)) for k, (lo, hi) in dict(input_bounds or {}).items()}
        self.state_bounds = {k: (float(lo), float(hi)) for k, (lo, hi) in dict(state_bounds or {}).items()}
        for k in self.input_bounds:
            if k not in self.input_names:
                raise SpecError(f"NMPC input_bounds: {k!r} is not a driven input ({', '.join(self.input_names)})")
        for k in self.state_bounds:
            if k not in self.state_names:
                raise SpecError(f"NMPC state_bounds: {k!r} is not a reduced state ({', '.join(self.state_names)})")
        for k, (lo, hi) in {**self.input_bounds, **self.state_bounds}.items():
            if not lo <= hi:
                raise SpecError(f"NMPC bounds of {k!r}: lower {lo!r} > upper {hi!r}")
        self.solver_options = dict(solver_options or {})
        self.x0 = np.asarray(lin.x0, float)
        self.u_full0 = np.asarray(lin.u0, float)
        self._u_index = [model.input_names.index(n) for n in self.input_names]
        self.u0_sel = self.u_full0[self._u_index]
        self._solver = None
        self._warm = None
        self.solve_times: list[float] = []
        self.internal_names = ["nmpc.cost", "nmpc.solve_time", "nmpc.iterations"]
        self.last_internals = np.full(3, np.nan)

    def bind(self, model) -> None:
        if chart_of(model, self.lin).names != self.state_names:
            raise SpecError(f"NMPC designed on states {self.state_names} cannot read {model.name}'s state")

    def _origin(self, name: str) -> float:
        names = list(self.model.state_names)
        return float(self.x0[names.index(name)]) if name in names else 0.0

    def _build(self) -> None:
        """The multiple-shooting NLP in w = (X_0..X_N, δU_0..δU_{N-1}) with parameters (x, ξ_ref)."""
        from ..sim.runge_kutta import rk_step_function
        m, N, n, nu = self.model, self.N, self.n, self.m
        nx = m.nx
        rk = rk_step_function(m, "rk4")
        X = ca.MX.sym("X", nx, N + 1)
        dU = ca.MX.sym("dU", nu, N)
        x_init = ca.MX.sym("x_init", nx)
        xi_ref = ca.MX.sym("xi_ref", n)
        pvec = ca.DM(m.default_parameters())
        h = self.period / self.substeps
        Q, R, P = ca.DM(self.Q), ca.DM(self.R), ca.DM(self.P)
        x0 = ca.DM(self.x0)
        cost = 0
        g = [X[:, 0] - x_init]
        bounded = [self.state_names.index(k) for k in self.state_bounds]
        sg = []
        for k in range(N):
            e = self.chart.local(X[:, k], x0) - xi_ref
            if k:
                cost += ca.bilin(Q, e, e)
            cost += ca.bilin(R, dU[:, k], dU[:, k])
            u = ca.MX(ca.DM(self.u_full0))
            for j, i in enumerate(self._u_index):
                u[i] = self.u0_sel[j] + dU[j, k]
            xn = X[:, k]
            Uh = ca.vec(ca.repmat(u, 1, 3))         # held over the three RK4 stage times (ZOH)
            for s in range(self.substeps):
                xn = rk(xn, k * self.period + s * h, Uh, pvec, h)
            g.append(X[:, k + 1] - xn)
            if bounded:
                sg.append(self.chart.local(X[:, k + 1], x0)[bounded] + xi_ref[bounded])
        eN = self.chart.local(X[:, N], x0) - xi_ref
        cost += ca.bilin(P, eN, eN)
        n_eq = nx * (N + 1)
        g_all = ca.vertcat(*g, *sg)
        w = ca.vertcat(ca.vec(X), ca.vec(dU))
        # expand: the NLP's functions as SX (the RK4 steps inlined), whose derivatives IPOPT evaluates
        # faster than the MX graph's (median solve of im-nmpc 1.09 s against 1.52 s, same iterates)
        opts = {"expand": True, "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes", "ipopt.tol": 1e-8,
                "ipopt.bound_relax_factor": 0.0, "ipopt.warm_start_init_point": "yes", "error_on_fail": False}
        opts.update(self.solver_options)
        self._solver = ca.nlpsol("nmpc", "ipopt", {"x": w, "p": ca.vertcat(x_init, xi_ref), "f": cost, "g": g_all},
                                 opts)
        lo_u = np.full(nu, -np.inf)
        hi_u = np.full(nu, np.inf)
        for name, (lo, hi) in self.input_bounds.items():
            j = self.input_names.index(name)
            lo_u[j], hi_u[j] = lo - self.u0_sel[j], hi - self.u0_sel[j]
        self._lbw = np.r_[np.full(nx * (N + 1), -np.inf), np.tile(lo_u, N)]
        self._ubw = np.r_[np.full(nx * (N + 1), np.inf), np.tile(hi_u, N)]
        sb_lo = np.array([self.state_bounds[self.state_names[i]][0] - self._origin(self.state_names[i])
                          for i in bounded], float)
        sb_hi = np.array([self.state_bounds[self.state_names[i]][1] - self._origin(self.state_names[i])
                          for i in bounded], float)
        self._lbg = np.r_[np.zeros(n_eq), np.tile(sb_lo, N)]
        self._ubg = np.r_[np.zeros(n_eq), np.tile(sb_hi, N)]
        self._lo_u, self._hi_u = np.tile(lo_u, N), np.tile(hi_u, N)

    def solve(self, x: np.ndarray, xi_ref: np.ndarray, t: float = 0.0) -> np.ndarray:
        """Optimal δu sequence (N × m) from the state x; raises ControlError when IPOPT fails."""
        if self._solver is None:
            self._build()
        N, nx, nu = self.N, self.model.nx, self.m
        if self._warm is None:
            w0 = np.r_[np.tile(x, N + 1), np.zeros(nu * N)]
            lam_g = np.zeros(self._lbg.size)
        else:
            w0, lam_g = self._warm
            w0 = w0.copy()
            w0[:nx] = x
        t0 = _time.perf_counter()
        sol = self._solver(x0=w0, p=np.r_[x, xi_ref], lbx=self._lbw, ubx=self._ubw, lbg=self._lbg, ubg=self._ubg,
                           lam_g0=lam_g)
        dt = _time.perf_counter() - t0
        self.solve_times.append(dt)
        st = self._solver.stats()
        w = np.asarray(sol["x"]).reshape(-1)
        if not st.get("success", False) or not np.all(np.isfinite(w)):
            raise ControlError(f"NMPC failed at t = {t:.6g} s: ipopt returned {st.get('return_status', 'failure')!r}")
        Xs = w[:nx * (N + 1)].reshape(N + 1, nx)
        Us = w[nx * (N + 1):].reshape(N, nu)
        lg = np.asarray(sol["lam_g"]).reshape(-1)
        self._warm = (np.r_[np.vstack([Xs[1:], Xs[-1:]]).reshape(-1), np.vstack([Us[1:], Us[-1:]]).reshape(-1)], lg)
        self.last_internals = np.array([float(sol["f"]), dt, float(st.get("iter_count", np.nan))])
        return np.clip(Us, self._lo_u.reshape(N, nu), self._hi_u.reshape(N, nu))

    def step(self, t: float, x, r=None) -> np.ndarray:
        """Absolute inputs (all of the model's) at state x and references r."""
        ref = np.zeros(len(self.reference_names)) if r is None else np.asarray(r, float).reshape(-1)
        xi_ref = np.zeros(self.n)
        for k, name in enumerate(self.reference_names):
            xi_ref[self.state_names.index(name)] = ref[k] - self._origin(name)
        U = self.solve(np.asarray(x, float), xi_ref, t)
        u = self.u_full0.copy()
        u[self._u_index] = self.u0_sel + U[0]
        return u
