"""Coaxial rotor pair in the engine graph: the lower rotor works partly in the upper rotor's wake.

Both rotors use the blade-element quadrature of :func:`rotorlab.aero.rotor_loads.disc_quadrature`
in the common shaft frame S (upper hub at ``hub_point``, lower hub a distance h below along +z_S).

* Upper rotor: isolated, uniform inflow v_u from momentum theory solved jointly with BET.
* Upper wake at the lower rotor: contracted to the radius r_c R (``wake_contraction``: a number, or
  ``actuator_disc``: the actuator-disc slipstream's radius at ζ = h/R, (1 + ζ/√(ζ² + 1))^(−1/2),
  :func:`rotorlab.aero.coaxial.actuator_disc_contraction`); its axial velocity follows from
  continuity of the upper stream tube, w = (V_c + v_u)/r_c², i.e. an extra w_x = w − V_c over the
  free stream (hover, r_c² = ½: 2 v_u). In edgewise flight the wake is convected by the relative
  wind: its centre at the lower plane is displaced by d = −v_∥ h / w (v_∥ the in-plane hub velocity
  relative to the air), so the lower rotor leaves the wake as speed grows (wake skew).
* Lower rotor, two zones: the part of the disc inside the displaced wake circle (smoothed edge,
  indicator g(y, ψ)) and the part outside. Each zone has its own uniform induced velocity from
  momentum theory over its area, solved jointly with the linear-lift blade-element thrust of the
  zone (Gauss points weighted by the azimuth average of g or 1 − g):

      inner:  T_in  = 2 ρ A_in (V_c + w_x + v_in) v_in        (the zone works in the wake, like a climb)
      outer:  T_out = 2 ρ A_out sqrt(V_∥² + (V_c + v_out)²) v_out   (Glauert)

  The blade elements then see v_in + w_x inside the wake and v_out outside.
  This is ``lower_inflow: two_zone`` (the default).
* Lower rotor, ``lower_inflow: single_stream_tube`` (ideal coaxial momentum theory [1]_ sec. 2.16,
  generalised to climb, a wake contraction r_c and a displaced wake): one stream tube over the whole
  lower disc, which takes in the part of the upper wake that crosses the disc (area fraction a_w of
  the lower disc, :func:`wake_overlap_fraction`; hover: a_w = r_c²) and free air elsewhere, and one
  uniform induced velocity v_l over the disc. With ε = w_x/(ΩR), λ_l = v_l/(ΩR) (lower tip speed):

      m_w = a_w (λ_c + ε),  m_l = sqrt(μ² + (λ_c + a_w ε + λ_l)²),
      C_T,l = b + sqrt(b² + m_w ε² (m_l − m_w)),   b = m_l (a_w ε + λ_l) − m_w ε

  (momentum and energy of the tube with uniform disc loading, P_l = T_l × mean through-flow;
  :func:`single_stream_tube_thrust`), solved jointly with the linear-lift BET thrust of the whole
  lower blade. The blade elements see v_l + w_x inside the wake and v_l outside. Derivation and
  the assumptions that differ from two_zone: docs/rotors.md, "Coaxial lower-rotor inflow".

``inflow_distribution`` (static linear inflow, :func:`rotorlab.aero.inflow.linear_inflow_harmonics`):
the upper rotor's v_u becomes v_u (1 + g_1c r cos ψ + g_1s r sin ψ); the lower rotor gets the
linear part added to its own induced velocity, v̄_own r (g_1c cos ψ + g_1s sin ψ), with the disc
mean v̄_own = ā v_in + (1 − ā) v_out (single_stream_tube: v_l), ā the wake's share of the blade
annulus, and the skew of its mean through-flow λ_c + ā ε + λ̄_own; the wake excess w_x is unchanged.

The torque imbalance of the pair is the sum of the two rotor torques (opposite senses), a yaw
moment on the body. The lower rotor's influence on the upper rotor is neglected (as in the BEMT of
``aero/coaxial.py``).

References
----------
.. [1] Leishman, Principles of Helicopter Aerodynamics, 2nd ed. (2006), section 2.16 and 3.3.
.. [2] Leishman & Syal, JAHS 53(3), 2008.
"""

