r"""Output-error identification in the time domain, on the model's own graph.

The model is driven by the logged inputs and its simulated channels ŷ(θ) are fitted to the measured
y by maximum likelihood under white Gaussian measurement noise with unknown covariance
R = diag(σ_j²) (Maine & Iliff, *Identification of Dynamic Systems*, NASA RP-1138, 1985;
Jategaonkar, *Flight Vehicle System Identification*, 2nd ed., AIAA 2015, ch. 4):

.. math::

    J(θ) = \tfrac12 \sum_k e_k^T R^{-1} e_k, \quad e_k = y_k - ŷ_k(θ), \qquad
    \hat R = \tfrac1N \sum_k e_k e_k^T \ \text{(diagonal)},

minimised by Levenberg-Marquardt (Gauss-Newton with Marquardt's diagonal damping) with the exact
sensitivities ∂ŷ/∂θ of the discrete RK scheme (:mod:`rotorlab.ident.sensitivity`), R re-estimated
from the residuals after each Gauss-Newton convergence until it settles (the relaxation strategy of
Jategaonkar §4.10). θ holds the chosen model parameters and, per *segment*, the initial values of the
chosen states. Multiple shooting (``segment`` = T seconds) cuts every log into segments of about T
seconds, each started from its own estimated initial state: an unstable vehicle's simulation stays
near the data, and the segments' initial states are estimated with the parameters (their
uncertainty enters the parameters' standard errors through the full Fisher matrix).

Standard errors are the Cramér-Rao bounds σ_θ = sqrt(diag(M⁻¹)), M = Σ_k S_kᵀ R⁻¹ S_k the Fisher
information at the estimate, and the correlation matrix is M⁻¹ normalised; pairs with |ρ| above
``correlation_limit`` are named in a warning (the data cannot separate them).
"""

from __future__ import annotations

import math
import time as _time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np
import pandas as pd

from ..errors import IntegrationError, SpecError
from ..sim.runge_kutta import stage_times
from .comparison import _euler_angles, _resolve_model, initial_state_from_log
from .flight_log import log_channels, model_log
from .free_parameters import free_parameters
from .sensitivity import channel_function_for, chunk_function, initial_state_map, quaternion_to_euler, z_names

__all__ = ["identify", "prepare_logs", "segment_bounds", "LogRecord"]

_CHUNK = 100          # samples per call of the compiled function (one library for every record length)


@dataclass
class LogRecord:
    """One log (or window of a log) ready for identification: a uniform time grid, the measured
    channels and the inputs."""

    source: str
    frame: pd.DataFrame          # the log (window), indexed by time
    time: np.ndarray
    measured: np.ndarray         # (N, ny) in ``channels`` order
    inputs: dict[str, np.ndarray]


def _is_uniform(t: np.ndarray) -> bool:
    d = np.diff(t)
    return bool(np.all(np.abs(d - d.mean()) <= 1e-6 * d.mean()))


