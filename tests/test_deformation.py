"""Pictures that change shape: a flexible beam drawn bent by its modal coordinates (against the
classical cantilever modes) and a flapping rotor disc drawn as its tip-path cone."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

import rotorlab
from rotorlab.analysis.deformation import shape_deformations
from rotorlab.analysis.display_geometry import display_geometry
from rotorlab.plots.animation import _shape_mesh, animate_result
from rotorlab.spec import spec_from_dict

L_BEAM = 0.25
BETA_L = (1.8751040687119611, 4.6940911329741745)      # clamped-free roots of cos βL cosh βL = −1


def _cantilever_mode(k: int, x):
    """Classical clamped-free mode k (no tip mass), normalized to 1 at the tip (Euler-Bernoulli)."""
    b = BETA_L[k]
    sigma = (np.cosh(b) + np.cos(b)) / (np.sinh(b) + np.sin(b))

    def w(s):
        return np.cosh(b * s) - np.cos(b * s) - sigma * (np.sinh(b * s) - np.sin(b * s))
    return w(np.asarray(x) / L_BEAM) / w(1.0)


@pytest.fixture(scope="module")
def cantilever():
    return rotorlab.build_model(spec_from_dict({
        "name": "bent-cantilever", "gravity": 0.0,
        "bodies": [{"name": "beam", "beam": {"length": L_BEAM, "mass_per_length": 0.1, "bending_stiffness_z": 0.9,
                                             "bending_stiffness_y": 0.6, "modes_z": 2, "modes_y": 1,
                                             "foreshortening": False}}],
        "joints": [{"name": "clamp", "type": "fixed", "parent": "world", "child": "beam"}]}))


def test_beam_is_drawn_bent_by_its_modal_coordinates(cantilever, tmp_path):
    """The drawn centreline is Σ φ_k(x) f_k: at the tip Σ f_k (modes normalized to a unit tip
    deflection), at mid-span the classical cantilever shapes (no tip mass: the Ritz modes converge
    to them), along body z for the z modes and along y for the y mode."""
    x0 = {"beam.z1": 0.012, "beam.z2": -0.003, "beam.y1": 0.008}
    result = cantilever.simulate(0.02, x0=x0, dt=1e-3, compiled=False)
    out = animate_result(cantilever, result, tmp_path / "beam.html", fps=100)
    scene = json.loads(re.search(r'<script id="scene-data" type="application/json">(.*?)</script>',
                                 out.read_text(encoding="utf-8"), re.S).group(1))
    (mesh,) = scene["meshes"]
    frames, rest = np.asarray(mesh["frames"]), np.asarray(mesh["verts"])
    times = np.asarray(scene["time"])
    assert len(times) == 3 and np.allclose(rest[:, 0].max(), L_BEAM)
    tip, mid = np.isclose(rest[:, 0], L_BEAM), np.isclose(rest[:, 0], L_BEAM / 2)
    assert tip.sum() == 4 and mid.sum() == 4                   # the square section's corners
    for n, t in enumerate(times):
        k = int(np.argmin(np.abs(result.time - t)))
        z1, z2, y1 = (result[f"beam.{m}"][k] for m in ("z1", "z2", "y1"))
        d = frames[n] - rest
        assert np.allclose(d[tip], [0.0, y1, z1 + z2], atol=2e-5)     # the JSON keeps 5 decimals
        mid_z = _cantilever_mode(0, L_BEAM / 2) * z1 + _cantilever_mode(1, L_BEAM / 2) * z2
        assert np.allclose(d[mid], [0.0, _cantilever_mode(0, L_BEAM / 2) * y1, mid_z], atol=2e-5)
    assert abs(result["beam.z1"][-1] - 0.012) > 1e-4          # it vibrates: the frames differ


def test_flapping_disc_is_drawn_as_the_tip_path_cone():
    """Tips at (1 − e) R from the hinges, raised by β(ψ) = β0 + β1c cos ψ + β1s sin ψ: over the tail
    (ψ = 0, −x_S) by β0 + β1c, on the advancing side (ψ = 90°, −s y_S) by β0 + β1s."""
    R, e = 4.0, 0.045
    spec = spec_from_dict({
        "name": "flapping-stand", "gravity": 9.81,
        "inputs": [{"name": "theta_0", "default": 0.10}, {"name": "theta_1c", "default": 0.02},
                   {"name": "theta_1s", "default": -0.03}],
        "bodies": [{"name": "stand", "mass": 10.0, "inertia": [1, 1, 1]}],
        "joints": [{"name": "clamp", "type": "fixed", "parent": "world", "child": "stand"}],
        "loads": [{"type": "rotor_disc", "name": "main", "body": "stand", "hub_point": [0, 0, -1.0],
                   "rotor": {"name": "main", "blades": 3, "radius": R, "root_cutout": 0.15, "chord": 0.21,
                             "twist": -0.14, "rotation": -1, "airfoil": {"lift_slope": 5.73, "cd0": 0.011, "cd2": 1.0}},
                   "rotor_speed": 45.0, "collective": "theta_0", "cyclic_cos": "theta_1c", "cyclic_sin": "theta_1s",
                   "density": 1.225, "inflow": "uniform", "integration": "closed_form",
                   "flapping": {"hinge_offset": e, "blade_inertia": 63.2, "blade_first_moment": 24.8}}]})
    model = rotorlab.build_model(spec)
    shapes = display_geometry(spec)
    (k,) = [i for i, s in enumerate(shapes) if s.kind == "disc"]
    U = np.array([[0.10, 0.02, -0.03], [0.12, -0.02, 0.04]])
    X = np.zeros((2, 0))
    p = model.parameters()
    y = np.asarray(model.functions["outputs"](0.0, X[0], U[1], p)).ravel()
    beta = {h: y[model.output_names.index(f"main.beta_{h}")] for h in ("0", "1c", "1s")}
    assert abs(beta["1c"]) > 1e-3 and abs(beta["1s"]) > 1e-3 and beta["0"] > 0.02   # a tilted, coned disc
    rim, _faces = _shape_mesh(shapes[k])
    drawn = shape_deformations(model, shapes, np.zeros(2), X, U, p)[k](rim)[1]
    hub = np.array([0.0, 0.0, -1.0])
    radial = drawn[:, :2] - hub[:2]
    in_plane = radial / np.linalg.norm(radial, axis=1)[:, None]
    hinges = hub + e * R * np.column_stack([in_plane, np.zeros(len(rim))])
    assert np.allclose(np.linalg.norm(drawn - hinges, axis=1), (1 - e) * R, rtol=1e-12)   # rigid blades
    aft = np.argmin(drawn[:, 0])                     # ψ = 0 over the tail
    advancing = np.argmax(drawn[:, 1])               # s = −1: ψ = 90° is on +y_S
    assert np.allclose(in_plane[aft], [-1, 0], atol=1e-12) and np.allclose(in_plane[advancing], [0, 1], atol=1e-12)
    assert hub[2] - drawn[aft, 2] == pytest.approx((1 - e) * R * np.sin(beta["0"] + beta["1c"]), rel=1e-10)
    assert hub[2] - drawn[advancing, 2] == pytest.approx((1 - e) * R * np.sin(beta["0"] + beta["1s"]), rel=1e-10)
