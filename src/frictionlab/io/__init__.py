"""Files in and out: atomic writes, simulation results."""

from frictionlab.io.atomic import (
    OutputLockedError,
    atomic_directory,
    atomic_path,
    clean_output,
    write_text_atomic,
)
from frictionlab.io.results import save_result, write_metrics_json

__all__ = [
    "OutputLockedError",
    "atomic_directory",
    "atomic_path",
    "clean_output",
    "save_result",
    "write_metrics_json",
    "write_text_atomic",
]
