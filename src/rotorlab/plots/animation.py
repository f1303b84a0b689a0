"""3-D animations of a result: a self-contained HTML page (canvas-2D renderer in embedded JavaScript,
no network), a GIF (matplotlib's Pillow writer) or an MP4 (matplotlib's ffmpeg writer, with the
ffmpeg of the ``imageio-ffmpeg`` wheel).

Data: the shapes of ``rotorlab.analysis.display_geometry`` in body axes, moved by the body poses of
``rotorlab.analysis.poses`` (world NED frame). Drawn with "up" = −z_NED: display axes (x, −y, −z).
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np

from ..analysis.display_geometry import Shape
from ..analysis.poses import BodyPoses
from ..errors import SpecError

__all__ = ["scene_data", "html_page", "write_html", "write_gif", "write_mp4", "write_animation", "ffmpeg_executable",
           "animate_result", "animate_mode", "SUFFIXES"]

SUFFIXES = (".html", ".gif", ".mp4")
_COLORS = ["#4c78a8", "#f58518", "#54a24b", "#e45756", "#72b7b2", "#b279a2", "#ff9da6", "#9d755d"]
_DISC_SEGMENTS = 32
_BEAM_SEGMENTS = 12


def _shape_mesh(shape: Shape) -> tuple[np.ndarray, list[list[int]]]:
    """Vertices (n, 3) in body axes and faces (vertex index lists) of one shape."""
    R = np.asarray(shape.rotation, float)
    c = np.asarray(shape.center, float)
    if shape.kind in ("cylinder", "sphere"):
        n = 16
        a = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
        rx, ry, rz = 0.5 * np.asarray(shape.size, float)
        if shape.kind == "cylinder":
            rings = [(-rz, 1.0), (rz, 1.0)]
        else:
            lat = np.linspace(-np.pi / 2, np.pi / 2, 9)
            rings = [(rz * np.sin(b), np.cos(b)) for b in lat]
        local = np.array([[rx * w * np.cos(t), ry * w * np.sin(t), z] for z, w in rings for t in a])
        faces = [[k * n + i, k * n + (i + 1) % n, (k + 1) * n + (i + 1) % n, (k + 1) * n + i]
                 for k in range(len(rings) - 1) for i in range(n)]
        if shape.kind == "cylinder":
            faces += [list(range(n))[::-1], list(range(n, 2 * n))]
    elif shape.kind == "beam":            # a square tube in _BEAM_SEGMENTS segments along x
        L, w, h = shape.size
        xs = np.linspace(-0.5 * L, 0.5 * L, _BEAM_SEGMENTS + 1)
        corners = [(-0.5 * w, -0.5 * h), (0.5 * w, -0.5 * h), (0.5 * w, 0.5 * h), (-0.5 * w, 0.5 * h)]
        local = np.array([[x, y, z] for x in xs for y, z in corners])
        faces = [[4 * k + i, 4 * k + (i + 1) % 4, 4 * (k + 1) + (i + 1) % 4, 4 * (k + 1) + i]
                 for k in range(_BEAM_SEGMENTS) for i in range(4)]
        faces += [[3, 2, 1, 0], [4 * _BEAM_SEGMENTS + i for i in range(4)]]
    elif shape.kind == "disc":
        a = np.linspace(0.0, 2 * np.pi, _DISC_SEGMENTS, endpoint=False)
        local = np.column_stack([shape.size[0] * np.cos(a), shape.size[0] * np.sin(a), np.zeros_like(a)])
        faces = [list(range(_DISC_SEGMENTS))]
    else:
        h = 0.5 * np.asarray(shape.size, float)
        local = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * h
        faces = [[0, 1, 3, 2], [4, 6, 7, 5], [0, 4, 5, 1], [2, 3, 7, 6], [0, 2, 6, 4], [1, 5, 7, 3]]
    return c + local @ R.T, faces


def scene_data(shapes: list[Shape], poses: BodyPoses, title: str = "", camera: str = "follow",
               speed: float = 1.0, fps: float = 25.0, trail_body: str | None = None,
               deformations: dict | None = None) -> dict:
    """The JSON-able scene: meshes in body axes, per-frame body poses, trail and settings.
    ``deformations`` maps a shape's index to a function of its body-axis vertices (nv, 3) giving
    them at every frame (N, nv, 3) (:func:`rotorlab.analysis.deformation.shape_deformations`);
    such a mesh carries its vertices per frame (``frames``)."""
    if camera not in ("follow", "fixed"):
        raise SpecError(f"--camera {camera!r}: use follow or fixed")
    index = {b: k for k, b in enumerate(poses.bodies)}
    meshes = []
    extent = 0.0
    deformations = deformations or {}
    for k, s in enumerate(shapes):
        if s.body not in index:
            raise SpecError(f"geometry on unknown body {s.body!r}; bodies: {', '.join(poses.bodies)}")
        verts, faces = _shape_mesh(s)
        extent = max(extent, float(np.abs(verts).max(initial=0.0)))
        mesh = {"body": index[s.body], "verts": np.round(verts, 5).tolist(), "faces": faces,
                "color": s.color or ("#bbbbbb" if s.kind == "disc" else _COLORS[index[s.body] % len(_COLORS)]),
                "alpha": 0.35 if s.kind == "disc" else 1.0, "name": s.source}
        if k in deformations:
            frames = np.asarray(deformations[k](verts), float)
            if frames.shape != (len(poses.time), *verts.shape):
                raise SpecError(f"deformation of shape {k} ({s.source}): {frames.shape} vertices, expected "
                                f"{(len(poses.time), *verts.shape)}")
            mesh["frames"] = np.round(frames, 5).tolist()
        meshes.append(mesh)
    trail = index.get(trail_body, 0) if trail_body else 0
    pos = poses.positions
    extent = max(extent + float(np.abs(pos - pos[:, trail:trail + 1]).max(initial=0.0)), 0.1)
    return {"title": title, "camera": camera, "speed": float(speed), "fps": float(fps),
            "bodies": poses.bodies, "meshes": meshes, "trail_body": trail,
            "time": np.round(poses.time, 6).tolist(),
            "pos": np.round(pos, 5).tolist(),
            "rot": np.round(poses.rotations.reshape(pos.shape[0], pos.shape[1], 9), 6).tolist(),
            "extent": round(extent, 5), "clock_digits": clock_digits(poses.time)}


def clock_digits(time) -> int:
    """Decimals of the clock: 2, or more for a short span (a mode's period), so that one hundredth of
    the span is shown (the clock of a 6 ms period counts in 0.1 ms)."""
    time = np.asarray(time, float)
    span = float(time[-1] - time[0]) if time.size > 1 else 0.0
    return 2 if not span > 0 else int(min(9, max(2, np.ceil(-np.log10(span / 100.0) - 1e-9))))


def _atomic_write(path: Path, write) -> Path:
    """Write through :func:`rotorlab.atomic_write.atomic_path`: an interrupted or failed write leaves
    no partial file and an existing file untouched."""
    from ..atomic_write import atomic_path
    path = Path(path)
    with atomic_path(path) as tmp:
        write(tmp)
    return path


def html_page(scene: dict) -> str:
    """The self-contained HTML page of ``scene`` as text (data and renderer inline, no external
    resources), e.g. for an ``<iframe srcdoc>`` of a report."""
    data = json.dumps(scene, separators=(",", ":")).replace("</", "<\\/")
    title = (scene.get("title") or "rotorlab animation").replace("&", "&amp;").replace("<", "&lt;")
    return _HTML.replace("__TITLE__", title).replace("__DATA__", data).replace("__SCRIPT__", _SCRIPT)


def write_html(scene: dict, out: str | Path) -> Path:
    """One self-contained HTML file (:func:`html_page`), written atomically."""
    html = html_page(scene)
    return _atomic_write(Path(out), lambda p: p.write_text(html, encoding="utf-8"))


def _world_faces(scene: dict, frame: int) -> list[tuple[np.ndarray, str, float]]:
    """Polygons (display axes) of every mesh at ``frame``."""
    flip = np.array([1.0, -1.0, -1.0])
    out = []
    for mesh in scene["meshes"]:
        b = mesh["body"]
        R = np.asarray(scene["rot"][frame][b]).reshape(3, 3)
        p = np.asarray(scene["pos"][frame][b])
        body = mesh["frames"][frame] if "frames" in mesh else mesh["verts"]
        verts = (np.asarray(body) @ R.T + p) * flip
        for f in mesh["faces"]:
            out.append((verts[f], mesh["color"], mesh["alpha"]))
    return out


def ffmpeg_executable() -> str:
    """The ffmpeg binary: the one the ``imageio-ffmpeg`` wheel ships (``pip install 'rotorlab[video]'``),
    else an ``ffmpeg`` on PATH."""
    try:
        import imageio_ffmpeg
        return imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        pass
    found = shutil.which("ffmpeg")
    if found is None:
        raise SpecError("MP4 output needs ffmpeg: pip install 'rotorlab[video]' (imageio-ffmpeg ships one) "
                        "or put ffmpeg on PATH")
    return found


def playback_fps(scene: dict) -> float:
    """Frames per second of a GIF/MP4: the scene's ``fps``, or fewer when the result has fewer samples
    than frames, so that one second of playback is always ``speed`` seconds of the result."""
    steps = np.diff(scene["time"])
    return scene["fps"] if steps.size == 0 else min(scene["fps"], scene["speed"] / float(np.median(steps)))


_AZIMUTH, _ELEVATION = -0.8, 0.45          # the camera of the HTML page when it opens [rad]
_LIGHT = np.array([0.3, 0.5, 0.81])


def _projector(target: np.ndarray, dist: float, size: float):
    """Perspective projection of display points (..., 3) to pixels (x right, y up) and depth, for the
    camera on a sphere of radius ``dist`` about ``target`` (the renderer of the HTML page)."""
    ce, se, ca, sa = np.cos(_ELEVATION), np.sin(_ELEVATION), np.cos(_AZIMUTH), np.sin(_AZIMUTH)
    eye = target + dist * np.array([ce * ca, ce * sa, se])
    f = (target - eye) / np.linalg.norm(target - eye)
    r = np.array([f[1], -f[0], 0.0])
    r /= np.linalg.norm(r) or 1.0
    u = np.cross(r, f)
    scale = 0.9 * size

    near = 0.01 * dist

    def project(P: np.ndarray) -> np.ndarray:
        """Pixels and depth; points behind the near plane (0.01 dist before the eye) are NaN."""
        d = np.asarray(P, float) - eye
        z = d @ f
        z = np.where(z > near, z, np.nan)
        q = np.stack([0.5 * size + scale * (d @ r) / z, 0.5 * size + scale * (d @ u) / z, z], axis=-1)
        far = np.abs(q[..., :2] - 0.5 * size).max(axis=-1) > 20 * size      # far outside the frame
        q[far] = np.nan
        return q
    return project


def _shade(color: str, light: float, alpha: float) -> tuple[float, float, float, float]:
    from matplotlib.colors import to_rgb
    return (*(light * np.asarray(to_rgb(color))), alpha)


def _write_frames(scene: dict, out: Path, make_writer, dpi: int) -> Path:
    """Draw every frame of ``scene`` and save it through ``make_writer(fps)``: the projection, shading
    and depth order of the HTML page's renderer (camera at its opening view, following the vehicle
    or framing the whole path), drawn as 2-D polygons (one draw per frame, artists made once)."""
    from matplotlib.collections import PolyCollection

    from .figure_file import pyplot
    plt = pyplot(True)
    flip = np.array([1.0, -1.0, -1.0])
    trail = np.asarray(scene["pos"])[:, scene["trail_body"]] * flip
    ext = scene["extent"]
    size = 5.0 * dpi                                   # pixels of the square frame
    fig = plt.figure(figsize=(5, 5), dpi=dpi, facecolor="#f4f6f8")
    ax = fig.add_axes((0, 0, 1, 1))
    ax.set_xlim(0, size)
    ax.set_ylim(0, size)
    ax.set_axis_off()
    lo, hi = trail.min(axis=0), trail.max(axis=0)
    fixed_target, fixed_dist = 0.5 * (lo + hi), 3 * ext + 1.5 * float((hi - lo).max(initial=0.0))
    bodies = PolyCollection([], edgecolors=(0, 0, 0, 0.35), linewidths=0.5, zorder=3)    # over axes and trail
    ax.add_collection(bodies)
    (path_line,) = ax.plot([], [], color="#c0392b", lw=1.2, zorder=2)
    axes = [(ax.plot([], [], color=c, lw=1.5, zorder=1)[0], ax.text(0, 0, n, color=c, fontsize=9, zorder=1))
            for n, c in (("x", "#d62728"), ("y", "#2ca02c"), ("z", "#1f77b4"))]
    title = fig.text(0.02, 0.98, "", va="top", fontsize=9)
    fig.text(0.02, 0.02, f"world axes at the origin: x north, y east, z down, {0.5 * ext:.3g} m long; "
                         f"camera {scene['camera']}", fontsize=7, color="#555555")
    digits = scene.get("clock_digits", 2)

    def draw(frame: int) -> None:
        project = _projector(trail[frame], 3 * ext, size) if scene["camera"] == "follow" else \
            _projector(fixed_target, fixed_dist, size)
        faces = []
        for verts, color, alpha in _world_faces(scene, frame):
            q = project(verts)
            if not np.all(np.isfinite(q)):              # (partly) behind the camera: not drawn
                continue
            n = np.cross(verts[1] - verts[0], verts[2] - verts[0])
            light = 0.55 + 0.45 * abs(float(n @ _LIGHT)) / (float(np.linalg.norm(n)) or 1.0)
            faces.append((float(q[:, 2].mean()), q[:, :2], _shade(color, light, alpha)))
        faces.sort(key=lambda item: -item[0])          # far to near: the painter's algorithm
        bodies.set_verts([q for _d, q, _c in faces])
        bodies.set_facecolor([c for _d, _q, c in faces])
        tr = project(trail[:frame + 1])
        path_line.set_data(tr[:, 0], tr[:, 1])
        origin = project(np.zeros(3))
        for k, (line, label) in enumerate(axes):
            tip = np.zeros(3)
            tip[k] = 0.5 * ext
            q = project(tip * flip)
            shown = bool(np.all(np.isfinite(origin)) and np.all(np.isfinite(q)))
            line.set_data([origin[0], q[0]] if shown else [], [origin[1], q[1]] if shown else [])
            label.set_visible(shown)
            if shown:
                label.set_position((q[0] + 3, q[1] + 3))
        title.set_text(f"{scene['title']}  t = {scene['time'][frame]:.{digits}f} s")

    def save(tmp: Path) -> None:
        writer = make_writer(playback_fps(scene))
        with writer.saving(fig, str(tmp), dpi):
            for frame in range(len(scene["time"])):
                draw(frame)
                writer.grab_frame(facecolor=fig.get_facecolor())

    try:
        _atomic_write(out, save)
    finally:
        plt.close(fig)
    return out


def write_gif(scene: dict, out: str | Path, dpi: int = 80) -> Path:
    """An animated GIF of the scene (400×400 pixels at the default dpi; matplotlib, Pillow writer)."""
    from matplotlib import animation
    return _write_frames(scene, Path(out), lambda fps: animation.PillowWriter(fps=fps), dpi)


def write_mp4(scene: dict, out: str | Path, dpi: int = 80) -> Path:
    """An H.264 MP4 of the scene (matplotlib, the ffmpeg of :func:`ffmpeg_executable`; 400×400 pixels
    at the default dpi, yuv420p so that common players open it)."""
    import matplotlib
    from matplotlib import animation
    exe = ffmpeg_executable()

    def writer(fps: float):
        matplotlib.rcParams["animation.ffmpeg_path"] = exe
        return animation.FFMpegWriter(fps=fps, codec="libx264", extra_args=["-pix_fmt", "yuv420p"])

    return _write_frames(scene, Path(out), writer, dpi)


def write_animation(scene: dict, out: str | Path) -> Path:
    """HTML, GIF or MP4 by the suffix of ``out``."""
    suffix = Path(out).suffix.lower()
    if suffix == ".html":
        return write_html(scene, out)
    if suffix == ".gif":
        return write_gif(scene, out)
    if suffix == ".mp4":
        return write_mp4(scene, out)
    raise SpecError(f"--out {out}: unsupported animation format {suffix!r}; use {' or '.join(SUFFIXES)}")


_HTML = """<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>__TITLE__</title>
<style>
body{margin:0;font:14px sans-serif;background:#fff;color:#222}
#bar{display:flex;gap:8px;align-items:center;padding:6px}
#slider{flex:1}
canvas{display:block;width:100vw;height:calc(100vh - 44px);cursor:grab;background:#f4f6f8}
</style></head>
<body>
<div id="bar"><button id="play">pause</button><input id="slider" type="range" min="0" value="0" step="1">
<span id="clock">t = 0.00 s</span><span>__TITLE__</span></div>
<canvas id="view"></canvas>
<script id="scene-data" type="application/json">__DATA__</script>
<script id="renderer">__SCRIPT__</script>
</body></html>
"""

_SCRIPT = r"""
"use strict";
(function () {
  const S = JSON.parse(document.getElementById("scene-data").textContent);
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const slider = document.getElementById("slider");
  const clock = document.getElementById("clock");
  const button = document.getElementById("play");
  const n = S.time.length;
  slider.max = String(Math.max(n - 1, 0));
  let frame = 0, playing = n > 1, azim = -0.8, elev = 0.45, last = null, acc = 0;
  let dragging = false, mx = 0, my = 0;
  // NED world to display axes with z up: (x, -y, -z)
  function disp(p) { return [p[0], -p[1], -p[2]]; }
  const trailAll = S.pos.map(function (f) { return disp(f[S.trail_body]); });
  let lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  trailAll.forEach(function (p) { for (let k = 0; k < 3; k++) { lo[k] = Math.min(lo[k], p[k]); hi[k] = Math.max(hi[k], p[k]); } });
  function target() {
    if (S.camera === "follow" || n === 0) return n ? trailAll[frame] : [0, 0, 0];
    return [0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2])];
  }
  function radius() {
    if (S.camera === "follow") return 3 * S.extent;
    let d = 0; for (let k = 0; k < 3; k++) d = Math.max(d, hi[k] - lo[k]);
    return 3 * S.extent + 1.5 * d;
  }
  function resize() {
    const r = window.devicePixelRatio || 1;
    canvas.width = Math.max(1, Math.floor(canvas.clientWidth * r));
    canvas.height = Math.max(1, Math.floor(canvas.clientHeight * r));
  }
  // camera: orbit about the target; returns a projector of display points to [sx, sy, depth]
  function camera() {
    const t = target(), dist = radius();
    const ce = Math.cos(elev), se = Math.sin(elev), ca = Math.cos(azim), sa = Math.sin(azim);
    const eye = [t[0] + dist * ce * ca, t[1] + dist * ce * sa, t[2] + dist * se];
    const f = [t[0] - eye[0], t[1] - eye[1], t[2] - eye[2]];
    const fl = Math.hypot(f[0], f[1], f[2]); f[0] /= fl; f[1] /= fl; f[2] /= fl;
    let r = [f[1], -f[0], 0]; const rl = Math.hypot(r[0], r[1]) || 1; r[0] /= rl; r[1] /= rl;
    const u = [r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]];
    const scale = 0.9 * Math.min(canvas.width, canvas.height);
    return function (p) {
      const d = [p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]];
      const zf = d[0] * f[0] + d[1] * f[1] + d[2] * f[2], z = Math.max(zf, 1e-6);
      const x = d[0] * r[0] + d[1] * r[1] + d[2] * r[2];
      const y = d[0] * u[0] + d[1] * u[1] + d[2] * u[2];
      // the 4th entry: in front of the near plane (points behind the camera are not drawn)
      return [canvas.width / 2 + scale * x / z, canvas.height / 2 - scale * y / z, z, zf > 0.01 * dist];
    };
  }
  function world(mesh, k) {
    const R = S.rot[k][mesh.body], p = S.pos[k][mesh.body];
    return (mesh.frames ? mesh.frames[k] : mesh.verts).map(function (v) {
      return disp([R[0] * v[0] + R[1] * v[1] + R[2] * v[2] + p[0],
                   R[3] * v[0] + R[4] * v[1] + R[5] * v[2] + p[1],
                   R[6] * v[0] + R[7] * v[1] + R[8] * v[2] + p[2]]);
    });
  }
  function shade(hex, w) {
    const c = parseInt(hex.slice(1), 16);
    const ch = [(c >> 16) & 255, (c >> 8) & 255, c & 255].map(function (x) { return Math.round(x * w); });
    return "rgb(" + ch.join(",") + ")";
  }
  function line(P, a, b, color, width) {
    const A = P(a), B = P(b);
    if (!A[3] || !B[3]) return;
    ctx.strokeStyle = color; ctx.lineWidth = width; ctx.beginPath();
    ctx.moveTo(A[0], A[1]); ctx.lineTo(B[0], B[1]); ctx.stroke();
  }
  function draw() {
    ctx.fillStyle = "#f4f6f8"; ctx.fillRect(0, 0, canvas.width, canvas.height);
    if (!n) return;
    const P = camera(), L = 0.5 * S.extent, o = [0, 0, 0];
    // the world (NED) axes at the origin: x north red, y east green, z down blue
    [[[L, 0, 0], "#d62728", "x"], [[0, L, 0], "#2ca02c", "y"], [[0, 0, L], "#1f77b4", "z"]].forEach(function (a) {
      const tip = disp(a[0]); line(P, o, tip, a[1], 2);
      const q = P(tip); if (!q[3]) return; ctx.fillStyle = a[1]; ctx.font = "14px sans-serif"; ctx.fillText(a[2], q[0] + 3, q[1] - 3);
    });
    ctx.strokeStyle = "#c0392b"; ctx.lineWidth = 1.5; ctx.beginPath();
    let pen = false;
    for (let k = 0; k <= frame; k++) {
      const q = P(trailAll[k]);
      if (!q[3]) { pen = false; continue; }
      if (pen) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]);
      pen = true;
    }
    ctx.stroke();
    const polys = [];
    S.meshes.forEach(function (m) {
      const w = world(m, frame);
      m.faces.forEach(function (face) {
        const pts = face.map(function (i) { return w[i]; });
        const a = pts[0], b = pts[1], c = pts[2];
        const e1 = [b[0] - a[0], b[1] - a[1], b[2] - a[2]], e2 = [c[0] - a[0], c[1] - a[1], c[2] - a[2]];
        const nrm = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
        const nl = Math.hypot(nrm[0], nrm[1], nrm[2]) || 1;
        const light = 0.55 + 0.45 * Math.abs((0.3 * nrm[0] + 0.5 * nrm[1] + 0.81 * nrm[2]) / nl);
        const proj = pts.map(P);
        if (!proj.every(function (q) { return q[3]; })) return;
        let depth = 0; proj.forEach(function (q) { depth += q[2]; });
        polys.push({ proj: proj, depth: depth / proj.length, color: shade(m.color, light), alpha: m.alpha });
      });
    });
    polys.sort(function (p, q) { return q.depth - p.depth; });
    polys.forEach(function (poly) {
      ctx.globalAlpha = poly.alpha; ctx.fillStyle = poly.color; ctx.beginPath();
      poly.proj.forEach(function (q, i) { if (i) ctx.lineTo(q[0], q[1]); else ctx.moveTo(q[0], q[1]); });
      ctx.closePath(); ctx.fill(); ctx.globalAlpha = 1; ctx.strokeStyle = "rgba(0,0,0,0.35)"; ctx.lineWidth = 0.5; ctx.stroke();
    });
    clock.textContent = "t = " + S.time[frame].toFixed(S.clock_digits || 2) + " s";
    slider.value = String(frame);
  }
  // playback by simulated time (speed x wall time), so that uneven frame spacing plays true to time
  function tick(now) {
    if (playing && n > 1) {
      if (last !== null) acc += S.speed * (now - last) / 1000;
      const span = S.time[n - 1] - S.time[0];
      if (acc > span) { acc = 0; frame = 0; }
      while (frame < n - 1 && S.time[frame + 1] - S.time[0] <= acc) frame++;
      draw();                       // paused: drawn only when something changes (no idle CPU)
    }
    last = now; window.requestAnimationFrame(tick);
  }
  button.addEventListener("click", function () {
    playing = !playing; button.textContent = playing ? "pause" : "play"; acc = S.time[frame] - S.time[0];
  });
  slider.addEventListener("input", function () {
    frame = parseInt(slider.value, 10) || 0; acc = S.time[frame] - S.time[0]; playing = false; button.textContent = "play"; draw();
  });
  canvas.addEventListener("mousedown", function (e) { dragging = true; mx = e.clientX; my = e.clientY; });
  window.addEventListener("mouseup", function () { dragging = false; });
  window.addEventListener("mousemove", function (e) {
    if (!dragging) return;
    azim -= 0.01 * (e.clientX - mx); elev = Math.max(-1.5, Math.min(1.5, elev + 0.01 * (e.clientY - my)));
    mx = e.clientX; my = e.clientY; draw();
  });
  window.addEventListener("resize", function () { resize(); draw(); });
  window.rotorlabScene = { data: S, setFrame: function (k) { frame = k; draw(); }, frame: function () { return frame; } };
  // a link to a moment: page.html#t=1.5 opens paused at the frame nearest t = 1.5 s
  const m = /t=([-+0-9.eE]+)/.exec(window.location.hash);
  if (m && n) {
    const want = parseFloat(m[1]);
    let best = 0; for (let k = 1; k < n; k++) if (Math.abs(S.time[k] - want) < Math.abs(S.time[best] - want)) best = k;
    frame = best; acc = S.time[best] - S.time[0]; playing = false; button.textContent = "play";
  }
  resize(); draw(); window.requestAnimationFrame(tick);
})();
"""


def animate_result(model, result, out: str | Path, *, speed: float = 1.0, fps: float = 25.0,
                   camera: str = "follow") -> Path:
    """Write the animation of ``result`` (a run of ``model``) to ``out`` (.html or .gif): the bodies
    at ``fps`` frames per second of playback, ``speed`` times real time."""
    from ..analysis.deformation import shape_deformations
    from ..analysis.display_geometry import display_geometry
    from ..analysis.poses import frame_states, frame_times, poses_at
    if Path(out).suffix.lower() not in SUFFIXES:
        raise SpecError(f"--out {out}: unsupported animation format {Path(out).suffix!r}; use {' or '.join(SUFFIXES)}")
    if camera not in ("follow", "fixed"):
        raise SpecError(f"--camera {camera!r}: use follow or fixed")
    if len(result) == 0:
        raise SpecError("the result has no samples to animate")
    t, X, U, p = frame_states(model, result, frame_times(result.time, fps, speed))
    poses = poses_at(model, t, X, U, p)
    shapes = display_geometry(model.spec, dict(zip(model.parameter_names, np.asarray(p, float).tolist())))
    scene = scene_data(shapes, poses, title=f"{model.name}", camera=camera, speed=speed, fps=fps,
                       deformations=shape_deformations(model, shapes, t, X, U, p))
    return write_animation(scene, out)


def animate_mode(model, motion, out: str | Path, *, playback_period: float = 2.0) -> Path:
    """Write the animation of a mode (:func:`rotorlab.analysis.mode_shapes.mode_motion`) to ``out``:
    one period of the mode, played in ``playback_period`` seconds, looped, fixed camera; the clock
    shows the time within the period."""
    from ..analysis.deformation import shape_deformations
    from ..analysis.display_geometry import display_geometry
    if Path(out).suffix.lower() not in SUFFIXES:
        raise SpecError(f"--out {out}: unsupported animation format {Path(out).suffix!r}; use {' or '.join(SUFFIXES)}")
    m = motion.mode
    zeta = 0.0 if m.stability == "neutral" else m.damping_ratio
    kind = (f"f = {m.damped_frequency / (2 * np.pi):.4g} Hz, ζ = {zeta:.3g}" if m.pair
            else f"real, λ = {m.eigenvalue.real:.4g} 1/s")
    title = f"{model.name} mode {motion.index}: {kind} (largest displacement {motion.displacement:.3g} m)"
    speed = motion.period / playback_period
    fps = (motion.time.size - 1) / playback_period
    shapes = display_geometry(model.spec, dict(zip(model.parameter_names, np.asarray(motion.p, float).tolist())))
    scene = scene_data(shapes, motion.poses, title=title, camera="fixed", speed=speed, fps=fps,
                       deformations=shape_deformations(model, shapes, motion.time, motion.X, motion.U, motion.p))
    return write_animation(scene, out)
