"""``rotorlab report VEHICLE``: one self-contained HTML page about a vehicle (description, trim, modes,
controllability, frequency responses, a short simulation and its animation)."""

from __future__ import annotations

from pathlib import Path

import typer

from .common import check_finite, console, handle_errors, state


@handle_errors
def report(
    vehicle: str = typer.Argument(..., help="Preset name or vehicle file"),
    at: Path | None = typer.Option(None, "--at", dir_okay=False, help="Operating point JSON (rotorlab trim --out) "
                                   "instead of the hover trim"),
    scenario: Path | None = typer.Option(None, "--scenario", dir_okay=False, help="Closed-loop scenario file "
                                         "(rotorlab fly) to simulate instead of an open-loop input doublet"),
    out: Path = typer.Option(Path("report.html"), "--out", help="The HTML page (.html)"),
    duration: float | None = typer.Option(None, "--duration", help="Simulated time [s] > 0 (default 2 s, or the "
                                          "scenario's)"),
    pairs: int = typer.Option(4, "--pairs", min=0, help="Bode plots of at most this many input-output pairs"),
    no_compile: bool = typer.Option(False, "--no-compile", help="Simulate with the CasADi VM instead of "
                                    "gcc-compiled code"),
) -> None:
    """Write an HTML report of a vehicle: a picture, bodies, joints, parameters with their sources, loads,
    the trim, modes and eigenvalue map, controllability, Bode plots and a short simulation with its
    animation. Self-contained (no network); written atomically."""
    from ..errors import SpecError
    from ..studies.vehicle_report import REPORT_STEPS, build_report
    from .output_paths import check_outputs
    check_outputs({"--out": (out, (".html",))}, {"the vehicle file": vehicle, "--at": at, "--scenario": scenario})
    check_finite(duration, "--duration", positive=True)
    for option, path in (("--at", at), ("--scenario", scenario)):
        if path is not None and not path.is_file():
            raise SpecError(f"{option} {path}: no such file")
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
    steps = [*REPORT_STEPS, "page"]
    with Progress(TextColumn("{task.description:<24}"), BarColumn(), TimeElapsedColumn(), console=console,
                  transient=True, disable=state["quiet"] or not console.is_terminal) as bar:
        task = bar.add_task("report", total=len(steps))

        def advance(name: str) -> None:
            done = steps.index(name)
            bar.update(task, completed=done, description=name)
        result = build_report(vehicle, at=at, scenario=scenario, duration=duration,
                              compiled=False if no_compile else None, pairs=pairs, progress=advance)
        advance("page")
        path = result.write_html(out)
        bar.update(task, completed=len(steps))
    console.print(f"saved {path} ({path.stat().st_size / 1e6:.2f} MB; {result.model.name} at the {result.how})")
