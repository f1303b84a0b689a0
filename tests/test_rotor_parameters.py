"""Rotor geometry and lift-curve slope as model parameters (issue 13 item 8, issue 16 item 5).

A rotor's radius, constant chord, linear twist rate and airfoil lift slope may name a parameter; the
model then carries them as graph symbols. Evidence: (1) the model with the four as parameters, at
parameter values away from their defaults, gives the same state derivative (to round-off) at a random
state as a model with those numbers written into the description, for every rotor load type (disc
quadrature with uniform and Pitt-Peters inflow, closed-form disc with flapping, blade with uniform
and BEMT inflow, coaxial pair); (2) changing the lift-slope parameter changes the hover thrust as
blade-element/momentum theory predicts, from the hover solution solved independently in the test;
(3) a name that is not a parameter is an error naming the field.
"""

from __future__ import annotations

import copy
import math
import re

import numpy as np
import pytest
from scipy.optimize import brentq

from rotorlab.errors import SpecError
from rotorlab.model import build_model
from rotorlab.spec.io import spec_from_dict
from rotorlab.spec.rotor import RotorPerformanceSpec

NUMBERS = {"a_lift": 5.0, "R_tip": 0.5, "c_blade": 0.04, "tw_rate": -0.1}      # the values compared at
DEFAULTS = {"a_lift": 5.7, "R_tip": 0.41, "c_blade": 0.05, "tw_rate": 0.0}     # the parameters' defaults
RHO, OMEGA, THETA = 1.2, 100.0, 0.12


def _rotor(rotation: int = 1) -> dict:
    return {"blades": 2, "radius": "R_tip", "root_cutout": 0.15, "chord": "c_blade", "twist": "tw_rate",
            "rotation": rotation, "airfoil": {"lift_slope": "a_lift", "cd0": 0.01, "cd2": 0.5}}


def _vehicle(symbolic: bool) -> dict:
    loads = [
        {"type": "rotor_disc", "name": "quad", "body": "body", "hub_point": [0.3, 0.0, -0.1], "rotor": _rotor(),
         "rotor_speed": OMEGA, "collective": THETA, "cyclic_cos": 0.02, "density": RHO, "radial_points": 4,
         "azimuth_points": 6},
        {"type": "rotor_disc", "name": "dynamic", "body": "body", "hub_point": [0.3, 0.3, -0.1], "rotor": _rotor(),
         "rotor_speed": OMEGA, "collective": THETA, "density": RHO, "inflow": "pitt_peters", "radial_points": 3,
         "azimuth_points": 4},
        {"type": "rotor_disc", "name": "closed", "body": "body", "hub_point": [-0.3, 0.0, -0.1], "rotor": _rotor(-1),
         "rotor_speed": OMEGA, "collective": THETA, "density": RHO, "integration": "closed_form",
         "flapping": {"stiffness": 5.0, "blade_inertia": 0.005, "iterations": 2}},
        {"type": "rotor_blade", "name": "blade", "body": "body", "root_point": [0.0, 0.2, 0.0], "rotor": _rotor(),
         "rotor_speed": OMEGA, "collective": THETA, "density": RHO, "radial_points": 4},
        {"type": "rotor_blade", "name": "bemt", "body": "body", "root_point": [0.0, -0.2, 0.0], "rotor": _rotor(),
         "rotor_speed": OMEGA, "collective": THETA, "density": RHO, "inflow": "bemt", "radial_points": 3},
        {"type": "rotor_coaxial", "body": "body", "hub_point": [0.0, -0.3, -0.1], "upper": _rotor(1),
         "lower": _rotor(-1), "spacing": 0.1, "rotor_speed": OMEGA, "collective_upper": THETA,
         "collective_lower": THETA, "density": RHO, "radial_points": 4, "azimuth_points": 6},
    ]
    if not symbolic:
        loads = _substitute(loads, NUMBERS)
    params = [{"name": n, "value": v} for n, v in DEFAULTS.items()] if symbolic else []
    return {"name": "rotor-parameters", "gravity": 9.81, "parameters": params,
            "bodies": [{"name": "body", "mass": 3.0, "inertia": {"ixx": 0.1, "iyy": 0.12, "izz": 0.2}}],
            "joints": [{"name": "base", "type": "free", "parent": "world", "child": "body"}], "loads": loads}


def _substitute(obj, values):
    if isinstance(obj, str) and obj in values:
        return values[obj]
    if isinstance(obj, dict):
        return {k: _substitute(v, values) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_substitute(v, values) for v in obj]
    return obj


@pytest.fixture(scope="module")
def models():
    return build_model(spec_from_dict(_vehicle(True))), build_model(spec_from_dict(_vehicle(False)))


