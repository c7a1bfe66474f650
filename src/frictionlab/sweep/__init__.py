"""Sweeps and Monte-Carlo runs: a sweep file, its runs in chunks, one xarray Dataset.

``docs/sweeps.md`` describes the file and the results; :func:`run_sweep` runs one
locally or on a Dask cluster, chunk by chunk, each chunk on disk as it lands.
"""

from frictionlab._lazy import exported_names, lazy_exports

# Public name -> defining module, imported on first use (frictionlab._lazy).
_EXPORTS = {
    "Axis": "frictionlab.sweep.spec",
    "Draw": "frictionlab.sweep.spec",
    "Sweep": "frictionlab.sweep.spec",
    "SweepOptions": "frictionlab.sweep.spec",
    "SweepPlan": "frictionlab.sweep.plan",
    "expand": "frictionlab.sweep.plan",
    "load_sweep": "frictionlab.sweep.spec",
    "open_dataset": "frictionlab.sweep.dataset",
    "to_dataset": "frictionlab.sweep.dataset",
    "chunk_size": "frictionlab.sweep.run",
    "run_sweep": "frictionlab.sweep.run",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = exported_names(__name__, _EXPORTS)
