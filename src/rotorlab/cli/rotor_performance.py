"""``rotorlab rotor-performance ROTOR``: CT, CP and figure of merit against collective."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from .common import check_finite, console, handle_errors
from .output_paths import FIGURE_SUFFIXES, check_outputs


def parse_range_deg(text: str):
    """A collective range in degrees in the command line's one range syntax (:mod:`.ranges`) -> radians."""
    import numpy as np

    from .ranges import parse_range
    return np.radians(parse_range(text, "--collective-deg", max_points=MAX_COLLECTIVE_POINTS))


MAX_COLLECTIVE_POINTS = 10_000   # a BEMT solve per point: 10,000 take about a minute


@handle_errors
def rotor_performance(
    rotor_file: str = typer.Argument(..., help="Rotor file (.yaml/.toml) or a shipped rotor name"),
    collective: str = typer.Option("0:12:13", "--collective-deg", help="Collective pitch [deg]: V, V1,V2,..., "
                                   "START:STOP:N (N points) or START:STOP:step=S"),
    rpm: float | None = typer.Option(None, "--rpm", min=0.0, help="Rotor speed [rpm] (default: the file's)"),
    coaxial: bool = typer.Option(False, "--coaxial", help="Torque-balanced coaxial pair (needs a 'coaxial' section)"),
    annuli: int = typer.Option(50, "--annuli", min=4, help="Number of BEMT annuli"),
    out: Path | None = typer.Option(None, "--out", help="CSV file for the table"),
    plot: Path | None = typer.Option(None, "--plot", help="Plot of CT-CP and FM-CT (.png/.pdf/.svg)"),
    as_json: bool = typer.Option(False, "--json", help="Machine-readable output"),
) -> None:
    """Hover performance by BEMT: thrust and power coefficients and figure of merit."""
    import numpy as np

    check_finite(rpm, "--rpm", positive=True)
    from ..analysis.hover_performance import rotor_performance as compute
    from ..spec.rotor_io import load_rotor_file
    check_outputs({"--out": (out, (".csv",)), "--plot": (plot, FIGURE_SUFFIXES)}, {"the rotor file": rotor_file})
    spec = load_rotor_file(rotor_file)
    res = compute(spec, parse_range_deg(collective), coaxial=coaxial, n_annuli=annuli, rotor_speed_rpm=rpm)
    columns = ["collective_deg", "CT", "CP", "FM"] + (["collective_lower_deg", "FM_coax", "CT_upper", "CT_lower"] if coaxial else []) \
        + ["thrust_N", "power_W", "torque_Nm"] + (["torque_imbalance_Nm"] if coaxial else [])
    table_data = {
        "collective_deg": np.degrees(res["collective"]), "CT": res["CT"], "CP": res["CP"], "FM": res["FM"],
        "thrust_N": res["thrust"], "power_W": res["power"], "torque_Nm": res["torque"],
    }
    if coaxial:
        table_data.update({"collective_lower_deg": np.degrees(res["collective_lower"]), "FM_coax": res["FM_coax"],
                           "CT_upper": res["CT_upper"], "CT_lower": res["CT_lower"],
                           "torque_imbalance_Nm": res["torque_imbalance"]})
    if out is not None:
        import pandas as pd

        from ..atomic_write import atomic_open, write_text
        from ..sim.result import sidecar
        with atomic_open(out) as fh:      # a plain table; the settings beside it
            pd.DataFrame({c: table_data[c] for c in columns}).to_csv(fh, index=False, float_format="%.8g")
        write_text(sidecar(out), json.dumps({"command": "rotorlab rotor-performance", "rotor": spec.name,
                                             "rpm": spec.rotor_speed_rpm if rpm is None else rpm, "coaxial": coaxial,
                                             "annuli": annuli, "density_kg_m3": spec.density}, indent=1))
    if plot is not None:
        res.plot(plot, title=spec.name)
    if as_json:
        typer.echo(json.dumps({c: np.asarray(table_data[c]).tolist() for c in columns}))
        return
    console.print(_console_table(table_data, coaxial, f"{spec.name}: BEMT hover performance"))
    for path in (out, plot):
        if path is not None:
            console.print(f"saved {path}")


def _console_table(data: dict, coaxial: bool, title: str):
    """The sweep as a table that fits 80 columns without hiding digits: angles to 0.001 deg,
    coefficients to four significant figures, loads to 0.1 N, W, N m (the CSV and --json keep
    eight significant figures)."""
    import numpy as np
    from rich import box
    from rich.table import Table
    n = len(data["CT"])
    angle, coeff, ratio, dimensional = "{:.3f}".format, "{:.4g}".format, "{:.4f}".format, "{:.1f}".format
    if coaxial:
        share = np.divide(data["CT_lower"], data["CT"], out=np.full(n, np.nan), where=np.asarray(data["CT"]) != 0)
        cols = [("θ₀ [°]", data["collective_deg"], angle), ("θ₀ lower [°]", data["collective_lower_deg"], angle),
                ("C_T", data["CT"], coeff), ("C_P", data["CP"], coeff), ("FM", data["FM"], ratio),
                ("FM_coax", data["FM_coax"], ratio), ("T_lower/T", share, ratio)]
    else:
        cols = [("θ₀ [°]", data["collective_deg"], angle), ("C_T", data["CT"], coeff), ("C_P", data["CP"], coeff),
                ("FM", data["FM"], ratio), ("T [N]", data["thrust_N"], dimensional),
                ("P [W]", data["power_W"], dimensional), ("Q [N m]", data["torque_Nm"], dimensional)]
    table = Table(title=title, title_justify="left", box=box.SIMPLE_HEAD)
    for header, _values, _fmt in cols:
        table.add_column(header, justify="right", overflow="fold")
    for k in range(n):
        table.add_row(*[fmt(float(values[k])) for _h, values, fmt in cols])
    return table
