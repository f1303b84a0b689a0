"""rotorlab: rotorcraft as multibody systems — one graph of equations for simulation and analysis.

>>> import rotorlab
>>> model = rotorlab.load("flapping-rotor-demo")
>>> model.nv                       # 6 fuselage + 4 flap degrees of freedom
10
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Union

from . import _compat
from .errors import (
    BuildError,
    DimensionError,
    IntegrationError,
    RotorlabError,
    RotorlabWarning,
    SpecError,
    UnsupportedJointError,
)
from .provenance import __version__

if TYPE_CHECKING:
    from .model import Model, build_model
    from .spec import VehicleSpec, load_spec  # noqa: F401
    from .vehicles import load_preset, preset_names  # noqa: F401

__all__ = [
    "load", "load_vehicle_spec", "Model", "build_model", "VehicleSpec", "preset_names",
    "Result", "sweep", "RotorlabError", "RotorlabWarning", "SpecError", "BuildError", "DimensionError",
    "IntegrationError", "UnsupportedJointError", "__version__",
]


# numpy, casadi, pydantic and the engine load on first use (``rotorlab --help`` stays fast)
_LAZY = {"Model": ".model", "build_model": ".model", "VehicleSpec": ".spec", "load_spec": ".spec",
         "load_preset": ".vehicles", "preset_names": ".vehicles", "load_vehicle_spec": ".vehicles"}


def load(preset_or_path: Union[str, Path, VehicleSpec], *, formulation: str | None = None) -> Model:
    """Build the model of a preset name, a vehicle file, or a :class:`VehicleSpec` (``formulation``:
    'tree' or 'lagrange', default the description's; docs/formulations.md)."""
    from .model import build_model
    from .vehicles import load_vehicle_spec
    return build_model(load_vehicle_spec(preset_or_path), formulation=formulation)


def __getattr__(name):
    if name in _LAZY:
        import importlib
        return getattr(importlib.import_module(_LAZY[name], __name__), name)
    if name == "Result":
        from .sim.result import Result
        return Result
    if name == "sweep":     # the function rotorlab.sweeps.sweep (imported on first use: xarray is heavy)
        from .sweeps import sweep
        return sweep
    raise AttributeError(f"module 'rotorlab' has no attribute {name!r}")


_compat.install_module_aliases()
