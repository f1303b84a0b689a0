r"""Exact linearization of a model's graph (Floquet analysis and averaging: :mod:`rotorlab.analysis.periodic`).

:func:`linearize` differentiates the CasADi graph of ``model.functions["xdot"]`` (``casadi.jacobian``,
no finite differences) at an operating point (t, x0, u0, p) and returns a :class:`LinearModel`

.. math:: \dot{\delta\xi} = A\,\delta\xi + B\,\delta u, \qquad \delta y = C\,\delta\xi + D\,\delta u

in *reduced* coordinates ξ:

* every unit quaternion (4 states) of a free joint is replaced by the body-axis rotation error
  δθ (3 states, ``<joint>.dtheta_x/_y/_z`` [rad]) of :math:`q = q_0 \otimes \exp(\delta\theta)`, so
  the linear model has no spurious zero eigenvalue or uncontrollable direction from :math:`|q| = 1`
  (``reduce_attitude=True``);
* integrated prescribed coordinates (a rotor azimuth ψ with ψ̇ = Ω an input) are dropped: their row
  of ∂ẋ/∂x is zero and their rate is an input, so they are not dynamics but a clock. The model is
  the *frozen-azimuth* model at the ψ of ``x0`` (see :mod:`rotorlab.analysis.periodic` for
  periodic coefficients: Floquet analysis and averaging). ``keep_coordinates`` keeps chosen ones
  as states (an actuator angle driven by a rate input, e.g. a tilting mechanism: its row of A is
  zero, its row of B selects the rate input, and its column of A is its effect on the vehicle).

References
----------
.. [1] Drake, ``systems::Linearize`` and ``FirstOrderTaylorApproximation`` (refuse non-equilibria).
.. [2] J. Solà, J. Deray, D. Atchuthan, "A micro Lie theory for state estimation in robotics",
   arXiv:1812.01537 (2018), eqs. (143)-(145): right Jacobian of SO(3) and its inverse.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from .. import _compat
from ..errors import DimensionError, NotAnEquilibriumError, OperatingPointError, SpecError
from ..mbd.rotations import quat_multiply, skew
from ..units import rate_unit
from ..workspace import parameter_vector

__all__ = [
    "LinearModel",
    "linearize",
    "default_ignored_states",
    "prescribed_coordinates",
    "kept_coordinates",
]


# ----------------------------------------------------------------------------------------------
# the linear model


@dataclass(frozen=True, eq=False)
class LinearModel:
    r"""A linear time-invariant model about an operating point, in deviation variables.

    .. math::
        \dot{\delta\xi} = A\,\delta\xi + B\,\delta u + \dot\xi_0, \qquad
        y = y_0 + C\,\delta\xi + D\,\delta u

    with δξ = ξ − ξ0 the reduced state deviation (``state_names``; rotation errors δθ in the
    body axes of each free joint, ξ0 = 0 for them), δu = u − u0, and ξ̇0 the residual at the point
    (``xdot0``: zero at an equilibrium, the constant drift of e.g. positions in steady flight).

    Attributes
    ----------
    A, B, C, D : numpy.ndarray
        (n, n), (n, m), (l, n), (l, m), read-only.
    state_names, state_units, input_names, input_units, output_names, output_units : tuple[str, ...]
    x0 : numpy.ndarray
        Full state of the point (model layout, quaternions normalised).
    u0, p : numpy.ndarray
        Inputs and parameters of the point.
    t : float
        Time of the point [s].
    y0 : numpy.ndarray
        Output values at the point.
    xdot0 : numpy.ndarray
        ξ̇ at the point (reduced order).
    dropped_states : tuple[str, ...]
        Integrated prescribed coordinates held at their value in ``x0`` (not states of the model).
    ignored_states : tuple[str, ...]
        States excluded from the equilibrium check.
    E : numpy.ndarray
        ∂x/∂ξ at the point (nx × n): a full-state deviation δx ≈ E δξ.
    T : numpy.ndarray
        Left inverse of ``E`` used for the rates (n × nx): ξ̇ = T ẋ at the point.
    reduce_attitude : bool
    description : str
        How the model was obtained (point linearization, averaging).
    """

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    state_names: tuple
    state_units: tuple
    input_names: tuple
    input_units: tuple
    output_names: tuple
    output_units: tuple
    x0: np.ndarray
    u0: np.ndarray
    p: np.ndarray
    t: float
    y0: np.ndarray
    xdot0: np.ndarray
    dropped_states: tuple = ()
    ignored_states: tuple = ()
    E: np.ndarray | None = None
    T: np.ndarray | None = None
    reduce_attitude: bool = True
    description: str = "linearization"
    # every signal that `select` can pick: name -> (C row, D row, y0, unit)
    _catalog: dict = field(default_factory=dict, repr=False)

    def __post_init__(self):
        for name in ("A", "B", "C", "D", "x0", "u0", "p", "y0", "xdot0", "E", "T"):
            value = getattr(self, name)
            if value is not None:
                arr = np.array(value, dtype=float, copy=True)
                arr.setflags(write=False)
                object.__setattr__(self, name, arr)
        for name in ("state_names", "state_units", "input_names", "input_units", "output_names",
                     "output_units", "dropped_states", "ignored_states"):
            object.__setattr__(self, name, tuple(getattr(self, name)))

    # ---------------------------------------------------------------- sizes and lookup
    @property
    def nx(self) -> int:
        """Number of (reduced) states n."""
        return self.A.shape[0]

    @property
    def nu(self) -> int:
        return self.B.shape[1]

    @property
    def ny(self) -> int:
        return self.C.shape[0]

    def __repr__(self) -> str:
        return (f"LinearModel({self.description}: nx={self.nx}, nu={self.nu}, ny={self.ny}, t={self.t:g}, "
                f"max|xdot0|={np.max(np.abs(self.xdot0), initial=0.0):.2g})")

    def _repr_html_(self) -> str:
        from ..plots.html import linear_model_html
        return linear_model_html(self)

    def state_index(self, name: str) -> int:
        """Index of a reduced state by name."""
        try:
            return self.state_names.index(name)
        except ValueError:
            raise SpecError(f"unknown state {name!r}; states: {', '.join(self.state_names)}") from None

    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of A [1/s], sorted by real part then imaginary part."""
        return np.sort_complex(np.linalg.eigvals(self.A)) if self.nx else np.zeros(0, complex)

    @property
    def available_outputs(self) -> tuple:
        """Names :meth:`select` accepts as outputs: reduced states, full states, model outputs."""
        return tuple(self._catalog)

    # ---------------------------------------------------------------- sub-systems
    def select(self, inputs: Sequence[str] | None = None, outputs: Sequence[str] | None = None) -> LinearModel:
        """The same model with a subset of the inputs and a chosen set of outputs.

        Parameters
        ----------
        inputs : list of str, optional
            Input names (default: all, in order).
        outputs : list of str, optional
            Any of :attr:`available_outputs`: reduced state names, full state names (e.g. a
            quaternion component) and the model's output channels (default: the current outputs).
        """
        in_idx = _indices(inputs, self.input_names, "input") if inputs is not None else list(range(self.nu))
        if outputs is None:
            C, D, y0, units, names = self.C, self.D, self.y0, self.output_units, self.output_names
        else:
            names = tuple(outputs)
            rows = []
            for name in names:
                if name not in self._catalog:
                    raise SpecError(f"unknown output {name!r}; available: {', '.join(self._catalog)}")
                rows.append(self._catalog[name])
            C = np.array([r[0] for r in rows]).reshape(len(rows), self.nx)
            D = np.array([r[1] for r in rows]).reshape(len(rows), len(self.input_names))
            y0 = np.array([r[2] for r in rows], dtype=float)
            units = tuple(r[3] for r in rows)
        catalog = {k: (c, d[in_idx], y, un) for k, (c, d, y, un) in self._catalog.items()}
        return LinearModel(
            A=self.A, B=self.B[:, in_idx], C=C, D=np.asarray(D)[:, in_idx], state_names=self.state_names,
            state_units=self.state_units, input_names=[self.input_names[i] for i in in_idx],
            input_units=[self.input_units[i] for i in in_idx], output_names=names, output_units=units,
            x0=self.x0, u0=self.u0, p=self.p, t=self.t, y0=y0, xdot0=self.xdot0,
            dropped_states=self.dropped_states, ignored_states=self.ignored_states, E=self.E, T=self.T,
            reduce_attitude=self.reduce_attitude, description=self.description, _catalog=catalog)

    # ---------------------------------------------------------------- python-control
    def to_statespace(self):
        """A python-control ``StateSpace`` with the same A, B, C, D and signal names.

        python-control forbids ``.`` in signal names (it is its ``system.signal`` separator), so
        ``base.vx`` becomes ``base_vx``; the names are made unique with a ``_k`` suffix if needed.
        """
        import control

        def clean(names):
            out, seen = [], set()
            for k, n in enumerate(names):
                c = n.replace(".", "_")
                if c in seen:
                    c = f"{c}_{k}"
                seen.add(c)
                out.append(c)
            return out

        kwargs = {"states": clean(self.state_names), "inputs": clean(self.input_names),
                  "outputs": clean(self.output_names)}
        try:
            return control.ss(self.A, self.B, self.C, self.D, **kwargs)
        except TypeError:   # python-control without signal-name keywords (< 0.9)
            return control.ss(self.A, self.B, self.C, self.D)

    def arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """(A, B, C, D)."""
        return self.A, self.B, self.C, self.D


