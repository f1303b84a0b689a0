r"""Closed-form rotor-disc loads: the blade-element integrals of ``rotor_disc`` done analytically.

``rotor_disc`` with ``integration: closed_form`` evaluates the same blade-element model as the
quadrature of :mod:`rotorlab.aero.rotor_loads` (same frames, kinematics, flap equation, hub moment,
inflow and harmonic balance; see that module's docstring), with the azimuth and span integrals
done in closed form instead of at 12 × 8 points. This is the classical route of rotor theory
(Johnson, *Helicopter Theory*, ch. 5; Bramwell ch. 3-4; Padfield ch. 3.2), carried out here by
computer algebra on the model's own kinematics rather than copied from a book:

1. *Small-angle section aerodynamics.* With φ = w/U_T small and U ≈ U_T (U_T > 0: no reverse
   flow, valid for μ below the root cut-out r_0), the section loads of
   :func:`~rotorlab.aero.rotor_loads.section_force` become polynomials in U_T, w and θ:

   .. math:: f_z = \tfrac12\rho c\,[-a(\theta-\alpha_0)U_T^2 + a\,wU_T + C_d\,wU_T],\qquad
             f_t = \tfrac12\rho c\,[-a(\theta-\alpha_0)\,wU_T + a\,w^2 - C_d U_T^2]

   with C_d U_T² = c_{d0}U_T² + c_{d1}(θU_T² − wU_T) + c_{d2}(θU_T − w)² exactly and, in f_z,
   C_d w U_T without its c_{d2} w³/U_T term (third order). No stall (``cl_max``).
2. *Ordering.* With ε the size of the angles and inflows (θ's, β's, λ's, the climb ratio μ_z, the
   roll and pitch rates over Ω, the hinge offset e, α_0, twist, c_{d1}; c_{d0} ~ ε²; μ_x, μ_y, r,
   a and the yaw rate over Ω of order one: the yaw rate changes the blades' speed, Ω + s r, and so
   every load, as μ does; counted as ε it would drop the yaw damping of the profile and induced
   torque, N_r 7 % low for the intermeshing quadrotor), sin β = β and cos β = 1 − β²/2, and every
   integrand is kept to ``ORDER`` = 2 in ε:
   thrust and flap moments (order ε) to their first correction, the in-plane forces, torque and
   lag moments (order ε²) at their leading order. The truncated integrands are exact polynomials
   in r, cos ψ and sin ψ.
3. *Integrals.* The azimuth average of cos^i ψ sin^j ψ is (i−1)!!(j−1)!!/(i+j)!! for even i, j
   (zero otherwise), so the average is exact; the span integrals become the rotor's moments
   C_km = ∫ (c/R) r^k θ_tw(r)^m dr over r_0..1 (64-point Gauss-Legendre on the given chord and
   twist distributions, exact for linear ones).

The result is a polynomial of a few hundred terms per rotor in the nondimensional hub velocity
v_S/ΩR, rates ω_S/Ω, pitch, flap and inflow harmonics, evaluated in the graph. Against the
nonlinear quadrature the approximation costs the φ² and ε³ terms: the difference falls as ε³
(``tests/test_disc_closed_form.py``, which also checks the hover integrals of linear theory to
round-off; numbers in docs/rotors.md).

Inflow must be linear in r (uniform, ``inflow_distribution``, Pitt-Peters or none); ``bemt``
(per-annulus inflow) needs the quadrature.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from fractions import Fraction
from functools import cache
from pathlib import Path

import casadi as ca
import numpy as np

from ..cache import cache_dir
from ..spec.rotor import RotorSpec
from .disc import FlappedLoads
from .inflow import LinearInflow

__all__ = ["ORDER", "SYMBOLS", "STATE_SYMBOLS", "LinearInflow", "disc_integrands", "derive_disc_integrands",
           "rotor_moments",
           "ClosedFormRotor", "closed_form_rotor"]

ORDER = 2
"""Order in ε kept in every integrand (module docstring, step 2)."""

SYMBOLS = ("c", "sn", "r", "tw",                       # cos ψ, sin ψ, span r = y/R, twist θ_tw(r)
           "mx", "my", "mz", "p", "q", "rr",           # v_S/ΩR and ω_S/Ω (S axes)
           "t0", "t1c", "t1s", "b0", "b1c", "b1s",     # pitch and flap harmonics [rad]
           "l0", "l1c", "l1s", "e",                    # induced inflow harmonics on ΩR, hinge offset e/R
           "a", "a0", "cd0", "cd1", "cd2")             # airfoil
STATE_SYMBOLS = SYMBOLS[4:20]
"""The symbols left in a rotor's closed form once r, θ_tw and the airfoil are integrated out."""

