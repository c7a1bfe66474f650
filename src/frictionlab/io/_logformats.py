"""Raw readers of measured logs: CSV (a recorder export: :mod:`frictionlab.io._exports`)
and MATLAB ``.mat``.

Each reader returns only the requested columns, as float64 arrays, each read once: a
CSV goes through pandas' C parser with ``usecols`` (the other columns are skipped while
tokenising), a ``.mat`` file through ``scipy.io.loadmat(variable_names=...)`` (v4–v7)
or h5py (v7.3, HDF5). What is wrong is reported by :class:`LogError` with the file and
the line (CSV) or the variable (``.mat``). Validation of the values (NaN, time) is the
caller's, in :mod:`frictionlab.io.logs`.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import LogError

if TYPE_CHECKING:
    from frictionlab.io._exports import CsvLayout

__all__ = ["CsvColumns", "LogError", "read_csv_columns", "read_csv_export", "read_mat_columns"]


@dataclass(frozen=True)
class CsvColumns:
    """Columns read from a CSV, with where they came from.

    Attributes
    ----------
    columns : dict of str to ndarray
        Spec (name or index digits) -> float64 values, one per data row.
    layout : CsvLayout
        Header, units row, metadata, delimiter, decimal mark, first data line.
    positions : dict of str to int
        Spec -> 0-based column position.
    """

    columns: dict[str, NDArray[np.float64]]
    layout: CsvLayout
    positions: dict[str, int]

    def unit(self, spec: str) -> str:
        """The units row's cell of a column, ``""`` without one."""
        units = self.layout.units
        return "" if units is None else units[self.positions[spec]]


def read_csv_columns(path: Path, names: list[str]) -> dict[str, NDArray[np.float64]]:
    """The columns ``names`` (header names or 0-based indices) of the CSV ``path``.

    See :func:`read_csv_export`, which also returns the layout (units row, metadata).
    """
    return read_csv_export(path, names).columns


def read_csv_export(path: Path, names: list[str]) -> CsvColumns:
    """The columns ``names`` of a CSV (a recorder export or a plain table) as float64.

    The layout (metadata lines, header, units row, delimiter, decimal commas) is found
    by :func:`frictionlab.io._exports.sniff_layout`. Blank lines in the data are kept as
    rows of missing values, so that row ``k`` is line ``first_data_line + k``.
    """
    import pandas as pd

    from frictionlab.io._exports import column_positions, sniff_layout

    layout = sniff_layout(path)
    positions = column_positions(path, layout, names)
    sep = layout.delimiter
    widest = len(layout.header)
    if sep is not None:
        widest = max(widest, _check_field_counts(path, sep, layout, positions))  # refuses NUL
    else:
        _refuse_nul_bytes(path)
    wanted = sorted(set(positions.values()))
    # pandas is fastest with the header line as its header (a plain CSV: as before);
    # numbered columns otherwise (a units row above the data, rows wider than the header).
    plain = layout.units is None and widest == len(layout.header) == layout.header_width
    kwargs = {
        "sep": sep if sep is not None else r"\s+",
        "header": 0 if plain else None,
        "names": None if plain else list(range(widest)),
        "skiprows": layout.header_line - 1 if plain else layout.first_data_line - 1,
        "usecols": wanted,
        "decimal": layout.decimal,
        "encoding": "utf-8-sig",
        "skip_blank_lines": False,
        "engine": "c",
    }
    try:
        frame = pd.read_csv(path, dtype=np.float64, **kwargs)
    except UnicodeDecodeError as exc:
        raise LogError(f"{path}: not a UTF-8 text file ({exc.reason}); save it as UTF-8") from None
    except pd.errors.ParserError as exc:
        raise LogError(f"{path}: {str(exc).strip()}") from None
    except ValueError:
        raise _locate_non_number(path, kwargs, layout, wanted) from None
    out = {}
    for name, j in positions.items():
        out[name] = frame.iloc[:, wanted.index(j)].to_numpy(dtype=np.float64)
    return CsvColumns(out, layout, positions)


def _refuse_nul_bytes(path: Path) -> None:
    """Refuse a NUL byte anywhere: no text CSV holds one (a binary or damaged file does),
    and pandas would read past it in a column that is not mapped."""
    lines = 1
    with path.open("rb") as fh:
        while chunk := fh.read(1 << 24):
            at = chunk.find(b"\0")
            if at >= 0:
                line = lines + chunk.count(b"\n", 0, at)
                raise LogError(
                    f"{path}:{line}: a NUL byte (\\x00); a text CSV holds none: the file is "
                    "binary or damaged"
                )
            lines += chunk.count(b"\n")


