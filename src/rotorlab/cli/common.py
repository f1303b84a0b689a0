"""Shared CLI plumbing: one-line errors with exit codes, option parsing, console output.

User text (file names, vehicle names, channel names, messages quoting values) is never
interpreted: both consoles print without rich markup, highlighting or emoji codes, so
``[bold]`` or ``:fire:`` in a file name prints as typed. Error lines are not wrapped (one line
per error, whatever the terminal width) and long user text is shortened.
"""

from __future__ import annotations

import functools
from pathlib import Path

import typer
from rich.console import Console

from ..errors import IntegrationError, RotorlabError

__all__ = ["bold", "console", "err_console", "state", "handle_errors", "parse_assignments", "load_model",
           "error_line", "warning_line", "report_exception", "parse_float", "EXIT_OK", "EXIT_PHYSICS", "EXIT_USAGE"]

console = Console(markup=False, emoji=False, highlight=False)  # "[rad/s]" is a unit, ":fire:" is text
err_console = Console(stderr=True, markup=False, emoji=False, highlight=False, soft_wrap=True)
state = {"debug": False, "quiet": False}

EXIT_OK, EXIT_PHYSICS, EXIT_USAGE = 0, 1, 2
_MAX_MESSAGE = 2000


def _line(prefix: str, style: str, text: str) -> None:
    from rich.text import Text
    text = str(text)
    if len(text) > _MAX_MESSAGE:
        text = text[:_MAX_MESSAGE - 1] + f"… ({len(text)} characters)"
    err_console.print(Text.assemble((prefix, style), " ", text))


def error_line(text: str) -> None:
    """``error: <text>`` on stderr (red where the terminal has colour)."""
    _line("error:", "red", text)


def warning_line(text: str) -> None:
    _line("warning:", "yellow", text)


def report_exception(err: BaseException) -> int:
    """Print one line for ``err`` and return the exit code; re-raise it under ``--debug``.

    1: a computation that failed (IntegrationError); 2: everything else (rotorlab's own errors,
    bad values or files, memory that does not fit, and the catch-all for unexpected errors)."""
    if state["debug"]:
        raise err
    if isinstance(err, IntegrationError):
        error_line(str(err))
        return EXIT_PHYSICS
    if isinstance(err, MemoryError):
        error_line("not enough memory for this run" + (f" ({err})" if str(err) else "")
                   + "; reduce the duration, the number of points or the output rate")
        return EXIT_USAGE
    if isinstance(err, RecursionError):
        error_line("input nested too deeply (recursion limit reached)")
        return EXIT_USAGE
    if isinstance(err, KeyError):
        error_line(str(err.args[0]) if err.args else "missing key")
        return EXIT_USAGE
    if isinstance(err, UnicodeDecodeError):
        error_line(f"not UTF-8 text ({err.reason} at byte {err.start})")
        return EXIT_USAGE
    if isinstance(err, OSError):
        where = f"{err.filename}: " if getattr(err, "filename", None) else ""
        error_line(f"{where}{err.strerror or err}")
        return EXIT_USAGE
    if isinstance(err, (RotorlabError, ValueError, OverflowError)):
        error_line(" ".join(str(err).split()) if "\n  " not in str(err) else str(err))
        return EXIT_USAGE
    error_line(f"unexpected {type(err).__name__}: {' '.join(str(err).split())} "
               "(rerun with --debug for the traceback, and please report it)")
    return EXIT_USAGE


def handle_errors(fn):
    """Run a command; any exception becomes one line on stderr and an exit code
    (:func:`report_exception`); tracebacks only with ``--debug``."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except (typer.Exit, typer.Abort, KeyboardInterrupt):
            raise
        except Exception as err:   # noqa: BLE001 - every error is reported, never a traceback
            raise typer.Exit(report_exception(err)) from None
    return wrapper


def one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """``warnings.showwarning`` for the command line: ``warning: <message>`` on stderr, no source
    line (the full form with ``--debug``)."""
    warning_line(" ".join(str(message).split()))


def bold(name: str, rest: str = ""):
    """``name`` in bold followed by plain ``rest``, for the markup-free ``console``."""
    from rich.text import Text
    return Text.assemble((name, "bold"), rest)


def parse_assignments(items: list[str], what: str) -> dict[str, str]:
    """``NAME=VALUE`` strings to a dict; a malformed or repeated one raises ValueError naming it."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise ValueError(f"{what} {item!r}: expected NAME=VALUE")
        if name.strip() in out:
            raise ValueError(f"{what} {name.strip()}: given twice")
        out[name.strip()] = value.strip()
    return out


def parse_float(value: str, what: str, finite: bool = True) -> float:
    """A number from the command line; NaN and infinities are refused (``finite``)."""
    try:
        number = float(value)
    except ValueError:
        raise ValueError(f"{what}: {value[:80]!r} is not a number") from None
    if finite and number != number or finite and number in (float("inf"), float("-inf")):
        raise ValueError(f"{what}: {value[:80]!r} is not a finite number")
    return number


def check_finite(value: float | None, option: str, positive: bool = False) -> float | None:
    """``value`` of a numeric option if finite (and > 0 with ``positive``); ValueError naming it."""
    if value is None:
        return None
    import math
    if not math.isfinite(value):
        raise ValueError(f"{option}: {value!r} is not a finite number")
    if positive and not value > 0:
        raise ValueError(f"{option}: must be greater than 0, got {value:g}")
    return value


def load_model(vehicle: str, formulation: str | None = None):
    from .. import load
    return load(vehicle, formulation=formulation)


def exists(path: str) -> Path:
    p = Path(path)
    if not p.exists():
        raise ValueError(f"{path}: no such file")
    return p
