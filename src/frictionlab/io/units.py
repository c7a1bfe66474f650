"""Units of a log's columns and their factors to SI (time s, rad or m, rad/s or m/s).

A recorder export names its units in a row under the header (``ms;rpm;%``) or not at
all; ``--time-unit``, ``--velocity-unit``, ``--position-unit`` name them on the command
line. :func:`si_factor` turns either into the factor that converts a column to SI.
Spellings are matched without case, brackets and spaces (``[ms]``, ``(RPM)``, ``1/min``,
``°/s``); the input column's unit is reported but never converted (``--input-gain``
scales it).
"""

from __future__ import annotations

import math
import re

from frictionlab.errors import FrictionLabError

__all__ = [
    "POSITION_UNITS",
    "TIME_UNITS",
    "VELOCITY_UNITS",
    "canonical_unit",
    "from_udunits",
    "si_factor",
    "udunits",
    "with_units_spelled",
]

#: The package's notation -> UDUNITS' ASCII (netCDF ``units`` attributes, CF).
_UDUNITS = {"·": " ", "²": "^2", "³": "^3", "−": "-"}


def udunits(unit: str) -> str:
    """A unit in the package's one notation, spelt as UDUNITS (CF) reads it in netCDF.

    The package writes units one way everywhere (``rad/s²``, ``N·m``, ``rad·s²``); a netCDF
    ``units`` attribute is ASCII by the CF conventions (UDUNITS: ``rad/s^2``, ``N m``).
    This is the one conversion, and :func:`from_udunits` the one way back.

    Examples
    --------
    >>> udunits("kg·m²"), udunits("N·s/m")
    ('kg m^2', 'N s/m')
    """
    for ours, ascii_form in _UDUNITS.items():
        unit = unit.replace(ours, ascii_form)
    return unit


def from_udunits(unit: str) -> str:
    """The package's notation of a UDUNITS unit :func:`udunits` wrote (``N m`` -> ``N·m``).

    Examples
    --------
    >>> from_udunits("rad/s^2"), from_udunits("N m")
    ('rad/s²', 'N·m')
    """
    return unit.replace("^2", "²").replace("^3", "³").replace(" ", "·")

def with_units_spelled(dataset, spell):
    """A shallow copy of an xarray ``dataset`` with every ``units`` attribute passed
    through ``spell`` (:func:`udunits` before a netCDF / Zarr file is written,
    :func:`from_udunits` after one is read); variables without units are left alone."""
    out = dataset.copy()
    for name in [*out.data_vars, *out.coords]:
        attrs = out[name].attrs
        if "units" in attrs:
            out[name].attrs = {**attrs, "units": spell(str(attrs["units"]))}
    return out


TIME_UNITS = {"s": 1.0, "ms": 1e-3, "us": 1e-6}
"""Time units -> factor to s."""

VELOCITY_UNITS = {
    "rad/s": ("rotary", 1.0),
    "rpm": ("rotary", 2.0 * math.pi / 60.0),
    "deg/s": ("rotary", math.pi / 180.0),
    "m/s": ("linear", 1.0),
    "mm/s": ("linear", 1e-3),
}
"""Velocity units -> (axis kind, factor to rad/s or m/s)."""

POSITION_UNITS = {
    "rad": ("rotary", 1.0),
    "deg": ("rotary", math.pi / 180.0),
    "m": ("linear", 1.0),
    "mm": ("linear", 1e-3),
    "counts": (None, None),  # 1 / --counts-per-unit, on either axis
}
"""Position units -> (axis kind, factor to rad or m); ``counts`` needs counts per unit."""

_ALIASES = {
    "sec": "s", "second": "s", "seconds": "s", "msec": "ms", "µs": "us", "μs": "us",
    "usec": "us", "rad/sec": "rad/s", "1/min": "rpm", "u/min": "rpm", "r/min": "rpm",
    "rev/min": "rpm", "min^-1": "rpm", "min-1": "rpm", "°/s": "deg/s", "deg/sec": "deg/s",
    "°": "deg", "degree": "deg", "degrees": "deg", "cnt": "counts", "count": "counts",
    "inc": "counts", "increments": "counts",
}  # fmt: skip


def canonical_unit(text: str) -> str:
    """``"[RPM]"`` -> ``"rpm"``: brackets, spaces and case removed, aliases resolved."""
    unit = re.sub(r"\s+", "", text.strip().strip("[]()").strip()).lower()
    return _ALIASES.get(unit, unit)


def si_factor(role: str, unit: str, *, axis: str, counts_per_unit: float | None = None) -> float:
    """Factor from ``unit`` to SI for a column of ``role`` on an ``axis`` axis.

    Parameters
    ----------
    role : {"time", "velocity", "position"}
    unit : str
        As written (``"ms"``, ``"[rpm]"``, ``"1/min"``).
    axis : {"rotary", "linear"}
    counts_per_unit : float, optional
        Encoder counts per rad (rotary) or per m (linear), for ``counts``.

    Raises
    ------
    FrictionLabError
        An unknown unit (the known ones are listed), one of the other axis kind, or
        ``counts`` without a positive ``counts_per_unit``. The caller adds the file and
        line.
    """
    key = canonical_unit(unit)
    if role == "time":
        if key not in TIME_UNITS:
            raise FrictionLabError(f"unknown time unit {unit!r}; known: {', '.join(TIME_UNITS)}")
        return TIME_UNITS[key]
    table = VELOCITY_UNITS if role == "velocity" else POSITION_UNITS
    if key not in table:
        raise FrictionLabError(f"unknown {role} unit {unit!r}; known: {', '.join(table)}")
    kind, factor = table[key]
    if key == "counts":
        if counts_per_unit is None or not (math.isfinite(counts_per_unit) and counts_per_unit > 0):
            raise FrictionLabError(
                "a position in counts needs --counts-per-unit N > 0 (counts per rad on a "
                "rotary axis, per m on a linear one)"
            )
        return 1.0 / counts_per_unit
    if kind != axis:
        raise FrictionLabError(
            f"{role} unit {unit!r} is for a {kind} axis; this one is {axis} (--axis)"
        )
    return factor