_WEIGHT = dict.fromkeys(SYMBOLS, 0)
_WEIGHT.update(dict.fromkeys(("mz", "p", "q", "t0", "t1c", "t1s", "b0", "b1c", "b1s", "l0", "l1c", "l1s",
                              "e", "a0", "tw", "cd1"), 1))
_WEIGHT["cd0"] = 2


# ------------------------------------------------------------------------------------ derivation
def _double_factorial(n: int) -> int:
    return math.prod(range(n, 0, -2)) if n > 0 else 1


@cache
def disc_integrands(s: int, order: int = ORDER) -> dict[str, dict[tuple, Fraction]]:
    """Azimuth-averaged integrands of a rotor turning with sense ``s`` (±1), as exact polynomials
    {exponents over :data:`SYMBOLS`: rational coefficient}, truncated at ``order`` in ε.

    Derived by :func:`derive_disc_integrands` (≈ 2 s) and kept on disk in the cache directory
    (``$ROTORLAB_CACHE`` or ~/.cache/rotorlab) under a hash of this module's source, so a changed
    derivation is never read from an old cache.
    """
    source = Path(__file__).read_bytes()
    key = hashlib.sha256(source + f"{s} {order}".encode()).hexdigest()[:16]
    try:
        path = cache_dir() / f"disc_closed_form-{key}.json"
        stored = json.loads(path.read_text())
        return {name: {tuple(m): Fraction(num, den) for m, num, den in terms} for name, terms in stored.items()}
    except (OSError, ValueError, TypeError):
        pass
    derived = derive_disc_integrands(s, order)
    try:                               # an unusable cache directory only costs the derivation next time
        from ..atomic_write import write_text
        write_text(cache_dir() / f"disc_closed_form-{key}.json",
                   json.dumps({name: [[list(m), c.numerator, c.denominator] for m, c in poly.items()]
                               for name, poly in derived.items()}))
    except OSError:
        pass
    return derived


