"""Files in and out: measured logs, atomic writes, simulation results and their
conversions, column files, scenario files."""

from frictionlab._lazy import exported_names, lazy_exports

# Public name -> defining module, imported on first use (frictionlab._lazy): a module
# that only writes atomically does not load numpy, scipy or pydantic with it.
_EXPORTS = {
    "OutputLockedError": "frictionlab.io.atomic",
    "atomic_directory": "frictionlab.io.atomic",
    "clean_output": "frictionlab.io.atomic",
    "atomic_path": "frictionlab.io.atomic",
    "write_text_atomic": "frictionlab.io.atomic",
    "CSV_MAX_VALUES": "frictionlab.io.results",
    "FORMATS": "frictionlab.io.results",
    "StoredTrace": "frictionlab.io.results",
    "default_format": "frictionlab.io.results",
    "read_trace": "frictionlab.io.results",
    "save_result": "frictionlab.io.results",
    "to_pandas": "frictionlab.io.results",
    "to_xarray": "frictionlab.io.results",
    "write_metrics_json": "frictionlab.io.results",
    "ColumnFileError": "frictionlab.io.columns",
    "read_columns": "frictionlab.io.columns",
    "MAX_FILE_BYTES": "frictionlab.io.scenarios",
    "load_scenario": "frictionlab.io.scenarios",
    "read_sampled": "frictionlab.io.scenarios",
    "AXES": "frictionlab.io.logs",
    "Axis": "frictionlab.io.logs",
    "LogError": "frictionlab.io.logs",
    "MeasuredLog": "frictionlab.io.logs",
    "parse_columns": "frictionlab.io.logs",
    "read_log": "frictionlab.io.logs",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = exported_names(__name__, _EXPORTS)