def _indices(names, known, what) -> list[int]:
    if isinstance(names, str):
        names = [names]
    out = []
    for n in names:
        if n not in known:
            raise SpecError(f"unknown {what} {n!r}; {what}s: {', '.join(known) or '(none)'}")
        out.append(list(known).index(n))
    return out


# ----------------------------------------------------------------------------------------------
# the symbolic linearization, built once per model


def _quat_exp(d):
    """exp(δθ) = (cos(θ/2), sin(θ/2) δθ/θ), θ = |δθ|, by its Taylor series to O(θ⁶).

    The series avoids the 0/0 of the closed form at δθ = 0 (where CasADi's derivative of |δθ|
    is NaN); derivatives at the origin are exact through fourth order."""
    th2 = ca.dot(d, d)
    w = 1 - th2 / 8 + th2 * th2 / 384
    s = 0.5 - th2 / 48 + th2 * th2 / 3840
    return ca.vertcat(w, s * d[0], s * d[1], s * d[2])


def _quat_conj(q):
    return ca.vertcat(q[0], -q[1], -q[2], -q[3])


def _right_jacobian_inverse(d):
    """J_r⁻¹(δθ) = I + ½ δθ̃ + (1/θ² − (1 + cos θ)/(2 θ sin θ)) δθ̃², series to O(θ⁴) ([2], eq. 144)."""
    S = skew(d)
    th2 = ca.dot(d, d)
    return ca.SX.eye(3) + 0.5 * S + (1.0 / 12 + th2 / 720) * (S @ S)