def derive_disc_integrands(s: int, order: int = ORDER) -> dict[str, dict[tuple, Fraction]]:
    """The derivation behind :func:`disc_integrands` (``sympy.polys.rings`` arithmetic). Per blade; ``aero_*`` still to be integrated over the span with the chord
    (:func:`rotor_moments`), ``inertia_*``/``spring_*`` not. Units of the nondimensional loads:

    aero_force_{x,y,z}        ⟨dF⟩ / (ρ(ΩR)²R² · c/R dr)            (S axes)
    aero_rigid_moment_{x,y,z} ⟨r e_r × dF⟩, rigid blades, about the hub, / ρ(ΩR)²R³
    aero_flap_moment_{x,y,z}  ⟨e e_r × dF + s x f_t z_b⟩, flapping blades, the aerodynamic hub moment
    aero_thrust_{1s,1c}       ⟨r sin ψ dT⟩, ⟨r cos ψ dT⟩ (dT = −dF·z_S)
    aero_flap_{0,1c,1s}       ⟨M_a⟩, 2⟨M_a cos ψ⟩, 2⟨M_a sin ψ⟩ with M_a = −x f_z
    inertia_hinge_{0,1c,1s}   the same harmonics of z_b·a_K / Ω²R
    inertia_blade_{0,1c,1s}   the same harmonics of z_b·A_b / Ω²
    spring_{x,y,z}            ⟨β h⟩, h = s e_t
    inertia_moment_{x,y,z}    ⟨e e_r × A_b⟩ / Ω²
    """
    from sympy.polys.domains import QQ
    from sympy.polys.rings import ring

    Ring, *gens = ring(",".join(SYMBOLS), QQ)
    g = dict(zip(SYMBOLS, gens))
    weights = [_WEIGHT[k] for k in SYMBOLS]

    def tr(x):
        return Ring({m: cf for m, cf in x.items() if sum(w * k for w, k in zip(weights, m)) <= order})

    def mul(*xs):
        out = Ring(1)
        for x in xs:
            out = tr(out * x)
        return out

    def dot(u, v):
        return tr(sum((mul(ui, vi) for ui, vi in zip(u, v)), Ring(0)))

    def cross(u, v):
        return [tr(mul(u[1], v[2]) - mul(u[2], v[1])), tr(mul(u[2], v[0]) - mul(u[0], v[2])),
                tr(mul(u[0], v[1]) - mul(u[1], v[0]))]

    def add(*vs):
        return [tr(sum(parts, Ring(0))) for parts in zip(*vs)]

    def times(k, u):
        return [mul(k, ui) for ui in u]

    c, sn, r, e = g["c"], g["sn"], g["r"], g["e"]
    zero = Ring(0)
    e_r, e_t, z = [-c, -s * sn, zero], [sn, -s * c, zero], [zero, zero, Ring(1)]
    w = [g["p"], g["q"], g["rr"]]
    v = [g["mx"], g["my"], g["mz"]]
    beta = g["b0"] + g["b1c"] * c + g["b1s"] * sn
    dbeta = -g["b1c"] * sn + g["b1s"] * c                     # dβ/dψ
    ddbeta = -(g["b1c"] * c + g["b1s"] * sn)                  # d²β/dψ²
    sb, cb = beta, tr(1 - mul(beta, beta) / 2)
    e_b = add(times(cb, e_r), times(-sb, z))
    z_b = add(times(sb, e_r), times(cb, z))
    de_b = add(times(-dbeta, z_b), times(cb, e_t))           # ė_b / Ω
    dde_b = add(times(-ddbeta, z_b), times(-mul(dbeta, dbeta), e_b), times(-2 * mul(dbeta, sb), e_t),
                times(-cb, e_r))                             # ë_b / Ω²
    x = r - e
    r_K, v_K = times(e, e_r), times(e, e_t)
    a_K = add(times(-e, e_r), times(Ring(2), cross(w, v_K)), cross(w, cross(w, r_K)))
    A_b = add(dde_b, times(Ring(2), cross(w, de_b)), cross(w, cross(w, e_b)))
    inflow = g["l0"] + r * (g["l1c"] * c + g["l1s"] * sn)
    V = add(v, cross(w, add(r_K, times(x, e_b))), v_K, times(x, de_b), times(-inflow, z))
    U_T, W = dot(V, e_t), tr(-dot(V, z_b))
    theta = g["t0"] + g["t1c"] * c + g["t1s"] * sn + g["tw"]
    a, a0, cd0, cd1, cd2 = (g[k] for k in ("a", "a0", "cd0", "cd1", "cd2"))
    UT2, WUT, W2 = mul(U_T, U_T), mul(W, U_T), mul(W, W)
    half = QQ(1, 2)
    cdU2 = cd0 * UT2 + cd1 * (mul(theta, UT2) - WUT) + cd2 * (mul(theta, theta, UT2) - 2 * mul(theta, WUT) + W2)
    cdWU = cd0 * WUT + cd1 * (mul(theta, WUT) - W2) + cd2 * (mul(theta, theta, WUT) - 2 * mul(theta, W2))
    f_z = tr(half * (-a * mul(theta - a0, UT2) + a * WUT + cdWU))
    f_t = tr(half * (-a * mul(theta - a0, WUT) + a * W2 - cdU2))
    dF = add(times(f_t, e_t), times(f_z, z_b))
    dT = tr(-dF[2])

    ic, isn = SYMBOLS.index("c"), SYMBOLS.index("sn")

    def average(x):
        """⟨x⟩ over ψ (exact for a polynomial in cos ψ, sin ψ)."""
        out = {}
        for m, cf in tr(x).items():
            i, j = m[ic], m[isn]
            if i % 2 or j % 2:
                continue
            key = list(m)
            key[ic] = key[isn] = 0
            key = tuple(key)
            out[key] = out.get(key, 0) + cf * QQ(_double_factorial(i - 1) * _double_factorial(j - 1),
                                                 _double_factorial(i + j))
        return Ring(out)

    def harmonics(x):
        return [average(x), average(2 * mul(x, c)), average(2 * mul(x, sn))]

    out = {}
    for k, comp in enumerate("xyz"):
        out[f"aero_force_{comp}"] = average(dF[k])
        out[f"aero_rigid_moment_{comp}"] = average(cross(times(r, e_r), dF)[k])
        out[f"aero_flap_moment_{comp}"] = average(add(cross(r_K, dF), times(s * mul(x, f_t), z_b))[k])
        out[f"spring_{comp}"] = average(s * mul(beta, e_t[k]))
        out[f"inertia_moment_{comp}"] = average(cross(r_K, A_b)[k])
    out["aero_thrust_1s"] = average(mul(r, sn, dT))
    out["aero_thrust_1c"] = average(mul(r, c, dT))
    for name, x_ in (("aero_flap", -mul(x, f_z)), ("inertia_hinge", dot(z_b, a_K)), ("inertia_blade", dot(z_b, A_b))):
        for h, val in zip(("0", "1c", "1s"), harmonics(x_)):
            out[f"{name}_{h}"] = val
    return {name: {tuple(m): Fraction(int(cf.numerator), int(cf.denominator)) for m, cf in poly.items()}
            for name, poly in out.items()}


