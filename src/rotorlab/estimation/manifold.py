r"""Reduced (error-state) coordinates of a model's state: the chart :func:`rotorlab.analysis.linearize` uses.

A full state x = [q; v; z] holds one unit quaternion per free joint. Filters, LQR and MPC work in
the reduced coordinates ξ of :class:`~rotorlab.analysis.LinearModel`: every quaternion is
replaced by the body-axis rotation error δθ of

.. math:: q = q_0 \otimes \exp(\delta\theta), \qquad \exp(\delta\theta) \approx
          (1 - |\delta\theta|^2/8,\ \delta\theta/2\,(1 - |\delta\theta|^2/24))

and integrated prescribed coordinates (a rotor azimuth) are dropped, except those kept
(``keep``, as ``linearize(..., keep_coordinates=...)``: an actuator angle driven by a rate input). :func:`retract` is
x = φ(δξ; x₀) (the same map, by the same code, as ``linearize``), :func:`local` its inverse
δξ = ψ(x; x₀) with δθ = 2 asin(|r_v|) r_v/|r_v| (r = q₀* ⊗ q, short arc) by its series, so that
ψ(φ(δξ)) = δξ + O(|δξ|⁵).

References
----------
.. [1] J. Solà, "Quaternion kinematics for the error-state Kalman filter", arXiv:1711.02508 (2017), sec. 7.
"""

from __future__ import annotations

from functools import cache

import casadi as ca
import numpy as np

from ..analysis.linearization import _Layout, _quat_conj, _quat_exp, _symbolic, kept_coordinates, prescribed_coordinates
from ..mbd.rotations import quat_multiply

__all__ = ["ReducedChart", "chart", "chart_of"]


class ReducedChart:
    """φ and ψ of one model as CasADi expressions and functions.

    Attributes
    ----------
    n : int
        Size of ξ (``names``: the state names of ``linearize``'s LinearModel).
    names, units : list[str]
    """

    def __init__(self, model, keep: tuple = ()):
        prescribed = _symbolic(model, True, keep).prescribed
        self.keep = tuple(keep)
        self.layout = _Layout(model, True, prescribed)
        self.model = model
        self.n = self.layout.n
        self.names = list(self.layout.names)
        self.units = list(self.layout.units)
        x0 = ca.SX.sym("x0", model.nx)
        d = ca.SX.sym("dxi", self.n)
        x = ca.SX.sym("x", model.nx)
        self.retract_fn = ca.Function("retract", [x0, d], [self.retract(x0, d)], ["x0", "dxi"], ["x"])
        self.local_fn = ca.Function("local", [x, x0], [self.local(x, x0)], ["x", "x0"], ["dxi"])

    def retract(self, x0, d):
        """x = φ(δξ; x₀) (prescribed coordinates kept at their value in x₀)."""
        parts = [x0[i] for i in range(self.model.nx)]
        j = 0
        for kind, i, _joint in self.layout.entries:
            if kind == "state":
                parts[i] = x0[i] + d[j]
                j += 1
            else:
                q = quat_multiply(x0[i:i + 4], _quat_exp(d[j:j + 3]))
                q = q / ca.norm_2(q)
                for k in range(4):
                    parts[i + k] = q[k]
                j += 3
        return ca.vertcat(*parts)

    def local(self, x, x0):
        """δξ = ψ(x; x₀)."""
        rows = []
        for kind, i, _joint in self.layout.entries:
            if kind == "state":
                rows.append(x[i] - x0[i])
            else:
                r = quat_multiply(_quat_conj(x0[i:i + 4]), x[i:i + 4])
                r = r / ca.norm_2(r)
                s2 = ca.dot(r[1:4], r[1:4])
                # δθ = 2 asin(|r_v|) r_v/|r_v| by its series (smooth at 0), on the short arc (r_w >= 0)
                rows.append(2 * ca.sign(r[0] + 1e-300) * (1 + s2 / 6 + 3 * s2 * s2 / 40) * r[1:4])
        return ca.vertcat(*rows) if rows else ca.SX(0, 1)

    def local_numeric(self, x, x0) -> np.ndarray:
        return np.asarray(self.local_fn(x, x0)).reshape(-1)

    def retract_numeric(self, x0, d) -> np.ndarray:
        return np.asarray(self.retract_fn(x0, d)).reshape(-1)

    def index(self, name: str) -> int:
        """Position of a reduced state by name."""
        try:
            return self.names.index(name)
        except ValueError:
            from ..errors import SpecError
            raise SpecError(f"unknown reduced state {name!r}; states: {', '.join(self.names)}") from None


@cache
def _chart(model, keep: tuple) -> ReducedChart:
    return ReducedChart(model, keep)


def chart(model, keep=()) -> ReducedChart:
    """The (cached) reduced chart of ``model`` (with the integrated prescribed coordinates ``keep``)."""
    return _chart(model, kept_coordinates(model, keep))


def chart_of(model, lin) -> ReducedChart:
    """The chart of ``model`` in which a linear model ``lin`` of it has its states (the prescribed
    coordinates that ``lin`` kept as states, see ``linearize(..., keep_coordinates=...)``)."""
    known = set(prescribed_coordinates(model))
    return chart(model, [n for n in lin.state_names if n in known])
