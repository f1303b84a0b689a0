"""Display geometry of a vehicle: shapes attached to bodies, derived from the description's data.

Shapes of the description's ``geometry`` (``rotorlab.spec.geometry``) are drawn as given; a flexible
body is drawn as a thin beam along its span (bent over a run: ``rotorlab.analysis.deformation``); every
other body is drawn as the homogeneous box with the same principal moments of inertia and the same
mass (for a box of sides a, b, c: I_1 = m (b² + c²)/12, ..., so a² = 6 (I_2 + I_3 − I_1)/m), along
its principal axes; a rotor load adds its rotor: a ``rotor_disc`` its disc (radius R, at the hub
point, shaft frame from ``hub_rotation``), a ``rotor_blade`` the blade as a flat strip from the
root cut-out to the tip with the rotor's mean chord. Body axes, metres.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..spec.flexible import FlexibleBodySpec
from ..spec.joints import rotation_matrix
from ..spec.vehicle import VehicleSpec

__all__ = ["Shape", "display_geometry", "equivalent_box"]

#: smallest drawn side [m] (a point mass, or a slender body's thickness)
MIN_SIDE = 0.01


@dataclass(frozen=True)
class Shape:
    """One drawable shape on ``body``: ``kind`` ``box``, ``cylinder`` (axis z), ``sphere`` or ``beam``
    (a box in segments along x, so that it can be drawn bent) (``size`` = extents along its axes) or
    ``disc`` (``size`` = [radius, radius, 0]); ``center`` in body axes, ``rotation`` the shape axes to
    body axes."""

    body: str
    kind: str
    center: tuple[float, float, float]
    rotation: tuple[tuple[float, float, float], ...]
    size: tuple[float, float, float]
    source: str = field(default="", compare=False)   # where the shape comes from (for legends)
    color: str | None = field(default=None, compare=False)


def equivalent_box(mass: float, inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Sides (3,) [m] and principal axes (3×3, columns in body axes) of the homogeneous box with the
    given mass [kg] and inertia matrix about the centre of mass [kg m²]. Moments that violate the
    triangle inequality (impossible for a real body) give the smallest side ``MIN_SIDE``."""
    J = 0.5 * (np.asarray(inertia, float) + np.asarray(inertia, float).T)
    moments, axes = np.linalg.eigh(J)
    if mass <= 0 or not np.all(np.isfinite(moments)) or moments.max() <= 0:
        return np.full(3, MIN_SIDE), np.eye(3)
    total = moments.sum()
    sq = 6.0 * (total - 2.0 * moments) / mass      # a_i² = 6 (I_j + I_k − I_i)/m
    sides = np.sqrt(np.clip(sq, MIN_SIDE ** 2, None))
    if np.linalg.det(axes) < 0:
        axes[:, 2] *= -1.0
    return sides, axes


def _value(x, params: dict[str, float], inputs: dict[str, float]) -> float:
    if isinstance(x, str):
        if x in params:
            return float(params[x])
        return float(inputs.get(x, 0.0))
    return float(x)


def _frame_along(direction: np.ndarray) -> np.ndarray:
    """A rotation (columns: shape axes in body axes) whose x axis is ``direction``."""
    x = direction / np.linalg.norm(direction)
    helper = np.array([0.0, 0.0, 1.0]) if abs(x[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    y = np.cross(helper, x)
    y /= np.linalg.norm(y)
    return np.column_stack([x, y, np.cross(x, y)])


def display_geometry(spec: VehicleSpec, parameters: dict[str, float] | None = None,
                     inputs: dict[str, float] | None = None) -> list[Shape]:
    """The shapes of every body and rotor of ``spec`` (parameter values from ``parameters``,
    default: the description's)."""
    params = {p.name: float(p.value) for p in spec.parameters}
    params.update(parameters or {})
    ins = {i.name: float(i.default) for i in spec.inputs}
    ins.update(inputs or {})
    shapes: list[Shape] = []
    bodies = {b.name: b for b in spec.bodies}
    explicit = {g.body for g in spec.geometry}
    def located(where) -> np.ndarray:
        xyz = bodies[g.body].points[where] if isinstance(where, str) else where
        return np.array([_value(c, params, ins) for c in xyz], float)

    for g in spec.geometry:           # shapes given in the description replace the inertia box
        pos = located(g.position)
        if g.shape == "beam":         # shape x along the beam from position to end, square section 2r
            end = located(g.end)
            length = float(np.linalg.norm(end - pos))
            rot = _frame_along(end - pos)
            shapes.append(Shape(g.body, "beam", tuple((pos + end) / 2), tuple(map(tuple, rot)),
                                (length, 2.0 * g.radius, 2.0 * g.radius), "description", g.color))
            continue
        shapes.append(Shape(g.body, g.shape, tuple(pos), tuple(map(tuple, rotation_matrix(g.rotation))),
                            g.dimensions(), "description", g.color))
    for b in spec.bodies:
        if b.name in explicit:
            continue
        if isinstance(b, FlexibleBodySpec):    # a beam along its x axis from the clamped root (undeformed)
            L = float(b.beam.length)
            side = max(MIN_SIDE, L / 40)
            shapes.append(Shape(b.name, "beam", (L / 2, 0.0, 0.0), ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
                                (L, side, side), "beam"))
            continue
        I = b.inertia
        v = {k: _value(getattr(I, k), params, ins) for k in ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")}
        J = np.array([[v["ixx"], -v["ixy"], -v["ixz"]], [-v["ixy"], v["iyy"], -v["iyz"]],
                      [-v["ixz"], -v["iyz"], v["izz"]]])
        sides, axes = equivalent_box(_value(b.mass, params, ins), J)
        shapes.append(Shape(b.name, "box", (0.0, 0.0, 0.0), tuple(map(tuple, axes)), tuple(sides),
                            "inertia"))
    for load in spec.loads:
        kind = getattr(load, "type", "")
        if kind not in ("rotor_disc", "rotor_blade", "rotor_coaxial") or getattr(load, "body", None) not in bodies:
            continue
        if kind in ("rotor_disc", "rotor_coaxial"):
            hub = load.hub_point
            center = bodies[load.body].points.get(hub) if isinstance(hub, str) else hub
            center = np.array([_value(c, params, ins) for c in (center or (0.0, 0.0, 0.0))])
            rot = np.array(rotation_matrix(load.hub_rotation))
            discs = [(load.rotor, center, "")] if kind == "rotor_disc" else \
                [(load.upper, center, " upper"), (load.lower, center + rot[:, 2] * float(load.spacing), " lower")]
            for rotor, c, tag in discs:      # the lower hub of a coaxial pair lies spacing along +z_S
                R = _value(rotor.radius, params, ins)
                shapes.append(Shape(load.body, "disc", tuple(c), tuple(map(tuple, rot)), (R, R, 0.0),
                                    f"rotor {load.name}{tag}"))
        else:
            rotor = load.rotor.with_values(lambda name: _value(name, params, ins))
            R = float(rotor.radius)
            root = np.array([_value(c, params, ins) for c in load.root_point])
            rot = np.array(rotation_matrix(getattr(load, "blade_rotation", []) or []))
            r0 = float(rotor.root_cutout)
            chord = rotor.chord if not isinstance(rotor.chord, tuple) else \
                float(np.mean([s.value for s in rotor.chord]))
            center = root + rot @ np.array([0.5 * (1.0 + r0) * R, 0.0, 0.0])
            shapes.append(Shape(load.body, "box", tuple(center), tuple(map(tuple, rot)),
                                ((1.0 - r0) * R, float(chord), MIN_SIDE), f"blade {load.name}"))
    return shapes
