"""Coaxial rotors in axial flight by BEMT: the lower rotor inside the upper rotor's contracted wake.

The upper rotor is analysed as isolated (the lower rotor's influence on it is small at the usual
spacings and is neglected, as in Leishman & Syal's BEMT). Its wake, carrying the volume flow
Q_u = ∫ λ_u 2 r dr (per unit πR²ΩR), has contracted to the radius r_c at the lower rotor, so the lower
annuli with r < r_c see the extra axial inflow λ_w = Q_u / r_c² on top of the climb inflow, and the
annuli outside r_c see only the climb inflow.

r_c is the rotor description's ``wake_contraction``: a number, or ``actuator_disc`` for the radius of
a uniformly loaded actuator disc's slipstream at the spacing ζ = z/R (:func:`actuator_disc_contraction`).

References
----------
.. [1] Leishman & Syal, "Figure of merit definition for coaxial rotors", JAHS 53(3), 2008.
.. [2] Leishman, Principles of Helicopter Aerodynamics, 2nd ed. (2006), section 3.3 and 2.16.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca

from ..spec.rotor import CoaxialSpec, RotorSpec
from .bemt import annuli, bemt_expressions

__all__ = ["coaxial_expressions", "coaxial_function", "actuator_disc_contraction", "wake_contraction_at"]


def actuator_disc_contraction(zeta: float) -> float:
    """Radius r_w/R of a uniformly loaded actuator disc's slipstream at the distance ζ = z/R below the
    disc, from the on-axis induced velocity of the disc (vortex-cylinder model),
    w(z) = v_i (1 + z/√(z² + R²)), and continuity of the stream tube (v_i πR² = w π r_w²):

        r_w/R = (1 + ζ/√(ζ² + 1))^(−1/2),   1 at the disc, → 1/√2 far downstream.

    Leishman, Principles of Helicopter Aerodynamics, 2nd ed. (2006), ch. 2-3 (momentum theory,
    the actuator disc's induced velocity on the axis)."""
    if isinstance(zeta, (int, float)) and zeta < 0:
        raise ValueError(f"actuator_disc_contraction: the distance below the disc ζ = {zeta} must be >= 0")
    return (1.0 + zeta / (zeta * zeta + 1.0) ** 0.5) ** -0.5       # ζ may be a graph symbol (radius a parameter)


def wake_contraction_at(wake_contraction: float | str, zeta: float) -> float:
    """The upper wake's radius r_c = R_c/R at the lower rotor, ζ = z/R below the upper rotor:
    ``wake_contraction`` itself if it is a number, :func:`actuator_disc_contraction` (ζ) for
    ``"actuator_disc"``."""
    if isinstance(wake_contraction, str):
        if wake_contraction != "actuator_disc":
            raise ValueError(f"wake_contraction: {wake_contraction!r} is not a wake contraction; "
                             "give a number r_c in (0, 1] or 'actuator_disc'")
        return actuator_disc_contraction(zeta)
    return float(wake_contraction)


def coaxial_expressions(upper: RotorSpec, coax: CoaxialSpec, theta_u, theta_l, lambda_c,
                        n_annuli: int = 50, iterations: int = 25, outer_iterations: int = 1) -> dict:
    """CT, CP of both rotors (each on its own disc area, tip speed ΩR of the upper rotor).

    ``outer_iterations`` > 1 adds the lower rotor's induced velocity at the upper disc,
    δ λ_l with δ = 1 − z/√(z² + 1) (on-axis actuator-disc estimate), solved by fixed-point
    iteration; 1 (default) keeps the upper rotor isolated as in Leishman & Syal.
    """
    r_u, dr_u = annuli(upper, n_annuli)
    r_l, dr_l = annuli(coax.lower, n_annuli)
    z = coax.spacing
    rc = wake_contraction_at(coax.wake_contraction, z)
    inside = ca.DM([1.0 if r < rc else 0.0 for r in r_l])
    # on-axis induced velocity of a uniformly loaded actuator disc at a distance z upstream:
    # w(z) = v (1 − z/√(z² + R²)), so the lower rotor adds δ λ_l to the upper rotor's inflow
    delta = 1.0 - z / (z * z + 1.0) ** 0.5
    lam_lu = 0
    for _ in range(outer_iterations):
        up = bemt_expressions(upper, theta_u, lambda_c, n_annuli, iterations,
                              extra_inflow=[lam_lu] * n_annuli if outer_iterations > 1 else None)
        flow = ca.sum1(up["lambda"] * ca.DM(2 * r_u * dr_u))   # λ is the total inflow through the disc
        lam_w = flow / rc**2                            # contracted upper wake at the lower rotor
        extra = inside * lam_w
        lo = bemt_expressions(coax.lower, theta_l, lambda_c, n_annuli, iterations,
                              extra_inflow=[extra[k] for k in range(n_annuli)])
        own_l = lo["lambda"] - extra - lambda_c               # the lower rotor's own induced inflow
        mean_l = ca.sum1(own_l * ca.DM(2 * r_l * dr_l)) / (1 - coax.lower.root_cutout**2)
        lam_lu = delta * mean_l
    return {"CT_upper": up["CT"], "CP_upper": up["CP"], "CT_lower": lo["CT"], "CP_lower": lo["CP"],
            "lambda_upper": up["lambda"], "lambda_lower": lo["lambda"], "wake_inflow": lam_w}


@lru_cache(maxsize=32)
def coaxial_function(upper: RotorSpec, coax: CoaxialSpec, n_annuli: int = 50, iterations: int = 25) -> ca.Function:
    """``coax(theta_upper, theta_lower, lambda_c) -> (CT_u, CP_u, CT_l, CP_l)``."""
    tu, tl, lc = ca.SX.sym("theta_upper"), ca.SX.sym("theta_lower"), ca.SX.sym("lambda_c")
    e = coaxial_expressions(upper, coax, tu, tl, lc, n_annuli, iterations)
    return ca.Function("coax", [tu, tl, lc], [e["CT_upper"], e["CP_upper"], e["CT_lower"], e["CP_lower"]],
                       ["theta_upper", "theta_lower", "lambda_c"], ["CT_upper", "CP_upper", "CT_lower", "CP_lower"])
