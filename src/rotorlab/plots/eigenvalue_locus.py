"""Eigenvalue loci (root loci) against a parameter (:class:`rotorlab.analysis.modal.EigenvalueLocus`),
on the s-plane grid of constant damping ratio and natural frequency (:mod:`.eigenvalue_map`)."""

from __future__ import annotations

import numpy as np

from .eigenvalue_map import DAMPING_RATIOS, draw_s_plane_grid
from .style import figure, label, style

__all__ = ["plot_eigenvalue_locus"]


def plot_eigenvalue_locus(locus, ax=None, *, out=None, cmap: str = "viridis", title: str | None = None,
                          grid: bool = True, damping=DAMPING_RATIOS, unit: str | None = None):
    """Eigenvalues in the complex plane, coloured by the parameter value, one line per branch; the
    first value marked ○, the last □ (the direction of the locus); with ``grid`` the constant-ζ rays
    and constant-ω_n circles. ``unit`` labels the colour bar (the parameter's unit).

    Returns the figure (``matplotlib.figure.Figure``, no pyplot state); saves it to ``out`` when given."""
    if ax is None:
        fig, ax = figure((6.4, 5.0), nrows=1, ncols=1)
    else:
        fig = ax.figure
    lam = locus.eigenvalues
    with style():
        radius = 1.1 * float(np.max(np.abs(lam), initial=0.0)) or 1.0
        for j in range(lam.shape[1]):                   # the branches are the axes' first lines
            ax.plot(lam[:, j].real, lam[:, j].imag, color="0.6", lw=0.8, zorder=1)
        if grid:
            draw_s_plane_grid(ax, radius, damping=damping)
        sc = ax.scatter(lam.real.reshape(-1), lam.imag.reshape(-1), c=np.repeat(locus.values, lam.shape[1]),
                        cmap=cmap, s=12, zorder=2)
        ax.plot(lam[0].real, lam[0].imag, "o", mfc="none", mec="k", ms=7, zorder=3,
                label=f"{locus.parameter} = {locus.values[0]:g}")
        ax.plot(lam[-1].real, lam[-1].imag, "s", mfc="none", mec="k", ms=7, zorder=3,
                label=f"{locus.parameter} = {locus.values[-1]:g}")
        fig.colorbar(sc, ax=ax, label=label(locus.parameter, unit) if unit is not None else locus.parameter)
        ax.axvline(0.0, color="k", lw=0.6)
        ax.axhline(0.0, color="k", lw=0.6)
        ax.set_xlabel(label("Re λ", "1/s"))
        ax.set_ylabel(label("Im λ", "rad/s"))
        ax.set_title(title or f"eigenvalues against {locus.parameter}")
        ax.legend(loc="lower left")
    if out is not None:
        from .figure_file import save_figure
        save_figure(fig, out)
    return fig
