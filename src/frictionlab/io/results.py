"""Results out: trace as CSV, netCDF or MATLAB .mat; metrics as JSON. All writes atomic."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from frictionlab.io.atomic import atomic_path, write_text_atomic
from frictionlab.sim.result import DESCRIPTIONS, UNITS

if TYPE_CHECKING:
    from frictionlab.sim.result import SimulationResult

__all__ = ["save_result", "write_metrics_json"]


def _csv(result: SimulationResult, path: Path) -> None:
    names = list(result.series)
    table = np.column_stack([result.series[n] for n in names])
    np.savetxt(path, table, delimiter=",", header=",".join(names), comments="", fmt="%.10g")


def _netcdf(result: SimulationResult, path: Path) -> None:
    # The scipy engine writes netCDF3 without the netCDF4/HDF5 libraries.
    result.to_xarray().to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")


def _mat(result: SimulationResult, path: Path) -> None:
    from scipy.io import savemat

    data = {name: np.asarray(v).reshape(-1, 1) for name, v in result.series.items()}
    data["metrics"] = {
        k: (math.nan if v is None else v) for k, v in result.metrics.as_dict().items()
    }
    data["units"] = {name: UNITS[name] for name in result.series}
    data["descriptions"] = {name: DESCRIPTIONS[name] for name in result.series}
    data["scenario_json"] = result.scenario.model_dump_json()
    savemat(path, data, do_compression=True)


_WRITERS = {".csv": _csv, ".nc": _netcdf, ".mat": _mat}


def save_result(result: SimulationResult, path: str | Path) -> Path:
    """Write ``result``'s trace to ``path``; the suffix picks the format.

    Parameters
    ----------
    result : SimulationResult
    path : str or Path
        ``*.csv`` (one column per series, header row), ``*.nc`` (netCDF3 with units and
        metrics as attributes) or ``*.mat`` (MATLAB v5, one column vector per series,
        structs ``metrics``, ``units`` and ``descriptions``, and the scenario as JSON).
        CSV holds SI units (:data:`frictionlab.sim.result.UNITS`) without a units row.

    Returns
    -------
    Path
        ``path``, written completely or not at all.
    """
    path = Path(path)
    writer = _WRITERS.get(path.suffix.lower())
    if writer is None:
        raise ValueError(f"unknown result format {path.suffix!r}; use one of {sorted(_WRITERS)}")
    with atomic_path(path) as tmp:
        writer(result, tmp)
    return path


def write_metrics_json(metrics: dict[str, float | None], path: str | Path) -> Path:
    """Write a metrics dict as JSON (None becomes null; non-finite values are refused)."""
    for key, value in metrics.items():
        if value is not None and not math.isfinite(value):
            raise ValueError(f"metric {key!r} is not finite ({value!r})")
    return write_text_atomic(path, json.dumps(metrics, indent=2, allow_nan=False) + "\n")
