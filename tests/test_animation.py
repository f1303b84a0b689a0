"""3-D pictures: display geometry, body poses from a result, the HTML and GIF animations, bad input."""

from __future__ import annotations

import json
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import rotorlab
from rotorlab.analysis.display_geometry import display_geometry, equivalent_box
from rotorlab.analysis.poses import body_poses, frame_times
from rotorlab.cli.app import app
from rotorlab.cli.app import run as run_cli
from rotorlab.errors import SpecError
from rotorlab.vehicles import preset_names

OMEGA = 2.0


@pytest.fixture(scope="module")
def spin_file(free_body, tmp_path_factory):
    """Torque-free spin about the principal z axis: R_WB = Rz(Ω t) exactly."""
    result = free_body.simulate(1.0, p={"g": 0.0}, x0={"base.qw": 1.0, "base.wz": OMEGA}, dt=0.01, compiled=False)
    path = tmp_path_factory.mktemp("anim") / "spin.nc"
    result.save(path)
    return path


def test_spin_about_a_principal_axis_has_angle_omega_t(free_body, spin_file):
    result = rotorlab.sim.result.Result.load(spin_file)
    poses = body_poses(free_body, result)
    R = poses.rotations[:, 0]
    angle = np.unwrap(np.arctan2(R[:, 1, 0], R[:, 0, 0]))
    assert np.allclose(angle, OMEGA * poses.time, atol=1e-8)
    assert np.allclose(R[:, 2, 2], 1.0, atol=1e-10)
    assert np.allclose(poses.positions[:, 0], 0.0, atol=1e-12)      # no translation, no gravity


def test_double_pendulum_poses_follow_the_joint_angles(double_pendulum):
    result = double_pendulum.simulate(0.3, dt=0.01, compiled=False)
    poses = body_poses(double_pendulum, result)

    def rx(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])

    def ry(a):
        c, s = np.cos(a), np.sin(a)
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])

    ez = np.array([0.0, 0.0, 1.0])
    upper, lower = poses.bodies.index("upper"), poses.bodies.index("lower")
    for k in range(0, len(result), 7):       # universal joints: rotation about x, then about the new y
        R1 = rx(result["shoulder.angle_x"][k]) @ ry(result["shoulder.angle_y"][k])
        R2 = R1 @ rx(result["elbow.angle_x"][k]) @ ry(result["elbow.angle_y"][k])
        assert np.allclose(poses.rotations[k, upper], R1, atol=1e-12)
        assert np.allclose(poses.positions[k, upper], R1 @ (0.5 * ez), atol=1e-12)
        assert np.allclose(poses.positions[k, lower], R1 @ ez + R2 @ (0.5 * ez), atol=1e-12)


def test_equivalent_box_has_the_bodys_inertia():
    rng = np.random.default_rng(18)
    Q, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    sides_true = np.array([0.3, 0.6, 0.9])
    m = 2.0
    a, b, c = sides_true
    J = Q @ np.diag(m / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])) @ Q.T
    sides, axes = equivalent_box(m, J)
    a, b, c = sides        # the box's inertia, from its sides along its axes, must give J back
    J_box = axes @ np.diag(m / 12 * np.array([b * b + c * c, a * a + c * c, a * a + b * b])) @ axes.T
    assert np.allclose(J_box, J, rtol=1e-10, atol=1e-14)
    assert np.allclose(sorted(sides), sides_true)
    assert np.isclose(np.linalg.det(axes), 1.0)


@pytest.mark.parametrize("name", preset_names())
def test_every_preset_draws_a_shape_per_body_and_its_rotors(name):
    spec = rotorlab.load_vehicle_spec(name)
    shapes = display_geometry(spec)
    assert {s.body for s in shapes if s.source in ("inertia", "beam")} == {b.name for b in spec.bodies}
    assert all(np.all(np.isfinite(s.size)) and min(s.size[:2]) > 0 for s in shapes)
    for load in spec.loads:                  # a disc per rotor of rotor_disc / rotor_coaxial loads
        radii = [load.rotor.radius] if load.type == "rotor_disc" else \
            [load.upper.radius, load.lower.radius] if load.type == "rotor_coaxial" else []
        discs = [s.size[0] for s in shapes if s.kind == "disc" and s.source.startswith(f"rotor {load.name}")]
        assert sorted(discs) == sorted(radii)