def prepare_logs(model, logs, channels: Sequence[str] | None = None,
                 window: tuple[float, float] | None = None) -> tuple[list[LogRecord], list[str]]:
    """Read and check the logs, cut the window, and choose the channels (default: every logged
    state or output that all logs share). A non-uniform log is resampled linearly onto the grid of
    its median step."""
    if isinstance(logs, (str, pd.DataFrame)) or not isinstance(logs, Sequence):
        logs = [logs]
    if not logs:
        raise SpecError("identify: give at least one log")
    frames = []
    for log in logs:
        frame, source = model_log(log, model)
        bad = [c for c in frame.columns if not np.all(np.isfinite(frame[c].to_numpy(float)))]
        if bad:
            raise SpecError(f"{source}: column {bad[0]!r} has missing or non-finite values")
        if window is not None:
            start, end = float(window[0]), float(window[1])
            t = frame.index.to_numpy(float)
            if not start < end:
                raise SpecError(f"window {start:g}:{end:g} s: the start must be before the end")
            if start < t[0] - 1e-9 or end > t[-1] + 1e-9:
                raise SpecError(f"window {start:g}:{end:g} s is outside {source} ({t[0]:g}..{t[-1]:g} s)")
            frame = frame.loc[(t >= start - 1e-9) & (t <= end + 1e-9)]
            if len(frame) < 3:
                raise SpecError(f"window {start:g}:{end:g} s of {source} holds fewer than 3 samples")
        frames.append((source, frame))
    known = log_channels(model)
    if channels is None:
        sets = [[c for c in f.columns if known[c][1] in ("state", "output")] for _s, f in frames]
        channels = [c for c in sets[0] if all(c in s for s in sets[1:])]
        if not channels:
            raise SpecError(f"{frames[0][0]}: no logged state or output of {model.name} to fit")
    channels = list(channels)
    records = []
    for source, frame in frames:
        for c in channels:
            if c not in frame.columns:
                raise SpecError(f"{source}: channel {c!r} is not in the log (columns: {', '.join(frame.columns)})")
            if known[c][1] not in ("state", "output"):
                raise SpecError(f"channel {c!r} is an input of {model.name}: it drives the model and is not fitted")
        t = frame.index.to_numpy(float)
        if not _is_uniform(t):
            step = float(np.median(np.diff(t)))
            grid = t[0] + step * np.arange(int(math.floor((t[-1] - t[0]) / step + 1e-9)) + 1)
            frame = pd.DataFrame({c: np.interp(grid, t, frame[c].to_numpy(float)) for c in frame.columns},
                                 index=pd.Index(grid, name="time"))
            t = grid
        inputs = {c: frame[c].to_numpy(float) for c in frame.columns if known[c][1] == "input"}
        records.append(LogRecord(source, frame, t, frame[channels].to_numpy(float), inputs))
    return records, channels


def segment_bounds(n: int, step: float, segment: float | None) -> list[tuple[int, int]]:
    """Sample ranges [a, b) of the segments of an n-sample record (multiple shooting): as many as
    fit about ``segment`` seconds each, of equal length to one sample; None: one segment."""
    if segment is None or segment <= 0 or segment >= n * step:
        return [(0, n)]
    count = max(1, int(round(n * step / segment)))
    edges = np.linspace(0, n, count + 1).round().astype(int)
    return [(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:]) if b - a >= 2]


def _wrap_mask(model, channels) -> np.ndarray:
    angles = _euler_angles(model)
    return np.array([angles.get(c) in ("roll", "yaw") for c in channels])


def _cached_function(model, key, build, compiled):
    """A function of the model's graph built once per description (``Model.compiled_function``), native
    code when ``compiled`` is not False and a compiler works."""
    return model.compiled_function(("ident", key), build, compiled)


