"""``flapping-rotor-demo`` derived independently with sympy.physics.mechanics (Kane's method).

One construction shared by the cross-check ``tests/test_kane_independent.py`` (rotorlab's
equations against Kane's) and the PyDy benchmark model ``benchmarks/pydy_flapping_rotor.py``.
It must stay *independent* of rotorlab: it imports sympy and numpy only and uses nothing but the
numbers of ``src/rotorlab/vehicles/flapping-rotor-demo.yaml`` (hard-coded below) and the
documented conventions:

* world N is NED (gravity along +z), body frames at the centres of mass;
* fuselage free: CoM position (x, y, z) in N, 3-2-1 Euler angles (yaw, pitch, roll) with
  R_NB = Rz(yaw) Ry(pitch) Rx(roll); generalized speeds u1..u6 = CoM velocity and angular
  velocity of the fuselage in fuselage axes (= rotorlab's base.vx .. base.wz);
* hub at fuselage point (0, 0, -0.25), prescribed spin R_BH = Rz(psi) about fuselage z; psi is a
  dynamicsymbol that is *not* a generalized coordinate (explicit time dependence), the users
  replace psi', psi'' by the rotor speed and acceleration;
* four blades on flap hinges (about the joint y axis) at e = 0.05 m, spring-damper
  k = 20 N m/rad, c = 0.05 N m s/rad, flap rates u7..u10 (= rotorlab's flapK.angle_rate);
* blade lift at 3/4 span, L = 1/2 rho |V_perp|^2 A a theta0 along -z of the blade.

The test loads this file by path; the benchmarks import it as a sibling module (their folder is
on ``sys.path`` when they run).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sm
import sympy.physics.mechanics as me

G = 9.80665
FUS_MASS, FUS_I = 4.0, (0.08, 0.20, 0.20)
HUB_MASS, HUB_I = 0.3, (0.0010, 0.0010, 0.0015)
HUB_POINT = -0.25              # fuselage point hub = (0, 0, -0.25)
BLADE_MASS, BLADE_I = 0.15, (3.125e-05, 0.006125, 0.006125)
HINGE_OFFSET = 0.05            # e: flap hinge k at e (cos psi_k, sin psi_k, 0) in hub axes
HINGE_ON_BLADE = -0.35         # blade point hinge = (-0.35, 0, 0)
LIFT_ON_BLADE = 0.1625         # blade point three_quarter_span = (0.1625, 0, 0)
RHO, K_FLAP, C_FLAP, AREA, LIFT_SLOPE = 1.225, 20.0, 0.05, 0.035, 5.7


@dataclass(frozen=True)
class FlappingRotorKane:
    """Kane's equations of the flapping rotor (``kane.kanes_equations`` already called) and the
    symbols they are written in."""

    kane: me.KanesMethod
    t: sm.Symbol
    pos: tuple          # dynamicsymbols x, y, z
    eul: tuple          # dynamicsymbols yaw, pitch, roll
    beta: tuple         # dynamicsymbols beta1..beta4
    u: tuple            # dynamicsymbols u1..u10
    psi: sm.Function    # hub azimuth (prescribed, not a coordinate)
    theta0: sm.Symbol   # collective pitch of the lift model
    kd: list            # kinematic differential equations (= 0)

    @property
    def q(self) -> list:
        """Generalized coordinates: position, Euler angles, flap angles (psi excluded)."""
        return list(self.pos) + list(self.eul) + list(self.beta)


def flapping_rotor_kane(*, lift=True, spring=True, gravity=True) -> FlappingRotorKane:
    """Free fuselage + hub on a prescribed spin psi(t) about fuselage z + 4 flapping blades.

    ``lift``, ``spring`` and ``gravity`` switch the blade lift, the flap spring-dampers and the
    weights on or off.
    """
    t = me.dynamicsymbols._t
    pos = me.dynamicsymbols("x y z")
    eul = me.dynamicsymbols("yaw pitch roll")
    beta = me.dynamicsymbols("beta1:5")
    u = me.dynamicsymbols("u1:11")
    psi = me.dynamicsymbols("psi")
    theta0 = sm.Symbol("theta0")
    q = list(pos) + list(eul) + list(beta)

    N = me.ReferenceFrame("N")
    O = me.Point("O")
    O.set_vel(N, 0)

    # fuselage: orientation by Euler angles, velocities set directly to the chosen speeds
    B = me.ReferenceFrame("B")
    B.orient_body_fixed(N, (eul[0], eul[1], eul[2]), "ZYX")
    w_euler = B.ang_vel_in(N)          # in terms of the Euler rates (for the kinematic eqs)
    B.set_ang_vel(N, u[3] * B.x + u[4] * B.y + u[5] * B.z)
    Cf = O.locatenew("Cf", pos[0] * N.x + pos[1] * N.y + pos[2] * N.z)
    Cf.set_vel(N, u[0] * B.x + u[1] * B.y + u[2] * B.z)

    # hub: at fuselage point (0, 0, -0.25), R_BH = Rz(psi) (prescribed)
    H = me.ReferenceFrame("H")
    H.orient_axis(B, B.z, psi)
    Ch = Cf.locatenew("Ch", HUB_POINT * B.z)
    Ch.v2pt_theory(Cf, N, B)

    bodies = [me.RigidBody("fuselage", Cf, B, FUS_MASS, (me.inertia(B, *FUS_I), Cf)),
              me.RigidBody("hub", Ch, H, HUB_MASS, (me.inertia(H, *HUB_I), Ch))]
    loads = []
    if gravity:
        loads += [(Cf, FUS_MASS * G * N.z), (Ch, HUB_MASS * G * N.z)]

    for k in range(4):
        psik = sm.pi / 2 * k
        Jk = me.ReferenceFrame(f"J{k + 1}")          # joint frame: R_HJ = Rz(psi_k)
        Jk.orient_axis(H, H.z, psik)
        Ak = me.ReferenceFrame(f"A{k + 1}")          # blade frame: R_JA = Ry(beta_k)
        Ak.orient_axis(Jk, Jk.y, beta[k])
        hinge = Ch.locatenew(f"G{k + 1}", HINGE_OFFSET * (sm.cos(psik) * H.x + sm.sin(psik) * H.y))
        hinge.v2pt_theory(Ch, N, H)
        Ck = hinge.locatenew(f"C{k + 1}", -HINGE_ON_BLADE * Ak.x)
        Ck.v2pt_theory(hinge, N, Ak)
        Pk = Ck.locatenew(f"P{k + 1}", LIFT_ON_BLADE * Ak.x)
        Pk.v2pt_theory(Ck, N, Ak)
        bodies.append(me.RigidBody(f"blade{k + 1}", Ck, Ak, BLADE_MASS,
                                   (me.inertia(Ak, *BLADE_I), Ck)))
        if gravity:
            loads.append((Ck, BLADE_MASS * G * N.z))
        if spring:
            torque = (-K_FLAP * beta[k] - C_FLAP * u[6 + k]) * Jk.y   # beta_k' = u_{7+k}
            loads += [(Ak, torque), (H, -torque)]
        if lift:
            V = Pk.vel(N)
            v_perp2 = V.dot(Ak.y) ** 2 + V.dot(Ak.z) ** 2
            L = sm.Rational(1, 2) * RHO * v_perp2 * AREA * LIFT_SLOPE * theta0
            loads.append((Pk, -L * Ak.z))

    kd = [pos_i.diff(t) - Cf.vel(N).dot(n_i) for pos_i, n_i in zip(pos, (N.x, N.y, N.z), strict=True)]
    kd += [w_euler.dot(b_i) - u_i for b_i, u_i in zip((B.x, B.y, B.z), u[3:6], strict=True)]
    kd += [b.diff(t) - ui for b, ui in zip(beta, u[6:], strict=True)]
    kane = me.KanesMethod(N, q_ind=q, u_ind=u, kd_eqs=kd)
    kane.kanes_equations(bodies, loads)
    return FlappingRotorKane(kane=kane, t=t, pos=tuple(pos), eul=tuple(eul), beta=tuple(beta), u=tuple(u),
                             psi=psi, theta0=theta0, kd=kd)


# --------------------------------------------------------------------------- attitude conventions
def rotation_from_quaternion(qw, qx, qy, qz):
    """R_WB of the Hamilton, scalar-first unit quaternion (broadcasts over arrays)."""
    return np.array([
        [1 - 2 * (qy**2 + qz**2), 2 * (qx * qy - qw * qz), 2 * (qx * qz + qw * qy)],
        [2 * (qx * qy + qw * qz), 1 - 2 * (qx**2 + qz**2), 2 * (qy * qz - qw * qx)],
        [2 * (qx * qz - qw * qy), 2 * (qy * qz + qw * qx), 1 - 2 * (qx**2 + qy**2)]])


def euler_zyx_from_quaternion(quat):
    """(yaw, pitch, roll) arrays with R = Rz(yaw) Ry(pitch) Rx(roll), quat shape (..., 4)."""
    quat = np.asarray(quat, float)
    R = rotation_from_quaternion(quat[..., 0], quat[..., 1], quat[..., 2], quat[..., 3])
    return (np.arctan2(R[1, 0], R[0, 0]), -np.arcsin(np.clip(R[2, 0], -1.0, 1.0)),
            np.arctan2(R[2, 1], R[2, 2]))
