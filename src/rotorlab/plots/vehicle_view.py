"""A still picture of a vehicle: its display geometry (:mod:`rotorlab.analysis.display_geometry`) at one
frame of an animation scene (:func:`rotorlab.plots.animation.scene_data`), drawn with matplotlib's 3-D
axes. Display axes: x north, −y (west), −z up (NED world drawn with up as up)."""

from __future__ import annotations

import numpy as np

from .style import figure, label, style

__all__ = ["plot_vehicle", "vehicle_scene"]

_FLIP = np.array([1.0, -1.0, -1.0])


def vehicle_scene(model, result, frame: int = 0) -> dict:
    """The animation scene of ``result``'s sample ``frame`` only (the vehicle's pose there)."""
    from ..analysis.display_geometry import display_geometry
    from ..analysis.poses import body_poses
    from .animation import scene_data
    poses = body_poses(model, result, np.array([frame]))
    shapes = display_geometry(model.spec, result.metadata.get("parameters"))
    return scene_data(shapes, poses, title=model.name, camera="fixed")


def plot_vehicle(scene: dict, frame: int = 0, *, out=None, title: str | None = None, elev: float = 22.0,
                 azim: float = -60.0):
    """The bodies of ``scene`` at ``frame`` as shaded polygons, centred on the first body, equal axes [m]."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    fig = figure((7.0, 6.0), margins=(0.1, 0.1, 0.1, 0.4))
    with style():
        ax = fig.add_subplot(projection="3d")
        ax.set_position((0.0, 0.0, 1.0, 0.93))
        polys, colours = [], []
        for mesh in scene["meshes"]:
            b = mesh["body"]
            R = np.asarray(scene["rot"][frame][b], float).reshape(3, 3)
            p = np.asarray(scene["pos"][frame][b], float)
            verts = (np.asarray(mesh["verts"], float) @ R.T + p) * _FLIP
            for f in mesh["faces"]:
                polys.append(verts[f])
                colours.append(mesh["color"])
        ax.add_collection3d(Poly3DCollection(polys, facecolors=colours, edgecolors="k", linewidths=0.25, alpha=0.85))
        centre = np.asarray(scene["pos"][frame][scene.get("trail_body", 0)], float) * _FLIP
        allv = np.vstack(polys) if polys else centre[None, :]
        half = 0.55 * float(np.max(np.ptp(allv, axis=0), initial=0.1)) or 0.1
        mid = 0.5 * (allv.max(axis=0) + allv.min(axis=0))
        ax.set_xlim(mid[0] - half, mid[0] + half)
        ax.set_ylim(mid[1] - half, mid[1] + half)
        ax.set_zlim(mid[2] - half, mid[2] + half)
        ax.set_box_aspect((1, 1, 1), zoom=1.15)
        ax.view_init(elev=elev, azim=azim)
        ax.set_xlabel(label("x north", "m"))
        ax.set_ylabel(label("−y west", "m"))
        ax.set_zlabel(label("−z up", "m"))
        ax.set_title(title or scene.get("title", ""))
    if out is not None:
        from .figure_file import save_figure
        save_figure(fig, out)
    return fig
