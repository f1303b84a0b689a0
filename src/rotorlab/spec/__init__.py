"""Declarative vehicle descriptions (pydantic): bodies, joints, loads, parameters and inputs."""

from .body import BodySpec, InertiaSpec
from .coaxial_loads import RotorCoaxialLoadSpec
from .drivetrain import DrivetrainSpec
from .empennage import LiftingSurfaceLoadSpec
from .flexible import BeamSpec, FlexibleBodySpec
from .fuselage import FuselageAeroLoadSpec
from .io import load_spec, parse_spec, spec_from_dict
from .joints import (
                     FixedJointSpec,
                     FreeJointSpec,
                     PrescribedJointSpec,
                     PrismaticJointSpec,
                     RevoluteJointSpec,
                     SpringSpec,
                     UniversalJointSpec,
)
from .loads import FuselageDragLoadSpec, LoadSpecBase, RotorWakeSpec, load_spec_types, register_load_spec
from .propeller import PropellerLoadSpec  # noqa: F401  (registers propeller)
from .report_loads import ReportHelicopterLoadSpec  # noqa: F401  (registers report_helicopter_loads)
from .rotor import AirfoilSpec, RotorSpec
from .rotor_loads import RotorBladeLoadSpec, RotorDiscLoadSpec
from .vehicle import InputSpec, ParameterSpec, SimulationDefaults, VehicleSpec

__all__ = [
    "BodySpec", "InertiaSpec", "BeamSpec", "FlexibleBodySpec", "load_spec", "parse_spec", "spec_from_dict",
    "FixedJointSpec", "FreeJointSpec", "PrescribedJointSpec", "PrismaticJointSpec",
    "RevoluteJointSpec", "SpringSpec", "UniversalJointSpec", "LoadSpecBase", "load_spec_types",
    "register_load_spec", "AirfoilSpec", "RotorSpec", "RotorBladeLoadSpec", "RotorDiscLoadSpec", "RotorCoaxialLoadSpec", "LiftingSurfaceLoadSpec", "RotorWakeSpec", "DrivetrainSpec", "FuselageAeroLoadSpec", "FuselageDragLoadSpec", "InputSpec", "ParameterSpec", "SimulationDefaults", "VehicleSpec",
]