def rotor_moments(rotor: RotorSpec, max_power: int, points: int = 64) -> np.ndarray:
    """C[k, m] = ∫ (c(r)/R) r^k θ_tw(r)^m dr over the blade r_0..1, k ≤ ``max_power``, m ≤ 2
    (Gauss-Legendre, ``points`` points; exact for polynomial chord and twist of low degree)."""
    x, w = np.polynomial.legendre.leggauss(points)
    r0 = rotor.root_cutout
    rs, ws = 0.5 * (1 - r0) * x + 0.5 * (1 + r0), 0.5 * (1 - r0) * w
    chord = np.array([rotor.chord_at(float(r)) for r in rs]) / rotor.radius
    twist = np.array([rotor.twist_at(float(r)) for r in rs])
    return np.array([[float(ws @ (chord * rs**k * twist**m)) for m in range(3)] for k in range(max_power + 1)])


# ------------------------------------------------------------------------------------ one rotor
@dataclass(frozen=True)
class ClosedFormRotor:
    """A rotor's closed form: for every quantity of :func:`disc_integrands`, the list of
    (exponents over :data:`STATE_SYMBOLS`, coefficient) with the span and the airfoil integrated out."""

    terms: dict
    symbols: tuple = STATE_SYMBOLS      # the exponents' symbols (plus "a", "tw" when those are graph symbols)

    def evaluate(self, values: dict, names) -> dict:
        """The quantities ``names`` at ``values`` (symbol -> number or casadi.SX). Terms containing
        a symbol whose value is the number 0 are skipped; monomials are shared between quantities."""
        vals = [values.get(k, 0.0) for k in self.symbols]
        is_zero = [isinstance(v, (int, float)) and v == 0 for v in vals]
        monomials = {(0,) * len(vals): 1.0}

        def monomial(m):
            got = monomials.get(m)
            if got is None:
                k = max(i for i, n in enumerate(m) if n)
                lower = list(m)
                lower[k] -= 1
                got = monomials[m] = monomial(tuple(lower)) * vals[k]
            return got

        out = {}
        for name in names:
            acc = 0.0
            for m, coef in self.terms[name]:
                if any(n and zero for n, zero in zip(m, is_zero)):
                    continue
                acc = acc + coef * monomial(m)
            out[name] = acc
        return out


