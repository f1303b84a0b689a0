"""The table of load types: description class and load function of every ``loads[].type``.

One explicit table instead of registration by import side effects. :func:`rotorlab.build_model`
looks up the types a vehicle uses, imports only their load functions, builds the environment
(atmosphere, wind) once if one of them needs it, and passes both into the equation builder
(:func:`rotorlab.mbd.build.build_functions`). A vehicle without aerodynamic loads therefore loads no
aerodynamics module.

A load function is ``fn(spec, ctx) -> list[BodyWrench]`` (:mod:`rotorlab.mbd.loads`): the wrenches
of one load description on named bodies, written in CasADi operations. A new load type is a
description class (:func:`rotorlab.spec.register_load_spec`) plus one entry here, either in
:data:`LOAD_TYPES` (shipped types) or through :func:`register_load_type` (user extensions).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from dataclasses import dataclass

from .errors import BuildError
from .spec.coaxial_loads import RotorCoaxialLoadSpec
from .spec.drivetrain import DrivetrainSpec
from .spec.empennage import LiftingSurfaceLoadSpec
from .spec.fuselage import FuselageAeroLoadSpec
from .spec.loads import BladeLiftLoadSpec, ForceLoadSpec, FuselageDragLoadSpec, TorqueLoadSpec
from .spec.propeller import PropellerLoadSpec
from .spec.report_loads import ReportHelicopterLoadSpec
from .spec.rotor_loads import RotorBladeLoadSpec, RotorDiscLoadSpec

__all__ = ["LoadType", "LOAD_TYPES", "register_load_type", "register_load_model", "load_functions",
           "needs_environment"]


@dataclass(frozen=True)
class LoadType:
    """One row of the table: a load description class and where its load function lives.

    Attributes
    ----------
    spec : type
        The pydantic description class (its ``type`` literal is the key of :data:`LOAD_TYPES`).
    module, function : str
        ``module.function`` is the load function; imported when a vehicle uses the type.
    environment : bool
        The load reads the atmosphere (``ctx.air_density``) or the wind (``ctx.wind``).
    """

    spec: type
    module: str
    function: str
    environment: bool = True

    def load_function(self) -> Callable:
        return getattr(importlib.import_module(self.module), self.function)


LOAD_TYPES: dict[str, LoadType] = {
    "force": LoadType(ForceLoadSpec, "rotorlab.mbd.loads", "force_load", environment=False),
    "torque": LoadType(TorqueLoadSpec, "rotorlab.mbd.loads", "torque_load", environment=False),
    "blade_lift": LoadType(BladeLiftLoadSpec, "rotorlab.mbd.loads", "blade_lift_load", environment=False),
    "fuselage_drag": LoadType(FuselageDragLoadSpec, "rotorlab.aero.fuselage", "fuselage_drag_load"),
    "rotor_disc": LoadType(RotorDiscLoadSpec, "rotorlab.aero.rotor_loads", "rotor_disc_load"),
    "rotor_blade": LoadType(RotorBladeLoadSpec, "rotorlab.aero.rotor_loads", "rotor_blade_load"),
    "rotor_coaxial": LoadType(RotorCoaxialLoadSpec, "rotorlab.aero.coaxial_loads", "rotor_coaxial_load"),
    "fuselage_aero": LoadType(FuselageAeroLoadSpec, "rotorlab.aero.fuselage", "fuselage_aero_load"),
    "lifting_surface": LoadType(LiftingSurfaceLoadSpec, "rotorlab.aero.empennage", "lifting_surface_load"),
    "propeller": LoadType(PropellerLoadSpec, "rotorlab.aero.propeller", "propeller_load", environment=False),
    "drivetrain": LoadType(DrivetrainSpec, "rotorlab.aero.drivetrain", "drivetrain_load"),
    "report_helicopter_loads": LoadType(ReportHelicopterLoadSpec, "rotorlab.aero.report_helicopter",
                                        "report_helicopter_load", environment=False),
}

_USER: dict[str, tuple[type, Callable, bool]] = {}


def _type_name(spec_cls: type) -> str:
    return spec_cls.model_fields["type"].annotation.__args__[0]


def register_load_type(spec_cls: type, function: Callable, *, environment: bool = True) -> None:
    """Add a user load type: ``function(spec, ctx) -> list[BodyWrench]`` implements ``spec_cls``.

    ``spec_cls`` must also be registered as a description (:func:`rotorlab.spec.register_load_spec`)
    so that vehicle files can name it.
    """
    _USER[_type_name(spec_cls)] = (spec_cls, function, bool(environment))


def register_load_model(spec_cls: type) -> Callable:
    """Decorator form of :func:`register_load_type` (the former ``rotorlab.mbd.loads.register_load_model``)."""
    def deco(fn):
        register_load_type(spec_cls, fn)
        return fn
    return deco


def _entry(load) -> tuple[type, Callable, bool]:
    name = load.type
    if name in _USER:
        return _USER[name]
    row = LOAD_TYPES.get(name)
    if row is None:
        raise BuildError(f"no load function for load type {name!r} (known: {', '.join(sorted(LOAD_TYPES))})")
    return row.spec, row.load_function(), row.environment


def load_functions(loads) -> dict[str, Callable]:
    """Load function of every type in ``loads`` (descriptions), by type name; imports only those."""
    out: dict[str, Callable] = {}
    for load in loads:
        if load.type not in out:
            spec_cls, fn, _env = _entry(load)
            if not isinstance(load, spec_cls):
                raise BuildError(f"load type {load.type!r}: expected a {spec_cls.__name__}, got {type(load).__name__}")
            out[load.type] = fn
    return out


def needs_environment(loads) -> bool:
    """Whether any of ``loads`` reads the atmosphere or the wind."""
    return any(_entry(load)[2] for load in loads)
