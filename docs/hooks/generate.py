"""mkdocs hooks of the rotorlab site: pages generated from the code at build time, and the nav.

Generated (never written to docs/, never hand-edited):

* ``reference/cli.md``: every command of ``rotorlab.cli.app`` with its usage, help text, arguments and
  options, walked from typer's click command tree (so a new command or option appears by itself);
* ``reference/vehicle-fields.md``: one field table per model of the vehicle description, from the
  pydantic models' JSON schema (``VehicleSpec`` and every registered load type);
* ``reference/api/*.md``: one mkdocstrings page per package (only when the ``mkdocstrings`` plugin is
  configured: ``make docs`` has it, the quick build of tests/test_docs_site.py does not).

Nav: mkdocs.yml lists the pages by section. A docs/**/*.md page that mkdocs.yml does not list is added
under "More" (with a line in the build log), so a new page never breaks the build and is never
unreachable; move it into its section in mkdocs.yml.
"""

from __future__ import annotations

import functools
import logging
import re
from pathlib import Path

log = logging.getLogger("mkdocs.hooks.rotorlab")

API_PACKAGES = {
    "rotorlab": "Top level: rotorlab.load",
    "rotorlab.model": "Model",
    "rotorlab.spec": "Vehicle descriptions (spec)",
    "rotorlab.mbd": "Multibody engine (mbd)",
    "rotorlab.aero": "Aerodynamics (aero)",
    "rotorlab.sim": "Simulation and results (sim)",
    "rotorlab.analysis": "Linear analysis (analysis)",
    "rotorlab.control": "Control (control)",
    "rotorlab.estimation": "Estimation (estimation)",
    "rotorlab.ident": "Identification (ident)",
    "rotorlab.sweeps": "Sweeps (sweeps)",
    "rotorlab.rl": "Reinforcement learning (rl)",
    "rotorlab.studies": "Seed studies (studies)",
    "rotorlab.plots": "Plots (plots)",
    "rotorlab.errors": "Errors",
}
CLI_PAGE = "reference/cli.md"
FIELDS_PAGE = "reference/vehicle-fields.md"
MORE = "More"


# ---------------------------------------------------------------- the command line, from typer's tree
def _cell(text, code: bool = False) -> str:
    """Text for a table cell: one line, pipes escaped, and outside code brackets too (``[default: 1]``
    is no link)."""
    text = " ".join(str(text).split()).replace("|", "\\|")
    return text if code else text.replace("[", "\\[").replace("]", "\\]")


def _param_row(param, ctx) -> str | None:
    """One table row from the parameter's own help record (what ``-h`` prints)."""
    record = param.get_help_record(ctx)
    if record is None:
        return None
    names, text = record
    kind = "argument" if param.param_type_name == "argument" else "option"
    return f"| `{_cell(names, code=True)}` | {kind} | {_cell(text)} |"


def _command_section(cmd, ctx, level: int) -> list[str]:
    """Heading, help text, usage and parameter table of ``cmd``; then its subcommands, one level down."""
    lines = [f"{'#' * level} `{ctx.command_path}`", ""]
    if cmd.help:
        lines += [cmd.help.strip(), ""]
    lines += ["```text", ctx.get_usage().replace("Usage: ", "", 1), "```", ""]
    rows = [row for p in cmd.get_params(ctx) if not p.hidden and (row := _param_row(p, ctx))]
    if rows:
        lines += ["| argument / option | kind | description |", "|---|---|---|", *rows, ""]
    if hasattr(cmd, "list_commands"):
        for name in cmd.list_commands(ctx):
            sub = cmd.get_command(ctx, name)
            if sub is not None and not sub.hidden:
                child = type(ctx)(sub, info_name=name, parent=ctx, **sub.context_settings)
                lines += _command_section(sub, child, level + 1)
    return lines


@functools.cache
def cli_reference() -> str:
    """Markdown of every rotorlab command, walked from ``rotorlab.cli.app``'s click tree."""
    import typer

    from rotorlab.cli.app import app

    root = typer.main.get_command(app)
    ctx = typer.Context(root, info_name="rotorlab", **root.context_settings)
    lines = ["# Command reference", "",
             "Generated from the commands themselves (`rotorlab COMMAND -h` prints the same). Conventions "
             "shared by every command (exit codes, units, ranges, operating points): "
             "[the command line](../cli.md).", ""]
    return "\n".join(lines + _command_section(root, ctx, 2)) + "\n"


# ---------------------------------------------------------------- the vehicle file, from the JSON schema
def _type(schema: dict) -> str:
    if "$ref" in schema:
        name = schema["$ref"].rsplit("/", 1)[-1]
        return f"[{name}](#{name.lower()})"
    if "const" in schema:
        return f"`{schema['const']!r}`".replace("'", '"')
    if "enum" in schema:
        return " \\| ".join(f"`{v}`" for v in schema["enum"])
    for key in ("anyOf", "oneOf"):
        if key in schema:
            return " or ".join(dict.fromkeys(_type(s) for s in schema[key]))
    t = schema.get("type")
    if t == "array":
        items = schema.get("items")
        return f"list of {_type(items)}" if items else "list"
    if t == "object":
        extra = schema.get("additionalProperties")
        return f"mapping to {_type(extra)}" if isinstance(extra, dict) else "mapping"
    return {"number": "number", "integer": "integer", "string": "string", "boolean": "boolean",
            "null": "null"}.get(t, "any")


