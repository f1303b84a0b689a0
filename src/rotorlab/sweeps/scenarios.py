"""Built-in sweep scenarios: a simulation or a trim per point (``SCENARIOS`` by name for the CLI)."""

from __future__ import annotations

import json
import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..errors import RotorlabWarning, SpecError
from ..sim.inputs import input_schedule
from .points import SweepPoint, _check_names, _check_not_swept, _json_default

__all__ = ["SCENARIOS", "Simulate", "Trim", "as_scenario"]


@dataclass(frozen=True)
class Simulate:
    """Scenario: one time simulation per point (``model.simulate``), returning its ``Result``.

    Grid values override ``parameters``, ``inputs`` and ``initial``; initial states not given keep the
    description's ``simulation.initial_state``. A diverging run (``success=False``) fails the point
    with the simulation's message.

    Parameters
    ----------
    duration, dt : float, optional
        Simulated time and RK4 step [s]; default the description's ``simulation`` values.
    method : {'rk4', 'rk8', 'adaptive'}
    parameters, inputs, initial : mapping, optional
        Fixed parameter values, inputs (numbers; for process pools also picklable time functions or
        ``Tabulated``) and initial states by name [SI] at every point.
    output_dt : float, optional
        Sampling interval of the stored result [s] (the metrics see these samples).
    compiled : bool, optional
        As in ``simulate``: None native when gcc works, False the CasADi VM.
    rtol, atol : float
        Tolerances of ``method='adaptive'``.
    """

    duration: float | None = None
    dt: float | None = None
    method: str = "rk4"
    parameters: Mapping[str, float] = field(default_factory=dict)
    inputs: Mapping[str, Any] = field(default_factory=dict)
    initial: Mapping[str, float] = field(default_factory=dict)
    output_dt: float | None = None
    compiled: bool | None = None
    rtol: float = 1e-8
    atol: float = 1e-10

    def describe(self) -> str:
        fields = {k: getattr(self, k) for k in ("duration", "dt", "method", "output_dt", "compiled", "rtol", "atol")}
        fields.update(parameters=dict(self.parameters), inputs=dict(self.inputs), initial=dict(self.initial))
        return "simulate " + json.dumps(fields, sort_keys=True, default=_json_default)

    def check(self, model, grid_names: Sequence[str]) -> None:
        """Names and options, checked once in the calling process before any point runs."""
        _check_names(model, self.parameters, model.parameter_names, "a parameter", "scenario parameters")
        _check_names(model, self.inputs, model.input_names, "an input", "scenario inputs")
        states = list(model.state_names) + [f"{j}.{a}" for j, _c, _q in model.free_joints
                                            for a in ("roll", "pitch", "yaw")]
        _check_names(model, self.initial, states, "a state", "scenario initial")
        for values, option in ((self.parameters, "scenario parameters"), (self.inputs, "scenario inputs"),
                               (self.initial, "scenario initial")):
            _check_not_swept(values, grid_names, option)
        if self.method not in ("rk4", "rk8", "adaptive"):
            raise SpecError(f"scenario method must be rk4, rk8 or adaptive, got {self.method!r}")
        for name in ("duration", "dt", "output_dt"):
            value = getattr(self, name)
            if value is not None and not (isinstance(value, int | float) and math.isfinite(value) and value > 0):
                raise SpecError(f"scenario {name} must be a positive number of seconds, got {value!r}")
        # one run's arrays, estimated once here rather than refused at every point
        from ..sim.simulation import _check_run_memory
        duration = self.duration or model.spec.simulation.duration
        _check_run_memory(model, self.method, duration, self.dt or model.spec.simulation.dt, self.output_dt)

    def channels(self, model) -> list[str]:
        """Channel names of the Result (states, ``input.<name>``, outputs)."""
        return list(model.state_names) + [f"input.{n}" for n in model.input_names] + list(model.output_names)

    def __call__(self, model, point: SweepPoint):
        x0 = {**model.spec.simulation.initial_state, **self.initial, **point.states}
        p = {**self.parameters, **point.parameters}
        u = {**self.inputs, **point.inputs}
        with warnings.catch_warnings():          # a divergence is recorded as the point's error
            warnings.simplefilter("ignore", RotorlabWarning)
            return model.simulate(self.duration or model.spec.simulation.duration, dt=self.dt, x0=x0,
                                  inputs=u or None, p=p or None, method=self.method, output_dt=self.output_dt,
                                  compiled=self.compiled, rtol=self.rtol, atol=self.atol)

    @property
    def batchable(self) -> bool:
        """Points of this scenario can run together as one batch (fixed-step methods)."""
        return self.method in ("rk4", "rk8")

    def run_batch(self, model, points: Sequence[SweepPoint], size: int | None = None) -> list:
        """The outcomes of ``points`` from one :func:`rotorlab.sim.batch.simulate_batch` call: per point
        the ``Result`` its own ``simulate`` call gives (the same states bit for bit; the batch is
        padded to ``size`` vehicles with copies of the last point, so every task of a sweep uses one
        compiled batch)."""
        from ..sim.simulation import _make_result
        from ..workspace import parameter_vector
        n = len(points)
        size = max(int(size or n), n)
        rows = [*range(n), *([n - 1] * (size - n))]
        X0 = np.array([model.make_state({**model.spec.simulation.initial_state, **self.initial, **points[i].states})
                       for i in rows])
        P = np.array([parameter_vector(model, {**self.parameters, **points[i].parameters} or None) for i in rows])
        inputs = [({**self.inputs, **points[i].inputs} or None) for i in rows]
        duration = self.duration or model.spec.simulation.duration
        ds = model.simulate_batch(duration, x0=X0, inputs=inputs, parameters=P, dt=self.dt, method=self.method,
                                  output_dt=self.output_dt, compiled=self.compiled)
        meta = json.loads(ds.attrs["metadata"])
        times = ds["time"].values
        states = np.stack([ds[name].values for name in model.state_names], axis=-1)       # (N, T, nx)
        stop = ds["stop_time"].values
        out = []
        for i in range(n):
            message = str(ds["message"].values[i])
            keep = times <= stop[i] + 1e-12 * max(1.0, abs(stop[i])) if message else slice(None)
            t_i, X_i = times[keep], states[i][keep]
            schedule = input_schedule(model, inputs[i])
            U_i = schedule(t_i) if t_i.size else np.zeros((0, model.nu))
            out.append(_make_result(model, t_i, X_i, U_i, P[i], {"method": self.method, "dt": meta["dt"]}, schedule,
                                    meta["compiled"], message, meta["wall_time_s"] / size, duration, 0.0))
        return out


