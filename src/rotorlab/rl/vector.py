"""N vehicles as one Gymnasium vector environment, stepped together by the batched graph."""

from __future__ import annotations

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ..errors import SpecError
from .setup import EnvSetup

__all__ = ["RotorlabVectorEnv"]


class RotorlabVectorEnv(VectorEnv):
    """``num_envs`` copies of :class:`~rotorlab.rl.RotorlabEnv` (same options) whose plants advance
    together: one call of the model's RK step mapped over the batch
    (:func:`rotorlab.sim.batch.batch_chunk_function`) per control period.

    Every vehicle has its own random generator, seeded as Gymnasium's ``SyncVectorEnv`` seeds its
    copies (``reset(seed=s)``: vehicle i from s + i), so vehicle i follows exactly the trajectory of a
    single environment reset with seed s + i and given the same actions, its own parameters drawn
    by domain randomization included.

    ``autoreset_mode`` (Gymnasium's :class:`~gymnasium.vector.AutoresetMode`): ``NEXT_STEP`` (default)
    resets a finished vehicle at its next ``step`` (that step's action is ignored, reward 0),
    ``SAME_STEP`` resets it in the step that finished it (its last observation in
    ``info['final_obs']``, masked by ``info['_final_obs']``), ``DISABLED`` leaves resets to the caller
    (``reset(options={'reset_mask': mask})``). ``parallelization`` 'serial', 'thread' or 'openmp' is
    the CasADi map's (:func:`rotorlab.sim.simulate_batch`).
    """

    def __init__(self, num_envs: int, model_or_preset="intermeshing-quadrotor-disc", *,
                 autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP, parallelization: str = "serial",
                 **options):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise SpecError(f"num_envs must be a positive integer, got {num_envs!r}")
        try:
            mode = autoreset_mode if isinstance(autoreset_mode, AutoresetMode) else AutoresetMode(autoreset_mode)
        except ValueError:
            raise SpecError(f"autoreset_mode must be one of {', '.join(m.value for m in AutoresetMode)}, "
                            f"got {autoreset_mode!r}") from None
        self.num_envs = n = int(num_envs)
        self.setup = setup = EnvSetup(model_or_preset, **options)
        self.model = setup.model
        self.autoreset_mode = mode
        self.metadata = {**setup.metadata(), "autoreset_mode": mode}
        self.single_observation_space = setup.observation_space
        self.single_action_space = setup.action_space
        self.observation_space = batch_space(setup.observation_space, n)
        self.action_space = batch_space(setup.action_space, n)
        self._stepper = setup.stepper(n, parallelization)
        self._rngs = [seeding.np_random(None)[0] for _ in range(n)]
        self._X = np.tile(setup.x_start, (n, 1))
        self._P = np.tile(setup.p_nominal, (n, 1))
        self._steps = np.zeros(n, dtype=int)
        self._done = np.zeros(n, dtype=bool)

    @property
    def states(self) -> np.ndarray:
        """The full states (N, nx), float64, model order."""
        return self._X.copy()

    @property
    def parameters(self) -> np.ndarray:
        """The parameter vectors (N, np) of the vehicles' episodes."""
        return self._P.copy()

    def _reset_rows(self, rows, options=None):
        for i in rows:
            self._X[i], self._P[i] = self.setup.draw(self._rngs[i], options)
            self._steps[i] = 0
            self._done[i] = False

    def reset(self, *, seed=None, options=None):
        n = self.num_envs
        if seed is not None:
            seeds = [seed + i for i in range(n)] if isinstance(seed, (int, np.integer)) else list(seed)
            if len(seeds) != n:
                raise SpecError(f"reset: seed must be an int or {n} seeds (one per vehicle), got {len(seeds)}")
        else:
            seeds = [None] * n
        options = dict(options or {})
        mask = options.pop("reset_mask", None)
        if mask is None:
            mask = np.ones(n, dtype=bool)
        else:
            mask = np.asarray(mask)
            if mask.shape != (n,) or mask.dtype != np.bool_ or not mask.any():
                raise SpecError(f"reset_mask must be a boolean array of shape ({n},) with a True entry")
        rows = np.flatnonzero(mask)
        for i in rows:
            if seeds[i] is not None:
                self._rngs[i] = seeding.np_random(int(seeds[i]))[0]
        self._reset_rows(rows, options or None)
        return self.setup.observe(self._t(), self._X), {}

    def _t(self) -> np.ndarray:
        return self._steps * self.setup.dt

    def step(self, actions):
        s, n = self.setup, self.num_envs
        mode = self.autoreset_mode
        restart = self._done.copy()
        if mode == AutoresetMode.DISABLED and restart.any():
            raise SpecError(f"step: vehicles {np.flatnonzero(restart).tolist()} finished their episode; with "
                            f"autoreset_mode DISABLED reset them first (reset(options={{'reset_mask': ...}}))")
        U, A = s.inputs(np.asarray(actions).reshape(n, -1))
        X_new = self._stepper(self._t(), self._X, U, self._P)
        stepped = ~restart
        self._steps[stepped] += 1
        t = self._t()
        reasons = s.check(t, X_new)
        alive = np.array([not r.startswith("diverged") for r in reasons])
        rewards = s.rewards(t, X_new, A, U, alive)
        keep = stepped & alive
        self._X[keep] = X_new[keep]
        terminated = np.array([bool(r) for r in reasons]) & stepped
        truncated = ~terminated & stepped & (s.max_steps is not None) & (self._steps >= (s.max_steps or 0))
        rewards = np.where(stepped, rewards, 0.0)
        infos = {}
        if restart.any():                                   # NEXT_STEP: the finished vehicles start again
            self._reset_rows(np.flatnonzero(restart))
        obs = s.observe(self._t(), self._X)
        self._done = terminated | truncated
        if mode == AutoresetMode.SAME_STEP and self._done.any():
            rows = np.flatnonzero(self._done)
            infos["final_obs"] = np.where(self._done[:, None], obs, 0.0)
            infos["_final_obs"] = self._done.copy()
            self._reset_rows(rows)
            obs = s.observe(self._t(), self._X)
        return obs, rewards, terminated, truncated, infos
