"""``rotorlab sweep VEHICLE``: a scenario over a grid of parameters/inputs/initial states, saved to NetCDF."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Literal

import typer
from rich.table import Table

from .common import check_finite, console, err_console, handle_errors, load_model, parse_assignments, parse_float
from .output_paths import check_outputs


def parse_axis(name: str, text: str) -> list[float]:
    """One ``--grid`` axis in the command line's range syntax (:mod:`.ranges`) [SI]."""
    from .ranges import parse_range
    return parse_range(text, f"--grid {name}")


MAX_GRID_POINTS = 1_000_000


def _floats(items: list[str], option: str) -> dict[str, float]:
    return {k: parse_float(v, f"{option} {k}") for k, v in parse_assignments(items, option).items()}


@handle_errors
def sweep(
    vehicle: str = typer.Argument(..., help="Preset name or YAML/TOML vehicle file"),
    grid: list[str] = typer.Option(..., "--grid", help="Axis NAME=RANGE [SI], RANGE one of V1,V2,..., START:STOP:N "
                                                        "(N points), START:STOP:N:log, START:STOP:step=S; NAME a "
                                                        "parameter, input or initial state, or with --scenario trim a "
                                                        "trim target (airspeed, climb_rate, turn_rate, ...) "
                                                        "(repeatable; full factorial)"),
    metric: list[str] = typer.Option(..., "--metric", help="KIND:CHANNEL[:FRACTION], KIND one of final, max, min, "
                                                            "max-abs, mean, rms, amplitude, period; or trim-residual "
                                                            "(repeatable)"),
    out: Path = typer.Option(..., "--out", help="Result file (.nc); an existing one from the same sweep is resumed"),
    scenario: Literal["simulate", "trim"] = typer.Option("simulate", "--scenario", help="What runs at each point"),
    duration: float | None = typer.Option(None, "--duration", help="simulate: simulated time [s] "
                                                                             "(default: the vehicle's)"),
    dt: float | None = typer.Option(None, "--dt", help="simulate: RK4 step [s]"),
    method: Literal["rk4", "rk8", "adaptive"] = typer.Option("rk4", "--method", help="simulate: integrator"),
    output_dt: float | None = typer.Option(None, "--output-dt", help="simulate: sampling interval seen "
                                                                               "by the metrics [s]"),
    airspeed: float | None = typer.Option(None, "--airspeed", min=0.0, help="trim: airspeed [m/s] (default hover)"),
    climb_rate: float = typer.Option(0.0, "--climb-rate", help="trim: climb rate [m/s], positive up"),
    set_: list[str] = typer.Option([], "--set", help="Fixed parameter PARAM=VALUE [SI] (repeatable)"),
    input_: list[str] = typer.Option([], "--input", help="Fixed constant input NAME=VALUE [SI] (repeatable)"),
    initial: list[str] = typer.Option([], "--initial", help="simulate: initial state STATE=VALUE [SI] (repeatable)"),
    workers: int | None = typer.Option(None, "--workers", min=1, help="Processes of the local pool (default: cores)"),
    serial: bool = typer.Option(False, "--serial", help="Run every point in this process"),
    scheduler: str | None = typer.Option(None, "--scheduler", help="Dask scheduler address, e.g. tcp://host:8786"),
    chunk_size: int | None = typer.Option(None, "--chunk-size", min=1, help="Points per task (default: batches of "
                                          "up to 64 simulations per task for rk4/rk8, else 1)"),
    restart: bool = typer.Option(False, "--restart", help="Ignore an existing --out file and start over"),
    no_progress: bool = typer.Option(False, "--no-progress", help="Hide the progress bar"),
    as_json: bool = typer.Option(False, "--json", help="Machine-readable summary"),
) -> None:
    """Sweep a scenario over a grid; exit 1 if any point failed (the file is saved either way)."""
    from ..sweeps import Simulate, Trim
    from ..sweeps import sweep as run_sweep
    for value, option in ((duration, "--duration"), (dt, "--dt"), (output_dt, "--output-dt")):
        check_finite(value, option, positive=True)
    check_finite(airspeed, "--airspeed")
    check_finite(climb_rate, "--climb-rate")
    if sum((serial, workers is not None, scheduler is not None)) > 1:
        raise ValueError("give at most one of --serial, --workers and --scheduler")
    check_outputs({"--out": (out, (".nc",))}, {"the vehicle file": vehicle})
    axes = {}
    for item in grid:
        name, sep, text = item.partition("=")
        if not sep or not name.strip() or not text.strip():
            raise ValueError(f"--grid {item!r}: expected NAME=START:STOP:N or NAME=V1,V2,...")
        if name.strip() in axes:
            raise ValueError(f"--grid {name.strip()}: given twice")
        axes[name.strip()] = parse_axis(name.strip(), text.strip())
    total = 1
    for values in axes.values():
        total *= len(values)
    if total > MAX_GRID_POINTS:
        raise ValueError(f"--grid: {total:.4g} points in the full factorial grid, more than the {MAX_GRID_POINTS} "
                         f"a sweep runs; use fewer points per axis")
    params, inputs = _floats(set_, "--set"), _floats(input_, "--input")
    if scenario == "simulate":
        if airspeed is not None or climb_rate:
            raise ValueError("--airspeed and --climb-rate apply to --scenario trim")
        scen = Simulate(duration=duration, dt=dt, method=method, parameters=params, inputs=inputs,
                        initial=_floats(initial, "--initial"), output_dt=output_dt)
    elif scenario == "trim":
        if duration is not None or dt is not None or initial or output_dt is not None:
            raise ValueError("--duration, --dt, --initial and --output-dt apply to --scenario simulate")
        target = None
        if airspeed is not None or climb_rate:
            target = {"airspeed": airspeed or 0.0, "climb_rate": climb_rate}
        scen = Trim(target=target, parameters=params, inputs=inputs)
    else:
        raise ValueError(f"--scenario: expected simulate or trim, got {scenario!r}")
    model = load_model(vehicle)
    executor = "serial" if serial else scheduler
    ds = run_sweep(model, axes, scen, list(metric), executor, out=out, resume=not restart,
                   progress=not no_progress, workers=workers, chunk_size=chunk_size)
    _render(ds, out, as_json)
    if int(ds.attrs["points_failed"]) or int(ds.attrs["points_pending"]):
        raise typer.Exit(1)