@dataclass(frozen=True)
class Trim:
    """Scenario: a trim per point (:func:`rotorlab.analysis.trim`, ``strict=False``), returning its ``TrimResult``.

    Swept and fixed inputs and states are held (``fixed``), so they leave the unknowns. A trim that
    does not converge within ``tol`` fails the point with the trim's message (which names the
    equation that cannot be satisfied).

    Parameters
    ----------
    target : mapping, optional
        ``TrimTarget`` fields (``airspeed`` [m/s], ``climb_rate`` [m/s], ``turn_rate`` [rad/s], ...).
        Default: a hover when the model has a free joint, else a user-defined trim.
    free_inputs, free_states : sequence of str, optional
        As in ``trim``.
    parameters, inputs, fixed : mapping, optional
        Parameter values, held inputs and held states [SI] at every point.
    tol : float
        Success when max |r_i| <= tol [SI units of the state rates].
    max_iterations : int
    """

    target: Mapping[str, float] | None = None
    free_inputs: tuple[str, ...] | None = None
    free_states: tuple[str, ...] | None = None
    parameters: Mapping[str, float] = field(default_factory=dict)
    inputs: Mapping[str, float] = field(default_factory=dict)
    fixed: Mapping[str, float] = field(default_factory=dict)
    tol: float = 1e-9
    max_iterations: int = 100

    def describe(self) -> str:
        fields = {"target": None if self.target is None else dict(self.target),
                  "free_inputs": None if self.free_inputs is None else list(self.free_inputs),
                  "free_states": None if self.free_states is None else list(self.free_states),
                  "parameters": dict(self.parameters), "inputs": dict(self.inputs), "fixed": dict(self.fixed),
                  "tol": self.tol, "max_iterations": self.max_iterations}
        return "trim " + json.dumps(fields, sort_keys=True, default=_json_default)

    # trim-target fields that can be grid axes (``--grid airspeed=0:20:5``): name -> unit
    TARGET_AXES = {"airspeed": "m/s", "ground_speed": "m/s", "heading": "rad", "climb_rate": "m/s",
                   "turn_rate": "rad/s", "sideslip": "rad"}

    def axes(self, model) -> dict[str, dict]:
        """Grid axes the scenario adds to the model's names: the flight condition of the trim
        (airspeed, climb rate, ...) for a vehicle with a free joint."""
        if not model.free_joints:
            return {}
        return {name: {"units": unit, "description": f"trim target {name}"} for name, unit in self.TARGET_AXES.items()}

    def check(self, model, grid_names: Sequence[str]) -> None:
        from ..analysis.trim_solver import TrimTarget
        if self.target is not None:
            TrimTarget(**self.target)
        both = [n for n in grid_names if n in self.TARGET_AXES and self.target and n in self.target]
        if both:
            raise SpecError(f"grid {both[0]}: also given as a fixed trim target; give it in one place")
        _check_names(model, self.parameters, model.parameter_names, "a parameter", "scenario parameters")
        _check_names(model, self.inputs, model.input_names, "an input", "scenario inputs")
        for values, option in ((self.parameters, "scenario parameters"), (self.inputs, "scenario inputs"),
                               (self.fixed, "scenario fixed")):
            _check_not_swept(values, grid_names, option)

    def __call__(self, model, point: SweepPoint):
        from ..analysis.trim_solver import TrimTarget, trim
        swept = {k: v for k, v in point.values.items() if k in self.TARGET_AXES and model.free_joints}
        if self.target is not None or swept:
            target = TrimTarget(**{**dict(self.target or {}), **swept})
        else:
            target = TrimTarget() if model.free_joints else None
        held_u = {**self.inputs, **point.inputs}
        fixed = {**held_u, **self.fixed, **point.states}
        free_inputs = None if self.free_inputs is None else [n for n in self.free_inputs if n not in held_u]
        return trim(model, target, free_inputs=free_inputs,
                    free_states=None if self.free_states is None else list(self.free_states),
                    fixed=fixed or None, u_guess=model.inputs(held_u or None),
                    p={**self.parameters, **point.parameters} or None, tol=self.tol,
                    max_iterations=self.max_iterations, strict=False)


#: Built-in scenarios by name (the CLI's ``--scenario``): name -> class, instantiated with options.
SCENARIOS: dict[str, type] = {"simulate": Simulate, "trim": Trim}


def as_scenario(scenario) -> Callable:
    """A scenario from a name in :data:`SCENARIOS` (default options) or a callable ``(model, point) -> outcome``."""
    if isinstance(scenario, str):
        if scenario not in SCENARIOS:
            raise SpecError(f"unknown scenario {scenario!r}; built-in scenarios: {', '.join(SCENARIOS)}")
        return SCENARIOS[scenario]()
    if not callable(scenario):
        raise SpecError(f"scenario must be a name ({', '.join(SCENARIOS)}) or a callable (model, point), "
                        f"got {scenario!r}")
    return scenario
