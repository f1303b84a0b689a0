"""Batches of vehicles: N copies of one model, each with its own parameters, initial state and inputs,
integrated together by one compiled loop (the model's fixed-step RK step mapped over the batch).

The step is exactly the one of :func:`rotorlab.sim.simulate` (same graph, same arithmetic), so a
vehicle of a batch follows the trajectory of its single run. A vehicle whose state becomes
non-finite or leaves ``max_state`` is stopped and flagged; a vehicle whose terminal event fires
(ground contact, a state crossing a threshold: :class:`rotorlab.sim.Event`, located as in a single
run on the step's cubic Hermite interpolant) stops there; the others go on. The result is one
``xarray.Dataset`` with dimensions ``vehicle`` and ``time``.

``parallelization='openmp'`` compiles the map over the vehicles as an OpenMP loop (gcc
``-fopenmp``): each step's vehicles are shared among ``threads`` threads; the per-vehicle arithmetic
is unchanged, so the results are bit for bit those of the serial loop.
"""

from __future__ import annotations

import json
import math
import os
import time as _time
from collections.abc import Mapping

import casadi as ca
import numpy as np

from ..errors import DimensionError, SpecError
from ..provenance import provenance
from .evaluation import Evaluator
from .inputs import InputSchedule, input_schedule
from .runge_kutta import TABLEAUS, rk_step_function, stage_times

__all__ = ["simulate_batch", "batch_chunk_function", "PARALLELIZATIONS"]

PARALLELIZATIONS = ("serial", "openmp", "thread")
# steps x vehicles per native call: bounds the chunk's memory and CasADi's time to build the
# mapaccum of a wide map (which grows faster than linearly: N = 1000 x 200 steps took 9 s, x 5 0.15 s)
_CHUNK_SAMPLES = 5_000
_MAX_CHUNK = 2000                 # steps per native call


