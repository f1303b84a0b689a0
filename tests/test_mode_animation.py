"""Mode shapes drawn as motion: the double pendulum's swing modes against the analytic two-rod
modes, a free body's real modes through the exact attitude map, and bad mode numbers."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from scipy.linalg import eigh

from rotorlab.analysis import linearize, modes
from rotorlab.analysis.display_geometry import equivalent_box
from rotorlab.analysis.mode_shapes import mode_motion
from rotorlab.cli.app import run as run_cli
from rotorlab.errors import SpecError
from rotorlab.plots.animation import animate_mode

M_ROD, L_ROD, I_ROD, G = 1.0, 1.0, 0.0834333333333, 9.80665    # the preset's rods (spherical-double-pendulum.yaml)


def _rx(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _ry(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _two_rod_modes():
    """Small swings in one plane of two uniform rods (mass m, length L, inertia I about the centre)
    hanging from a pivot: absolute angles φ1, φ2, T = ½ φ̇ᵀ M φ̇, V = ½ φᵀ K φ with
    M = [[I + m L²/4 + m L², m L²/2], [m L²/2, I + m L²/4]], K = diag(3 m g L/2, m g L/2).
    Returns ω (2,) [rad/s] and the elbow/shoulder ratios α2/α1 = (φ2 − φ1)/φ1 of the joint angles."""
    m, L, I = M_ROD, L_ROD, I_ROD
    M = np.array([[I + m * L * L / 4 + m * L * L, m * L * L / 2], [m * L * L / 2, I + m * L * L / 4]])
    K = np.diag([1.5 * m * G * L, 0.5 * m * G * L])
    w2, phi = eigh(K, M)
    return np.sqrt(w2), (phi[1] - phi[0]) / phi[0]


@pytest.fixture(scope="module")
def pendulum_linear(double_pendulum):
    lin = linearize(double_pendulum, double_pendulum.make_state())
    return lin, modes(lin)


@pytest.mark.parametrize("index", [0, 2])
def test_pendulum_mode_is_the_analytic_swing_drawn_through_the_joint_kinematics(double_pendulum, pendulum_linear,
                                                                                index, tmp_path):
    lin, table = pendulum_linear
    omega, ratio = _two_rod_modes()
    k = index // 2              # modes 0, 1: the in-phase swing (x and y planes); 2, 3: the out-of-phase one
    motion = mode_motion(double_pendulum, lin, table, index, amplitude=0.2, frames=24)
    t = motion.time
    assert t[-1] == pytest.approx(2 * np.pi / omega[k], rel=1e-9)           # one period of the mode
    col = {n: motion.X[:, i] for i, n in enumerate(double_pendulum.state_names)}
    basis = np.column_stack([np.cos(omega[k] * t), np.sin(omega[k] * t)])
    moved = 0.0
    for axis in ("x", "y"):
        a1, a2 = col[f"shoulder.angle_{axis}"], col[f"elbow.angle_{axis}"]
        moved = max(moved, np.abs(a1).max())
        coef, *_ = np.linalg.lstsq(basis, a1, rcond=None)
        assert np.allclose(basis @ coef, a1, atol=1e-9)                       # a sinusoid at the analytic ω
        assert np.allclose(col[f"shoulder.angle_{axis}_rate"],                # rates are its time derivative
                           omega[k] * (-coef[0] * np.sin(omega[k] * t) + coef[1] * np.cos(omega[k] * t)), atol=1e-8)
        assert np.allclose(a2, ratio[k] * a1, atol=1e-9)                      # the analytic mode shape
    assert moved > 0.05
    # the drawn poses are the joint kinematics of those angles (universal joints: Rx then Ry)
    ez = np.array([0.0, 0.0, 1.0])
    sides, _ = equivalent_box(M_ROD, np.diag([I_ROD, I_ROD, 2e-4]))
    r_body = 0.5 * np.linalg.norm(sides)
    displacement = 0.0
    for n in range(t.size):
        R1 = _rx(col["shoulder.angle_x"][n]) @ _ry(col["shoulder.angle_y"][n])
        R2 = R1 @ _rx(col["elbow.angle_x"][n]) @ _ry(col["elbow.angle_y"][n])
        p1, p2 = R1 @ (0.5 * ez), R1 @ ez + R2 @ (0.5 * ez)
        assert np.allclose(motion.poses.rotations[n], [R1, R2], atol=1e-12)
        assert np.allclose(motion.poses.positions[n], [p1, p2], atol=1e-12)
        for R, p, p0 in ((R1, p1, 0.5 * ez), (R2, p2, 1.5 * ez)):
            angle = np.arccos(np.clip(0.5 * (np.trace(R) - 1), -1, 1))
            displacement = max(displacement, np.linalg.norm(p - p0) + r_body * angle)
    assert displacement == pytest.approx(0.2, rel=1e-6)                      # the amplitude asked for
    out = animate_mode(double_pendulum, motion, tmp_path / "mode.html")
    scene = json.loads(re.search(r'<script id="scene-data" type="application/json">(.*?)</script>',
                                 out.read_text(encoding="utf-8"), re.S).group(1))
    assert np.allclose(scene["time"], t, atol=1e-6) and scene["speed"] == pytest.approx(t[-1] / 2)
    assert scene["clock_digits"] == 2 + (t[-1] < 1.0)          # a hundredth of the period is shown
    assert np.allclose(np.asarray(scene["rot"]).reshape(-1, 2, 3, 3), motion.poses.rotations, atol=1e-6)


def test_free_body_real_modes_move_it_rigidly(free_body):
    """At rest without gravity every mode of a free body is real (λ = 0): a translation or a turn. The
    drawn attitude is q0 ⊗ exp(δθ) exactly: a rotation by |δθ| about a fixed axis, checked by Rodrigues."""
    lin = linearize(free_body, free_body.make_state(), p={"g": 0.0})
    table = modes(lin)
    assert all(not m.pair for m in table)
    turned = translated = 0
    for index in range(len(table)):
        try:
            motion = mode_motion(free_body, lin, table, index, amplitude=0.1, frames=8)
        except SpecError as err:                  # a mode of the rates alone moves nothing at t = 0
            assert "moves no body" in str(err)
            continue
        s = np.sin(2 * np.pi * motion.time / motion.period)
        v = motion.scale * np.real(motion.mode.eigenvector)
        names = list(lin.state_names)
        pos = np.array([v[names.index(f"base.{a}")] for a in "xyz"])
        rot = np.array([v[names.index(f"base.dtheta_{a}")] for a in "xyz"])
        assert np.allclose(motion.poses.positions[:, 0], s[:, None] * pos, atol=1e-12)
        for n, sn in enumerate(s):
            th = sn * rot
            a = np.linalg.norm(th)
            K = np.cross(np.eye(3), th / a) if a > 0 else np.zeros((3, 3))
            R = np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * K @ K
            assert np.allclose(motion.poses.rotations[n, 0], R, atol=1e-12)
        turned += np.linalg.norm(rot) > 0
        translated += np.linalg.norm(pos) > 0
    assert turned and translated


def test_unknown_mode_number_is_one_line_naming_the_range(tmp_path, capsys):
    out = tmp_path / "mode.html"
    code = run_cli(["modes", "spherical-double-pendulum", "--animate", "4", "--out", str(out)])
    text = " ".join(capsys.readouterr().err.split())
    assert code == 2 and text.count("error:") == 1 and "Traceback" not in text
    assert "--animate 4" in text and "0 to 3" in text
    assert list(tmp_path.iterdir()) == []
    code = run_cli(["modes", "spherical-double-pendulum", "--animate", "1"])           # no --out
    assert code == 2 and "--out" in capsys.readouterr().err


@pytest.mark.parametrize(("args", "named"), [(["--out", "MODE.avi"], ".avi"), (["--amplitude", "-1"], "--amplitude"),
                                             (["--amplitude", "nan"], "--amplitude")])
def test_bad_mode_animation_options_are_refused_before_any_work(tmp_path, capsys, args, named):
    out = tmp_path / "mode.html"
    out.write_text("the user's file", encoding="utf-8")
    args = [a.replace("MODE", str(tmp_path / "mode")) for a in args]
    code = run_cli(["modes", "spherical-double-pendulum", "--animate", "0", "--out", str(out), *args])
    text = " ".join(capsys.readouterr().err.split())
    assert code == 2 and text.startswith("error:") and text.count("error:") == 1 and named in text, text
    assert out.read_text(encoding="utf-8") == "the user's file" and len(list(tmp_path.iterdir())) == 1