def test_decimation_to_the_frame_rate():
    t = np.arange(0.0, 10.0 + 1e-9, 0.001)
    idx = frame_times(t, fps=25, speed=2.0)        # 10 s at twice real time: 5 s of playback, 126 frames
    assert idx.size == 126 and idx[0] == 0 and idx[-1] == t.size - 1
    assert np.allclose(np.diff(t[idx]), 2.0 / 25)
    with pytest.raises(SpecError):
        frame_times(t, fps=0)
    assert np.array_equal(frame_times(t[:50], fps=1000), np.arange(50))   # fewer samples than frames


def _scene(html: str) -> dict:
    return json.loads(re.search(r'<script id="scene-data" type="application/json">(.*?)</script>', html, re.S).group(1))


def test_html_is_self_contained_with_the_frames(free_body, spin_file, tmp_path):
    out = tmp_path / "spin.html"
    run = CliRunner().invoke(app, ["animate", str(spin_file), "--out", str(out), "--fps", "20", "--camera", "fixed"])
    assert run.exit_code == 0, run.output
    html = out.read_text(encoding="utf-8")
    assert not re.search(r"(https?:)?//[a-z0-9.-]+\.[a-z]{2,}/", html, re.I)    # no external URL
    assert not re.search(r"<(link|img|iframe)\b|<script[^>]+src=", html, re.I)
    scene = _scene(html)
    assert len(scene["time"]) == 21 and np.allclose(scene["time"], np.linspace(0, 1, 21))
    rot = np.asarray(scene["rot"])[:, 0].reshape(-1, 3, 3)
    assert np.allclose(np.unwrap(np.arctan2(rot[:, 1, 0], rot[:, 0, 0])), OMEGA * np.asarray(scene["time"]),
                       atol=1e-5)
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed: JavaScript syntax not checked")
    script = re.search(r'<script id="renderer">(.*?)</script>', html, re.S).group(1)
    (tmp_path / "renderer.js").write_text(script, encoding="utf-8")
    check = subprocess.run([node, "--check", str(tmp_path / "renderer.js")], capture_output=True, text=True)
    assert check.returncode == 0, check.stderr


def test_gif_frames_change_over_time(spin_file, tmp_path):
    from PIL import Image, ImageChops
    out = tmp_path / "spin.gif"
    run = CliRunner().invoke(app, ["animate", str(spin_file), "--out", str(out), "--fps", "3", "--camera", "fixed"])
    assert run.exit_code == 0, run.output
    with Image.open(out) as im:
        assert im.n_frames == 4
        im.seek(0)
        first = im.convert("RGB")
        im.seek(im.n_frames - 1)
        last = im.convert("RGB")
    assert ImageChops.difference(first, last).getbbox() is not None


