"""Model against flight data: drive the model with a log's inputs and measure the fit per channel.

The procedure of seed 001's model verification (Figs. 6-11): the logged mechanism and control
inputs drive the model, which starts from the logged state of the first sample; the model's channels
are sampled at the log's times and compared with the measured ones (RMS error, Theil's U, VAF; see
:mod:`rotorlab.ident.metrics`). Nothing is fitted: the comparison measures the model as it stands,
with the parameter values given.
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Union

import numpy as np
import pandas as pd

from ..errors import RotorlabWarning, SpecError
from ..provenance import provenance
from .flight_log import log_channels, model_log
from .metrics import fit_metrics

__all__ = ["compare", "Comparison", "simulate_logged_inputs", "sample_channels", "initial_state_from_log"]


@dataclass(frozen=True, eq=False)
class Comparison:
    """The outcome of :func:`compare`.

    Attributes
    ----------
    model_name : str
    channels : list[str]
        The compared channels, in log order.
    time : numpy.ndarray
        The log's sample times [s].
    measured, simulated : pandas.DataFrame
        Logged and model values at ``time`` (index ``time``, one column per channel). Euler angles
        (``.roll``, ``.yaw``) are unwrapped in both. Model samples after a divergence are NaN.
    metrics : pandas.DataFrame
        Per channel: ``unit``, ``samples``, ``rms`` [unit], ``theil`` [-], ``vaf`` [%].
    result : Result
        The full model run (every integration step, all states, inputs and outputs).
    parameters : dict[str, float]
        Parameter values of the run.
    units : dict[str, str]
    success : bool
        False when the model run stopped before the end of the log; ``message`` says where.
    """

    model_name: str
    channels: list[str]
    time: np.ndarray
    measured: pd.DataFrame
    simulated: pd.DataFrame
    metrics: pd.DataFrame
    result: Any
    parameters: dict[str, float]
    units: dict[str, str]
    success: bool = True
    message: str = ""
    metadata: dict = field(default_factory=dict)

    def __repr__(self) -> str:
        status = "ok" if self.success else f"stopped: {self.message}"
        return (f"Comparison({self.model_name}, {len(self.channels)} channels, {self.time.size} samples, "
                f"{self.time[0]:g}..{self.time[-1]:g} s, {status})")

    def to_xarray(self):
        """Both time series on (time, channel) and the metrics on (channel), as an xarray Dataset."""
        import xarray as xr
        ch = list(self.channels)
        ds = xr.Dataset(
            {"measured": (("time", "channel"), self.measured[ch].to_numpy(float)),
             "model": (("time", "channel"), self.simulated[ch].to_numpy(float)),
             "unit": ("channel", [self.units.get(c, "") for c in ch]),
             **{m: ("channel", self.metrics.loc[ch, m].to_numpy()) for m in ("samples", "rms", "theil", "vaf")}},
            coords={"time": ("time", self.time, {"units": "s"}), "channel": ch})
        ds["theil"].attrs["units"] = "1"
        ds["vaf"].attrs["units"] = "%"
        ds.attrs["metadata"] = json.dumps(self.metadata, sort_keys=True)
        ds.attrs["success"] = int(self.success)
        ds.attrs["message"] = self.message
        return ds

    def save(self, path: Union[str, Path]) -> Path:
        """The metrics table (``.csv``, plain, with the metadata in ``<file>.csv.meta.json``) or
        everything (``.nc``, :meth:`to_xarray`)."""
        from ..atomic_write import atomic_open, atomic_path, write_text
        path = Path(path)
        suffix = path.suffix.lower()
        if suffix == ".csv":
            from ..sim.result import sidecar
            with atomic_open(path) as fh:     # a plain table; the metadata beside it
                self.metrics.to_csv(fh, float_format="%.6g")
            write_text(sidecar(path), json.dumps(self.metadata, sort_keys=True, indent=1))
        elif suffix == ".nc":
            ds = self.to_xarray()
            with atomic_path(path) as tmp:
                ds.to_netcdf(tmp)
        else:
            raise SpecError(f"{path}: unknown report format {path.suffix!r}; use .csv or .nc")
        return path


def _resolve_model(model_or_preset):
    from ..model import as_model
    return as_model(model_or_preset)


def _euler_angles(model) -> dict[str, str]:
    """Names of the free joints' Euler-angle outputs -> 'roll'/'pitch'/'yaw'."""
    return {f"{j}.{a}": a for j, _c, _q in model.free_joints for a in ("roll", "pitch", "yaw")}


