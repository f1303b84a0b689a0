"""Rotor performance sweeps: CT, CP, figure of merit against collective, single or coaxial.

Coefficients use the disc area A = πR² and tip speed ΩR of the (upper) rotor; for a coaxial pair
CT and CP are the totals on one disc area (as Harrington's data). Figures of merit:

    FM (single-rotor definition) = |C_T|^{3/2} / (√2 C_P)  (|C_T|: a negative collective mirrors the rotor)
    FM_coax = κ_int (C_Tu^{3/2} + C_Tl^{3/2}) / (√2 C_P),  κ_int = 1.2657
      (Leishman & Syal 2008: ideal power of the two rotors including their ideal interference)

The coaxial lower collective is trimmed for zero net torque (C_Pu = C_Pl) at each upper collective.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping

import numpy as np

from ..aero.bemt import bemt_function
from ..aero.coaxial import coaxial_function
from ..errors import RotorlabWarning, SpecError
from ..spec.rotor import RotorPerformanceSpec
from ..tables import TableResult

__all__ = ["rotor_performance", "RotorPerformance", "KAPPA_INT_TORQUE_BALANCED"]

KAPPA_INT_TORQUE_BALANCED = 1.2657


class RotorPerformance(Mapping, TableResult):
    """Hover/axial-climb performance of a rotor (or coaxial pair) over collective: :func:`rotor_performance`.

    A read-only mapping of column name -> array (``collective`` [rad], ``CT``, ``CP``, ``FM``,
    ``thrust`` [N], ``torque`` [N m], ``power`` [W]; coaxial: ``collective_lower`` [rad],
    ``CT_upper``, ``CT_lower``, ``CP_upper``, ``CP_lower``, ``FM_coax``, ``torque_imbalance`` [N m]),
    with the run's settings, :meth:`to_dataframe` and :meth:`plot` (drawn by :mod:`rotorlab.plots`).
    """

    UNITS = {"collective": "rad", "collective_lower": "rad", "thrust": "N", "torque": "N m", "power": "W",
             "torque_imbalance": "N m"}

    def __init__(self, columns: dict[str, np.ndarray], *, name: str, coaxial: bool, rotor_speed_rpm: float,
                 n_annuli: int, density: float, climb_speed: float):
        self._columns = {k: np.asarray(v, dtype=float) for k, v in columns.items()}
        self.name = name
        self.coaxial = bool(coaxial)
        self.rotor_speed_rpm = float(rotor_speed_rpm)
        self.n_annuli = int(n_annuli)
        self.density = float(density)
        self.climb_speed = float(climb_speed)

    def __getitem__(self, key: str) -> np.ndarray:
        return self._columns[key]

    def __iter__(self):
        return iter(self._columns)

    def __len__(self) -> int:
        return len(self._columns)

    def __repr__(self) -> str:
        kind = "coaxial pair" if self.coaxial else "single rotor"
        return f"RotorPerformance({self.name!r}, {kind}, {self['CT'].size} collectives)"

    @property
    def metadata(self) -> dict:
        """The settings of the run (rotor, speed, annuli, density, climb speed) and provenance."""
        from ..provenance import provenance
        return provenance(None, rotor=self.name, rotor_speed_rpm=self.rotor_speed_rpm, coaxial=self.coaxial,
                          n_annuli=self.n_annuli, density=self.density, climb_speed=self.climb_speed)

    def to_dataframe(self):
        """A pandas DataFrame, one row per collective, columns as the mapping (SI units, angles in rad)."""
        import pandas as pd
        df = pd.DataFrame(dict(self._columns))
        df.attrs["units"] = {k: self.UNITS.get(k, "") for k in self._columns}
        df.attrs.update(self.metadata)
        return df

    def plot(self, out=None, *, title: str | None = None):
        """C_T against C_P and the figure of merit against C_T (:func:`rotorlab.plots.rotor_performance.plot_rotor_performance`)."""
        from ..plots.rotor_performance import plot_rotor_performance
        return plot_rotor_performance(self, out, title=self.name if title is None else title)


def rotor_performance(spec: RotorPerformanceSpec, collectives, *, coaxial: bool | None = None,
                      n_annuli: int = 50, rotor_speed_rpm: float | None = None) -> RotorPerformance:
    """Hover/axial-climb performance over collective pitch θ_0 [rad] (of the upper rotor).

    Returns a :class:`RotorPerformance`: arrays ``collective``, ``CT``, ``CP``, ``FM``, and
    dimensional ``thrust`` [N], ``torque`` [N m], ``power`` [W]; coaxial runs add ``collective_lower``,
    ``CT_upper``, ``CT_lower``, ``CP_upper``, ``CP_lower``, ``FM_coax``, ``torque_imbalance`` [N m].
    """
    rotor = spec.rotor
    use_coax = spec.coaxial is not None if coaxial is None else coaxial
    if use_coax and spec.coaxial is None:
        raise SpecError(f"{spec.name}: --coaxial needs a 'coaxial' section (lower rotor, spacing) in the rotor file")
    rpm = spec.rotor_speed_rpm if rotor_speed_rpm is None else rotor_speed_rpm
    if not rpm > 0:
        raise SpecError(f"rotor speed must be > 0 rpm, got {rpm!r}")
    omega = rpm * 2 * math.pi / 60
    tip = omega * rotor.radius
    lam_c = spec.climb_speed / tip
    q = spec.density * rotor.disk_area * tip**2
    th = np.atleast_1d(np.asarray(collectives, dtype=float))
    out: dict[str, list] = {k: [] for k in ("collective", "CT", "CP", "FM")}
    if not use_coax:
        f = bemt_function(rotor, n_annuli)
        for theta in th:
            ct, cp = (float(v) for v in f(theta, lam_c)[:2])
            out["collective"].append(theta)
            out["CT"].append(ct)
            out["CP"].append(cp)
            out["FM"].append(abs(ct) ** 1.5 / (math.sqrt(2) * cp) if ct != 0 else 0.0)
    else:
        from scipy.optimize import brentq, minimize_scalar
        f = coaxial_function(rotor, spec.coaxial, n_annuli)
        for key in ("collective_lower", "CT_upper", "CT_lower", "CP_upper", "CP_lower", "FM_coax"):
            out[key] = []

        def imbalance(tl, tu):
            ctu, cpu, ctl, cpl = (float(v) for v in f(tu, tl, lam_c))
            return cpu - cpl

        for theta in th:
            if float(f(theta, theta, lam_c)[0]) <= 0:
                warnings.warn(f"upper collective {math.degrees(theta):.2f} deg: the upper rotor makes no positive "
                              f"thrust, so there is no downwash for the lower rotor to work in (the coaxial model "
                              f"assumes one); point skipped", RotorlabWarning, stacklevel=2)
                continue
            # the lower rotor's power has a minimum near zero lift; balance on the rising branch
            lo, hi = theta - math.radians(10), theta + math.radians(15)
            best = minimize_scalar(lambda tl, tu=theta: -imbalance(tl, tu), bounds=(lo, hi), method="bounded",
                                   options={"xatol": 1e-10})
            if imbalance(best.x, theta) < 0:
                warnings.warn(f"upper collective {math.degrees(theta):.2f} deg: the lower rotor cannot balance the "
                              f"upper torque (it needs less than its minimum power); point skipped", RotorlabWarning,
                              stacklevel=2)
                continue
            if imbalance(hi, theta) > 0:
                warnings.warn(f"upper collective {math.degrees(theta):.2f} deg: the lower rotor cannot balance the "
                              f"upper torque within {math.degrees(hi):.1f} deg of lower collective; point skipped",
                              RotorlabWarning, stacklevel=2)
                continue
            tl = brentq(imbalance, best.x, hi, args=(theta,), xtol=1e-12)
            ctu, cpu, ctl, cpl = (float(v) for v in f(theta, tl, lam_c))
            ct, cp = ctu + ctl, cpu + cpl
            out["collective"].append(theta)
            out["collective_lower"].append(tl)
            out["CT_upper"].append(ctu)
            out["CT_lower"].append(ctl)
            out["CP_upper"].append(cpu)
            out["CP_lower"].append(cpl)
            out["CT"].append(ct)
            out["CP"].append(cp)
            out["FM"].append(abs(ct) ** 1.5 / (math.sqrt(2) * cp) if ct != 0 else 0.0)
            ideal = (max(ctu, 0) ** 1.5 + max(ctl, 0) ** 1.5) / math.sqrt(2)
            out["FM_coax"].append(KAPPA_INT_TORQUE_BALANCED * ideal / cp)
    res = {k: np.array(v) for k, v in out.items()}
    res["thrust"] = res["CT"] * q
    res["power"] = res["CP"] * q * tip
    res["torque"] = res["power"] / omega
    if use_coax:
        res["torque_imbalance"] = (res["CP_upper"] - res["CP_lower"]) * q * rotor.radius
    return RotorPerformance(res, name=spec.name, coaxial=use_coax, rotor_speed_rpm=rpm, n_annuli=n_annuli,
                            density=spec.density, climb_speed=spec.climb_speed)


