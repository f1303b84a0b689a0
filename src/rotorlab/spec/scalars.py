"""Scalar and vector fields of a vehicle description.

A *scalar* is either a number or the name of a declared parameter or input, so that any mass,
length, stiffness or coefficient can stay symbolic (for sweeps and identification) or be driven
by an input without rebuilding the model. Axes, by contrast, are always numbers.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Union

from pydantic import AfterValidator, BeforeValidator

__all__ = ["Scalar", "Vec3", "Axis", "NAME_PATTERN", "SymbolRef", "is_number", "unit_axis", "require_positive"]


class SymbolRef(str):
    """A scalar field that names a parameter or an input (checked against the vehicle)."""


def _mark(value):
    return SymbolRef(value) if isinstance(value, str) else value


def _mark_all(values):
    return [_mark(v) for v in values]

NAME_PATTERN = r"^[A-Za-z_][A-Za-z0-9_]{0,99}$"   # at most 100 characters (rotorlab.limits.MAX_NAME)
_NAME_RE = re.compile(NAME_PATTERN)


def _scalar(value):
    """Accept a finite number or a symbol name; reject booleans, NaN and other objects."""
    if isinstance(value, bool):
        raise ValueError(f"expected a number or a parameter/input name, got {value!r}")
    if isinstance(value, (int, float)):
        if not math.isfinite(value):
            raise ValueError(f"expected a finite number, got {value!r}")
        return float(value)
    if isinstance(value, str):
        text = value.strip()
        try:
            number = float(text)
        except ValueError:
            if not _NAME_RE.match(text):
                raise ValueError(
                    f"expected a number or a parameter/input name, got {value!r}"
                ) from None
            return text
        if not math.isfinite(number):
            raise ValueError(f"expected a finite number, got {value!r}")
        return number
    raise ValueError(f"expected a number or a parameter/input name, got {value!r}")


Scalar = Annotated[Union[float, str], BeforeValidator(_scalar), AfterValidator(_mark)]
"""A number, or the name of a parameter or input of the vehicle."""


def require_positive(value, name: str, unit: str = "") -> None:
    """ValueError unless a numeric scalar ``value`` is > 0 (a symbol name is checked once bound)."""
    if isinstance(value, float) and not value > 0:
        raise ValueError(f"{name} must be > 0{' ' + unit if unit else ''}, got {value!r}")


def _vec3(value):
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ValueError(f"expected a list of 3 values, got {value!r}")
    return [_scalar(v) for v in value]


Vec3 = Annotated[list[Union[float, str]], BeforeValidator(_vec3), AfterValidator(_mark_all)]
"""Three scalars (numbers or symbol names)."""


def unit_axis(value):
    """Validate a numeric, non-zero 3-vector and return it normalised to unit length."""
    if not isinstance(value, (list, tuple)) or len(value) != 3:
        raise ValueError(f"expected an axis of 3 numbers, got {value!r}")
    try:
        comps = [float(v) for v in value]
    except (TypeError, ValueError):
        raise ValueError(f"an axis must be 3 numbers, got {value!r}") from None
    if any(isinstance(v, bool) or not math.isfinite(c) for v, c in zip(value, comps)):
        raise ValueError(f"an axis must be 3 finite numbers, got {value!r}")
    norm = math.sqrt(sum(c * c for c in comps))
    if norm < 1e-12:
        raise ValueError(f"an axis must be non-zero, got {value!r}")
    return [c / norm for c in comps]


_NAMED_AXES = {"x": [1.0, 0.0, 0.0], "y": [0.0, 1.0, 0.0], "z": [0.0, 0.0, 1.0],
               "-x": [-1.0, 0.0, 0.0], "-y": [0.0, -1.0, 0.0], "-z": [0.0, 0.0, -1.0]}


def _axis(value):
    if isinstance(value, str):
        key = value.strip().lower()
        if key not in _NAMED_AXES:
            raise ValueError(f"expected an axis (3 numbers or one of x, y, z, -x, -y, -z), got {value!r}")
        return list(_NAMED_AXES[key])
    return unit_axis(value)


Axis = Annotated[list[float], BeforeValidator(_axis)]
"""A unit direction: three numbers (normalised on load) or ``"x"``, ``"-z"``, ..."""


def is_number(value) -> bool:
    """True when a scalar field holds a number rather than a symbol name."""
    return isinstance(value, float)