def initial_state_from_log(model, log: pd.DataFrame, x0: Mapping[str, float] | None = None,
                           window: float = 0.0) -> np.ndarray:
    """The state at the log's first sample: the description's ``simulation.initial_state``,
    overridden by every logged state and Euler angle (``<joint>.roll/pitch/yaw`` become the
    quaternion, :meth:`Model.make_state`), then by ``x0``; unlogged states keep their defaults.

    With ``window`` > 0 [s], each logged value is the intercept at the first time of a least-squares
    straight line through the samples of the first ``window`` seconds, which averages the sensor
    noise out of the initial state (its σ shrinks about as 2/√n for n samples)."""
    values = dict(model.spec.simulation.initial_state)
    angles = _euler_angles(model)
    t = log.index.to_numpy(float)
    in_window = t <= t[0] + window
    use_fit = window > 0 and int(in_window.sum()) >= 3
    for name in log.columns:
        if name in model.state_names or name in angles:
            y = log[name].to_numpy(float)
            if use_fit:
                yw = np.unwrap(y[in_window]) if angles.get(name) in ("roll", "yaw") else y[in_window]
                slope, intercept = np.polyfit(t[in_window] - t[0], yw, 1)
                values[name] = float(intercept)
            else:
                values[name] = float(y[0])
    values.update(dict(x0 or {}))
    return model.make_state(values)


def simulate_logged_inputs(model, time: np.ndarray, inputs: Mapping[str, np.ndarray], *, x0, parameters=None,
                           dt: float | None = None):
    """Run ``model`` over ``time[0]..time[-1]`` with each input interpolated linearly between its
    logged samples (:class:`~rotorlab.sim.inputs.Tabulated`, held outside). Fixed-step RK4 at ``dt``
    (default: the description's). Returns the Result; a divergence gives ``success`` False."""
    from ..sim.inputs import Tabulated
    time = np.asarray(time, dtype=float)
    table = {name: Tabulated(time, np.asarray(v, dtype=float), "linear") for name, v in inputs.items()}
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RotorlabWarning)
        return model.simulate(float(time[-1] - time[0]), dt=dt, x0=x0, inputs=table or None, p=parameters,
                              t0=float(time[0]), method="rk4")


def sample_channels(model, result, channels: Sequence[str], time: np.ndarray) -> pd.DataFrame:
    """The result's channels interpolated linearly at ``time``; NaN after the run's last sample.
    Roll and yaw angles are unwrapped first (a heading through ±π stays continuous)."""
    time = np.asarray(time, dtype=float)
    angles = _euler_angles(model)
    end = result.time[-1] if result.time.size else -np.inf
    late = time > end + 1e-9 * max(1.0, abs(end))
    out = {}
    for name in channels:
        values = np.asarray(result[name], dtype=float)
        if angles.get(name) in ("roll", "yaw"):
            values = np.unwrap(values)
        sampled = np.interp(time, result.time, values) if result.time.size else np.full(time.size, np.nan)
        sampled[late] = np.nan
        out[name] = sampled
    return pd.DataFrame(out, index=pd.Index(time, name="time"), columns=list(channels))


