"""The standard X quadrotor preset and its propeller load (thrust k_f ω², drag torque k_m ω²):
hover trim against the closed form, and the body accelerations of a differential speed command
written out from the rotor layout (rotors 1, 3 clockwise seen from above, 2, 4 counterclockwise)."""

from __future__ import annotations

import math

import numpy as np
import pytest

import rotorlab
from rotorlab.analysis.trim_solver import TrimTarget, trim
from rotorlab.errors import SpecError
from rotorlab.spec import spec_from_dict


@pytest.fixture(scope="module")
def quad():
    return rotorlab.load("x-quadrotor")


def _values(model):
    return dict(zip(model.parameter_names, model.parameters()))


def test_hover_trim_is_the_closed_form_rotor_speed(quad):
    p = _values(quad)
    res = trim(quad, TrimTarget(), u_guess=np.full(4, 1500.0))
    omega = math.sqrt(p["mass"] * p["g"] / (4 * p["k_f"]))       # 4 k_f ω² = m g
    assert res.success
    for k in range(1, 5):
        assert res.values[f"w{k}"] == pytest.approx(omega, rel=1e-9)
    assert abs(res.values["base.roll"]) < 1e-9 and abs(res.values["base.pitch"]) < 1e-9
    # the preset's default inputs are that hover speed (to its 8 digits)
    np.testing.assert_allclose(quad.default_input(), omega, rtol=1e-7)


def test_differential_speeds_give_the_rigid_body_accelerations(quad):
    p = _values(quad)
    d = 0.043 / math.sqrt(2)                                       # hub offsets along x and y [m]
    w = np.array([1900.0, 1700.0, 1850.0, 1650.0])                 # w1..w4 [rad/s]
    x = quad.default_state()                                       # level, at rest
    xdot = dict(zip(quad.state_names, quad.state_derivative(0.0, x, w)))
    T = p["k_f"] * w ** 2                                          # thrust of each rotor, up (-z)
    Q = p["k_m"] * w ** 2
    # yaw: a clockwise rotor (1, 3, seen from above) drags the airframe counterclockwise, i.e.
    # negative yaw about z down; the counterclockwise ones (2, 4) positive
    assert xdot["base.wz"] == pytest.approx((-Q[0] + Q[1] - Q[2] + Q[3]) / p["Izz"], rel=1e-12)
    # roll about x forward: lift on the right (+y: rotors 2, 3) rolls left; M_x = -Σ y_i T_i
    y = np.array([-d, d, d, -d])
    xr = np.array([d, d, -d, -d])
    assert xdot["base.wx"] == pytest.approx(-(y @ T) / p["Ixx"], rel=1e-9)
    # pitch about y right: lift at the front (+x: rotors 1, 2) pitches nose up; M_y = Σ x_i T_i
    assert xdot["base.wy"] == pytest.approx((xr @ T) / p["Iyy"], rel=1e-9)
    assert xdot["base.vz"] == pytest.approx(p["g"] - T.sum() / p["mass"], rel=1e-12)
    # the load's output channels
    out = quad.outputs(0.0, x, w)
    assert out["rotor3.thrust"] == pytest.approx(T[2], rel=1e-12)
    assert out["rotor4.torque"] == pytest.approx(Q[3], rel=1e-12)


def test_a_propeller_off_the_centre_of_mass_pushes_and_twists():
    """One propeller at r = (0.1, 0, 0) m with the default axis (-z, up): T = k_f ω² up, the moment
    r × F = (0, 0.1 T, 0) (nose up), the drag torque -spin k_m ω² about -z, i.e. +k_m ω² about z."""
    doc = {"name": "one-prop", "gravity": 0.0, "bodies": [{"name": "b", "mass": 2.0, "inertia": [1.0, 2.0, 2.5]}],
           "joints": [{"name": "base", "type": "free", "parent": "world", "child": "b"}],
           "loads": [{"type": "propeller", "name": "r", "body": "b", "point": [0.1, 0, 0], "speed": 1000.0,
                      "thrust_coefficient": 1e-6, "torque_coefficient": 2e-8, "spin": 1}]}
    model = rotorlab.build_model(spec_from_dict(doc))
    xdot = dict(zip(model.state_names, model.state_derivative(0.0, model.default_state())))
    T, Q = 1e-6 * 1000.0 ** 2, 2e-8 * 1000.0 ** 2
    assert xdot["base.vz"] == pytest.approx(-T / 2.0, rel=1e-12)
    assert xdot["base.wy"] == pytest.approx(0.1 * T / 2.0, rel=1e-12)
    assert xdot["base.wz"] == pytest.approx(Q / 2.5, rel=1e-12)
    assert xdot["base.wx"] == 0.0


def test_propeller_bad_coefficient_is_a_clear_error():
    doc = {"name": "bad", "bodies": [{"name": "b", "mass": 1.0, "inertia": [1, 1, 1]}],
           "joints": [{"name": "base", "type": "free", "parent": "world", "child": "b"}],
           "loads": [{"type": "propeller", "body": "b", "point": [0, 0, 0], "speed": 100.0,
                      "thrust_coefficient": -1e-8, "spin": 1}]}
    with pytest.raises(SpecError, match="thrust_coefficient must be > 0"):
        spec_from_dict(doc)
    doc["loads"][0].update(thrust_coefficient=1e-8, spin=2)
    with pytest.raises(SpecError, match="spin"):
        spec_from_dict(doc)
