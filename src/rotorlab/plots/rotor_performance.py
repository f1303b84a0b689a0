"""Figures of rotor hover performance (:class:`rotorlab.analysis.hover_performance.RotorPerformance`)."""

from __future__ import annotations

from pathlib import Path

__all__ = ["plot_rotor_performance"]


def plot_rotor_performance(result, out=None, *, title: str = ""):
    """C_T against C_P (left) and the figure of merit against C_T (right; coaxial: also FM_coax).

    Writes ``out`` (.png/.pdf/.svg) if given and returns the matplotlib figure (closed when saved).
    """
    from .figure_file import save_figure
    from .style import figure, style
    fig, (a, b) = figure((10.0, 4.2), nrows=1, ncols=2)
    with style():
        a.plot(result["CP"], result["CT"], "o-", ms=3)
        a.set_xlabel("C_P [-]")
        a.set_ylabel("C_T [-]")
        b.plot(result["CT"], result["FM"], "o-", ms=3, label="FM (single-rotor definition)")
        if "FM_coax" in result:
            b.plot(result["CT"], result["FM_coax"], "s-", ms=3, label="FM_coax (Leishman & Syal)")
        b.set_xlabel("C_T [-]")
        b.set_ylabel("figure of merit [-]")
        b.legend()
        fig.suptitle(title)
    if out is not None:
        save_figure(fig, Path(out), dpi=120)
    return fig
