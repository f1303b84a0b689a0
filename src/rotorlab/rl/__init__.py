"""Learning environments (optional extra ``rotorlab[rl]``): Gymnasium environments for any vehicle.

:class:`RotorlabEnv` is one vehicle, :class:`RotorlabVectorEnv` N of them stepped together through
the batched graph (:func:`rotorlab.sim.batch.batch_chunk_function`). Observations are the model's
states, actions its inputs (normalized to [-1, 1] or in SI units), the plant is integrated between
actions by the model's compiled fixed-step Runge-Kutta step, episodes start at the hover trim with
seeded perturbations and domain randomization of any parameter. Rewards: :class:`HoverReward`,
:class:`TrackingReward`. Registered ids: ``rotorlab/Hover-v0``, ``rotorlab/Track-v0``
(docs/rl.md). Gymnasium is imported only in this package.
"""

from __future__ import annotations

try:
    import gymnasium  # noqa: F401
except ImportError as err:  # pragma: no cover - depends on the environment
    raise ImportError("rotorlab.rl needs Gymnasium: pip install 'rotorlab[rl]' (or pip install gymnasium)") from err

from .env import RotorlabEnv
from .registration import register_envs
from .rewards import HoverReward, TrackingReward
from .vector import RotorlabVectorEnv

__all__ = ["RotorlabEnv", "RotorlabVectorEnv", "HoverReward", "TrackingReward", "register_envs"]

register_envs()