class _Layout:
    """Which full states become which reduced states."""

    def __init__(self, model, reduce_attitude: bool, prescribed: list[int]):
        self.nx = model.nx
        self.prescribed = list(prescribed)
        quat_start = {}
        for joint, _child, qi in model.free_joints:
            quat_start[qi + 3] = joint
        self.entries = []        # ('state', i) or ('quat', i0, joint)
        names, units = [], []
        i = 0
        while i < model.nx:
            if reduce_attitude and i in quat_start:
                joint = quat_start[i]
                self.entries.append(("quat", i, joint))
                names += [f"{joint}.dtheta_{a}" for a in "xyz"]
                units += ["rad"] * 3
                i += 4
                continue
            if i not in self.prescribed:
                self.entries.append(("state", i, None))
                names.append(model.state_names[i])
                units.append(model.state_units[i])
            i += 1
        self.names, self.units = names, units
        self.n = len(names)


def _detect_prescribed(model, xdot, xs, us) -> list[int]:
    """Indices of q whose rate is an input and does not depend on x (integrated prescribed
    coordinates, e.g. ``shaft.azimuth`` with ψ̇ = Ω): row of ∂ẋ/∂x structurally zero and ẋ_i
    depending on u."""
    if model.nu == 0:
        return []
    rows = set(ca.jacobian_sparsity(xdot, xs).get_triplet()[0])      # structure only: no Jacobian built
    return [i for i in range(model.nq) if i not in rows and ca.depends_on(xdot[i], us)]