from __future__ import annotations

import math

import casadi as ca

from ..mbd.loads import BodyWrench, LoadContext, force_at_point, torque_on_body
from ..spec.coaxial_loads import RotorCoaxialLoadSpec
from ..spec.joints import rotation_matrix
from .coaxial import wake_contraction_at
from .inflow import linear_inflow_harmonics
from .rotor_loads import _gauss, disc_quadrature, ground_effect_factor, uniform_inflow

__all__ = ["rotor_coaxial_load", "zone_inflow", "wake_overlap_fraction", "single_stream_tube_thrust",
           "single_stream_tube_inflow"]


def zone_inflow(rotor, rs, ws, weights, mu, lambda_c, theta_0, *, axial: bool, iterations: int = 12):
    """Uniform induced inflow ratio of one zone of a disc (Gauss stations ``rs``, weights ``ws``,
    zone membership ``weights`` ∈ [0, 1] per station), from momentum over the zone's area solved
    jointly with its linear-lift BET thrust (small angles):

        C_T,z = (σa/2) Σ w_i g_i [θ(r_i)(r_i² + μ²/2) − λ r_i],   a_z = Σ w_i g_i 2 r_i  (area / πR²)
        C_T,z = 2 a_z V λ_i,   V = λ_c + λ_i (axial: the zone's own climb-like inflow) or
                               V = sqrt(μ² + (λ_c + λ_i)²) (Glauert)

    Newton iterations unrolled in the graph from the axial root (positive-thrust branch)."""
    a = rotor.airfoil.lift_slope
    c0 = 0
    k = 0
    area = 0
    for r, w, g in zip(rs, ws, weights):
        sigma = rotor.solidity_at(r)              # σ(r) of a chord table, the rotor's σ otherwise
        theta = theta_0 + rotor.twist_at(r)
        c0 = c0 + 0.5 * sigma * a * w * g * theta * (r * r + mu**2 / 2)
        k = k + 0.5 * sigma * a * w * g * r
        area = area + w * g * 2 * r
    area = ca.fmax(area, 1e-9)
    # axial root of 2 a λ_i (λ_c + λ_i) = c0 − k (λ_c + λ_i)
    b = 2 * area * lambda_c + k
    lam_i = (-b + ca.sqrt(ca.fmax(b**2 + 8 * area * (c0 - k * lambda_c), 0))) / (4 * area)
    if axial:
        return lam_i
    for _ in range(iterations):
        lam = lambda_c + lam_i
        ct = c0 - k * lam
        vt = ca.sqrt(mu**2 + lam**2 + 1e-12)
        f = lam_i - ct / (2 * area * vt)
        df = 1 - (-k * vt - ct * lam / vt) / (2 * area * vt**2)
        lam_i = lam_i - f / df
    return lam_i


def wake_overlap_fraction(offset, r_wake):
    """Fraction of a unit disc covered by a circle of radius ``r_wake`` ≤ 1 whose centre is
    ``offset`` ≥ 0 from the disc centre (both in disc radii): the area of the lens over π.

    r_wake² for offset ≤ 1 − r_wake, 0 for offset ≥ 1 + r_wake; C¹ in the offset."""
    rw = r_wake
    d = ca.fmax(offset, 1e-9)
    c1 = ca.fmin(ca.fmax((d**2 + rw**2 - 1) / (2 * d * rw), -1), 1)
    c2 = ca.fmin(ca.fmax((d**2 + 1 - rw**2) / (2 * d), -1), 1)
    kite = ca.sqrt(ca.fmax((-d + rw + 1) * (d + rw - 1) * (d - rw + 1) * (d + rw + 1), 0))
    lens = (rw**2 * ca.acos(c1) + ca.acos(c2) - 0.5 * kite) / math.pi
    return ca.if_else(offset <= 1 - rw, rw**2, ca.if_else(offset >= 1 + rw, 0.0, lens))


