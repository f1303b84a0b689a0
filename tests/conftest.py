"""Shared fixtures: models are built once per session (CasADi graphs are immutable)."""

from __future__ import annotations

import os

import numpy as np
import pytest

import rotorlab

# keep compiled libraries of the test run inside the work tree (CI starts from a fresh clone)
os.environ.setdefault("ROTORLAB_CACHE", os.path.join(os.path.dirname(__file__), "..", ".rotorlab_cache"))
# tests run short simulations: gcc's time, not the generated code's speed, is what a fresh clone waits for
# (rotorlab.sim.compiled.optimisation_flags; the speed build is what users and benchmarks get)
os.environ.setdefault("ROTORLAB_OPTIMIZE", "compile-time")


@pytest.fixture(scope="session")
def free_body():
    return rotorlab.load("free-rigid-body")


@pytest.fixture(scope="session")
def double_pendulum():
    return rotorlab.load("spherical-double-pendulum")


@pytest.fixture(scope="session")
def rotor_demo():
    return rotorlab.load("flapping-rotor-demo")


@pytest.fixture(scope="session")
def chromium():
    """Headless Chromium for tests of the HTML pages (tests/browser.py): installed with apt-get when
    missing and possible (root), else the test is skipped with the reason."""
    import browser
    path = browser.find_chromium()
    if path is None:
        pytest.skip(f"browser test not run: {browser.MISSING_REASON}")
    return path


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)


def random_state(model, rng, angle=0.5, rate=3.0, speed=5.0):
    """A random state: joint angles ±angle, rates ±rate, linear velocities ±speed, random unit quaternions."""
    x = model.default_state()
    for k, (name, unit) in enumerate(zip(model.state_names, model.state_units)):
        if name.endswith((".qw", ".qx", ".qy", ".qz")):
            continue
        if unit == "rad":
            x[k] = rng.uniform(-angle, angle)
        elif unit == "rad/s":
            x[k] = rng.uniform(-rate, rate)
        elif unit in ("m/s",):
            x[k] = rng.uniform(-speed, speed)
        elif unit == "m":
            x[k] = rng.uniform(-speed, speed)
    for _joint, _child, qi in model._free_joints:
        quat = rng.standard_normal(4)
        x[qi + 3: qi + 7] = quat / np.linalg.norm(quat)
    return x


def pytest_collection_modifyitems(config, items):
    """With ``--dist loadgroup`` (``make test``): the tests of one file run in one worker, so their
    module and session fixtures are built once, as with ``--dist loadfile``; the docs examples,
    independent scripts and the longest file, are left ungrouped so that each goes to whichever
    worker is free (one worker running all of them was the suite's long pole)."""
    for item in items:
        if item.path.name != "test_docs_examples.py":
            item.add_marker(pytest.mark.xdist_group(str(item.path.relative_to(config.rootpath))))
