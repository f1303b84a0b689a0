"""Trim against airspeed: the controls, attitude and power of level (or climbing) flight over a speed range.

Each speed is trimmed with :func:`rotorlab.analysis.trim` from the previous speed's solution
(continuation), so the curve follows one branch. The result carries every trimmed unknown (the
pilot inputs, the free joint's roll and pitch, ...) and every model output in watts (rotor and
engine power: the "power bucket", induced power falling with speed and profile and parasite power
rising). For a grid over several variables on many cores use :func:`rotorlab.sweep` with the
``Trim`` scenario instead.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..errors import SpecError
from ..tables import TableResult

__all__ = ["TrimSweep", "trim_sweep"]


@dataclass(frozen=True, eq=False)
class TrimSweep(TableResult):
    """Trims at a list of airspeeds.

    Attributes
    ----------
    model_name : str
    airspeed : numpy.ndarray
        Airspeeds [m/s].
    values : dict[str, numpy.ndarray]
        Each trim unknown (inputs, ``<joint>.roll``/``.pitch``, states) by name, one value per speed
        (NaN where the trim failed).
    units : dict[str, str]
    power : dict[str, numpy.ndarray]
        Model outputs in W at each trim [W].
    success : numpy.ndarray
        bool per speed; ``residual_norm`` max |r_i| per speed; ``messages`` of the failures.
    results : tuple
        The :class:`~rotorlab.analysis.trim_solver.TrimResult` of each speed.
    """

    model_name: str
    airspeed: np.ndarray
    values: dict
    units: dict
    power: dict
    success: np.ndarray
    residual_norm: np.ndarray
    results: tuple

    def __len__(self) -> int:
        return self.airspeed.size

    def to_dataframe(self):
        """One row per airspeed; columns ``name [unit]``."""
        import pandas as pd
        data = {"airspeed [m/s]": self.airspeed}
        data.update({f"{n} [{self.units.get(n, '')}]": v for n, v in self.values.items()})
        data.update({f"{n} [W]": v for n, v in self.power.items()})
        data["success"] = self.success
        data["residual_norm"] = self.residual_norm
        return pd.DataFrame(data)

    def plot(self, *, out=None, title: str | None = None, degrees: bool = True):
        """Collective, cyclic and other controls, attitude and power against airspeed
        (:func:`rotorlab.plots.trim_sweep.plot_trim_sweep`)."""
        from ..plots.trim_sweep import plot_trim_sweep
        return plot_trim_sweep(self, out=out, title=title, degrees=degrees)


def trim_sweep(model, airspeeds: Sequence[float], *, climb_rate: float = 0.0, heading: float = 0.0,
               x_guess=None, u_guess=None, p=None, **trim_options) -> TrimSweep:
    """Trim ``model`` at each airspeed [m/s] (ascending order recommended), each from the previous solution.

    ``climb_rate`` [m/s] and ``heading`` [rad] are held; ``x_guess``/``u_guess`` start the first
    trim; ``trim_options`` go to :func:`~rotorlab.analysis.trim` (``free_inputs``, ``fixed``, ``tol``,
    ...). A failed point is recorded (NaN values, its message) and the next one starts from the last
    success.
    """
    from .trim_solver import TrimTarget, trim
    if not model.free_joints:
        raise SpecError(f"trim_sweep: {model.name} has no free joint, so no airspeed to trim for")
    speeds = np.asarray(airspeeds, dtype=float).reshape(-1)
    if speeds.size == 0 or not np.all(np.isfinite(speeds)) or np.any(speeds < 0):
        raise SpecError(f"trim_sweep: airspeeds must be finite and >= 0 m/s, got {speeds.tolist()}")
    units = dict(zip(model.input_names, model.input_units))
    units.update(dict(zip(model.state_names, model.state_units)))
    watts = [n for n, u in zip(model.output_names, model.output_units) if u == "W"]
    results, rows, power = [], [], []
    guess_x, guess_u = x_guess, u_guess
    for V in speeds:
        r = trim(model, TrimTarget(airspeed=float(V), climb_rate=climb_rate, heading=heading), x_guess=guess_x,
                 u_guess=guess_u, p=p, strict=False, **trim_options)
        results.append(r)
        rows.append(r.values if r.success else {})
        if r.success:
            guess_x, guess_u = r.x, r.u
            y = model.outputs(0.0, r.x, r.u, p)
            power.append({n: float(y[n]) for n in watts})
        else:
            power.append({})
    names = list(results[0].unknown_names)
    for n in names:
        if n.endswith((".roll", ".pitch", ".yaw")):
            units[n] = "rad"
    values = {n: np.array([row.get(n, np.nan) for row in rows]) for n in names}
    pw = {n: np.array([row.get(n, np.nan) for row in power]) for n in watts}
    return TrimSweep(model.name, speeds, values, {n: units.get(n, "") for n in names}, pw,
                     np.array([r.success for r in results]), np.array([r.residual_norm for r in results]),
                     tuple(results))
