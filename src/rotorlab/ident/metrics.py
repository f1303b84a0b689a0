r"""Fit metrics of a model output ŷ against a measured signal y (same samples).

.. math::

    \mathrm{RMS} = \sqrt{\tfrac1N \textstyle\sum (y_k - \hat y_k)^2}, \qquad
    U = \frac{\mathrm{rms}(y - \hat y)}{\mathrm{rms}(y) + \mathrm{rms}(\hat y)}, \qquad
    \mathrm{VAF} = \Bigl(1 - \frac{\operatorname{var}(y - \hat y)}{\operatorname{var}(y)}\Bigr) \cdot 100\,\%

RMS is in the channel's unit; Theil's inequality coefficient U is in [0, 1] (0: identical,
1: no agreement, e.g. ŷ = −y or one of them zero); VAF is 100 % for a perfect fit, ignores a constant
offset (the variances remove the mean), and goes negative when the model adds more variance than it
explains. Tischler & Remple, *Aircraft and Rotorcraft System Identification*, 2nd ed. (2012),
ch. 15 (time-domain verification, Theil's U); Jategaonkar, *Flight Vehicle System
Identification*, 2nd ed. (2015), ch. 11.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from ..errors import DimensionError, SpecError

__all__ = ["rms_error", "theil_inequality", "variance_accounted_for", "fit_metrics", "METRIC_COLUMNS"]

METRIC_COLUMNS = ["unit", "samples", "rms", "theil", "vaf"]


def _pair(y, y_hat) -> tuple[np.ndarray, np.ndarray]:
    y = np.asarray(y, dtype=float).reshape(-1)
    y_hat = np.asarray(y_hat, dtype=float).reshape(-1)
    if y.shape != y_hat.shape:
        raise DimensionError(f"measured and model signals must have the same length, got {y.size} and {y_hat.size}")
    if y.size == 0:
        raise DimensionError("fit metrics need at least one sample")
    if not (np.all(np.isfinite(y)) and np.all(np.isfinite(y_hat))):
        raise SpecError("fit metrics: signals must be finite (drop missing samples first)")
    return y, y_hat


def _rms(a: np.ndarray) -> float:
    return float(np.sqrt(np.mean(a * a)))


def rms_error(y, y_hat) -> float:
    """Root-mean-square error sqrt(mean((y − ŷ)²)), in the unit of y."""
    y, y_hat = _pair(y, y_hat)
    return _rms(y - y_hat)


def theil_inequality(y, y_hat) -> float:
    """Theil's inequality coefficient U = rms(y − ŷ) / (rms(y) + rms(ŷ)), in [0, 1].

    Both signals identically zero: U = 0 (identical)."""
    y, y_hat = _pair(y, y_hat)
    den = _rms(y) + _rms(y_hat)
    return 0.0 if den == 0.0 else _rms(y - y_hat) / den


def variance_accounted_for(y, y_hat) -> float:
    """VAF = (1 − var(y − ŷ)/var(y)) · 100 [%]; 100 for a perfect fit (or a constant offset).

    For a constant measured signal (var y = 0) VAF is 100 when the residual is constant too and
    NaN (undefined) otherwise."""
    y, y_hat = _pair(y, y_hat)
    var_e = float(np.var(y - y_hat))
    var_y = float(np.var(y))
    scale = max(float(np.max(np.abs(y))), float(np.max(np.abs(y_hat))), 1e-300)
    if var_y <= (1e-15 * scale) ** 2:
        return 100.0 if var_e <= (1e-15 * scale) ** 2 else float("nan")
    return (1.0 - var_e / var_y) * 100.0


def fit_metrics(measured: pd.DataFrame, model: pd.DataFrame, units: Mapping[str, str] | None = None) -> pd.DataFrame:
    """Per-channel RMS, Theil's U and VAF of ``model`` against ``measured`` (same index and columns).

    Samples where either value is not finite (a model run that stopped early) are left out; the
    ``samples`` column says how many were used (0: all metrics NaN).

    Returns
    -------
    pandas.DataFrame
        Index ``channel``; columns ``unit``, ``samples``, ``rms`` [channel unit], ``theil`` [-],
        ``vaf`` [%].
    """
    units = dict(units or {})
    missing = [c for c in measured.columns if c not in model.columns]
    if missing:
        raise SpecError(f"fit metrics: model has no channels {missing}")
    rows = []
    for name in measured.columns:
        y = measured[name].to_numpy(float)
        y_hat = model[name].to_numpy(float)
        if y.size != y_hat.size:
            raise DimensionError(f"channel {name!r}: {y.size} measured samples but {y_hat.size} model samples")
        ok = np.isfinite(y) & np.isfinite(y_hat)
        n = int(ok.sum())
        if n == 0:
            rows.append((name, units.get(name, ""), 0, np.nan, np.nan, np.nan))
            continue
        rows.append((name, units.get(name, ""), n, rms_error(y[ok], y_hat[ok]), theil_inequality(y[ok], y_hat[ok]),
                     variance_accounted_for(y[ok], y_hat[ok])))
    table = pd.DataFrame(rows, columns=["channel", *METRIC_COLUMNS]).set_index("channel")
    return table
