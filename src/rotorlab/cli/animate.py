"""``rotorlab animate RESULT``: a 3-D animation (HTML page, GIF or MP4) of a saved result."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

import typer

from .common import check_finite, console, handle_errors


@handle_errors
def animate(
    result_file: Path = typer.Argument(..., help="Result file (.nc or .csv) written by 'rotorlab simulate'"),
    out: Path = typer.Option(..., "--out", help="Animation file: .html (self-contained, interactive), .gif or .mp4 (needs rotorlab[video])"),
    vehicle: str | None = typer.Option(None, "--vehicle",
                                       help="Preset or vehicle file that wrote the result (default: the result's model)"),
    speed: float = typer.Option(1.0, "--speed", help="Playback speed, multiple of real time (> 0)"),
    fps: float = typer.Option(25.0, "--fps", help="Frames per second of playback (> 0); the result is decimated to it"),
    camera: Literal["follow", "fixed"] = typer.Option("follow", "--camera", help="follow: the camera tracks the vehicle; fixed: the whole path"),
) -> None:
    """Animate the bodies of a saved result in 3-D, with the flight path's trail, a clock and the world axes."""
    from ..errors import SpecError
    from ..plots.animation import SUFFIXES, animate_result
    from ..sim.result import Result
    from .common import load_model
    from .output_paths import check_outputs
    check_outputs({"--out": (out, tuple(SUFFIXES))}, {"result file": result_file, "--vehicle": vehicle})
    if camera not in ("follow", "fixed"):
        raise SpecError(f"--camera {camera!r}: use follow or fixed")
    check_finite(speed, "--speed", positive=True)
    check_finite(fps, "--fps", positive=True)
    if out.suffix.lower() == ".mp4":
        from ..plots.animation import ffmpeg_executable
        ffmpeg_executable()                 # a missing encoder is said before any work
    if not result_file.exists():
        raise SpecError(f"{result_file}: no such result file")
    try:
        result = Result.load(result_file)
    except SpecError:
        raise
    except Exception as err:     # a corrupt or foreign file: netCDF/HDF5/JSON/pandas errors
        first = str(err).strip().splitlines()[0] if str(err).strip() else type(err).__name__
        raise SpecError(f"{result_file}: not a readable rotorlab result ({first})") from None
    name = vehicle or result.metadata.get("model")
    if not name:
        raise SpecError(f"{result_file}: the result names no model; give the vehicle with --vehicle")
    model = load_model(name)
    path = animate_result(model, result, out, speed=speed, fps=fps, camera=camera)
    console.print(f"saved {path} ({path.stat().st_size / 1e3:.0f} kB)")
