"""Metrics of a series: settling time (2 % band), percent overshoot, hold peak-to-peak.

Settling time and overshoot are used for the Coulomb-coefficient estimate ``a_c_hat(t)``
approaching ``Fc / J``, in the sense of the paper's figure 3 (``Ts*``, ``PO*``);
:func:`hold_peak_to_peak` measures the chattering of a signal (the control torque ``u``)
in the holds of a square-wave reference.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.errors import ParameterError

__all__ = [
    "START_TOLERANCE",
    "hold_peak_to_peak",
    "initial_distance",
    "percent_overshoot",
    "settling_time",
]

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


def hold_peak_to_peak(
    t: ArrayLike, y: ArrayLike, r: ArrayLike, *, settle: float
) -> NDArray[np.float64]:
    """Peak-to-peak of ``y`` in each hold of a piecewise-constant reference ``r``.

    A *hold* is the last part of the interval between two jumps of ``r``, after the move
    has settled: the window ``[t_j + settle, t_{j+1})`` from each jump time ``t_j``
    (``t[0]`` counts as a jump: the first move starts there) to the next, the last
    window ending at ``t[-1]`` inclusive. A jump is a sample where ``r`` differs from the
    previous one. Windows with fewer than two samples are left out.

    For the paper's square wave (0.1 Hz, half period 5 s) the report takes
    ``settle = 2.5`` s, the second half of each half period: every compensator's move,
    its transient and any slip that follows it are over by then (the chatter of the
    paper's form is stationary from about 0.5 s on, see
    ``docs/chatter-free-compensation.md``).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, s, increasing.
    y : array_like, shape (n,)
        The signal (e.g. the control torque ``u``, N·m).
    r : array_like, shape (n,)
        The reference at the same samples (piecewise constant).
    settle : float
        Time after each jump left out, s, ``>= 0``.

    Returns
    -------
    ndarray, shape (m,)
        ``max y - min y`` in each hold window, in order, in ``y``'s unit.

    Raises
    ------
    ParameterError
        On arrays of different shapes or fewer than two samples, a non-finite or
        negative ``settle``, or when no window holds two samples.

    Examples
    --------
    >>> t = np.arange(8.0)
    >>> r = np.array([1, 1, 1, 1, -1, -1, -1, -1])
    >>> y = np.array([9, 0, 2, 1, 9, 5, 5, 6])
    >>> hold_peak_to_peak(t, y, r, settle=2.0).tolist()
    [1.0, 1.0]
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    r = np.asarray(r, dtype=float)
    if t.ndim != 1 or t.size < 2 or y.shape != t.shape or r.shape != t.shape:
        raise ParameterError(
            f"hold_peak_to_peak: t, y and r must be 1-D arrays of one length >= 2 "
            f"(got shapes {t.shape}, {y.shape}, {r.shape})"
        )
    if not (np.isfinite(settle) and settle >= 0):
        raise ParameterError(
            f"hold_peak_to_peak.settle: must be finite and >= 0 s (got {settle!r})"
        )
    starts = np.concatenate(([0], np.flatnonzero(np.diff(r) != 0) + 1))
    ends = np.concatenate((starts[1:], [t.size]))
    values = []
    for i0, i1 in zip(starts, ends, strict=True):
        window = y[i0:i1][t[i0:i1] >= t[i0] + settle]
        if window.size >= 2:
            values.append(float(window.max() - window.min()))
    if not values:
        raise ParameterError(
            f"hold_peak_to_peak: no hold window of two samples or more after settle = "
            f"{settle!r} s (the holds are shorter, or the trace too coarse)"
        )
    return np.array(values)