def _unwrap_like(measured: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """Unwrap an angle series and shift it by the multiple of 2π that brings its first sample
    nearest the reference's first finite sample."""
    m = np.unwrap(measured)
    ok = np.isfinite(reference)
    if ok.any():
        m = m - 2 * np.pi * np.round((m[0] - reference[ok][0]) / (2 * np.pi))
    return m


def compare(model_or_preset, log, *, channels: Sequence[str] | None = None,
            parameters: Mapping[str, float] | None = None, dt: float | None = None,
            x0: Mapping[str, float] | None = None, initial_window: float = 0.0) -> Comparison:
    """Drive a model with a flight log's inputs and compare its outputs with the logged channels.

    Parameters
    ----------
    model_or_preset : Model, preset name, vehicle file or VehicleSpec
    log : pandas.DataFrame, str or Path
        A log from :func:`~rotorlab.ident.read_flight_log`, a CSV file, or a shipped log's name.
    channels : sequence of str, optional
        Logged states/outputs to compare (default: every logged channel that is not an input).
    parameters : mapping, optional
        Parameter values by name (default: the description's).
    dt : float, optional
        RK4 step [s] (default: the description's ``simulation.dt``).
    x0 : mapping, optional
        Initial-state values that replace those taken from the log's first sample.
    initial_window : float
        0 (default): the initial state is the log's first sample, noise included. > 0 [s]: a
        straight-line fit through the first ``initial_window`` seconds, evaluated at the first time
        (use it when the log starts with a quiet stretch; see :func:`initial_state_from_log`).

    Returns
    -------
    Comparison
        Metrics per channel and both time series. The logged inputs (columns named like the model's
        inputs) drive the run, interpolated linearly; unlogged inputs stay at their defaults.
    """
    model = _resolve_model(model_or_preset)
    log, source = model_log(log, model)
    known = log_channels(model)
    comparable = [c for c in log.columns if known[c][1] in ("state", "output")]
    if channels is None:
        channels = comparable
    else:
        channels = list(channels)
        for c in channels:
            if c not in log.columns:
                raise SpecError(f"channel {c!r} is not in the log; logged channels: {', '.join(comparable)}")
            if c not in comparable:
                raise SpecError(f"channel {c!r} is an input of {model.name}: it drives the model and is not compared")
    if not channels:
        raise SpecError(f"{source}: no logged state or output of {model.name} to compare "
                        f"(columns: {', '.join(log.columns)})")
    pvec = model.parameters(parameters)
    time = log.index.to_numpy(float)
    inputs = {c: log[c].to_numpy(float) for c in log.columns if known[c][1] == "input"}
    if not (np.isfinite(initial_window) and initial_window >= 0):
        raise SpecError(f"initial_window must be a number of seconds >= 0, got {initial_window!r}")
    x_init = initial_state_from_log(model, log, x0, initial_window)
    result = simulate_logged_inputs(model, time, inputs, x0=x_init, parameters=pvec, dt=dt)
    simulated = sample_channels(model, result, channels, time)
    measured = log[list(channels)].copy()
    angles = _euler_angles(model)
    for c in channels:
        if angles.get(c) in ("roll", "yaw"):
            measured[c] = _unwrap_like(measured[c].to_numpy(float), simulated[c].to_numpy(float))
    units = {c: known[c][0] for c in channels}
    metrics = fit_metrics(measured, simulated, units)
    message = ""
    if not result.success:
        message = f"{result.message}; the metrics use the {int(np.isfinite(simulated.iloc[:, 0]).sum())} samples before"
        warnings.warn(f"compare: {message}", RotorlabWarning, stacklevel=2)
    metadata = {**provenance(model, created=False), "log": source,
                "parameters": dict(zip(model.parameter_names, map(float, pvec))),
                "inputs_from_log": sorted(inputs), "dt": result.metadata.get("dt"),
                "initial_window": float(initial_window),
                "log_header": log.attrs.get("header", {})}
    return Comparison(model.name, list(channels), time, measured, simulated, metrics, result,
                      dict(zip(model.parameter_names, map(float, pvec))), units, result.success, message, metadata)