class _Engine:
    """Simulates segments with sensitivities: the compiled chunk function and the input tables."""

    def __init__(self, model, channels, width, records, dt, compiled, chunk, scheme="rk4"):
        self.model = model
        self.width = width
        self.scheme = scheme
        self.chunk = chunk
        self.n_sub = {}
        for r in records:
            delta = float(np.diff(r.time).mean())
            self.n_sub[id(r)] = max(1, int(round(delta / dt - 1e-9)))
        self.functions = {}
        self.native = True
        for n_sub in set(self.n_sub.values()):
            fn, native = _cached_function(
                model, ("ident_chunk", tuple(channels), width, n_sub, chunk, scheme, compiled is not False),
                lambda n_sub=n_sub: chunk_function(model, tuple(channels), width, n_sub, chunk, scheme,
                                                   expand=compiled is False), compiled)
            self.functions[n_sub] = fn
            self.native = self.native and native
        self.first, _ = _cached_function(model, ("ident_first", tuple(channels), width),
                                         lambda: channel_function_for(model, tuple(channels), width), False)
        self.tables = {}
        for r in records:
            self.tables[id(r)] = self._input_table(r)

    def _input_table(self, record: LogRecord):
        """Inputs at every stage time of every step (rows: intervals) and at every sample."""
        model = self.model
        n_sub = self.n_sub[id(record)]
        t = record.time
        delta = np.diff(t)
        cs = stage_times(self.scheme)

        def inputs_at(times):
            out = np.tile(model.default_input(), (times.size, 1))
            for k, name in enumerate(model.input_names):
                if name in record.inputs:
                    out[:, k] = np.interp(times, t, record.inputs[name])
            return out

        blocks = []
        for j in range(n_sub):
            for c in cs:
                blocks.append(inputs_at(t[:-1] + (j + c) * delta / n_sub))
        U = np.concatenate(blocks, axis=1)            # (N-1, n_sub * n_c * nu), the column-major vec order
        return U, inputs_at(t), delta / n_sub

    def run(self, record: LogRecord, a: int, b: int, x0, S0, p, P):
        """Channels (b-a, ny) and their sensitivities (b-a, ny, width) over samples [a, b)."""
        U, u_samples, h_all = self.tables[id(record)]
        t = record.time
        y0, Sy0 = self.first(x0, S0, t[a], u_samples[a], p, P)
        ny = y0.size1()
        Y = np.empty((b - a, ny))
        SY = np.empty((b - a, ny, self.width))
        Y[0] = np.asarray(y0).reshape(-1)
        SY[0] = np.asarray(Sy0).reshape(ny, self.width)
        fn = self.functions[self.n_sub[id(record)]]
        h = float(h_all[a]) if b - a > 1 else 0.0
        x, S = ca.DM(x0), ca.DM(S0)
        k = a
        while k < b - 1:
            m = min(self.chunk, b - 1 - k)
            sl = slice(k, k + m)
            cols = [t[None, sl], U[sl].T, u_samples[k + 1:k + 1 + m].T]
            if m < self.chunk:
                cols = [np.hstack([c, np.repeat(c[:, -1:], self.chunk - m, axis=1)]) for c in cols]
            X, SS, Yc, SYc = fn(x, S, cols[0], cols[1], cols[2], p, P, h)
            X, SS, Yc, SYc = (np.asarray(v) for v in (X, SS, Yc, SYc))
            Y[k + 1 - a:k + 1 - a + m] = Yc[:, :m].T
            SY[k + 1 - a:k + 1 - a + m] = SYc.reshape(ny, self.chunk, self.width)[:, :m].transpose(1, 0, 2)
            x = ca.DM(X[:, m - 1])
            S = ca.DM(SS[:, (m - 1) * self.width:m * self.width])
            if not np.all(np.isfinite(Y[k + 1 - a:k + 1 - a + m])):
                Y[k + 1 - a:] = np.nan
                break
            k += m
        return Y, SY


