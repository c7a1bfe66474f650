"""Step-response metrics of a series: settling time (2 % band) and percent overshoot.

Used for the Coulomb-coefficient estimate ``a_c_hat(t)`` approaching ``Fc / J``, in the
sense of the paper's figure 3 (``Ts*``, ``PO*``).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from frictionlab.errors import ParameterError

__all__ = ["START_TOLERANCE", "initial_distance", "percent_overshoot", "settling_time"]

START_TOLERANCE = 1e-12
"""A response that starts within this fraction of ``|target|`` of its target starts *on*
it: its initial distance is rounding (``a_c_hat0 = Fc/J`` computed one way, the target
another), and a band or an overshoot relative to it would be meaningless (a 2 % band of
1e-17 is never met; 1e-15 of noise would read as a 2000 % overshoot)."""


def initial_distance(target: float, y0: float) -> float:
    """``target - y0``, or 0 when it is within :data:`START_TOLERANCE` of ``|target|``."""
    distance = target - y0
    return 0.0 if abs(distance) <= START_TOLERANCE * abs(target) else distance


def settling_time(t: ArrayLike, y: ArrayLike, target: float, *, band: float = 0.02) -> float | None:
    """Time after which ``y`` stays within ``band·|target - y[0]|`` of ``target``.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, s, increasing.
    y : array_like, shape (n,)
        Response.
    target : float
        Value approached.
    band : float
        Relative half-width of the band, of the initial distance to the target
        (0.02 gives the usual 2 % settling time); of ``|target|`` when the response starts
        on the target (:func:`initial_distance`).

    Returns
    -------
    float or None
        The first sample time from which every later sample lies in the band, measured
        from ``t[0]``; None if the last sample is outside the band (not settled).
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.shape != y.shape or t.ndim != 1 or t.size < 2:
        raise ParameterError("t and y must be 1-D arrays of the same length >= 2")
    if not 0 < band < 1:
        raise ParameterError(f"band must be in (0, 1), got {band!r}")
    scale = abs(initial_distance(target, y[0]))
    if scale == 0:
        scale = abs(target)
    if scale == 0:
        return 0.0
    outside = np.abs(y - target) > band * scale
    if outside[-1]:
        return None
    if not outside.any():
        return 0.0
    last_out = int(np.flatnonzero(outside)[-1])
    return float(t[last_out + 1] - t[0])


def percent_overshoot(y: ArrayLike, target: float) -> float:
    """Largest excursion past ``target``, in percent of the initial distance ``|target - y[0]|``.

    Parameters
    ----------
    y : array_like, shape (n,)
        Response.
    target : float
        Value approached.

    Returns
    -------
    float
        Percent overshoot, ``>= 0`` (0 when ``y`` never passes the target).
    """
    y = np.asarray(y, dtype=float)
    distance = initial_distance(target, y[0])
    if distance == 0:
        return 0.0
    beyond = (y - target) * np.sign(distance)
    return float(max(0.0, beyond.max()) / abs(distance) * 100.0)
