"""Flight logs: the CSV format that :func:`rotorlab.ident.compare` reads, its reader and writer.

A log is a CSV file with one header row of channel names and one row per sample::

    # rotorlab flight log {"model": "coaxial-fixed-pitch", ...}      (optional, JSON metadata)
    # units: s, rad/s, rad/s, rad, rad, m/s, rad/s                   (optional, one unit per column)
    time,base.wx,base.wy,base.roll,base.pitch,base.vx,tilt_rate
    0.00,0.0012,-0.0031,0.0004,0.0021,0.012,0.0
    ...

Channel names are the model's own: ``time`` [s], state names (``base.wx``, ``base.vx``, ...),
output names (``base.roll``, ...) and input names (``tilt_rate``, ...), all in the model's SI
units (rad, rad/s, m/s; see ``docs/flight-logs.md``). Every other line starting with ``#`` is a
comment. See ``docs/flight-logs.md`` for the column table.
"""

from __future__ import annotations

import csv
import json
from collections.abc import Mapping
from importlib import resources
from pathlib import Path
from typing import Union

import numpy as np
import pandas as pd

from ..errors import SpecError

__all__ = ["read_flight_log", "model_log", "write_flight_log", "validate_flight_log", "log_channels", "shipped_logs",
           "shipped_log_path", "HEADER_PREFIX", "UNITS_PREFIX"]

HEADER_PREFIX = "# rotorlab flight log "
UNITS_PREFIX = "# units:"
_LOGS_PACKAGE = "rotorlab.vehicles"
_LOGS_DIR = "logs"


def log_channels(model) -> dict[str, tuple[str, str]]:
    """Channels a log of ``model`` may carry: name -> (unit, role), role one of ``time``,
    ``state``, ``output``, ``input``."""
    out = {"time": ("s", "time")}
    out.update({n: (u, "state") for n, u in zip(model.state_names, model.state_units)})
    out.update({n: (u, "output") for n, u in zip(model.output_names, model.output_units)})
    for n, u in zip(model.input_names, model.input_units):
        out.setdefault(n, (u, "input"))
    return out


def shipped_logs() -> list[str]:
    """Names of the flight logs shipped with rotorlab (``rotorlab/vehicles/logs/*.csv``), sorted."""
    folder = resources.files(_LOGS_PACKAGE) / _LOGS_DIR
    if not folder.is_dir():
        return []
    return sorted(Path(f.name).stem for f in folder.iterdir() if f.name.endswith(".csv"))


def shipped_log_path(name: str):
    """The file of a shipped log by name (without ``.csv``)."""
    f = resources.files(_LOGS_PACKAGE) / _LOGS_DIR / f"{name}.csv"
    if not f.is_file():
        raise SpecError(f"unknown flight log {name!r}: not a file, and not a shipped log "
                        f"({', '.join(shipped_logs()) or 'none shipped'})")
    return f


def _norm_unit(unit: str) -> str:
    return " ".join(unit.replace("·", " ").split())


def read_flight_log(source: Union[str, Path], model=None) -> pd.DataFrame:
    """Read a flight log (CSV, format in ``docs/flight-logs.md``) and check it.

    Parameters
    ----------
    source : str or Path
        A CSV file, or the name of a shipped log (:func:`shipped_logs`).
    model : Model, optional
        When given, every column must be a channel of this model (:func:`log_channels`) and a
        ``# units:`` row, if present, must state the model's unit of each column.

    Returns
    -------
    log : pandas.DataFrame
        Indexed by ``time`` [s] (strictly increasing), one float column per channel. ``log.attrs``
        holds ``units`` (column -> unit, from the units row or the model), ``header`` (the JSON
        metadata line, or ``{}``) and ``source``.

    Raises
    ------
    SpecError
        Naming the file, the column and the line: missing ``time``, duplicate or unknown
        channels, non-numeric or missing values (NaN), non-increasing time, a wrong unit.
    """
    path = Path(source)
    if not path.exists() and path.suffix.lower() != ".csv" and "/" not in str(source):
        path = shipped_log_path(str(source))
    from ..limits import MAX_TABLE_BYTES, read_text
    text = read_text(path, "flight log", MAX_TABLE_BYTES)
    return parse_flight_log(text, str(source), model)


