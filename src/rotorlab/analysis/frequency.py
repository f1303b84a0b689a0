r"""Frequency response of a linear model, and test inputs for time-domain runs.

The response of output i to input j of a :class:`~rotorlab.analysis.LinearModel` is

.. math:: G_{ij}(i\omega) = C_i\,(i\omega I - A)^{-1} B_j + D_{ij},

evaluated directly (one complex linear solve per frequency, no fitting). Input generators
return plain arrays for :class:`rotorlab.sim.inputs.Tabulated` (``Tabulated(t, chirp(t, ...),
"linear")``): a linear or logarithmic chirp (frequency sweep) and a stepped sine sweep (dwells of
whole periods at a list of frequencies), the two inputs of frequency-domain flight testing.

References
----------
.. [1] M. B. Tischler, R. K. Remple, Aircraft and Rotorcraft System Identification, 2nd ed. (2012),
   ch. 5 (frequency sweeps) and ch. 7 (frequency responses).
.. [2] K. J. Åström, R. M. Murray, Feedback Systems, 2nd ed. (2021), ch. 9 (Bode plots).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Union

import numpy as np

from .. import _compat
from ..errors import DimensionError, SpecError
from ..tables import TableResult
from .linearization import LinearModel

__all__ = ["BodeData", "bode", "default_frequencies", "chirp", "chirp_frequency", "SineSweep",
           "sine_sweep", "StabilityMargins", "stability_margins"]


@dataclass(frozen=True, eq=False)
class BodeData(TableResult):
    """Frequency response of one input-output pair.

    Attributes
    ----------
    omega : numpy.ndarray
        Angular frequencies ω [rad/s].
    response : numpy.ndarray
        G(iω), complex, in output unit per input unit.
    input, output : str
        Channel names; ``input_unit``, ``output_unit`` their units.
    """

    omega: np.ndarray
    response: np.ndarray
    input: str
    output: str
    input_unit: str = ""
    output_unit: str = ""

    @property
    def frequency_hz(self) -> np.ndarray:
        """ω / 2π [Hz]."""
        return self.omega / (2 * math.pi)

    @property
    def magnitude(self) -> np.ndarray:
        """|G(iω)| [output unit / input unit]."""
        return np.abs(self.response)

    @property
    def magnitude_db(self) -> np.ndarray:
        """20 log10 |G(iω)| [dB]."""
        with np.errstate(divide="ignore"):
            return 20 * np.log10(np.abs(self.response))

    @property
    def phase_deg(self) -> np.ndarray:
        """arg G(iω) [deg], unwrapped along ω from the principal value at the first frequency."""
        return np.degrees(np.unwrap(np.angle(self.response)))

    def plot(self, *, hz: bool = False, out=None, title: str | None = None, margins: bool = True):
        """Bode plot of this response (:func:`rotorlab.plots.bode.plot_bode`), with the gain and phase
        margins of :meth:`margins` marked (``margins=False``: without)."""
        from ..plots.bode import plot_bode
        return plot_bode(self, hz=hz, out=out, title=title, margins=self.margins() if margins else None)

    def margins(self) -> StabilityMargins:
        """Gain and phase margins of this response taken as a loop transfer function
        (:func:`stability_margins`, interpolated between the frequencies of the data)."""
        return stability_margins(self)

    def __len__(self) -> int:
        return self.omega.size

    def to_dataframe(self):
        """pandas DataFrame with ω [rad/s], f [Hz], magnitude (abs and dB), phase [deg]."""
        import pandas as pd
        return pd.DataFrame({"omega [rad/s]": self.omega, "frequency [Hz]": self.frequency_hz,
                             "magnitude": self.magnitude, "magnitude [dB]": self.magnitude_db,
                             "phase [deg]": self.phase_deg})


@dataclass(frozen=True)
class StabilityMargins:
    r"""Classical margins of a loop transfer function L(iω) under unity negative feedback.

    Attributes
    ----------
    gain_margin : float
        GM = 1/|L(iω_pc)| at the phase crossover (arg L = −180°) [factor]; inf when the phase never
        crosses −180°.
    phase_margin : float
        PM = 180° + arg L(iω_gc) at the gain crossover (|L| = 1) [deg]; inf when |L| never crosses 1.
    phase_crossover, gain_crossover : float
        ω_pc and ω_gc [rad/s] (NaN when there is none).
    """

    gain_margin: float
    phase_margin: float
    phase_crossover: float
    gain_crossover: float

    @property
    def gain_margin_db(self) -> float:
        """20 log10 GM [dB]."""
        return 20 * math.log10(self.gain_margin) if self.gain_margin > 0 else -math.inf

    def __str__(self) -> str:
        gm = f"{self.gain_margin_db:.3g} dB at {self.phase_crossover:.4g} rad/s" \
            if math.isfinite(self.gain_margin) else "inf (no phase crossover)"
        pm = f"{self.phase_margin:.3g} deg at {self.gain_crossover:.4g} rad/s" \
            if math.isfinite(self.phase_margin) else "inf (no gain crossover)"
        return f"gain margin {gm}, phase margin {pm}"


def stability_margins(system) -> StabilityMargins:
    """Gain and phase margins (python-control's ``stability_margins``) of a loop transfer function.

    ``system`` is a python-control LTI system (exact: crossovers from the polynomial or state-space
    data) or a :class:`BodeData` (its samples, interpolated by python-control as frequency response
    data: accurate to the frequency grid). The margins are those of unity negative feedback around
    ``system`` (for a bare vehicle's input-output pair: of a unit proportional loop closed on it).
    """
    import control
    if isinstance(system, BodeData):
        finite = np.isfinite(system.response) & (system.omega > 0)
        if np.count_nonzero(finite) < 2:
            raise SpecError("stability_margins: fewer than two finite, non-zero frequencies")
        system = control.frd(system.response[finite], system.omega[finite])
    import warnings
    with warnings.catch_warnings():            # python-control warns on FRD interpolation and no crossing
        warnings.simplefilter("ignore")
        gm, pm, _sm, wpc, wgc, _wms = control.stability_margins(system)
    return StabilityMargins(float(gm), float(pm), float(wpc), float(wgc))


def default_frequencies(lin: LinearModel, n: int = 500) -> np.ndarray:
    """Log-spaced ω [rad/s] from a decade below the smallest to a decade above the largest
    non-zero |λ| of A (0.01 to 100 rad/s when A has no non-zero eigenvalue)."""
    lam = np.abs(np.linalg.eigvals(lin.A)) if lin.nx else np.zeros(0)
    scale = max(1.0, float(np.max(lam, initial=0.0)))
    lam = lam[lam > 1e-9 * scale]
    lo, hi = (lam.min() / 10, lam.max() * 10) if lam.size else (1e-2, 1e2)
    return np.logspace(math.log10(lo), math.log10(hi), int(n))


def _channel(name: Union[str, int], names: Sequence[str], what: str) -> int:
    if isinstance(name, (int, np.integer)):
        if not 0 <= int(name) < len(names):
            raise DimensionError(f"{what} index {name} out of range (n{what[0]} = {len(names)})")
        return int(name)
    if name not in names:
        raise SpecError(f"unknown {what} {name!r}; {what}s: {', '.join(names) or '(none)'}")
    return list(names).index(name)


def bode(lin: LinearModel, input: Union[str, int], output: Union[str, int],
         omega: Sequence[float] | None = None, *, n: int = 500) -> BodeData:
    r"""Frequency response G(iω) = C (iωI − A)⁻¹ B + D of one input-output pair of ``lin``.

    Valid for the linear model (small perturbations about its operating point). At an
    eigenvalue on the imaginary axis the response is infinite (a singular solve returns inf).

    Parameters
    ----------
    lin : LinearModel
    input : str or int
        Input name (``lin.input_names``) or index.
    output : str or int
        Output name or index; names in ``lin.available_outputs`` that are not outputs of ``lin``
        are added with :meth:`LinearModel.select`.
    omega : array of float, optional
        Angular frequencies [rad/s] (default :func:`default_frequencies`).
    n : int
        Number of default frequencies.

    Returns
    -------
    BodeData
    """
    if isinstance(output, str) and output not in lin.output_names and output in lin.available_outputs:
        lin = lin.select(outputs=[output])
    j = _channel(input, lin.input_names, "input")
    i = _channel(output, lin.output_names, "output")
    w = default_frequencies(lin, n) if omega is None else np.asarray(omega, dtype=float).reshape(-1)
    if np.any(w < 0):
        raise SpecError("omega must be non-negative angular frequencies [rad/s]")
    A, b, c, d = np.asarray(lin.A), np.asarray(lin.B)[:, j], np.asarray(lin.C)[i], float(lin.D[i, j])
    nx = A.shape[0]
    G = np.empty(w.size, dtype=complex)
    eye = np.eye(nx)
    for k, wk in enumerate(w):
        if nx == 0:
            G[k] = d
            continue
        try:
            G[k] = c @ np.linalg.solve(1j * wk * eye - A, b) + d
        except np.linalg.LinAlgError:
            G[k] = complex(np.inf, 0.0)
    return BodeData(omega=w, response=G, input=lin.input_names[j], output=lin.output_names[i],
                    input_unit=lin.input_units[j], output_unit=lin.output_units[i])


# ----------------------------------------------------------------------------------------------
# test inputs


def _sweep_end(t: np.ndarray, t1: float | None) -> float:
    t1 = float(t[-1]) if t1 is None else float(t1)
    if not t1 > 0:
        raise SpecError(f"chirp: the sweep duration t1 must be > 0, got {t1!r}")
    return t1


def chirp_frequency(t, f0: float, f1: float, *, method: str = "linear", t1: float | None = None) -> np.ndarray:
    r"""Instantaneous frequency f(t) [Hz] of :func:`chirp`.

    .. math:: f(t) = f_0 + (f_1 - f_0)\,t/t_1 \ \text{(linear)}, \qquad
              f(t) = f_0\,(f_1/f_0)^{t/t_1} \ \text{(logarithmic)}
    """
    t = np.asarray(t, dtype=float)
    t1 = _sweep_end(t.reshape(-1), t1)
    if method == "linear":
        return f0 + (f1 - f0) * t / t1
    if method == "logarithmic":
        if not (f0 > 0 and f1 > 0):
            raise SpecError(f"logarithmic chirp needs f0, f1 > 0, got {f0!r}, {f1!r}")
        return f0 * (f1 / f0) ** (t / t1)
    raise SpecError(f"chirp method must be 'linear' or 'logarithmic', got {method!r}")


def chirp(t, f0: float, f1: float, amplitude: float = 1.0, *, method: str = "linear", t1: float | None = None,
          phase: float = 0.0, offset: float = 0.0) -> np.ndarray:
    r"""Frequency sweep u(t) = offset + a sin(φ(t)) from f0 at t = 0 to f1 at t = t1 [Hz].

    .. math::
        \varphi(t) = \phi_0 + 2\pi\left(f_0 t + \frac{f_1 - f_0}{2 t_1} t^2\right) \ \text{(linear)},\qquad
        \varphi(t) = \phi_0 + \frac{2\pi f_0 t_1}{\ln(f_1/f_0)}\left[(f_1/f_0)^{t/t_1} - 1\right]
        \ \text{(logarithmic)}

    so that dφ/dt = 2π f(t) with f(t) of :func:`chirp_frequency`. The logarithmic sweep spends
    equal time per decade, the usual choice for identification [1]. Starting at φ0 = 0 the input
    starts at ``offset`` without a step.

    Parameters
    ----------
    t : array of float
        Sample times [s], from 0.
    f0, f1 : float
        Start and end frequencies [Hz].
    amplitude : float
        a [input unit].
    method : {'linear', 'logarithmic'}
    t1 : float, optional
        Time at which f = f1 [s] (default: the last sample time).
    phase : float
        φ0 [rad].
    offset : float
        Trim value added [input unit].

    Returns
    -------
    numpy.ndarray
        Same shape as ``t``.

    References
    ----------
    .. [1] Tischler & Remple (2012), sec. 5.7 (frequency sweep design).
    """
    t = np.asarray(t, dtype=float)
    t1 = _sweep_end(t.reshape(-1), t1)
    if method == "linear":
        phi = 2 * math.pi * (f0 * t + (f1 - f0) * t * t / (2 * t1))
    elif method == "logarithmic":
        if not (f0 > 0 and f1 > 0):
            raise SpecError(f"logarithmic chirp needs f0, f1 > 0, got {f0!r}, {f1!r}")
        if f1 == f0:
            phi = 2 * math.pi * f0 * t
        else:
            k = math.log(f1 / f0)
            phi = 2 * math.pi * f0 * t1 / k * (np.exp(k * t / t1) - 1.0)
    else:
        raise SpecError(f"chirp method must be 'linear' or 'logarithmic', got {method!r}")
    return offset + amplitude * np.sin(phi + phase)


@dataclass(frozen=True, eq=False)
class SineSweep:
    """A stepped sine: dwells of whole periods at a list of frequencies.

    Attributes
    ----------
    time : numpy.ndarray
        Sample times [s], from 0, uniform step ``dt``.
    values : numpy.ndarray
        u(t) [input unit].
    frequency : numpy.ndarray
        The dwell frequency at each sample [Hz].
    segment_starts : numpy.ndarray
        Start time of each dwell [s] (the last entry is the end time).
    frequencies : numpy.ndarray
        The dwell frequencies [Hz].
    """

    time: np.ndarray
    values: np.ndarray
    frequency: np.ndarray
    segment_starts: np.ndarray
    frequencies: np.ndarray

    def tabulated(self, interpolation: str = "linear"):
        """The sweep as a :class:`rotorlab.sim.inputs.Tabulated` input."""
        from ..sim.inputs import Tabulated
        return Tabulated(self.time, self.values, interpolation)


def sine_sweep(frequencies: Sequence[float], *, dt: float, amplitude: float = 1.0, cycles: int = 5,
               offset: float = 0.0) -> SineSweep:
    r"""Stepped sine sweep: ``cycles`` whole periods of u = offset + a sin(2π f_k (t − t_k)) at each
    frequency f_k in turn.

    Each dwell lasts N_k = cycles / f_k seconds and starts at zero phase, so the signal is
    continuous (every dwell starts and ends at ``offset``). Sample times are a uniform grid of
    step ``dt`` (choose dt ≪ 1/max f); a dwell owns the samples with t_k ≤ t < t_{k+1}.

    Parameters
    ----------
    frequencies : sequence of float
        Dwell frequencies f_k [Hz], > 0.
    dt : float
        Sample interval [s].
    amplitude : float
        a [input unit].
    cycles : int
        Whole periods per dwell (≥ 1).
    offset : float
        Trim value [input unit].

    Returns
    -------
    SineSweep

    References
    ----------
    .. [1] Tischler & Remple (2012), sec. 5.4 (sine dwells).
    """
    f = np.asarray(frequencies, dtype=float).reshape(-1)
    if f.size == 0 or np.any(~np.isfinite(f)) or np.any(f <= 0):
        raise SpecError(f"sine_sweep: frequencies must be positive numbers [Hz], got {f.tolist()}")
    if not dt > 0:
        raise SpecError(f"sine_sweep: dt must be > 0, got {dt!r}")
    if int(cycles) < 1:
        raise SpecError(f"sine_sweep: cycles must be >= 1, got {cycles!r}")
    durations = int(cycles) / f
    starts = np.concatenate([[0.0], np.cumsum(durations)])
    n = int(math.floor(starts[-1] / dt + 1e-9)) + 1
    t = np.arange(n) * dt
    seg = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, f.size - 1)
    freq = f[seg]
    values = offset + amplitude * np.sin(2 * math.pi * freq * (t - starts[seg]))
    return SineSweep(time=t, values=values, frequency=freq, segment_starts=starts, frequencies=f)


__getattr__ = _compat.forwarder(__name__)    # plot_bode -> rotorlab.plots.bode
