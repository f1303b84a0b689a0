"""Result tables as xarray: one ``to_xarray`` for every result object that has a ``to_dataframe``.

A result's DataFrame is its data: rows indexed by what they are (frequency, mode, rotor speed, ...),
one column per quantity, and ``attrs`` with its metadata (``units``: column -> unit). The Dataset made
from it keeps that index as its dimension, each column as a variable with its ``units`` attribute,
and the remaining metadata as attributes (mappings and sequences as JSON text, so the Dataset can be
written to NetCDF as it is).
"""

from __future__ import annotations

import json
from typing import Any

__all__ = ["TableResult", "dataframe_to_xarray"]


def _attribute(value: Any):
    """A NetCDF-writable attribute: numbers and strings as they are, anything else as JSON text."""
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        return value
    if isinstance(value, bool):
        return int(value)
    try:
        return json.dumps(value, default=str)
    except (TypeError, ValueError):
        return str(value)


def dataframe_to_xarray(df):
    """``xarray.Dataset`` of a result table (see the module docstring)."""
    import xarray as xr
    frame = df.copy()
    if frame.index.name is None and not any(frame.index.names):
        frame.index.name = "row"
    ds = xr.Dataset.from_dataframe(frame)
    units = df.attrs.get("units", {}) if isinstance(df.attrs.get("units"), dict) else {}
    for name in ds.data_vars:
        if units.get(name):
            ds[name].attrs["units"] = str(units[name])
    ds.attrs.update({str(k): _attribute(v) for k, v in df.attrs.items() if k != "units"})
    return ds


class TableResult:
    """Mixin of result objects with ``to_dataframe()``: adds :meth:`to_xarray`."""

    def to_xarray(self):
        """The result as an ``xarray.Dataset`` (:func:`dataframe_to_xarray` of :meth:`to_dataframe`)."""
        return dataframe_to_xarray(self.to_dataframe())
