"""Time-history plots of simulation results (matplotlib, no display needed)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Union

import numpy as np

from .figure_file import pyplot, save_figure

__all__ = ["plot_result", "default_channels"]


def default_channels(result, limit: int = 8) -> list[str]:
    """The description's ``simulation.plot`` channels when recorded, else the first states."""
    chosen = [c for c in result.metadata.get("plot", []) if c in result]
    if chosen:
        return chosen
    states = result.groups.get("state", result.channels)
    return [c for c in states if not c.split(".")[-1].startswith("q")][:limit]


def plot_result(result, channels: Sequence[str] | None = None, out: Union[str, Path, None] = None,
                title: str | None = None):
    """One panel per channel (shared time axis), units on each axis. Returns the figure;
    saves it to ``out`` (PNG, PDF or SVG by suffix) when given."""
    plt = pyplot(out is not None)

    channels = list(channels or default_channels(result))
    missing = [c for c in channels if c not in result]
    if missing:
        raise KeyError(f"no channels {missing} in the result; channels: {', '.join(result.channels)}")
    n = max(1, len(channels))
    fig, axes = plt.subplots(n, 1, sharex=True, figsize=(8, 1.6 + 1.5 * n), squeeze=False)
    for ax, name in zip(axes[:, 0], channels):
        values = result[name]
        unit = result.units.get(name, "")
        ax.plot(result.time, values, lw=1.2)
        ax.set_ylabel(f"{name}\n[{unit}]" if unit else name, fontsize=8)
        ax.grid(True, alpha=0.3)
        if values.size and np.ptp(values) < 1e-12 * max(1.0, float(np.max(np.abs(values)))):
            ax.ticklabel_format(useOffset=False)
    axes[-1, 0].set_xlabel("time [s]")
    status = "" if result.success else f"  (stopped: {result.message[:60]})"
    fig.suptitle(title or f"{result.metadata.get('model', '')}{status}", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out)
