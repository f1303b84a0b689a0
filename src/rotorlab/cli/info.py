"""``rotorlab info VEHICLE``: states, inputs, parameters with units, degrees of freedom."""

from __future__ import annotations

import json

import typer
from rich.table import Table

from .common import bold, console, handle_errors, load_model


def model_info(model) -> dict:
    """A JSON-friendly description of a model's dimensions and channels."""
    spec = model.spec
    return {
        "name": model.name,
        "description": " ".join(spec.description.split()),
        "spec_hash": model.spec_hash,
        "bodies": model.body_names,
        "degrees_of_freedom": model.nv,
        "nq": model.nq, "nv": model.nv, "nz": model.nz, "nx": model.nx, "nu": model.nu, "np": model.np,
        "states": [{"name": n, "unit": u} for n, u in zip(model.state_names, model.state_units)],
        "inputs": [{"name": i.name, "unit": i.unit, "default": i.default, "description": i.description}
                   for i in spec.inputs],
        "parameters": [{"name": p.name, "unit": p.unit, "value": p.value, "description": p.description}
                       for p in spec.parameters],
        "outputs": [{"name": n, "unit": u} for n, u in zip(model.output_names, model.output_units)],
        "build_time_s": model.build_time,
    }


@handle_errors
def info(vehicle: str = typer.Argument(..., help="Preset name or YAML/TOML vehicle file"),
         as_json: bool = typer.Option(False, "--json", help="Machine-readable output")) -> None:
    """Describe a vehicle: bodies, degrees of freedom, states, inputs and parameters with units."""
    model = load_model(vehicle)
    data = model_info(model)
    if as_json:
        typer.echo(json.dumps(data, indent=2))
        return
    console.print(bold(model.name, f"  {_count(len(model.body_names), 'body', 'bodies')}, "
                  f"{_count(model.nv, 'degree', 'degrees')} of freedom, "
                  f"nx = {model.nx} (nq = {model.nq}, nv = {model.nv}, nz = {model.nz}), nu = {model.nu}, np = {model.np}"))
    if data["description"]:
        console.print(data["description"], highlight=False)
    for title, rows, cols in (
        ("states", data["states"], ("name", "unit")),
        ("inputs", data["inputs"], ("name", "unit", "default", "description")),
        ("parameters", data["parameters"], ("name", "unit", "value", "description")),
    ):
        if not rows:
            continue
        table = Table(*cols, title=title, title_justify="left")
        for r in rows:
            table.add_row(*[str(r[c]) for c in cols])
        console.print(table)


def _count(n: int, one: str, many: str) -> str:
    return f"{n} {one if n == 1 else many}"