def _prescribed_indices(model) -> list[int]:
    """Indices of :func:`prescribed_coordinates` (once per description, see ``Model.derived``)."""
    def detect(m):
        xs, us = ca.SX.sym("x", m.nx), ca.SX.sym("u", m.nu)
        xdot = m.functions["xdot"](ca.SX.sym("t"), xs, us, ca.SX.sym("p", m.np))
        return tuple(_detect_prescribed(m, xdot, xs, us))
    return list(model.derived(("prescribed coordinates",), detect))


class _Symbolic:
    """CasADi functions of (t, x0, u, p): A, B, ξ̇0, C_y, D_y, y0, E, T at δξ = 0; the full
    Jacobian and an RK4 step of the variational equation for Floquet analysis."""

    def __init__(self, model, reduce_attitude: bool, keep: tuple = ()):
        nx, nu, npar = model.nx, model.nu, model.np
        t = ca.SX.sym("t")
        x0 = ca.SX.sym("x0", nx)
        u = ca.SX.sym("u", nu)
        p = ca.SX.sym("p", npar)
        self.prescribed = [i for i in _prescribed_indices(model) if model.state_names[i] not in keep]
        lay = _Layout(model, reduce_attitude, self.prescribed)
        self.layout = lay
        d = ca.SX.sym("dxi", lay.n)

        # x = φ(δξ; x0)
        parts = [x0[i] for i in range(nx)]
        j = 0
        for kind, i, _joint in lay.entries:
            if kind == "state":
                parts[i] = x0[i] + d[j]
                j += 1
            else:
                q = quat_multiply(x0[i:i + 4], _quat_exp(d[j:j + 3]))
                for k in range(4):
                    parts[i + k] = q[k]
                j += 3
        x_of_d = ca.vertcat(*parts)

        def reduced_rate(xdot):
            rows = []
            j = 0
            for kind, i, _joint in lay.entries:
                if kind == "state":
                    rows.append(xdot[i])
                    j += 1
                else:
                    dj = d[j:j + 3]
                    r = _quat_exp(dj)
                    rdot = quat_multiply(_quat_conj(x0[i:i + 4]), xdot[i:i + 4])
                    w_r = 2 * quat_multiply(_quat_conj(r), rdot)[1:4]
                    rows.append(_right_jacobian_inverse(dj) @ w_r)
                    j += 3
            return ca.vertcat(*rows) if rows else ca.SX(0, 1)

        f = model.functions["xdot"](t, x_of_d, u, p)
        xidot = reduced_rate(f)
        xd = ca.SX.sym("xd", nx)
        T = ca.jacobian(reduced_rate(xd), xd)
        y = model.functions["outputs"](t, x_of_d, u, p)
        A = ca.jacobian(xidot, d)
        B = ca.jacobian(xidot, u)
        Cy = ca.jacobian(y, d)
        Dy = ca.jacobian(y, u)
        E = ca.jacobian(x_of_d, d)
        lin = ca.Function("linearize", [t, x0, u, p, d], [A, B, xidot, Cy, Dy, y, E, T],
                          ["t", "x0", "u", "p", "dxi"], ["A", "B", "xidot", "C", "D", "y", "E", "T"])
        self.lin = lin
        self.n = lay.n
        self._dims = (model.nx, model.nu, model.np)
        self._xdot = model.functions["xdot"]
        self._variational = None

    def evaluate(self, t, x0, u, p):
        out = self.lin(t, x0, u, p, np.zeros(self.n))
        return [np.array(o, dtype=float) for o in out]

    def variational_step(self):
        """RK4 step (t, h, x, Φ, u_a, u_m, u_b, p) -> (x⁺, Φ⁺) of ẋ = f, Φ̇ = (∂f/∂x) Φ (full x)."""
        if self._variational is None:
            nx, nu, npar = self._dims
            t, h = ca.SX.sym("t"), ca.SX.sym("h")
            x = ca.SX.sym("x", nx)
            Phi = ca.SX.sym("Phi", nx, nx)
            ua, um, ub = ca.SX.sym("ua", nu), ca.SX.sym("um", nu), ca.SX.sym("ub", nu)
            p = ca.SX.sym("p", npar)
            xs = ca.SX.sym("xs", nx)
            us = ca.SX.sym("us", nu)
            ts = ca.SX.sym("ts")
            fs = self._xdot(ts, xs, us, p)
            F = ca.Function("f_var", [ts, xs, us, p], [fs, ca.jacobian(fs, xs)])

            def rhs(tt, xx, PP, uu):
                fx, J = F(tt, xx, uu, p)
                return fx, J @ PP

            k1, K1 = rhs(t, x, Phi, ua)
            k2, K2 = rhs(t + h / 2, x + h / 2 * k1, Phi + h / 2 * K1, um)
            k3, K3 = rhs(t + h / 2, x + h / 2 * k2, Phi + h / 2 * K2, um)
            k4, K4 = rhs(t + h, x + h * k3, Phi + h * K3, ub)
            x_next = x + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            P_next = Phi + h / 6 * (K1 + 2 * K2 + 2 * K3 + K4)
            self._variational = ca.Function("variational_rk4", [t, h, x, Phi, ua, um, ub, p],
                                            [x_next, P_next])
        return self._variational


