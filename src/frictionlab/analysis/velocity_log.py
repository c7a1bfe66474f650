"""Read a velocity log ``(t, w)`` for the dwell-time statistics.

Two formats: a CSV file with a header row that names columns ``t`` (s) and ``w``
(rad/s) among others (the ``trace.csv`` of ``frictionlab simulate`` has
``t, r, r_f, theta, w, w_hat, a_c_hat, friction, friction_hat, u, e``), and a MATLAB
``.mat`` file with variables ``t`` and ``w``.
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import FrictionLabError

__all__ = ["VelocityLogError", "read_velocity_log"]


class VelocityLogError(FrictionLabError, ValueError):
    """A velocity log that is missing, unreadable or lacks the columns ``t`` and ``w``."""


def _read_csv(path: Path) -> dict[str, NDArray[np.float64]]:
    try:
        return _parse_csv(path)
    except UnicodeDecodeError as exc:
        raise VelocityLogError(
            f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.reason}); save the CSV as UTF-8"
        ) from None


def _parse_csv(path: Path) -> dict[str, NDArray[np.float64]]:
    with path.open(newline="", encoding="utf-8-sig") as fh:  # a UTF-8 BOM is allowed
        reader = csv.reader(fh)
        try:
            header = [name.strip() for name in next(reader)]
        except StopIteration:
            raise VelocityLogError(f"{path}: the file is empty") from None
        missing = [c for c in ("t", "w") if c not in header]
        if missing:
            raise VelocityLogError(
                f"{path}: missing column(s) {', '.join(missing)} in the header "
                f"(found: {', '.join(header) or 'none'})"
            )
        cols = {c: header.index(c) for c in ("t", "w")}
        rows: dict[str, list[float]] = {"t": [], "w": []}
        for lineno, row in enumerate(reader, start=2):
            if not row or all(not cell.strip() for cell in row):
                continue
            try:
                for name, j in cols.items():
                    rows[name].append(float(row[j]))
            except (IndexError, ValueError):
                raise VelocityLogError(f"{path}:{lineno}: not a number in column t or w") from None
    return {k: np.asarray(v) for k, v in rows.items()}


def _read_mat(path: Path) -> dict[str, NDArray[np.float64]]:
    from scipy.io import loadmat

    try:
        data = loadmat(path)
    except Exception as exc:  # scipy raises several types for a bad file
        raise VelocityLogError(f"{path}: cannot read as a MATLAB .mat file ({exc})") from None
    missing = [c for c in ("t", "w") if c not in data]
    if missing:
        found = ", ".join(k for k in data if not k.startswith("__"))
        raise VelocityLogError(
            f"{path}: missing variable(s) {', '.join(missing)} (found: {found or 'none'})"
        )
    return {c: np.asarray(data[c], dtype=float).ravel() for c in ("t", "w")}


def read_velocity_log(path: str | Path) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Time and velocity from a CSV (header with ``t`` and ``w``) or a ``.mat`` file.

    Parameters
    ----------
    path : str or Path
        ``*.mat`` is read with ``scipy.io.loadmat``; anything else as CSV.

    Returns
    -------
    t : ndarray, shape (n,)
        s.
    w : ndarray, shape (n,)
        rad/s.

    Raises
    ------
    VelocityLogError
        Missing file, a folder, a CSV that is not UTF-8 text, missing columns or
        variables, non-numeric cells, fewer than two
        samples, unequal lengths, or ``t`` not strictly increasing.
    """
    path = Path(path)
    if path.is_dir():
        raise VelocityLogError(f"{path}: is a directory, not a file")
    if not path.is_file():
        raise VelocityLogError(f"{path}: no such file")
    data = _read_mat(path) if path.suffix.lower() == ".mat" else _read_csv(path)
    t, w = data["t"], data["w"]
    if t.size != w.size:
        raise VelocityLogError(f"{path}: t and w have different lengths ({t.size}, {w.size})")
    if t.size < 2:
        raise VelocityLogError(f"{path}: need at least two samples, found {t.size}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
        raise VelocityLogError(f"{path}: t and w must be finite numbers")
    if np.any(np.diff(t) <= 0.0):
        raise VelocityLogError(f"{path}: t must be strictly increasing")
    return t, w
