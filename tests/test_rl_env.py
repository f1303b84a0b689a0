"""Learning environments (rotorlab.rl): Gymnasium's own checker, seeding, the plant step against
``simulate``, the vector environment against Gymnasium's SyncVectorEnv of single ones, domain
randomization against the analytic free-fall acceleration, the reward formulas by hand, bad input.

All on the CasADi VM (compiled=False): no gcc in the test run.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

gym = pytest.importorskip("gymnasium", reason="rotorlab.rl needs Gymnasium (the 'rl' or 'test' extra)")

import rotorlab  # noqa: E402
from rotorlab.analysis import TrimTarget, trim  # noqa: E402
from rotorlab.errors import DimensionError, SpecError  # noqa: E402
from rotorlab.rl import HoverReward, RotorlabEnv, RotorlabVectorEnv, TrackingReward  # noqa: E402
from rotorlab.spec import spec_from_dict  # noqa: E402

PRESET = "intermeshing-quadrotor-disc"
BOUNDS = {"rotor_speed": (170.0, 210.0), "aileron": (-0.05, 0.05), "elevator": (-0.05, 0.05),
          "rudder": (-0.05, 0.05), "pitch": (-0.04, 0.06)}


@pytest.fixture(scope="module")
def quad():
    return rotorlab.load(PRESET)


@pytest.fixture(scope="module")
def hover(quad):
    return trim(quad, TrimTarget())


def _check_env_quietly(env):
    """gymnasium's check_env; any warning other than the unbounded observation space fails."""
    from gymnasium.utils.env_checker import check_env
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env, skip_render_check=True)
    other = [str(w.message) for w in caught if "infinity" not in str(w.message)]
    assert other == []


def test_gymnasium_env_checker_passes_on_two_presets(quad, rotor_demo):
    env = RotorlabEnv(quad, compiled=False, initial_noise={"base.z": ("normal", 0.0, 0.1)},
                      randomize={"mass": ("uniform", 6.0, 7.0)})
    # the hover trim frees every input: the start is an equilibrium of the nominal vehicle
    assert np.max(np.abs(quad.state_derivative(0.0, env.setup.x_start, env.setup.u_hold))) < 1e-9
    _check_env_quietly(env)
    flap = RotorlabEnv(rotor_demo, compiled=False)
    assert flap.metadata["action_names"] == ["theta_0"]          # rotor speed and acceleration drive the shaft
    assert flap.metadata["observation_units"][flap.metadata["observation_names"].index("flap1.angle_rate")] == "rad/s"
    _check_env_quietly(flap)


def test_same_seed_same_episode_other_seed_other_start(quad, hover):
    kw = dict(compiled=False, initial_state=hover, initial_noise={"base.x": ("normal", 0.0, 0.2),
              "base.pitch": ("normal", 0.0, 0.05)}, randomize={"Ixx": ("uniform", 0.1, 0.13)})
    a, b = RotorlabEnv(quad, **kw), RotorlabEnv(quad, **kw)
    actions = np.random.default_rng(4).uniform(-1, 1, (4, 5))
    runs = []
    for env in (a, b):
        obs, info = env.reset(seed=11)
        runs.append([obs, info["parameters"]["Ixx"]] + [env.step(u)[0] for u in actions])
    for x, y in zip(*runs):
        np.testing.assert_array_equal(x, y)
    other, info = b.reset(seed=12)
    assert not np.allclose(other, runs[0][0]) and info["parameters"]["Ixx"] != runs[0][1]


def test_one_step_is_simulate_over_dt_with_the_input_held(quad, hover):
    """The plant between two actions, against rotorlab.simulate (its own input schedule, the chunked
    fixed-step loop) from the same state and parameters; the physical input computed here from the
    documented linear map of [-1, 1] onto the bounds."""
    env = RotorlabEnv(quad, compiled=False, initial_state=hover, dt=0.02, sim_dt=0.004, action_bounds=BOUNDS,
                      initial_noise={"base.roll": ("normal", 0.0, 0.1), "base.vx": ("normal", 0.0, 0.5)},
                      randomize={"mass": ("uniform", 6.0, 7.0)})
    env.reset(seed=3)
    x, p = env.state, env.parameters
    for k, a in enumerate(([0.3, -0.5, 0.2, 0.1, -0.4], [-0.8, 0.6, 0.0, -0.2, 0.9])):
        u = np.array([(lo + hi) / 2 + (hi - lo) / 2 * ak for (lo, hi), ak in zip(BOUNDS.values(), a)])
        ref = quad.simulate(0.02, dt=0.004, x0=x, inputs=u, p=p, t0=0.02 * k, compiled=False)
        assert ref.metadata["dt"] == pytest.approx(0.004)
        env.step(np.array(a))
        expected = np.array([ref[n][-1] for n in quad.state_names])
        assert np.max(np.abs(env.state - expected)) <= 1e-12
        x = expected


