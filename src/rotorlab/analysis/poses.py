"""Body poses over a saved result, through the model's own kinematics graph (``functions['poses']``).

``p_WB_W`` is each body's centre of mass in the world (NED) frame [m], ``R_WB`` its rotation from
body to world axes; both are the expressions of the kinematic tree that the equations of motion use
(``rotorlab.mbd.tree``), evaluated at the result's states, inputs and parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from ..sim.result import Result

__all__ = ["BodyPoses", "body_poses", "frame_times", "check_result_model"]


@dataclass(frozen=True)
class BodyPoses:
    """Poses of every body at ``time`` (N,): ``positions`` (N, nb, 3) [m], ``rotations`` (N, nb, 3, 3)."""

    time: np.ndarray
    bodies: list[str]
    positions: np.ndarray
    rotations: np.ndarray


def check_result_model(model, result: Result) -> None:
    """Raise SpecError unless ``result`` was written by ``model`` (same name, description hash, states)."""
    name = result.metadata.get("model")
    digest = result.metadata.get("spec_hash")
    if name != model.name or (digest is not None and digest != model.spec_hash):
        raise SpecError(f"the result is from model {name!r} ({str(digest)[:12]}), not {model.name!r} "
                        f"({model.spec_hash[:12]}); give the vehicle that wrote it")
    missing = [n for n in model.state_names if n not in result]
    if missing:
        raise SpecError(f"result lacks the states {', '.join(missing[:3])} of model {model.name!r}")


def frame_times(time: np.ndarray, fps: float, speed: float = 1.0) -> np.ndarray:
    """Indices of the samples shown at ``fps`` frames per second of wall time when the motion plays
    ``speed`` times faster than real time: one sample per frame (nearest), the first and last kept;
    every sample when the result has fewer samples than frames."""
    if fps <= 0 or speed <= 0:
        raise SpecError(f"fps and speed must be > 0, got fps={fps}, speed={speed}")
    time = np.asarray(time, float)
    if time.size < 2:
        return np.arange(time.size)
    n = int(np.floor((time[-1] - time[0]) / speed * fps)) + 1
    if n >= time.size:               # more frames than samples: every sample is a frame
        return np.arange(time.size)
    wanted = time[0] + np.arange(n) * speed / fps
    idx = np.clip(np.searchsorted(time, wanted), 0, time.size - 1)
    left = np.clip(idx - 1, 0, time.size - 1)
    idx = np.where(np.abs(time[left] - wanted) <= np.abs(time[idx] - wanted), left, idx)
    idx = np.unique(np.append(idx, time.size - 1))
    return idx


def body_poses(model, result: Result, indices: np.ndarray | None = None) -> BodyPoses:
    """Poses of all bodies of ``model`` at the result's samples ``indices`` (default: all)."""
    check_result_model(model, result)
    idx = np.arange(len(result)) if indices is None else np.asarray(indices, int)
    X = np.column_stack([result[n][idx] for n in model.state_names])
    U = np.column_stack([result[f"input.{n}"][idx] if f"input.{n}" in result
                         else np.full(idx.size, model.default_input()[k])
                         for k, n in enumerate(model.input_names)]) if model.nu else np.zeros((idx.size, 0))
    params = result.metadata.get("parameters", {})
    p = model.parameters({k: v for k, v in params.items() if k in model.parameter_names})
    t = result.time[idx]
    fn = model.functions["poses"].map(max(idx.size, 1))
    if idx.size == 0:
        raw = np.zeros((0, 12 * len(model.body_names)))
    else:
        raw = np.asarray(fn(t[None, :], X.T, U.T, np.tile(np.asarray(p, float)[:, None], (1, idx.size)))).T
    nb = len(model.body_names)
    raw = raw.reshape(idx.size, nb, 12)
    return BodyPoses(t, list(model.body_names), raw[:, :, :3].copy(), raw[:, :, 3:].reshape(idx.size, nb, 3, 3).transpose(0, 1, 3, 2))
