"""Model and workspace (issue 13, item 3): an immutable model, numeric state per use, no caches keyed by model.

Physics check: a free body falls z(t) = ½ g t² (NED, z down) whatever it spins, so two models of the
same preset with different g in their workspaces must fall by ½ g t² each, independently. RK4 is
exact for a quadratic, so the tolerance is rounding (1e-12 m over 0.2 s).
"""

from __future__ import annotations

import numpy as np
import pytest

import rotorlab
from rotorlab.errors import RotorlabError, SpecError

T = 0.2


def _fall(model, **kwargs) -> float:
    res = model.simulate(T, dt=1e-3, compiled=False, **kwargs)
    return float(res["base.z"][-1] - res["base.z"][0])


def test_two_loads_have_independent_parameters_and_each_falls_by_half_g_t_squared():
    a, b = rotorlab.load("free-rigid-body"), rotorlab.load("free-rigid-body")
    assert a is not b and a.functions is b.functions          # one graph, two uses
    a.workspace.set_parameters({"g": 3.71})                    # Mars gravity for a only
    assert _fall(a) == pytest.approx(0.5 * 3.71 * T**2, abs=1e-12)
    assert _fall(b) == pytest.approx(0.5 * 9.80665 * T**2, abs=1e-12)
    # an explicit p= still overrides the workspace for one call
    assert _fall(a, p={"g": 1.0}) == pytest.approx(0.5 * 1.0 * T**2, abs=1e-12)


def test_a_model_is_immutable_and_a_workspace_belongs_to_one_model():
    a, b = rotorlab.load("free-rigid-body"), rotorlab.load("free-rigid-body")
    with pytest.raises(AttributeError, match="immutable"):
        a.nx = 3
    ws = a.create_workspace({"mass": 5.0})
    assert ws.parameters()["mass"] == 5.0 and a.workspace.parameters()["mass"] == 2.0
    ws.check(a)
    with pytest.raises(RotorlabError, match="another model"):
        ws.check(b)
    with pytest.raises(SpecError, match=r"bodies\[0\]\.mass"):
        a.workspace.set_parameters({"mass": -1.0})
    assert a.workspace.parameters()["mass"] == 2.0              # a rejected change leaves the values alone


def test_no_module_level_caches_keyed_by_model_and_a_bounded_graph_cache():
    from rotorlab import model as model_module
    from rotorlab.analysis import linearization
    from rotorlab.spec import spec_from_dict
    from rotorlab.studies import joint_position

    assert not hasattr(linearization, "_SYMBOLIC")
    assert not hasattr(joint_position, "_HOVER_CACHE")
    base = rotorlab.load("free-rigid-body").spec.model_dump(mode="json")
    for k in range(model_module._MAX_GRAPHS + 2):                # distinct descriptions
        rotorlab.build_model(spec_from_dict({**base, "name": f"body-{k}"}))
    assert len(model_module._GRAPHS) == model_module._MAX_GRAPHS


def test_linearization_is_shared_by_models_of_one_description_and_exact():
    """The symbolic linearization is derived from the graph alone: a second Model reuses it, and the
    free body's linear model at rest has ∂(ż)/∂(v_z) = 1 (position kinematics) whatever g is."""
    from rotorlab.analysis import linearize
    a, b = rotorlab.load("free-rigid-body"), rotorlab.load("free-rigid-body")
    x0 = a.make_state({})
    la = linearize(a, x0, p={"g": 0.0})
    lb = linearize(b, x0, p={"g": 0.0})
    np.testing.assert_array_equal(la.A, lb.A)
    i, j = la.state_index("base.z"), la.state_index("base.vz")
    assert la.A[i, j] == pytest.approx(1.0, abs=1e-15)


def test_trim_takes_its_parameters_and_warm_start_from_a_workspace():
    """Hover of the rotor demo: the blade lift is ½ρ(Ωr)²S a θ₀ (no inflow), so the hover collective
    scales with the weight, θ₀ ∝ g to within the coning's cos β (β of a few degrees: < 1 %). A trim in a
    workspace with Mars gravity must use it; repeating it there starts at the solution."""
    from rotorlab.analysis.trim_solver import TrimTarget, trim

    model = rotorlab.load("flapping-rotor-demo")
    ws = model.create_workspace({"g": 3.71})
    earth = trim(model, TrimTarget(), free_inputs=["theta_0"])
    mars = trim(model, TrimTarget(), free_inputs=["theta_0"], workspace=ws)
    k = model.input_names.index("theta_0")
    assert mars.u[k] / earth.u[k] == pytest.approx(3.71 / 9.80665, rel=0.01)
    np.testing.assert_array_equal(mars.operating_point.p, ws.p)
    vdot = model.state_derivative(0.0, mars.x, mars.u, ws.p)[model.nq:]
    assert np.max(np.abs(vdot)) < 1e-8                                 # an equilibrium with the workspace's g
    again = trim(model, TrimTarget(), free_inputs=["theta_0"], workspace=ws)
    assert again.iterations <= 1 and again.u[k] == pytest.approx(mars.u[k], abs=1e-9)
    cold = trim(model, TrimTarget(), free_inputs=["theta_0"], p=ws.p)
    assert cold.iterations > again.iterations
    with pytest.raises(RotorlabError, match="another model object"):
        trim(model, TrimTarget(), free_inputs=["theta_0"], workspace=rotorlab.load("flapping-rotor-demo").workspace)


def test_a_closed_loop_flight_takes_its_parameters_from_a_workspace():
    """fly(..., workspace=): a free body under a controller that commands nothing falls ½ g t² with
    the workspace's g (RK4 is exact for the quadratic)."""
    from rotorlab.control.closed_loop import PythonController, fly

    model = rotorlab.load("free-rigid-body")
    ws = model.create_workspace({"g": 3.71})
    idle = PythonController(lambda t, x: np.zeros(model.nu), period=0.05)
    run = fly(model, T, controller=idle, compiled=False, dt=1e-3, workspace=ws)
    z, t = np.asarray(run["base.z"]), np.asarray(run.time)
    np.testing.assert_allclose(z - z[0], 0.5 * 3.71 * (t - t[0]) ** 2, rtol=0, atol=1e-12)
    assert t[-1] > 0.1