@pytest.mark.parametrize("mode", ["NextStep", "SameStep"])
def test_vector_env_is_n_single_envs(quad, hover, mode):
    """RotorlabVectorEnv (one batched graph) against Gymnasium's SyncVectorEnv of RotorlabEnv copies,
    with episodes ending at different steps (a tight vertical-speed bound, a short time limit), so the
    autoreset of Gymnasium's mode is exercised."""
    kw = dict(compiled=False, initial_state=hover, initial_noise={"base.vz": ("uniform", -0.4, 0.4)},
              randomize={"mass": ("uniform", 5.5, 7.5)}, state_bounds={"base.vz": (-0.5, 0.5)},
              max_episode_time=0.16)
    n = 3
    vec = RotorlabVectorEnv(n, quad, autoreset_mode=mode, **kw)
    ref = gym.vector.SyncVectorEnv([lambda: RotorlabEnv(quad, **kw) for _ in range(n)], autoreset_mode=mode)
    assert vec.metadata["autoreset_mode"].value == mode
    o1, _ = vec.reset(seed=7)
    o2, _ = ref.reset(seed=7)
    np.testing.assert_allclose(o1, o2, rtol=0, atol=1e-12)
    actions = np.random.default_rng(1).uniform(-1, 1, (14, n, 5))
    ended, first_end, terminated = np.zeros(n, dtype=int), np.full(n, -1), False
    for k, a in enumerate(actions):
        r1, r2 = vec.step(a), ref.step(a)
        for x, y in zip(r1[:4], r2[:4]):
            np.testing.assert_allclose(x, y, rtol=0, atol=1e-12)
        if mode == "SameStep" and r1[2].any() | r1[3].any():
            np.testing.assert_allclose(r1[4]["final_obs"][r1[4]["_final_obs"]],
                                       np.stack(r2[4]["final_obs"][r2[4]["_final_obs"]]), rtol=0, atol=1e-12)
        ended += r1[2] | r1[3]
        first_end[(first_end < 0) & (r1[2] | r1[3])] = k
        terminated |= r1[2].any()
    assert ended.min() >= 1 and terminated and len(set(first_end)) > 1     # every vehicle restarted, not in step
    np.testing.assert_allclose(vec.parameters, np.stack([e.parameters for e in ref.envs]), rtol=0, atol=0)


def test_disabled_autoreset_leaves_the_resets_to_the_caller(quad, hover):
    vec = RotorlabVectorEnv(2, quad, compiled=False, initial_state=hover, autoreset_mode="Disabled",
                            max_episode_time=0.04)
    start, _ = vec.reset(seed=0)
    zero = np.zeros((2, 5))
    assert not vec.step(zero)[3].any()
    last, _, _, truncated, _ = vec.step(zero)
    assert truncated.all()                                                  # two steps of 0.02 s
    with pytest.raises(SpecError, match=r"vehicles \[0, 1\] finished"):
        vec.step(zero)
    obs, _ = vec.reset(options={"reset_mask": np.array([True, False])})
    np.testing.assert_array_equal(obs[0], start[0])                        # no noise: the same start
    np.testing.assert_array_equal(obs[1], last[1])                         # left as it ended
    with pytest.raises(SpecError, match=r"vehicles \[1\] finished"):
        vec.step(zero)


def test_domain_randomization_changes_the_dynamics_by_the_analytic_amount(quad, hover):
    """With the hover inputs held and the mass m drawn, the rotors still give the trim's thrust m0 g
    upward: the vehicle sinks with a = g (1 - m0/m), Δz = a dt² / 2 over the first step (NED, z down)."""
    g, m0 = quad.workspace.p[quad.parameter_names.index("g")], quad.workspace.p[quad.parameter_names.index("mass")]
    env = RotorlabEnv(quad, compiled=False, initial_state=hover, dt=0.002, sim_dt=0.002,
                      randomize={"mass": ("uniform", 5.0, 9.0)})
    a_trim = np.zeros(5)                                    # default ranges are centred on the trim inputs
    masses, sinks = [], []
    for seed in (1, 2, 3):
        _, info = env.reset(seed=seed)
        z0 = env.state[2]
        env.step(a_trim)
        m = info["parameters"]["mass"]
        expected = 0.5 * g * (1 - m0 / m) * 0.002**2
        assert env.state[2] - z0 == pytest.approx(expected, rel=1e-3)
        masses.append(m)
        sinks.append(env.state[2] - z0)
    assert len(set(masses)) == 3 and np.argmax(masses) == np.argmax(sinks)
    env.reset(seed=1, options={"parameters": {"mass": m0}})
    z0 = env.state[2]
    env.step(a_trim)
    assert abs(env.state[2] - z0) < 1e-15                  # the nominal vehicle hovers


