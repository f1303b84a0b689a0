"""The ``rotorlab`` command line (typer). Thin: parse, call one library function, render.

Conventions: ``-h``/``--help`` on every command, ``rotorlab --version``, ``python -m rotorlab``,
shell completion (``--install-completion``), ``--quiet`` and ``--debug`` anywhere on the line.
Exit codes: 0 success, 1 a computation that failed (divergence, no trim, failed sweep points),
2 a usage error (bad option, file, field or value: one line on stderr), 130 interrupted.
Heavy libraries (numpy, casadi, sympy, matplotlib) are imported by the command that needs them,
so ``rotorlab --help`` starts quickly.
"""

from __future__ import annotations

import sys
import warnings

import typer

from .animate import animate
from .campbell import campbell
from .common import EXIT_USAGE, error_line, one_line_warning, report_exception, state
from .compare import compare
from .compile_notice import announce_compiles
from .equations import equations
from .fly import fly
from .identify import identify
from .info import info
from .joint_study import joint_study
from .linear import bode_cmd, controllability_cmd, derivatives_cmd, linearize_cmd, modes_cmd
from .plot import plot
from .presets import presets
from .report import report
from .rotor_performance import rotor_performance
from .simulate import simulate
from .sweep import sweep
from .trim import trim

__all__ = ["app", "main", "run"]

app = typer.Typer(add_completion=True, no_args_is_help=True, pretty_exceptions_enable=False,
                  rich_markup_mode=None,    # help text is plain: "[m/s]" is a unit, not a style tag
                  context_settings={"help_option_names": ["-h", "--help"]},
                  help="rotorlab: rotorcraft multibody models, simulation and analysis. "
                       "Global options --quiet and --debug may be given anywhere on the line.")


def _version(value: bool) -> None:
    if value:
        from ..provenance import __version__
        typer.echo(f"rotorlab {__version__}")
        raise typer.Exit(0)


@app.callback()
def _main(debug: bool = typer.Option(False, "--debug", help="Show tracebacks on errors (accepted anywhere)"),
          quiet: bool = typer.Option(False, "--quiet", "-q", help="Print only errors and --json output "
                                                                   "(accepted anywhere)"),
          version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="Print the version and exit")) -> None:
    state["debug"] = state["debug"] or debug
    state["quiet"] = state["quiet"] or quiet
    _configure()


def _configure() -> None:
    from .common import console
    console.quiet = state["quiet"]
    announce_compiles(not state["quiet"])
    if not state["debug"]:
        warnings.showwarning = one_line_warning


app.command("presets")(presets)
app.command("info")(info)
app.command("simulate")(simulate)
app.command("plot")(plot)
app.command("rotor-performance")(rotor_performance)
app.command("trim")(trim)
app.command("linearize")(linearize_cmd)
app.command("modes")(modes_cmd)
app.command("derivatives")(derivatives_cmd)
app.command("controllability")(controllability_cmd)
app.command("bode")(bode_cmd)
app.command("sweep")(sweep)
app.command("equations")(equations)
app.command("joint-study")(joint_study)
app.command("compare")(compare)
app.command("fly")(fly)
app.command("identify")(identify)
app.command("animate")(animate)
app.command("campbell")(campbell)
app.command("report")(report)

_GLOBAL = {"--debug": "debug", "--quiet": "quiet", "-q": "quiet"}

# what the help shows for an option's value (instead of Python types such as <list[str]>)
_METAVARS = {"--set": "PARAM=VALUE", "--input": "NAME=VALUE", "--initial": "STATE=VALUE", "--grid": "NAME=RANGE",
             "--metric": "KIND:CHANNEL", "--channel": "CHANNEL", "--free-input": "INPUT", "--sensor": "CHANNEL",
             "--output": "CHANNEL", "--channels": "CHANNELS", "--collective-deg": "RANGE", "--d": "RANGE",
             "--frequencies": "RANGE", "--frequencies-hz": "RANGE", "--label": "TEXT", "--scheduler": "ADDRESS",
             "--joint": "JOINT"}


