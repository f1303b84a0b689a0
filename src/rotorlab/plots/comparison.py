"""Model against flight data, one panel per channel (the layout of seed 001's Figs. 6-11)."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Union

from .figure_file import pyplot, save_figure

__all__ = ["plot_comparison"]


def plot_comparison(comparison, channels: Sequence[str] | None = None, out: Union[str, Path, None] = None,
                    title: str | None = None, columns: int = 1):
    """Overlay model (solid) and log (dashed) per channel, with RMS, Theil's U and VAF in each panel.

    Parameters
    ----------
    comparison : rotorlab.ident.Comparison
    channels : sequence of str, optional
        Default: every compared channel.
    out : path, optional
        Save the figure there (PNG, PDF or SVG by suffix).
    columns : int
        Panels per row (the paper shows them one per figure; 2 gives a compact page).

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = pyplot(out is not None)

    channels = list(channels or comparison.channels)
    missing = [c for c in channels if c not in comparison.channels]
    if missing:
        raise KeyError(f"no channels {missing} in the comparison; compared: {', '.join(comparison.channels)}")
    columns = max(1, min(int(columns), len(channels)))
    rows = -(-len(channels) // columns)
    fig, axes = plt.subplots(rows, columns, sharex=True, figsize=(4.6 * columns + 2.4, 1.2 + 1.7 * rows),
                             squeeze=False)
    t = comparison.time
    for k, name in enumerate(channels):
        ax = axes[k // columns, k % columns]
        unit = comparison.units.get(name, "")
        ax.plot(t, comparison.simulated[name], "-", lw=1.3, color="C0", label="model")
        ax.plot(t, comparison.measured[name], "--", lw=1.0, color="C3", label="log")
        m = comparison.metrics.loc[name]
        ax.text(0.01, 0.97, f"RMS {m['rms']:.3g} {unit}   U {m['theil']:.3f}   VAF {m['vaf']:.1f} %",
                transform=ax.transAxes, va="top", ha="left", fontsize=7,
                bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": "0.8", "alpha": 0.8})
        ax.set_ylabel(f"{name}\n[{unit}]" if unit else name, fontsize=8)
        ax.grid(True, alpha=0.3)
        if k == 0:
            ax.legend(loc="upper right", fontsize=7)
    for k in range(len(channels), rows * columns):
        axes[k // columns, k % columns].set_visible(False)
    for c in range(columns):
        axes[-1, c].set_xlabel("time [s]")
    status = "" if comparison.success else f"  (model stopped: {comparison.message[:50]})"
    fig.suptitle(title or f"{comparison.model_name} against {Path(str(comparison.metadata.get('log', 'log'))).name}"
                 f"{status}", fontsize=10)
    fig.tight_layout()
    return save_figure(fig, out)
