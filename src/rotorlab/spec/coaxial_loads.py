"""Description of the coaxial rotor load (``loads:`` type ``rotor_coaxial``)."""

from __future__ import annotations

from typing import Literal, Union

from pydantic import Field, model_validator

from .joints import AxisAngle
from .loads import LoadSpecBase, register_load_spec
from .rotor import RotorSpec, WakeContraction
from .rotor_loads import InflowDistribution
from .scalars import Scalar, Vec3

__all__ = ["RotorCoaxialLoadSpec"]


@register_load_spec
class RotorCoaxialLoadSpec(LoadSpecBase):
    """A counter-rotating coaxial pair on one shaft: the upper hub at ``hub_point``, the lower hub
    ``spacing`` [m] further along +z_S (below). Loads of both rotors act on ``body``."""

    type: Literal["rotor_coaxial"]
    body: str
    hub_point: Union[str, Vec3] = Field(default_factory=lambda: [0.0, 0.0, 0.0],
                                        description="Upper hub on the body [m]")
    hub_rotation: list[AxisAngle] = Field(default_factory=list, description="Shaft frame S in the body")
    upper: RotorSpec
    lower: RotorSpec
    spacing: float = Field(gt=0, description="Distance from the upper to the lower hub along +z_S [m]")
    wake_contraction: WakeContraction = Field(
        0.7071067811865476,
        description="Radius of the upper wake at the lower rotor, r_c = R_c/R_upper [-] (ideal far wake 1/√2), or "
                    "'actuator_disc': the actuator-disc slipstream's radius at ζ = spacing/R_upper, "
                    "r_c = (1 + ζ/√(ζ² + 1))^(−1/2) (docs/rotors.md)")
    lower_inflow: Literal["two_zone", "single_stream_tube"] = Field(
        "two_zone", description="Lower-rotor momentum model: 'two_zone' (inner part in the upper wake and outer part "
                                "each with its own stream tube and uniform induced velocity) or 'single_stream_tube' "
                                "(ideal coaxial momentum theory: one stream tube over the whole lower disc that "
                                "takes in the upper wake, one uniform induced velocity; docs/rotors.md)")
    inflow_distribution: InflowDistribution = Field(
        "uniform", description="Static first-harmonic inflow distribution of both rotors, as for rotor_disc: "
                               "'uniform', 'drees', 'coleman', 'pitt_peters_static'. Upper rotor: its uniform v_u "
                               "becomes v_u (1 + k_x r cos ψ_w + k_y r sin ψ_w); lower rotor: the linear part is "
                               "added to its own induced velocity only, with the disc-mean of its own induced "
                               "velocity as λ_0 (the upper wake's excess w_x stays as it is; docs/rotors.md)")
    rotor_speed: Scalar = Field(description="Upper rotor speed Ω_u [rad/s]")
    lower_rotor_speed: Scalar | None = Field(None, description="Lower rotor speed [rad/s] (default: Ω_u)")
    collective_upper: Scalar = Field(0.0, description="Upper collective θ_0u [rad]")
    collective_lower: Scalar = Field(0.0, description="Lower collective θ_0l [rad]")
    cyclic_cos: Scalar = Field(0.0, description="Cyclic θ_1c [rad] in the upper rotor's azimuth (one swashplate tilt for both)")
    cyclic_sin: Scalar = Field(0.0, description="Cyclic θ_1s [rad] in the upper rotor's azimuth; the lower rotor, whose "
                                               "azimuth runs the other way, gets the same physical tilt (−θ_1s)")
    density: Scalar | None = Field(None, description="Air density [kg/m^3]; default: the atmosphere at the hub")
    ground_effect: bool = Field(False, description="Cheeseman-Bennett ground effect on the lower rotor's inflow")
    radial_points: int = Field(8, ge=2, le=40)
    azimuth_points: int = Field(12, ge=4, le=72)
    wake_edge_width: float = Field(0.03, gt=0, description="Width of the smoothed wake boundary, fraction of R [-]")

    @model_validator(mode="after")
    def _counter_rotating(self):
        if self.upper.rotation == self.lower.rotation:
            raise ValueError(f"lower.rotation: a coaxial pair counter-rotates; both rotors have rotation {self.upper.rotation}")
        return self
