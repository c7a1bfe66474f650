"""Files in and out: atomic writes, simulation results."""

from frictionlab.io.atomic import atomic_directory, atomic_path, write_text_atomic
from frictionlab.io.results import save_result, write_metrics_json

__all__ = [
    "atomic_directory",
    "atomic_path",
    "save_result",
    "write_metrics_json",
    "write_text_atomic",
]
