"""Measured logs in: position or velocity and the drive's input against time.

One reader, :func:`read_log`, serves every command that takes a recorded signal
(``frictionlab estimate``, ``frictionlab stability --velocity-log``). It reads a CSV
(any of ``,`` ``;`` tab ``|`` or whitespace as delimiter, a header row) or a MATLAB
``.mat`` file (v5 with scipy, v7.3/HDF5 with h5py), maps the file's columns onto the
roles ``time``, ``position`` or ``velocity``, ``input`` and ``reference`` (a position
loop's, optional), scales the input by a gain (``u = gain · column``, e.g. EMPS's
``gtau`` in N/V) and checks what the estimators assume: finite values, strictly
increasing and uniform time, enough samples. What fails is a :class:`LogError` naming
the line (CSV), the row (``.mat``, from 1 as in MATLAB) or the column; duplicated rows
can be dropped on request (``drop_duplicates``), nothing else is repaired silently.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import bounded_repr
from frictionlab.io._logformats import LogError, read_csv_export, read_mat_columns

__all__ = [
    "AXES",
    "ROLES",
    "Axis",
    "LogError",
    "MeasuredLog",
    "parse_columns",
    "read_log",
]

ROLES = ("time", "position", "velocity", "input", "reference")
"""Roles a log column can take in a column mapping."""

GAP_FACTOR = 1.5
"""A time step of at least this many sample times is a gap (samples are missing)."""

DEFAULT_TIME_TOLERANCE = 0.01
"""Default tolerance of a time step, as a fraction of the sample time (1 %)."""


@dataclass(frozen=True)
class Axis:
    """Kind of axis and the SI units of its quantities.

    Attributes
    ----------
    kind : str
        ``"rotary"`` or ``"linear"``.
    position, velocity, acceleration, force, inertia, viscous : str
        Units: rad, rad/s, rad/s², N·m, kg·m², N·m·s/rad (rotary); m, m/s, m/s², N, kg,
        N·s/m (linear).
    force_name, inertia_name : str
        ``"torque"``/``"force"`` and ``"inertia"``/``"mass"``, for labels.
    """

    kind: str
    position: str
    velocity: str
    acceleration: str
    force: str
    inertia: str
    viscous: str
    force_name: str
    inertia_name: str

    def unit(self, term: str) -> str:
        """Unit of an identified term: ``inertia``, ``viscous`` or a force-like term."""
        if term == "inertia":
            return self.inertia
        if term == "viscous":
            return self.viscous
        return self.force


AXES: dict[str, Axis] = {
    "rotary": Axis(
        "rotary", "rad", "rad/s", "rad/s²", "N·m", "kg·m²", "N·m·s/rad", "torque", "inertia"
    ),
    "linear": Axis("linear", "m", "m/s", "m/s²", "N", "kg", "N·s/m", "force", "mass"),
}


@dataclass(frozen=True, eq=False)
class MeasuredLog:
    """A checked log: uniform time, one motion signal, optionally the scaled input.

    Attributes
    ----------
    path : Path
    t : ndarray, shape (n,)
        Time, s, strictly increasing.
    sample_time : float
        ``(t[-1] − t[0]) / (n − 1)``, s.
    position, velocity : ndarray, shape (n,) or None
        Exactly one is given: position in ``axis.position``, velocity in ``axis.velocity``.
    input : ndarray, shape (n,) or None
        ``input_gain · column``, in ``axis.force``.
    columns : dict
        Role -> column (or variable) name, as mapped.
    input_gain : float
        The gain applied to the input column.
    axis : Axis
    repairs : tuple of str
        The opt-in repairs that were applied, in words (empty when none).
    units : dict of str to str
        Role -> the unit the column was written in (from the units row or the
        ``*_unit`` options), for the roles that name one; the arrays are in SI.
    metadata : dict of str to str
        The ``Key:;value`` lines above a CSV's header.
    reference : ndarray, shape (n,) or None
        The position loop's reference (role ``reference``), converted as the position.
    """

    path: Path
    t: NDArray[np.float64]
    sample_time: float
    position: NDArray[np.float64] | None
    velocity: NDArray[np.float64] | None
    input: NDArray[np.float64] | None
    columns: dict[str, str]
    input_gain: float
    axis: Axis
    repairs: tuple[str, ...] = ()
    units: dict[str, str] = field(default_factory=dict)
    metadata: dict[str, str] = field(default_factory=dict)
    reference: NDArray[np.float64] | None = None

    @property
    def n_samples(self) -> int:
        """Number of samples."""
        return int(self.t.size)


def parse_columns(spec: str | Mapping[str, str]) -> dict[str, str]:
    """Parse a column mapping ``"time=t,position=qm,input=vir"`` into a dict.

    A name of digits only is a 0-based column index of a CSV (``time=0,velocity=1``).

    Raises
    ------
    LogError
        An unknown role, an entry without ``=``, a name that is empty or not a string, a
        role given twice, one column for two roles, both or neither of ``position`` and
        ``velocity``, or no ``time``.
    """
    if isinstance(spec, Mapping):
        # an int value is a column index, as the digits of the text form
        pairs = [
            (role, str(name) if isinstance(name, int) and not isinstance(name, bool) else name)
            for role, name in spec.items()
        ]
    else:
        pairs = []
        for item in (s.strip() for s in spec.split(",")):
            if not item:
                continue
            role, sep, name = (part.strip() for part in item.partition("="))
            if not sep:
                raise LogError(f"--columns: {item!r} is not ROLE=NAME (roles: {', '.join(ROLES)})")
            pairs.append((role, name))
    columns: dict[str, str] = {}
    for role, name in pairs:
        if role not in ROLES:
            raise LogError(
                f"--columns: unknown role {bounded_repr(role)}; allowed: {', '.join(ROLES)}"
            )
        if not isinstance(name, str):
            raise LogError(
                f"--columns: role {role!r} needs a column name (a string); got "
                f"{bounded_repr(name)}"
            )
        if not name:
            raise LogError(f"--columns: role {role!r} has an empty column name")
        if role in columns:
            raise LogError(f"--columns: role {role!r} is given twice")
        columns[role] = name
    shared = {n: [r for r, m in columns.items() if m == n] for n in columns.values()}
    for name, roles in shared.items():
        if len(roles) > 1:
            raise LogError(
                f"--columns: column {bounded_repr(name)} is given for {' and '.join(roles)}; "
                "each role needs a column of its own"
            )
    if ("position" in columns) == ("velocity" in columns):
        raise LogError("--columns: give exactly one of position=NAME or velocity=NAME")
    if "time" not in columns:
        raise LogError("--columns: time=NAME is required (the log's time stamps, s)")
    return columns


def read_log(
    path: str | Path,
    columns: str | Mapping[str, str],
    *,
    input_gain: float = 1.0,
    axis: str = "rotary",
    drop_duplicates: bool = False,
    uniform: bool = True,
    time_tolerance: float = DEFAULT_TIME_TOLERANCE,
    min_samples: int = 2,
    time_unit: str | None = None,
    velocity_unit: str | None = None,
    position_unit: str | None = None,
    counts_per_unit: float | None = None,
) -> MeasuredLog:
    """Read and check a measured log.

    Parameters
    ----------
    path : str or Path
        ``*.mat`` is read as MATLAB (v5 or v7.3); anything else as CSV with a header row,
        possibly a recorder export: metadata lines above the header, a units row under
        it, ``;`` with decimal commas, notes, trailing delimiters, quotes, a BOM, CRLF
        (:mod:`frictionlab.io._exports`).
    columns : str or mapping
        Role -> column name, e.g. ``"time=t,position=qm,input=vir"``, or a CSV column's
        0-based index, ``"time=0,velocity=1,input=2"`` (see :func:`parse_columns`).
        ``input`` is optional here (a command that needs it says so).
    input_gain : float, optional
        ``u = input_gain · column``; finite and non-zero. Default 1.
    axis : {"rotary", "linear"}, optional
        Units of the log (rad, N·m or m, N). Default ``"rotary"``.
    drop_duplicates : bool, optional
        Drop a row that repeats the previous one exactly (same time and values) instead
        of refusing the log. The dropped rows are listed in ``repairs``.
    uniform : bool, optional
        Require a uniform sample time (default). ``False`` checks only that time
        increases strictly.
    time_tolerance : float, optional
        Allowed deviation of each time step from the median step, as a fraction of it,
        in ``(0, 0.5)``; default 0.01. A step of ``GAP_FACTOR`` (1.5) median steps or
        more is reported as a gap.
    min_samples : int, optional
        Fewest samples accepted, at least 2.
    time_unit, velocity_unit, position_unit : str, optional
        The units the columns are written in (``s|ms|us``; ``rad/s|rpm|deg/s|m/s|mm/s``;
        ``rad|deg|m|mm|counts``, :mod:`frictionlab.io.units`), converted to SI. Without
        one, a CSV's units row says it, or a known unit in brackets at the end of the
        column's name (``velocity [rpm]``), else SI is assumed. Given both, they must
        agree.
    counts_per_unit : float, optional
        Encoder counts per rad (rotary) or per m (linear), for a position in counts.

    Returns
    -------
    MeasuredLog

    Raises
    ------
    LogError
        A missing file, unreadable content, metadata without a header row, a missing
        column or column index (a ``.mat`` file's variables are listed), a unit that
        is unknown or disagrees with an option (with the units row's line), a
        non-number, NaN or infinity (with its line or row),
        duplicated rows, time going back, gaps or non-uniform time (with the line, the
        step and the tolerance), too few samples, or an out-of-range gain or tolerance.
    """
    path = Path(path)
    mapping = parse_columns(columns)
    if axis not in AXES:
        raise LogError(f"--axis: unknown axis {axis!r}; allowed: {', '.join(AXES)}")
    if not (isinstance(input_gain, int | float) and math.isfinite(input_gain) and input_gain != 0):
        raise LogError(f"--input-gain must be a finite, non-zero number; got {input_gain!r}")
    if not (math.isfinite(time_tolerance) and 0.0 < time_tolerance < 0.5):
        raise LogError(f"time tolerance must be in (0, 0.5); got {time_tolerance!r}")
    if min_samples < 2:
        raise LogError(f"min_samples must be at least 2; got {min_samples}")
    if path.is_dir():
        raise LogError(f"{path}: is a directory, not a file")
    if not path.is_file():
        raise LogError(f"{path}: no such file")

    is_mat = path.suffix.lower() == ".mat"
    names = list(dict.fromkeys(mapping.values()))
    options = {"time": time_unit, "velocity": velocity_unit, "position": position_unit}
    written: dict[str, str] = {}
    metadata: dict[str, str] = {}
    shown: dict[str, str] = {}
    if is_mat:
        indices = [n for n in names if n.isdigit()]
        if indices:
            raise LogError(
                f"{path}: column index {indices[0]} given; a .mat file's variables are "
                "named (give their names)"
            )
        data = read_mat_columns(path, names)
        where = _Locator(path, is_mat)
    else:
        export = read_csv_export(path, names)
        data, metadata = export.columns, dict(export.layout.metadata)
        written = {role: export.unit(name) for role, name in mapping.items() if export.unit(name)}
        for role, name in mapping.items():  # "velocity [rpm]": a known unit in the name
            header = export.layout.header[export.positions[name]]
            if role not in written and (unit := _unit_in_name(role, header)):
                written[role] = unit
        where = _Locator(path, is_mat, first_line=export.layout.first_data_line)
        header = export.layout.header
        shown = {  # an index is named by its header name in messages
            n: f"{header[j]} (index {j})" if header[j] else f"index {j}"
            for n, j in export.positions.items()
            if n.isdigit() and header[j] != n
        }
    units, factors = _units(path, mapping, written, options, axis, counts_per_unit, where)
    lengths = {name: data[name].size for name in names}
    if len(set(lengths.values())) > 1:
        shown = ", ".join(f"{k} {v}" for k, v in lengths.items())
        raise LogError(f"{path}: the columns have different lengths ({shown})")
    for name in names:
        _check_finite(data[name], shown.get(name, name), where)

    arrays = {role: data[name] * factors.get(role, 1.0) for role, name in mapping.items()}
    repairs: list[str] = []
    t = arrays["time"]
    dt = np.diff(t)
    repeats = np.flatnonzero(dt == 0.0)
    if repeats.size:
        same = np.ones(repeats.size, dtype=bool)
        for role, values in arrays.items():
            if role != "time":
                same &= values[repeats + 1] == values[repeats]
        if not np.all(same):
            k = int(repeats[np.argmin(same)]) + 1
            raise LogError(
                f"{where(k)}: time {float(t[k])!r} s repeats {where(k - 1, short=True)} with "
                "different values; which one is right cannot be decided"
            )
        if not drop_duplicates:
            raise LogError(
                f"{where(int(repeats[0]) + 1)}: duplicated row (same as "
                f"{where(int(repeats[0]), short=True)}); {repeats.size} duplicated row(s) in "
                "all; pass --drop-duplicates to drop them"
            )
        keep = np.ones(t.size, dtype=bool)
        keep[repeats + 1] = False
        shown = ", ".join(where(int(k) + 1, short=True) for k in repeats[:5])
        more = f" and {repeats.size - 5} more" if repeats.size > 5 else ""
        repairs.append(f"dropped {repeats.size} duplicated row(s): {shown}{more}")
        arrays = {role: values[keep] for role, values in arrays.items()}
        where = where.after_dropping(np.flatnonzero(keep))
        t = arrays["time"]
        dt = np.diff(t)
    n = t.size
    if n < min_samples:
        raise LogError(f"{path}: too few samples: {n}; at least {min_samples} are needed")
    back = np.flatnonzero(dt <= 0.0)
    if back.size:
        k = int(back[0]) + 1
        raise LogError(
            f"{where(k)}: time is not increasing (t = {float(t[k])!r} s after "
            f"{float(t[k - 1])!r} s); "
            "sort the log by time"
        )
    if uniform:
        _check_uniform(t, dt, time_tolerance, where)
    sample_time = float((t[-1] - t[0]) / (n - 1))

    u = arrays.get("input")
    if u is not None:
        u = u * float(input_gain)
    return MeasuredLog(
        path=path,
        t=t,
        sample_time=sample_time,
        position=arrays.get("position"),
        velocity=arrays.get("velocity"),
        input=u,
        columns=dict(mapping),
        input_gain=float(input_gain),
        axis=AXES[axis],
        repairs=tuple(repairs),
        units=units,
        metadata=metadata,
        reference=arrays.get("reference"),
    )


def _unit_in_name(role: str, name: str) -> str | None:
    """The unit in brackets at the end of a column name (``velocity [m/s]``), if known."""
    from frictionlab.io.units import POSITION_UNITS, TIME_UNITS, VELOCITY_UNITS, canonical_unit

    found = re.search(r"\[([^\[\]]+)\]\s*$", name)
    known = {"time": TIME_UNITS, "velocity": VELOCITY_UNITS, "position": POSITION_UNITS}
    if found is None or role not in known:
        return None
    return found.group(1) if canonical_unit(found.group(1)) in known[role] else None


def _units(path, mapping, written, options, axis, counts_per_unit, where):
    """The unit of each role (option, else units row) and its factor to SI."""
    from frictionlab.errors import FrictionLabError
    from frictionlab.io.units import canonical_unit, si_factor

    units: dict[str, str] = {}
    factors: dict[str, float] = {}
    for role in mapping:
        kind = "position" if role == "reference" else role  # a reference is a position
        given, found = options.get(kind), written.get(role)
        if role == "input":
            if found:
                units[role] = found  # reported; --input-gain scales the column
            continue
        unit = given if given is not None else found
        if unit is None:
            continue
        try:
            factor = si_factor(kind, unit, axis=axis, counts_per_unit=counts_per_unit)
        except FrictionLabError as exc:
            if given is None:  # the file's units row
                raise LogError(
                    f"{where.units_row()}: column {mapping[role]!r} ({role}): {exc}; or pass "
                    f"--{kind}-unit"
                ) from None
            raise LogError(f"--{kind}-unit: {exc}") from None
        if given is not None and found:
            try:
                same = (
                    canonical_unit(found) == canonical_unit(given)
                    or si_factor(kind, found, axis=axis, counts_per_unit=counts_per_unit) == factor
                )
            except FrictionLabError:
                same = True  # the row's unit is unknown: the option says what it is
            if not same:
                raise LogError(
                    f"{where.units_row()}: column {mapping[role]!r} is in {found!r} by the file "
                    f"(units row or name), --{kind}-unit says {given!r}; which is right cannot "
                    "be decided"
                )
        units[role], factors[role] = unit, factor
    return units, factors


class _Locator:
    """Names sample ``k`` as ``path:LINE`` (CSV; the first data row is ``first_line``) or
    ``path: row R`` (.mat)."""

    def __init__(
        self,
        path: Path,
        is_mat: bool,
        kept: NDArray[np.intp] | None = None,
        first_line: int = 2,
    ) -> None:
        self.path, self.is_mat, self.kept, self.first_line = path, is_mat, kept, first_line

    def after_dropping(self, kept: NDArray[np.intp]) -> _Locator:
        kept = kept if self.kept is None else self.kept[kept]
        return _Locator(self.path, self.is_mat, kept, self.first_line)

    def units_row(self) -> str:
        """``path:LINE`` of the units row (the line above the data)."""
        return f"{self.path}:{self.first_line - 1}"

    def __call__(self, k: int, *, short: bool = False) -> str:
        original = int(k if self.kept is None else self.kept[k])
        if self.is_mat:
            text = f"row {original + 1}"
            return text if short else f"{self.path}: {text}"
        line = original + self.first_line
        return f"line {line}" if short else f"{self.path}:{line}"


def _check_finite(values: NDArray[np.float64], name: str, where: _Locator) -> None:
    bad = ~np.isfinite(values)
    if bad.any():
        k = int(np.argmax(bad))
        what = "NaN or an empty cell" if np.isnan(values[k]) else "infinity"
        raise LogError(
            f"{where(k)}: column {name!r} holds {what} ({int(bad.sum())} such value(s) in "
            "the column); remove or fill those rows"
        )


def _check_uniform(
    t: NDArray[np.float64], dt: NDArray[np.float64], tolerance: float, where: _Locator
) -> None:
    step = float(np.median(dt))
    gaps = np.flatnonzero(dt >= GAP_FACTOR * step)
    if gaps.size:
        k = int(gaps[0]) + 1
        missing = round(dt[k - 1] / step) - 1
        raise LogError(
            f"{where(k)}: gap in time: {dt[k - 1]:.6g} s after t = {float(t[k - 1])!r} s, about "
            f"{missing} sample(s) missing at the sample time {step:.6g} s ({gaps.size} gap(s) "
            "in all); the estimators need uniform samples"
        )
    off = np.flatnonzero(np.abs(dt - step) > tolerance * step)
    if off.size:
        k = int(off[0]) + 1
        raise LogError(
            f"{where(k)}: non-uniform time: step {dt[k - 1]:.6g} s, the median step is "
            f"{step:.6g} s; allowed deviation {tolerance:g} of it ({off.size} such step(s))"
        )