def test_episodes_end_when_free_fall_reaches_the_bounds(free_body):
    """A body released at rest without rotation falls with vz = g t (RK4 is exact for it): the
    divergence bound |x| <= 2 ends the episode at the first step with g t > 2, keeping the last state
    within it (reward 0); a bound vz <= 1 m/s ends it at the first step with g t > 1."""
    g, dt = free_body.workspace.p[0], 0.02
    still = {"state": {"base.wx": 0.0, "base.wy": 0.0, "base.wz": 0.0}}
    iz = free_body.state_names.index("base.vz")
    for options, limit in (({"max_state": 2.0}, 2.0), ({"state_bounds": {"base.vz": (None, 1.0)}}, 1.0)):
        env = RotorlabEnv(free_body, initial_state="default", compiled=False, dt=dt, reward=lambda t, x, u: 1.0,
                          max_episode_time=None, **options)
        env.reset(seed=0, options=still)
        k, terminated = 0, False
        while not terminated and k < 30:
            obs, reward, terminated, truncated, info = env.step(np.zeros(0))
            k += 1
        assert k == math.floor(limit / (g * dt)) + 1 and not truncated
        if "max_state" in options:
            assert reward == 0.0 and info["termination"].startswith("diverged")
            assert obs[iz] == pytest.approx(g * (k - 1) * dt, rel=1e-12)
        else:
            assert reward == 1.0 and info["termination"].startswith("state bound: base.vz")
            assert obs[iz] == pytest.approx(g * k * dt, rel=1e-12)


def test_reward_formulas_by_hand(quad, hover):
    p_start = hover.x[:3]
    a_trim = np.zeros(5)
    bound = HoverReward(position=2.0, attitude_weight=3.0, velocity=0.5, rate=0.25, action=0.1, target=tuple(p_start),
                        attitude=(1.0, 0.0, 0.0, 0.0)).bind(quad, hover.x, a_trim)
    # 0.3 m north of the target, rolled by 0.2 rad from the level target attitude, vy = 1 m/s, wz = 2 rad/s
    X = quad.make_state({"base.x": p_start[0] + 0.3, "base.y": p_start[1], "base.z": p_start[2], "base.roll": 0.2,
                         "base.vy": 1.0, "base.wz": 2.0})[None]
    A = np.array([[0.5, 0, 0, 0, 0]])
    expected = 1.0 - 2.0 * 0.09 - 3.0 * 0.2**2 - 0.5 * 1.0 - 0.25 * 4.0 - 0.1 * 0.25
    assert bound(0.0, X, A)[0] == pytest.approx(expected, rel=1e-9)
    # tracking a point moving north at 2 m/s: a vehicle at rest 0.3 m ahead of it, yawed by 90 deg
    p_start = hover.x[:3]
    track = TrackingReward(lambda t: p_start + np.array([2.0 * t, 0.0, 0.0]), velocity=0.5).bind(quad, hover.x, a_trim)
    Y = quad.make_state({"base.yaw": math.pi / 2, "base.x": p_start[0] + 0.3, "base.y": p_start[1],
                         "base.z": p_start[2], "base.vx": 2.0})[None]
    # body x is east after a 90 deg yaw: world velocity (0, 2, 0); reference velocity (2, 0, 0) (central difference)
    err = track.extra(0.0, Y)[0]
    np.testing.assert_allclose(err, [-0.3, 0.0, 0.0, 2.0, -2.0, 0.0], atol=1e-9)
    assert track(0.0, Y, a_trim[None])[0] == pytest.approx(1.0 - 0.09 - 0.5 * 8.0, rel=1e-9)
    env = RotorlabEnv(quad, compiled=False, initial_state=hover, attitude="rotation", max_episode_time=None)
    obs, _ = env.reset(seed=0, options={"state": {"base.roll": 0.3, "base.pitch": -0.2}})
    names = env.metadata["observation_names"]
    assert obs[names.index("base.R33")] == pytest.approx(math.cos(0.3) * math.cos(-0.2), rel=1e-12)