def parse_flight_log(text: str, where: str = "<flight log>", model=None) -> pd.DataFrame:
    """:func:`read_flight_log` on the text of a log; ``where`` names it in errors."""
    lines = text.splitlines()
    header, units_row, first = {}, None, None
    for k, line in enumerate(lines):
        stripped = line.strip()
        if not stripped:
            continue
        if stripped.startswith("#"):
            if stripped.startswith(HEADER_PREFIX.strip()):
                try:
                    header = json.loads(stripped[len(HEADER_PREFIX.strip()):])
                except json.JSONDecodeError as err:
                    raise SpecError(f"{where}, line {k + 1}: metadata line is not valid JSON ({err.msg})") from None
            elif stripped.lower().startswith(UNITS_PREFIX):
                units_row = (k + 1, [u.strip() for u in stripped[len(UNITS_PREFIX):].split(",")])
            continue
        first = k
        break
    if first is None:
        raise SpecError(f"{where}: no header row of channel names")
    columns = [c.strip() for c in next(csv.reader([lines[first]]))]
    if "time" not in columns:
        raise SpecError(f"{where}, line {first + 1}: needs a 'time' column [s]; columns: {', '.join(columns)}")
    seen = set()
    for c in columns:
        if not c:
            raise SpecError(f"{where}, line {first + 1}: empty column name")
        if c in seen:
            raise SpecError(f"{where}, line {first + 1}: column {c!r} appears twice")
        seen.add(c)
    body_lines, line_numbers = [], []
    for k in range(first + 1, len(lines)):
        s = lines[k].strip()
        if s and not s.startswith("#"):
            body_lines.append(lines[k])
            line_numbers.append(k + 1)
    if len(body_lines) < 2:
        raise SpecError(f"{where}: needs at least two samples, has {len(body_lines)}")
    rows = list(csv.reader(body_lines))
    for i, row in enumerate(rows):
        if len(row) != len(columns):
            raise SpecError(f"{where}, line {line_numbers[i]}: {len(row)} values for {len(columns)} columns")
    data = {}
    for j, name in enumerate(columns):
        cells = pd.Series([row[j].strip() for row in rows], dtype=str)
        values = pd.to_numeric(cells, errors="coerce").to_numpy(float)
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            i = int(bad[0])
            cell = cells.iloc[i]
            try:
                float(cell)
            except ValueError:
                if cell.strip():
                    raise SpecError(f"{where}, line {line_numbers[i]}, column {name!r}: "
                                    f"{cell!r} is not a number") from None
            raise SpecError(f"{where}, line {line_numbers[i]}, column {name!r}: {cell.strip() or 'an empty cell'} "
                            f"is not a finite number (missing values, NaN and inf are not allowed)")
        data[name] = values
    t = data.pop("time")
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise SpecError(f"{where}, line {line_numbers[i]}: time must increase strictly, "
                        f"got {t[i]:g} s after {t[i - 1]:g} s")
    units = {}
    if units_row is not None:
        line_no, row = units_row
        if len(row) != len(columns):
            raise SpecError(f"{where}, line {line_no}: the units row has {len(row)} entries for {len(columns)} columns")
        units = dict(zip(columns, row))
    log = pd.DataFrame(data, index=pd.Index(t, name="time"), columns=[c for c in columns if c != "time"])
    log.attrs.update({"units": units, "header": header, "source": where})
    if model is not None:
        log = validate_flight_log(log, model, where)
    return log


def model_log(log: Union[str, Path, pd.DataFrame], model) -> tuple[pd.DataFrame, str]:
    """(checked log, its name for messages) of ``model`` from a file, a shipped log's name or a
    DataFrame (copied, then checked by :func:`validate_flight_log`; named by ``attrs['source']``)."""
    if isinstance(log, pd.DataFrame):
        source = str(log.attrs.get("source", "flight log"))
        return validate_flight_log(log.copy(), model, source), source
    return read_flight_log(log, model), str(log)


def validate_flight_log(log: pd.DataFrame, model, where: str = "flight log") -> pd.DataFrame:
    """Check that every column of ``log`` is a channel of ``model`` with the model's unit; fill
    ``log.attrs['units']`` from the model. Returns ``log``."""
    known = log_channels(model)
    units = dict(log.attrs.get("units", {}))
    if log.index.name != "time":
        raise SpecError(f"{where}: the log must be indexed by 'time' (as read_flight_log returns it)")
    # a result CSV of `rotorlab simulate` names its inputs input.<name>: read them as the inputs
    renames = {c: c[len("input."):] for c in log.columns
               if c.startswith("input.") and c[len("input."):] in model.input_names and c[len("input."):] not in log}
    if renames:
        attrs = dict(log.attrs)
        log = log.rename(columns=renames)
        log.attrs.update(attrs)
        units = {renames.get(k, k): v for k, v in units.items()}
    for name in log.columns:
        if name not in known:
            hint = ""
            raise SpecError(f"{where}: unknown channel {name!r} for {model.name}{hint}; channels: time, "
                            f"states ({', '.join(model.state_names)}), outputs ({', '.join(model.output_names)}), "
                            f"inputs ({', '.join(model.input_names) or 'none'})")
    for name, unit in units.items():
        if name in known and unit and _norm_unit(unit) != _norm_unit(known[name][0]):
            raise SpecError(f"{where}: column {name!r} is in {unit!r}, but {model.name} uses {known[name][0]!r} "
                            f"(logs are SI: convert before reading)")
    log.attrs["units"] = {name: known[name][0] for name in ["time", *log.columns]}
    return log


def write_flight_log(log: pd.DataFrame, path: Union[str, Path], *, units: Mapping[str, str] | None = None,
                     header: Mapping | None = None) -> Path:
    """Write ``log`` (indexed by time) in the flight-log format, with the JSON metadata line
    (``header``, default ``log.attrs['header']``) and the units row (``units``, default
    ``log.attrs['units']``) when known. Values are written with 8 significant digits."""
    from ..atomic_write import atomic_open
    path = Path(path)
    header = dict(header if header is not None else log.attrs.get("header", {}))
    units = dict(units if units is not None else log.attrs.get("units", {}))
    columns = ["time", *log.columns]
    with atomic_open(path, newline="") as fh:
        if header:
            fh.write(HEADER_PREFIX + json.dumps(header, sort_keys=True) + "\n")
        if units:
            fh.write(UNITS_PREFIX + " " + ", ".join(units.get(c, "") for c in columns) + "\n")
        fh.write(",".join(columns) + "\n")
        table = np.column_stack([log.index.to_numpy(float), log.to_numpy(float)])
        for row in table:
            fh.write(",".join(f"{v:.8g}" for v in row) + "\n")
    return path
