"""Friction estimates out: ``estimates.json``, the estimates over time as CSV and netCDF.

Every file is written atomically (:mod:`frictionlab.io.atomic`). Units are in every
file: ``estimates.json`` has ``unit`` beside each value and a ``units`` table; the CSV
header names each column with its unit in brackets (``velocity [m/s]``); the netCDF
variables carry a ``units`` attribute (UDUNITS, :func:`frictionlab.io.units.udunits`) and
the file the axis kind and the source log as global attributes.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from frictionlab.io.atomic import atomic_path, write_text_atomic
from frictionlab.io.units import udunits

if TYPE_CHECKING:
    from frictionlab.estimation.pipeline import FrictionEstimate

__all__ = ["json_safe", "write_estimate_files"]


def json_safe(value: Any) -> Any:
    """``value`` with numpy numbers as Python ones and non-finite floats as ``None``."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [json_safe(v) for v in value]
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def write_estimate_files(result: FrictionEstimate, folder: str | Path) -> list[Path]:
    """Write ``estimates.json``, ``estimates_over_time.csv`` and ``.nc`` into ``folder``.

    Returns
    -------
    list of Path
        The files written.
    """
    import xarray as xr

    folder = Path(folder)
    payload = json_safe(result.to_dict())
    text = json.dumps(payload, indent=2, allow_nan=False, ensure_ascii=False) + "\n"
    written = [write_text_atomic(folder / "estimates.json", text)]

    series = result.series()
    names = list(series)
    table = np.column_stack([series[n][0] for n in names])
    header = ",".join(f"{n} [{series[n][1]}]" for n in names)
    csv_path = folder / "estimates_over_time.csv"
    with atomic_path(csv_path) as tmp:
        with tmp.open("w", encoding="utf-8", newline="") as fh:
            np.savetxt(fh, table, delimiter=",", header=header, comments="", fmt="%.10g")
    written.append(csv_path)

    t, _ = series["t"]
    data_vars = {
        n: ("t", values, {"units": udunits(unit)})
        for n, (values, unit) in series.items()
        if n != "t"
    }
    ds = xr.Dataset(data_vars, coords={"t": ("t", t, {"units": "s"})})
    ds.attrs.update(
        {
            "source_log": str(result.log.path),
            "axis": result.log.axis.kind,
            "stride": result.stride,
            "title": "friction estimates over time (frictionlab estimate)",
        }
    )
    nc_path = folder / "estimates_over_time.nc"
    with atomic_path(nc_path) as tmp:
        ds.to_netcdf(tmp, engine="scipy", format="NETCDF3_64BIT")
    written.append(nc_path)
    return written
