"""Work units of a sweep: a chunk of points with the model as its description, evaluated on a worker."""

from __future__ import annotations

import json
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..errors import RotorlabError
from .metrics import _metric_values, _MetricEntry
from .points import STATUS_FAILED, STATUS_OK, SweepPoint

__all__ = ["worker_model"]


_MAX_ERROR = 4000          # characters of an error message kept per point


# ------------------------------------------------------------------------------------ workers
_MODELS: dict[str, Any] = {}


def worker_model(spec_hash: str, spec_json: str):
    """The model of a description in this process: built once from its canonical JSON, then cached by hash."""
    model = _MODELS.get(spec_hash)
    if model is None:
        from ..model import build_model
        from ..spec import spec_from_dict
        model = build_model(spec_from_dict(json.loads(spec_json)))
        if model.spec_hash != spec_hash:
            raise RotorlabError(f"the description rebuilt on this worker hashes to {model.spec_hash}, not "
                                f"{spec_hash}: is the same rotorlab version installed everywhere?")
        _MODELS[spec_hash] = model
    return model


@dataclass(frozen=True)
class _Task:
    """What a worker needs for a chunk of points (picklable; the model travels as its description)."""

    spec_hash: str
    spec_json: str
    scenario: Callable
    metrics: tuple[_MetricEntry, ...]
    kinds: tuple[tuple[str, str], ...]              # (axis name, parameter|input|state)
    points: tuple[tuple[int, tuple[int, ...], tuple[float, ...]], ...]   # (flat index, index, values)
    batch: int = 0                                   # > 0: run the points as one batch of this many vehicles


def _error_text(err: BaseException) -> str:
    text = f"{type(err).__name__}: {err}".strip()
    return text if len(text) <= _MAX_ERROR else text[:_MAX_ERROR] + " ..."


def _make_point(kinds, index, values) -> SweepPoint:
    groups = {"parameter": {}, "input": {}, "state": {}, "scenario": {}}
    named = {}
    for (name, kind), value in zip(kinds, values):
        groups[kind][name] = value
        named[name] = value
    return SweepPoint(tuple(index), named, groups["parameter"], groups["input"], groups["state"])


def _evaluate(model, scenario, metrics, kinds, index, values, outcome=None,
              wall: float = 0.0) -> tuple[str, str, dict[str, float], float]:
    """(status, error, metric values, wall time [s]) of one point; exceptions become a failed point.
    ``outcome``: the point's outcome already computed (a vehicle of a batch, ``wall`` its share)."""
    t0 = time.perf_counter() - wall
    point = _make_point(kinds, index, values)
    try:
        if outcome is None:
            outcome = scenario(model, point)
        success = getattr(outcome, "success", None)
        if success is not None and not bool(success):
            message = str(getattr(outcome, "message", "") or "the scenario reported failure")
            return STATUS_FAILED, message[:_MAX_ERROR], {}, time.perf_counter() - t0
        out: dict[str, float] = {}
        for entry in metrics:
            try:
                values = _metric_values(entry, entry.fn(outcome))
                twice = sorted(set(values) & set(out))
                if twice:
                    raise ValueError(f"outputs {', '.join(twice)} are also given by another metric")
                out.update(values)
            except Exception as err:     # noqa: BLE001 - any error of a user metric fails only this point
                return STATUS_FAILED, f"metric {entry.name}: {_error_text(err)}", {}, time.perf_counter() - t0
        return STATUS_OK, "", out, time.perf_counter() - t0
    except Exception as err:             # noqa: BLE001 - any error of a user scenario fails only this point
        return STATUS_FAILED, _error_text(err), {}, time.perf_counter() - t0


def _run_task(task: _Task) -> list[tuple[int, str, str, dict[str, float], float]]:
    """Worker entry point: evaluate a chunk of points."""
    model = worker_model(task.spec_hash, task.spec_json)
    if task.batch and len(task.points) > 1:
        t0 = time.perf_counter()
        try:
            outcomes = task.scenario.run_batch(model, [_make_point(task.kinds, index, values)
                                                       for _flat, index, values in task.points], task.batch)
        except Exception:                # noqa: BLE001 - e.g. one point's bad value: each point on its own
            outcomes = None
        if outcomes is not None:
            wall = (time.perf_counter() - t0) / len(task.points)
            return [(flat, *_evaluate(model, task.scenario, task.metrics, task.kinds, index, values, outcome, wall))
                    for (flat, index, values), outcome in zip(task.points, outcomes)]
    return [(flat, *_evaluate(model, task.scenario, task.metrics, task.kinds, index, values))
            for flat, index, values in task.points]
