"""HTML summaries for notebooks (``_repr_html_`` of models, results, mode tables, linear models).

Plain tables, every user string escaped; nothing here computes physics.
"""

from __future__ import annotations

from html import escape

__all__ = ["model_html", "result_html", "linear_model_html", "table_html"]

_MAX_ROWS = 40


def table_html(headers, rows, caption: str = "") -> str:
    """An HTML table of ``rows`` (at most 40 shown, the rest counted)."""
    rows = list(rows)
    head = "".join(f"<th>{escape(str(h))}</th>" for h in headers)
    body = "".join("<tr>" + "".join(f"<td>{escape(str(c))}</td>" for c in r) + "</tr>" for r in rows[:_MAX_ROWS])
    more = f"<tr><td colspan='{len(headers)}'>... {len(rows) - _MAX_ROWS} more</td></tr>" if len(rows) > _MAX_ROWS \
        else ""
    cap = f"<caption style='text-align:left'>{escape(caption)}</caption>" if caption else ""
    return f"<table>{cap}<thead><tr>{head}</tr></thead><tbody>{body}{more}</tbody></table>"


def model_html(model) -> str:
    spec = model.spec
    head = (f"<b>{escape(model.name)}</b>: {len(model.body_names)} bodies, {model.degrees_of_freedom} degrees of freedom, "
            f"nx = {model.nx}, nu = {model.nu}, np = {model.np}")
    desc = f"<p>{escape(' '.join(spec.description.split()))}</p>" if spec.description else ""
    joints = table_html(("joint", "type", "parent", "child"),
                        [(j.name, j.type, j.parent, j.child) for j in spec.joints], "joints")
    inputs = table_html(("input", "unit", "default"), [(i.name, i.unit, f"{i.default:g}") for i in spec.inputs],
                        "inputs") if spec.inputs else ""
    params = table_html(("parameter", "unit", "value"),
                        [(p.name, p.unit, f"{p.value:g}") for p in spec.parameters], "parameters") \
        if spec.parameters else ""
    return f"<div>{head}{desc}{joints}{inputs}{params}</div>"


def result_html(result) -> str:
    t = result.time
    status = "ok" if result.success else f"stopped: {result.message}"
    head = (f"<b>{escape(str(result.metadata.get('model', '?')))}</b>: {t.size} samples, "
            f"{t[0]:g} to {t[-1]:g} s, {escape(str(result.metadata.get('method', '')))}, {escape(status)}"
            if t.size else "<b>empty result</b>")
    names = [n for n in result.groups.get("state", result.channels)] + result.groups.get("input", [])
    rows = [(n, f"{result[n][0]:.6g}", f"{result[n][-1]:.6g}", result.units.get(n, "")) for n in names] \
        if t.size else []
    return f"<div>{head}{table_html(('channel', 'initial', 'final', 'unit'), rows)}</div>"


def linear_model_html(lin) -> str:
    import numpy as np
    eig = ", ".join(f"{v:.4g}" for v in np.sort_complex(lin.eigenvalues()))
    head = (f"<b>LinearModel</b> ({escape(lin.description)}): {lin.nx} states, {lin.nu} inputs, {lin.ny} outputs"
            f"<br>eigenvalues [1/s]: {escape(eig)}")
    states = table_html(("state", "unit"), zip(lin.state_names, lin.state_units), "states")
    inputs = table_html(("input", "unit", "u0"), [(n, u, f"{v:.6g}") for n, u, v in
                                                  zip(lin.input_names, lin.input_units, lin.u0)], "inputs")
    return f"<div>{head}{states}{inputs}</div>"
