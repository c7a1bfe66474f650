"""Switching instants and dwell-time statistics of a velocity signal, (16) and A3.

``σ(t) = 1`` for ``w(t) >= 0`` and ``2`` for ``w(t) < 0`` (16); the switching
instants ``t_k`` are the sign changes of ``w``, the dwell time of assumption A3 is
the smallest interval ``t_{k+1} − t_k``.

Between two samples with different ``σ`` the crossing time is interpolated linearly
(the zero of the chord; a sample with ``w = 0`` exactly is itself the crossing).

Measured velocity chatters around zero. With ``deadband > 0`` a Schmitt trigger
decides the mode: ``σ`` changes only once ``w`` leaves the band ``|w| <= deadband`` on
the other side, and the switching instant is the last zero crossing before that
exit. Sign changes that return inside the band are ignored.

References
----------
Paper eq. (16), assumptions A1–A3, Proposition 2.2 and (32).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.errors import ParameterError

__all__ = ["DwellTimeStatistics", "dwell_time_statistics", "switching_instants"]


def _validate(t: ArrayLike, w: ArrayLike) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    t = np.asarray(t, dtype=float).ravel()
    w = np.asarray(w, dtype=float).ravel()
    if t.shape != w.shape:
        raise ParameterError(f"t and w must have the same length; got {t.size} and {w.size}")
    if t.size < 2:
        raise ParameterError("need at least two samples of (t, w)")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(w))):
        raise ParameterError("t and w must be finite (no NaN or inf)")
    if np.any(np.diff(t) <= 0.0):
        raise ParameterError("t must be strictly increasing")
    return t, w


def _crossing_times(t: NDArray, w: NDArray, i: NDArray) -> NDArray[np.float64]:
    """Zero of the chord between samples ``i`` and ``i + 1`` (whose σ differ)."""
    w0, w1 = w[i], w[i + 1]
    return t[i] + (0.0 - w0) * (t[i + 1] - t[i]) / (w1 - w0)


def switching_instants(t: ArrayLike, w: ArrayLike, *, deadband: float = 0.0) -> NDArray[np.float64]:
    """Times at which ``σ(t)`` of (16) changes, s.

    Parameters
    ----------
    t : array_like, shape (n,)
        Strictly increasing sample times, s.
    w : array_like, shape (n,)
        Velocity, rad/s.
    deadband : float, optional
        Velocity magnitude, rad/s, below which a sign change is ignored (Schmitt
        trigger, see the module docstring). ``0``: the exact definition (16).

    Returns
    -------
    ndarray, shape (m,)
        Increasing switching instants.

    References
    ----------
    Paper eq. (16).
    """
    t, w = _validate(t, w)
    if not (math.isfinite(deadband) and deadband >= 0.0):
        raise ParameterError(f"deadband must be a finite number >= 0 rad/s; got {deadband!r}")
    negative = w < 0.0
    raw = np.flatnonzero(negative[1:] != negative[:-1])
    if deadband == 0.0:
        return _crossing_times(t, w, raw)
    # Schmitt trigger: +1 above the band, −1 below, carried forward inside it.
    state = np.where(w > deadband, 1, np.where(w < -deadband, -1, 0))
    outside = np.flatnonzero(state != 0)
    if outside.size == 0:
        return np.empty(0)
    carried = state[outside]
    changes = outside[1:][carried[1:] != carried[:-1]]  # first sample on the new side
    # Last raw zero crossing before the exit sample j lies in [.., j − 1 → j].
    k = np.searchsorted(raw, changes, side="left") - 1
    return _crossing_times(t, w, raw[k])


@dataclass(frozen=True)
class DwellTimeStatistics:
    """Intervals between sign changes of ``w`` and the test of Proposition 2.2.

    Attributes
    ----------
    switching_times : ndarray, shape (m,)
        Switching instants, s.
    intervals : ndarray, shape (m − 1,)
        ``t_{k+1} − t_k``, s, sorted increasingly.
    minimum, median, mean : float
        Of ``intervals``, s; ``nan`` with fewer than two switches.
    histogram_counts : ndarray, shape (bins,)
        Counts of ``intervals`` per bin.
    histogram_edges : ndarray, shape (bins + 1,)
        Bin edges, s.
    deadband : float
        Deadband used, rad/s.
    required_dwell_time : float or None
        ``ln M / δ`` of (32) tested against, s.
    satisfies_dwell_condition : bool or None
        ``minimum > required_dwell_time``; ``None`` without a bound or an interval.
    sample_interval : float
        Median spacing of the samples, s.
    """

    switching_times: NDArray[np.float64]
    intervals: NDArray[np.float64]
    minimum: float
    median: float
    mean: float
    histogram_counts: NDArray[np.int64]
    histogram_edges: NDArray[np.float64]
    deadband: float
    required_dwell_time: float | None
    satisfies_dwell_condition: bool | None
    sample_interval: float

    #: An interval within this many sample spacings is at the log's resolution.
    RESOLUTION_SAMPLES = 2.0

    @property
    def count(self) -> int:
        """Number of switching instants."""
        return int(self.switching_times.size)

    @property
    def resolved(self) -> bool | None:
        """False when the shortest interval is within :attr:`RESOLUTION_SAMPLES` sample
        spacings: the velocity switches about as fast as it was sampled, so faster
        switching may be hidden and ``minimum`` overstates the true dwell time (record at
        a higher rate). None with fewer than two switches."""
        if not self.intervals.size:
            return None
        return bool(self.minimum > self.RESOLUTION_SAMPLES * self.sample_interval)


def dwell_time_statistics(
    t: ArrayLike,
    w: ArrayLike,
    *,
    deadband: float = 0.0,
    required_dwell_time: float | None = None,
    bins: int = 20,
) -> DwellTimeStatistics:
    """Dwell-time statistics of a velocity signal and the sufficient condition (32).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, s.
    w : array_like, shape (n,)
        Velocity, rad/s.
    deadband : float, optional
        See ``switching_instants``; rad/s.
    required_dwell_time : float, optional
        ``ln M / δ`` of (32), s (e.g. ``analyse_stability(K, L).dwell_time_bound``).
    bins : int, optional
        Number of histogram bins (between the smallest and largest interval).

    Returns
    -------
    DwellTimeStatistics

    References
    ----------
    Paper assumption A3, Proposition 2.2, eq. (32).
    """
    switches = switching_instants(t, w, deadband=deadband)
    intervals = np.sort(np.diff(switches))
    if intervals.size:
        minimum = float(intervals[0])
        median = float(np.median(intervals))
        mean = float(intervals.mean())
        lo, hi = float(intervals[0]), float(intervals[-1])
        if hi - lo <= 1e-9 * hi:  # (nearly) equal intervals: one narrow range around them
            lo, hi = lo * (1.0 - 1e-6), hi * (1.0 + 1e-6)
        counts, edges = np.histogram(intervals, bins=bins, range=(lo, hi))
    else:
        minimum = median = mean = math.nan
        counts, edges = np.zeros(0, dtype=np.int64), np.zeros(0)
    holds: bool | None = None
    if required_dwell_time is not None and intervals.size:
        holds = bool(minimum > required_dwell_time)
    return DwellTimeStatistics(
        switching_times=switches,
        intervals=intervals,
        minimum=minimum,
        median=median,
        mean=mean,
        histogram_counts=counts.astype(np.int64),
        histogram_edges=edges,
        deadband=float(deadband),
        required_dwell_time=required_dwell_time,
        satisfies_dwell_condition=holds,
        sample_interval=float(np.median(np.diff(np.asarray(t, dtype=float)))),
    )
