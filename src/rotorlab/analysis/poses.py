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

__all__ = ["BodyPoses", "body_poses", "frame_states", "poses_at", "result_inputs", "frame_times", "check_result_model"]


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
    return poses_at(model, *frame_states(model, result, indices))


def frame_states(model, result: Result, indices: np.ndarray | None = None):
    """(t (N,), X (N, nx), U (N, nu), p) of ``result`` at the samples ``indices`` (default: all),
    after checking that the result is a run of ``model``."""
    check_result_model(model, result)
    idx = np.arange(len(result)) if indices is None else np.asarray(indices, int)
    X = np.column_stack([result[n][idx] for n in model.state_names]) if idx.size else np.zeros((0, model.nx))
    U = result_inputs(model, result, idx)
    params = result.metadata.get("parameters", {})
    p = model.parameters({k: v for k, v in params.items() if k in model.parameter_names})
    return result.time[idx], X, U, p


def result_inputs(model, result: Result, idx: np.ndarray) -> np.ndarray:
    """The inputs (len(idx), nu) at the samples ``idx``: the stored ``input.*`` channels, else the
    model's default input."""
    if not model.nu:
        return np.zeros((len(idx), 0))
    return np.column_stack([result[f"input.{n}"][idx] if f"input.{n}" in result
                            else np.full(len(idx), model.default_input()[k])
                            for k, n in enumerate(model.input_names)])


def poses_at(model, t: np.ndarray, X: np.ndarray, U: np.ndarray, p) -> BodyPoses:
    """Poses of all bodies at times ``t`` (N,), states ``X`` (N, nx), inputs ``U`` (N, nu) and the
    parameter vector ``p``, through the model's ``poses`` function."""
    t = np.asarray(t, float)
    n = t.size
    nb = len(model.body_names)
    if n == 0:
        raw = np.zeros((0, 12 * nb))
    else:
        fn = model.functions["poses"].map(n)
        U = np.asarray(U, float).reshape(n, model.nu)
        raw = np.asarray(fn(t[None, :], np.asarray(X, float).T, U.T,
                            np.tile(np.asarray(p, float).reshape(-1, 1), (1, n)))).T
    raw = raw.reshape(n, nb, 12)
    return BodyPoses(t, list(model.body_names), raw[:, :, :3].copy(),
                     raw[:, :, 3:].reshape(n, nb, 3, 3).transpose(0, 1, 3, 2))
