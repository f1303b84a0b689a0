r"""Frequency responses from sweep data, and fits of transfer functions or linearized models to them.

From an input record u and an output y (e.g. a chirp from :func:`rotorlab.analysis.chirp` flown
or simulated), the H1 estimate and the coherence are

.. math::

    \hat H(f) = \frac{\hat G_{uy}(f)}{\hat G_{uu}(f)}, \qquad
    \hat\gamma^2_{uy}(f) = \frac{|\hat G_{uy}(f)|^2}{\hat G_{uu}(f)\,\hat G_{yy}(f)},

with the auto and cross spectral densities Ĝ by Welch's method: overlapping windowed segments,
averaged (``scipy.signal.csd`` / ``welch``; Bendat & Piersol, *Random Data*, 4th ed., 2010,
ch. 9; Tischler & Remple, *Aircraft and Rotorcraft System Identification*, 2nd ed., 2012, ch. 7).
γ² near 1 says y is linearly related to u at that frequency; noise and nonlinearity lower it.

Fits minimise Tischler & Remple's frequency-response cost (their eq. 11.5) over the frequency
points with coherence above a threshold:

.. math::

    J = \sum_\omega W_\gamma \left[ (|\hat H|_{dB} - |T|_{dB})^2 + 0.01745\,(\angle\hat H - \angle T)^2_{deg} \right],
    \qquad W_\gamma = \left[1.58\,(1 - e^{-\gamma^2})\right]^2,

for a transfer function T(s) = b(s)/a(s) (:func:`fit_transfer_function`) or for the frequency
response of the model's exact linearization with the chosen parameters free
(:func:`fit_linear_model`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Union

import numpy as np
import pandas as pd

from ..errors import SpecError
from ..tables import TableResult

__all__ = ["FrequencyResponse", "frequency_response", "TransferFunctionFit", "fit_transfer_function",
           "LinearModelFit", "fit_linear_model", "tischler_cost_residuals"]


@dataclass(eq=False)
class FrequencyResponse(TableResult):
    """An estimated frequency response of ``output`` to ``input``.

    ``frequency`` [Hz], ``response`` Ĥ (complex, output unit per input unit), ``coherence`` γ² [-],
    ``segments`` (number of averaged windows), ``segment_length`` [s]."""

    frequency: np.ndarray
    response: np.ndarray
    coherence: np.ndarray
    input: str = "u"
    output: str = "y"
    input_unit: str = ""
    output_unit: str = ""
    segments: int = 1
    segment_length: float = 0.0
    model: dict = field(default_factory=dict)

    @property
    def omega(self) -> np.ndarray:
        """2π f [rad/s]."""
        return 2 * math.pi * self.frequency

    @property
    def magnitude_db(self) -> np.ndarray:
        return 20 * np.log10(np.abs(self.response))

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase [deg], unwrapped along frequency."""
        return np.degrees(np.unwrap(np.angle(self.response)))

    def to_dataframe(self) -> pd.DataFrame:
        """Columns ``frequency_hz``, ``magnitude_db``, ``phase_deg``, ``coherence``, ``real``, ``imag``."""
        return pd.DataFrame({"frequency_hz": self.frequency, "magnitude_db": self.magnitude_db,
                             "phase_deg": self.phase_deg, "coherence": self.coherence,
                             "real": self.response.real, "imag": self.response.imag})

    def plot(self, model=None, out: Union[str, Path, None] = None, **kwargs):
        """Bode plot (magnitude, phase, coherence) of the data, with a model's response overlaid
        (a fit result, a :class:`~rotorlab.analysis.BodeData` or a function of ω -> complex)."""
        from ..plots.identification import plot_frequency_response
        return plot_frequency_response(self, model=model, out=out, **kwargs)