def batch_chunk_function(model, n_vehicles: int, n_steps: int, scheme: str = "rk4",
                         parallelization: str = "serial", groups: int = 1) -> ca.Function:
    """chunk(X[nx x N], t[1 x n], U[(nu n_c) x (N n)], P[np x (N n)], h, active[1 x n]) -> X[nx x (N n)]:
    ``n`` steps of N vehicles (steps with ``active`` 0 hold the state); column k N + i is vehicle i
    after step k.

    ``groups`` G > 1 (with 'openmp'): the vehicles are split into G groups of N/G, each group's
    whole chunk of steps is one iteration of an OpenMP loop (one parallel region per native call,
    not per step: threads meet once per chunk, which keeps a loaded machine's descheduled thread
    from stalling every step). Columns are then group-major: j (N/G) n + k (N/G) + i."""
    if groups > 1:
        if n_vehicles % groups:
            raise ValueError(f"{n_vehicles} vehicles do not split into {groups} groups")
        inner = batch_chunk_function(model, n_vehicles // groups, n_steps, scheme, "serial")
        # t, h and active are shared by the groups (reduce_in: not repeated)
        return inner.map(f"{scheme}_batch{n_vehicles}_chunk{n_steps}_omp{groups}", "openmp", groups, [1, 4, 5], [])
    step = rk_step_function(model, scheme)
    nc = len(stage_times(scheme))
    X = ca.MX.sym("X", model.nx, n_vehicles)
    t = ca.MX.sym("t")
    U = ca.MX.sym("U", model.nu * nc, n_vehicles)
    P = ca.MX.sym("P", model.np, n_vehicles)
    h = ca.MX.sym("h")
    mapped = step.map(n_vehicles, parallelization)
    bstep = ca.Function(f"{scheme}_batch_step", [X, t, U, P, h], [mapped(X, t, U, P, h)],
                        ["X", "t", "U", "P", "h"], ["X_next"])
    # an inactive column (the tail of the last chunk) holds the states without evaluating the step
    # (a CasADi switch): one compiled chunk serves runs of any length
    hold = ca.Function(f"{scheme}_batch_hold", [X, t, U, P, h], [X], ["X", "t", "U", "P", "h"], ["X_next"])
    switch = ca.Function.if_else(f"{scheme}_batch_step_if", bstep, hold)
    active = ca.MX.sym("active")
    masked = ca.Function(f"{scheme}_batch_masked", [X, t, U, P, h, active], [switch(active, X, t, U, P, h)],
                         ["X", "t", "U", "P", "h", "active"], ["X_next"])
    return masked.mapaccum(f"{scheme}_batch{n_vehicles}_chunk{n_steps}", n_steps)


def _batch_matrix(value, n: int, names, defaults: np.ndarray, what: str) -> np.ndarray:
    """(N, len(names)) from None, a vector, an (N, k) array, or a mapping name -> scalar or (N,) array."""
    k = len(names)
    if value is None:
        return np.tile(defaults, (n, 1))
    if isinstance(value, Mapping):
        out = np.tile(defaults, (n, 1))
        index = {name: j for j, name in enumerate(names)}
        for key, v in value.items():
            if key not in index:
                raise SpecError(f"{what}: unknown name {key!r}; known: {', '.join(names) or '(none)'}")
            col = np.asarray(v, dtype=float).reshape(-1)
            if col.size not in (1, n):
                raise DimensionError(f"{what}[{key!r}] must be a number or {n} values (one per vehicle), got {col.size}")
            out[:, index[key]] = col
        return out
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 1 and arr.size == k:
        return np.tile(arr, (n, 1))
    if arr.shape != (n, k):
        raise DimensionError(f"{what} must have shape (N, {k}) = ({n}, {k}) (or ({k},) for all), got {arr.shape}")
    return arr.copy()


def _n_vehicles(n, x0, inputs, parameters) -> int:
    for v in (x0, parameters):
        a = None if (v is None or isinstance(v, Mapping)) else np.asarray(v)
        if a is not None and a.ndim == 2:
            return a.shape[0]
        if isinstance(v, Mapping):
            for col in v.values():
                c = np.asarray(col)
                if c.ndim == 1 and c.size > 1:
                    return c.size
    if isinstance(inputs, (list, tuple)):
        return len(inputs)
    if isinstance(inputs, np.ndarray) and inputs.ndim == 2:
        return inputs.shape[0]
    if n is None:
        raise SpecError("simulate_batch: give n=, or x0 / parameters / inputs with one row per vehicle")
    return int(n)


def simulate_batch(model, duration: float, *, x0=None, inputs=None, parameters=None, n: int | None = None,
                   dt: float | None = None, method: str = "rk4", output_dt: float | None = None, t0: float = 0.0,
                   compiled: bool | None = None, max_state: float | None = None, parallelization: str = "serial",
                   threads: int | None = None, events=None, outputs: bool = False):
    """Simulate N vehicles of ``model`` for ``duration`` seconds; an ``xarray.Dataset`` (vehicle, time).

    x0 : None (the description's), a state (nx,) for all, an (N, nx) array, or a mapping state name ->
        a number or N values (over the default state; a free joint's ``.roll/.pitch/.yaw`` accepted).
    parameters : None (the workspace's), a vector (np,), an (N, np) array, or a mapping name -> number or
        N values (over the workspace's values); every row is checked (positive masses, realisable inertias).
    inputs : anything :func:`rotorlab.sim.simulate` accepts (shared by all), an (N, nu) array of constants,
        or a list of N such schedules (one per vehicle).
    method : 'rk4' or 'rk8' (compiled fixed step, as ``simulate``).
    parallelization : CasADi map over the batch: 'serial'; 'openmp' (gcc code: an OpenMP loop over the
        vehicles of each step, ``threads`` threads, default all cores); 'thread' (the CasADi VM's threads,
        ``compiled=False``; generated C runs it serially).
    events : Event or list of Event, as ``simulate(..., events=)``: per vehicle, a terminal event stops
        that vehicle at the event time (``stop_time``; its state there in ``event_state``); every
        crossing is listed per vehicle in ``metadata['events']``.
    outputs : also evaluate the model's output channels for every vehicle (costs one mapped
        evaluation per sample).

    Variables: every state and ``input.<name>`` (vehicle, time); ``parameter.<name>`` (vehicle);
    ``success``, ``stop_time`` and ``message`` (vehicle): a diverged vehicle has success False, the
    time of its last finite sample and NaN after it; with events also ``event`` (the terminal event's
    name or ''), ``event_time`` (NaN without) and ``event_state`` (vehicle, state).
    """
    import xarray as xr

    from .events import crossing_steps, resolve_events, step_events
    from .simulation import DEFAULT_MAX_STATE, _describe_blowup
    if method not in TABLEAUS:
        raise SpecError(f"simulate_batch: method must be one of {', '.join(TABLEAUS)}, got {method!r}")
    if parallelization not in PARALLELIZATIONS:
        raise SpecError(f"parallelization must be one of {', '.join(PARALLELIZATIONS)}, got {parallelization!r}")
    if threads is not None and not (isinstance(threads, int) and not isinstance(threads, bool) and threads >= 1):
        raise SpecError(f"threads must be a positive whole number, got {threads!r}")
    if not (isinstance(duration, (int, float)) and math.isfinite(duration) and duration > 0):
        raise SpecError(f"duration must be a positive number of seconds, got {duration!r}")
    max_state = DEFAULT_MAX_STATE if max_state is None else float(max_state)
    resolved = resolve_events(model, events)
    N = _n_vehicles(n, x0, inputs, parameters)
    if N < 1:
        raise SpecError(f"simulate_batch: need at least one vehicle, got {N}")
    # initial states
    if isinstance(x0, Mapping):
        X0 = np.empty((N, model.nx))
        cols = {k: np.broadcast_to(np.asarray(v, dtype=float).reshape(-1), (N,)) for k, v in x0.items()}
        base = dict(model.spec.simulation.initial_state)
        for i in range(N):
            X0[i] = model.make_state({**base, **{k: float(c[i]) for k, c in cols.items()}})
    else:
        X0 = _batch_matrix(x0, N, model.state_names, model.default_state(), "x0")
    X0 = model.normalize_state(X0)
    P = _batch_matrix(parameters, N, model.parameter_names, model.workspace.p, "parameters")
    if parameters is not None:
        for row in np.unique(P, axis=0):
            model.parameters(row)                      # mass-property checks, per distinct vehicle
    dt = float(dt if dt is not None else model.spec.simulation.dt)
    if not (math.isfinite(dt) and dt > 0):
        raise SpecError(f"dt must be a positive number of seconds, got {dt!r}")
    n_steps = max(1, int(math.ceil(duration / dt - 1e-9)))
    h = duration / n_steps
    stride = 1 if output_dt is None else max(1, int(round(output_dt / h)))
    keep_idx = np.arange(0, n_steps + 1, stride)
    from ..limits import check_memory
    check_memory(8.0 * keep_idx.size * N * (model.nx + model.nu), f"a batch of {N} vehicles with {keep_idx.size} "
                 f"samples each", "use a larger output_dt, a shorter run or fewer vehicles")
    tn = t0 + h * np.arange(n_steps)
    cs = stage_times(method)
    schedules = _schedules(model, inputs, N)
    inputs_at = _stage_inputs(schedules, cs, h, model.nu)

    # OpenMP: G groups of vehicles (G = threads), the batch padded with copies of its last vehicle
    G = (threads or os.cpu_count() or 1) if parallelization == "openmp" and compiled is not False else 1
    G = max(1, min(G, N))
    if G == 1 and parallelization == "openmp":
        parallelization = "serial"                     # one thread: the serial loop (no OpenMP region per step)
    Np = -(-N // G) * G
    chunk = max(1, min(_MAX_CHUNK, _CHUNK_SAMPLES // Np))  # independent of the run length: compiled once
    key = ("batch", method, Np, chunk, parallelization, G)
    fn, native = model.compiled_function(
        key, lambda: batch_chunk_function(model, Np, chunk, method, "serial" if G > 1 else parallelization, G),
        compiled)
    if G > 1 and not native:                           # no compiler: the VM runs the groups serially
        parallelization = "serial"
    if G > 1:
        _set_openmp_threads(G)
    pad = np.arange(Np) % N if Np == N else np.minimum(np.arange(Np), N - 1)
    Pp = P[pad]
    ng = Np // G
    evaluate = Evaluator(fn, {3: np.concatenate([np.tile(Pp[j * ng:(j + 1) * ng].reshape(-1), chunk)
                                                  for j in range(G)]), 4: h})
    X_keep = np.full((keep_idx.size, N, model.nx), np.nan)
    X_keep[0] = X0
    alive = np.ones(N, dtype=bool)                     # still integrating
    diverged = np.zeros(N, dtype=bool)
    last_good = np.full(N, n_steps)                    # index of the last valid step per vehicle
    stop_time = np.full(N, t0 + h * n_steps)
    messages = [""] * N
    event_name = [""] * N
    event_time = np.full(N, np.nan)
    event_state = np.full((N, model.nx), np.nan)
    fired: list[list[dict]] = [[] for _ in range(N)]
    x = X0[pad].copy()
    # native layout (G, chunk, N/G, ·) in C order == CasADi's group-major columns; (chunk, Np, ·) views
    buf_g = np.empty((G, chunk, ng, model.nx))
    Ubuf_g = np.empty((G, chunk, ng, model.nu * len(cs)))
    Ubuf = np.empty((chunk, Np, model.nu * len(cs)))
    wall0 = _time.perf_counter()
    done = 0
    while done < n_steps:
        m = min(chunk, n_steps - done)
        sl = slice(done, done + m)
        inputs_at(tn[sl], Ubuf[:, :N])
        if Np > N:
            Ubuf[:, N:] = Ubuf[:, N - 1:N]
        tcol = np.concatenate([tn[sl], np.repeat(tn[done + m - 1], chunk - m)])
        active = (np.arange(chunk) < m).astype(float)[None, :]
        if G > 1:
            Ubuf_g[:] = Ubuf.reshape(chunk, G, ng, -1).transpose(1, 0, 2, 3)
            evaluate([x.T, tcol[None, :], Ubuf_g.reshape(G * chunk * ng, Ubuf_g.shape[-1]).T, active], buf_g)
            Xc = buf_g.transpose(1, 0, 2, 3).reshape(chunk, Np, model.nx)[:m, :N]
        else:
            evaluate([x.T, tcol[None, :], Ubuf.reshape(chunk * N, -1).T, active], buf_g)
            Xc = buf_g[0, :m]
        bad = ~np.all(np.abs(Xc) <= max_state, axis=2)     # (m, N): beyond max_state, inf or NaN
        first_bad = np.where(bad.any(axis=0), bad.argmax(axis=0), m)                     # (N,)
        if resolved:
            k_all = done + np.arange(m)
            t_old, t_new = t0 + h * k_all, t0 + h * (k_all + 1)
            Y_old = np.concatenate([x[None, :N], Xc[:-1]])                                   # (m, N, nx)
            hit = crossing_steps(resolved, np.repeat(t_old, N), np.repeat(t_new, N),
                                 Y_old.reshape(m * N, -1), Xc.reshape(m * N, -1)).reshape(m, N)
            hit &= np.arange(m)[:, None] < first_bad[None, :]
            for i in np.flatnonzero(alive & hit.any(axis=0)):
                n_ok = int(first_bad[i])
                found, interp = step_events(model, resolved, t_old[:n_ok], t_new[:n_ok], Y_old[:n_ok, i],
                                            Xc[:n_ok, i], schedules[i], P[i])
                for te, k, name, terminal in found:
                    fired[i].append({"name": name, "time": float(te), "terminal": terminal})
                    if terminal:
                        alive[i] = False
                        last_good[i] = done + k
                        stop_time[i] = te
                        event_name[i], event_time[i] = name, te
                        event_state[i] = model.normalize_state(interp(k, te))
                        messages[i] = f"event {name!r} at t = {te:.9g} s"
                        break
        for i in np.flatnonzero(alive & (first_bad < m)):
            k = int(first_bad[i])
            alive[i] = False
            diverged[i] = True
            last_good[i] = done + k
            stop_time[i] = t0 + h * (done + k)
            messages[i] = _describe_blowup(model, Xc[k, i], tn[done + k] + h, max_state)
        # store the kept samples (steps done+1 .. done+m), NaN after a vehicle's stop
        steps = np.arange(done + 1, done + m + 1)
        sel = steps % stride == 0
        if sel.any():
            rows = steps[sel] // stride
            block = Xc[sel].copy()
            for i in np.flatnonzero(~alive):
                block[steps[sel] > last_good[i], i] = np.nan
            X_keep[rows] = block
        x[:N] = Xc[-1]
        x[:N][~alive] = X0[~alive]                      # stopped vehicles: harmless values, discarded
        x[N:] = x[N - 1]
        done += m
    wall = _time.perf_counter() - wall0
    times = t0 + h * keep_idx
    ds_vars = {}
    for k, name in enumerate(model.state_names):
        ds_vars[name] = (("vehicle", "time"), X_keep[:, :, k].T, {"units": model.state_units[k], "kind": "state"})
    U_kept = _kept_inputs(schedules, times, model.nu)                      # (N, T, nu)
    for k, name in enumerate(model.input_names):
        ds_vars[f"input.{name}"] = (("vehicle", "time"), U_kept[:, :, k], {"units": model.input_units[k], "kind": "input"})
    if outputs and model.output_names:
        from .simulation import evaluate_outputs
        Y = np.full((N, times.size, len(model.output_names)), np.nan)
        for i in range(N):
            ok = times <= t0 + h * last_good[i] + 1e-12
            Y[i, ok] = evaluate_outputs(model, times[ok], X_keep[ok, i], U_kept[i, ok], P[i], native)
        for k, name in enumerate(model.output_names):
            ds_vars[name] = (("vehicle", "time"), Y[:, :, k], {"units": model.output_units[k], "kind": "output"})
    for k, name in enumerate(model.parameter_names):
        ds_vars[f"parameter.{name}"] = ("vehicle", P[:, k], {"units": model.parameter_units[k], "kind": "parameter"})
    ds_vars["success"] = ("vehicle", ~diverged)
    ds_vars["stop_time"] = ("vehicle", stop_time, {"units": "s"})
    ds_vars["message"] = ("vehicle", np.array(messages, dtype=object).astype(str))
    coords = {"vehicle": np.arange(N), "time": ("time", times, {"units": "s"})}
    if resolved:
        ds_vars["event"] = ("vehicle", np.array(event_name, dtype=object).astype(str))
        ds_vars["event_time"] = ("vehicle", event_time, {"units": "s"})
        ds_vars["event_state"] = (("vehicle", "state"), event_state)
        coords["state"] = list(model.state_names)
    ds = xr.Dataset(ds_vars, coords=coords)
    meta = {**provenance(model), "method": method, "dt": h, "duration": float(duration), "t0": float(t0),
            "n_vehicles": N, "compiled": bool(native), "parallelization": parallelization, "wall_time_s": wall}
    if parallelization == "openmp":
        meta["threads"] = G
    if resolved:
        meta["events"] = fired
    ds.attrs["metadata"] = json.dumps(meta, sort_keys=True)
    return ds


def _schedules(model, inputs, N: int) -> list:
    """One input schedule per vehicle (the same object where all share one)."""
    if isinstance(inputs, np.ndarray) and inputs.ndim == 2:
        if inputs.shape != (N, model.nu):
            raise DimensionError(f"inputs must have shape (N, nu) = ({N}, {model.nu}), got {inputs.shape}")
        rows = np.array(inputs, dtype=float)
        if not np.all(np.isfinite(rows)):
            raise SpecError("inputs: the (N, nu) array of constant inputs holds non-finite values")
        return [InputSchedule(model.input_names, row, {}) for row in rows]   # constant: defaults only
    if isinstance(inputs, (list, tuple)):
        if len(inputs) != N:
            raise DimensionError(f"inputs: a list of one schedule per vehicle needs {N} entries, got {len(inputs)}")
        return [input_schedule(model, v) for v in inputs]
    return [input_schedule(model, inputs)] * N


def _constant_value(schedule) -> np.ndarray | None:
    """The input vector of a schedule that holds numbers only, else None."""
    if schedule.whole is not None or not all(isinstance(v, float) for v in schedule.channels.values()):
        return None
    return schedule(np.zeros(1))[0] if schedule.channels else np.asarray(schedule.defaults, dtype=float)


def _stage_inputs(schedules, cs, h: float, nu: int):
    """fill(tn, Ubuf): the inputs at every stage time of the steps starting at ``tn``, per vehicle, into
    Ubuf (chunk, N, nu n_c) (rows past len(tn) repeat the last step); constant schedules are filled
    once, a shared schedule is evaluated once per chunk."""
    N = len(schedules)
    shared = all(s is schedules[0] for s in schedules)
    values = [None] * N if shared else [_constant_value(s) for s in schedules]
    const = np.array([v is not None for v in values]) if not shared else np.zeros(N, dtype=bool)
    if shared and _constant_value(schedules[0]) is not None:
        values, const = [_constant_value(schedules[0])] * N, np.ones(N, dtype=bool)
    V = np.array([v if v is not None else np.zeros(nu) for v in values], dtype=float).reshape(N, nu)
    U_const = np.tile(V, (1, len(cs)))                 # [u; u; ...] per vehicle, one block per stage
    varying = np.flatnonzero(~const)
    state = {"filled": False}

    def stage(s, tn):
        return np.concatenate([s(tn + c * h) for c in cs], axis=1)

    def fill(tn, Ubuf):
        m = tn.size
        if shared and not const[0]:
            Ub = stage(schedules[0], tn)
            Ubuf[:m] = Ub[:, None, :]
            Ubuf[m:] = Ub[-1][None, None, :]
            return
        if not state["filled"]:
            Ubuf[:] = U_const[None, :, :]
            state["filled"] = True
        for i in varying:
            Ub = stage(schedules[i], tn)
            Ubuf[:m, i] = Ub
            Ubuf[m:, i] = Ub[-1]
    return fill


def _kept_inputs(schedules, times, nu: int) -> np.ndarray:
    """(N, T, nu) inputs at the stored samples (a shared or constant schedule evaluated once)."""
    N = len(schedules)
    if all(s is schedules[0] for s in schedules):
        return np.broadcast_to(schedules[0](times), (N, times.size, nu)).copy()
    out = np.empty((N, times.size, nu))
    for i, s in enumerate(schedules):
        value = _constant_value(s)
        out[i] = value[None, :] if value is not None else s(times)
    return out


def _set_openmp_threads(threads: int | None) -> None:
    """omp_set_num_threads of the process's OpenMP runtime (libgomp, loaded by the compiled batch)."""
    import ctypes
    try:
        gomp = ctypes.CDLL("libgomp.so.1")
    except OSError:
        return
    gomp.omp_set_num_threads(int(threads or os.cpu_count() or 1))