def _check_field_counts(path: Path, sep: str, layout: CsvLayout, positions: dict) -> int:
    """Refuse a data row whose values would shift; return the most fields of a row.

    A row may have the header's number of fields, fewer when the missing ones are
    trailing and not read (an empty notes column), or more when the extra ones are
    empty (trailing delimiters). pandas does not check rows when it reads only some
    columns; a count of delimiters and line ends in binary chunks (fast) says whether
    every data line has the header's count, and only when it does not (or blank lines
    or quotes blur the count) are the lines read one by one.
    """
    import csv

    n_fields = len(layout.header)
    needed = max(positions.values()) + 1
    delimiter, newline = sep.encode(), b"\n"
    seps = lines = 0
    last = b""
    with path.open("rb") as fh:
        for _ in range(layout.first_data_line - 1):
            fh.readline()
        while chunk := fh.read(1 << 24):
            if b"\0" in chunk:
                _refuse_nul_bytes(path)  # raises, naming the line
            seps += chunk.count(delimiter)
            lines += chunk.count(newline)
            last = chunk[-1:]
    if last not in (b"\n", b""):
        lines += 1  # a last line without its line end
    if seps == (n_fields - 1) * lines:
        return n_fields
    widest = n_fields
    with path.open(encoding="utf-8-sig", newline="") as fh:
        rows = csv.reader(fh, delimiter=sep)
        for lineno, row in enumerate(rows, start=1):
            if lineno < layout.first_data_line or not any(cell.strip() for cell in row):
                continue
            widest = max(widest, len(row))
            filled = len(row)
            while filled and not row[filled - 1].strip():
                filled -= 1
            if filled > n_fields or len(row) < needed:
                raise LogError(
                    f"{path}:{lineno}: {filled if filled > n_fields else len(row)} fields, "
                    f"the header has {n_fields}; a missing or extra delimiter would shift "
                    "the values"
                )
    return widest


def _locate_non_number(path: Path, kwargs: dict, layout: CsvLayout, wanted: list[int]) -> LogError:
    """The first cell that is not a number, found by a second, text-only pass (error path)."""
    import pandas as pd

    kwargs = {k: v for k, v in kwargs.items() if k != "decimal"}
    start = 0
    for chunk in pd.read_csv(path, dtype=str, chunksize=1_000_000, keep_default_na=False, **kwargs):
        for k, j in enumerate(wanted):
            text = chunk.iloc[:, k].str.strip()
            numeric = text.str.replace(",", ".", regex=False) if layout.decimal == "," else text
            values = pd.to_numeric(numeric, errors="coerce")
            bad = values.isna() & (text != "") & ~text.str.lower().isin(["nan", "na", "n/a"])
            if bad.any():
                row = int(np.argmax(bad.to_numpy()))
                name = layout.header[j] or f"column {j}"
                return LogError(
                    f"{path}:{layout.first_data_line + start + row}: column {name!r} holds "
                    f"{text.iloc[row]!r}, not a number"
                )
        start += len(chunk)
    return LogError(f"{path}: a cell is not a number")  # pandas disagreed with to_numeric


def _mat_variables(path: Path) -> list[str]:
    from scipy.io import whosmat

    return [name for name, _shape, _cls in whosmat(path)]


def read_mat_columns(path: Path, names: list[str]) -> dict[str, NDArray[np.float64]]:
    """The variables ``names`` of a MATLAB file, each flattened to a float64 vector.

    v4–v7 files are read with ``scipy.io.loadmat``; v7.3 (HDF5) with h5py.
    """
    import h5py

    if h5py.is_hdf5(path):
        return _read_mat73(path, names)
    from scipy.io import loadmat

    try:
        present = _mat_variables(path)
        missing = [n for n in names if n not in present]
        if missing:
            raise LogError(
                f"{path}: missing variable(s) {', '.join(missing)} "
                f"(found: {', '.join(present) or 'none'})"
            )
        data = loadmat(path, variable_names=names)
    except LogError:
        raise
    except Exception as exc:  # scipy raises several types for a file it cannot read
        raise LogError(f"{path}: cannot read as a MATLAB .mat file ({exc})") from None
    return {n: _as_vector(path, n, data[n]) for n in names}


def _read_mat73(path: Path, names: list[str]) -> dict[str, NDArray[np.float64]]:
    try:
        return _read_hdf5(path, names)
    except OSError as exc:  # h5py's word for a truncated or damaged file
        raise LogError(
            f"{path}: cannot read as a MATLAB v7.3 (HDF5) file, it is truncated or damaged "
            f"({exc})"
        ) from None


def _read_hdf5(path: Path, names: list[str]) -> dict[str, NDArray[np.float64]]:
    import h5py

    with h5py.File(path, "r") as fh:
        present = [k for k in fh if not k.startswith("#") and isinstance(fh[k], h5py.Dataset)]
        missing = [n for n in names if n not in present]
        if missing:
            raise LogError(
                f"{path}: missing variable(s) {', '.join(missing)} "
                f"(found: {', '.join(present) or 'none'})"
            )
        # MATLAB stores column-major, so a n×1 vector is a (1, n) dataset; flattening
        # either way gives the same vector.
        return {n: _as_vector(path, n, fh[n][()]) for n in names}


def _as_vector(path: Path, name: str, value: object) -> NDArray[np.float64]:
    array = np.asarray(value)
    if array.dtype.kind not in "biuf":
        raise LogError(f"{path}: variable {name!r} is not numeric ({array.dtype})")
    if array.ndim > 1 and sum(s > 1 for s in array.shape) > 1:
        raise LogError(f"{path}: variable {name!r} is a {array.shape} matrix, not a vector")
    return np.ascontiguousarray(array, dtype=np.float64).ravel()
