"""An experiment's files: the reference to run, the simulated axis's log, and the design.

Written into one folder, each file atomically (:mod:`frictionlab.io.atomic`):

* ``reference.csv`` and ``reference.mat``: ``t`` (s), ``position`` and ``velocity``
  (rad, rad/s or m, m/s): the trajectory to give the axis's position loop; or, for a
  torque drive, ``t`` and ``torque`` (N·m or N), to apply open loop;
* ``data.csv`` and ``data.mat``: the log a simulated axis gives on it, ``t``,
  ``reference`` (the position or torque reference), ``position``, ``velocity``,
  ``input`` (N·m or N), in SI units, read as
  it is by ``frictionlab estimate`` and ``estimate-map``
  (``--columns time=t,velocity=velocity,input=input``, or ``position=position`` in place
  of the velocity);
* ``experiment.json``: the design (kind, parameters with their defaults filled in,
  segments with their settle times), the simulated axis (plant, friction model,
  controller, step, noise and seed) and the column mapping to read ``data.csv`` with.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from frictionlab.io.atomic import write_text_atomic
from frictionlab.io.columns import write_columns

if TYPE_CHECKING:
    from frictionlab.estimation.experiment_data import SimulatedExperiment
    from frictionlab.estimation.experiments import ExperimentDesign

__all__ = ["DATA_COLUMNS", "POSITION_COLUMNS", "write_experiment_files"]

DATA_COLUMNS = "time=t,velocity=velocity,input=input"
"""The ``--columns`` mapping that reads ``data.csv`` with the drive's velocity (what
``estimate-map`` takes)."""
POSITION_COLUMNS = "time=t,position=position,input=input"
"""The mapping with the encoder's position instead (what ``estimate --fit-model`` takes:
the velocity is then the position's derivative, as on a drive that logs counts)."""


def _units(axis: str) -> dict[str, str]:
    rotary = axis == "rotary"
    length = "rad" if rotary else "m"
    return {
        "t": "s",
        "reference": length,
        "position": length,
        "velocity": f"{length}/s",
        "input": "N·m" if rotary else "N",
    }


def _finite(value: Any) -> Any:
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    if isinstance(value, float | np.floating):
        return float(value) if math.isfinite(value) else None
    if isinstance(value, np.integer):
        return int(value)
    return value


def write_experiment_files(
    design: ExperimentDesign, data: SimulatedExperiment | None, folder: str | Path
) -> list[Path]:
    """Write an experiment's files into ``folder`` (see the module docstring).

    Parameters
    ----------
    design : ExperimentDesign
    data : SimulatedExperiment or None
        The simulated axis's log; ``None`` writes the reference and the design only.
    folder : str or Path

    Returns
    -------
    list of Path
        The files written.
    """
    folder = Path(folder)
    units = _units(design.axis)
    reference = design.columns()
    if design.drive == "torque":
        units["reference"] = units["input"]
        units["torque"] = units["input"]
    ref_units = {k: units[k] for k in reference}
    written = [
        write_columns(folder / "reference.csv", reference),
        write_columns(folder / "reference.mat", reference, extra={"units": ref_units}),
    ]
    payload: dict[str, Any] = {"design": design.summary(), "reference_units": ref_units}
    if data is not None:
        columns = data.columns()
        written += [
            write_columns(folder / "data.csv", columns),
            write_columns(folder / "data.mat", columns, extra={"units": units}),
        ]
        payload["simulated_axis"] = data.summary()
        payload["data_units"] = units
        payload["columns"] = DATA_COLUMNS
        payload["columns_position"] = POSITION_COLUMNS
    text = json.dumps(_finite(payload), indent=2, allow_nan=False, ensure_ascii=False) + "\n"
    written.append(write_text_atomic(folder / "experiment.json", text))
    return written