@cache
def _closed_form_cached(s: int, airfoil: tuple, moments: tuple, symbolic_twist: bool = False) -> ClosedFormRotor:
    """``airfoil`` = (a, α_0, c_d0, c_d1, c_d2) with a = None for a lift-curve slope that stays a graph
    symbol; ``symbolic_twist``: the moments are those of the unit twist rate, C[k, m] · θ_tw^m, and the
    twist rate's power stays in the terms' exponents (``tw``)."""
    integrands = disc_integrands(s)
    a, a0, cd0, cd1, cd2 = airfoil
    air = {"a": a, "a0": a0, "cd0": cd0, "cd1": cd1, "cd2": cd2}
    extra = (("a",) if a is None else ()) + (("tw",) if symbolic_twist else ())
    C = np.array(moments)
    idx = {k: SYMBOLS.index(k) for k in SYMBOLS}
    state_idx = [idx[k] for k in STATE_SYMBOLS + extra]
    terms = {}
    for name, poly in integrands.items():
        acc: dict = {}
        aero = name.startswith("aero_")
        for m, cf in poly.items():
            coef = float(cf)
            for k, val in air.items():
                if m[idx[k]] and val is not None:
                    coef *= val ** m[idx[k]]
            if aero:
                coef *= C[m[idx["r"]], m[idx["tw"]]]
            elif m[idx["r"]] or m[idx["tw"]]:
                raise AssertionError(f"{name}: structural term depends on the span")
            if coef == 0.0:
                continue
            key = tuple(m[i] for i in state_idx)
            acc[key] = acc.get(key, 0.0) + coef
        terms[name] = tuple((k, v) for k, v in acc.items() if v != 0.0)
    return ClosedFormRotor(terms, STATE_SYMBOLS + extra)


@cache
def _max_span_power(s: int) -> int:
    """Highest power of r in the integrands: the rotor moments C[k, m] needed go up to it."""
    return max(m[SYMBOLS.index("r")] for poly in disc_integrands(s).values() for m in poly)


def closed_form_rotor(rotor: RotorSpec) -> ClosedFormRotor:
    """The closed form of a numeric ``rotor`` (cached per rotation sense, airfoil and chord/twist moments)."""
    C = rotor_moments(rotor, _max_span_power(int(rotor.rotation)))
    af = rotor.airfoil
    airfoil = (af.lift_slope, af.alpha_zero_lift, af.cd0, af.cd1, af.cd2)
    return _closed_form_cached(int(rotor.rotation), airfoil, tuple(map(tuple, C.tolist())))


def _is_number(value) -> bool:
    return isinstance(value, (int, float))


def _closed_form_parts(rotor: RotorSpec) -> tuple[ClosedFormRotor, dict, object]:
    """(closed form, values of its extra symbols, factor on every aerodynamic quantity) of a rotor
    whose radius, constant chord, linear twist rate or lift-curve slope may be graph symbols
    (:meth:`RotorSpec.with_values`). They factor out of the span moments,
    C[k, m] = (c/R) θ_tw^m ∫ r^k (r − 0.75)^m dr for a constant chord and linear twist (1/R for a
    chord table), and the loads are linear in a: the closed form is cached for the numeric rest and
    the symbols multiply its terms. A numeric rotor gives :func:`closed_form_rotor` and factor 1."""
    af = rotor.airfoil
    if all(_is_number(v) for v in (rotor.radius, af.lift_slope)) and \
            all(isinstance(v, tuple) or _is_number(v) for v in (rotor.chord, rotor.twist)):
        return closed_form_rotor(rotor), {}, 1.0
    table_chord, table_twist = isinstance(rotor.chord, tuple), isinstance(rotor.twist, tuple)
    chord_factor = (1.0 if table_chord else rotor.chord) / rotor.radius
    twist_symbolic = not table_twist and not _is_number(rotor.twist)
    unit = rotor.model_copy(update={"radius": 1.0, **({} if table_chord else {"chord": 1.0}),
                                    **({"twist": 1.0} if twist_symbolic else {})})
    C = rotor_moments(unit, _max_span_power(int(rotor.rotation)))
    if _is_number(chord_factor):
        C, chord_factor = C * chord_factor, 1.0
    a = af.lift_slope if _is_number(af.lift_slope) else None
    cf = _closed_form_cached(int(rotor.rotation), (a, af.alpha_zero_lift, af.cd0, af.cd1, af.cd2),
                             tuple(map(tuple, C.tolist())), twist_symbolic)
    extra = ({} if a is not None else {"a": af.lift_slope}) | ({"tw": rotor.twist} if twist_symbolic else {})
    return cf, extra, chord_factor


def _state_values(omega, R, v_S, w_S, pitch, beta, inflow: LinearInflow, hinge_offset) -> dict:
    tip = omega * R
    return {"mx": v_S[0] / tip, "my": v_S[1] / tip, "mz": v_S[2] / tip,
            "p": w_S[0] / omega, "q": w_S[1] / omega, "rr": w_S[2] / omega,
            "t0": pitch[0], "t1c": pitch[1], "t1s": pitch[2],
            "b0": beta[0], "b1c": beta[1], "b1s": beta[2],
            "l0": inflow.lam_0, "l1c": inflow.lam_1c, "l1s": inflow.lam_1s, "e": hinge_offset}


