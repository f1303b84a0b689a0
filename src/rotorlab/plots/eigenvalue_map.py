r"""The s-plane: eigenvalues with lines of constant damping ratio and circles of constant natural frequency.

For λ = −ζω_n ± iω_n√(1 − ζ²) the angle θ between λ and the negative real axis satisfies
cos θ = ζ, so the eigenvalues of damping ratio ζ lie on the two rays from the origin at ±θ from the
negative real axis; those of natural frequency ω_n = |λ| on the circle of radius ω_n. Axes: Re λ
[1/s] and Im λ [rad/s].
"""

from __future__ import annotations

import math

import numpy as np

from .style import figure, label, style

__all__ = ["plot_eigenvalue_map", "draw_s_plane_grid", "DAMPING_RATIOS"]

#: damping ratios of the grid lines
DAMPING_RATIOS = (0.1, 0.2, 0.3, 0.5, 0.7, 0.9)


def _nice_radii(limit: float, n: int = 4) -> list[float]:
    """About ``n`` round radii (1, 2, 5 × 10^k) up to ``limit``."""
    if not limit > 0 or not math.isfinite(limit):
        return []
    step = limit / n
    mag = 10 ** math.floor(math.log10(step))
    step = next(m * mag for m in (1, 2, 5, 10) if m * mag >= step)
    return [k * step for k in range(1, int(limit / step) + 1)]


def draw_s_plane_grid(ax, radius: float, *, damping=DAMPING_RATIOS, frequencies=None) -> None:
    """Constant-ζ rays (ζ = cos θ, θ from the negative real axis) out to ``radius`` and constant-ω_n
    half circles in the left half-plane, labelled; the axes through the origin. Lines carry gids
    ``damping=<ζ>`` and ``wn=<ω_n>``."""
    kw = {"color": "0.55", "lw": 0.6, "ls": "--", "zorder": 0}
    for z in damping:
        theta = math.acos(z)
        x, y = -radius * math.cos(theta), radius * math.sin(theta)
        ax.plot([0.0, x], [0.0, y], gid=f"damping={z:g}", **kw)
        ax.plot([0.0, x], [0.0, -y], gid=f"damping={z:g}", **kw)
        ax.annotate(f"ζ={z:g}", (0.92 * x, 0.92 * y), fontsize=6.5, color="0.4", ha="center", va="bottom")
    a = np.linspace(0.5 * math.pi, 1.5 * math.pi, 91)
    for w in (frequencies if frequencies is not None else _nice_radii(radius)):
        ax.plot(w * np.cos(a), w * np.sin(a), gid=f"wn={w:g}", **{**kw, "ls": ":"})
        ax.annotate(f"{w:g} rad/s", (-w, 0.0), fontsize=6.5, color="0.4", ha="right", va="bottom")
    ax.axhline(0.0, color="k", lw=0.6, zorder=0)
    ax.axvline(0.0, color="k", lw=0.6, zorder=0)


def _eigenvalues(data) -> np.ndarray:
    if hasattr(data, "eigenvalues"):
        ev = data.eigenvalues
        return np.asarray(ev() if callable(ev) else ev, dtype=complex).reshape(-1)
    return np.asarray(data, dtype=complex).reshape(-1)


def _panel(ax, lam: np.ndarray, radius: float, title: str, damping, frequencies) -> None:
    shown = lam[np.abs(lam) <= radius * 1.0001]
    draw_s_plane_grid(ax, radius, damping=damping, frequencies=frequencies)
    stable = shown.real < 0
    ax.plot(shown[stable].real, shown[stable].imag, "x", ms=7, mew=1.6, color="C0", label="stable", gid="eigenvalues")
    ax.plot(shown[~stable].real, shown[~stable].imag, "x", ms=7, mew=1.6, color="C3", label="unstable or neutral",
            gid="eigenvalues")
    re_max = max(float(np.max(shown.real, initial=0.0)), 0.0)
    ax.set_xlim(-1.08 * radius, max(0.15 * radius, 1.15 * re_max))
    ax.set_ylim(-1.08 * radius, 1.08 * radius)
    ax.set_xlabel(label("Re λ", "1/s"))
    ax.set_ylabel(label("Im λ", "rad/s"))
    ax.set_title(title)
    if len(shown):
        ax.legend(loc="lower left")


def plot_eigenvalue_map(data, *, out=None, title: str | None = None, zoom: bool | float = True,
                        damping=DAMPING_RATIOS, frequencies=None):
    """Eigenvalues on the s-plane with damping-ratio lines and natural-frequency circles.

    Parameters
    ----------
    data : ModeTable, LinearModel or array of complex
    zoom : bool or float
        True: when the eigenvalues span more than a decade, a second panel shows those within
        1.5 × the median non-zero |λ| (the flight-dynamics modes beside fast rotor modes); a number:
        that radius [rad/s]; False: one panel.
    out : path, optional
        Save the figure there (PNG, PDF, SVG by suffix).

    Returns
    -------
    matplotlib.figure.Figure
    """
    lam = _eigenvalues(data)
    mags = np.abs(lam)
    full = 1.1 * float(np.max(mags, initial=0.0)) or 1.0
    nonzero = mags[mags > 1e-9 * full]
    small = None
    if zoom is True and nonzero.size and nonzero.max() > 10 * nonzero.min():
        small = 1.5 * float(np.median(nonzero))
        small = small if small < 0.5 * full else None
    elif zoom not in (True, False) and float(zoom) > 0:
        small = float(zoom)
    heading = title or "eigenvalues"
    fig, axes = figure((11.0, 4.8) if small else (6.0, 4.8), nrows=1, ncols=2 if small else 1, squeeze=False)
    with style():
        _panel(axes[0, 0], lam, full, heading, damping, frequencies)
        if small:
            _panel(axes[0, 1], lam, small, f"{heading}: |λ| ≤ {small:.3g} rad/s", damping, None)
    if out is not None:
        from .figure_file import save_figure
        save_figure(fig, out)
    return fig
