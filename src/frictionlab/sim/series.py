"""The schema of a simulation trace: the names, units and meanings of its series.

One module that the result (:mod:`frictionlab.sim.result`), the file writers
(:mod:`frictionlab.io.results`) and the figures (:mod:`frictionlab.plotting`) all read,
so that none of them imports another to learn what a column is.
"""

from __future__ import annotations

__all__ = [
    "COMPENSATOR_PREFIX",
    "DESCRIPTIONS",
    "METRIC_UNITS",
    "SERIES",
    "UNITS",
    "compensator_column",
]

SERIES = ("t", "r", "r_f", "theta", "w", "w_hat", "a_c_hat", "friction", "friction_hat", "u", "e")
"""Names of the recorded series, in the column order of ``trace.csv``. The friction
model's states follow by name (``z``, the LuGre bristle deflection), then the
compensator's, each named by :func:`compensator_column` (``compensator_w_hat``), with
the units their blocks declare (``docs/blocks.md``)."""

COMPENSATOR_PREFIX = "compensator_"
"""Prefix of a compensator state's column: its names (``w_hat``, ``a_c_hat``) may be
those of fixed series, and a column name must be an identifier in every trace format
(MATLAB, the CSV header that ``numpy.genfromtxt`` reads)."""


def compensator_column(state: str) -> str:
    """The trace column of the compensator state ``state``: ``compensator_<state>``."""
    return COMPENSATOR_PREFIX + state

UNITS = {
    "t": "s",
    "r": "rad",
    "r_f": "rad",
    "theta": "rad",
    "w": "rad/s",
    "w_hat": "rad/s",
    "a_c_hat": "rad/s²",
    "friction": "N·m",
    "friction_hat": "N·m",
    "u": "N·m",
    "e": "rad",
}
"""SI unit of each fixed series (a block's states carry the units their blocks declare),
in the package's one notation: ``rad/s²``, ``N·m`` (a netCDF file holds their UDUNITS
spelling, :func:`frictionlab.io.units.udunits`)."""

DESCRIPTIONS = {
    "t": "time",
    "r": "reference position",
    "r_f": "pre-filtered reference (73)",
    "theta": "position",
    "w": "angular velocity",
    "w_hat": "observer velocity estimate (2); NaN where the compensator has none",
    "a_c_hat": "compensator's Coulomb coefficient Fc/J estimate",
    "friction": "plant friction torque F",
    "friction_hat": "compensation torque F_hat",
    "u": "control torque u = u_p + F_hat",
    "e": "tracking error e = r_f - theta",
}
"""One line on each series, with the paper's equation where it has one."""

METRIC_UNITS = {
    "itae": "rad·s²",
    "iae": "rad·s",
    "rms_error": "rad",
    "max_abs_error": "rad",
    "final_a_c_hat": "rad/s²",
    "a_c_hat_settling_time": "s",
    "a_c_hat_overshoot_percent": "%",
}
"""SI unit of each metric of :class:`frictionlab.sim.result.Metrics`, in the notation of
:data:`UNITS`."""
