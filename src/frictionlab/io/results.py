"""Results out (and back in): the trace as CSV, netCDF, MATLAB .mat or Parquet; metrics as
JSON. Every write is atomic (:mod:`frictionlab.io.atomic`).

A :class:`~frictionlab.sim.result.SimulationResult` is data (series, metrics, the
scenario); every conversion of it lives here, as a function over it: to a file
(:func:`save_result`), to an :class:`xarray.Dataset` (:func:`to_xarray`) and to a
:class:`pandas.DataFrame` (:func:`to_pandas`), and back from a file (:func:`read_trace`).
The names and units of the series are :mod:`frictionlab.sim.series`'s. ``sim`` never
imports this module (``pyproject.toml``'s import contracts), so the layering is one way:
``io`` reads ``sim``, not the reverse.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ParameterError
from frictionlab.io.atomic import atomic_path, write_text_atomic
from frictionlab.io.units import from_udunits, udunits, with_units_spelled
from frictionlab.sim.series import UNITS

if TYPE_CHECKING:
    import pandas
    import xarray

    from frictionlab.sim.result import SimulationResult

__all__ = [
    "CSV_MAX_VALUES",
    "FORMATS",
    "StoredTrace",
    "default_format",
    "read_trace",
    "save_result",
    "to_pandas",
    "to_xarray",
    "write_metrics_json",
]

FORMATS = {"csv": ".csv", "nc": ".nc", "mat": ".mat", "parquet": ".parquet"}
"""The trace formats by name (as ``--format`` takes them) and their file suffixes."""

CSV_MAX_VALUES = 4_000_000
"""Most values (samples × series) a trace holds for CSV to be the default format.

