"""The result of an identification: estimates, Cramér-Rao standard errors, correlations, the fit."""

from __future__ import annotations

import json
import math
import warnings
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Union

import numpy as np
import pandas as pd

from ..errors import RotorlabWarning, SpecError
from ..tables import TableResult

__all__ = ["IdentResult", "poorly_separated_pairs"]


def poorly_separated_pairs(correlation: pd.DataFrame, limit: float) -> list[tuple[str, str, float]]:
    """(a, b, ρ) of every pair with |ρ| > limit, strongest first."""
    names = list(correlation.index)
    C = correlation.to_numpy(float)
    pairs = [(names[i], names[j], float(C[i, j])) for i in range(len(names)) for j in range(i + 1, len(names))
             if not np.isfinite(C[i, j]) or abs(C[i, j]) > limit]
    return sorted(pairs, key=lambda p: -abs(p[2]) if np.isfinite(p[2]) else -math.inf)


@dataclass
class IdentResult(TableResult):
    """Estimates of an output-error identification (:func:`rotorlab.ident.identify`).

    ``estimates``, ``std_errors`` [SI] and ``guesses`` by parameter name; ``correlation`` (DataFrame,
    parameters × parameters) and ``covariance`` of the parameters (the segments' initial states
    marginalised out); ``initial_states`` (DataFrame, one row per log segment); ``noise_sigma`` per
    channel (estimated from the residuals unless fixed); ``fits``: per log a DataFrame of the
    measured channels, the model's and the residuals (columns ``(kind, channel)``); ``success``,
    ``message``, ``iterations``, ``cost``, ``history`` (per iteration), ``poorly_separated`` (pairs
    with |ρ| > the limit), ``at_bounds`` (parameters that ended on a bound).
    """

    model_name: str
    parameter_names: list[str]
    estimates: dict[str, float]
    std_errors: dict[str, float]
    guesses: dict[str, float]
    bounds: dict[str, tuple[float, float]]
    units: dict[str, str]
    correlation: pd.DataFrame
    covariance: np.ndarray
    initial_states: pd.DataFrame
    initial_state_std: pd.DataFrame
    noise_sigma: dict[str, float]
    fits: list[pd.DataFrame]
    sources: list[str]
    segment_starts: list[list[float]]
    success: bool
    message: str
    iterations: int
    cost: float
    history: list[dict]
    poorly_separated: list[tuple[str, str, float]]
    at_bounds: list[str]
    singular: bool
    metadata: dict = field(default_factory=dict)
    _spec: Any = None

    # ------------------------------------------------------------------ construction
    @classmethod
    def build(cls, *, model, free, z_free, theta, theta0, cov, singular, segments, parts, channels, sigma,
              sigma_fixed, success, message, iterations, cost, history, correlation_limit, base_p, dt, segment,
              window, wall_time, native, start="guess"):
        names = [f.name for f in free]
        n_p, n_z = len(names), len(z_free)
        units = dict(zip(model.parameter_names, model.parameter_units))
        se_all = np.sqrt(np.abs(np.diag(cov)))
        cov_p = cov[:n_p, :n_p]
        se = se_all[:n_p]
        with np.errstate(invalid="ignore", divide="ignore"):
            corr = cov_p / np.outer(se, se)
        correlation = pd.DataFrame(corr, index=names, columns=names)
        pairs = poorly_separated_pairs(correlation, correlation_limit)
        est = dict(zip(names, map(float, theta[:n_p])))
        at_bounds = [f.name for f in free
                     if (math.isfinite(f.low) and abs(est[f.name] - f.low) <= 1e-9 * max(1.0, abs(f.low)))
                     or (math.isfinite(f.high) and abs(est[f.name] - f.high) <= 1e-9 * max(1.0, abs(f.high)))]
        rows, rows_se, starts = [], [], {}
        fits, sources = [], []
        by_record: dict[int, list] = {}
        for s, ((r, a, b, _zb), (e, _J, Y)) in enumerate(zip(segments, parts)):
            rows.append({"log": r.source, "t0": float(r.time[a]),
                         **dict(zip(z_free, map(float, theta[n_p + s * n_z:n_p + (s + 1) * n_z])))})
            rows_se.append({"log": r.source, "t0": float(r.time[a]),
                            **dict(zip(z_free, map(float, se_all[n_p + s * n_z:n_p + (s + 1) * n_z])))})
            by_record.setdefault(id(r), [r, []])[1].append((a, b, e, Y))
        for r, pieces in by_record.values():
            n = r.time.size
            meas = pd.DataFrame(r.measured, index=pd.Index(r.time, name="time"), columns=channels)
            sim = pd.DataFrame(np.full((n, len(channels)), np.nan), index=meas.index, columns=channels)
            res = sim.copy()
            for a, b, e, Y in pieces:
                sim.iloc[a:b] = Y
                res.iloc[a:b] = e
            fits.append(pd.concat({"measured": meas, "model": sim, "residual": res}, axis=1))
            sources.append(r.source)
            starts[r.source] = [float(r.time[a]) for a, _b, _e, _Y in pieces]
        from ..provenance import provenance
        metadata = {**provenance(model, created=False),
                    "logs": sources, "channels": list(channels), "dt": dt, "segment": segment,
                    "window": list(window) if window is not None else None, "noise_fixed": bool(sigma_fixed),
                    "fixed_parameters": {n: float(v) for n, v in zip(model.parameter_names, base_p)
                                         if n not in names},
                    "initial_states_estimated": list(z_free), "wall_time_s": float(wall_time),
                    "compiled": bool(native), "created": datetime.now(UTC).isoformat(timespec="seconds"),
                    "correlation_limit": correlation_limit, "start": start}
        result = cls(model.name, names, est, dict(zip(names, map(float, se))),
                     dict(zip(names, map(float, theta0[:n_p]))), {f.name: (f.low, f.high) for f in free},
                     {n: units.get(n, "") for n in names}, correlation, cov_p,
                     pd.DataFrame(rows), pd.DataFrame(rows_se), dict(zip(channels, map(float, sigma))), fits,
                     sources, list(starts.values()), bool(success), message, int(iterations), float(cost),
                     history, pairs, at_bounds, bool(singular), metadata, model.spec)
        result._warn()
        return result

    def _warn(self) -> None:
        if self.poorly_separated:
            text = ", ".join(f"{a}/{b} (ρ = {rho:+.3f})" for a, b, rho in self.poorly_separated[:6])
            warnings.warn(f"identify: the data cannot separate {text}: fix one of each pair or fly a manoeuvre "
                          f"that excites them differently", RotorlabWarning, stacklevel=3)
        if self.singular:
            warnings.warn("identify: the Fisher information is singular: some parameters are not identifiable "
                          "from these data (their standard errors are not meaningful)", RotorlabWarning, stacklevel=3)
        if self.at_bounds:
            warnings.warn(f"identify: {', '.join(self.at_bounds)} ended on a bound (the standard errors do not "
                          f"account for it)", RotorlabWarning, stacklevel=3)
        if not self.success:
            warnings.warn(f"identify: {self.message}; the result holds the values reached", RotorlabWarning,
                          stacklevel=3)

    def __repr__(self) -> str:
        est = ", ".join(f"{n} = {self.estimates[n]:.5g} ± {self.std_errors[n]:.2g}" for n in self.parameter_names)
        return f"IdentResult({self.model_name}: {est}; {self.message})"

    # ------------------------------------------------------------------ tables
    def to_dataframe(self) -> pd.DataFrame:
        """One row per parameter: ``estimate``, ``std_error`` (Cramér-Rao), ``relative_error_%``,
        ``guess``, ``low``, ``high``, ``unit``, ``at_bound``."""
        rows = []
        for n in self.parameter_names:
            est, se = self.estimates[n], self.std_errors[n]
            rows.append({"parameter": n, "estimate": est, "std_error": se,
                         "relative_error_%": 100 * se / abs(est) if est != 0 else np.nan,
                         "guess": self.guesses[n], "low": self.bounds[n][0], "high": self.bounds[n][1],
                         "unit": self.units[n], "at_bound": n in self.at_bounds})
        return pd.DataFrame(rows).set_index("parameter")

    def residuals(self, log: int = 0) -> pd.DataFrame:
        """Residuals measured − model of one log (index time, one column per channel)."""
        return self.fits[log]["residual"]

    def metrics(self, log: int = 0) -> pd.DataFrame:
        """RMS, Theil's U and VAF per channel of the fitted model (:func:`~rotorlab.ident.fit_metrics`)."""
        from .metrics import fit_metrics
        return fit_metrics(self.fits[log]["measured"], self.fits[log]["model"])

    def plot(self, kind: str = "fit", log: int = 0, out: Union[str, Path, None] = None, **kwargs):
        """``fit``: model over data per channel; ``residuals``: residuals with ±2σ bands
        (:mod:`rotorlab.plots.identification`)."""
        from ..plots.identification import plot_identification_fit, plot_identification_residuals
        if kind == "fit":
            return plot_identification_fit(self, log=log, out=out, **kwargs)
        if kind == "residuals":
            return plot_identification_residuals(self, log=log, out=out, **kwargs)
        raise SpecError(f"plot kind must be 'fit' or 'residuals', got {kind!r}")

    # ------------------------------------------------------------------ the fitted vehicle
    def fitted_spec(self):
        """The vehicle description with the estimates as parameter values."""
        spec = self._spec
        data = spec.model_dump(mode="json", by_alias=True, exclude_none=True)
        for p in data["parameters"]:
            if p["name"] in self.estimates:
                p["value"] = self.estimates[p["name"]]
                note = f"identified: {self.estimates[p['name']]:.6g} ± {self.std_errors[p['name']]:.2g} {p.get('unit', '')}"
                p["description"] = (p.get("description", "") + f" [{note.strip()}]").strip()
        from ..spec.io import spec_from_dict
        return spec_from_dict(data, "identified vehicle"), data

    def write_vehicle(self, path: Union[str, Path], name: str | None = None) -> Path:
        """Write the fitted vehicle as a YAML vehicle file, with the provenance (logs, estimates and
        standard errors, date, rotorlab version) in its header comment. Refuses to overwrite."""
        import yaml

        from ..atomic_write import write_text
        path = Path(path)
        if path.exists():
            raise SpecError(f"{path}: exists; choose a new file for the fitted vehicle")
        _spec, data = self.fitted_spec()
        data["name"] = name or f"{self.model_name}-identified"
        lines = [f"# {data['name']}: {self.model_name} with parameters identified by rotorlab identify",
                 f"# logs: {', '.join(self.sources)}",
                 f"# {self.message}; {self.metadata.get('created', '')}, rotorlab {self.metadata.get('rotorlab_version')}"]
        for n in self.parameter_names:
            lines.append(f"#   {n} = {self.estimates[n]:.8g} ± {self.std_errors[n]:.3g} {self.units[n]} "
                         f"(start {self.guesses[n]:.6g})")
        lines.append("# provenance: " + json.dumps({"estimates": self.estimates, "std_errors": self.std_errors,
                                                   "logs": self.sources, "spec_hash": self.metadata.get("spec_hash")},
                                                  sort_keys=True))
        text = "\n".join(lines) + "\n" + yaml.safe_dump(data, sort_keys=False, allow_unicode=True)
        return write_text(path, text, replace=False)
