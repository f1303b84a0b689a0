"""Adaptive integration on compiled code: ``method="dop853"`` (explicit, step-size controlled, in a
native loop) and ``method="cvodes"`` (SUNDIALS CVODES through CasADi: BDF with the graph's exact
Jacobian for stiff problems, or Adams).

``dop853`` runs chunks of attempted steps of :mod:`rotorlab.sim.embedded_rk` in native code,
samples the requested times from each step's 7th-order continuous extension and locates events
(:mod:`rotorlab.sim.events`) on it. Inputs must be constant over the run (the loop never returns
to Python between steps); time-varying schedules stay with ``rk4``/``rk8``/``adaptive``.
"""

from __future__ import annotations

import math

import casadi as ca
import numpy as np

from ..errors import SpecError
from .embedded_rk import carry_size, dense_evaluate, dop853_chunk_function, initial_step
from .events import locate_events, resolve_events

__all__ = ["run_dop853", "run_cvodes", "output_grid", "constant_input"]

ATTEMPTS_PER_CHUNK = 1024
CVODES_SCHEMES = ("BDF", "adams")


def output_grid(t0: float, duration: float, out_dt: float) -> np.ndarray:
    """t0, t0 + out_dt, ... and t0 + duration (the same grid as scipy's path)."""
    t_end = t0 + duration
    n_out = int(math.floor(duration / out_dt + 1e-9))
    grid = t0 + out_dt * np.arange(n_out + 1)
    if grid[-1] < t_end - 1e-12 * max(1.0, abs(t_end)):
        grid = np.append(grid, t_end)
    return grid


def constant_input(schedule, method: str) -> np.ndarray:
    """The input vector of a schedule that holds constant values, else a SpecError."""
    if schedule.channels or schedule.whole:
        names = ", ".join(schedule.channels) or "a function of t"
        raise SpecError(f"method={method!r} integrates with constant inputs only; inputs vary in time ({names}): "
                        f"use method='rk4', 'rk8' or 'adaptive' for time-varying inputs")
    return np.asarray(schedule.defaults, dtype=float)


def _describe(model, x, t, max_state):
    from .evaluation import _describe_blowup
    return _describe_blowup(model, x, t, max_state)


def run_dop853(model, duration, out_dt, x0, schedule, pvec, t0, rtol, atol, compiled, progress, max_state,
               events=None, attempts: int = ATTEMPTS_PER_CHUNK):
    """(times, X, native, message, stats, event records) of a compiled DOP853 run."""
    from .evaluation import Evaluator, _progress
    if not (rtol > 0 and atol > 0):
        raise SpecError(f"rtol and atol must be positive, got rtol={rtol!r}, atol={atol!r}")
    u = constant_input(schedule, "dop853")
    resolved = resolve_events(model, events)
    nx = model.nx
    cs = carry_size(nx)
    t_end = t0 + duration
    fn, native = model.compiled_function(("dop853", attempts), lambda: dop853_chunk_function(model, attempts),
                                         compiled)
    chunk = Evaluator(fn, {1: t_end, 2: u, 3: pvec, 4: np.array([rtol, atol])})
    xdot = model.functions["xdot"]

    def f(t, x):
        return np.asarray(xdot(t, x, u, pvec)).reshape(-1)

    f0 = f(t0, x0)
    h0 = initial_step(f, t0, x0, f0, t_end, rtol, atol)
    s = np.concatenate([[t0, h0, 0.0, 0.0], x0, f0])
    grid = output_grid(t0, duration, out_dt)
    out_t, out_x = [grid[:1]], [x0[None, :]]
    k_grid = 1
    message = ""
    fired: list[dict] = []
    n_acc = n_rej = 0
    buf = np.empty((attempts, cs + 3 + 8 * nx))
    bar = _progress(progress, duration)
    while True:
        chunk([s], buf)
        S, R = buf[:, :cs], buf[:, cs:]
        acc = R[:, 0] > 0.5
        n_acc += int(acc.sum())
        n_rej += int(np.count_nonzero((S[:, 2] > 0.5) & (S[:, 3] < 0.5)))   # rejected (carried flag set)
        t_old, h, y_old = R[acc, 1], R[acc, 2], R[acc, 3:3 + nx]
        F = R[acc, 3 + nx:].reshape(-1, 7, nx)
        t_new, y_new = S[acc, 0], S[acc, 4:4 + nx]
        stop_t = None
        bad = ~np.all(np.isfinite(y_new), axis=1) | np.any(np.abs(y_new) > max_state, axis=1)
        if bad.any():
            b = int(np.flatnonzero(bad)[0])
            message = _describe(model, y_new[b], t_new[b], max_state)
            t_old, h, y_old, F, t_new, y_new = t_old[:b], h[:b], y_old[:b], F[:b], t_new[:b], y_new[:b]
            stop_t = t_new[-1] if b else s[0]
        event_state = None
        if resolved and t_new.size:
            def interp(k, t, t_old=t_old, h=h, y_old=y_old, F=F):
                return dense_evaluate(np.atleast_1d(t), t_old[k:k + 1], h[k:k + 1], y_old[k:k + 1], F[k:k + 1])[0]
            for te, k, name, terminal in locate_events(resolved, t_old, t_new, y_old, y_new, interp):
                if stop_t is not None and te > stop_t:
                    break
                fired.append({"name": name, "time": float(te), "terminal": terminal})
                if terminal:
                    message = ""                   # the run ended at its event, before any blow-up
                    stop_t = te
                    event_state = interp(k, te)
                    break
        # samples on the output grid covered by these steps (up to a stop)
        last = t_new[-1] if t_new.size else s[0]
        hi = last if stop_t is None else stop_t
        j = max(k_grid, int(np.searchsorted(grid, hi, side="right")))
        if j > k_grid and t_new.size:
            tg = grid[k_grid:j]
            k = np.minimum(np.searchsorted(t_new, tg, side="left"), t_new.size - 1)
            out_t.append(tg)
            out_x.append(dense_evaluate(tg, t_old[k], h[k], y_old[k], F[k]))
            k_grid = j
        if event_state is not None:
            if out_t[-1][-1] < stop_t:
                out_t.append(np.array([stop_t]))
                out_x.append(event_state[None, :])
            break
        if message:
            break
        s = buf[-1, :cs].copy()
        if bar is not None:
            bar.update(bar.task_ids[0], completed=s[0] - t0)
        if s[3] > 0.5:
            message = (f"dop853: the step size fell below the resolution of t at t = {s[0]:.6g} s "
                       f"(rtol={rtol:g}, atol={atol:g}); the run stopped there")
            break
        if s[0] >= t_end:
            break
    if bar is not None:
        bar.stop()
    times = np.concatenate(out_t)
    X = model.normalize_state(np.concatenate(out_x))
    stats = {"nfev": 15 * (n_acc + n_rej) + 2, "n_steps": n_acc, "n_rejected": n_rej,
             "attempts_per_chunk": attempts}
    return times, X, native, message, stats, fired