def _symbolic(model, reduce_attitude: bool, keep: Sequence[str] = ()) -> _Symbolic:
    """The symbolic linearization of ``model``'s graph (made once per description and kept
    coordinates, see ``Model.derived``)."""
    key, kept = bool(reduce_attitude), kept_coordinates(model, keep)
    name = ("linearization", key) if not kept else ("linearization", key, kept)
    return model.derived(name, lambda m: _Symbolic(m, key, kept))


def kept_coordinates(model, keep: Sequence[str] | None) -> tuple:
    """``keep`` checked against :func:`prescribed_coordinates` and put in state order."""
    if not keep:
        return ()
    if isinstance(keep, str):
        keep = [keep]
    known = prescribed_coordinates(model)
    unknown = [k for k in keep if k not in known]
    if unknown:
        raise SpecError(f"keep_coordinates: {unknown[0]!r} is not an integrated prescribed coordinate of "
                        f"{model.name} (they are: {', '.join(known) or 'none'})")
    return tuple(n for n in known if n in keep)


# ----------------------------------------------------------------------------------------------
# argument handling


def _operating_state(model, x, what: str = "x0") -> np.ndarray:
    """A checked copy of the state ``x`` (named values for ``model.make_state``, or an array of
    length nx) with its quaternions normalised; the errors name the argument ``what``. Shared by
    :func:`linearize` and friends (``x0``) and :func:`rotorlab.analysis.trim` (``x_guess``).

    Raises
    ------
    DimensionError
        An array of the wrong length.
    OperatingPointError
        Non-finite entries, or a free joint's quaternion of (near) zero norm.
    """
    if isinstance(x, Mapping):
        x = model.make_state(x)
    else:
        if isinstance(x, (str, bytes)):
            raise DimensionError(f"{what}: expected {model.nx} numbers, values by name or an operating point, got "
                                 f"the string {x[:80]!r}")
        try:
            x = np.asarray(x, dtype=float).reshape(-1)
        except (TypeError, ValueError) as err:
            raise DimensionError(f"{what}: expected {model.nx} numbers, got {type(x).__name__} "
                                 f"({str(err)[:100]})") from None
        if x.size != model.nx:
            raise DimensionError(f"{what} must have length nx = {model.nx}, got {x.size}")
        x = x.copy()
    if not np.all(np.isfinite(x)):
        bad = [model.state_names[k] for k in np.flatnonzero(~np.isfinite(x))[:5]]
        raise OperatingPointError(f"{what} has non-finite entries ({', '.join(bad)})")
    for joint, _child, qi in model.free_joints:
        sl = slice(qi + 3, qi + 7)
        n = np.linalg.norm(x[sl])
        if n < 1e-12:
            raise OperatingPointError(f"{what}: the quaternion of free joint {joint!r} is zero")
        x[sl] /= n
    return x