def _constraints(schema: dict) -> str:
    marks = {"exclusiveMinimum": "> {}", "minimum": "≥ {}", "exclusiveMaximum": "< {}", "maximum": "≤ {}",
             "minItems": "≥ {} items", "maxItems": "≤ {} items", "minLength": "≥ {} characters",
             "maxLength": "≤ {} characters"}
    return ", ".join(fmt.format(schema[k]) for k, fmt in marks.items() if k in schema)


def _model_section(name: str, schema: dict) -> list[str]:
    lines = [f"## {name} {{#{name.lower()}}}", ""]
    if schema.get("description"):
        lines += [" ".join(schema["description"].split()), ""]
    props = schema.get("properties", {})
    if not props:
        return lines
    required = set(schema.get("required", []))
    lines += ["| field | type | required / default | description |", "|---|---|---|---|"]
    for field, sub in props.items():
        if field in required:
            default = "required"
        elif "default" in sub:
            default = f"`{sub['default']!r}`" if sub["default"] is not None else "`None`"
        else:
            default = ""
        kind = _type(sub)
        limits = _constraints(sub)
        text = _cell(sub.get("description", ""))
        if limits:
            text = f"{text} ({limits})" if text else limits
        lines.append(f"| `{field}` | {_cell(kind, code=True)} | {_cell(default, code=True)} | {text} |")
    return [*lines, ""]


@functools.cache
def vehicle_field_reference() -> str:
    """Markdown field tables of the vehicle description: ``VehicleSpec``, the models it refers to, and
    every registered load type (``loads[].type``), from the pydantic JSON schemas."""
    from rotorlab.spec import VehicleSpec, load_spec_types

    schemas: dict[str, dict] = {}
    top = VehicleSpec.model_json_schema()
    schemas.update(top.pop("$defs", {}))
    for cls in load_spec_types().values():
        sub = cls.model_json_schema()
        schemas.update(sub.pop("$defs", {}))
        schemas[cls.__name__] = sub
    loads = ", ".join(f"`{t}` ([{c.__name__}](#{c.__name__.lower()}))" for t, c in load_spec_types().items())
    lines = ["# Vehicle file: field reference", "",
             "Generated from the pydantic models of `rotorlab.spec` (their JSON schema), so every field, "
             "type, default and bound here is the one the loader checks. How the pieces fit together, with "
             "examples: [vehicle descriptions](../vehicle-format.md).", "",
             f"A load's `type` chooses its model: {loads}.", ""]
    lines += _model_section("VehicleSpec", top)
    for name in sorted(schemas):
        if name != "VehicleSpec":
            lines += _model_section(name, schemas[name])
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------- mkdocs events
def _nav_pages(nav) -> set[str]:
    found: set[str] = set()
    if isinstance(nav, str):
        found.add(nav)
    elif isinstance(nav, list):
        for item in nav:
            found |= _nav_pages(item)
    elif isinstance(nav, dict):
        for value in nav.values():
            found |= _nav_pages(value)
    return found


def _api_enabled(config) -> bool:
    return "mkdocstrings" in config["plugins"]


def on_config(config):
    nav = config["nav"]
    if nav is None:
        return config
    if _api_enabled(config):
        api = [{title: f"reference/api/{module}.md"} for module, title in API_PACKAGES.items()]
        nav.append({"API reference": api})
    listed = _nav_pages(nav)
    docs = Path(config["docs_dir"])
    unlisted = sorted(p.relative_to(docs).as_posix() for p in docs.rglob("*.md")
                      if p.relative_to(docs).as_posix() not in listed and not p.name.startswith("_"))
    if unlisted:
        log.info("pages not in mkdocs.yml's nav, added under '%s': %s", MORE, ", ".join(unlisted))
        nav.append({MORE: unlisted})
    return config


# Sphinx roles in docstrings (":func:`~rotorlab.analysis.linearize`") as mkdocstrings renders them, made
# cross-references (resolved by mkdocs-autorefs when the object is documented, plain code otherwise)
_ROLE = re.compile(r":(?:func|class|meth|attr|data|mod|exc|obj):<code>(~?)([\w.]+)(\(\))?</code>")


def _role_to_autoref(match: re.Match) -> str:
    short, path, call = match.group(1), match.group(2), match.group(3) or ""
    shown = (path.rsplit(".", 1)[-1] if short else path) + call
    return f'<autoref identifier="{path}" optional><code>{shown}</code></autoref>'


def on_page_content(html, page, config, files):
    if not page.file.src_uri.startswith("reference/api/"):
        return html
    return _ROLE.sub(_role_to_autoref, html).replace(":math:<code>", "<code>")


def on_files(files, config):
    from mkdocs.structure.files import File

    pages = {CLI_PAGE: cli_reference(), FIELDS_PAGE: vehicle_field_reference()}
    if _api_enabled(config):
        for module, title in API_PACKAGES.items():
            # the top level re-exports the packages' objects: listed there, documented on their own page
            options = "\n    options:\n      show_submodules: false\n      members: [load]" if module == "rotorlab" else ""
            pages[f"reference/api/{module}.md"] = f"# {title}\n\n::: {module}{options}\n"
    for path, content in pages.items():
        files.append(File.generated(config, path, content=content))
    return files
