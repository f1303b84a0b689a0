"""Rotor loads in the engine graph: blade-element theory with momentum inflow, disc and blade modes.

Shaft frame S (origin at the hub, z_S along the shaft, thrust along −z_S); the rotor turns about
+z_S with sense s = ``rotor.rotation``. Azimuth ψ is measured from the −x_S axis (aft) in the
direction of rotation, so ψ = 90° is the advancing side when the hub moves along +x_S:

    e_r = (−cos ψ, −s sin ψ, 0),   e_t = (sin ψ, −s cos ψ, 0),   z_S = (0, 0, 1)

A blade element at y = r R moves relative to the air with V = v_hub + (ω_S + sΩ z_S) × y e_r − v_i z_S
(v_i the induced velocity, down through the disc). With U_T = V·e_t, the downwash through the disc
w = −V·z_S, φ = atan2(w, U_T), α = θ − φ, θ = θ_0 + θ_tw(r) + θ_1c cos ψ + θ_1s sin ψ:

    dF = ½ ρ (U_T² + w²) c [C_l(α) l + C_d(α) d] dy,   l = (−w e_t − U_T z_S)/U,  d = (−U_T e_t + w z_S)/U

(lift normal and drag parallel to the relative wind in the e_t–z_S plane; radial flow ignored).
``rotor_disc`` averages N_b dF and y e_r × dF over azimuth (trapezoid, exact for harmonics below the
number of points) and span (Gauss-Legendre): thrust, in-plane H and Y forces, the roll and pitch
moments of the lift asymmetry, and the torque (rigid blades; flapping blades: see "Flapping").
With ``integration: closed_form`` the same integrals are done analytically in second-order
small-angle theory (:mod:`rotorlab.aero.disc_closed_form`; ~40× fewer graph operations).
The uniform induced velocity solves Glauert's momentum equation
λ_i = C_T / (2 sqrt(μ² + (λ_c + λ_i)²)) jointly with the linear-lift BET thrust
C_T = (σa/2) ∫ [θ(r)(r² + μ²/2) − λ r] dr over the blade (σ(r) under the integral for a chord table;
damped Newton iterations unrolled in the graph). Ground effect (Cheeseman & Bennett 1955):
v_i,IGE = v_i (1 − (R/4h)²), h the hub height.

``inflow: pitt_peters`` (``rotor_disc`` only) replaces the uniform v_i by the three-state dynamic
inflow of :mod:`rotorlab.aero.inflow`, v_i(r, ψ) = ΩR (λ_0 + λ_1c r cos ψ + λ_1s r sin ψ): the load
declares the auxiliary states ``<name>.lambda_0``, ``.lambda_1s``, ``.lambda_1c`` (``<name>`` the
load's ``name``, else ``rotor``, with a number appended when taken) and sets their rates from the
thrust and first-moment harmonics C_T, C_1s = s M_x,S/(ρA(ΩR)²R), C_1c = −M_y,S/(ρA(ΩR)²R) of the
same quadrature. With ``ground_effect`` the Cheeseman-Bennett factor scales the induced velocity
seen by the blades (the states keep the out-of-ground-effect wake, as in the uniform model).

``inflow_distribution`` (with ``inflow: uniform``; ``drees``, ``coleman``, ``pitt_peters_static``)
distributes the uniform λ_0 as the static first harmonic λ_0 (1 + k_x r cos ψ_w + k_y r sin ψ_w),
ψ_w = ψ − ψ_d from the downstream azimuth ψ_d of the in-plane relative wind
(:func:`rotorlab.aero.inflow.linear_inflow_harmonics`; zero in hover). λ_0 is the same momentum
solution (with ``flapping`` solved with the distributed inflow in the harmonic balance). A
``rotor_blade`` finds ψ_w from the wind at its root: μ cos ψ_w = −v·x_b/ΩR, μ sin ψ_w = s v·y_b/ΩR.

Flapping (``rotor_disc`` with ``flapping:``)
--------------------------------------------
Without ``flapping`` the blades are rigid (hingeless, β ≡ 0). With it, every blade is a rigid line
outboard of a flap hinge at r_K = e R e_r, with flap inertia I_β = ∫x² dm and first moment
S_β = ∫x dm about the hinge (x from the hinge along the blade) and a hinge spring K_β. Its flap
angle β (positive tip up, towards −z_S; a right-handed rotation about the hinge axis h = s e_t)
places the blade along and normal to

    e_b = cos β e_r − sin β z_S,    z_b = sin β e_r + cos β z_S     ((e_b, h, z_b) right-handed)

and is taken as the first harmonic β(ψ) = β_0 + β_1c cos ψ + β_1s sin ψ, with β̇ = Ω dβ/dψ and
β̈ = Ω² d²β/dψ². β_1c > 0 tilts the tip-path plane forward (blade high over the tail, ψ = 0),
β_1c < 0 aft ("flap-back"); β_1s > 0 raises the blade on the advancing side (ψ = 90°), i.e. tilts
the plane towards the retreating side.

*Assumption (quasi-steady flapping):* the flap mode (natural frequency ≈ ν Ω, aerodynamic damping
γ Ω/16, i.e. a time constant 16/(γΩ) ≈ 0.06 s for γ = 6, Ω = 45 rad/s) is fast compared with the
body motion, so β follows the instantaneous state: it is solved in the graph at every evaluation,
not integrated. Body angular *accelerations*, hub linear acceleration and blade weight are left
out of the flap equation (S_β g/(I_β Ω²) ≈ 2·10⁻³ rad of coning for the preset), as are higher
harmonics of β (the 2/rev response is attenuated by ≈ 1/(3Ω²)).

*Kinematics.* In the shaft frame S, which turns with the body at ω = (p, q, r) (S axes), the blade
point at x from the hinge is at r_K + x e_b and moves relative to S with ṙ_K + x ė_b,

    ṙ_K = e R Ω e_t,   ė_b = −β̇ z_b + Ω cos β e_t,
    ë_b = −β̈ z_b − β̇² e_b − 2Ωβ̇ sin β e_t − Ω² cos β e_r

(de_r/dψ = e_t, de_t/dψ = −e_r, ψ̇ = Ω). Its absolute acceleration with ω constant is
a_K + x A_b, where a_K = −eRΩ² e_r + 2ω × ṙ_K + ω × (ω × r_K) and
A_b = ë_b + 2ω × ė_b + ω × (ω × e_b).

*Aerodynamics.* The blade elements lie on the flapped blade: the element at span station
y = rR (x = y − eR) has V = v_hub + ω × (r_K + x e_b) + ṙ_K + x ė_b − v_i z_S, which contains the
flapping velocity −x β̇ z_b and, through z_b, the tilt of the blade into the radial flow
(V·z_b ∋ β V·e_r, the μβ cos ψ term); U_T = V·e_t, w = −V·z_b and the section force
(f_t e_t + f_z z_b) dy follow as in the rigid case. Its moment about the hinge axis is
M_a = −Σ x f_z dy.

*Flap equation.* The moment of the blade's inertial forces about the hinge axis,
h·∫ x e_b × a dm = −z_b·(S_β a_K + I_β A_b) =: M_in, balances the aerodynamic and spring moments:

    E(ψ) = M_in + K_β β − M_a = 0,
    M_in = I_β β̈ + I_β Ω² sin β cos β + e R S_β Ω² sin β + 2Ω (I_β + e R S_β)(s p cos ψ + q sin ψ) + O(ω², β ω)

i.e. I_β(β̈ + ν²Ω² β) = M_a − 2Ω(I_β + eRS_β)(s p cos ψ + q sin ψ) for small β, with the flap frequency
ν² = 1 + e R S_β / I_β + K_β/(I_β Ω²) (uniform blade: 1 + 3e/(2(1 − e)) + K_β/(I_β Ω²)). The
body-rate (gyroscopic) term is derived from the kinematics above, not copied: for a centrally hinged
blade without aerodynamics a steady nose-up rate q makes β grow as q t cos ψ, the disc staying fixed
in space while the shaft pitches up; rotorlab's sense s enters only through the roll rate (s p cos ψ:
ψ = 0 is aft for either sense, but ψ = 90° is on the right for s = −1 and on the left for s = +1).
The code keeps the exact trigonometry of β and all ω terms.

*Harmonic balance.* The residual E(ψ_j)/(I_β Ω²) at the n_ψ azimuth points is projected on 1,
cos ψ, sin ψ (trapezoid rule: ⟨E⟩, 2⟨E cos ψ⟩, 2⟨E sin ψ⟩) and the three equations are solved for
(β_0, β_1c, β_1s) by ``iterations`` (default 4) simplified-Newton (chord) steps unrolled in the
graph, starting from β = 0 with the exact 3×3 (or 4×4) Jacobian of the quadrature there
(``casadi.jacobian``), reused in every step. The first step is the solve of the balance linearised
about the rigid blades, i.e. linear flapping theory evaluated with the exact quadrature; as the
aerodynamics are nearly linear in β, each further step reduces the residual by 10⁻³-10⁻² (measured
with uniform inflow, residuals of the flap moment over I_β Ω² and of λ: 10⁻⁸-10⁻⁹ after three steps
up to μ ≈ 0.2 and 10⁻⁶ at μ = 0.33; after four, 10⁻¹¹-10⁻¹² and 2·10⁻⁸). Full Newton converges
quadratically but needs a Jacobian per step (about twice the graph for the same accuracy). With
``inflow: uniform`` the
uniform inflow is a fourth unknown, λ_o − C_T/(2 sqrt(μ² + (λ_c + λ_o)²)) = 0 with C_T from the
quadrature thrust of the flapped blades (so the inflow follows the flapping and the cyclic), from the
rigid-blade value of :func:`uniform_inflow`; μ and λ_c stay in shaft axes. Pitt-Peters states and
``none`` enter as given inflow.

*Hub loads.* The hub receives, from each blade, the blade's aerodynamic force and the moment that the
hinge transmits. Written about the hub with the d'Alembert forces of the blade (−∫ a dm),

    M_hub = Σ_blades [ r_K × F_a − S_β r_K × A_b + (z_b · Σ x e_b × dF) z_b + K_β β h ],   F_hub = Σ F_a,

i.e. the exact hub moment of a line blade, Σ ∫ r × (dF − a dm), with its hinge-axis component
replaced by the spring moment K_β β (equal when the flap equation holds) and two terms left out:
the in-plane (lag) component of the blade inertia moments (Coriolis, O(β β̇) and O(ω²), zero mean
over a revolution), and the inertia of the blade mass at the hinge point (O(M_b e²R²), needs the blade
mass). The blades' inertial forces sum to zero over a revolution for N_b ≥ 3 (their common centre of
mass is fixed in S) and are left out of F_hub. The rotor torque tilts with the blades (z_b). To first
order in β, averaging K_β β h − S_β r_K × A_b over ψ gives the classic steady hub moment

    (M_x, M_y)_S = (N_b/2) (K_β + e R S_β Ω²) (s β_1s, −β_1c)

(a forward tilt β_1c > 0 pitches the hub nose down, −y_S); without rates the remaining aerodynamic
terms are the hinge-offset moment of the 1/rev blade lift (≈ e R/x_lift of the offset term) and the
tilt of the torque. A centrally hinged rotor without spring (e = K_β = 0) transmits no flap moment.
With body rates the blade inertia also gives the gyroscopic moment −ω × H of the rotor's angular
momentum H = N_b (I_β + 2 e R S_β) s Ω z_S through the springs (checked in
``tests/test_flapping_disc.py``). For N_b ≤ 2 the loads are the mean over a revolution (the hub
moment of two blades also has a 2/rev part, not modelled).

References
----------
.. [1] Leishman, Principles of Helicopter Aerodynamics, 2nd ed. (2006), ch. 2-3 and 5.
.. [2] Padfield, Helicopter Flight Dynamics, 2nd ed. (2007), ch. 3.2.
.. [3] Cheeseman & Bennett, The effect of the ground on a helicopter rotor in forward flight, ARC R&M 3021 (1955).
.. [4] Peters & HaQuang, Dynamic inflow for practical applications, J. AHS 33(4), 64-68 (1988).
.. [5] Padfield (2007), ch. 3.2.1-3.2.2: flap equation with hinge offset and spring, ν², Lock number,
       hub moment (N_b/2) K_β β_1, the p, q terms and hover flapping.
.. [6] Johnson, Helicopter Theory (1980), ch. 5 (and Rotorcraft Aeromechanics (2013), ch. 5-6):
       harmonic solution of the flap equation, coning γ(θ/8 − λ/6), flap-back −μ(8/3 θ_0 + 2θ_tw − 2λ)/(1 − μ²/2).
.. [7] Bramwell, Done & Balmford, Bramwell's Helicopter Dynamics, 2nd ed. (2001), ch. 3-4 (flapping with
       offset hinges, gyroscopic flapping due to body rates).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from ..errors import BuildError
from ..mbd.loads import BodyWrench, LoadContext, force_at_point, sum_wrenches, torque_on_body
from ..spec.joints import rotation_matrix
from ..spec.rotor import RotorSpec
from ..spec.rotor_loads import RotorBladeLoadSpec, RotorDiscLoadSpec
from . import disc_closed_form
from .bemt import annulus_inflow
from .disc import FlappedDisc, FlappedLoads, FlapProperties
from .inflow import LinearInflow, linear_inflow_harmonics, linear_inflow_slopes, pitt_peters_rates

__all__ = ["RotorWake", "section_force", "uniform_inflow", "ground_effect_factor", "disc_quadrature", "FlapProperties",
           "FlappedLoads", "flapped_loads", "FlappedDisc", "flapped_disc", "rotor_disc_load", "rotor_blade_load"]


@dataclass
class RotorWake:
    """What a ``rotor_disc`` load publishes for the loads after it (``LoadContext.publish_wake``):
    its hub and shaft axes on ``body``, radius, hub velocity relative to the air (S axes) and mean
    induced velocity v_i [m/s] down the shaft (+z_S) at the disc."""

    body: str
    hub_B: ca.SX          # hub position from the centre of mass, body axes [m]
    R_BS: ca.DM           # shaft axes -> body axes
    radius: object        # [m] (a number or a graph symbol)
    v_S: ca.SX            # hub velocity relative to the air, S axes [m/s]
    induced: ca.SX        # mean induced velocity at the disc, along +z_S [m/s]


def _gauss(rotor: RotorSpec, n: int):
    """Stations r and weights of ``n``-point Gauss-Legendre over the blade r_0..1; with chord or twist
    tables, ``n`` points on each piece between their stations (a station inside the blade is a kink
    of the integrand, which one rule over the whole span resolves only slowly)."""
    x, w = np.polynomial.legendre.leggauss(n)
    breaks = rotor.span_breaks()
    rs = np.concatenate([0.5 * (b - a) * x + 0.5 * (a + b) for a, b in zip(breaks[:-1], breaks[1:])])
    ws = np.concatenate([0.5 * (b - a) * w for a, b in zip(breaks[:-1], breaks[1:])])
    return rs, ws


def _twist_parts(rotor: RotorSpec):
    """θ_tw(r) = factor · profile(r): a linear twist rate (a number or a graph symbol) times r − 0.75,
    or a table (factor 1) interpolated in numbers."""
    if isinstance(rotor.twist, tuple):
        return 1.0, rotor.twist_at
    return rotor.twist, lambda r: r - 0.75


def _pitch_integrals(rotor: RotorSpec) -> tuple[float, float, float, float]:
    """∫ r² dr, ∫ dr, ∫ θ_tw(r) r² dr, ∫ θ_tw(r) dr over the blade r_0..1 (θ_tw the twist part of the
    pitch, θ = θ_0 + θ_tw(r)), by 64-point Gauss-Legendre (exact for linear twist)."""
    rs, ws = _gauss(rotor, 64)
    factor, profile = _twist_parts(rotor)
    tw = np.array([profile(r) for r in rs])
    return float(ws @ rs**2), float(ws.sum()), factor * float(ws @ (tw * rs**2)), factor * float(ws @ tw)


def _solidity_integrals(rotor: RotorSpec) -> tuple[float, float, float, float, float]:
    """∫ σ r² dr, ∫ σ dr, ∫ σ θ_tw r² dr, ∫ σ θ_tw dr, ∫ σ r dr over the blade r_0..1 with the local
    solidity σ(r) = N_b c(r)/(π R) of a chord table: 8-point Gauss-Legendre on each piece between
    the tables' stations (exact for piecewise-linear chord and twist). The radius and a linear twist
    rate may be graph symbols (they factor out of the integrals)."""
    x, w = np.polynomial.legendre.leggauss(8)
    breaks = rotor.span_breaks()
    factor, profile = _twist_parts(rotor)
    totals = np.zeros(5)
    for a, b in zip(breaks[:-1], breaks[1:]):
        rs, ws = 0.5 * (b - a) * x + 0.5 * (a + b), 0.5 * (b - a) * w
        sig = np.array([rotor.blades * rotor.chord_at(r) / math.pi for r in rs])     # σ(r) R
        tw = np.array([profile(r) for r in rs])
        totals += [ws @ (sig * rs**2), ws @ sig, ws @ (sig * tw * rs**2), ws @ (sig * tw), ws @ (sig * rs)]
    s2, s0, st2, st0, s1 = (float(v) / rotor.radius for v in totals)
    return s2, s0, factor * st2, factor * st0, s1


def section_force(rotor: RotorSpec, rho, chord, U_T, w, theta):
    """Lift and drag per unit span [N/m] along e_t and z of the section, from U_T and w [m/s]."""
    af = rotor.airfoil
    U2 = U_T**2 + w**2
    U = ca.sqrt(U2 + 1e-12)
    phi = ca.atan2(w, U_T)
    alpha = theta - phi
    cl = af.lift_slope * (alpha - af.alpha_zero_lift)
    if af.cl_max is not None:
        cl = ca.fmin(ca.fmax(cl, -af.cl_max), af.cl_max)
    cd = af.cd0 + af.cd1 * alpha + af.cd2 * alpha**2
    q = 0.5 * rho * U2 * chord
    f_t = q * (cl * (-w) + cd * (-U_T)) / U
    f_z = q * (cl * (-U_T) + cd * w) / U
    return f_t, f_z


def uniform_inflow(rotor: RotorSpec, mu, lambda_c, theta_0, iterations: int = 12, ground_factor=1.0):
    """Uniform induced inflow ratio λ_i from Glauert's momentum equation solved jointly with the
    linear-lift BET thrust over the blade r_0..1 (see module docstring):

        C_T = (σa/2) ∫ [θ(r) (r² + μ²/2) − λ r] dr,   θ(r) = θ_0 + θ_tw(r),   λ = λ_c + λ_i,
        λ_o = C_T / (2 sqrt(μ² + (λ_c + λ_o)²)),     λ_i = k_G λ_o          (damped Newton, unrolled)

    with λ_o the out-of-ground-effect inflow at the actual thrust and k_G the ground-effect factor
    (1 out of ground effect), so that thrust and inflow are consistent in ground effect too.
    """
    sigma = rotor.solidity
    a = rotor.airfoil.lift_slope
    if not isinstance(rotor.chord, tuple):
        i2, i0, t2, t0 = _pitch_integrals(rotor)
        r0 = rotor.root_cutout
        half_area = (1 - r0**2) / 2
        c0 = 0.5 * sigma * a * (theta_0 * (i2 + mu**2 * i0 / 2) + t2 + mu**2 * t0 / 2)    # C_T at λ = 0
        k = 0.5 * sigma * a * half_area                                                  # −dC_T/dλ
    else:           # a chord table: σ(r) under the integrals, C_T = (a/2) ∫ σ(r) [θ(r)(r² + μ²/2) − λ r] dr
        s2, s0, st2, st0, s1 = _solidity_integrals(rotor)
        c0 = 0.5 * a * (theta_0 * (s2 + mu**2 * s0 / 2) + st2 + mu**2 * st0 / 2)
        k = 0.5 * a * s1
    kg = ground_factor
    # start from the exact axial-flight root 2 λ_o (λ_c + λ_o) = c0 − k (λ_c + k_G λ_o) (the
    # physical, positive-thrust branch); Newton then adds the advance-ratio terms
    b = 2 * lambda_c + k * kg
    lam_o = (-b + ca.sqrt(ca.fmax(b**2 + 8 * (c0 - k * lambda_c), 0))) / 4
    for _ in range(iterations):
        ct = c0 - k * (lambda_c + kg * lam_o)
        lam = lambda_c + lam_o
        vt = ca.sqrt(mu**2 + lam**2 + 1e-12)
        f = lam_o - ct / (2 * vt)
        df = 1 - (-k * kg * vt - ct * lam / vt) / (2 * vt**2)
        lam_o = lam_o - f / df
    return kg * lam_o


def ground_effect_factor(height, radius):
    """v_i,IGE / v_i,OGE = 1 − (R/4h)² (Cheeseman-Bennett), limited to h ≥ R/2 (factor ≥ 0.75)."""
    h = ca.fmax(height, 0.5 * radius)
    return 1 - (radius / (4 * h)) ** 2


def _hub_state(spec, ctx: LoadContext, body, p_BH, R_BS):
    """Hub velocity relative to the air and body rate, both in S axes; hub height; density."""
    p_W = body.point_position_W(p_BH)
    v_B = body.point_velocity_B(p_BH)
    wind = getattr(ctx, "wind", None)
    if wind is not None:
        v_B = v_B - body.R_WB.T @ wind(ctx.t, p_W)
    rho = ctx.scalar(spec.density) if spec.density is not None else ctx.air_density(p_W)
    return R_BS.T @ v_B, R_BS.T @ body.w_B, -p_W[2], rho


def _inflow_states(spec: RotorDiscLoadSpec, ctx: LoadContext):
    """Declare (λ_0, λ_1s, λ_1c) of a Pitt-Peters rotor, named ``<load name or 'rotor'>[k].lambda_*``.

    λ_0 starts at the hover value of the joint momentum/BET solution (:func:`uniform_inflow` at
    μ = λ_c = 0) when the collective and the rotor's geometry are numbers, floored at 0.01; at 0.05
    when the collective is a parameter or an input or the rotor names a parameter. λ_1s and λ_1c start at 0.
    """
    taken = {st.name for st in (ctx.states or [])}
    base = spec.name or "rotor"
    k = 1
    prefix = base
    while f"{prefix}.lambda_0" in taken:
        k += 1
        prefix = f"{base}{k}"
    if isinstance(spec.collective, str) or spec.rotor.symbolic_fields():
        lam0 = 0.05
    else:
        lam0 = max(0.01, float(uniform_inflow(spec.rotor, 0.0, 0.0, float(spec.collective))))
    described = {"lambda_0": "mean induced inflow λ_0 (Pitt-Peters), on ΩR",
                 "lambda_1s": "lateral induced inflow λ_1s (× r sin ψ, + more downwash on the advancing side)",
                 "lambda_1c": "longitudinal induced inflow λ_1c (× r cos ψ, + more downwash at the back)"}
    return [ctx.add_state(f"{prefix}.{n}", "1", lam0 if n == "lambda_0" else 0.0, d) for n, d in described.items()]


def disc_quadrature(rotor: RotorSpec, rho, omega, v_S, w_S, pitch, induced_velocity, radial_points: int,
                    azimuth_points: int, *, flapping=None):
    """Blade-element loads of a whole rotor in its shaft frame S (module docstring), averaged over
    ``azimuth_points`` azimuths (trapezoid) and ``radial_points`` Gauss points, times N_b.

    ``pitch`` = (θ_0, θ_1c, θ_1s); ``induced_velocity(r, y, cos ψ, sin ψ)`` gives the induced
    velocity [m/s] down through the disc at each element. Returns the force and moment about the
    hub in S axes, and the aerodynamic normal force (thrust, along −z_S) with its first moments
    Σ y sin ψ dT and Σ y cos ψ dT (all already scaled by N_b / n_ψ).

    ``flapping`` = (:class:`FlapProperties`, (β_0, β_1c, β_1s)): the blades lie on the flapped
    blade at the given harmonics and the moment is the hub moment of flapping blades (hinge spring,
    hinge offset and in-plane moments; module docstring, "Flapping"); None: rigid blades.
    """
    if flapping is not None:
        flap, beta = flapping
        sums = flapped_loads(rotor, flap, rho, omega, v_S, w_S, pitch, beta, induced_velocity, radial_points,
                             azimuth_points)
        return sums.force, sums.moment, sums.thrust, sums.thrust_1s, sums.thrust_1c
    s = float(rotor.rotation)
    R = rotor.radius
    th0, th1c, th1s = pitch
    rs, ws = _gauss(rotor, radial_points)
    F = ca.SX.zeros(3)
    M = ca.SX.zeros(3)
    T = T_1s = T_1c = 0
    z = ca.DM([0, 0, 1])
    spin = w_S + s * omega * z
    for j in range(azimuth_points):
        psi = 2 * math.pi * j / azimuth_points
        c_psi, s_psi = math.cos(psi), math.sin(psi)
        e_r = ca.DM([-c_psi, -s * s_psi, 0.0])
        e_t = ca.DM([s_psi, -s * c_psi, 0.0])
        theta_psi = th0 + th1c * c_psi + th1s * s_psi
        for r, wgt in zip(rs, ws):
            y = r * R
            V = v_S + ca.cross(spin, y * e_r) - induced_velocity(r, y, c_psi, s_psi) * z
            U_T = ca.dot(V, e_t)
            w = -V[2]
            f_t, f_z = section_force(rotor, rho, rotor.chord_at(r), U_T, w, theta_psi + rotor.twist_at(r))
            dF = (f_t * e_t + f_z * z) * (wgt * R)
            F = F + dF
            M = M + ca.cross(y * e_r, dF)
            dT = -f_z * (wgt * R)
            T = T + dT
            T_1s = T_1s + y * s_psi * dT
            T_1c = T_1c + y * c_psi * dT
    scale = rotor.blades / azimuth_points
    return scale * F, scale * M, scale * T, scale * T_1s, scale * T_1c


# ------------------------------------------------------------------------------------------ flapping


def flapped_loads(rotor: RotorSpec, flap: FlapProperties, rho, omega, v_S, w_S, pitch, beta, induced_velocity,
                  radial_points: int = 8, azimuth_points: int = 12) -> FlappedLoads:
    r"""Blade-element loads of blades flapping as β(ψ) = β_0 + β_1c cos ψ + β_1s sin ψ (``beta``),
    the hub wrench through the hinges and the harmonics of the flap-equation residual.

    .. math:: E(\psi) = \frac{M_{in}(\psi) + K_\beta\beta(\psi) - M_a(\psi)}{I_\beta\Omega^2},\qquad
              M_{in} = -z_b\cdot\big(S_\beta a_K + I_\beta A_b\big)

    (module docstring, "Flapping", for the kinematics). Arguments as :func:`disc_quadrature`.
    """
    s = float(rotor.rotation)
    R = rotor.radius
    th0, th1c, th1s = pitch
    b0, b1c, b1s = beta
    e = flap.hinge_offset
    I_b, S_b, K_b = flap.blade_inertia, flap.blade_first_moment, flap.stiffness
    eR = e * R
    rs, ws = _gauss(rotor, radial_points)
    z = ca.DM([0, 0, 1])
    w_S = ca.vertcat(w_S[0], w_S[1], w_S[2])
    F = ca.SX.zeros(3)
    M = ca.SX.zeros(3)
    T = T_1s = T_1c = 0
    res = [0, 0, 0]
    for j in range(azimuth_points):
        psi = 2 * math.pi * j / azimuth_points
        c_psi, s_psi = math.cos(psi), math.sin(psi)
        e_r = ca.DM([-c_psi, -s * s_psi, 0.0])
        e_t = ca.DM([s_psi, -s * c_psi, 0.0])
        h = s * e_t                                         # hinge axis: positive β about h raises the tip
        beta_j = b0 + b1c * c_psi + b1s * s_psi
        dbeta = omega * (-b1c * s_psi + b1s * c_psi)        # β̇ = Ω dβ/dψ
        ddbeta = -omega**2 * (b1c * c_psi + b1s * s_psi)    # β̈ = Ω² d²β/dψ²
        cb, sb = ca.cos(beta_j), ca.sin(beta_j)
        e_b = cb * e_r - sb * z                             # along the flapped blade, outboard
        z_b = sb * e_r + cb * z                             # blade normal (down at β = 0)
        de_b = -dbeta * z_b + omega * cb * e_t
        dde_b = -ddbeta * z_b - dbeta**2 * e_b - 2 * omega * dbeta * sb * e_t - omega**2 * cb * e_r
        r_K = eR * e_r                                       # hinge point
        v_K = eR * omega * e_t
        a_K = -eR * omega**2 * e_r + 2 * ca.cross(w_S, v_K) + ca.cross(w_S, ca.cross(w_S, r_K))
        A_b = dde_b + 2 * ca.cross(w_S, de_b) + ca.cross(w_S, ca.cross(w_S, e_b))
        theta_psi = th0 + th1c * c_psi + th1s * s_psi
        F_j = ca.SX.zeros(3)
        lag = 0
        m_aero = 0
        for r, wgt in zip(rs, ws):
            y = r * R
            x = y - eR                                      # distance from the hinge along the blade
            V = (v_S + ca.cross(w_S, r_K + x * e_b) + v_K + x * de_b
                 - induced_velocity(r, y, c_psi, s_psi) * z)
            U_T = ca.dot(V, e_t)
            w = -ca.dot(V, z_b)
            f_t, f_z = section_force(rotor, rho, rotor.chord_at(r), U_T, w, theta_psi + rotor.twist_at(r))
            dF = (f_t * e_t + f_z * z_b) * (wgt * R)
            F_j = F_j + dF
            m_aero = m_aero - x * f_z * (wgt * R)          # h · (x e_b × dF)
            lag = lag + s * x * f_t * (wgt * R)             # z_b · (x e_b × dF)
            dT = -ca.dot(dF, z)
            T = T + dT
            T_1s = T_1s + y * s_psi * dT
            T_1c = T_1c + y * c_psi * dT
        m_inertia = -ca.dot(z_b, S_b * a_K + I_b * A_b)    # h · ∫ x e_b × a dm
        E = (m_inertia + K_b * beta_j - m_aero) / (I_b * omega**2)
        res = [res[0] + E, res[1] + 2 * E * c_psi, res[2] + 2 * E * s_psi]
        F = F + F_j
        M = M + ca.cross(r_K, F_j) + lag * z_b + K_b * beta_j * h - S_b * ca.cross(r_K, A_b)
    scale = rotor.blades / azimuth_points
    return FlappedLoads(scale * F, scale * M, scale * T, scale * T_1s, scale * T_1c,
                        ca.vertcat(*res) / azimuth_points)


def flapped_disc(rotor: RotorSpec, flap: FlapProperties, rho, omega, v_S, w_S, pitch, *, induced_velocity=None,
                 uniform=None, radial_points: int = 8, azimuth_points: int = 12,
                 inflow_gradient=None, closed_form: bool = False) -> FlappedDisc:
    r"""Quasi-steady first-harmonic flapping of a disc rotor and its hub loads (module docstring).

    Solves the harmonic balance of the flap equation, with uniform inflow jointly with Glauert's
    momentum equation, by ``flap.iterations`` simplified-Newton (chord) steps unrolled in the graph
    from X_0 = (β = 0, the rigid-blade inflow), with the exact Jacobian at X_0:

    .. math:: G(X) = \big(\langle E\rangle,\ 2\langle E\cos\psi\rangle,\ 2\langle E\sin\psi\rangle
              [,\ \lambda_o - C_T/(2\sqrt{\mu^2 + (\lambda_c + \lambda_o)^2})]\big) = 0,\qquad
              X_{k+1} = X_k - G_X(X_0)^{-1} G(X_k)

    Parameters
    ----------
    rotor : RotorSpec
    flap : FlapProperties
    rho, omega : float or casadi.SX
        Air density [kg/m^3], rotor speed Ω [rad/s] (> 0).
    v_S, w_S : 3-vectors
        Hub velocity relative to the air and shaft-frame angular velocity (p, q, r), S axes [m/s, rad/s].
    pitch : (θ_0, θ_1c, θ_1s) [rad]
    induced_velocity : callable, optional
        ``(r, y, cos ψ, sin ψ) -> v_i`` [m/s] down the shaft (Pitt-Peters states or none); not with ``uniform``.
    uniform : (μ, λ_c, k_G, λ_guess), optional
        Solve the uniform inflow λ_i = k_G λ_o with the quadrature thrust; λ_guess starts the iteration.
    inflow_gradient : callable, optional
        With ``uniform``: ``λ_i -> (g_1c, g_1s)``, the static linear distribution
        λ_i (1 + g_1c r cos ψ + g_1s r sin ψ) of the solved mean inflow (``inflow_distribution``).
    closed_form : bool
        Loads and residual from :mod:`rotorlab.aero.disc_closed_form` instead of the quadrature
        (``induced_velocity`` then a :class:`~rotorlab.aero.disc_closed_form.LinearInflow`).

    Returns
    -------
    FlappedDisc
    """
    R = rotor.radius
    tip = omega * R
    n = 3 if uniform is None else 4
    X = ca.SX.sym("flap_unknowns", n)
    if uniform is not None:
        mu, lam_c, kg, lam_guess = uniform

        lam_i = kg * X[3]
        g_1c, g_1s = (0.0, 0.0) if inflow_gradient is None else inflow_gradient(lam_i)
        induced = LinearInflow(tip, lam_i, lam_i * g_1c, lam_i * g_1s)
    else:
        induced = induced_velocity
    beta = (X[0], X[1], X[2])
    if closed_form:
        if not isinstance(induced, LinearInflow):
            raise BuildError("closed-form disc loads need an inflow linear in r (LinearInflow), not per-annulus inflow")
        sums = disc_closed_form.flapped_loads(rotor, flap, rho, omega, v_S, w_S, pitch, beta, induced)
    else:
        sums = flapped_loads(rotor, flap, rho, omega, v_S, w_S, pitch, beta, induced, radial_points, azimuth_points)
    G = sums.residual
    if uniform is not None:
        ct = sums.thrust / (rho * math.pi * R**2 * tip**2)
        G = ca.vertcat(G, X[3] - ct / (2 * ca.sqrt(mu**2 + (lam_c + X[3]) ** 2 + 1e-12)))
        xk = ca.vertcat(0, 0, 0, lam_guess)
    else:
        xk = ca.vertcat(0, 0, 0)
    # simplified (chord) Newton: the exact Jacobian at the start point, reused in every step; the first
    # step is the solve of the balance linearised about the rigid blades
    J0 = ca.substitute(ca.jacobian(G, X), X, xk)
    for _ in range(flap.iterations):
        xk = xk - ca.solve(J0, ca.substitute(G, X, xk))
    out = ca.substitute([G, sums.force, sums.moment, sums.thrust, sums.thrust_1s, sums.thrust_1c], [X], [xk])
    inflow = None if uniform is None else kg * xk[3]
    return FlappedDisc((xk[0], xk[1], xk[2]), inflow, *out)


def rotor_disc_load(spec: RotorDiscLoadSpec, ctx: LoadContext) -> list[BodyWrench]:
    """Azimuth-averaged blade-element loads of one rotor on the body carrying its shaft; with
    ``inflow: pitt_peters`` also the rates of its three inflow states (module docstring)."""
    rotor = spec.rotor.with_values(ctx.scalar)       # parameter names (radius, lift slope, ...) -> graph symbols
    body = ctx.bodies[spec.body]
    p_BH = ctx.point(spec.body, spec.hub_point)
    R_BS = ca.DM(rotation_matrix(spec.hub_rotation))
    v_S, w_S, height, rho = _hub_state(spec, ctx, body, p_BH, R_BS)
    omega = ctx.scalar(spec.rotor_speed)
    s = float(rotor.rotation)
    R = rotor.radius
    tip = omega * R
    mu = ca.sqrt(v_S[0] ** 2 + v_S[1] ** 2 + 1e-12) / tip
    lam_c = -v_S[2] / tip
    th0, th1c, th1s = (ctx.scalar(spec.collective), ctx.scalar(spec.cyclic_cos), ctx.scalar(spec.cyclic_sin))
    ge_factor = ground_effect_factor(height, R) if spec.ground_effect else 1.0
    ge = 1.0                      # factor on the inflow the blades see (Pitt-Peters states are out of ground effect)
    states = None
    lam_1s = lam_1c = 0
    if spec.inflow == "none":
        lam_0 = 0
    elif spec.inflow == "pitt_peters":
        states = _inflow_states(spec, ctx)
        lam_0, lam_1s, lam_1c = (st.symbol for st in states)
        ge = ge_factor
    elif spec.inflow == "bemt":
        # annular momentum with Prandtl losses at each Gauss station (axial-flight BEMT; the
        # cyclic and the advance ratio do not enter the inflow: valid in hover, climb, descent
        # outside the vortex-ring state and at low advance ratio)
        stations, _w = _gauss(rotor, spec.radial_points)
        annular = {float(r): annulus_inflow(rotor, float(r), th0, lam_c, 25, rotor.tip_loss, rotor.root_loss)[0] - lam_c
                   for r in stations}
        lam_0 = 0
        ge = ge_factor
    else:
        # rigid blades: the converged inflow; flapping: only the start of the joint flap-inflow solve
        # (two steps from the axial root leave residuals <= 1e-14 after the four chord steps there)
        lam_0 = uniform_inflow(rotor, mu, lam_c, th0, iterations=12 if spec.flapping is None else 2,
                               ground_factor=ge_factor)
    gradient = None
    if spec.inflow_distribution != "uniform":
        # static linear inflow about the momentum λ_0 (validated: inflow uniform), turned to the
        # downstream azimuth of the in-plane relative wind; exactly zero in hover
        mu_x, mu_y = v_S[0] / tip, s * v_S[1] / tip

        def gradient(lam_i):
            return linear_inflow_harmonics(spec.inflow_distribution, mu_x, mu_y, lam_c + lam_i)

        g_1c, g_1s = gradient(lam_0)
        lam_1c, lam_1s = lam_0 * g_1c, lam_0 * g_1s

    if spec.inflow == "bemt":
        def induced(r, y, c_psi, s_psi):
            return ge * tip * annular[float(r)]
    else:
        induced = LinearInflow(tip, ge * lam_0, ge * lam_1c, ge * lam_1s)

    closed_form = spec.integration == "closed_form"
    if spec.flapping is None and closed_form:
        F, M, T, T_1s, T_1c = disc_closed_form.rigid_loads(rotor, rho, omega, v_S, w_S, (th0, th1c, th1s), induced)
    elif spec.flapping is None:
        F, M, T, T_1s, T_1c = disc_quadrature(rotor, rho, omega, v_S, w_S, (th0, th1c, th1s), induced,
                                              spec.radial_points, spec.azimuth_points)
    else:
        flap = FlapProperties.from_spec(spec.flapping, ctx.scalar, R)
        # uniform inflow: solved with the flapping from the quadrature thrust, from the rigid-blade value
        uniform = (mu, lam_c, ge_factor, lam_0 / ge_factor) if spec.inflow == "uniform" else None
        sol = flapped_disc(rotor, flap, rho, omega, v_S, w_S, (th0, th1c, th1s),
                           induced_velocity=None if uniform else induced, uniform=uniform,
                           radial_points=spec.radial_points, azimuth_points=spec.azimuth_points,
                           inflow_gradient=gradient, closed_form=closed_form)
        F, M, T, T_1s, T_1c = sol.force, sol.moment, sol.thrust, sol.thrust_1s, sol.thrust_1c
        if spec.name:
            for label, value in zip(("beta_0", "beta_1c", "beta_1s"), sol.beta):
                ctx.add_output(f"{spec.name}.{label}", "rad", value)
        if sol.inflow is not None:
            lam_0, ge = sol.inflow, 1.0
    if spec.inflow in ("uniform", "pitt_peters", "none"):
        lam_mean = ge * lam_0
    else:
        # bemt: the mean inflow of momentum theory at the quadrature thrust (one Glauert step)
        ct = T / (rho * math.pi * R**2 * tip**2)
        lam_h = ca.sqrt(ca.fabs(ct) / 2 + 1e-12)
        lam_mean = ct / (2 * ca.sqrt(mu**2 + (lam_c + lam_h) ** 2 + 1e-12))
    if spec.name:
        ctx.publish_wake(spec.name, RotorWake(spec.body, p_BH, R_BS, R, v_S, lam_mean * tip))
        # output channels: thrust along −z_S, shaft torque against the rotation, shaft power Ω Q
        torque = -s * M[2]
        ctx.add_output(f"{spec.name}.thrust", "N", -F[2])
        ctx.add_output(f"{spec.name}.torque", "N m", torque)
        ctx.add_output(f"{spec.name}.power", "W", omega * torque)
        ctx.add_output(f"{spec.name}.inflow", "-", lam_mean)
    if states is not None:
        q_ref = rho * math.pi * R**2 * tip**2
        forcing = (T / q_ref, T_1s / (q_ref * R), T_1c / (q_ref * R))
        rates = pitt_peters_rates(omega, [st.symbol for st in states], forcing, v_S[0] / tip, s * v_S[1] / tip,
                                  lam_c)
        for k, st in enumerate(states):
            st.rate = rates[k]
    return [force_at_point(body, R_BS @ F, p_BH), torque_on_body(body, R_BS @ M)]


def rotor_blade_load(spec: RotorBladeLoadSpec, ctx: LoadContext) -> list[BodyWrench]:
    """Blade-element loads on one blade of the spinning ``body``: span along x_b of the blade axes
    b = R_Bb (``blade_rotation``) from ``root_point``, z_b down the shaft, leading edge along s y_b
    (s = ``rotor.rotation``): U_T = s V·y_b, w = −V·z_b, dF = (f_t s y_b + f_z z_b) dy.

    The induced velocity (down along z_b) comes from the same momentum/BET solution as the disc
    mode at the blade's own operating point (hub speed and climb rate seen at the blade's root, in
    blade axes): uniform, or per radial station with ``inflow: bemt``.
    """
    if spec.inflow == "pitt_peters":
        raise BuildError(f"load {spec.name or spec.body!r} (rotor_blade): inflow 'pitt_peters' is implemented for "
                         "rotor_disc loads only; use 'uniform' or 'none'")
    rotor = spec.rotor.with_values(ctx.scalar)
    s = float(rotor.rotation)
    body = ctx.bodies[spec.body]
    if isinstance(spec.rotor.radius, str) and getattr(body, "n_modes", 0):
        raise BuildError(f"load {spec.name or spec.body!r} (rotor_blade): rotor.radius {str(spec.rotor.radius)!r} "
                         f"names a parameter, but the blade stations on the flexible body {spec.body!r} must be "
                         f"numbers (material coordinates); give the radius as a number")
    root = ca.vertcat(*[ctx.scalar(c) for c in spec.root_point])
    R_Bb = ca.DM(rotation_matrix(spec.blade_rotation))
    omega = ctx.scalar(spec.rotor_speed)
    R = rotor.radius
    tip = omega * R
    th = ctx.scalar(spec.collective) + ctx.scalar(spec.pitch_extra)
    # the shaft point's velocity in blade axes gives the disc operating point (flap tilts it slightly)
    p_W_root = body.point_position_W(root)
    v_root = body.point_velocity_B(root)
    wind = getattr(ctx, "wind", None)
    wind_B = body.R_WB.T @ wind(ctx.t, p_W_root) if wind is not None else ca.SX.zeros(3)
    rho = ctx.scalar(spec.density) if spec.density is not None else ctx.air_density(p_W_root)
    v_air = R_Bb.T @ (v_root - wind_B)
    mu = ca.sqrt(v_air[0] ** 2 + v_air[1] ** 2 + 1e-12) / tip
    lam_c = -v_air[2] / tip
    rs, ws = _gauss(rotor, spec.radial_points)
    ge_factor = ground_effect_factor(-p_W_root[2], R) if spec.ground_effect else 1.0
    if spec.inflow == "none":
        v_station = [0] * len(rs)
    elif spec.inflow == "bemt":
        v_station = [ge_factor * tip * (annulus_inflow(rotor, float(r), th, lam_c, 25, rotor.tip_loss,
                                                       rotor.root_loss)[0] - lam_c) for r in rs]
    else:
        lam_0 = uniform_inflow(rotor, mu, lam_c, th, ground_factor=ge_factor)
        v_station = [lam_0 * tip] * len(rs)
        if spec.inflow_distribution != "uniform":
            # static linear inflow at this blade's azimuth from the downstream direction ψ_w:
            # r (k_x cos ψ_w + k_y sin ψ_w) with μ cos ψ_w = −v_air·x_b/ΩR, μ sin ψ_w = s v_air·y_b/ΩR
            k_x, k_y = linear_inflow_slopes(spec.inflow_distribution, mu, lam_c + lam_0)      # k/μ
            slope = k_x * (-v_air[0] / tip) + k_y * (s * v_air[1] / tip)
            v_station = [lam_0 * tip * (1 + r * slope) for r in rs]
    wrenches = []
    ex, et, ez = R_Bb[:, 0], s * R_Bb[:, 1], R_Bb[:, 2]        # span, leading edge, down (body axes)
    for r, wgt, v_i in zip(rs, ws, v_station):
        pt = root + r * R * ex
        V = body.point_velocity_B(pt) - wind_B - v_i * ez
        U_T = ca.dot(V, et)
        w = -ca.dot(V, ez)
        f_t, f_z = section_force(rotor, rho, rotor.chord_at(r), U_T, w, th + rotor.twist_at(r))
        wrenches.append(force_at_point(body, (f_t * et + f_z * ez) * (wgt * R), pt))
    return [sum_wrenches(spec.body, wrenches)]
