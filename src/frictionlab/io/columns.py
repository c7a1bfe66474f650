"""Read named numeric columns from a CSV or MATLAB ``.mat`` file (a sampled reference).

A CSV file has a header row of names and one number per cell (a UTF-8 byte-order mark is
allowed, blank lines are skipped); a ``.mat`` file (MATLAB v5/v7, as ``scipy.io.loadmat``
reads it) holds each column as a real numeric vector variable. Whatever is wrong with a
file, the error names the file, and the line or the variable: :class:`ColumnFileError`.
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError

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
    suffix = path.suffix.lower()
    if suffix == ".csv":
        columns = _read_csv(path, names)
    elif suffix == ".mat":
        columns = _read_mat(path, names)
    else:
        raise ColumnFileError(f"{path}: unknown format {path.suffix!r}; use a .csv or .mat file")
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


def _read_csv(path: Path, names: Sequence[str]) -> dict[str, NDArray[np.float64]]:
    try:
        with path.open(newline="", encoding="utf-8-sig") as fh:
            return _parse_csv(path, csv.reader(fh), names)
    except UnicodeDecodeError as exc:
        raise ColumnFileError(
            f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.reason}); save it as UTF-8"
        ) from None
    except csv.Error as exc:
        raise ColumnFileError(f"{path}: not a CSV file ({exc})") from None


def _parse_csv(path: Path, reader, names: Sequence[str]) -> dict[str, NDArray[np.float64]]:
    header = None
    for row in reader:
        if any(cell.strip() for cell in row):
            header = [cell.strip() for cell in row]
            break
    if header is None:
        raise ColumnFileError(f"{path}: the file is empty")
    missing = [n for n in names if n not in header]
    if missing:
        raise ColumnFileError(
            f"{path}: no column {', '.join(map(repr, missing))} in the header "
            f"(found: {', '.join(map(repr, header[:20]))})"
        )
    index = {n: header.index(n) for n in names}
    values: dict[str, list[float]] = {n: [] for n in names}
    for row in reader:
        if not any(cell.strip() for cell in row):
            continue
        line = reader.line_num
        for name, j in index.items():
            if j >= len(row):
                raise ColumnFileError(
                    f"{path}:{line}: {len(row)} cells, no value for column {name!r}"
                )
            try:
                values[name].append(float(row[j]))
            except ValueError:
                shown = row[j].strip()[:40]
                raise ColumnFileError(
                    f"{path}:{line}: column {name!r}: not a number ({shown!r})"
                ) from None
    return {n: np.asarray(v, dtype=float) for n, v in values.items()}


def _read_mat(path: Path, names: Sequence[str]) -> dict[str, NDArray[np.float64]]:
    from scipy.io import loadmat

    try:
        data = loadmat(path)
    except NotImplementedError:  # scipy's answer to a v7.3 (HDF5) file
        raise ColumnFileError(
            f"{path}: a MATLAB v7.3 (HDF5) file; save it with save(..., '-v7')"
        ) from None
    except Exception as exc:  # scipy raises several types for a file that is not .mat
        raise ColumnFileError(f"{path}: cannot read as a MATLAB .mat file ({exc})") from None
    found = [k for k in data if not k.startswith("__")]
    missing = [n for n in names if n not in data]
    if missing:
        raise ColumnFileError(
            f"{path}: no variable {', '.join(map(repr, missing))} "
            f"(found: {', '.join(map(repr, found[:20])) or 'none'})"
        )
    columns = {}
    for name in names:
        value = np.asarray(data[name])
        if value.dtype.kind not in "iuf" or value.size < 1 or max(value.shape) != value.size:
            raise ColumnFileError(
                f"{path}: variable {name!r} must be a real numeric vector "
                f"(it is {value.dtype} of shape {value.shape})"
            )
        columns[name] = value.astype(float).ravel()
    return columns
