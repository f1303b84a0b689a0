"""Shared CLI plumbing: one-line errors with exit codes, option parsing, console output."""

from __future__ import annotations

import functools
from pathlib import Path

import typer
from rich.console import Console

from ..errors import IntegrationError, RotorlabError

__all__ = ["bold", "console", "err_console", "state", "handle_errors", "parse_assignments", "load_model"]

console = Console(markup=False)  # unit brackets such as "[rad/s]" are text, not style tags
err_console = Console(stderr=True)
state = {"debug": False}

EXIT_OK, EXIT_PHYSICS, EXIT_USAGE = 0, 1, 2


def handle_errors(fn):
    """User errors: one line on stderr, exit 2; integration/physics failures: exit 1.
    Tracebacks only with ``--debug``."""
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        try:
            return fn(*args, **kwargs)
        except typer.Exit:
            raise
        except IntegrationError as err:
            if state["debug"]:
                raise
            err_console.print("[red]error:[/red] " + _escape(str(err)), highlight=False)
            raise typer.Exit(EXIT_PHYSICS) from None
        except (RotorlabError, KeyError, ValueError, OSError) as err:
            if state["debug"]:
                raise
            text = str(err).strip("'\"") if isinstance(err, KeyError) else str(err)
            err_console.print("[red]error:[/red] " + _escape(text), highlight=False)
            raise typer.Exit(EXIT_USAGE) from None
    return wrapper


def one_line_warning(message, category, filename, lineno, file=None, line=None) -> None:
    """``warnings.showwarning`` for the command line: ``warning: <message>`` on stderr, no source
    line (the full form with ``--debug``)."""
    err_console.print("[yellow]warning:[/yellow] " + _escape(str(message)), highlight=False)


def bold(name: str, rest: str = ""):
    """``name`` in bold followed by plain ``rest``, for the markup-free ``console``."""
    from rich.text import Text
    return Text.assemble((name, "bold"), rest)


def _escape(text: str) -> str:
    from rich.markup import escape
    return escape(text)


def parse_assignments(items: list[str], what: str) -> dict[str, str]:
    """``NAME=VALUE`` strings to a dict; a malformed one raises ValueError naming it."""
    out = {}
    for item in items or []:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise ValueError(f"{what} {item!r}: expected NAME=VALUE")
        out[name.strip()] = value.strip()
    return out


def parse_float(value: str, what: str) -> float:
    try:
        return float(value)
    except ValueError:
        raise ValueError(f"{what}: {value!r} is not a number") from None


def load_model(vehicle: str):
    from .. import load
    return load(vehicle)


def exists(path: str) -> Path:
    p = Path(path)
    if not p.exists():
        raise ValueError(f"{path}: no such file")
    return p