About 50 MB of text at ``%.10g`` (some 13 bytes a value): 20 s of the 14 series of a LuGre
plant with the adaptive observer at 14 kHz. Above it netCDF is the default; it writes the
same numbers about six times faster (binary float64, no formatting; issue 10 measured
1.2 s against 7.1 s for 2·10⁶ samples).
"""


def default_format(n_samples: int, n_series: int) -> str:
    """``"csv"`` up to :data:`CSV_MAX_VALUES` values, ``"nc"`` above."""
    return "csv" if n_samples * n_series <= CSV_MAX_VALUES else "nc"


def to_xarray(result: SimulationResult) -> xarray.Dataset:
    """The trace as an :class:`xarray.Dataset` on coordinate ``t``, metrics as attributes.

    Parameters
    ----------
    result : SimulationResult

    Returns
    -------
    xarray.Dataset
        One variable per series but ``t`` (attributes ``units``, SI, and ``long_name``),
        the coordinate ``t`` (s), and global attributes ``scenario`` (JSON), ``dt`` (s)
        and ``metric_<name>`` for each metric (NaN where one does not apply).
    """
    import xarray as xr

    units, descriptions = result.units, result.descriptions
    data_vars = {
        name: ("t", np.asarray(values), {"units": units[name], "long_name": descriptions[name]})
        for name, values in result.series.items()
        if name != "t"
    }
    attrs: dict[str, Any] = {
        "scenario": result.scenario.model_dump_json(),
        "dt": result.scenario.settings.dt,
    }
    for key, value in result.metrics.as_dict().items():
        attrs[f"metric_{key}"] = math.nan if value is None else value
    return xr.Dataset(
        data_vars,
        coords={"t": ("t", np.asarray(result.t), {"units": "s", "long_name": "time"})},
        attrs=attrs,
    )


def to_pandas(result: SimulationResult) -> pandas.DataFrame:
    """The trace as a :class:`pandas.DataFrame` indexed by time.

    Parameters
    ----------
    result : SimulationResult

    Returns
    -------
    pandas.DataFrame
        A float index named ``t`` (s; a float index rather than a ``TimedeltaIndex``, so
        that ``frame.loc[0.5:1.0]`` selects by seconds, as the plots and the metrics count
        time); one column per other series, in the order of
        :data:`~frictionlab.sim.series.SERIES`. ``frame.attrs`` holds ``units`` and
        ``descriptions`` (per column and for ``t``) and ``metrics``.
    """
    import pandas as pd

    index = pd.Index(np.asarray(result.t), name="t")
    frame = pd.DataFrame(
        {name: np.asarray(v) for name, v in result.series.items() if name != "t"},
        index=index,
    )
    frame.attrs["units"] = dict(result.units)
    frame.attrs["descriptions"] = dict(result.descriptions)
    frame.attrs["metrics"] = result.metrics.as_dict()
    return frame


def _csv(result: SimulationResult, path: Path) -> None:
    names = list(result.series)
    table = np.column_stack([result.series[n] for n in names])
    np.savetxt(path, table, delimiter=",", header=",".join(names), comments="", fmt="%.10g")


def _netcdf(result: SimulationResult, path: Path) -> None:
    # The scipy engine writes netCDF3 without the netCDF4/HDF5 libraries; the units in
    # their UDUNITS spelling (CF), read back by read_trace.
    ds = with_units_spelled(to_xarray(result), udunits)
    ds.to_netcdf(path, engine="scipy", format="NETCDF3_64BIT")


def _mat(result: SimulationResult, path: Path) -> None:
    from scipy.io import savemat

    data: dict[str, Any] = {name: np.asarray(v).reshape(-1, 1) for name, v in result.series.items()}
    data["metrics"] = {
        k: (math.nan if v is None else v) for k, v in result.metrics.as_dict().items()
    }
    data["units"] = dict(result.units)
    data["descriptions"] = dict(result.descriptions)
    data["scenario_json"] = result.scenario.model_dump_json()
    savemat(path, data, do_compression=True)


def _pyarrow():
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ParameterError(
            "the parquet format needs pyarrow (pip install 'frictionlab[parquet]'); "
            "csv, nc and mat need nothing more"
        ) from None
    return pa, pq


def _parquet(result: SimulationResult, path: Path) -> None:
    pa, pq = _pyarrow()
    fields = [
        pa.field(
            name,
            pa.float64(),
            metadata={"units": result.units[name], "description": result.descriptions[name]},
        )
        for name in result.series
    ]
    metadata = {
        "frictionlab.metrics": json.dumps(result.metrics.as_dict()),
        "frictionlab.scenario": result.scenario.model_dump_json(),
    }
    table = pa.table(
        [pa.array(np.asarray(v)) for v in result.series.values()],
        schema=pa.schema(fields, metadata=metadata),
    )
    pq.write_table(table, path)


_WRITERS = {"csv": _csv, "nc": _netcdf, "mat": _mat, "parquet": _parquet}


def save_result(result: SimulationResult, path: str | Path, *, format: str | None = None) -> Path:
    """Write ``result``'s trace to ``path``.

    Parameters
    ----------
    result : SimulationResult
    path : str or Path
        Where to write. Without ``format`` the suffix picks it: ``*.csv`` (one column per
        series, a header row of names, SI units of :data:`frictionlab.sim.series.UNITS`,
        no units row), ``*.nc`` (netCDF3, units in their UDUNITS spelling and descriptions
        as variable attributes, metrics and the scenario as global attributes), ``*.mat``
        (MATLAB v5, one column
        vector per series, structs ``metrics``, ``units``, ``descriptions``, the scenario
        as JSON) or ``*.parquet`` (one float64 column per series with ``units`` and
        ``description`` field metadata, metrics and scenario as file metadata; needs
        pyarrow).
    format : {"csv", "nc", "mat", "parquet"}, optional
        The format, whatever the suffix.

    Returns
    -------
    Path
        ``path``, written completely or not at all.

    Raises
    ------
    ParameterError
        An unknown format or suffix, or parquet without pyarrow.
    """
    path = Path(path)
    name = format if format is not None else _format_of(path)
    writer = _WRITERS.get(name)
    if writer is None:
        raise ParameterError(f"unknown result format {name!r}; use one of {', '.join(FORMATS)}")
    with atomic_path(path) as tmp:
        writer(result, tmp)
    return path


def _format_of(path: Path) -> str:
    suffix = path.suffix.lower()
    for name, ext in FORMATS.items():
        if ext == suffix:
            return name
    raise ParameterError(
        f"unknown result format {path.suffix!r}; use one of {', '.join(FORMATS.values())}"
    )


@dataclass(frozen=True)
class StoredTrace:
    """A trace read back from a file of :func:`save_result`.

    Attributes
    ----------
    series : dict of str to ndarray
        Each series, shape (n,), in the file's column order.
    units : dict of str to str
        Unit of each series; read from the file (netCDF, .mat, Parquet) or, for CSV, which
        has no units row, the schema's SI units of the names found and, for a block's
        state (``z``, ``compensator_w_hat``), the unit the registered blocks declare.
    metrics : dict
        The run's metrics (None where one does not apply); empty for CSV.
    """

    series: dict[str, NDArray[np.float64]]
    units: dict[str, str]
    metrics: dict[str, float | None] = field(default_factory=dict)


def read_trace(path: str | Path) -> StoredTrace:
    """Read a trace written by :func:`save_result`; the suffix picks the format."""
    path = Path(path)
    name = _format_of(path)
    if name == "csv":
        table = np.genfromtxt(path, delimiter=",", names=True)
        names = list(table.dtype.names or ())
        series = {n: np.asarray(table[n], dtype=float) for n in names}
        units = dict(UNITS)
        if any(n not in UNITS for n in names):  # block states: their declared units
            from frictionlab.sim.catalogue import declared_state_units

            units.update({k: v for k, v in declared_state_units().items() if k not in UNITS})
        return StoredTrace(series, {n: units[n] for n in names if n in units})
    if name == "nc":
        from scipy.io import netcdf_file

        with netcdf_file(path, "r", mmap=False) as nc:
            series = {n: np.array(v.data, dtype=float) for n, v in nc.variables.items()}
            units = {n: from_udunits(_text(v.units)) for n, v in nc.variables.items()}
            metrics = {
                k.removeprefix("metric_"): _none_if_nan(float(v))
                for k, v in nc._attributes.items()
                if k.startswith("metric_")
            }
        series = {"t": series.pop("t"), **series}
        return StoredTrace(series, {"t": units["t"], **units}, metrics)
    if name == "mat":
        from scipy.io import loadmat

        data = loadmat(path, squeeze_me=True, struct_as_record=False)
        units = {k: str(getattr(data["units"], k)) for k in data["units"]._fieldnames}
        series = {k: np.atleast_1d(np.asarray(data[k], dtype=float)) for k in units}
        m = data["metrics"]
        metrics = {k: _none_if_nan(float(getattr(m, k))) for k in m._fieldnames}
        return StoredTrace(series, units, metrics)
    _, pq = _pyarrow()
    table = pq.read_table(path)
    series = {n: table.column(n).to_numpy() for n in table.column_names}
    units = {f.name: f.metadata[b"units"].decode() for f in table.schema}
    metrics = json.loads(table.schema.metadata[b"frictionlab.metrics"])
    return StoredTrace(series, units, metrics)


def _text(value: Any) -> str:
    return value.decode() if isinstance(value, bytes) else str(value)


def _none_if_nan(x: float) -> float | None:
    return None if math.isnan(x) else x


def write_metrics_json(metrics: dict[str, float | None], path: str | Path) -> Path:
    """Write a metrics dict as JSON (None becomes null; non-finite values are refused)."""
    for key, value in metrics.items():
        if value is not None and not math.isfinite(value):
            raise ParameterError(f"metric {key!r} is not finite ({value!r})")
    return write_text_atomic(path, json.dumps(metrics, indent=2, allow_nan=False) + "\n")