def cvodes_function(model, grid_rel: np.ndarray, scheme: str, rtol: float, atol: float, max_steps: int):
    """CasADi CVODES integrator from t = 0 over ``grid_rel`` (times relative to t0), x0 and [u; p; t0]."""
    x = ca.SX.sym("x", model.nx)
    up = ca.SX.sym("up", model.nu + model.np + 1)
    tau = ca.SX.sym("t")
    u, p, t0 = up[:model.nu], up[model.nu:model.nu + model.np], up[-1]
    ode = model.functions["xdot"](t0 + tau, x, u, p)
    opts = {"abstol": atol, "reltol": rtol, "max_num_steps": max_steps,
            "linear_multistep_method": "bdf" if scheme == "BDF" else "adams",
            "nonlinear_solver_iteration": "newton" if scheme == "BDF" else "functional",
            "newton_scheme": "direct", "print_stats": False, "show_eval_warnings": False}
    return ca.integrator("cvodes_run", "cvodes", {"x": x, "p": up, "t": tau, "ode": ode}, 0.0,
                         list(grid_rel[1:]), opts)


def run_cvodes(model, duration, out_dt, x0, schedule, pvec, t0, rtol, atol, scheme, max_state,
               max_steps: int = 100_000):
    """(times, X, native, message, stats) of a CVODES run (the CasADi VM evaluates ẋ and its exact
    Jacobian, which CVODES factorises for its BDF Newton iterations)."""
    scheme = scheme or "BDF"
    if scheme not in CVODES_SCHEMES:
        raise SpecError(f"scheme for method='cvodes' must be one of {', '.join(CVODES_SCHEMES)}, got {scheme!r}")
    u = constant_input(schedule, "cvodes")
    grid = output_grid(t0, duration, out_dt)
    key = ("cvodes", scheme, float(rtol), float(atol), int(max_steps), grid.size, float(out_dt), float(duration))
    integ = model.derived(key, lambda m: cvodes_function(m, grid - t0, scheme, rtol, atol, max_steps))
    message = ""
    try:
        sol = integ(x0=x0, p=np.concatenate([u, pvec, [t0]]))
        X = np.vstack([x0, np.asarray(sol["xf"]).T])
    except RuntimeError as err:
        X = x0[None, :]
        message = f"cvodes failed: {str(err).splitlines()[-1][:200]}"
    stats = integ.stats()
    bad = ~np.all(np.isfinite(X), axis=1) | np.any(np.abs(X) > max_state, axis=1)
    if bad.any():
        b = int(np.flatnonzero(bad)[0])
        message = _describe(model, X[b], grid[b], max_state)
        X = X[:b]
    X = model.normalize_state(X)
    info = {"n_steps": int(stats.get("nsteps", 0)), "nfev": int(stats.get("nfevals", 0)),
            "njev": int(stats.get("njevals", 0) or stats.get("nlinsetups", 0))}
    return grid[:X.shape[0]], X, False, message, info
