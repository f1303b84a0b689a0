"""The recursive evaluation of m^S and f^S (composite-rigid-body inertias and one backward force pass
along the tree, mbd/recursive.py) against the velocity transformation method's products (seed 000,
eqs. 8-9) at random states of every preset, and against a textbook double pendulum.

The products H_Sᵀ m^H H_S and H_Sᵀ (f^H − m^H (Ḣ_S S + Ḣ_S̄)) are formed here in numpy from the
model's own H_S, m^H, f^H and Ḣ terms (the papers' objects, which the recursive model still offers).
The presets whose aerodynamic loads take seconds to build are checked with their loads removed: a
load enters f^H body by body, before either evaluation, so the tree (the bodies, joints, prescribed
motions, springs and gravity) is what both evaluations are compared on."""

from __future__ import annotations

import functools

import numpy as np
import pytest

import rotorlab
from conftest import random_state
from rotorlab.errors import SpecError
from rotorlab.spec.io import spec_from_dict
from rotorlab.spec.vehicle import VehicleSpec
from rotorlab.vehicles import load_preset, preset_names

# presets built with their loads (each under ~0.3 s); the others without (see the module docstring)
FREE_BEAM = {"length": 0.3, "mass_per_length": 0.1, "bending_stiffness_z": 0.05, "bending_stiffness_y": 0.08,
             "modes_z": 2, "modes_y": 1, "tip_mass": 0.02, "tip_inertia": [1e-5, 2e-5, 3e-5],
             "polar_inertia_per_length": 1e-5}
WITH_LOADS = {"free-rigid-body", "flapping-rotor-demo", "simple-helicopter-report", "spherical-double-pendulum"}
FLEXIBLE = {"xsf-flexible-quadrotor"}          # modal bodies on rigid and flexible parents, a hub on a beam


@functools.cache
def _preset(name: str) -> VehicleSpec:
    return load_preset(name)


def _recursive_model(name: str):
    data = _preset(name).model_dump(mode="json", by_alias=True, serialize_as_any=True)
    data["mass_matrix"] = "recursive"
    if name not in WITH_LOADS:
        data["loads"], data["derived"], data["simulation"] = [], [], {}     # no load states, channels
    return rotorlab.build_model(VehicleSpec.model_validate(data))


def test_every_preset_is_checked():
    """The lists above name presets that exist, and the flexible presets are the ones with modal bodies."""
    names = set(preset_names())
    assert WITH_LOADS <= names and FLEXIBLE <= names
    for name in names:
        spec = _preset(name)
        assert spec.formulation == "tree"
        has_modes = any(getattr(getattr(b, "beam", None), "flexible", False) for b in spec.bodies)
        assert has_modes == (name in FLEXIBLE), name


@pytest.mark.parametrize("name", sorted(preset_names()))
def test_recursive_mass_matrix_and_forces_equal_the_vtm_products(name, rng):
    """At random states (the flexible preset's modal coordinates and rates included)."""
    model = _recursive_model(name)
    assert model.mass_matrix == "recursive"
    nv = model.nv
    for _ in range(3):
        x = random_state(model, rng)
        u = model.default_input() * (1 + 0.2 * rng.standard_normal(model.nu)) + 0.1 * rng.standard_normal(model.nu)
        t = float(rng.uniform(0, 1))
        m_S, f_S = model.reduced_equations(t, x, u)
        H_S, _ = model.velocity_transformation(t, x, u)
        m_H, f_H = model.unconstrained_equations(t, x, u)
        hdot = model.velocity_transformation_rates(t, x, u)
        m_vtm = H_S.T @ m_H @ H_S
        f_vtm = H_S.T @ (f_H - m_H @ hdot)
        assert m_S.shape == (nv, nv) and f_S.shape == (nv,)
        np.testing.assert_allclose(m_S, m_vtm, rtol=0, atol=1e-10 * np.abs(m_vtm).max())
        np.testing.assert_allclose(f_S, f_vtm, rtol=0, atol=1e-10 * max(1.0, np.abs(f_vtm).max()))
        np.testing.assert_array_equal(m_S, m_S.T)


