"""A sweep's results as one xarray Dataset, and its netCDF / Zarr files.

Layout (``docs/sweeps.md``):

* dimensions: one per crossed axis, named by its path (``compensator.K``), with the
  axis's values as its coordinate; or one ``run`` dimension (zipped axes, draws), with
  every swept and drawn path a coordinate along it; a coordinate's attributes give its
  ``units``, ``long_name`` and the base scenario's value (``base_value``);
* a variable per metric, named as in ``metrics.json`` (``itae``, ``iae``, ...; NaN where
  the metric does not apply or the run failed), with its SI unit;
* ``status`` (``"ok"`` or ``"failed"``) and ``reason`` (``""`` or the failed run's
  message);
* with ``keep = "traces"``: every trace column (``theta``, ``e``, ``u``, ...) over the
  run's dimensions and ``t``;
* attributes: the sweep (its file's text), its SHA-256 digest, the base scenario's name,
  the mode, the swept and the drawn paths (comma-separated), the package version, the
  runs and failures counted.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from frictionlab.errors import ParameterError
from frictionlab.io.atomic import atomic_directory, atomic_path
from frictionlab.io.units import from_udunits, udunits, with_units_spelled
from frictionlab.sim.many import METRIC_NAMES, BatchRuns
from frictionlab.sim.series import DESCRIPTIONS, METRIC_UNITS, UNITS
from frictionlab.sweep.plan import SweepPlan

__all__ = ["FORMATS", "open_dataset", "save_dataset", "to_dataset"]

FORMATS = {"netcdf": "results.nc", "zarr": "results.zarr"}
"""The file formats of a sweep's Dataset and the file each writes in the sweep's folder."""


def to_dataset(plan: SweepPlan, runs: BatchRuns, *, source: str | None = None) -> xr.Dataset:
    """The sweep's runs as a Dataset laid out as the plan says.

    Parameters
    ----------
    plan : SweepPlan
        The expanded sweep (:func:`frictionlab.sweep.expand`).
    runs : BatchRuns
        Every run, in the plan's order.
    source : str, optional
        The sweep file's text, kept as the ``sweep`` attribute (default: the sweep as
        JSON).
    """
    from frictionlab import __version__

    dims, shape = plan.dims, plan.shape
    variables: dict[str, tuple] = {}
    for name in METRIC_NAMES:
        values = np.asarray(runs.metrics[name], dtype=np.float64).reshape(shape)
        variables[name] = (dims, values, {"units": METRIC_UNITS.get(name, "1"), "long_name": name})
    status = np.where(runs.ok, "ok", "failed").reshape(shape)
    variables["status"] = (dims, status, {"long_name": "ok | failed"})
    reason = np.asarray(runs.reason, dtype=str).reshape(shape)
    variables["reason"] = (dims, reason, {"long_name": "the failed run's error message"})
    coords: dict[str, tuple] = dict(plan.coords)
    if runs.traces is not None:
        from frictionlab.sim.catalogue import declared_state_units

        units = {**declared_state_units(), **UNITS}  # a block's states as it declares them
        coords["t"] = (("t",), np.asarray(runs.time), {"units": "s", "long_name": "time"})
        for k, column in enumerate(runs.columns):
            values = runs.traces[:, :, k].reshape(*shape, -1)
            attrs = {"units": units.get(column, ""), "long_name": DESCRIPTIONS.get(column, "")}
            variables[column] = ((*dims, "t"), values, attrs)
    text = source if source is not None else plan.sweep.model_dump_json(indent=2)
    attrs = {
        "sweep": text,
        "sweep_sha256": plan.digest,
        "base_scenario": plan.base.name,
        "mode": plan.sweep.sweep.mode,
        "axes": ",".join(a.path for a in plan.sweep.axis),
        "draws": ",".join(d.path for d in plan.sweep.draw),
        "keep": plan.sweep.sweep.keep,
        "runs": int(runs.ok.size),
        "failed": int(np.count_nonzero(~runs.ok)),
        "frictionlab_version": __version__,
    }
    return xr.Dataset(variables, coords=coords, attrs=attrs)


def save_dataset(dataset: xr.Dataset, folder: str | Path, fmt: str = "netcdf") -> Path:
    """Write ``dataset`` into ``folder`` as ``results.nc`` or ``results.zarr``, atomically.

    netCDF-4 through h5netcdf; Zarr format 2 (its fixed-width text, ``status`` and
    ``reason``, has a specification there, not yet in format 3), staged beside its
    destination and swapped in whole (:func:`~frictionlab.io.atomic.atomic_directory`).

    Raises
    ------
    ParameterError
        ``fmt`` is not one of :data:`FORMATS`.
    """
    if fmt not in FORMATS:
        raise ParameterError(f"format must be one of {', '.join(FORMATS)}, not {fmt!r}")
    path = Path(folder) / FORMATS[fmt]
    dataset = with_units_spelled(dataset, udunits)  # files spell units as UDUNITS reads them (CF)
    if fmt == "netcdf":
        with atomic_path(path) as tmp:
            dataset.to_netcdf(tmp, engine="h5netcdf")
        return path
    with atomic_directory(path) as staging:
        dataset.to_zarr(staging / "data", mode="w", zarr_format=2, consolidated=True)
        for item in (staging / "data").iterdir():
            item.rename(staging / item.name)
        (staging / "data").rmdir()
    return path


def open_dataset(path: str | Path) -> xr.Dataset:
    """Read a sweep's ``results.nc`` or ``results.zarr`` back, loaded into memory."""
    path = Path(path)
    if path.suffix == ".zarr":
        with xr.open_zarr(path, consolidated=True) as ds:
            return with_units_spelled(ds.load(), from_udunits)
    with xr.open_dataset(path, engine="h5netcdf") as ds:
        return with_units_spelled(ds.load(), from_udunits)