def test_mp4_frames_change_over_time_at_the_playback_rate(spin_file, tmp_path):
    """MP4 through the ffmpeg of imageio-ffmpeg, read back frame by frame with the same package:
    1 s of result at --speed 0.5 and 4 fps is 2 s of playback, 9 frames (t = 0, 0.125, ..., 1)."""
    imageio_ffmpeg = pytest.importorskip("imageio_ffmpeg", reason="MP4 needs rotorlab[video] (imageio-ffmpeg)")
    out = tmp_path / "spin.mp4"
    run = CliRunner().invoke(app, ["animate", str(spin_file), "--out", str(out), "--fps", "4", "--speed", "0.5",
                                   "--camera", "fixed"])
    assert run.exit_code == 0, run.output
    reader = imageio_ffmpeg.read_frames(str(out))
    meta = next(reader)
    frames = [np.frombuffer(f, np.uint8).reshape(meta["size"][1], meta["size"][0], 3).astype(int) for f in reader]
    assert len(frames) == 9 and meta["fps"] == pytest.approx(4.0)
    below_title = [f[meta["size"][1] // 8:] for f in frames]          # the title's clock changes anyway
    changed = [(np.abs(b - a).sum(axis=2) > 40).mean() for a, b in zip(below_title, below_title[1:])]
    assert min(changed) > 1e-3, changed          # the body turns by Ω Δt = 0.25 rad between frames
    assert [p.name for p in tmp_path.iterdir()] == ["spin.mp4"]       # no temporary file left


def test_mp4_without_an_encoder_is_one_line_naming_the_extra(spin_file, tmp_path, capsys, monkeypatch):
    import sys
    monkeypatch.setitem(sys.modules, "imageio_ffmpeg", None)         # `import imageio_ffmpeg` fails
    monkeypatch.setenv("PATH", str(tmp_path))                         # and no ffmpeg on PATH
    code = run_cli(["animate", str(spin_file), "--out", str(tmp_path / "spin.mp4")])
    text = " ".join(capsys.readouterr().err.split())
    assert code == 2 and text.count("error:") == 1 and "rotorlab[video]" in text, text
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("case", ["other-model", "corrupt", "missing", "suffix", "camera", "fps"])
def test_bad_input_is_one_line_and_leaves_no_file(case, spin_file, tmp_path, capsys):
    src = spin_file
    args = []
    out = tmp_path / "keep.html"
    out.write_text("the user's file", encoding="utf-8")
    if case == "other-model":
        args = ["--vehicle", "spherical-double-pendulum"]
    elif case == "corrupt":
        src = tmp_path / "bad.nc"
        src.write_bytes(b"CDF\x01 this is not a netCDF file")
    elif case == "missing":
        src = tmp_path / "nothing.nc"
    elif case == "suffix":
        out = tmp_path / "movie.avi"
    elif case == "camera":
        args = ["--camera", "orbit"]
    else:
        args = ["--fps", "inf"]
    code = run_cli(["animate", str(src), "--out", str(out), *args])     # the `rotorlab` entry point
    output = capsys.readouterr().err
    assert code == 2, output
    text = " ".join(output.split())           # the console wraps one message at its width
    assert text.startswith("error:") and text.count("error:") == 1 and "Traceback" not in text, output
    expected = {"other-model": "spherical-double-pendulum", "corrupt": "bad.nc", "missing": "nothing.nc",
                "suffix": ".avi", "camera": "orbit", "fps": "--fps"}[case]
    assert expected in text
    if case == "suffix":
        assert not out.exists()
    else:
        assert out.read_text(encoding="utf-8") == "the user's file"
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        {"keep.html", *(["bad.nc"] if case == "corrupt" else [])})


def _bending_page(tmp_path) -> Path:
    """A page of one beam on a body at rest whose tip bends down by 0, 0.2, 0.4 m over three frames."""
    from rotorlab.analysis.display_geometry import Shape
    from rotorlab.analysis.poses import BodyPoses
    from rotorlab.plots.animation import scene_data, write_html
    beam = Shape("arm", "beam", (0.5, 0.0, 0.0), tuple(map(tuple, np.eye(3))), (1.0, 0.05, 0.05))
    poses = BodyPoses(np.array([0.0, 0.5, 1.0]), ["arm"], np.zeros((3, 1, 3)), np.tile(np.eye(3), (3, 1, 1, 1)))

    def bend(verts):
        return np.array([verts + np.outer(verts[:, 0] ** 2, [0.0, 0.0, 0.4 * k]) for k in (0.0, 0.5, 1.0)])
    return write_html(scene_data([beam], poses, camera="fixed", deformations={0: bend}), tmp_path / "bend.html")


def test_animation_page_in_headless_chromium(chromium, spin_file, tmp_path):
    """The page in a real browser (CDP, tests/browser.py): no console errors; the canvas is drawn;
    pressing play moves the scene; the slider sets the time shown, to the frame's time."""
    from browser import Browser
    out = tmp_path / "spin.html"
    assert CliRunner().invoke(app, ["animate", str(spin_file), "--out", str(out), "--fps", "10"]).exit_code == 0
    times = _scene(out.read_text(encoding="utf-8"))["time"]
    background = np.array([0xF4, 0xF6, 0xF8])
    with Browser(chromium, 640, 480) as page:
        page.open(out, "#t=0")                   # opens paused at t = 0
        top = int(page.evaluate("document.getElementById('view').getBoundingClientRect().top")) + 2
        start = page.screenshot()[top:]
        drawn = np.abs(start - background).sum(axis=2) > 30
        assert drawn.mean() > 0.005, f"only {drawn.mean():.4%} of the canvas differs from the background"
        assert page.evaluate("document.getElementById('clock').textContent") == "t = 0.00 s"
        page.evaluate("document.getElementById('play').click()")
        page.evaluate("new Promise(r => { const t0 = performance.now(); (function wait() {"      # until it moves
                      " if (window.rotorlabScene.frame() > 1 || performance.now() - t0 > 20000) r();"
                      " else setTimeout(wait, 50); })(); })")
        later = page.screenshot()[top:]
        assert page.evaluate("window.rotorlabScene.frame()") > 1
        assert (np.abs(start - later).sum(axis=2) > 30).mean() > 0.001     # the body turned
        for k in (3, 7, len(times) - 1):          # the slider picks frame k: the clock shows its time
            shown = page.evaluate(f"(() => {{ const s = document.getElementById('slider'); s.value = '{k}';"
                                  "s.dispatchEvent(new Event('input')); "
                                  "return document.getElementById('clock').textContent; })()")
            assert shown == f"t = {times[k]:.2f} s"                  # a 1 s run: 2 decimals
        assert page.errors == []
        # a mesh with vertices per frame (a bending beam on a body at rest): the page draws the frames
        page.open(_bending_page(tmp_path), "#t=0")
        still = page.screenshot()[top:]
        page.evaluate("window.rotorlabScene.setFrame(2)")
        bent = page.screenshot()[top:]
        assert (np.abs(still - bent).sum(axis=2) > 30).mean() > 0.001
        assert page.errors == []
        page.evaluate("console.error('the check sees console errors')")      # the detector itself works
        page.evaluate("1")
        assert page.errors == ["the check sees console errors"]


def test_missing_chromium_without_root_is_a_skip_that_says_why(monkeypatch):
    import browser
    monkeypatch.setattr(browser, "_which", lambda: None)
    monkeypatch.setattr(browser.os, "geteuid", lambda: 1000)
    assert browser.find_chromium() is None
    assert "needs root and apt-get" in browser.MISSING_REASON and "apt-get install -y chromium" in browser.MISSING_REASON


def _with_geometry(tmp_path, geometry: str):
    """The free-rigid-body preset's file with a ``geometry`` section appended."""
    text = (Path(rotorlab.__file__).parent / "vehicles" / "free-rigid-body.yaml").read_text(encoding="utf-8")
    path = tmp_path / "shaped.yaml"
    path.write_text(text + "geometry:\n" + geometry, encoding="utf-8")
    return path


@pytest.mark.parametrize(("geometry", "message"), [
    ("  - {body: bdy, shape: sphere, radius: 0.3}\n", "geometry[0].body: unknown body 'bdy'"),
    ("  - {body: body, shape: cylinder, radius: 0.3}\n", "length"),
    ("  - {body: body, shape: sphere, radius: 0.3, size: [1, 1, 1]}\n", "size"),
    ("  - {body: body, shape: box, size: [1, 0, 1]}\n", "size"),
    ("  - {body: body, shape: sphere, radius: 0.1, position: nose}\n", "geometry[0].position"),
    ("  - {body: body, shape: beam, radius: 0.01}\n", "end: a beam needs radius and end"),
    ("  - {body: body, shape: beam, radius: 0.01, end: tail}\n", "geometry[0].end: body 'body' has no point 'tail'"),
    ("  - {body: body, shape: disc, radius: 0.2, length: 1}\n", "length: not a dimension of a disc"),
])
def test_bad_geometry_names_the_entry(tmp_path, geometry, message):
    with pytest.raises(SpecError, match=re.escape(message)):
        rotorlab.load_vehicle_spec(_with_geometry(tmp_path, geometry))


def test_shapes_in_the_file_replace_the_inertia_box_and_animate_old_results(spin_file, tmp_path):
    path = _with_geometry(tmp_path, "  - {body: body, shape: sphere, radius: 0.3, position: [0.1, 0, 0]}\n"
                                    "  - {body: body, shape: cylinder, radius: 0.05, length: 0.8,"
                                    " rotation: [{axis: y, angle_deg: 90}], color: '#888888'}\n")
    spec = rotorlab.load_vehicle_spec(path)
    assert spec.spec_hash() == rotorlab.load_vehicle_spec("free-rigid-body").spec_hash()   # pictures only
    shapes = display_geometry(spec)
    assert [s.kind for s in shapes] == ["sphere", "cylinder"]
    out = tmp_path / "shaped.html"
    run = CliRunner().invoke(app, ["animate", str(spin_file), "--vehicle", str(path), "--out", str(out)])
    assert run.exit_code == 0, run.output
    meshes = _scene(out.read_text(encoding="utf-8"))["meshes"]
    sphere = np.asarray(meshes[0]["verts"])
    assert np.allclose(np.linalg.norm(sphere - [0.1, 0, 0], axis=1), 0.3, atol=1e-5)
    cyl = np.asarray(meshes[1]["verts"])                   # turned 90° about y: its axis is body x
    assert np.allclose(np.abs(cyl[:, 0]), 0.4, atol=1e-5)
    assert np.allclose(np.hypot(cyl[:, 1], cyl[:, 2]), 0.05, atol=1e-5)
    assert meshes[1]["color"] == "#888888"


def test_a_beam_spans_its_two_ends_and_a_disc_lies_in_its_plane(tmp_path):
    """A ``beam`` from a point (0.3, 0.2, −0.1) to (−0.1, 0.5, 0.2) m, half-side 0.02 m: its drawn
    end faces are centred on the two given points and every vertex lies within the section's corner
    distance √2 × 0.02 m of the segment between them. A ``disc`` of radius 0.4 m turned 90° about x:
    every vertex at 0.4 m from its centre, in the body's x-z plane (its normal along body y)."""
    from rotorlab.plots.animation import _shape_mesh
    path = _with_geometry(tmp_path, "  - {body: body, shape: beam, radius: 0.02, position: [0.3, 0.2, -0.1],"
                                    " end: [-0.1, 0.5, 0.2]}\n"
                                    "  - {body: body, shape: disc, radius: 0.4, position: [0, 0, -0.2],"
                                    " rotation: [{axis: x, angle_deg: 90}]}\n")
    beam, disc = display_geometry(rotorlab.load_vehicle_spec(path))
    a, b = np.array([0.3, 0.2, -0.1]), np.array([-0.1, 0.5, 0.2])
    verts, faces = _shape_mesh(beam)
    first, last = verts[faces[-2]], verts[faces[-1]]
    np.testing.assert_allclose(sorted([first.mean(axis=0).tolist(), last.mean(axis=0).tolist()]),
                               sorted([a.tolist(), b.tolist()]), atol=1e-12)
    u = (b - a) / np.linalg.norm(b - a)
    along = (verts - a) @ u
    off_axis = np.linalg.norm((verts - a) - np.outer(along, u), axis=1)
    assert along.min() > -1e-12 and along.max() < np.linalg.norm(b - a) + 1e-12
    np.testing.assert_allclose(off_axis, np.sqrt(2) * 0.02, rtol=1e-12)
    verts, _ = _shape_mesh(disc)
    np.testing.assert_allclose(np.linalg.norm(verts - [0, 0, -0.2], axis=1), 0.4, rtol=1e-12)
    np.testing.assert_allclose(verts[:, 1], 0.0, atol=1e-12)
