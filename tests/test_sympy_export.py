"""The CasADi → sympy translator reproduces the engine's graph (rotorlab.mbd.sympy_export) and
``rotorlab equations`` prints it."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
import sympy as sp
from typer.testing import CliRunner

import rotorlab
from rotorlab.cli.app import app
from rotorlab.mbd.sympy_export import function_to_sympy, reduced_equations_sympy, symbolic_load_spec
from rotorlab.spec import spec_from_dict

PRESET = "coaxial-fixed-pitch"


@pytest.fixture(scope="module")
def model():
    return rotorlab.load(PRESET)


@pytest.fixture(scope="module")
def simplified(model):
    return reduced_equations_sympy(model, simplify=True)


@pytest.fixture
def rng():
    return np.random.default_rng(606)


def _evaluate(exprs: sp.Matrix, symbols, values) -> np.ndarray:
    f = sp.lambdify(symbols, exprs, modules="numpy", cse=True)
    return np.asarray(f(*values), dtype=float)


def _random_args(model, rng):
    x = model.default_state()
    x[:] = rng.uniform(-0.5, 0.5, x.size)
    for sl in model.quaternion_slices:
        q = rng.standard_normal(4)
        x[sl] = q / np.linalg.norm(q)
    x[model.nq:model.nq + 3] = rng.uniform(-10, 10, 3)
    u = model.default_input() + rng.uniform(-1, 1, model.nu)
    p = model.default_parameters() * rng.uniform(0.7, 1.3, model.np)
    return rng.uniform(0, 5), x, u, p


def test_every_translated_operation_evaluates_like_casadi(rng):
    """A function using the unary and binary operations the engine emits (and a sparse output):
    the sympy translation, evaluated numerically, equals CasADi to round-off."""
    a, b = ca.SX.sym("a"), ca.SX.sym("b", 2)
    outs = [ca.sin(a) * ca.cos(b[0]) - ca.tan(b[1] / 3), ca.sqrt(a**2 + 1) / (b[0] ** 2 + 2), ca.atan2(b[1], a),
            ca.exp(-a) + ca.log(b[0] ** 2 + 1), ca.fmax(a, b[0]) - ca.fmin(b[1], 0.25), ca.tanh(3 * a) * ca.fabs(b[1]),
            (a**2 + 1) ** 1.5, ca.power(b[0] ** 2 + 0.5, b[1]), 1 / (a**2 + 0.1), ca.asin(a / 10), ca.acos(b[0] / 10),
            ca.atan(b[1]), ca.sinh(a) - ca.cosh(b[0]), ca.sign(b[1]) * 2.5, ca.if_else(a > b[0], a, b[1])]
    f = ca.Function("f", [a, b], [ca.vertcat(*outs), ca.SX(ca.Sparsity.diag(2), ca.vertcat(a, b[0]))])
    sa, sb = sp.Symbol("a"), [sp.Symbol("b0"), sp.Symbol("b1")]
    y, diag = function_to_sympy(f, [[sa], sb])
    assert diag.shape == (2, 2) and diag[0, 1] == 0
    for _ in range(20):
        va, vb = rng.uniform(-2, 2), rng.uniform(-2, 2, 2)
        ref = [np.asarray(o, dtype=float) for o in f(va, vb)]
        np.testing.assert_allclose(_evaluate(y, [sa, *sb], [va, *vb]).ravel(), ref[0].ravel(), rtol=1e-13, atol=1e-13)
        np.testing.assert_allclose(_evaluate(diag, [sa, *sb], [va, *vb]), ref[1], rtol=1e-13, atol=1e-13)


def test_whole_model_graph_with_rotor_loads_translates_exactly(rng):
    """The full reduced equations of the preset, rotor aerodynamics included (blade-element
    quadrature, inflow Newton iterations, wake boundary), translated with shared subexpressions and
    evaluated: equal to CasADi to 1e-10 relative. On a coarser quadrature (3 radial × 4 azimuth
    points instead of 8 × 12): the same kinds of operation, an eighth of the graph (the preset's
    ≈ 14 000 operations took minutes of the suite)."""
    data = rotorlab.load(PRESET).spec.model_dump(mode="json")
    data["loads"][0].update(radial_points=3, azimuth_points=4)
    model = rotorlab.build_model(spec_from_dict(data))
    eq = reduced_equations_sympy(model, symbolic_loads=False)
    assert len(eq.shared) > 100                     # the rotor graph is kept as shared subexpressions
    evaluate = eq.lambdify()
    for _ in range(3):
        t, x, u, p = _random_args(model, rng)
        u[model.input_names.index("rotor_speed")] = rng.uniform(40, 80)
        m_ref, f_ref = model.reduced_equations(t, x, u, p)
        m, f = (np.asarray(a, dtype=float) for a in evaluate(t, *x, *u, *p))
        np.testing.assert_allclose(m, m_ref, rtol=1e-10, atol=1e-10)
        np.testing.assert_allclose(f.ravel(), f_ref, rtol=0, atol=1e-10 * np.abs(f_ref).max())
    with pytest.raises(ValueError, match="symbolic_loads"):
        reduced_equations_sympy(model, symbolic_loads=False, simplify=True)


def test_simplified_equations_equal_the_engine_at_random_points(model, simplified, rng):
    """After simplification (unit quaternions, sin² + cos² = 1) m^S and f^S with symbolic wrenches
    still equal the engine's graph at random states with unit quaternions; and with the wrenches
    set to the rotor load's actual wrench they give the full model's f^S (m^S is load-free)."""
    sym_spec, names = symbolic_load_spec(model.spec)
    sym_model = rotorlab.build_model(sym_spec)
    eq = simplified
    assert names == [f"{c}_mission_{k}" for c in "FN" for k in "xyz"]
    for _ in range(5):
        t, x, u, p = _random_args(model, rng)
        u[0] = rng.uniform(40, 80)
        wrench = rng.uniform(-500, 500, 6)
        us = np.concatenate([u, wrench])
        m_ref, f_ref = sym_model.reduced_equations(t, x, us, p)
        vals = [t, *x, *us, *p]
        m = _evaluate(eq.m_S, eq.symbols, vals)
        np.testing.assert_allclose(m, m_ref, rtol=0, atol=1e-11 * np.abs(m_ref).max())
        f = _evaluate(eq.f_S, eq.symbols, vals).ravel()
        np.testing.assert_allclose(f, f_ref, rtol=0, atol=1e-11 * np.abs(f_ref).max())
        # the rotor wrench of the full model (its gravity removed) in place of the symbols
        F, N = model.applied_wrenches(t, x, u, p)["mission"]
        qw, qx, qy, qz = x[3:7] / np.linalg.norm(x[3:7])
        sA = dict(zip(model.state_names, x))
        R_WB = np.array([[1 - 2 * (qy**2 + qz**2), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
                         [2 * (qx * qy + qw * qz), 1 - 2 * (qx**2 + qz**2), 2 * (qy * qz - qw * qx)],
                         [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx**2 + qy**2)]])
        th, ph = sA["C.tilt_pitch"], sA["C.tilt_roll"]
        R_BA = (np.array([[np.cos(th), 0, np.sin(th)], [0, 1, 0], [-np.sin(th), 0, np.cos(th)]])
                @ np.array([[1, 0, 0], [0, np.cos(ph), -np.sin(ph)], [0, np.sin(ph), np.cos(ph)]]))
        pi = dict(zip(model.parameter_names, p))
        gravity_A = (R_WB @ R_BA).T @ np.array([0.0, 0.0, pi["m_A"] * pi["g"]])
        vals = [t, *x, *np.concatenate([u, F - gravity_A, N]), *p]
        f_full = model.reduced_equations(t, x, u, p)[1]
        f = _evaluate(eq.f_S, eq.symbols, vals).ravel()
        np.testing.assert_allclose(f, f_full, rtol=0, atol=1e-10 * np.abs(f_full).max())


def test_simplified_mass_matrix_is_short_and_load_free(simplified):
    """m^S depends only on the masses, inertias, joint distances and the mechanism coordinates
    (eq. 23): no velocity, attitude or input appears; its translational block is (m_A + m_B) I."""
    m = simplified.m_S
    allowed = {"m_A", "m_B", "J_A", "J_B", "l", "d", "C.tilt_pitch", "C.tilt_roll", "C.x_shift", "C.y_shift"}
    assert {s.name for s in m.free_symbols} <= allowed
    mA, mB = sp.Symbol("m_A"), sp.Symbol("m_B")
    assert sp.simplify(m[:3, :3] - (mA + mB) * sp.eye(3)) == sp.zeros(3, 3)
    assert sp.count_ops(m) < 600


def test_cli_equations_prints_latex(model):
    """``rotorlab equations coaxial-fixed-pitch --latex``: every entry of m^S (upper triangle) and
    f^S as LaTeX; with --simplify the translational mass is m_A + m_B."""
    runner = CliRunner()
    r = runner.invoke(app, ["equations", PRESET, "--latex"])
    assert r.exit_code == 0, r.output
    lines = [ln for ln in r.output.splitlines() if not ln.startswith("%")]
    assert len(lines) == 21 + 6
    assert lines[0].startswith("m^S_{11} = ") and lines[-1].startswith("f^S_{6} = ")
    assert r"\mathrm{F\_mission\_x}" in r.output
    r = runner.invoke(app, ["equations", PRESET, "--latex", "--simplify"])
    assert r.exit_code == 0, r.output
    assert r"m^S_{11} = \mathrm{m\_A} + \mathrm{m\_B}" in r.output
    r = runner.invoke(app, ["equations", "no-such-vehicle"])
    assert r.exit_code == 2