def _render(ds, out: Path, as_json: bool) -> None:
    import numpy as np
    names = [n for n in ds.data_vars if n not in ("status", "error", "wall_time_s")]
    ok = ds["status"] == "ok"
    failed = np.argwhere(ds["status"].values == "failed")
    dims = list(ds["status"].dims)
    failures = [{**{d: float(ds[d].values[i]) for d, i in zip(dims, idx)}, "error": str(ds["error"].values[tuple(idx)])}
                for idx in failed[:5]]
    counts = {k: int(ds.attrs[f"points_{k}"]) for k in ("total", "ok", "failed", "pending")}
    if as_json:
        summary = {"out": str(out), "model": ds.attrs["model"], **counts,
                   "computed": int(ds.attrs["computed_last_run"]), "executor": ds.attrs["executor"],
                   "metrics": {n: {"min": _finite(ds[n].where(ok).min()), "max": _finite(ds[n].where(ok).max()),
                                   "units": ds[n].attrs.get("units", "")} for n in names},
                   "failures": failures}
        typer.echo(json.dumps(summary, indent=2))   # printed under --quiet too
        return
    console.print(f"saved {out}")
    table = Table("metric", "min", "max", "unit", title_justify="left",
                  title=f"{ds.attrs['model']}: {counts['ok']}/{counts['total']} points ok, {counts['failed']} failed "
                        f"({int(ds.attrs['computed_last_run'])} computed now, {ds.attrs['executor']})")
    for n in names:
        lo, hi = _finite(ds[n].where(ok).min()), _finite(ds[n].where(ok).max())
        table.add_row(n, "-" if lo is None else f"{lo:.6g}", "-" if hi is None else f"{hi:.6g}",
                      ds[n].attrs.get("units", ""))
    console.print(table)
    for item in failures:
        where = ", ".join(f"{d}={item[d]:g}" for d in dims)
        err_console.print(f"failed: {where}: {item['error']}")
    if counts["failed"] > len(failures):
        err_console.print(f"... and {counts['failed'] - len(failures)} more failed points (see 'error' in {out})")


def _finite(value) -> float | None:
    import numpy as np
    v = float(value)
    return v if np.isfinite(v) else None