def _mixed_tree():
    """Every joint type of the tree on a free base, with the ones no preset has: a prismatic joint
    off the parent's centre of mass with turned joint frames on both sides, a universal joint with one axis driven by
    a sine, a prescribed rotation-then-translation chain, a fixed joint, two branches on one body,
    products of inertia and points off the centre of mass; and a second root, a free flexible beam
    (modal rates in its own columns) carrying a body on a revolute joint along its span (the child's
    velocity depends on the beam's modal rates)."""
    def body(name, m, pts):
        return {"name": name, "mass": m, "inertia": {"ixx": 0.02 * m, "iyy": 0.03 * m, "izz": 0.025 * m,
                                                   "ixy": 0.002 * m, "ixz": -0.001 * m, "iyz": 0.0015 * m},
                "points": pts}
    return {
        "name": "mixed-tree", "gravity": 9.81, "mass_matrix": "recursive",
        "inputs": [{"name": "spin", "default": 7.0, "unit": "rad/s"}, {"name": "spin_acc", "default": 1.5,
                                                                      "unit": "rad/s^2"}],
        "bodies": [body("base", 3.0, {"a": [0.3, -0.1, 0.2], "b": [-0.2, 0.25, 0.1]}),
                   body("slider", 0.8, {"c": [0.05, 0.1, -0.2]}), body("gimbal", 0.5, {"p": [0.1, 0.0, 0.05]}),
                   body("rotor", 0.4, {"q": [0.0, 0.2, 0.0]}), body("tip", 0.2, {"r": [0.02, -0.03, 0.1]}),
                   {"name": "floater", "beam": FREE_BEAM}, body("pod", 0.05, {"s": [0.01, 0.02, -0.03]})],
        "joints": [
            {"name": "float", "type": "free", "parent": "world", "child": "base"},
            {"name": "rail", "type": "prismatic", "parent": "base", "child": "slider", "parent_point": "a",
             "parent_rotation": [{"axis": "z", "angle_deg": 30}, {"axis": "x", "angle_deg": -20}],
             "child_point": "c", "child_rotation": [{"axis": "x", "angle_deg": 25}], "axis": "y",
             "spring": {"stiffness": 40.0, "damping": 0.3}},
            {"name": "hooke", "type": "universal", "parent": "slider", "child": "gimbal", "parent_point": [0.1, 0, 0],
             "child_point": "p", "child_rotation": [{"axis": "y", "angle_deg": 15}],
             "axes": [{"axis": "x", "coordinate": "a1", "spring": {"stiffness": 5.0}},
                      {"axis": "y", "coordinate": "a2", "prescribed": {"type": "sine", "amplitude": 0.3,
                                                                         "frequency_hz": 1.7, "phase": 0.4}}]},
            {"name": "drive", "type": "prescribed", "parent": "base", "child": "rotor", "parent_point": "b",
             "child_point": "q", "motions": [
                 {"kind": "rotation", "axis": "z", "coordinate": "psi",
                  "signal": {"type": "input_rate", "rate": "spin", "accel": "spin_acc"}},
                 {"kind": "translation", "axis": "x", "coordinate": "shift",
                  "signal": {"type": "sine", "amplitude": 0.05, "frequency_hz": 2.0}}]},
            {"name": "weld", "type": "fixed", "parent": "rotor", "child": "tip", "parent_point": [0.3, 0, 0],
             "parent_rotation": [{"axis": "y", "angle_deg": 40}], "child_point": "r"},
            {"name": "drift", "type": "free", "parent": "world", "child": "floater"},
            {"name": "pin", "type": "revolute", "parent": "floater", "child": "pod", "parent_point": [0.2, 0.0, 0.0],
             "parent_rotation": [{"axis": "x", "angle_deg": 35}], "child_point": "s", "axis": "z",
             "spring": {"stiffness": 2.0}},
        ]}


def test_recursive_evaluation_equals_the_products_for_every_joint_type(rng):
    model = rotorlab.build_model(spec_from_dict(_mixed_tree()))
    assert model.mass_matrix == "recursive" and model.nv == 6 + 1 + 1 + 6 + 3 + 1
    for _ in range(4):
        x = random_state(model, rng)
        u = model.default_input() + rng.standard_normal(model.nu)
        t = float(rng.uniform(0, 2))
        m_S, f_S = model.reduced_equations(t, x, u)
        H_S, _ = model.velocity_transformation(t, x, u)
        m_H, f_H = model.unconstrained_equations(t, x, u)
        hdot = model.velocity_transformation_rates(t, x, u)
        m_vtm, f_vtm = H_S.T @ m_H @ H_S, H_S.T @ (f_H - m_H @ hdot)
        np.testing.assert_allclose(m_S, m_vtm, rtol=0, atol=1e-10 * np.abs(m_vtm).max())
        np.testing.assert_allclose(f_S, f_vtm, rtol=0, atol=1e-10 * max(1.0, np.abs(f_vtm).max()))


