"""Named numeric columns in a CSV or MATLAB ``.mat`` file: read (a sampled reference) and
written (:func:`write_columns`: the files of ``frictionlab experiment``).

The files are read by the measured logs' readers (:mod:`frictionlab.io._logformats`): a
CSV file has a header row of names (delimiter sniffed, a UTF-8 byte-order mark allowed)
and one number per cell; a ``.mat`` file (v4–v7 through scipy, v7.3 through h5py) holds
each column as a numeric vector variable. Whatever is wrong with a file, the error names
the file, and the line or the variable: :class:`ColumnFileError`, a ``ParameterError``
so that a scenario file's reference reports it as its own key's error.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ColumnFileError
from frictionlab.io._logformats import LogError, read_csv_columns, read_mat_columns
from frictionlab.io.atomic import atomic_path

__all__ = ["ColumnFileError", "read_columns", "write_columns"]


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


def write_columns(
    path: str | Path,
    columns: Mapping[str, NDArray[np.float64]],
    *,
    extra: Mapping[str, Any] | None = None,
) -> Path:
    """Write equal-length columns as a CSV (header row of names) or a ``.mat`` file, atomically.

    What :func:`read_columns` and the measured-log reader
    (:func:`frictionlab.io.logs.read_log`) read back: a CSV with ``,`` between the cells,
    one header row and each number as ``%.12g`` (12 significant digits: a time stamp
    ``k / 1000`` and a position of 20 rad at 1e-9 rad resolution are exact); a ``.mat``
    file (v5, compressed) with each column an ``n × 1`` float64 variable.

    Parameters
    ----------
    path : str or Path
        ``*.csv`` or ``*.mat``; written completely or not at all (:mod:`frictionlab.io.atomic`).
    columns : mapping of str to ndarray, each shape (n,)
        Column names (valid MATLAB names for ``.mat``) and values.
    extra : mapping, optional
        More ``.mat`` variables (text, a struct of units); ignored for CSV.

    Returns
    -------
    Path

    Raises
    ------
    ColumnFileError
        No columns, columns of different lengths, or an unknown suffix.
    """
    path = Path(path)
    if not columns:
        raise ColumnFileError(f"{path}: no columns to write")
    arrays = {name: np.asarray(v, dtype=float).ravel() for name, v in columns.items()}
    lengths = {name: v.size for name, v in arrays.items()}
    if len(set(lengths.values())) > 1:
        raise ColumnFileError(f"{path}: the columns differ in length {lengths}")
    suffix = path.suffix.lower()
    if suffix == ".csv":
        table = np.column_stack(list(arrays.values()))
        with atomic_path(path) as tmp:
            np.savetxt(tmp, table, delimiter=",", header=",".join(arrays), comments="",
                       fmt="%.12g")  # fmt: skip
    elif suffix == ".mat":
        from scipy.io import savemat

        data: dict[str, Any] = {name: v.reshape(-1, 1) for name, v in arrays.items()}
        data.update(extra or {})
        with atomic_path(path) as tmp, tmp.open("wb") as fh:
            savemat(fh, data, do_compression=True)
    else:
        raise ColumnFileError(f"{path}: unknown format {path.suffix!r}; use a .csv or .mat file")
    return path
