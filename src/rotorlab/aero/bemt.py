"""Blade element momentum theory (BEMT) for axial flight, with Prandtl tip and root losses.

For each annulus at r = y/R (local solidity σ(r) = N_b c(r)/(π R), pitch θ(r) = θ_0 + θ_tw(r)):

    dC_T = 4 F λ (λ − λ_c) r dr                        (momentum, Leishman 2006 eq. 3.124)
    dC_T = ½ σ a (θ r² − λ r) dr                       (blade element, linear lift)
  ⇒ λ(r) = sqrt((σa/(16F) − λ_c/2)² + σ a θ r/(8F)) − (σa/(16F) − λ_c/2)       (eq. 3.131)

    F = F_tip F_root,  F_tip = (2/π) acos exp(−N_b (1 − r)/(2 r φ)),
                       F_root = (2/π) acos exp(−N_b (r − r_0)/(2 r φ)),  φ = λ/r

solved by fixed-point iteration on F (unrolled in the graph, so derivatives stay exact). Power:
dC_P = λ dC_T + ½ σ C_d r³ dr, C_d = cd0 + cd1 α + cd2 α², α = θ − φ. With the losses off and
uniform chord and ideal twist the same equations give uniform inflow λ = sqrt(C_T/2) exactly.
``extra_inflow`` adds an imposed axial velocity ratio per annulus (the upper wake on a lower rotor).
"""

from __future__ import annotations

import math
from functools import lru_cache

import casadi as ca
import numpy as np

from ..spec.rotor import RotorSpec

__all__ = ["annuli", "annulus_inflow", "bemt_expressions", "bemt_function"]