def single_stream_tube_thrust(lambda_l, eps, area_wake, lambda_c, mu=0.0):
    r"""Lower-rotor thrust coefficient C_T,l = T_l/(ρ A (ΩR)²) from ideal coaxial momentum theory
    with one stream tube over the lower disc and uniform induced inflow ``lambda_l`` = v_l/(ΩR).

    The tube takes in the upper wake over the area fraction ``area_wake`` a_w of the disc, with the
    extra axial velocity ``eps`` ε = w_x/(ΩR) over the climb inflow ``lambda_c``, and free air over
    the rest. Mass flows (over ρ A ΩR): m_w = a_w (λ_c + ε) from the wake, m_l = λ_c + a_w ε + λ_l
    in all (μ: Glauert's resultant, √(μ² + m_l²), a heuristic extension). With the far-wake excess
    velocity W over λ_c,

    .. math::
        C_T = m_l W - m_w arepsilon,\qquad C_T (a_warepsilon + \lambda_l) = 	frac12 m_l W^2
              - 	frac12 m_w arepsilon^2

    (momentum; energy with uniform disc loading, P = T × mean through-flow), so eliminating W,
    C_T = b + √(b² + m_w ε² (m_l − m_w)), b = m_l (a_w ε + λ_l) − m_w ε. Without wake (a_w = 0) this
    is C_T = 2 m_l λ_l; in hover with r_c = 1/√2 (a_w = ½, ε = 2λ_u) it is Leishman's (2006,
    sec. 2.16) lower rotor in the vena contracta.
    """
    m_w = area_wake * (lambda_c + eps)
    m_l = ca.sqrt(mu**2 + (lambda_c + area_wake * eps + lambda_l) ** 2 + 1e-12)
    b = m_l * (area_wake * eps + lambda_l) - m_w * eps
    return b + ca.sqrt(ca.fmax(b**2 + m_w * eps**2 * (m_l - m_w), 1e-18))


def single_stream_tube_inflow(rotor, rs, ws, weights, mu, lambda_c, eps, area_wake, theta_0, iterations: int = 12):
    """Uniform induced inflow ratio λ_l of the lower rotor (``lower_inflow: single_stream_tube``):
    :func:`single_stream_tube_thrust` solved jointly with the linear-lift BET thrust of the whole
    blade, whose elements see λ_c + λ_l outside the wake and λ_c + ε + λ_l inside it (``weights``:
    azimuth average of the wake indicator g at the Gauss stations ``rs``, weights ``ws``):

        C_T,BET = (σa/2) Σ w_i [θ(r_i)(r_i² + μ²/2) − r_i (λ_c + ε g_i + λ_l)]

    Newton iterations unrolled in the graph, from the isolated-rotor axial root."""
    a = rotor.airfoil.lift_slope
    c0 = 0
    k = 0
    for r, w, g in zip(rs, ws, weights):
        sigma = rotor.solidity_at(r)              # σ(r) of a chord table, the rotor's σ otherwise
        theta = theta_0 + rotor.twist_at(r)
        c0 = c0 + 0.5 * sigma * a * w * (theta * (r * r + mu**2 / 2) - r * (lambda_c + eps * g))
        k = k + 0.5 * sigma * a * w * r
    # start: 2 λ (λ_c + λ) = c0 − k λ (the rotor without the upper wake's momentum)
    b = 2 * lambda_c + k
    lam = (-b + ca.sqrt(ca.fmax(b**2 + 8 * c0, 0))) / 4
    for _ in range(iterations):
        m_w = area_wake * (lambda_c + eps)
        t = lambda_c + area_wake * eps + lam
        m_l = ca.sqrt(mu**2 + t**2 + 1e-12)
        dm_l = t / m_l
        bb = m_l * (area_wake * eps + lam) - m_w * eps
        dbb = dm_l * (area_wake * eps + lam) + m_l
        cc = m_w * eps**2 * (m_l - m_w)
        dcc = m_w * eps**2 * dm_l
        root = ca.sqrt(ca.fmax(bb**2 + cc, 1e-18))
        f = bb + root - (c0 - k * lam)
        df = dbb + (bb * dbb + 0.5 * dcc) / root + k
        lam = lam - f / df
    return lam


