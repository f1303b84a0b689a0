r"""Eigenvalues of a linear model as a mode table, and eigenvalue loci against a parameter.

For an eigenvalue :math:`\lambda = \sigma + i\omega_d` of A,

.. math::
    \omega_n = |\lambda|, \qquad \zeta = -\sigma/|\lambda|, \qquad \tau = 1/|\sigma|, \qquad
    t_{1/2} = \ln 2/(-\sigma)\ (\sigma < 0), \qquad t_{2} = \ln 2/\sigma\ (\sigma > 0)

(for a complex pair the amplitude envelope is :math:`e^{\sigma t}`; ζ is −1 for a real unstable
root and not defined for λ = 0, i.e. |λ| within the neutral tolerance).

References
----------
.. [1] R. K. Heffley et al., "A compilation and analysis of helicopter handling qualities data",
   NASA CR-3144 (1979): time to half/double amplitude.
.. [2] G. D. Padfield, Helicopter Flight Dynamics, 2nd ed. (2007), ch. 4.3 (stability and modes).
.. [3] I. J. Pérez-Arriaga, G. C. Verghese, F. C. Schweppe, "Selective modal analysis", IEEE Trans.
   PAS-101 (1982) 3117-3125: participation factors.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from .. import _compat
from ..errors import DimensionError, SpecError
from ..tables import TableResult
from .linearization import LinearModel, linearize

__all__ = ["Mode", "ModeTable", "modes", "EigenvalueLocus", "eigenvalue_locus"]

_LN2 = math.log(2.0)


@dataclass(frozen=True)
class Mode:
    """One real eigenvalue or one complex-conjugate pair (the member with Im λ > 0).

    Attributes
    ----------
    eigenvalue : complex
        λ [1/s].
    pair : bool
        True for a complex pair (λ and its conjugate).
    natural_frequency : float
        ω_n = |λ| [rad/s].
    frequency_hz : float
        ω_n / 2π [Hz].
    damped_frequency : float
        |Im λ| [rad/s].
    damping_ratio : float
        ζ = −Re λ / |λ| (NaN for λ = 0).
    time_constant : float
        1/|Re λ| [s] (inf when Re λ = 0).
    time_to_half, time_to_double : float
        ln 2/(−Re λ) for stable modes, ln 2/Re λ for unstable ones [s]; NaN otherwise.
    stability : str
        'stable', 'unstable' or 'neutral' (|Re λ| within the table's tolerance).
    dominant_states : tuple[tuple[str, float], ...]
        The states with the largest normalised eigenvector components and their share
        (|v_i|²/‖v‖², or the participation factor with ``measure='participation'``), largest first.
    eigenvector : numpy.ndarray or None
        The right eigenvector v of λ (complex, unit 2-norm; in the states of the table), as
        ``numpy.linalg.eig`` gives it: δξ(t) = Re(c v e^{λt}) is the mode's free motion.
    """

    eigenvalue: complex
    pair: bool
    natural_frequency: float
    frequency_hz: float
    damped_frequency: float
    damping_ratio: float
    time_constant: float
    time_to_half: float
    time_to_double: float
    stability: str
    dominant_states: tuple
    eigenvector: np.ndarray | None = field(default=None, compare=False, repr=False)

    def dominant_text(self) -> str:
        return ", ".join(f"{n} ({100 * s:.0f}%)" for n, s in self.dominant_states)


@dataclass(frozen=True)
class ModeTable(TableResult):
    """The modes of a linear model, sorted by natural frequency (then real part)."""

    modes: tuple
    state_names: tuple
    measure: str = "eigenvector"

    def __len__(self) -> int:
        return len(self.modes)

    def __iter__(self):
        return iter(self.modes)

    def __getitem__(self, k) -> Mode:
        return self.modes[k]

    @property
    def eigenvalues(self) -> np.ndarray:
        """Every eigenvalue (pairs expanded), sorted as :meth:`LinearModel.eigenvalues`."""
        vals = []
        for m in self.modes:
            vals.append(m.eigenvalue)
            if m.pair:
                vals.append(m.eigenvalue.conjugate())
        return np.sort_complex(np.array(vals, dtype=complex))

    def to_dataframe(self):
        """A pandas DataFrame, one row per mode; units in the column names."""
        import pandas as pd
        rows = [{
            "eigenvalue": m.eigenvalue, "real [1/s]": m.eigenvalue.real, "imag [rad/s]": m.eigenvalue.imag,
            "pair": m.pair, "natural_frequency [rad/s]": m.natural_frequency, "frequency [Hz]": m.frequency_hz,
            "damping_ratio": m.damping_ratio, "time_constant [s]": m.time_constant,
            "time_to_half [s]": m.time_to_half, "time_to_double [s]": m.time_to_double,
            "stability": m.stability, "dominant_states": m.dominant_text(),
        } for m in self.modes]
        return pd.DataFrame(rows)

    columns = ("#", "eigenvalue [1/s]", "wn [rad/s]", "f [Hz]", "zeta", "t_half/t_2 [s]", "dominant states")

    def formatted_rows(self) -> list[tuple[str, ...]]:
        """One tuple of display strings per mode, in the order of :attr:`columns`. A neutral
        mode's real part (|σ| within the tolerance of :func:`modes`) is shown as 0."""
        rows = []
        for k, m in enumerate(self.modes):
            lam = m.eigenvalue
            re = "0" if m.stability == "neutral" else f"{lam.real:.4g}"
            ev = f"{re} ± {abs(lam.imag):.4g}j" if m.pair else re
            if m.stability == "stable":
                th = f"{m.time_to_half:.3g} (1/2)"
            elif m.stability == "unstable":
                th = f"{m.time_to_double:.3g} (x2)"
            else:
                th = "-"
            zeta = "-" if math.isnan(m.damping_ratio) else f"{m.damping_ratio:.4f}"
            wn = "0" if m.stability == "neutral" and not m.pair else f"{m.natural_frequency:.4g}"
            f_hz = "0" if m.stability == "neutral" and not m.pair else f"{m.frequency_hz:.4g}"
            rows.append((str(k), ev, wn, f_hz, zeta, th, m.dominant_text()))
        return rows

    def plot(self, *, out=None, title: str | None = None, zoom: bool | float = True):
        """The eigenvalues on the s-plane with damping-ratio lines and natural-frequency circles
        (:func:`rotorlab.plots.eigenvalue_map.plot_eigenvalue_map`)."""
        from ..plots.eigenvalue_map import plot_eigenvalue_map
        return plot_eigenvalue_map(self, out=out, title=title, zoom=zoom)

    def _repr_html_(self) -> str:
        from ..plots.html import table_html
        headers = (*self.columns[:-1], f"dominant states ({self.measure})")
        return table_html(headers, self.formatted_rows())

    def __str__(self) -> str:
        widths = (3, 24, 10, 8, 7, 14)
        head = "  ".join(f"{c:>{w}}" for c, w in zip(self.columns, widths)) + f"  dominant states ({self.measure})"
        lines = [head, "-" * len(head)]
        for row in self.formatted_rows():
            lines.append("  ".join(f"{c:>{w}}" for c, w in zip(row, widths)) + f"  {row[-1]}")
        return "\n".join(lines)


def _as_arrays(lin) -> tuple[np.ndarray, list[str]]:
    if isinstance(lin, LinearModel):
        return np.asarray(lin.A, dtype=float), list(lin.state_names)
    try:
        A = np.asarray(lin, dtype=float)
    except (TypeError, ValueError):
        raise DimensionError(f"modes: expected a LinearModel or a square matrix, got {type(lin).__name__}") from None
    if A.ndim != 2 or A.shape[0] != A.shape[1]:
        raise DimensionError(f"modes: expected a LinearModel or a square matrix, got shape {A.shape}")
    if not np.all(np.isfinite(A)):
        raise DimensionError("modes: the matrix has non-finite entries")
    return A, [f"x[{k}]" for k in range(A.shape[0])]


def modes(lin, *, n_dominant: int = 3, measure: str = "eigenvector", neutral_tol: float = 1e-9,
          min_share: float = 0.01) -> ModeTable:
    r"""Mode table of a linear model: one row per real eigenvalue or complex pair of A.

    Parameters
    ----------
    lin : LinearModel or array (n, n)
        The model (or a bare A, whose states are then named ``x[k]``).
    n_dominant : int
        How many dominant states to list per mode.
    measure : {'eigenvector', 'participation'}
        ``eigenvector``: share of state i in the right eigenvector, |v_i|²/‖v‖² (depends on the
        units of the states: a mode that moves 1 m and 1 rad counts both alike).
        ``participation``: participation factors |l_i r_i| / Σ|l_j r_j| with l, r the left and
        right eigenvectors (unit-independent [3]; ill-defined for defective eigenvalues such as
        the rigid-body zeros of a free body).
    neutral_tol : float
        |Re λ| ≤ neutral_tol · max(1, max|λ|) counts as neutral.
    min_share : float
        States with a smaller share are not listed (the largest one always is).

    Returns
    -------
    ModeTable
    """
    if measure not in ("eigenvector", "participation"):
        raise SpecError(f"measure must be 'eigenvector' or 'participation', got {measure!r}")
    A, names = _as_arrays(lin)
    n = A.shape[0]
    if n == 0:
        return ModeTable((), tuple(names), measure)
    lam, V = np.linalg.eig(A)
    if measure == "participation":
        try:
            W = np.linalg.inv(V).T       # rows of V⁻¹ are the left eigenvectors, scaled so lᵀ r = 1
        except np.linalg.LinAlgError:
            W = np.full_like(V, np.nan)
    scale = max(1.0, float(np.max(np.abs(lam))))
    imag_tol = 1e-10 * scale
    rows = []
    used = np.zeros(n, dtype=bool)
    for k in range(n):
        if used[k]:
            continue
        used[k] = True
        lk = complex(lam[k])
        pair = abs(lk.imag) > imag_tol
        if pair:
            # its conjugate partner (numpy returns exact conjugates for real A)
            cands = [j for j in range(n) if not used[j] and abs(lam[j] - lk.conjugate()) <= 1e-8 * scale]
            if cands:
                used[cands[0]] = True
            if lk.imag < 0:
                lk = lk.conjugate()
                vec = np.conj(V[:, k])
            else:
                vec = V[:, k]
        else:
            lk = complex(lk.real, 0.0)
            vec = np.real(V[:, k])            # a real eigenvalue of a real A has a real eigenvector
        if measure == "eigenvector":
            weights = np.abs(V[:, k]) ** 2
        else:
            weights = np.abs(W[:, k] * V[:, k])
        total = float(np.sum(weights))
        share = weights / total if total > 0 and np.isfinite(total) else np.zeros(n)
        order = np.argsort(-share, kind="stable")
        dominant = [(names[i], float(share[i])) for i in order[:n_dominant]
                    if share[i] >= min_share or i == order[0]]
        rows.append(_mode(lk, pair, neutral_tol * scale, tuple(dominant), vec))
    rows.sort(key=lambda m: (round(m.natural_frequency, 12), -m.eigenvalue.real))
    return ModeTable(tuple(rows), tuple(names), measure)


def _mode(lam: complex, pair: bool, neutral: float, dominant, vector=None) -> Mode:
    sigma = lam.real
    wn = abs(lam)
    zeta = -sigma / wn if wn > neutral else math.nan  # not defined for λ = 0 (within the tolerance)
    if abs(sigma) <= neutral:
        stability = "neutral"
    elif sigma < 0:
        stability = "stable"
    else:
        stability = "unstable"
    tau = 1.0 / abs(sigma) if sigma != 0 else math.inf
    t_half = _LN2 / -sigma if stability == "stable" else math.nan
    t_double = _LN2 / sigma if stability == "unstable" else math.nan
    return Mode(eigenvalue=lam, pair=pair, natural_frequency=wn, frequency_hz=wn / (2 * math.pi),
                damped_frequency=abs(lam.imag), damping_ratio=zeta, time_constant=tau, time_to_half=t_half,
                time_to_double=t_double, stability=stability, dominant_states=dominant,
                eigenvector=vector)


# ----------------------------------------------------------------------------------------------
# eigenvalue loci


@dataclass(frozen=True, eq=False)
class EigenvalueLocus(TableResult):
    """Eigenvalues of A against a parameter value.

    Attributes
    ----------
    parameter : str
        The parameter name.
    values : numpy.ndarray
        Parameter values (k,).
    eigenvalues : numpy.ndarray
        (k, n) complex; column j follows one branch (successive values matched by minimum total
        distance, so a column is continuous where the eigenvalues are).
    state_names : tuple[str, ...]
    """

    parameter: str
    values: np.ndarray
    eigenvalues: np.ndarray
    state_names: tuple

    def to_dataframe(self):
        """Long format: one row per (value, branch), with real and imaginary parts."""
        import pandas as pd
        k, n = self.eigenvalues.shape
        return pd.DataFrame({
            self.parameter: np.repeat(self.values, n),
            "branch": np.tile(np.arange(n), k),
            "real [1/s]": self.eigenvalues.real.reshape(-1),
            "imag [rad/s]": self.eigenvalues.imag.reshape(-1),
        })

    def plot(self, ax=None, **kwargs):
        """Plot in the complex plane (:func:`rotorlab.plots.eigenvalue_locus.plot_eigenvalue_locus`)."""
        from ..plots.eigenvalue_locus import plot_eigenvalue_locus
        return plot_eigenvalue_locus(self, ax=ax, **kwargs)


def _match(prev: np.ndarray, new: np.ndarray) -> np.ndarray:
    """Reorder ``new`` to follow ``prev`` (assignment with minimum total distance)."""
    from scipy.optimize import linear_sum_assignment
    cost = np.abs(prev[:, None] - new[None, :])
    _, cols = linear_sum_assignment(cost)
    return new[cols]


def eigenvalue_locus(model, parameter: str, values: Sequence[float], x0, u0=None, *, p=None,
                     t: float = 0.0, **linearize_options) -> EigenvalueLocus:
    r"""Eigenvalues of the linearization of ``model`` as the parameter ``parameter`` varies.

    At each value the model is re-linearised (:func:`~rotorlab.analysis.linearize`, exact
    Jacobians, with its equilibrium check unless ``allow_non_equilibrium=True`` is passed) at the
    operating point ``x0(value)``, ``u0(value)`` (callables of the parameter value, since an
    equilibrium usually moves with the parameter) or at fixed ``x0``, ``u0``. Parameters stay
    symbolic in the graph, so nothing is rebuilt.

    Parameters
    ----------
    model : rotorlab.Model
    parameter : str
        One of ``model.parameter_names``.
    values : sequence of float
        Parameter values [its unit].
    x0 : array, mapping or callable value -> state
    u0 : inputs or callable value -> inputs
    p : parameters, optional
        The other parameters (default: the description's).
    t : float
    **linearize_options
        Passed to ``linearize`` (``reduce_attitude``, ``tol``, ``allow_non_equilibrium``, ...).

    Returns
    -------
    EigenvalueLocus
    """
    if parameter not in model.parameter_names:
        raise SpecError(f"unknown parameter {parameter!r}; parameters: {', '.join(model.parameter_names) or '(none)'}")
    base = model.parameters(p)
    ip = model.parameter_names.index(parameter)
    vals = np.asarray(values, dtype=float).reshape(-1)
    rows = []
    names: tuple = ()
    for v in vals:
        pv = base.copy()
        pv[ip] = v
        xv = x0(v) if callable(x0) else x0
        uv = u0(v) if callable(u0) else u0
        lin = linearize(model, xv, uv, p=pv, t=t, **linearize_options)
        names = lin.state_names
        eig = np.linalg.eigvals(lin.A) if lin.nx else np.zeros(0, complex)
        if rows:
            eig = _match(rows[-1], eig)
        else:
            eig = np.sort_complex(eig)
        rows.append(eig.astype(complex))
    return EigenvalueLocus(parameter, vals, np.array(rows, dtype=complex).reshape(len(vals), -1), tuple(names))


__getattr__ = _compat.forwarder(__name__)    # plot_eigenvalue_locus -> rotorlab.plots
