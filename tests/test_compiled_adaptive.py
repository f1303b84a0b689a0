"""Compiled adaptive integration (method='dop853', 'cvodes') and events, against independent evidence:
scipy's DOP853 (same algorithm, separate code), closed-form free fall, the analytic overdamped
oscillator (a stiff problem) and energy conservation."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorlab
from rotorlab.errors import SpecError
from rotorlab.sim import Event
from rotorlab.spec.io import parse_spec

G = 9.80665


def test_dop853_equals_scipy_dop853(double_pendulum):
    m = double_pendulum
    kw = dict(x0=m.default_state(), rtol=1e-10, atol=1e-12, output_dt=0.01, compiled=False)
    ours = m.simulate(0.5, method="dop853", **kw)
    ref = m.simulate(0.5, method="adaptive", scheme="DOP853", **kw)
    assert ours.success and ref.success
    np.testing.assert_allclose(ours.time, ref.time, rtol=0, atol=1e-14)
    # same steps (same algorithm): the two agree to rounding, far below the tolerance
    assert np.abs(ours.states - ref.states).max() < 1e-10
    # and the conserved energy stays constant to the tolerance level
    e = ours["energy.total"]
    assert np.ptp(e) < 1e-8 * max(1.0, abs(e[0]))


def test_free_fall_ground_contact_event(free_body):
    m = free_body
    x0 = m.make_state({"base.z": -10.0})           # 10 m above the ground (NED, z down), at rest
    ground = Event(state="base.z", value=0.0, direction=+1, name="ground")
    half = Event(state="base.z", value=-5.0, direction=+1, terminal=False)
    r = m.simulate(5.0, x0=x0, method="dop853", rtol=1e-10, atol=1e-12, output_dt=0.1, events=[half, ground],
                   compiled=False)
    t_ground, t_half = math.sqrt(2 * 10 / G), math.sqrt(2 * 5 / G)    # z = z0 + g t^2 / 2
    fired = r.metadata["events"]
    assert [e["name"] for e in fired] == ["base.z = -5", "ground"]
    assert abs(fired[0]["time"] - t_half) < 1e-9
    assert abs(fired[1]["time"] - t_ground) < 1e-9
    assert r.success and abs(r.time[-1] - t_ground) < 1e-9
    assert abs(r["base.z"][-1]) < 1e-8                              # the last sample is on the ground
    assert r.time[-2] < r.time[-1] and np.all(np.diff(r.time) > 0)
    # samples between grid points are the closed form (dense output)
    np.testing.assert_allclose(r["base.z"][:-1], -10 + 0.5 * G * r.time[:-1] ** 2, atol=1e-9)


def test_falling_direction_filter(free_body):
    m = free_body
    x0 = m.make_state({"base.z": -10.0})
    rising_only = Event(state="base.z", value=0.0, direction=-1)   # z increases: a falling crossing never happens
    r = m.simulate(2.0, x0=x0, method="dop853", output_dt=0.1, events=rising_only, compiled=False)
    assert r.metadata["events"] == [] and abs(r.time[-1] - 2.0) < 1e-12


STIFF = """
name: stiff-oscillator
gravity: 0.0
bodies:
  - {name: slider, mass: 1.0, inertia: {ixx: 1.0, iyy: 1.0, izz: 1.0}}
joints:
  - name: track
    type: prismatic
    parent: world
    child: slider
    axis: x
    initial: 1.0
    spring: {stiffness: 100.0, damping: 10000.0}
"""


def test_cvodes_bdf_solves_a_stiff_problem():
    m = rotorlab.build_model(parse_spec(STIFF, "yaml"))
    # m s'' + c s' + k s = 0, s(0) = 1, s'(0) = 0: eigenvalues -0.01 and -1e4 (stiffness ratio 1e6)
    k, c = 100.0, 10000.0
    l1, l2 = np.roots([1.0, c, k])
    a = l2 / (l2 - l1)                                   # s = a e^{l1 t} + (1 - a) e^{l2 t}
    r = m.simulate(5.0, method="cvodes", rtol=1e-10, atol=1e-12, output_dt=0.5)
    s = a * np.exp(l1 * r.time) + (1 - a) * np.exp(l2 * r.time)
    assert r.success
    np.testing.assert_allclose(r["track.position"], s, atol=1e-8)
    # an implicit method is not limited by the fast eigenvalue: an explicit one needs |h λ| <~ 3.3
    # i.e. > 15,000 steps over 5 s
    assert r.metadata["n_steps"] < 2000


def test_cvodes_matches_scipy_on_the_pendulum(double_pendulum):
    m = double_pendulum
    kw = dict(x0=m.default_state(), rtol=1e-11, atol=1e-12, output_dt=0.05)
    ours = m.simulate(0.5, method="cvodes", scheme="BDF", **kw)
    ref = m.simulate(0.5, method="adaptive", **kw)
    assert np.abs(ours.states - ref.states).max() < 1e-7


def test_bad_options_are_clear_errors(free_body):
    with pytest.raises(SpecError, match="constant inputs only"):
        rotorlab.load("flapping-rotor-demo").simulate(0.1, method="dop853", inputs={"theta_0": lambda t: 0.01 * t},
                                                      compiled=False)
    with pytest.raises(SpecError, match="events need method 'rk4', 'rk8' or 'dop853'"):
        free_body.simulate(0.1, method="cvodes", events=Event(state="base.z"))
    with pytest.raises(SpecError, match="unknown state 'base.h'"):
        free_body.simulate(0.1, method="dop853", events=Event(state="base.h"), compiled=False)
    with pytest.raises(SpecError, match="scheme for method='cvodes'"):
        free_body.simulate(0.1, method="cvodes", scheme="Radau")
