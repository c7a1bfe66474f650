"""Scenario files in: a TOML scenario (:mod:`frictionlab.sim.scenario` describes its
tables) and a sampled reference's column file.

Reading files is the ``io`` layer's; ``sim`` validates what is read
(:meth:`~frictionlab.sim.scenario.Scenario.from_dict`) and imports nothing of ``io``.
"""

from __future__ import annotations

import tomllib
from pathlib import Path
from typing import Any

from frictionlab.errors import ParameterError
from frictionlab.io.columns import ColumnFileError, read_columns
from frictionlab.sim.reference import Sampled
from frictionlab.sim.scenario import Scenario

__all__ = ["MAX_FILE_BYTES", "load_scenario", "read_sampled"]

MAX_FILE_BYTES = 64 * 2**20
"""Largest scenario file read, bytes (a sampled reference of about a million points)."""


def read_sampled(path: str | Path, column: str, *, time_column: str = "t") -> Sampled:
    """A sampled reference from a column of a CSV or MATLAB ``.mat`` file.

    Parameters
    ----------
    path : str or Path
        ``*.csv`` with a header row of names, or ``*.mat`` (v4–v7.3) with vector
        variables (:func:`frictionlab.io.columns.read_columns`).
    column : str
        The positions, rad.
    time_column : str
        The sample times, s, strictly increasing (default ``t``, as in the
        ``trace.csv`` of ``frictionlab simulate``).

    Returns
    -------
    Sampled

    Raises
    ------
    ColumnFileError
        A missing or malformed file or column (a :class:`ParameterError`).
    ParameterError
        Samples a sampled reference refuses (fewer than two, times not increasing).
    """
    columns = read_columns(path, [time_column, column])
    return Sampled.from_arrays(columns[time_column], columns[column])


#: Keys of a sampled reference read from a file.
_FILE_KEYS = ("kind", "file", "column", "time_column")


def _resolve_reference_file(data: Any, base: Path | None, source: str) -> Any:
    """``data`` with a ``[reference]`` ``file``/``column`` replaced by the samples read."""
    ref = data.get("reference") if isinstance(data, dict) else None
    if not (isinstance(ref, dict) and ref.get("kind") == "sampled" and "file" in ref):
        return data
    extra = [k for k in ref if k not in _FILE_KEYS]
    if extra:
        given = " and ".join(extra) if set(extra) <= {"t", "r"} else ", ".join(extra)
        raise ParameterError(
            f"{source}: reference.sampled.{extra[0]}: unknown parameter beside file "
            f"(got {given}); allowed with a file: {', '.join(_FILE_KEYS)}"
        )
    for key in ("file", "column", "time_column"):
        if key in ref and not isinstance(ref[key], str):
            raise ParameterError(f"{source}: reference.{key}: must be a string (got {ref[key]!r})")
    if "column" not in ref:
        raise ParameterError(
            f"{source}: reference.column: missing; the column of positions (rad) in {ref['file']}"
        )
    path = Path(ref["file"]).expanduser()
    if not path.is_absolute() and base is not None:
        path = base / path
    try:
        sampled = read_sampled(path, ref["column"], time_column=ref.get("time_column", "t"))
    except ColumnFileError as exc:  # names the file already
        raise ParameterError(f"{source}: reference.file: {exc}") from None
    except ParameterError as exc:  # the samples themselves, e.g. times not increasing
        raise ParameterError(f"{source}: reference.file: {path}: {exc}") from None
    return {**data, "reference": sampled}


def load_scenario(path: str | Path, *, settings: dict[str, float | str] | None = None) -> Scenario:
    """Read a TOML scenario file.

    Parameters
    ----------
    path : str or Path
        A UTF-8 TOML file of at most :data:`MAX_FILE_BYTES` bytes.
    settings : dict, optional
        Values that replace the file's ``[settings]`` (``dt``, ``t_end``, ``output_rate``)
        before it is validated, so that a ``dt`` the override replaces is not checked.

    Raises
    ------
    ParameterError
        No such file (or a folder), a file that cannot be read, not UTF-8 text, too
        large, invalid or too deeply nested TOML, an unknown key, a wrong type or a value
        out of range; the message names the file and the key.

    References
    ----------
    ``scenarios/`` (a commented example file); ``docs/architecture.md``.
    """
    path = Path(path)
    if not path.is_file():
        what = "is a folder" if path.is_dir() else "does not exist"
        raise ParameterError(f"{path} {what}: no scenario file there")
    if path.stat().st_size > MAX_FILE_BYTES:
        raise ParameterError(
            f"{path}: {path.stat().st_size} bytes; a scenario file has at most "
            f"{MAX_FILE_BYTES} bytes"
        )
    try:
        raw = path.read_bytes()
    except OSError as exc:  # no permission, a device error
        raise ParameterError(f"{path}: cannot read the scenario file ({exc.strerror})") from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        utf16 = " (it looks like UTF-16)" if raw[:2] in (b"\xff\xfe", b"\xfe\xff") else ""
        raise ParameterError(
            f"{path}: not UTF-8 text{utf16}: byte {exc.start} is {raw[exc.start]:#04x}; "
            "save the scenario file as UTF-8"
        ) from None
    try:
        data = tomllib.loads(text.removeprefix("\ufeff"))
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"{path}: invalid TOML: {exc}") from None
    except RecursionError:
        raise ParameterError(f"{path}: invalid TOML: arrays or tables nested too deeply") from None
    if settings:
        table = data.setdefault("settings", {})
        if isinstance(table, dict):
            table.update(settings)
    data.setdefault("name", path.stem)
    try:
        data = _resolve_reference_file(data, path.parent, str(path))
        return Scenario.from_dict(data, source=str(path))
    except RecursionError:
        raise ParameterError(f"{path}: values nested too deeply") from None
