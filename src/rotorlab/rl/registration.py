"""Gymnasium ids of rotorlab's environments: ``gymnasium.make("rotorlab/Hover-v0", preset=...)``.

``rotorlab/Hover-v0``: :class:`~rotorlab.rl.RotorlabEnv` with :class:`~rotorlab.rl.HoverReward`
(default preset intermeshing-quadrotor-disc, 50 Hz control, 10 s episodes, ending beyond 2 m from
the hover point or past 60° of tilt). ``rotorlab/Track-v0``: the same with a
:class:`~rotorlab.rl.TrackingReward` (pass ``reference=``, a function t -> position). Both take
every option of :class:`~rotorlab.rl.RotorlabEnv` as keyword arguments; ``gymnasium.make_vec(...,
vectorization_mode="vector_entry_point")`` gives :class:`~rotorlab.rl.RotorlabVectorEnv`.
"""

from __future__ import annotations

import math

import gymnasium as gym

__all__ = ["register_envs", "make_hover", "make_tracking", "make_hover_vector", "make_tracking_vector", "ENV_IDS"]

ENV_IDS = ("rotorlab/Hover-v0", "rotorlab/Track-v0")
_HOVER = {"dt": 0.02, "max_episode_time": 10.0, "max_tilt": math.pi / 3}


def _hover_options(preset, max_distance, options):
    from .rewards import HoverReward
    options.setdefault("reward", HoverReward(max_distance=max_distance))
    return preset, {**_HOVER, **options}


def _tracking_options(preset, reference, max_distance, options):
    from ..errors import SpecError
    from .rewards import TrackingReward
    if reference is None and "reward" not in options:
        raise SpecError("rotorlab/Track-v0 needs reference= (a function t -> (x, y, z) [m, NED]) or reward=")
    if "reward" not in options:
        options["reward"] = TrackingReward(reference, max_distance=max_distance)
    return preset, {**_HOVER, **options}


def make_hover(preset: str = "intermeshing-quadrotor-disc", max_distance: float | None = 2.0, **options):
    from .env import RotorlabEnv
    preset, options = _hover_options(preset, max_distance, options)
    return RotorlabEnv(preset, **options)


def make_tracking(preset: str = "intermeshing-quadrotor-disc", reference=None, max_distance: float | None = 5.0,
                  **options):
    from .env import RotorlabEnv
    preset, options = _tracking_options(preset, reference, max_distance, options)
    return RotorlabEnv(preset, **options)


def make_hover_vector(num_envs: int, preset: str = "intermeshing-quadrotor-disc", max_distance: float | None = 2.0,
                      **options):
    from .vector import RotorlabVectorEnv
    preset, options = _hover_options(preset, max_distance, options)
    return RotorlabVectorEnv(num_envs, preset, **options)


def make_tracking_vector(num_envs: int, preset: str = "intermeshing-quadrotor-disc", reference=None,
                         max_distance: float | None = 5.0, **options):
    from .vector import RotorlabVectorEnv
    preset, options = _tracking_options(preset, reference, max_distance, options)
    return RotorlabVectorEnv(num_envs, preset, **options)


def register_envs() -> None:
    """Register ``rotorlab/Hover-v0`` and ``rotorlab/Track-v0`` (done on ``import rotorlab.rl``)."""
    here = __name__
    for env_id, single, vector in (("rotorlab/Hover-v0", "make_hover", "make_hover_vector"),
                                   ("rotorlab/Track-v0", "make_tracking", "make_tracking_vector")):
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=f"{here}:{single}", vector_entry_point=f"{here}:{vector}",
                         disable_env_checker=False)
