"""Flight-record plots: body rates (p, q, r) above attitude (roll, pitch, yaw) against time.

The layout of seed 000's Fig. 11 (flight data of the intermeshing quadrotor: angular velocity in the
top panel, attitude in the bottom one), for any result of a model with a free joint. Several runs
(e.g. a gust flown with and without rate feedback) are overlaid: one colour per axis, one line style
per run.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Union

import numpy as np

__all__ = ["plot_flight_record", "free_joint_of"]

_AXES = (("wx", "roll", "p", "roll"), ("wy", "pitch", "q", "pitch"), ("wz", "yaw", "r", "yaw"))
_COLOURS = ("tab:blue", "tab:orange", "tab:green")
_STYLES = ("-", "--", ":", "-.")


def free_joint_of(result) -> str:
    """Name of the first free joint recorded in ``result`` (channels ``<j>.wx`` … and ``<j>.roll`` …)."""
    for name in result.channels:
        if name.endswith(".wx"):
            joint = name[:-3]
            if all(f"{joint}.{c}" in result for c in ("wy", "wz", "roll", "pitch", "yaw")):
                return joint
    raise KeyError(f"result has no free joint (channels <joint>.wx/.wy/.wz/.roll/.pitch/.yaw); "
                   f"channels: {', '.join(result.channels)}")


def plot_flight_record(results, *, joint: str | None = None, labels: Sequence[str] | None = None,
                       degrees: bool = True, out: Union[str, Path, None] = None, title: str | None = None):
    """Angular rates p, q, r (top) and attitude roll, pitch, yaw (bottom) of a free joint against time.

    Parameters
    ----------
    results : Result, sequence of Results, or mapping label -> Result
        Runs to overlay (same axis colours, one line style per run).
    joint : str, optional
        The free joint (default: the first one found in the first result).
    labels : list of str, optional
        Legend names of the runs (default: the mapping keys, else the model names).
    degrees : bool
        Plot in deg/s and deg (display only; the results stay SI), else rad/s and rad.
    out : path, optional
        Save the figure there (PNG, PDF or SVG by suffix).
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    from .figure_file import save_figure
    from .style import figure, label, style

    if isinstance(results, Mapping):
        labels = list(results) if labels is None else list(labels)
        runs = list(results.values())
    elif isinstance(results, Sequence):
        runs = list(results)
    else:
        runs = [results]
    if not runs:
        raise ValueError("plot_flight_record: no results given")
    if labels is None:
        labels = [str(r.metadata.get("model", f"run {k + 1}")) for k, r in enumerate(runs)]
    if len(labels) != len(runs):
        raise ValueError(f"{len(labels)} labels for {len(runs)} results")
    joint = joint or free_joint_of(runs[0])
    scale = 180.0 / np.pi if degrees else 1.0
    fig, (ax_rate, ax_att) = figure((8.0, 6.0), nrows=2, ncols=1, sharex=True)
    with style():
        for k, (res, name) in enumerate(zip(runs, labels)):
            line = _STYLES[k % len(_STYLES)]
            suffix = f" ({name})" if len(runs) > 1 else ""
            for colour, (rate, angle, rname, aname) in zip(_COLOURS, _AXES):
                ax_rate.plot(res.time, scale * np.asarray(res[f"{joint}.{rate}"]), line, color=colour, lw=1.2,
                             label=f"{rname}{suffix}")
                values = np.asarray(res[f"{joint}.{angle}"], dtype=float)
                if angle == "yaw":
                    values = np.unwrap(values)
                ax_att.plot(res.time, scale * values, line, color=colour, lw=1.2, label=f"{aname}{suffix}")
        unit_rate, unit_angle = ("deg/s", "deg") if degrees else ("rad/s", "rad")
        ax_rate.set_ylabel(label("angular rate", unit_rate))
        ax_att.set_ylabel(label("attitude", unit_angle))
        ax_att.set_xlabel(label("time", "s"))
        for ax in (ax_rate, ax_att):
            ax.legend(ncol=3 if len(runs) == 1 else 2, loc="best")
        failed = [lab for res, lab in zip(runs, labels) if not res.success]
        status = f"  (stopped early: {', '.join(failed)})" if failed else ""
        fig.suptitle((title or f"{runs[0].metadata.get('model', '')}: flight record ({joint})") + status)
    return save_figure(fig, out)
