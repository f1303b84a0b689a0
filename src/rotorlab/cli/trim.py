"""``rotorlab trim VEHICLE``: a steady operating point (hover, climb, forward flight, turn)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from .common import check_finite, console, handle_errors, load_model, parse_assignments, parse_float
from .output_paths import check_outputs


def operating_point_from_file(model, path: Path):
    """(x0, u0, p) of ``model`` from an operating-point file (:meth:`OperatingPoint.load
    <rotorlab.analysis.trim_solver.OperatingPoint.load>` checks it)."""
    from ..analysis.trim_solver import OperatingPoint
    op = OperatingPoint.load(path, model)
    return op.x0, op.u0, op.p


@handle_errors
def trim(
    vehicle: str = typer.Argument(..., help="Preset name or YAML/TOML vehicle file"),
    airspeed: float | None = typer.Option(None, "--airspeed", min=0.0, help="Airspeed [m/s]"),
    ground_speed: float | None = typer.Option(None, "--ground-speed", min=0.0, help="Ground speed [m/s]"),
    heading: float = typer.Option(0.0, "--heading", help="Heading (track) [rad] from north"),
    climb_rate: float = typer.Option(0.0, "--climb-rate", help="Climb rate [m/s], positive up"),
    turn_rate: float = typer.Option(0.0, "--turn-rate", help="Turn rate [rad/s], positive right"),
    free_input: list[str] = typer.Option([], "--free-input", help="Input to solve for (repeatable; default: all pilot inputs)"),
    input_: list[str] = typer.Option([], "--input", help="Fixed input value NAME=VALUE [SI] (repeatable)"),
    set_: list[str] = typer.Option([], "--set", help="Parameter value PARAM=VALUE [SI] (repeatable)"),
    out: Path | None = typer.Option(None, "--out", help="Write the operating point (JSON)"),
    as_json: bool = typer.Option(False, "--json", help="Machine-readable output"),
    sweep_airspeed: str | None = typer.Option(None, "--sweep-airspeed", help="Trim at each airspeed of a range "
                                              "[m/s] (V1,V2,... or START:STOP:N), each from the last: controls, "
                                              "attitude and power against airspeed"),
    plot: Path | None = typer.Option(None, "--plot", help="With --sweep-airspeed: the figure (.png/.pdf/.svg)"),
    csv: Path | None = typer.Option(None, "--csv", help="With --sweep-airspeed: the table (.csv)"),
) -> None:
    """Trim a vehicle: solve its inputs and attitude for a steady flight condition."""
    if sweep_airspeed is not None or plot is not None or csv is not None:
        return _sweep(vehicle, sweep_airspeed, airspeed, climb_rate, heading, free_input, input_, set_, out, plot, csv,
                      as_json)
    from rich.table import Table

    from ..analysis.trim_solver import TrimTarget
    from ..analysis.trim_solver import trim as solve
    check_outputs({"--out": (out, (".json",))}, {"the vehicle file": vehicle})
    for value, option in ((airspeed, "--airspeed"), (ground_speed, "--ground-speed"), (heading, "--heading"),
                          (climb_rate, "--climb-rate"), (turn_rate, "--turn-rate")):
        check_finite(value, option)
    model = load_model(vehicle)
    params = {k: parse_float(v, f"--set {k}") for k, v in parse_assignments(set_, "--set").items()}
    fixed_u = {k: parse_float(v, f"--input {k}") for k, v in parse_assignments(input_, "--input").items()}
    u_guess = model.inputs(fixed_u or None)
    target = TrimTarget(airspeed=airspeed, ground_speed=ground_speed, heading=heading, climb_rate=climb_rate,
                        turn_rate=turn_rate)
    result = solve(model, target, free_inputs=list(free_input) or None, fixed=fixed_u or None, u_guess=u_guess,
                   p=params or None, strict=False)
    status = {"success": result.success, "message": result.message}
    if out is not None:
        result.operating_point.save(out, model, **status)
    if as_json:
        typer.echo(json.dumps({**result.operating_point.to_dict(), **status, "model": model.name}, indent=2))
    else:
        console.print(f"{model.name}: trim {'ok' if result.success else 'FAILED'} "
                      f"(max residual {result.residual_norm:.2e})")
        table = Table("unknown", "value")
        for name, value in result.values.items():
            table.add_row(name, f"{value:.6g}")
        console.print(table)
        console.print(result.message, highlight=False)
        if out is not None:
            console.print(f"saved {out}")
    if not result.success:
        raise typer.Exit(1)


def _sweep(vehicle, speeds_text, airspeed, climb_rate, heading, free_input, input_, set_, out, plot, csv,
           as_json) -> None:
    """``trim --sweep-airspeed``: :func:`rotorlab.analysis.trim_sweep.trim_sweep`, its table and figure."""
    from ..errors import SpecError
    from .output_paths import FIGURE_SUFFIXES
    from .ranges import parse_range
    if speeds_text is None:
        raise SpecError("--plot and --csv need --sweep-airspeed")
    for value, option in ((airspeed, "--airspeed"), (out, "--out")):
        if value is not None:
            raise SpecError(f"{option} and --sweep-airspeed exclude each other (the sweep sets the airspeed)")
    check_outputs({"--plot": (plot, FIGURE_SUFFIXES), "--csv": (csv, (".csv",))}, {"the vehicle file": vehicle})
    speeds = parse_range(speeds_text, "--sweep-airspeed", max_points=1000)
    check_finite(climb_rate, "--climb-rate")
    check_finite(heading, "--heading")
    from ..analysis.trim_sweep import trim_sweep
    model = load_model(vehicle)
    params = {k: parse_float(v, f"--set {k}") for k, v in parse_assignments(set_, "--set").items()}
    fixed_u = {k: parse_float(v, f"--input {k}") for k, v in parse_assignments(input_, "--input").items()}
    sweep = trim_sweep(model, speeds, climb_rate=climb_rate, heading=heading, free_inputs=list(free_input) or None,
                       fixed=fixed_u or None, u_guess=model.inputs(fixed_u or None), p=params or None)
    df = sweep.to_dataframe()
    if csv is not None:
        from ..atomic_write import atomic_open
        with atomic_open(csv, newline="") as fh:
            df.to_csv(fh, index=False, float_format="%.10g")
    if plot is not None:
        sweep.plot(out=plot)
    if as_json:
        typer.echo(df.to_json(orient="records"))
    else:
        from rich.table import Table
        # one row per quantity, one column per airspeed (a row per speed would not fit a terminal)
        table = Table(title=f"{model.name}: trim against airspeed", title_justify="left")
        table.add_column("quantity", no_wrap=True)
        for v in sweep.airspeed:
            table.add_column(f"{v:g} m/s", justify="right")
        for c in df.columns[1:]:
            if c == "residual_norm":
                continue
            table.add_row(c, *[("ok" if v else "FAILED") if c == "success" else
                               f"{(0.0 if abs(v) < 1e-12 else v):.5g}" for v in df[c]])
        console.print(table)
        for path in (csv, plot):
            if path is not None:
                console.print(f"saved {path}")
    if not sweep.success.all():
        failed = [f"{v:g}" for v, ok in zip(sweep.airspeed, sweep.success) if not ok]
        from .common import error_line
        error_line(f"no trim at {', '.join(failed)} m/s: {sweep.results[list(sweep.success).index(False)].message}")
        raise typer.Exit(1)
