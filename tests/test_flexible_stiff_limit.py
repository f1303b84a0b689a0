"""The stiff limit of a flexible vehicle (issue 15, item 5), on a reduced XSF: the central body
with one XSF arm (motor as tip mass), tumbling under gravity. With EI × s the arm's quasi-static
deflection under the centrifugal and gravity loads scales as 1/s, and so does the change of the
inertia it causes: the rigid coordinates tend to the rigid twin's at first order in 1/s.
Integrated with CVODES BDF (the exact graph Jacobian), which steps over the stiff arm modes
(65 Hz × √s, up to 65 kHz) that explicit RK4 would have to resolve. The arm starts undeflected, so
its release excites the arm mode; with the XSF's ζ = 0.02 that transient lasts ~0.1 s and BDF's
large steps do not follow it at EI × 1e4 (measured: 2.3e-8 rad/s CVODES vs 9.3e-8 rad/s RK4 at
5 µs), so the test damps it out (ζ = 0.7) and measures the quasi-static limit."""

from __future__ import annotations

import numpy as np
import pytest

import rotorlab
from rotorlab.spec import spec_from_dict

ZETA = 0.7          # near-critical structural damping: the start transient dies within a period of the arm mode
ARM = {"length": 0.2, "mass_per_length": 0.055292, "bending_stiffness_z": 36.8902, "bending_stiffness_y": 36.8902,
       "modes_z": 1, "modes_y": 1, "tip_mass": 0.08, "tip_inertia": [1e-5, 1e-5, 1e-5],
       "polar_inertia_per_length": 1.6864e-06, "damping": {"type": "modal", "ratio": ZETA}}
CENTER = {"name": "center", "mass": 0.6, "inertia": [0.00086, 0.00086, 0.00108], "points": {"root": [0.06, 0, 0]}}
RATES = {"base.wx": 3.0, "base.wy": 10.0, "base.wz": -5.0}


def _model(stiffness_factor: float | None):
    arm = {**ARM, "flexible": False} if stiffness_factor is None else {
        **ARM, "bending_stiffness_z": ARM["bending_stiffness_z"] * stiffness_factor,
        "bending_stiffness_y": ARM["bending_stiffness_y"] * stiffness_factor}
    return rotorlab.build_model(spec_from_dict({
        "name": "xsf-arm", "parameters": [{"name": "g", "value": 9.80665}], "gravity": "g",
        "bodies": [CENTER, {"name": "arm", "beam": arm}],
        "joints": [{"name": "base", "type": "free", "parent": "world", "child": "center"},
                   {"name": "clamp", "type": "fixed", "parent": "center", "child": "arm", "parent_point": "root"}]}))


def _fly(model, dt=None):
    if dt:
        return model.simulate(0.04, x0=model.make_state(RATES), dt=dt, compiled=False, output_dt=1e-3)
    return model.simulate(0.04, x0=model.make_state(RATES), method="cvodes", rtol=1e-12, atol=1e-14, output_dt=1e-3)


def _rate_difference(a, b) -> float:
    return max(float(np.max(np.abs(a[c] - b[c]))) for c in RATES)


@pytest.mark.filterwarnings("ignore")
def test_stiff_xsf_arm_tends_to_the_rigid_twin_at_first_order_in_one_over_ei():
    """EI × 1e4 and × 1e6: (a) the tip deflection scales as 1/EI (ratio 100 to 1e-3); (b) the body
    rates differ from the rigid twin's by less than the first-order estimate
    |Δω| ≲ |ω| ΔI/I with ΔI = 2 m_tip r δ (the tip mass m_tip at r from the centre displaced by δ),
    with a factor 3 for the order-of-magnitude estimate; (c) the difference falls as 1/EI (ratio
    100 within 10 %), so it is the deflection, not the integration, that is measured (CVODES at
    rtol 1e-12: errors ~1e-11 rad/s, below the 2e-10 rad/s of EI × 1e6); (d) at EI × 1e3, where RK4
    at 20 µs resolves the arm mode (ω Δt = 0.26), RK4 and CVODES give the same difference to 1e-4."""
    rigid = _fly(_model(None))
    r_tip = 0.06 + ARM["length"]
    inertia = min(CENTER["inertia"][:2]) + ARM["tip_mass"] * r_tip ** 2
    w_max = max(np.max(np.abs(rigid[c])) for c in RATES)
    diffs, tips = [], []
    for s in (1e4, 1e6):
        flex = _fly(_model(s))
        tip = float(np.max(np.hypot(flex["arm.z1"], flex["arm.y1"])))
        diff = _rate_difference(flex, rigid)
        assert 0 < diff < 3 * w_max * 2 * ARM["tip_mass"] * r_tip * tip / inertia
        diffs.append(diff)
        tips.append(tip)
    assert tips[0] / tips[1] == pytest.approx(100.0, rel=1e-3)
    assert 90 < diffs[0] / diffs[1] < 110
    soft = _model(1e3)
    bdf, rk4 = _rate_difference(_fly(soft), rigid), _rate_difference(_fly(soft, dt=2e-5), rigid)
    assert rk4 == pytest.approx(bdf, rel=1e-4)
    assert 7 < bdf / diffs[0] < 13                  # and ×1e3 → ×1e4 is a factor 10 again
