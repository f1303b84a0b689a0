"""Display geometry in a vehicle description: shapes attached to bodies, for pictures only.

The shapes do not enter the dynamics (mass and inertia stay the body's own) and not the description's
hash. A body with shapes of its own is drawn with them instead of its equivalent-inertia box
(``rotorlab.analysis.display_geometry``).
"""

from __future__ import annotations

from typing import Literal, Union

from pydantic import BaseModel, ConfigDict, Field, model_validator

from .joints import AxisAngle

__all__ = ["GeometrySpec"]


class GeometrySpec(BaseModel):
    """One shape on ``body``: a ``box`` (``size`` = sides along its x, y, z [m]), a ``cylinder``
    (``radius``, ``length`` along its z [m]), a ``sphere`` (``radius``) or a ``disc`` (``radius``,
    normal along its z), centred at ``position`` (a named point of the body or coordinates from the
    centre of mass, body axes [m]) and turned by ``rotation`` (fixed axis-angle rotations, shape
    axes to body axes); or a ``beam`` of square section 2 ``radius`` from ``position`` to ``end``
    (an arm or a strut between two points of the body)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    body: str
    shape: Literal["box", "cylinder", "sphere", "disc", "beam"]
    size: list[float] | None = Field(None, description="Box sides [m] (box only)")
    radius: float | None = Field(None, description="Radius [m] (cylinder, sphere, disc; half the side of a beam)")
    length: float | None = Field(None, description="Length along the shape's z [m] (cylinder)")
    position: Union[str, list[float]] = Field(default_factory=lambda: [0.0, 0.0, 0.0])
    end: Union[str, list[float], None] = Field(None, description="The beam's other end: a point or coordinates [m]")
    rotation: list[AxisAngle] = Field(default_factory=list)
    color: str | None = Field(None, pattern=r"^#[0-9a-fA-F]{6}$", description="Fill colour #rrggbb")

    @model_validator(mode="after")
    def _check_dimensions(self):
        need = {"box": ("size",), "cylinder": ("radius", "length"), "sphere": ("radius",), "disc": ("radius",),
                "beam": ("radius", "end")}[self.shape]
        if self.shape == "beam" and self.rotation:
            raise ValueError("rotation: a beam is oriented by its two ends (position, end), not rotated")
        for name in ("size", "radius", "length", "end"):
            value = getattr(self, name)
            if name in need and value is None:
                raise ValueError(f"{name}: a {self.shape} needs {' and '.join(need)}")
            if name not in need and value is not None:
                raise ValueError(f"{name}: not a dimension of a {self.shape} (give {' and '.join(need)})")
        if self.size is not None and (len(self.size) != 3 or min(self.size) <= 0):
            raise ValueError(f"size: three sides > 0 m, got {self.size}")
        for name in ("radius", "length"):
            value = getattr(self, name)
            if value is not None and not value > 0:
                raise ValueError(f"{name}: must be > 0 m, got {value}")
        for name in ("position", "end"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, str) and len(value) != 3:
                raise ValueError(f"{name}: a point name or three coordinates, got {value}")
        return self

    def dimensions(self) -> tuple[float, float, float]:
        """Extents along the shape's axes [m] (box sides; cylinder 2r, 2r, length; sphere 2r each)."""
        if self.shape == "box":
            return tuple(self.size)
        if self.shape == "disc":
            return (self.radius, self.radius, 0.0)      # as the drawing's disc: [radius, radius, 0]
        if self.shape == "beam":
            raise ValueError("a beam's length is the distance between its ends: see display_geometry")
        d = 2.0 * self.radius
        return (d, d, self.length if self.shape == "cylinder" else d)
