"""Read named numeric columns from a CSV or MATLAB ``.mat`` file (a sampled reference).

The files are read by the measured logs' readers (:mod:`frictionlab.io._logformats`): a
CSV file has a header row of names (delimiter sniffed, a UTF-8 byte-order mark allowed)
and one number per cell; a ``.mat`` file (v4–v7 through scipy, v7.3 through h5py) holds
each column as a numeric vector variable. Whatever is wrong with a file, the error names
the file, and the line or the variable: :class:`ColumnFileError`, a ``ParameterError``
so that a scenario file's reference reports it as its own key's error.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError
from frictionlab.io._logformats import LogError, read_csv_columns, read_mat_columns

__all__ = ["ColumnFileError", "read_columns"]


class ColumnFileError(ParameterError):
    """A column file that is missing, unreadable, or lacks or garbles a named column."""


def read_columns(path: str | Path, names: Sequence[str]) -> dict[str, NDArray[np.float64]]:
    """The columns ``names`` of a CSV or ``.mat`` file, as float arrays of one length.

    Parameters
    ----------
    path : str or Path
        ``*.csv`` or ``*.mat``.
    names : sequence of str
        Column names (CSV header) or variable names (``.mat``).

    Returns
    -------
    dict of str to ndarray, each shape (n,)

    Raises
    ------
    ColumnFileError
        The file is missing or not of its suffix's format, a name is missing, a value is
        not a finite number, or the columns differ in length.
    """
    path = Path(path)
    if not path.is_file():
        what = "is a folder" if path.is_dir() else "does not exist"
        raise ColumnFileError(f"{path} {what}")
    readers = {".csv": read_csv_columns, ".mat": read_mat_columns}
    reader = readers.get(path.suffix.lower())
    if reader is None:
        raise ColumnFileError(f"{path}: unknown format {path.suffix!r}; use a .csv or .mat file")
    try:
        columns = reader(path, list(names))
    except LogError as exc:  # the measured-log readers' own, already naming file and line
        raise ColumnFileError(str(exc)) from None
    for name, values in columns.items():
        bad = np.flatnonzero(~np.isfinite(values))
        if bad.size:
            raise ColumnFileError(
                f"{path}: column {name!r} holds a non-finite value ({float(values[bad[0]])!r}) "
                f"at sample {bad[0] + 1}"
            )
    lengths = {name: v.size for name, v in columns.items()}
    if len(set(lengths.values())) > 1:
        raise ColumnFileError(f"{path}: the columns differ in length {lengths}")
    return columns
