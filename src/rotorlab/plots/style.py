"""The one figure style of rotorlab's plots: sizes readable at report size, and axis labels with units.

Every figure of :mod:`rotorlab.plots` that draws through :func:`figure` gets the same fonts, grid and
line widths (matplotlib ``rcParams`` applied while the figure is drawn, not globally), and labels its
axes with :func:`label` (``"quantity [unit]"``; ``[-]`` for a dimensionless quantity), so a figure
embedded in an HTML report at ~700 px width stays legible.
"""

from __future__ import annotations

import contextlib

__all__ = ["RC", "figure", "label", "style", "DIMENSIONLESS"]

DIMENSIONLESS = "-"

#: rcParams of every rotorlab figure
RC = {
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "legend.fontsize": 7.5,
    "lines.linewidth": 1.3,
    "axes.grid": True,
    "axes.grid.which": "both",
    "grid.alpha": 0.3,
    "grid.linewidth": 0.6,
    "figure.dpi": 100.0,
    "savefig.dpi": 120.0,
    "svg.fonttype": "none",       # SVG text stays text (searchable, selectable; labels testable)
    "axes.prop_cycle": None,      # replaced below by the default colour cycle
}


def _rc() -> dict:
    from matplotlib import rcParamsDefault
    rc = dict(RC)
    rc["axes.prop_cycle"] = rcParamsDefault["axes.prop_cycle"]
    return rc


@contextlib.contextmanager
def style():
    """Context in which rotorlab figures are made and drawn (``matplotlib.rc_context``)."""
    import matplotlib
    with matplotlib.rc_context(_rc()):
        yield


#: margins of every figure [inches]: left, right, bottom, top (room for labels, tick labels, a title)
MARGINS = (0.85, 0.25, 0.6, 0.65)


def figure(figsize=(7.0, 4.5), *, margins=MARGINS, hspace: float = 0.4, wspace: float = 0.3, **subplots):
    """A ``matplotlib.figure.Figure`` (no pyplot state, safe without a display) in the rotorlab style,
    with ``subplots(**subplots)`` made when given (returns ``(fig, axes)``), else just the figure.

    Margins are fixed in inches (``margins``: left, right, bottom, top) rather than found by a layout
    engine, which would draw every figure twice or more (half the time of a report)."""
    from matplotlib.figure import Figure
    w, h = figsize
    left, right, bottom, top = margins
    with style():
        fig = Figure(figsize=figsize)
        fig.subplots_adjust(left=left / w, right=1 - right / w, bottom=bottom / h, top=1 - top / h,
                            hspace=hspace, wspace=wspace)
        if subplots:
            return fig, fig.subplots(**subplots)
    return fig


def label(quantity: str, unit: str | None) -> str:
    """``"quantity [unit]"``; an empty or None unit is dimensionless: ``"quantity [-]"``."""
    return f"{quantity} [{unit or DIMENSIONLESS}]"