def _double_pendulum(m1, m2, l1, l2, mass_matrix):
    def rod(i, m, length):
        return {"name": f"link{i}", "mass": m,
                "inertia": {"ixx": m * length**2 / 12, "iyy": m * length**2 / 12, "izz": 1e-4},
                "points": {"top": [0, 0, -length / 2], "tip": [0, 0, length / 2]}}
    return rotorlab.build_model(spec_from_dict({
        "name": f"double-pendulum-{mass_matrix}", "gravity": 9.81, "mass_matrix": mass_matrix,
        "bodies": [rod(0, m1, l1), rod(1, m2, l2)],
        "joints": [{"name": "j0", "type": "revolute", "parent": "world", "child": "link0", "child_point": "top",
                    "axis": "x"},
                   {"name": "j1", "type": "revolute", "parent": "link0", "child": "link1", "parent_point": "tip",
                    "child_point": "top", "axis": "x"}]}))


@pytest.mark.parametrize("mass_matrix", ["recursive", "vtm"])
def test_planar_double_pendulum_matches_the_textbook_equations(mass_matrix, rng):
    """Two uniform rods on parallel hinges, θ₁ absolute and θ₂ relative (z down, gravity +z):
    M₁₁ = I₁ + I₂ + m₁c₁² + m₂(l₁² + c₂² + 2 l₁c₂ cos θ₂), M₁₂ = I₂ + m₂(c₂² + l₁c₂ cos θ₂),
    M₂₂ = I₂ + m₂c₂², and with h = m₂ l₁ c₂ sin θ₂ the generalized forces
    f₁ = h(2θ̇₁θ̇₂ + θ̇₂²) − g(m₁c₁ sin θ₁ + m₂(l₁ sin θ₁ + c₂ sin(θ₁+θ₂))), f₂ = −h θ̇₁² − g m₂c₂ sin(θ₁+θ₂)
    (c the hinge-to-centre distances, I about the centres; e.g. Spong, Hutchinson & Vidyasagar,
    *Robot Modeling and Control*, 2006, §7.3.3, with z down instead of y up)."""
    m1, m2, l1, l2, g = 1.3, 0.7, 0.9, 1.4, 9.81
    c1, c2, I1, I2 = l1 / 2, l2 / 2, m1 * l1**2 / 12, m2 * l2**2 / 12
    model = _double_pendulum(m1, m2, l1, l2, mass_matrix)
    assert model.mass_matrix == mass_matrix
    for _ in range(4):
        th1, th2, w1, w2 = rng.uniform(-2.5, 2.5, 4)
        x = model.make_state({"j0.angle": th1, "j1.angle": th2, "j0.angle_rate": w1, "j1.angle_rate": w2})
        m_S, f_S = model.reduced_equations(0.0, x)
        M = np.array([[I1 + I2 + m1 * c1**2 + m2 * (l1**2 + c2**2 + 2 * l1 * c2 * np.cos(th2)),
                       I2 + m2 * (c2**2 + l1 * c2 * np.cos(th2))],
                      [I2 + m2 * (c2**2 + l1 * c2 * np.cos(th2)), I2 + m2 * c2**2]])
        h = m2 * l1 * c2 * np.sin(th2)
        f = np.array([h * (2 * w1 * w2 + w2**2) - g * (m1 * c1 * np.sin(th1) + m2 * (l1 * np.sin(th1)
                                                                                   + c2 * np.sin(th1 + th2))),
                      -h * w1**2 - g * m2 * c2 * np.sin(th1 + th2)])
        np.testing.assert_allclose(m_S, M, rtol=1e-12, atol=1e-14)
        np.testing.assert_allclose(f_S, f, rtol=1e-11, atol=1e-12)


def test_unknown_mass_matrix_evaluation_is_a_one_line_error():
    with pytest.raises(SpecError, match="mass_matrix"):
        spec_from_dict({"name": "x", "mass_matrix": "dense", "bodies": [{"name": "b", "mass": 1.0,
                        "inertia": [1, 1, 1]}], "joints": [{"name": "j", "type": "free", "parent": "world",
                                                            "child": "b"}]})
