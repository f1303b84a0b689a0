"""``flapping-rotor-demo`` written independently with sympy.physics.mechanics, for PyDy.

The Kane construction is :func:`kane_flapping_rotor.flapping_rotor_kane` (``benchmarks/
kane_flapping_rotor.py``, the same model ``tests/test_kane_independent.py`` checks rotorlab
against); this module only repackages it for PyDy's code generators. It uses only the numbers of
``src/rotorlab/vehicles/flapping-rotor-demo.yaml`` and the documented conventions (listed in
that module), nothing of rotorlab's internals.

For PyDy the prescribed azimuth psi is kept as an extra *coordinate* (the last one) whose
kinematic equation is psi' = Omega, with Omega (rotor speed) and dOmega (rotor acceleration,
psi'') constants; so the state is x = [x, y, z, yaw, pitch, roll, beta1..4, psi, u1..u10] (21)
and the generated right-hand side is exactly the "minimal mass matrix" form

    M(q, u) u' = F(q, u),    q' = G(q, u)

that :func:`pydy.codegen.ode_function_generators.generate_ode_function` accepts.
"""

from __future__ import annotations

import math

import numpy as np
import sympy as sm
import sympy.physics.mechanics as me

from kane_flapping_rotor import euler_zyx_from_quaternion, flapping_rotor_kane

#: PyDy state order (coordinates then speeds)
STATE_NAMES = (["x", "y", "z", "yaw", "pitch", "roll"] + [f"beta{k}" for k in range(1, 5)] + ["psi"]
               + [f"u{k}" for k in range(1, 11)])


def derive():
    """Kane's equations of the flapping rotor.

    Returns a dict with ``coordinates`` (11 dynamicsymbols, psi last), ``speeds`` (10),
    ``constants`` (Omega, dOmega, theta0), ``mass_matrix`` (10x10), ``forcing`` (10x1) and
    ``coordinate_derivatives`` (11x1), ready for ``generate_ode_function``.
    """
    ks = flapping_rotor_kane()
    kane, kd, t, psi, theta0 = ks.kane, ks.kd, ks.t, ks.psi, ks.theta0
    pos, eul, beta, u, q = ks.pos, ks.eul, ks.beta, list(ks.u), ks.q
    Om, dOm = sm.symbols("Omega dOmega")

    # prescribed spin: psi'' -> dOmega, psi' -> Omega (in that order); psi stays a coordinate
    def prescribe(expr):
        expr = me.msubs(expr, {psi.diff(t, 2): dOm})
        return me.msubs(expr, {psi.diff(t): Om})

    M = prescribe(kane.mass_matrix)
    F = prescribe(kane.forcing)
    qdot_map = kane.kindiffdict()
    # Kane's solved Euler-angle rates come out of sympy's linear solve with a spurious
    # 1/(expression that vanishes at zero attitude) -- nan at the benchmark's initial state. Use the
    # closed form of the same 3-2-1 kinematics instead (checked numerically against kd below).
    yaw, pitch, roll = eul
    wy_wz = sm.sin(roll) * u[4] + sm.cos(roll) * u[5]
    euler_rates = [wy_wz / sm.cos(pitch), sm.cos(roll) * u[4] - sm.sin(roll) * u[5],
                   u[3] + wy_wz * sm.tan(pitch)]
    rates = [qdot_map[qi.diff(t)] for qi in pos] + euler_rates + [qdot_map[b.diff(t)] for b in beta]
    check = dict(zip(q + list(u), [0.3, -0.2, 0.1, 0.4, -0.3, 0.7, 0.1, -0.1, 0.2, 0.05]
                     + [0.5, -1.0, 0.3, 1.1, -0.7, 0.4, 2.0, -2.0, 1.0, 0.5]))
    check.update({qi.diff(t): r.subs(check) for qi, r in zip(q, rates, strict=True)})
    residual = max(abs(float(e.subs(check))) for e in kd)
    assert residual < 1e-12, f"closed-form kinematics do not satisfy Kane's kd_eqs ({residual:g})"
    qdot = prescribe(sm.Matrix(rates + [Om]))
    coordinates = q + [psi]
    allowed = set(coordinates) | set(u) | {Om, dOm, theta0, t}
    for expr in (M, F, qdot):
        extra = expr.free_symbols - allowed
        assert not extra, f"unsubstituted symbols {extra}"
        assert not expr.atoms(sm.Derivative), "derivatives left in the equations"
    return {"coordinates": coordinates, "speeds": list(u), "constants": [Om, dOm, theta0],
            "mass_matrix": M, "forcing": F, "coordinate_derivatives": qdot}


def generate_rhs(eqs, generator="cython", **options):
    """PyDy right-hand side ``rhs(x, t, p)`` (odeint argument order), p = [Omega, dOmega, theta0]."""
    from pydy.codegen.ode_function_generators import generate_ode_function
    return generate_ode_function(eqs["forcing"], eqs["coordinates"], eqs["speeds"], eqs["constants"],
                                 mass_matrix=eqs["mass_matrix"],
                                 coordinate_derivatives=eqs["coordinate_derivatives"],
                                 generator=generator, constants_arg_type="array", **options)


# --------------------------------------------------------------------------- state conversion
def pydy_state_from_rotorlab(x):
    """rotorlab state (22: pos, quat wxyz, azimuth, 4 flaps, 6 body velocities, 4 flap rates)
    -> PyDy state (21: pos, yaw, pitch, roll, 4 flaps, psi, u1..u10)."""
    x = np.asarray(x, float)
    yaw, pitch, roll = (float(a) for a in euler_zyx_from_quaternion(x[3:7]))
    return np.concatenate([x[0:3], [yaw, pitch, roll], x[8:12], [x[7]], x[12:22]])


#: names of the physical quantities compared between the two models
PHYSICAL_NAMES = (["x", "y", "z", "yaw", "pitch", "roll"] + [f"flap{k}" for k in range(1, 5)]
                  + ["vx", "vy", "vz", "wx", "wy", "wz"] + [f"flap{k}_rate" for k in range(1, 5)])


def physical_from_rotorlab(X):
    """(n, 20) physical quantities of rotorlab states X (n, 22): position, Euler angles of the
    attitude (independent of the quaternion sign), flap angles, body velocities, flap rates."""
    X = np.atleast_2d(np.asarray(X, float))
    yaw, pitch, roll = euler_zyx_from_quaternion(X[:, 3:7])
    return np.column_stack([X[:, 0:3], yaw, pitch, roll, X[:, 8:12], X[:, 12:22]])


def physical_from_pydy(X):
    """(n, 20) physical quantities of PyDy states X (n, 21), same order as physical_from_rotorlab."""
    X = np.atleast_2d(np.asarray(X, float))
    return np.column_stack([X[:, 0:10], X[:, 11:21]])


def wrap_angle_difference(d):
    return (d + math.pi) % (2 * math.pi) - math.pi
