"""Bode plots of frequency responses (:class:`rotorlab.analysis.frequency.BodeData`), with the gain and
phase margins (:class:`~rotorlab.analysis.frequency.StabilityMargins`) marked."""

from __future__ import annotations

import math

import numpy as np

from .style import figure, label, style

__all__ = ["plot_bode", "draw_margins"]


def draw_margins(ax_m, ax_p, bd, margins, *, hz: bool = False) -> None:
    """Mark GM in the magnitude panel (a vertical bar from |G(iω_pc)| to 0 dB at the phase crossover,
    gid ``gain-margin``) and PM in the phase panel (a bar from arg G(iω_gc) to the −180° line at the
    gain crossover, gid ``phase-margin``), each labelled with its value; the 0 dB and −180° lines."""
    scale = 1 / (2 * math.pi) if hz else 1.0
    unit = "Hz" if hz else "rad/s"
    ax_m.axhline(0.0, color="0.35", lw=0.8, ls="--", zorder=1)
    phase = np.asarray(bd.phase_deg) if bd is not None else None
    w = np.asarray(bd.omega) if bd is not None else None
    if math.isfinite(margins.gain_margin) and math.isfinite(margins.phase_crossover):
        x = margins.phase_crossover * scale
        gm_db = margins.gain_margin_db
        ax_m.plot([x, x], [-gm_db, 0.0], "-", color="C3", lw=2.0, gid="gain-margin")
        ax_m.annotate(f"GM {gm_db:.3g} dB\nat {x:.3g} {unit}", (x, -0.5 * gm_db), xytext=(6, 0),
                      textcoords="offset points", color="C3", fontsize=7.5, va="center")
    if math.isfinite(margins.phase_margin) and math.isfinite(margins.gain_crossover):
        x = margins.gain_crossover * scale
        # the −180° line nearest the curve at the crossover (the unwrapped phase may sit 360° away)
        at = float(np.interp(margins.gain_crossover, w, phase)) if phase is not None and w.size else \
            margins.phase_margin - 180.0
        ref = -180.0 + 360.0 * round((at + 180.0 - margins.phase_margin) / 360.0)
        ax_p.axhline(ref, color="0.35", lw=0.8, ls="--", zorder=1)
        ax_p.plot([x, x], [ref, ref + margins.phase_margin], "-", color="C2", lw=2.0, gid="phase-margin")
        ax_p.annotate(f"PM {margins.phase_margin:.3g}°\nat {x:.3g} {unit}", (x, ref + 0.5 * margins.phase_margin),
                      xytext=(6, 0), textcoords="offset points", color="C2", fontsize=7.5, va="center")


def plot_bode(data, *, hz: bool = False, out=None, title: str | None = None, margins=None):
    """Bode plot (magnitude [dB] and phase [deg] against ω or f, log axis) of one or several responses.

    ``margins``: a :class:`~rotorlab.analysis.frequency.StabilityMargins` of the (first) response to
    mark (:func:`draw_margins`; ``BodeData.plot()`` passes its own). Returns the figure (a
    ``matplotlib.figure.Figure``, no pyplot state); saves it to ``out`` (PNG, PDF, SVG) when given."""
    items = [data] if hasattr(data, "omega") else list(data)
    fig, (ax_m, ax_p) = figure((7.0, 5.6), hspace=0.12, nrows=2, ncols=1, sharex=True)
    with style():
        for bd in items:
            x = bd.frequency_hz if hz else bd.omega
            name = f"{bd.output} / {bd.input}"
            ax_m.semilogx(x, bd.magnitude_db, label=name)
            ax_p.semilogx(x, bd.phase_deg, label=name)
        first = items[0] if items else None
        unit = f"dB re 1 {first.output_unit or '1'}/{first.input_unit or '1'}" if first else "dB"
        ax_m.set_ylabel(label("magnitude", unit))
        ax_p.set_ylabel(label("phase", "deg"))
        ax_p.set_xlabel(label("frequency f", "Hz") if hz else label("ω", "rad/s"))
        from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter
        ax_p.xaxis.set_major_formatter(FuncFormatter(lambda v, _pos: f"{v:g}"))   # 0.1, 1, 10: no mathtext
        ax_p.xaxis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))     # 2 and 5 of each decade: a third of the
        ax_p.xaxis.set_minor_formatter(NullFormatter())                # tick artists of the default 2..9
        if margins is not None:
            draw_margins(ax_m, ax_p, first, margins, hz=hz)
        if len(items) > 1:
            ax_m.legend()
        heading = title or (f"{first.output} / {first.input}" if first else "Bode")
        if margins is not None:
            heading += "\n" + str(margins)
        ax_m.set_title(heading, fontsize=9)
    if out is not None:
        from .figure_file import save_figure
        save_figure(fig, out)
    return fig