def identify(model, logs, parameters, *, initial_states="auto", channels: Sequence[str] | None = None,
             window: tuple[float, float] | None = None, segment: float | None = None, dt: float | None = None,
             noise: Mapping[str, float] | None = None, fixed: Mapping[str, float] | None = None,
             initial_window: float = 0.0, max_iterations: int = 50, tolerance: float = 1e-6,
             correlation_limit: float = 0.95, compiled: bool | None = None, start: str = "guess",
             progress: Callable[[dict], None] | None = None):
    """Estimate model parameters (and initial states) from flight logs by output error.

    Parameters
    ----------
    model : Model, preset name or vehicle file
    logs : log or sequence of logs
        DataFrames from :func:`~rotorlab.ident.read_flight_log` / :func:`~rotorlab.ident.read_ulog`,
        CSV paths or shipped log names; several logs (manoeuvres) are fitted together with shared
        parameters and their own initial states.
    parameters : sequence
        The parameters to estimate: names, ``"NAME=GUESS:LOW:HIGH"`` strings,
        :class:`~rotorlab.ident.FreeParameter` objects or a mapping name -> start value.
    initial_states : "auto", sequence of str or ()
        States whose initial value (per log and segment) is estimated, in the coordinates of
        :func:`~rotorlab.ident.sensitivity.z_names` (Euler angles for free joints). ``"auto"``:
        every logged one. The others start from the description's ``simulation.initial_state``.
    channels : sequence of str, optional
        Fitted channels (default: every logged state and output).
    window : (start, end), optional
        Use only this time span of every log [s].
    segment : float, optional
        Multiple shooting: segments of about this many seconds, each with its own initial state
        (recommended for vehicles whose motion is unstable). None: one segment per log.
    dt : float, optional
        RK step [s] (default the description's ``simulation.dt``; rounded so that a whole number of
        steps fills a sample interval).
    noise : mapping, optional
        Fixed measurement-noise σ per channel (then not estimated).
    fixed : mapping, optional
        Values of other parameters, held fixed.
    initial_window : float
        Start values of the initial states from a line fit over this many seconds (0: first sample).
    max_iterations, tolerance
        Iteration limit, and the relative cost change that counts as converged (so does a step below
        1 % of every standard error), once the noise estimate changes by less than 1 %.
    correlation_limit : float
        Pairs of parameters with |ρ| above this are reported as not separable.
    compiled : bool, optional
        None: native code where a C compiler exists; False: the CasADi virtual machine.
    start : {"guess", "equation-error"}
        Start the parameters from their guesses, or from the equation-error (regression) estimate
        of :mod:`rotorlab.ident.equation_error` (no simulation: robust to poor guesses; the guesses
        are its own start and are used if it fails).
    progress : callable, optional
        Called after every iteration with a dict (``iteration``, ``cost``, ``estimates``, ``lambda``).

    Returns
    -------
    IdentResult
    """
    from .result import IdentResult
    wall0 = _time.perf_counter()
    model = _resolve_model(model)
    free = free_parameters(model, parameters)
    records, channels = prepare_logs(model, logs, channels, window)
    base_p = model.parameters(dict(fixed) if fixed else None)
    index_p = {n: i for i, n in enumerate(model.parameter_names)}
    for f in free:
        base_p[index_p[f.name]] = f.guess
    zn = z_names(model)
    if initial_states == "auto":
        logged = set(channels)
        z_free = [n for n in zn if n in logged]
    else:
        z_free = list(initial_states or [])
        for n in z_free:
            if n not in zn:
                raise SpecError(f"initial state {n!r} is not a state of {model.name}; states (free joints by "
                                f"Euler angles): {', '.join(zn)}")
    n_p, n_z = len(free), len(z_free)
    width = n_p + n_z
    P = np.zeros((model.np, width))
    for i, f in enumerate(free):
        P[index_p[f.name], i] = 1.0
    dt = float(dt if dt is not None else model.spec.simulation.dt)
    if not (math.isfinite(dt) and dt > 0):
        raise SpecError(f"dt must be a positive number of seconds, got {dt!r}")
    x_of_z = initial_state_map(model)
    zi = {n: k for k, n in enumerate(zn)}
    z_cols = [zi[n] for n in z_free]

    # segments and their start values
    segments = []                     # (record, a, b, z_base)
    for r in records:
        step = float(np.diff(r.time).mean())
        for a, b in segment_bounds(r.time.size, step, segment):
            x_guess = initial_state_from_log(model, r.frame.iloc[a:], None, initial_window)
            segments.append((r, a, b, _x_to_z(model, x_guess)))
    n_seg = len(segments)
    n_theta = n_p + n_seg * n_z
    theta0 = np.concatenate([[f.guess for f in free], *[zb[z_cols] for (_r, _a, _b, zb) in segments]])
    if start not in ("guess", "equation-error"):
        raise SpecError(f"start must be 'guess' or 'equation-error', got {start!r}")
    start_used = "guess"
    if start == "equation-error":
        from .equation_error import equation_error_estimate
        firsts = {}
        for r, _a, _b, zb in segments:
            firsts.setdefault(id(r), (r, zb))
        ee = equation_error_estimate(model, [v[0] for v in firsts.values()], free, base_p,
                                     [v[1] for v in firsts.values()])
        if ee is not None:
            theta0[:n_p] = ee
            start_used = "equation-error"
    low = np.concatenate([[f.low for f in free], np.full(n_seg * n_z, -np.inf)])
    high = np.concatenate([[f.high for f in free], np.full(n_seg * n_z, np.inf)])
    engine = _Engine(model, channels, width, records, dt, compiled, _CHUNK)
    wrap = _wrap_mask(model, channels)
    fixed_sigma = None
    if noise is not None:
        fixed_sigma = np.array([float(noise[c]) if c in noise else np.nan for c in channels])
        if np.any(~(fixed_sigma > 0)):
            missing = [c for c, s in zip(channels, fixed_sigma) if not s > 0]
            raise SpecError(f"noise: give a σ > 0 for every fitted channel (missing or invalid: {', '.join(missing)})")

    def evaluate(theta):
        """Residuals e (per segment, unweighted) and their Jacobian blocks ∂e/∂θ_local."""
        p = base_p.copy()
        p[[index_p[f.name] for f in free]] = theta[:n_p]
        out = []
        for s, (r, a, b, zb) in enumerate(segments):
            z = zb.copy()
            z[z_cols] = theta[n_p + s * n_z:n_p + (s + 1) * n_z]
            x0, dx = x_of_z(z)
            x0 = np.asarray(x0).reshape(-1)
            S0 = np.zeros((model.nx, width))
            S0[:, n_p:] = np.asarray(dx)[:, z_cols]
            Y, SY = engine.run(r, a, b, x0, S0, p, P)
            e = r.measured[a:b] - Y
            e[:, wrap] = (e[:, wrap] + np.pi) % (2 * np.pi) - np.pi
            out.append((e, -SY, Y))
        return out

    def normal_equations(parts, sigma):
        A = np.zeros((n_theta, n_theta))
        g = np.zeros(n_theta)
        cost = 0.0
        w = 1.0 / sigma
        for s, (e, J, _Y) in enumerate(parts):
            ew = e * w
            Jw = J * w[None, :, None]
            idx = np.r_[0:n_p, n_p + s * n_z:n_p + (s + 1) * n_z]
            Jf = Jw.reshape(-1, width)
            A[np.ix_(idx, idx)] += Jf.T @ Jf
            g[idx] += Jf.T @ ew.reshape(-1)
            cost += 0.5 * float(np.sum(ew * ew))
        return cost, A, g

    def residual_sigma(parts):
        e = np.concatenate([p[0] for p in parts])
        return np.sqrt(np.mean(e * e, axis=0))

    theta = np.clip(theta0, low, high)
    parts = evaluate(theta)
    if any(not np.all(np.isfinite(p[2])) for p in parts):
        bad = next(k for k, p in enumerate(parts) if not np.all(np.isfinite(p[2])))
        r, a, b, _zb = segments[bad]
        t_bad = r.time[a + int(np.argmax(~np.all(np.isfinite(parts[bad][2]), axis=1)))]
        raise IntegrationError(f"identify: the model diverges at the start values ({r.source}, t = {t_bad:.4g} s); "
                               f"use multiple shooting (segment=... seconds) or better start values")
    sigma = fixed_sigma if fixed_sigma is not None else np.maximum(residual_sigma(parts), 1e-12)
    history = []
    iteration = 0
    success, message = False, ""
    lam = 1e-3
    cost, A, g = normal_equations(parts, sigma)
    change = math.inf if fixed_sigma is None else 0.0
    for _it in range(max_iterations + 1):
        # converged when the Gauss-Newton step would move every unknown by less than 1 % of its
        # standard error (checked before spending a simulation on it) and the noise estimate settled
        cov_now = _covariance(A)[0]
        se = np.sqrt(np.abs(np.diag(cov_now)))
        gn_step = -cov_now @ g
        if iteration > 0 and change < 1e-2 and np.all(np.abs(gn_step) <= 1e-2 * np.maximum(se, 1e-300)):
            success = True
            message = f"converged in {iteration} iterations"
            break
        if iteration == max_iterations:
            message = f"not converged after {max_iterations} iterations"
            break
        iteration += 1
        D = np.maximum(np.diag(A), 1e-12 * max(1.0, np.max(np.diag(A))))
        accepted = False
        while lam < 1e12:
            try:
                delta = np.linalg.solve(A + lam * np.diag(D), -g)
            except np.linalg.LinAlgError:
                lam *= 10
                continue
            trial = np.clip(theta + delta, low, high)
            trial_parts = evaluate(trial)
            if all(np.all(np.isfinite(p[2])) for p in trial_parts):
                t_cost = normal_equations(trial_parts, sigma)[0]
                if t_cost <= cost:
                    accepted = True
                    break
            lam *= 10
        if not accepted:
            message = "no step reduces the cost any more (Levenberg-Marquardt damping exhausted)"
            break
        rel = (cost - t_cost) / max(cost, 1e-300)
        theta, parts = trial, trial_parts
        lam = max(lam / 10, 1e-9)
        change = 0.0
        if fixed_sigma is None:
            # relaxation: R re-estimated from the residuals at every accepted step (Jategaonkar §4.10)
            new_sigma = np.maximum(residual_sigma(parts), 1e-12)
            change = float(np.max(np.abs(new_sigma / sigma - 1.0)))
            sigma = new_sigma
        cost, A, g = normal_equations(parts, sigma)
        est = dict(zip([f.name for f in free], theta[:n_p].tolist()))
        history.append({"iteration": iteration, "cost": cost, "lambda": lam, "estimates": est,
                        "noise_change": change})
        if progress is not None:
            progress(dict(history[-1]))
        if rel < tolerance and change < 1e-2:
            success = True
            message = f"converged in {iteration} iterations"
            break
    cost, A, g = normal_equations(parts, sigma)
    cov, singular = _covariance(A)
    return IdentResult.build(
        model=model, free=free, z_free=z_free, theta=theta, theta0=theta0, cov=cov, singular=singular,
        segments=segments, parts=parts, channels=channels, sigma=sigma, sigma_fixed=fixed_sigma is not None,
        success=success, message=message, iterations=iteration, cost=cost, history=history,
        correlation_limit=correlation_limit, base_p=base_p, dt=dt, segment=segment, window=window,
        wall_time=_time.perf_counter() - wall0, native=engine.native, start=start_used)