def _inputs(model, u0) -> np.ndarray:
    u = model.inputs(u0)
    if not np.all(np.isfinite(u)):
        raise OperatingPointError("u0 has non-finite entries")
    return u


def prescribed_coordinates(model) -> list[str]:
    """Names of the integrated prescribed coordinates of ``model`` (e.g. ``shaft.azimuth``).

    These are configuration entries whose rate is an input and whose row of ∂ẋ/∂x is zero: a clock
    driven from outside, not a dynamic state. :func:`linearize` holds them at their value in x0
    and drops them from the linear model, and excludes them from the equilibrium check."""
    return [model.state_names[i] for i in _prescribed_indices(model)]


def default_ignored_states(model) -> list[str]:
    """States excluded from the equilibrium check of :func:`linearize` by default.

    The world positions ``<joint>.x/.y/.z`` of free joints: in steady flight (trim at an airspeed,
    a steady climb) they change at a constant rate while the vehicle is in equilibrium. (The
    integrated prescribed coordinates are not states of the linear model at all, see
    :func:`prescribed_coordinates`.)"""
    out = []
    for _joint, _child, qi in model.free_joints:
        out += model.state_names[qi:qi + 3]
    return out


# ----------------------------------------------------------------------------------------------
# linearize


def linearize(model, x0, u0=None, *, p=None, t: float | None = None, outputs: Sequence[str] | None = None,
              tol: float = 1e-6, allow_non_equilibrium: bool = False, reduce_attitude: bool = True,
              ignore_states: Sequence[str] | None = None, workspace=None,
              keep_coordinates: Sequence[str] = ()) -> LinearModel:
    r"""Exact linearization of ``model`` at (t, x0, u0, p), from the graph's Jacobians.

    With x = φ(ξ) the map from reduced coordinates (every free-joint quaternion replaced by the
    body-axis rotation error δθ, :math:`q = q_0 \otimes \exp(\delta\theta)`; integrated prescribed
    coordinates held at their value in x0) and ξ̇ = T(ξ) ẋ their rates,

    .. math::
        \dot{\delta\theta} = J_r^{-1}(\delta\theta)\; 2\,\mathrm{vec}\!\left(
            \exp(\delta\theta)^{*} \otimes q_0^{*} \otimes \dot q \right),
        \qquad A = \left.\frac{\partial\,T(\xi) f(t, \varphi(\xi), u, p)}{\partial \xi}\right|_{\xi_0},
        \quad B = \left.\frac{\partial\,T f}{\partial u}\right|_{\xi_0}

    (at δθ = 0, T reduces to δθ̇ = 2 vec(q0* ⊗ q̇), the body angular velocity). A includes the
    derivative of T, so it is also the exact Jacobian of the reduced vector field at points that
    are not equilibria (e.g. a spinning body). All derivatives are ``casadi.jacobian`` of the SX
    graph: exact to rounding.

    Valid for a point where the dynamic part of ẋ vanishes. The check is on ξ̇ (reduced rates),
    ``max |ξ̇_i| <= tol`` over all reduced states except ``ignore_states``; default
    :func:`default_ignored_states` (free-joint world positions, which drift at a constant rate in
    steady flight). Integrated prescribed coordinates (rotor azimuth ψ, ψ̇ = Ω an input; see
    :func:`prescribed_coordinates`) are not states of the linear model: the result is the
    frozen-azimuth model at ψ(x0). Mixed units: ``tol`` applies to every rate in its own SI unit.

    Parameters
    ----------
    model : rotorlab.Model
    x0 : array (nx), mapping, or an operating point
        Full state (or values by name, as :meth:`Model.make_state`); quaternions are normalised.
        An object with ``x0`` and ``u0`` attributes (a trim ``OperatingPoint``), or a ``TrimResult``,
        supplies x0, and u0, p and t where those arguments are not given.
    u0 : array (nu), mapping or None
        Inputs (None: the description's defaults).
    p : array, mapping or None
        Parameters (None: defaults).
    workspace : rotorlab.workspace.Workspace, optional
        The workspace whose parameter values are the defaults (default: ``model.workspace``).
    t : float, optional
        Time [s] (matters for time-dependent prescribed motions and wind); default 0.
    outputs : list of str, optional
        Output signals: reduced state names, full state names and ``model.output_names``
        (default: all reduced states, C = I, D = 0).
    tol : float
        Equilibrium tolerance on max |ξ̇_i| [SI rate units].
    allow_non_equilibrium : bool
        Linearize anyway (Jacobians of the vector field; ``xdot0`` holds the residual).
    reduce_attitude : bool
        Replace quaternions by δθ (minimal model). False keeps the 4 quaternion entries (then A
        has a zero eigenvalue along |q| and the model is not minimal).
    ignore_states : list of str, optional
        Reduced state names excluded from the equilibrium check; replaces the default set
        (pass ``default_ignored_states(model) + [...]`` to extend it, ``[]`` to check all).
    keep_coordinates : list of str, optional
        Integrated prescribed coordinates to keep as states (e.g. ``C.tilt_pitch``, an actuator
        angle whose rate is an input) instead of holding them at x0; like positions, they are left out
        of the default equilibrium check. Controllers and filters
        designed on the result read them through the matching chart
        (:func:`rotorlab.estimation.chart` with ``keep=``).

    Returns
    -------
    LinearModel

    Raises
    ------
    NotAnEquilibriumError
        When the check fails and ``allow_non_equilibrium`` is False; the message gives the
        residual and the worst states.
    DimensionError, SpecError
        Wrong lengths of x0/u0/p, unknown names.

    References
    ----------
    .. [1] Drake, ``systems::Linearize`` (equilibrium tolerance), ``FirstOrderTaylorApproximation``.
    .. [2] J. Solà et al., "A micro Lie theory for state estimation in robotics" (2018), sec. IV, eq. 144.
    """
    if hasattr(model, "require_tree"):
        model.require_tree("linearize")
    if hasattr(x0, "operating_point") and not isinstance(x0, np.ndarray):    # a TrimResult
        x0 = x0.operating_point
    if hasattr(x0, "x0") and hasattr(x0, "u0"):        # an OperatingPoint
        names = tuple(getattr(x0, "state_names", ()) or ())
        if names and names != tuple(model.state_names):
            raise SpecError(f"x0: the operating point has the states of another model ({', '.join(names[:4])}, "
                            f"...), not those of {model.name}")
        point = x0
        x0 = point.x0
        u0 = point.u0 if u0 is None else u0
        p = getattr(point, "p", None) if p is None else p
        t = getattr(point, "t", 0.0) if t is None else t
    t = 0.0 if t is None else float(t)
    sym = _symbolic(model, reduce_attitude, keep_coordinates)
    x = _operating_state(model, x0)
    u = _inputs(model, u0)
    pv = parameter_vector(model, p, workspace)
    A, B, xidot, Cy, Dy, y0, E, T = sym.evaluate(t, x, u, pv)
    xidot = xidot.reshape(-1)
    y0 = y0.reshape(-1)
    lay = sym.layout
    names = lay.names
    dropped = [model.state_names[i] for i in sym.prescribed]
    dropped_all = prescribed_coordinates(model)       # kept ones drift at their rate, like positions

    ignored = default_ignored_states(model) + [n for n in names if n in dropped_all] if ignore_states is None \
        else list(ignore_states)
    unknown = [n for n in ignored if n not in names and n not in dropped]
    if unknown:
        raise SpecError(f"ignore_states: unknown states {unknown}; states: {', '.join(names)}")
    ignored = [n for n in ignored if n in names]
    check = np.array([n not in ignored for n in names], dtype=bool)
    residual = np.where(check, np.abs(xidot), 0.0)
    worst_norm = float(np.max(residual, initial=0.0))
    if not allow_non_equilibrium and worst_norm > tol:
        order = np.argsort(-residual)
        worst = [(names[k], float(xidot[k])) for k in order[:5] if residual[k] > tol]
        listed = ", ".join(f"{n} = {v:.3g} {rate_unit(lay.units[names.index(n)])}" for n, v in worst)
        raise NotAnEquilibriumError(
            f"x0 is not an equilibrium: max |d/dt| = {worst_norm:.3g} > tol = {tol:g} "
            f"(2-norm {float(np.linalg.norm(xidot[check])):.3g}); largest rates: {listed}. "
            f"Not checked: {', '.join(ignored + dropped) or 'none'}. "
            "Pass allow_non_equilibrium=True to linearize anyway.",
            residual=xidot, state_names=names, worst=worst)

    # catalog of every output signal: reduced states, full states, model outputs
    n, m = lay.n, model.nu
    catalog: dict = {}
    eye = np.eye(n)
    xi0 = _reduced_values(lay, x)
    for k, name in enumerate(names):
        catalog[name] = (eye[k], np.zeros(m), xi0[k], lay.units[k])
    for i, name in enumerate(model.state_names):
        if name not in catalog:
            catalog[name] = (E[i], np.zeros(m), x[i], model.state_units[i])
    for k, name in enumerate(model.output_names):
        catalog[name] = (Cy[k], Dy[k], y0[k], model.output_units[k])
    out_names = list(names) if outputs is None else list(outputs)
    for o in out_names:
        if o not in catalog:
            raise SpecError(f"outputs: unknown signal {o!r}; available: {', '.join(catalog)}")
    rows = [catalog[o] for o in out_names]
    C = np.array([r[0] for r in rows], dtype=float).reshape(len(rows), n)
    D = np.array([r[1] for r in rows], dtype=float).reshape(len(rows), m)
    return LinearModel(
        A=A.reshape(n, n), B=B.reshape(n, m), C=C, D=D, state_names=names, state_units=lay.units,
        input_names=model.input_names, input_units=model.input_units, output_names=out_names,
        output_units=[r[3] for r in rows], x0=x, u0=u, p=pv, t=t, y0=[r[2] for r in rows], xdot0=xidot,
        dropped_states=dropped, ignored_states=ignored, E=E.reshape(model.nx, n), T=T.reshape(n, model.nx),
        reduce_attitude=bool(reduce_attitude), description=f"linearization of {model.name} at t = {t:g} s",
        _catalog=catalog)


def _reduced_values(lay: _Layout, x: np.ndarray) -> np.ndarray:
    """ξ0: the state values at the point, 0 for the rotation errors."""
    vals = []
    for kind, i, _joint in lay.entries:
        if kind == "state":
            vals.append(x[i])
        else:
            vals += [0.0, 0.0, 0.0]
    return np.array(vals, dtype=float)


__getattr__ = _compat.forwarder(__name__)    # names that moved (Floquet and averaging -> periodic)