def rotor_coaxial_load(spec: RotorCoaxialLoadSpec, ctx: LoadContext) -> list[BodyWrench]:
    body = ctx.bodies[spec.body]
    R_BS = ca.DM(rotation_matrix(spec.hub_rotation))
    p_up = ctx.point(spec.body, spec.hub_point)
    p_lo = p_up + R_BS @ ca.DM([0.0, 0.0, spec.spacing])
    p_W = body.point_position_W(p_up)
    v_up_B = body.point_velocity_B(p_up)
    v_lo_B = body.point_velocity_B(p_lo)
    if ctx.wind is not None:
        wind_B = body.R_WB.T @ ctx.wind(ctx.t, p_W)
        v_up_B, v_lo_B = v_up_B - wind_B, v_lo_B - wind_B
    rho = ctx.scalar(spec.density) if spec.density is not None else ctx.air_density(p_W)
    w_S = R_BS.T @ body.w_B
    v_u_S, v_l_S = R_BS.T @ v_up_B, R_BS.T @ v_lo_B
    om_u = ctx.scalar(spec.rotor_speed)
    om_l = ctx.scalar(spec.lower_rotor_speed) if spec.lower_rotor_speed is not None else om_u
    cyc = (ctx.scalar(spec.cyclic_cos), ctx.scalar(spec.cyclic_sin))

    # upper rotor: isolated
    up, lo = spec.upper.with_values(ctx.scalar), spec.lower.with_values(ctx.scalar)
    tip_u = om_u * up.radius
    mu_u = ca.sqrt(v_u_S[0] ** 2 + v_u_S[1] ** 2 + 1e-12) / tip_u
    lam_c_u = -v_u_S[2] / tip_u
    th_u = ctx.scalar(spec.collective_upper)
    v_u = uniform_inflow(up, mu_u, lam_c_u, th_u) * tip_u
    dist = spec.inflow_distribution
    if dist == "uniform":
        def upper_inflow(r, y, c, s):
            return v_u
    else:
        # static linear inflow about the isolated rotor's momentum v_u (docs/rotors.md)
        g_1c_u, g_1s_u = linear_inflow_harmonics(dist, v_u_S[0] / tip_u, float(up.rotation) * v_u_S[1] / tip_u,
                                                 lam_c_u + v_u / tip_u)

        def upper_inflow(r, y, c, s):
            return v_u * (1 + r * (g_1c_u * c + g_1s_u * s))
    F_u, M_u, *_ = disc_quadrature(up, rho, om_u, v_u_S, w_S, (th_u, *cyc), upper_inflow,
                                   spec.radial_points, spec.azimuth_points)

    # the contracted upper wake at the lower plane
    V_c = -v_u_S[2]
    r_c = wake_contraction_at(spec.wake_contraction, spec.spacing / up.radius)
    rc = r_c * up.radius
    w_wake = (V_c + v_u) / r_c**2
    w_extra = w_wake - V_c
    d = -ca.vertcat(v_u_S[0], v_u_S[1]) * spec.spacing / ca.fmax(w_wake, 1e-3)   # wake centre at the lower plane
    width = spec.wake_edge_width * up.radius
    s_l = float(lo.rotation)

    def inside(y, c_psi, s_psi):
        ex, ey = -y * c_psi, -s_l * y * s_psi            # element position in the lower hub plane
        dist = ca.sqrt((ex - d[0]) ** 2 + (ey - d[1]) ** 2 + 1e-12)
        return 0.5 * (1 - ca.tanh((dist - rc) / width))

    # azimuth-averaged wake indicator at each Gauss station of the lower blade
    rs, ws = _gauss(lo, spec.radial_points)
    n_psi = spec.azimuth_points
    frac = [sum(inside(r * lo.radius, math.cos(2 * math.pi * j / n_psi), math.sin(2 * math.pi * j / n_psi))
                for j in range(n_psi)) / n_psi for r in rs]
    tip_l = om_l * lo.radius
    mu_l = ca.sqrt(v_l_S[0] ** 2 + v_l_S[1] ** 2 + 1e-12) / tip_l
    lam_c_l = -v_l_S[2] / tip_l
    th_l = ctx.scalar(spec.collective_lower)
    p_lo_W = body.point_position_W(p_lo)
    kg = ground_effect_factor(-p_lo_W[2], lo.radius) if spec.ground_effect else 1.0
    if spec.lower_inflow == "single_stream_tube":
        # one stream tube over the lower disc taking in the part of the upper wake that crosses it
        d_abs = ca.sqrt(d[0] ** 2 + d[1] ** 2 + 1e-12) / lo.radius
        a_w = wake_overlap_fraction(d_abs, rc / lo.radius)
        lam_l = single_stream_tube_inflow(lo, rs, ws, frac, mu_l, lam_c_l, w_extra / tip_l, a_w, th_l) * kg
        v_in = v_out = lam_l * tip_l
    else:
        lam_in = zone_inflow(lo, rs, ws, frac, mu_l, lam_c_l + w_extra / tip_l, th_l, axial=True) * kg
        lam_out = zone_inflow(lo, rs, ws, [1 - f for f in frac], mu_l, lam_c_l, th_l, axial=False) * kg
        v_in, v_out = lam_in * tip_l, lam_out * tip_l

    if dist == "uniform":
        def lower_inflow(r, y, c, s):
            g = inside(y, c, s)
            return g * (v_in + w_extra) + (1 - g) * v_out
    else:
        # the linear part is added to the lower rotor's own induced velocity, with its disc mean as
        # λ_0 (the zones' mean unchanged over the disc) and the skew of the mean through-flow
        # λ_c + ā ε + λ̄_own (ā the wake's share of the blade annulus); the wake excess w_x is not
        # redistributed
        annulus = sum(w * 2 * r for r, w in zip(rs, ws))
        a_bar = sum(w * 2 * r * f for r, w, f in zip(rs, ws, frac)) / annulus
        v_own = a_bar * v_in + (1 - a_bar) * v_out
        g_1c_l, g_1s_l = linear_inflow_harmonics(dist, v_l_S[0] / tip_l, s_l * v_l_S[1] / tip_l,
                                                 lam_c_l + (a_bar * w_extra + v_own) / tip_l)

        def lower_inflow(r, y, c, s):
            g = inside(y, c, s)
            return g * (v_in + w_extra) + (1 - g) * v_out + v_own * r * (g_1c_l * c + g_1s_l * s)

    # the cyclic inputs are defined in the upper rotor's azimuth; the lower rotor's azimuth runs the
    # other way (e_r,y = −s sin ψ), so the same swashplate tilt is θ_1s → (s_l/s_u) θ_1s for it
    cyc_l = (cyc[0], (s_l / float(up.rotation)) * cyc[1])
    F_l, M_l, *_ = disc_quadrature(lo, rho, om_l, v_l_S, w_S, (th_l, *cyc_l), lower_inflow,
                                   spec.radial_points, spec.azimuth_points)
    return [force_at_point(body, R_BS @ F_u, p_up), torque_on_body(body, R_BS @ M_u),
            force_at_point(body, R_BS @ F_l, p_lo), torque_on_body(body, R_BS @ M_l)]