def _covariance(A: np.ndarray) -> tuple[np.ndarray, bool]:
    """M⁻¹ of the Fisher matrix, and whether M is (numerically) singular. A singular M is inverted
    with a ridge of 1e-12 (in the diagonally scaled matrix): the directions the data do not
    determine then carry standard errors of ~1e6 times the others and correlations of ±1 between
    the parameters that move together along them (a pseudo-inverse would hide those directions)."""
    scale = np.sqrt(np.maximum(np.diag(A), 1e-300))
    An = A / np.outer(scale, scale)
    cond = np.linalg.cond(An)
    if not np.isfinite(cond) or cond > 1e12:
        return np.linalg.inv(An + 1e-12 * np.eye(An.shape[0])) / np.outer(scale, scale), True
    return np.linalg.inv(An) / np.outer(scale, scale), False


def _x_to_z(model, x: np.ndarray) -> np.ndarray:
    """State vector -> :func:`z_names` coordinates (quaternions to Euler angles)."""
    quat = {qi + 3: qi for _j, _c, qi in model.free_joints}
    out, k = [], 0
    while k < model.nx:
        if k in quat:
            out += quaternion_to_euler(x[k:k + 4])
            k += 4
        else:
            out.append(float(x[k]))
            k += 1
    return np.array(out)
