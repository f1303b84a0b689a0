"""Trim against airspeed (:class:`rotorlab.analysis.trim_sweep.TrimSweep`): collective, cyclic and the other
controls, attitude, and power (the power bucket), one panel each, against airspeed [m/s]."""

from __future__ import annotations

import numpy as np

from .style import figure, label, style

__all__ = ["plot_trim_sweep"]


def _display(values: np.ndarray, unit: str, degrees: bool) -> tuple[np.ndarray, str]:
    if degrees and unit == "rad":
        return np.degrees(values), "deg"
    return values, unit


def plot_trim_sweep(sweep, *, out=None, title: str | None = None, degrees: bool = True):
    """Panels: the trimmed inputs (in the units of the description, rad shown in deg), the free
    joint's roll and pitch attitude, and every power output [kW]; failed speeds are gaps.

    Returns the figure (``matplotlib.figure.Figure``); saves it to ``out`` when given."""
    from .timeseries import NOISE_FLOOR
    inputs = [n for n in sweep.values if "." not in n]
    flat = [n for n in inputs if np.nanmax(np.abs(sweep.values[n]), initial=0.0) < NOISE_FLOOR]
    inputs = [n for n in inputs if n not in flat]      # zero to rounding at every speed: named, not drawn
    attitude = [n for n in sweep.values if n.endswith((".roll", ".pitch"))]
    panels = [[n] for n in inputs]
    if attitude:
        panels.append(attitude)
    if sweep.power:
        panels.append(list(sweep.power))
    columns = 2 if len(panels) > 2 else 1
    rows = -(-len(panels) // columns)
    fig, axes = figure((10.0 if columns == 2 else 6.5, 1.2 + 2.3 * rows), margins=(0.85, 0.25, 0.6, 0.95), hspace=0.5,
                       nrows=rows, ncols=columns,
                       squeeze=False, sharex=True)
    V = sweep.airspeed
    with style():
        for k, names in enumerate(panels):
            ax = axes[k // columns, k % columns]
            if names == list(sweep.power):
                for n in names:
                    ax.plot(V, sweep.power[n] / 1e3, "o-", ms=3.5, label=n)
                if len(names) > 1 and not any(n.endswith(".shaft_power") or n.endswith("engine.power") for n in names):
                    ax.plot(V, sum(sweep.power[n] for n in names) / 1e3, "k.-", lw=1.8, label="sum")
                ax.set_ylabel(label("power", "kW"))
                ax.set_title("power")
            else:
                unit = ""
                for n in names:
                    y, unit = _display(sweep.values[n], sweep.units.get(n, ""), degrees)
                    ax.plot(V, y, "o-", ms=3.5, label=n)
                ax.set_ylabel(label("attitude" if names is attitude else names[0], unit))
                ax.set_title("attitude" if names is attitude else names[0])
            if len(names) > 1:
                ax.legend()
        for k in range(len(panels), rows * columns):
            axes[k // columns, k % columns].set_visible(False)
        for c in range(columns):
            axes[-1, c].set_xlabel(label("airspeed", "m/s"))
            if not axes[-1, c].get_visible() and rows > 1:
                axes[-2, c].set_xlabel(label("airspeed", "m/s"))
                axes[-2, c].xaxis.set_tick_params(labelbottom=True)
        failed = int(np.count_nonzero(~sweep.success))
        fig.suptitle((title or f"{sweep.model_name}: trim against airspeed")
                     + (f" ({failed} speeds did not trim)" if failed else "")
                     + (f"\n{', '.join(flat)}: 0 at every speed" if flat else ""))
    if out is not None:
        from .figure_file import save_figure
        save_figure(fig, out)
    return fig