def _vec(parts):
    return ca.vertcat(*parts)


_XYZ = ("x", "y", "z")
_HARMONICS = ("0", "1c", "1s")
_SHARED = [f"aero_force_{k}" for k in _XYZ] + ["aero_thrust_1s", "aero_thrust_1c"]
_RIGID = _SHARED + [f"aero_rigid_moment_{k}" for k in _XYZ]
_FLAPPED = (_SHARED + [f"{q}_{k}" for q in ("aero_flap_moment", "spring", "inertia_moment") for k in _XYZ]
            + [f"{q}_{h}" for q in ("aero_flap", "inertia_hinge", "inertia_blade") for h in _HARMONICS])


def _evaluate(rotor: RotorSpec, rho, omega, v_S, w_S, pitch, beta, inflow: LinearInflow, hinge_offset, names):
    """The quantities ``names`` of ``rotor`` at this operating point, and the loads every mode shares:
    (values, force reference N_b ρ Ω² R⁴, hub force, thrust, thrust_1s, thrust_1c), S axes."""
    R = rotor.radius
    cf, extra, chord_factor = _closed_form_parts(rotor)
    q = cf.evaluate(_state_values(omega, R, v_S, w_S, pitch, beta, inflow, hinge_offset) | extra, names)
    if not (_is_number(chord_factor) and chord_factor == 1.0):
        q = {n: v * chord_factor if n.startswith("aero_") else v for n, v in q.items()}
    f_ref = rotor.blades * rho * omega**2 * R**4
    F = f_ref * _vec([q[f"aero_force_{k}"] for k in _XYZ])
    return q, f_ref, F, -F[2], f_ref * R * q["aero_thrust_1s"], f_ref * R * q["aero_thrust_1c"]


def rigid_loads(rotor: RotorSpec, rho, omega, v_S, w_S, pitch, inflow: LinearInflow):
    """Closed-form loads of rigid blades, as :func:`~rotorlab.aero.rotor_loads.disc_quadrature`:
    (force, moment about the hub, thrust, thrust_1s, thrust_1c), S axes."""
    q, f_ref, F, T, T_1s, T_1c = _evaluate(rotor, rho, omega, v_S, w_S, pitch, (0.0, 0.0, 0.0), inflow, 0.0, _RIGID)
    M = f_ref * rotor.radius * _vec([q[f"aero_rigid_moment_{k}"] for k in _XYZ])
    return F, M, T, T_1s, T_1c


def flapped_loads(rotor: RotorSpec, flap, rho, omega, v_S, w_S, pitch, beta, inflow: LinearInflow):
    """Closed-form loads of flapping blades, as :func:`~rotorlab.aero.rotor_loads.flapped_loads`
    (returns its :class:`~rotorlab.aero.rotor_loads.FlappedLoads`)."""
    R, nb = rotor.radius, rotor.blades
    I_b, S_b, K_b = flap.blade_inertia, flap.blade_first_moment, flap.stiffness
    q, f_ref, F, T, T_1s, T_1c = _evaluate(rotor, rho, omega, v_S, w_S, pitch, beta, inflow, flap.hinge_offset,
                                           _FLAPPED)
    M = (f_ref * R * _vec([q[f"aero_flap_moment_{k}"] for k in _XYZ])
         + nb * K_b * _vec([q[f"spring_{k}"] for k in _XYZ])
         - nb * S_b * R * omega**2 * _vec([q[f"inertia_moment_{k}"] for k in _XYZ]))
    # flap equation residual E/(I_β Ω²) = (M_in + K_β β − M_a)/(I_β Ω²), harmonics (module rotor_loads)
    lock = rho * R**5 / I_b
    stiffness = K_b / (I_b * omega**2)
    residual = [-(S_b * R / I_b) * q[f"inertia_hinge_{h}"] - q[f"inertia_blade_{h}"] + stiffness * b
                - lock * q[f"aero_flap_{h}"] for h, b in zip(_HARMONICS, beta)]
    return FlappedLoads(F, M, T, T_1s, T_1c, _vec(residual))
