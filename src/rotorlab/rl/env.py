"""One vehicle as a Gymnasium environment."""

from __future__ import annotations

import gymnasium as gym
import numpy as np

from .setup import EnvSetup

__all__ = ["RotorlabEnv"]


class RotorlabEnv(gym.Env):
    """A rotorlab model as a Gymnasium environment.

    Parameters
    ----------
    model_or_preset : Model, preset name, vehicle file or VehicleSpec
    dt : float
        Control period [s]: one ``step`` holds the action for ``dt`` (zero-order hold).
    sim_dt : float, optional
        Plant step [s] (default: the description's ``simulation.dt``); the plant takes
        ``ceil(dt / sim_dt)`` equal steps of the compiled fixed-step scheme ``method`` per action.
    method : {'rk4', 'rk8'}
    actions : list of str, optional
        The inputs the agent sets (default: every input except those driving prescribed joint motions,
        e.g. a blade-resolved rotor's speed); the others are held at the start point's values.
    action_bounds : mapping input -> (low, high), optional
        Physical range [SI] of each action (default: the input's ``bounds`` in the vehicle file, else
        the start value ± max(0.25 |u|, 0.1)).
    normalize_actions : bool
        True (default): actions in [-1, 1], mapped linearly onto the ranges; False: actions in SI units.
    clip_actions : bool
        True (default): an action outside the space is clipped; False: it is an error.
    initial_state : 'trim', 'default', a state, or an operating point / trim result
        The nominal start: the hover trim (:func:`rotorlab.analysis.trim`, with the actions free; its
        inputs are the held values), the description's initial state and default inputs, or the point
        given. The trim is solved once, at the nominal parameters.
    initial_noise : mapping state -> distribution, optional
        Seeded perturbations added to the start at every reset: state names or a free joint's
        ``.roll/.pitch/.yaw`` [rad] -> ``('normal', mean, sd)``, ``('uniform', low, high)``, ... (the
        kinds of :func:`rotorlab.sim.monte_carlo`) or a function (rng, n) -> values.
    randomize : mapping parameter -> distribution, optional
        Domain randomization: parameter values drawn at every reset (absolute values, same kinds).
        Parameters are inputs of the compiled graph: nothing is rebuilt.
    max_episode_time : float or None
        Truncation after this many seconds [s].
    state_bounds : mapping state -> (low, high), optional
        Termination when a state leaves its range (None for an open side).
    max_tilt : float, optional
        Termination when the first free joint's body z axis tilts more than this from the vertical [rad].
    max_state : float
        Termination (divergence) when a state is non-finite or beyond this magnitude.
    reward : HoverReward, TrackingReward or callable, optional
        Default :class:`~rotorlab.rl.HoverReward` () for a vehicle with a free joint, else 0 every
        step; or a function ``(t, x, u) -> float`` of the state and the physical inputs after the step.
    attitude : {'quaternion', 'rotation'}
        Quaternions observed with the sign q_w ≥ 0, or as the 9 entries of R_WB (row-major).
    dtype : numpy dtype of observations and actions (default float64).
    compiled : bool, optional
        As ``simulate``: None native code when a compiler works, False the CasADi VM.

    Notes
    -----
    The observation is the state (in ``metadata['observation_names']`` order, units in
    ``metadata['observation_units']``), followed by the reward's extra channels (tracking errors).
    ``reset`` options: ``parameters`` (mapping, over the drawn values) and ``state`` (mapping over the
    drawn start, or an array). ``info`` of ``reset`` holds the episode's ``parameters``
    (randomized ones), of ``step`` the ``time`` and, when terminated, the reason (``termination``).
    """

    metadata = {"render_modes": []}

    def __init__(self, model_or_preset="intermeshing-quadrotor-disc", **options):
        self.setup = setup = EnvSetup(model_or_preset, **options)
        self.model = setup.model
        self.metadata = {**type(self).metadata, **setup.metadata()}
        self.observation_space = setup.observation_space
        self.action_space = setup.action_space
        self._stepper = setup.stepper(1)
        self._x = setup.x_start.copy()
        self._p = setup.p_nominal.copy()
        self._t = 0.0
        self._steps = 0

    @property
    def state(self) -> np.ndarray:
        """The full state x (nx, float64, model order) of the vehicle now."""
        return self._x.copy()

    @property
    def parameters(self) -> np.ndarray:
        """The parameter vector p (np) of this episode."""
        return self._p.copy()

    @property
    def time(self) -> float:
        """Time since the episode's start [s]."""
        return self._t

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self._x, self._p = self.setup.draw(self.np_random, options)
        self._t, self._steps = 0.0, 0
        info = {"parameters": {n: float(self._p[self.model.parameter_names.index(n)])
                               for n in self.setup._randomized}}
        return self.setup.observe(self._t, self._x[None])[0], info

    def step(self, action):
        s = self.setup
        U, A = s.inputs(action)
        x_new = self._stepper(self._t, self._x[None], U, self._p[None])
        self._t = (self._steps + 1) * s.dt
        self._steps += 1
        reason = s.check(self._t, x_new)[0]
        alive = not reason.startswith("diverged")
        reward = float(s.rewards(self._t, x_new, A, U, np.array([alive]))[0])
        if alive:
            self._x = x_new[0]
        terminated = bool(reason)
        truncated = not terminated and s.max_steps is not None and self._steps >= s.max_steps
        info = {"time": self._t}
        if terminated:
            info["termination"] = reason
        return s.observe(self._t, self._x[None])[0], reward, terminated, truncated, info
