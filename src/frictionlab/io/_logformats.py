"""Raw readers of measured logs: CSV (delimiter sniffed, header row) and MATLAB ``.mat``.

Each reader returns only the requested columns, as float64 arrays, each read once: a
CSV goes through pandas' C parser with ``usecols`` (the other columns are skipped while
tokenising), a ``.mat`` file through ``scipy.io.loadmat(variable_names=...)`` (v4–v7)
or h5py (v7.3, HDF5). What is wrong is reported by :class:`LogError` with the file and
the line (CSV) or the variable (``.mat``). Validation of the values (NaN, time) is the
caller's, in :mod:`frictionlab.io.logs`.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import FrictionLabError

__all__ = ["LogError", "read_csv_columns", "read_mat_columns", "sniff_delimiter"]

_CANDIDATES = (",", ";", "\t", "|")
_SNIFF_LINES = 20


class LogError(FrictionLabError, ValueError):
    """A measured log that cannot be used as it is: the message names the file and the
    line, row or column at fault, and the opt-in repair where there is one."""


def _head_lines(path: Path, count: int) -> list[str]:
    lines: list[str] = []
    try:
        with path.open(encoding="utf-8-sig", newline="") as fh:
            for line in fh:
                if line.strip():
                    lines.append(line.rstrip("\r\n"))
                if len(lines) >= count:
                    break
    except UnicodeDecodeError as exc:
        raise LogError(
            f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.reason}); save the CSV as UTF-8"
        ) from None
    return lines


def sniff_delimiter(lines: list[str]) -> str | None:
    """The delimiter of a CSV from its first lines; ``None`` means runs of whitespace.

    A candidate (``,`` ``;`` tab ``|``) qualifies when it occurs in the header and the
    same number of times on every one of the first lines; of those the one with the
    most fields wins. Without one, whitespace-separated fields are assumed when the
    header has several words, else a single column (``","``).
    """
    if not lines:
        return ","
    best, best_count = None, 0
    for cand in _CANDIDATES:
        count = lines[0].count(cand)
        if count > best_count and all(line.count(cand) == count for line in lines[1:]):
            best, best_count = cand, count
    if best is not None:
        return best
    return None if len(lines[0].split()) > 1 else ","


def read_csv_columns(path: Path, names: list[str]) -> dict[str, NDArray[np.float64]]:
    """The columns ``names`` of the CSV ``path`` (header row first) as float64 arrays.

    Blank lines are kept as rows of missing values, so that the row of a value is its
    line in the file minus one (the header is line 1).
    """
    import pandas as pd

    lines = _head_lines(path, _SNIFF_LINES)
    if not lines:
        raise LogError(f"{path}: the file is empty")
    sep = sniff_delimiter(lines)
    header = [h.strip() for h in (lines[0].split(sep) if sep else lines[0].split())]
    missing = [n for n in names if n not in header]
    if missing:
        shown = "none" if not any(header) else ", ".join(header)
        raise LogError(
            f"{path}: missing column(s) {', '.join(missing)} in the header (found: {shown})"
        )
    if sep is not None:
        _check_field_counts(path, sep, len(header))  # refuses a NUL byte on its way
    else:
        _refuse_nul_bytes(path)
    index = {n: header.index(n) for n in names}
    wanted = sorted(set(index.values()))
    kwargs = {
        "sep": sep if sep is not None else r"\s+",
        "header": 0,
        "usecols": wanted,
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
        raise _locate_non_number(path, kwargs, header, wanted) from None
    out = {}
    for name, j in index.items():
        out[name] = frame.iloc[:, wanted.index(j)].to_numpy(dtype=np.float64)
    return out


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


def _check_field_counts(path: Path, sep: str, n_fields: int) -> None:
    """Refuse a row with more or fewer fields than the header (its values would shift).

    pandas does not check rows when it reads only some columns; a count of delimiters and
    line ends in binary chunks (fast) says whether every line has ``n_fields`` fields, and
    only when it does not (or blank lines or quotes blur the count) are the lines read one
    by one to find the first wrong one.
    """
    import csv

    delimiter, newline = sep.encode(), b"\n"
    seps = lines = 0
    last = b""
    with path.open("rb") as fh:
        while chunk := fh.read(1 << 24):
            if b"\0" in chunk:
                _refuse_nul_bytes(path)  # raises, naming the line
            seps += chunk.count(delimiter)
            lines += chunk.count(newline)
            last = chunk[-1:]
    if last not in (b"\n", b""):
        lines += 1  # a last line without its line end
    if seps == (n_fields - 1) * lines:
        return
    with path.open(encoding="utf-8-sig", newline="") as fh:
        for lineno, row in enumerate(csv.reader(fh, delimiter=sep), start=1):
            if row and any(cell.strip() for cell in row) and len(row) != n_fields:
                raise LogError(
                    f"{path}:{lineno}: {len(row)} fields, the header has {n_fields}; a "
                    "missing or extra delimiter would shift the values"
                )


def _locate_non_number(path: Path, kwargs: dict, header: list[str], wanted: list[int]) -> LogError:
    """The first cell that is not a number, found by a second, text-only pass (error path)."""
    import pandas as pd

    start = 0
    for chunk in pd.read_csv(path, dtype=str, chunksize=1_000_000, keep_default_na=False, **kwargs):
        for k, j in enumerate(wanted):
            text = chunk.iloc[:, k].str.strip()
            values = pd.to_numeric(text, errors="coerce")
            bad = values.isna() & (text != "") & ~text.str.lower().isin(["nan", "na", "n/a"])
            if bad.any():
                row = int(np.argmax(bad.to_numpy()))
                return LogError(
                    f"{path}:{start + row + 2}: column {header[j]!r} holds "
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