def annuli(rotor: RotorSpec, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Mid-points and widths of ``n`` equal annuli between the root cut-out and the tip."""
    edges = np.linspace(rotor.root_cutout, 1.0, n + 1)
    return 0.5 * (edges[1:] + edges[:-1]), np.diff(edges)


def annulus_inflow(rotor: RotorSpec, r: float, theta_0, lambda_c, iterations: int = 25,
                   tip_loss: bool = True, root_loss: bool = True):
    """Total inflow ratio λ(r) = λ_c + λ_i(r) and the Prandtl factor F of one annulus at r (axial
    flight, eq. 3.131 of Leishman 2006 with F by fixed-point iteration), and F.

    Momentum with the annulus' own mass flow, dC_T = 4F|λ|(λ − λ_c) r dr, equals BET,
    dC_T = (σa/2)(θr² − λr) dr. For flow down through the annulus (λ ≥ 0: hover and climb with
    positive thrust, and the windmill state of a negative-thrust annulus in a strong downwash such
    as a lower rotor's root) that is eq. 3.131, λ = √(b² + σaθr/8F) − b, b = σa/16F − λ_c/2. When
    that root is negative or complex (e.g. a negative collective in hover, where eq. 3.131 alone
    gives NaN, or a spurious positive thrust for small negative θ) the flow is up through the annulus
    and λ = b' − √(b'² − σaθr/8F), b' = σa/16F + λ_c/2: the mirror image (θ, λ_c, λ) → −(θ, λ_c, λ)."""
    sigma = rotor.blades * rotor.chord_at(r) / (math.pi * rotor.radius)
    theta = theta_0 + rotor.twist_at(r) - rotor.airfoil.alpha_zero_lift
    use_root = bool(root_loss and rotor.root_cutout > 0)
    fn = _annulus_function(int(rotor.blades), float(rotor.root_cutout), int(iterations), bool(tip_loss), use_root)
    lam, F = fn(r, sigma, rotor.airfoil.lift_slope, theta, lambda_c)
    return lam, F


@lru_cache(maxsize=64)
def _annulus_function(blades: int, root_cutout: float, iterations: int, tip_loss: bool,
                      use_root: bool) -> ca.Function:
    """``annulus(r, σ, a, θ, λ_c) -> (λ, F)``: the fixed-point iteration of :func:`annulus_inflow`
    built once per rotor layout and iteration count. Calling it on symbols inlines the same
    operations (the graph is unchanged), at C++ instead of Python speed: building a 400-annulus
    rotor took minutes when every annulus re-ran the iteration in Python."""
    r, sigma, a, theta, lambda_c = (ca.SX.sym(n) for n in ("r", "sigma", "a", "theta", "lambda_c"))
    F = 1.0
    lam = None
    for _ in range(iterations if (tip_loss or use_root) else 1):
        load = sigma * a * theta * r / (8 * F)
        b_down = sigma * a / (16 * F) - lambda_c / 2
        # eq. 3.131's root is real and >= 0 iff load >= 0, or b < 0 with a real root
        down = ca.logic_or(load >= 0, ca.logic_and(b_down < 0, b_down**2 + load >= 0))
        s = ca.if_else(down, 1.0, -1.0)                  # direction of the flow through the annulus
        b_s = sigma * a / (16 * F) - s * lambda_c / 2
        lam = s * (ca.sqrt(ca.fmax(b_s**2 + s * load, 0.0)) - b_s)
        if not (tip_loss or use_root):
            break
        phi = ca.fmax(ca.fabs(lam) / r, 1e-9)
        F = 1.0
        if tip_loss:
            F = F * (2 / math.pi) * ca.acos(ca.exp(-blades * (1 - r) / (2 * r * phi)))
        if use_root:
            F = F * (2 / math.pi) * ca.acos(ca.exp(-blades * (r - root_cutout) / (2 * r * phi)))
    return ca.Function("annulus", [r, sigma, a, theta, lambda_c], [lam, ca.SX(F)],
                       ["r", "sigma", "a", "theta", "lambda_c"], ["lambda", "F"])


def bemt_expressions(rotor: RotorSpec, theta_0, lambda_c, n_annuli: int = 50, iterations: int = 25,
                     extra_inflow=None, losses: bool | None = None) -> dict:
    """BEMT quantities as CasADi expressions of the collective θ_0 [rad] and climb ratio λ_c = V_c/(ΩR).

    Returns a dict with ``CT``, ``CP`` (= C_Q), ``CP_induced``, ``CP_profile`` and per-annulus
    ``r``, ``lambda``, ``dCT``, ``dCP``, ``F``, ``alpha``.
    """
    r, dr = annuli(rotor, n_annuli)
    af = rotor.airfoil
    a = af.lift_slope
    use_tip = rotor.tip_loss if losses is None else losses
    use_root = (rotor.root_loss and rotor.root_cutout > 0) if losses is None else (losses and rotor.root_cutout > 0)
    out = {k: [] for k in ("lambda", "dCT", "dCP", "dCPi", "dCP0", "F", "alpha")}
    for k, (rk, drk) in enumerate(zip(r, dr)):
        sigma = rotor.blades * rotor.chord_at(rk) / (math.pi * rotor.radius)
        theta = theta_0 + rotor.twist_at(rk) - af.alpha_zero_lift
        lc = lambda_c + (extra_inflow[k] if extra_inflow is not None else 0)
        lam, F = annulus_inflow(rotor, rk, theta_0, lc, iterations, use_tip, use_root)
        phi = lam / rk
        alpha = theta + af.alpha_zero_lift - phi
        cl = a * (alpha - af.alpha_zero_lift)
        if af.cl_max is not None:
            cl = ca.fmin(ca.fmax(cl, -af.cl_max), af.cl_max)
        cd = af.cd0 + af.cd1 * alpha + af.cd2 * alpha**2
        dCT = 0.5 * sigma * cl * rk**2 * drk
        dCPi = lam * dCT
        dCP0 = 0.5 * sigma * cd * rk**3 * drk
        for key, val in (("lambda", lam), ("dCT", dCT), ("dCP", dCPi + dCP0), ("dCPi", dCPi), ("dCP0", dCP0),
                         ("F", F), ("alpha", alpha)):
            out[key].append(val)
    res = {k: ca.vertcat(*v) for k, v in out.items()}
    res["r"] = r
    res["CT"] = ca.sum1(res["dCT"])
    res["CP"] = ca.sum1(res["dCP"])
    res["CP_induced"] = ca.sum1(res["dCPi"])
    res["CP_profile"] = ca.sum1(res["dCP0"])
    return res


@lru_cache(maxsize=64)
def bemt_function(rotor: RotorSpec, n_annuli: int = 50, iterations: int = 25, with_extra: bool = False,
                  losses: bool | None = None) -> ca.Function:
    """Cached ``bemt(theta_0, lambda_c[, extra_inflow]) -> (CT, CP, lambda, dCT, dCP)``."""
    th = ca.SX.sym("theta_0")
    lc = ca.SX.sym("lambda_c")
    extra = ca.SX.sym("extra", n_annuli) if with_extra else None
    e = bemt_expressions(rotor, th, lc, n_annuli, iterations, extra, losses)
    ins = [th, lc] + ([extra] if with_extra else [])
    names = ["theta_0", "lambda_c"] + (["extra_inflow"] if with_extra else [])
    return ca.Function("bemt", ins, [e["CT"], e["CP"], e["lambda"], e["dCT"], e["dCP"]],
                       names, ["CT", "CP", "lambda", "dCT", "dCP"])