def test_geometry_parameters_give_the_derivative_of_the_numbers_written_in(models):
    symbolic, numeric = models
    assert {"a_lift", "R_tip", "c_blade", "tw_rate"} <= set(symbolic.parameter_names)
    rng = np.random.default_rng(7)
    x = symbolic.make_state({"base.vx": 2.0, "base.vy": -1.0, "base.vz": 0.5, "base.wx": 0.3, "base.wy": -0.2,
                             "base.wz": 0.4, "base.roll": 0.1, "base.pitch": -0.05})
    x = x + 0.01 * rng.standard_normal(x.size)          # (the Pitt-Peters inflow states too)
    x = symbolic.normalize_state(x)
    p = symbolic.parameters(NUMBERS)
    f_sym = symbolic.state_derivative(0.0, x, p=p)
    f_num = numeric.state_derivative(0.0, x)
    np.testing.assert_allclose(f_sym, f_num, rtol=1e-11, atol=1e-11 * np.abs(f_num).max())
    # and the parameters do act: at the defaults the derivative differs clearly
    f_def = symbolic.state_derivative(0.0, x)
    assert np.abs(f_def - f_num).max() > 1e-3 * np.abs(f_num).max()


def _hover_thrust(a: float, R: float, c: float, theta: float, r0: float = 0.15) -> float:
    """Hover thrust of linear blade-element theory with uniform momentum inflow, solved here:
    C_T = (σa/2) [θ (1 − r_0³)/3 − λ (1 − r_0²)/2],  λ = sqrt(C_T/2),  σ = N_b c/(πR), N_b = 2."""
    sigma = 2 * c / (math.pi * R)

    def residual(lam):
        return 0.5 * sigma * a * (theta * (1 - r0**3) / 3 - lam * (1 - r0**2) / 2) - 2 * lam**2

    lam = brentq(residual, 1e-9, 1.0)
    return 2 * lam**2 * RHO * math.pi * R**2 * (OMEGA * R) ** 2


def test_hover_thrust_follows_the_lift_slope_parameter_as_blade_element_theory(models):
    symbolic, _ = models
    x = symbolic.make_state({})          # at rest: every rotor in hover
    r0 = 0.15
    shift = -0.1 * ((1 - r0**4) / 4 - 0.75 * (1 - r0**3) / 3) / ((1 - r0**3) / 3)
    for a in (4.5, 6.2):
        values = {**NUMBERS, "a_lift": a}
        y = symbolic.outputs(0.0, x, p=symbolic.parameters(values))
        # twist rate −0.1 changes θ(r) = θ_0 − 0.1 (r − 0.75): the thrust integral ∫θ r² dr gets
        # −0.1 ∫(r − 0.75) r² dr; fold it into an equivalent collective for the closed-form check
        r0 = 0.15
        shift = -0.1 * ((1 - r0**4) / 4 - 0.75 * (1 - r0**3) / 3) / ((1 - r0**3) / 3)
        expected = _hover_thrust(a, NUMBERS["R_tip"], NUMBERS["c_blade"], THETA + shift)
        # the closed form is the linear theory: round-off; the quadrature keeps the inflow angle in the
        # section's lift direction and the drag (terms of order φ², c_d φ): 0.05-0.17 % measured, within 0.5 %
        assert y["closed.thrust"] == pytest.approx(expected, rel=1e-9)
        assert y["quad.thrust"] == pytest.approx(expected, rel=5e-3)
    t1 = symbolic.outputs(0.0, x, p=symbolic.parameters({**NUMBERS, "a_lift": 4.5}))["closed.thrust"]
    t2 = symbolic.outputs(0.0, x, p=symbolic.parameters({**NUMBERS, "a_lift": 6.2}))["closed.thrust"]
    ratio = _hover_thrust(6.2, 0.5, 0.04, THETA + shift) / _hover_thrust(4.5, 0.5, 0.04, THETA + shift)
    assert t2 / t1 == pytest.approx(ratio, rel=1e-9)
    assert 1.0 < ratio < 6.2 / 4.5      # the inflow grows with the thrust: less than proportional to a


@pytest.mark.parametrize("field, path", [
    (("airfoil", "lift_slope"), "loads[0].rotor.airfoil.lift_slope"),
    (("radius",), "loads[0].rotor.radius"),
    (("chord",), "loads[0].rotor.chord"),
])
def test_an_unknown_parameter_name_names_the_field(field, path):
    data = _vehicle(True)
    data["loads"] = [copy.deepcopy(data["loads"][0])]
    target = data["loads"][0]["rotor"]
    for key in field[:-1]:
        target = target[key]
    target[field[-1]] = "not_declared"
    with pytest.raises(SpecError, match=re.escape(path) + ".*'not_declared'"):
        spec_from_dict(data)


def test_a_rotor_file_rejects_parameter_names_and_bad_numbers():
    base = {"name": "r", "rotor_speed_rpm": 1000.0,
            "rotor": {"blades": 2, "radius": 0.5, "chord": 0.04, "airfoil": {"lift_slope": 5.7}}}
    bad = copy.deepcopy(base)
    bad["rotor"]["airfoil"]["lift_slope"] = "a_lift"
    with pytest.raises(ValueError, match=r"rotor\.airfoil\.lift_slope: 'a_lift' names a parameter"):
        RotorPerformanceSpec.model_validate(bad)
    for key, value in (("radius", -0.5), ("chord", 0.0)):
        bad = copy.deepcopy(base)
        bad["rotor"][key] = value
        with pytest.raises(ValueError, match=rf"{key} must be > 0"):
            RotorPerformanceSpec.model_validate(bad)
    bad = copy.deepcopy(base)
    bad["rotor"]["airfoil"]["lift_slope"] = -1.0
    with pytest.raises(ValueError, match="lift_slope must be > 0"):
        RotorPerformanceSpec.model_validate(bad)