def frequency_response(time, u, y, *, segment_length: float | None = None, overlap: float = 0.5,
                       window: str = "hann", detrend: str = "constant", input: str = "u", output: str = "y",
                       input_unit: str = "", output_unit: str = "", band: tuple[float, float] | None = None
                       ) -> FrequencyResponse:
    """Estimate Ĥ(f) and γ²(f) of y to u by Welch-averaged spectra.

    Parameters
    ----------
    time : array
        Uniform sample times [s].
    u, y : array
        Input and output records (same length).
    segment_length : float, optional
        Window length [s] (default: a fifth of the record, so about 9 windows at 50 % overlap); the
        lowest resolved frequency is about 1/segment_length.
    overlap : float
        Fraction of overlap of consecutive windows (0 <= overlap < 1).
    window, detrend
        As ``scipy.signal.csd``.
    band : (f_low, f_high), optional
        Keep only these frequencies [Hz] (default: 0 < f <= Nyquist).
    """
    from scipy import signal
    t = np.asarray(time, dtype=float).reshape(-1)
    u = np.asarray(u, dtype=float).reshape(-1)
    y = np.asarray(y, dtype=float).reshape(-1)
    if not (t.size == u.size == y.size) or t.size < 8:
        raise SpecError(f"frequency_response: time, u and y need the same length >= 8, got {t.size}, {u.size}, {y.size}")
    for name, v in (("time", t), (input, u), (output, y)):
        if not np.all(np.isfinite(v)):
            raise SpecError(f"frequency_response: {name} has non-finite values")
    dt = np.diff(t)
    if np.any(dt <= 0) or np.max(np.abs(dt - dt.mean())) > 1e-6 * dt.mean():
        raise SpecError("frequency_response: the sample times must be uniform and increasing (resample first)")
    fs = 1.0 / dt.mean()
    duration = t[-1] - t[0]
    T = duration / 5 if segment_length is None else float(segment_length)
    nperseg = int(round(T * fs))
    if not 8 <= nperseg <= t.size:
        raise SpecError(f"frequency_response: segment_length {T:g} s must span 8 samples to the whole record "
                        f"({duration:g} s)")
    if not 0 <= overlap < 1:
        raise SpecError(f"frequency_response: overlap must be in [0, 1), got {overlap!r}")
    noverlap = int(round(overlap * nperseg))
    kw = {"fs": fs, "window": window, "nperseg": nperseg, "noverlap": noverlap, "detrend": detrend}
    f, Guy = signal.csd(u, y, **kw)
    _, Guu = signal.welch(u, **kw)
    _, Gyy = signal.welch(y, **kw)
    keep = f > 0
    if band is not None:
        keep &= (f >= band[0]) & (f <= band[1])
    with np.errstate(divide="ignore", invalid="ignore"):
        H = Guy / Guu
        coh = np.abs(Guy) ** 2 / (Guu * Gyy)
    keep &= np.isfinite(H) & (Guu > 0)
    segments = 1 + max(0, (t.size - nperseg) // max(1, nperseg - noverlap))
    return FrequencyResponse(f[keep], H[keep], np.clip(coh[keep].real, 0, 1), input, output, input_unit,
                             output_unit, segments, nperseg / fs)


def _coherence_weight(coh: np.ndarray) -> np.ndarray:
    """W_γ = [1.58 (1 − exp(−γ²))]² (Tischler & Remple 2012, eq. 11.5)."""
    return (1.58 * (1 - np.exp(-coh))) ** 2


def tischler_cost_residuals(data: FrequencyResponse, model_response: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Residuals r with Σ r² = J of the module docstring (magnitude in dB, phase in deg, the phase
    difference wrapped to ±180°)."""
    w = np.sqrt(_coherence_weight(data.coherence[mask]))
    H, T = data.response[mask], model_response[mask]
    mag = 20 * np.log10(np.abs(T) / np.abs(H))
    phase = np.degrees(np.angle(T / H))
    return np.concatenate([w * mag, w * math.sqrt(0.01745) * phase])


def _mask(data: FrequencyResponse, min_coherence: float, band) -> np.ndarray:
    m = data.coherence >= min_coherence
    if band is not None:
        m &= (data.frequency >= band[0]) & (data.frequency <= band[1])
    if m.sum() < 3:
        raise SpecError(f"fit: fewer than 3 frequency points with coherence >= {min_coherence:g}"
                        + (f" in {band[0]:g}..{band[1]:g} Hz" if band is not None else ""))
    return m


@dataclass(eq=False)
class TransferFunctionFit(TableResult):
    """T(s) = (b_0 s^m + ... + b_m) / (s^n + a_1 s^(n-1) + ... + a_n) e^(−τ s) fitted to a response."""

    numerator: np.ndarray
    denominator: np.ndarray
    delay: float
    cost: float
    frequency_band: tuple[float, float]
    points: int
    success: bool
    message: str

    def __call__(self, omega) -> np.ndarray:
        s = 1j * np.asarray(omega, dtype=float)
        return np.polyval(self.numerator, s) / np.polyval(self.denominator, s) * np.exp(-s * self.delay)

    @property
    def poles(self) -> np.ndarray:
        return np.roots(self.denominator)

    @property
    def zeros(self) -> np.ndarray:
        return np.roots(self.numerator)

    def response(self, frequency_hz) -> np.ndarray:
        return self(2 * math.pi * np.asarray(frequency_hz, dtype=float))

    def to_dataframe(self) -> pd.DataFrame:
        rows = [("b", k, v) for k, v in enumerate(self.numerator)] + \
               [("a", k, v) for k, v in enumerate(self.denominator)] + [("delay", 0, self.delay)]
        return pd.DataFrame(rows, columns=["polynomial", "power_index", "value"])


def fit_transfer_function(data: FrequencyResponse, numerator_order: int, denominator_order: int, *,
                          delay: bool = False, min_coherence: float = 0.6,
                          band: tuple[float, float] | None = None) -> TransferFunctionFit:
    """Fit T(s) (monic denominator, optional time delay) to ``data`` by the coherence-weighted
    dB/phase cost; start values from Levy's linear least squares b(iω) − Ĥ a(iω) = 0."""
    from scipy.optimize import least_squares
    if not (0 <= numerator_order <= denominator_order and denominator_order >= 1):
        raise SpecError("fit_transfer_function: need 0 <= numerator order <= denominator order, denominator >= 1")
    mask = _mask(data, min_coherence, band)
    w = data.omega[mask]
    H = data.response[mask]
    s = 1j * w
    m, n = numerator_order, denominator_order
    # Levy: Σ b_k s^(m-k) − H Σ_{k>=1} a_k s^(n-k) = H s^n, scaled by 1/|s^n| for balance
    scale = 1.0 / np.maximum(np.abs(s) ** n, 1e-300)
    cols = [s ** (m - k) for k in range(m + 1)] + [-H * s ** (n - k) for k in range(1, n + 1)]
    M = np.column_stack(cols) * scale[:, None]
    rhs = H * s ** n * scale
    sol = np.linalg.lstsq(np.vstack([M.real, M.imag]), np.concatenate([rhs.real, rhs.imag]), rcond=None)[0]
    x0 = np.concatenate([sol, [0.0] if delay else []])

    def model(x, omega):
        b, a = x[:m + 1], np.concatenate([[1.0], x[m + 1:m + 1 + n]])
        tau = x[-1] if delay else 0.0
        sj = 1j * omega
        return np.polyval(b, sj) / np.polyval(a, sj) * np.exp(-sj * tau)

    def residuals(x):
        T = np.zeros_like(data.response)
        T[mask] = model(x, w)
        return tischler_cost_residuals(data, T, mask)

    lb = np.full(x0.size, -np.inf)
    if delay:
        lb[-1] = 0.0
    sol = least_squares(residuals, x0, bounds=(lb, np.full(x0.size, np.inf)), x_scale="jac")
    x = sol.x
    return TransferFunctionFit(x[:m + 1], np.concatenate([[1.0], x[m + 1:m + 1 + n]]), float(x[-1]) if delay else 0.0,
                               float(np.sum(sol.fun ** 2) / mask.sum()), (float(data.frequency[mask].min()),
                                                                          float(data.frequency[mask].max())),
                               int(mask.sum()), bool(sol.success), sol.message)


@dataclass(eq=False)
class LinearModelFit(TableResult):
    """Parameters of a model's linearization fitted to frequency responses."""

    estimates: dict[str, float]
    std_errors: dict[str, float]
    cost: float
    success: bool
    message: str
    responses: list
    model_responses: list

    def to_dataframe(self) -> pd.DataFrame:
        return pd.DataFrame({"estimate": self.estimates, "std_error": self.std_errors})


def fit_linear_model(model, data: Sequence[FrequencyResponse], parameters, x0, u0=None, *,
                     fixed: Mapping[str, float] | None = None, min_coherence: float = 0.6,
                     band: tuple[float, float] | None = None, linearize_options: Mapping | None = None
                     ) -> LinearModelFit:
    """Fit model parameters so that the exact linearization at (x0, u0) reproduces the measured
    frequency responses (each ``FrequencyResponse``'s ``input``/``output`` are the model's input
    and state/output names). Coherence-weighted dB/phase cost (module docstring), scipy
    least_squares with finite-difference derivatives (each cost evaluation is one linearization).

    The standard errors use Tischler & Remple's approximation (eq. 11.13) of the Cramér-Rao bound
    of the frequency-response cost, σ = sqrt(diag((JᵀJ)⁻¹) · J_min/(n_points − n_params)): a guide
    to identifiability rather than a rigorous bound (the points are not independent).
    """
    from scipy.optimize import least_squares

    from ..analysis.linearization import linearize
    from .free_parameters import free_parameters
    free = free_parameters(model, parameters)
    data = [data] if isinstance(data, FrequencyResponse) else list(data)
    masks = [_mask(d, min_coherence, band) for d in data]
    base = dict(fixed or {})
    opts = {"allow_non_equilibrium": True, **dict(linearize_options or {})}

    def responses(x):
        p = {**base, **{f.name: v for f, v in zip(free, x)}}
        lin = linearize(model, x0, u0, p=p, **opts)
        out = []
        for d in data:
            out.append(_linear_response(lin, d.input, d.output, d.omega))
        return out

    def residuals(x):
        return np.concatenate([tischler_cost_residuals(d, T, mk) for d, T, mk in zip(data, responses(x), masks)])

    x0v = np.array([f.guess for f in free])
    lo = np.array([f.low for f in free])
    hi = np.array([f.high for f in free])
    sol = least_squares(residuals, x0v, bounds=(lo, hi), x_scale="jac", diff_step=1e-6)
    n_points = int(sum(mk.sum() for mk in masks))
    dof = max(1, n_points - len(free))
    J = sol.jac
    try:
        cov = np.linalg.inv(J.T @ J) * (2 * sol.cost / dof)
        se = np.sqrt(np.abs(np.diag(cov)))
    except np.linalg.LinAlgError:
        se = np.full(len(free), np.inf)
    names = [f.name for f in free]
    return LinearModelFit(dict(zip(names, map(float, sol.x))), dict(zip(names, map(float, se))),
                          float(2 * sol.cost / n_points), bool(sol.success), sol.message, data, responses(sol.x))


def _linear_response(lin, input_name: str, output_name: str, omega: np.ndarray) -> np.ndarray:
    """C_i (iωI − A)⁻¹ B_j + D_ij of one channel pair of a LinearModel, at ω."""
    from ..analysis.frequency import bode
    return bode(lin, input_name, output_name, omega=omega).response
