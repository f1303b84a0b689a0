"""``rotorlab presets``: list the shipped vehicles."""

from __future__ import annotations

import json

import typer
from rich.table import Table

from .common import console, handle_errors


@handle_errors
def presets(as_json: bool = typer.Option(False, "--json", help="Machine-readable output")) -> None:
    """List the preset vehicles shipped with rotorlab."""
    from ..vehicles import load_preset, preset_names
    rows = []
    for name in preset_names():
        spec = load_preset(name)
        rows.append({"name": name, "bodies": len(spec.bodies), "joints": len(spec.joints),
                     "description": " ".join(spec.description.split())})
    if as_json:
        typer.echo(json.dumps(rows, indent=2))
        return
    table = Table("preset", "bodies", "joints", "description")
    for r in rows:
        table.add_row(r["name"], str(r["bodies"]), str(r["joints"]), shorten(r["description"]))
    console.print(table)
    console.print("full descriptions: rotorlab info NAME, or --json")


def shorten(text: str, width: int = 100) -> str:
    """``text`` cut at the last word boundary within ``width`` characters, marked with an ellipsis."""
    if len(text) <= width:
        return text
    return text[:width - 1].rsplit(" ", 1)[0].rstrip(",;:(") + " …"