def _plain_metavars(command) -> None:
    """Give options and arguments conventional metavars (FILE, NUMBER, NAME=VALUE, ...) instead of
    Python types such as <list[str]>; choices keep their <a|b|c> list."""
    import typing
    from pathlib import Path
    for sub in getattr(command, "commands", {}).values():
        _plain_metavars(sub)
    for param in getattr(command, "params", []):
        if getattr(param, "metavar", None) or getattr(param, "is_flag", False):
            continue
        if getattr(param, "param_type_name", "") == "argument":
            param.metavar = param.name.upper()
            continue
        name = next((o for o in param.opts if o.startswith("--")), "")
        ann = getattr(getattr(param, "type_descriptor", None), "annotation", None)
        args = [a for a in typing.get_args(ann) if a is not type(None)]
        if typing.get_origin(ann) in (typing.Union, __import__("types").UnionType) and len(args) == 1:
            ann = args[0]
        if typing.get_origin(ann) is list:
            ann = (typing.get_args(ann) or (str,))[0]
        if name in _METAVARS:
            param.metavar = _METAVARS[name]
        elif typing.get_origin(ann) is typing.Literal:
            continue
        elif ann is Path:
            param.metavar = "FILE"
        elif ann is float:
            param.metavar = "NUMBER"
        elif ann is int:
            param.metavar = "INTEGER"
        elif ann is str:
            param.metavar = "TEXT"


_COMMAND = None


def _command():
    """The click command of ``app`` (built once per process), with plain metavars."""
    global _COMMAND
    if _COMMAND is None:
        _COMMAND = typer.main.get_command(app)
        _plain_metavars(_COMMAND)
    return _COMMAND


def split_global_flags(args: list[str]) -> tuple[list[str], dict[str, bool]]:
    """Remove ``--debug`` and ``--quiet``/``-q`` from anywhere before a ``--``; return the rest
    and the flags found."""
    flags = {"debug": False, "quiet": False}
    rest: list[str] = []
    for k, a in enumerate(args):
        if a == "--":
            rest += args[k:]
            break
        if a in _GLOBAL:
            flags[_GLOBAL[a]] = True
        else:
            rest.append(a)
    return rest, flags


def run(argv: list[str] | None = None) -> int:
    """Run the command line on ``argv`` (default ``sys.argv[1:]``); return the exit code.
    Nothing escapes as a traceback unless ``--debug`` is given."""
    args, flags = split_global_flags(list(sys.argv[1:] if argv is None else argv))
    state.update(flags)
    _configure()
    try:
        code = _command().main(args=args, prog_name="rotorlab", standalone_mode=False)
        return code if isinstance(code, int) else 0
    except typer.Exit as err:
        return err.exit_code
    except (KeyboardInterrupt, typer.Abort):
        error_line("interrupted")
        return 130
    except typer.TyperException as err:            # click usage errors: bad option, value, command
        if state["debug"]:
            raise
        return _usage_error(err, args)
    except BaseException as err:   # noqa: BLE001 - the catch-all: one line, the traceback with --debug
        if isinstance(err, SystemExit):
            return err.code if isinstance(err.code, int) else (0 if err.code is None else 1)
        return report_exception(err)
    finally:
        state.update({"debug": False, "quiet": False})
        from .common import console
        console.quiet = False


def _usage_error(err, args: list[str]) -> int:
    message = err.format_message() if hasattr(err, "format_message") else str(err)
    message = " ".join(message.replace("Value error, ", "").split())
    ctx = getattr(err, "ctx", None)
    where = ctx.command_path if ctx is not None and getattr(ctx, "command_path", None) else "rotorlab"
    error_line(f"{message} (see '{where} --help')")
    return EXIT_USAGE


def main() -> None:
    sys.exit(run())


if __name__ == "__main__":
    main()
