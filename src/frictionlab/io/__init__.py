"""Files in and out: measured logs, atomic writes, simulation results."""

from frictionlab.io.atomic import atomic_directory, atomic_path, write_text_atomic
from frictionlab.io.logs import AXES, Axis, LogError, MeasuredLog, parse_columns, read_log
from frictionlab.io.results import save_result, write_metrics_json

__all__ = [
    "AXES",
    "Axis",
    "LogError",
    "MeasuredLog",
    "atomic_directory",
    "atomic_path",
    "parse_columns",
    "read_log",
    "save_result",
    "write_metrics_json",
    "write_text_atomic",
]
