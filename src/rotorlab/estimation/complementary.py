r"""Complementary navigation filter: attitude from gyro + accelerometer (+ magnetometer), position
and velocity from accelerometer + GPS (+ barometer).

Attitude (3-2-1 Euler angles Φ = (φ, θ, ψ)), per filter period T, predict with the gyro then
pull towards the accelerometer's tilt (and the magnetometer's heading) with crossover ω_c:

.. math::
    \Phi^- = \Phi + T\,E(\varphi,\theta)\,\omega_{gyro}, \qquad
    \Phi = \Phi^- + \omega_c T\,(\Phi_{meas} - \Phi^-),

    \varphi_{acc} = \operatorname{atan2}(-f_y, -f_z), \quad
    \theta_{acc} = \operatorname{atan2}(f_x, \sqrt{f_y^2 + f_z^2}), \quad
    \psi_{mag} = \operatorname{atan2}(m_{W,y}, m_{W,x}) - \operatorname{atan2}(h_y, h_x),\ h = R_y(\theta)R_x(\varphi)\,m_B

(E the Euler-rate matrix). In continuous time this is Φ̂ = ω_c/(s + ω_c) Φ_meas + s/(s + ω_c) ∫ω:
a constant gyro bias b leaves the steady error b/ω_c (for the discrete filter exactly
b (1 − ω_c T)/ω_c), accelerometer noise is low-passed at ω_c.

Translation (W, NED): v⁻ = v + T (R f + g e_z), p⁻ = p + T v, then for a GPS sample (period T_g)
p += k₁ T_g (p_gps − p), v += k₂ T_g (p_gps − p) + k₃ T_g (v_gps − v), with k₁ = 2ζω_p, k₂ = ω_p²,
k₃ = ω_v, and for a barometer sample z += k₁ T_b (−h − z), v_d += k₂ T_b (−h − z). Delayed
samples are compared with the estimate kept from their sampling time.

The full state estimate has the filter's position, attitude (as a quaternion) and body-axis
velocity Rᵀ v, the gyro's rates, and every other state at its value in ``x_ref`` (e.g. the trim).
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from ..errors import SpecError
from ..mbd.rotations import quat_to_rotation, rotation_to_euler_zyx
from .delayed import DelayedMeasurements

__all__ = ["ComplementaryFilter"]


def _euler_rotation(e):
    cr, sr, cp, sp, cy, sy = ca.cos(e[0]), ca.sin(e[0]), ca.cos(e[1]), ca.sin(e[1]), ca.cos(e[2]), ca.sin(e[2])
    Rz = ca.vertcat(ca.horzcat(cy, -sy, 0), ca.horzcat(sy, cy, 0), ca.horzcat(0, 0, 1))
    Ry = ca.vertcat(ca.horzcat(cp, 0, sp), ca.horzcat(0, 1, 0), ca.horzcat(-sp, 0, cp))
    Rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, cr, -sr), ca.horzcat(0, sr, cr))
    return Rz, Ry, Rx


def _euler_quaternion(e):
    cr, sr = ca.cos(e[0] / 2), ca.sin(e[0] / 2)
    cp, sp = ca.cos(e[1] / 2), ca.sin(e[1] / 2)
    cy, sy = ca.cos(e[2] / 2), ca.sin(e[2] / 2)
    return ca.vertcat(cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                      cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy)


def _wrap(a):
    return ca.atan2(ca.sin(a), ca.cos(a))


class ComplementaryFilter(DelayedMeasurements):
    """See the module docstring.

    Parameters
    ----------
    suite : SensorSuite
    period : float
        Filter period T [s].
    gyro, accelerometer : str
        Sensor names (required).
    magnetometer, gps, barometer : str, optional
    crossover : float
        ω_c [rad/s] of the attitude blend (ω_c T < 1).
    position_bandwidth : float
        ω_p [rad/s] of the GPS/baro position loop; ``damping`` ζ; ``velocity_gain`` k₃ [1/s].
    x_ref : array, optional
        Full state supplying the states the filter does not estimate (default the model's default state).
    """

    kind = "complementary"
    n = 0

    def __init__(self, suite, *, period: float, gyro: str, accelerometer: str, magnetometer: str | None = None,
                 gps: str | None = None, barometer: str | None = None, crossover: float = 0.5,
                 position_bandwidth: float = 1.0, damping: float = 0.9, velocity_gain: float = 1.0, x_ref=None):
        self.suite, self.model, self.period = suite, suite.model, float(period)
        if not self.period > 0:
            raise SpecError(f"estimator period must be > 0 s, got {period!r}")
        if not 0 < crossover * self.period < 1:
            raise SpecError(f"complementary filter: crossover * period must be in (0, 1), got "
                            f"{crossover} rad/s * {self.period} s")
        self.roles = {"gyro": gyro, "accelerometer": accelerometer, "magnetometer": magnetometer, "gps": gps,
                      "barometer": barometer}
        expected = {"gyro": "rate_gyro", "accelerometer": "accelerometer", "magnetometer": "magnetometer",
                    "gps": "gps", "barometer": "barometer"}
        for role, name in self.roles.items():
            if name is not None and suite.sensor(name).spec.type != expected[role]:
                raise SpecError(f"complementary filter: {role} {name!r} is a {suite.sensor(name).spec.type}, "
                                f"not a {expected[role]}")
        self.sensor_names = [n for n in self.roles.values() if n is not None]
        self.crossover, self.wp, self.zeta, self.kv = float(crossover), float(position_bandwidth), float(damping), \
            float(velocity_gain)
        m = self.model
        if not m.free_joints:
            raise SpecError(f"complementary filter: {m.name} has no free joint")
        self.joint, self.body, self.qi = m.free_joints[0]
        self.x_ref = np.asarray(m.default_state() if x_ref is None else x_ref, float)
        self.v_index = [m.state_names.index(f"{self.joint}.{c}") for c in ("vx", "vy", "vz", "wx", "wy", "wz")]
        self.delays = [0] * len(self.sensor_names)
        self._fn = None

    @property
    def nz(self) -> int:
        return 9 * (1 + self.depth)

    def initial_state(self, xhat0) -> np.ndarray:
        x = np.asarray(xhat0, float)
        qi = self.qi
        R = self._rot(x[qi + 3:qi + 7])
        eul = self._euler(R).reshape(-1)
        v_W = R @ x[self.v_index[:3]]
        z = np.concatenate([eul, x[qi:qi + 3], v_W])
        return np.tile(z, 1 + self.depth)

    @staticmethod
    def _rot(q):
        qs = ca.SX.sym("q", 4)
        return np.asarray(ca.Function("R", [qs], [quat_to_rotation(qs)])(q))

    @staticmethod
    def _euler(R):
        Rs = ca.SX.sym("R", 3, 3)
        return np.asarray(ca.Function("e", [Rs], [rotation_to_euler_zyx(Rs)])(R))

    def _slice(self, role):
        return self.suite.indices([self.roles[role]]).tolist()

    def step_function(self) -> ca.Function:
        if self._fn is not None:
            return self._fn
        m, T = self.model, self.period
        z = ca.SX.sym("z", self.nz)
        t, u, p = ca.SX.sym("t"), ca.SX.sym("u", m.nu), ca.SX.sym("p", m.np)
        y = ca.SX.sym("y", self.suite.ny)
        avail = ca.SX.sym("avail", len(self.sensor_names))
        e, pos, vel = z[0:3], z[3:6], z[6:9]
        past = self.past_blocks(z, 9, 9)
        flag = dict(zip(self.sensor_names, [avail[i] for i in range(len(self.sensor_names))]))
        w = y[self._slice("gyro")]
        f = y[self._slice("accelerometer")]
        g = m.functions["kinematics"](t, ca.DM(self.x_ref), u, p)[-1]
        # attitude: predict with the gyro (Euler-rate matrix), then blend with accelerometer tilt
        phi, th = e[0], e[1]
        Emat = ca.vertcat(ca.horzcat(1, ca.sin(phi) * ca.tan(th), ca.cos(phi) * ca.tan(th)),
                          ca.horzcat(0, ca.cos(phi), -ca.sin(phi)),
                          ca.horzcat(0, ca.sin(phi) / ca.cos(th), ca.cos(phi) / ca.cos(th)))
        Rz, Ry, Rx = _euler_rotation(e)
        R = Rz @ Ry @ Rx
        # translation predicted with the attitude of the start of the step
        vel_p = vel + T * (R @ f + ca.vertcat(0, 0, g))
        pos_p = pos + T * vel
        e_p = e + T * (Emat @ w)
        k = self.crossover * T
        a_acc = flag[self.roles["accelerometer"]]
        tilt = ca.vertcat(ca.atan2(-f[1], -f[2]), ca.atan2(f[0], ca.sqrt(f[1] ** 2 + f[2] ** 2)))
        e_new = ca.vertcat(e_p[0:2] + a_acc * k * _wrap(tilt - e_p[0:2]), e_p[2])
        if self.roles["magnetometer"]:
            mb = y[self._slice("magnetometer")]
            _, Ry2, Rx2 = _euler_rotation(e_new)
            h = Ry2 @ Rx2 @ mb
            mW = self.suite.sensor(self.roles["magnetometer"]).spec.field
            psi_m = float(np.arctan2(mW[1], mW[0])) - ca.atan2(h[1], h[0])
            e_new[2] = e_new[2] + flag[self.roles["magnetometer"]] * k * _wrap(psi_m - e_new[2])
        e_new[2] = _wrap(e_new[2])
        k1, k2 = 2 * self.zeta * self.wp, self.wp ** 2

        def at_sample(name):
            s = self.at_sample(self.sensor_names.index(name), z[0:9], past)
            return s[3:6], s[6:9]
        if self.roles["gps"]:
            name = self.roles["gps"]
            Tg = self.suite.sensor(name).period
            yg = y[self._slice("gps")]
            p_s, v_s = at_sample(name)
            dp, dv = yg[0:3] - p_s, yg[3:6] - v_s
            a = flag[name]
            pos_p = pos_p + a * k1 * Tg * dp
            vel_p = vel_p + a * (k2 * Tg * dp + self.kv * Tg * dv)
        if self.roles["barometer"]:
            name = self.roles["barometer"]
            if self.suite.sensor(name).spec.output != "altitude":
                raise SpecError(f"complementary filter: barometer {name!r} must have output: altitude")
            Tb = self.suite.sensor(name).period
            p_s, _ = at_sample(name)
            dz = -y[self._slice("barometer")][0] - p_s[2]
            a = flag[name]
            pos_p[2] = pos_p[2] + a * k1 * Tb * dz
            vel_p[2] = vel_p[2] + a * k2 * Tb * dz
        cur = ca.vertcat(e_new, pos_p, vel_p)
        z_next = ca.vertcat(cur, *self.rolled(cur, past))
        # full-state estimate
        xh = [ca.DM(self.x_ref)[i] for i in range(m.nx)]
        qi = self.qi
        quat = _euler_quaternion(e_new)
        Rz, Ry, Rx = _euler_rotation(e_new)
        vB = (Rz @ Ry @ Rx).T @ vel_p
        for i in range(3):
            xh[qi + i] = pos_p[i]
            xh[self.v_index[i]] = vB[i]
            xh[self.v_index[3 + i]] = w[i]
        for i in range(4):
            xh[qi + 3 + i] = quat[i]
        nis = ca.DM.nan(len(self.sensor_names), 1)
        self._fn = ca.Function("complementary_step", [z, t, u, y, avail, p],
                               [z_next, ca.vertcat(*xh), ca.SX(0, 1), nis],
                               ["z", "t", "u", "y", "avail", "p"], ["z_next", "xhat", "P", "nis"])
        return self._fn