def test_registered_ids_make_single_and_vector_envs(rotor_demo):
    env = gym.make("rotorlab/Hover-v0", preset="flapping-rotor-demo", compiled=False)
    assert isinstance(env.unwrapped, RotorlabEnv) and env.unwrapped.model.name == "flapping-rotor-demo"
    vec = gym.make_vec("rotorlab/Hover-v0", num_envs=2, vectorization_mode="vector_entry_point",
                       preset="flapping-rotor-demo", compiled=False)
    assert isinstance(vec, RotorlabVectorEnv) and vec.observation_space.shape == (2, 22)
    obs, _ = vec.reset(seed=0)
    assert obs.shape == (2, 22) and np.all(obs[:, 3] >= 0)
    track = gym.make("rotorlab/Track-v0", preset="flapping-rotor-demo", compiled=False,
                     reference=lambda t: (1.0 + t, 0.0, -10.0))
    obs, _ = track.reset(seed=0)
    names = track.unwrapped.metadata["observation_names"]
    assert len(obs) == 28 and names[-6:] == [f"ref_error.{c}" for c in ("x", "y", "z", "vx", "vy", "vz")]
    x = track.unwrapped.state
    np.testing.assert_allclose(obs[-6:], [1.0 - x[0], -x[1], -10.0 - x[2], 1.0, 0.0, 0.0], atol=1e-9)
    _check_env_quietly(track.unwrapped)
    with pytest.raises(SpecError, match="reference="):
        gym.make("rotorlab/Track-v0", preset="flapping-rotor-demo")


def test_bad_input_gives_one_line_errors(quad, hover):
    cases = [
        (SpecError, "masss", lambda: RotorlabEnv(quad, initial_state=hover, randomize={"masss": ("normal", 6, 1)})),
        (SpecError, "no-such-vehicle", lambda: RotorlabEnv("no-such-vehicle")),
        (SpecError, "flaps", lambda: RotorlabEnv(quad, initial_state=hover, actions=["flaps"])),
        (SpecError, "'cauchy'", lambda: RotorlabEnv(quad, initial_state=hover, randomize={"mass": ("cauchy", 6, 1)})),
        (SpecError, "sim_dt", lambda: RotorlabEnv(quad, initial_state=hover, sim_dt=-1.0)),
        (SpecError, "max_tilt", lambda: RotorlabEnv(quad, initial_state=hover, max_tilt=-0.5)),
        (SpecError, "base.zz", lambda: RotorlabEnv(quad, initial_state=hover, state_bounds={"base.zz": (-1, 1)})),
        (SpecError, "autoreset_mode", lambda: RotorlabVectorEnv(2, quad, initial_state=hover, autoreset_mode="later")),
    ]
    env = RotorlabEnv(quad, compiled=False, initial_state=hover, clip_actions=False)
    env.reset(seed=0)
    cases += [(SpecError, r"action\[3\] \(rudder\) = 1.5 is outside", lambda: env.step(np.array([0, 0, 0, 1.5, 0]))),
              (DimensionError, "5 entries", lambda: env.step(np.zeros(3))),
              (SpecError, "free joint", lambda: RotorlabEnv("spherical-double-pendulum"))]
    for kind, text, call in cases:
        with pytest.raises(kind, match=text) as err:
            call()
        assert "\n" not in str(err.value)


def test_the_vehicle_files_input_bounds_are_the_default_action_space(quad, hover):
    """An input's ``bounds`` in the vehicle description is its actuator range: the action space's
    physical range where ``action_bounds`` names none (an explicit one still wins), and it leaves the
    spec hash (the equations) unchanged. The normalized action +1 holds the input at its upper bound."""
    data = quad.spec.model_dump(mode="json")
    for entry in data["inputs"]:
        if entry["name"] == "aileron":
            entry["bounds"] = [-0.08, 0.08]
    bounded = rotorlab.build_model(spec_from_dict(data))
    assert bounded.spec.spec_hash() == quad.spec.spec_hash()
    env = RotorlabEnv(bounded, compiled=False, initial_state=hover, actions=["aileron", "pitch"],
                      action_bounds={"pitch": (-0.04, 0.06)})
    assert env.metadata["action_low"] == [-0.08, -0.04] and env.metadata["action_high"] == [0.08, 0.06]
    U, _ = env.setup.inputs(np.array([[1.0, 0.0]]))
    assert U[0, bounded.input_names.index("aileron")] == pytest.approx(0.08, abs=1e-15)
    assert U[0, bounded.input_names.index("pitch")] == pytest.approx(0.01, abs=1e-15)
    data["inputs"][1]["bounds"] = [0.1, -0.1]
    with pytest.raises(SpecError, match=r"inputs\[1\]: bounds: need finite low < high"):
        spec_from_dict(data)
