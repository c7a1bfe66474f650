"""Measures computed from a trace for the claims of the paper's section 4.

The square-wave reference jumps every half period; the interval between two jumps is a
*hold*. Hunting, chattering and the growing steady-state error are all statements
about what the loop does during the holds, after the transient of the jump, so every
measure here is taken on *hold windows* ``[t_jump + skip, t_next_jump)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.errors import ParameterError
from frictionlab.sim.result import SimulationResult

__all__ = [
    "HoldStats",
    "hold_peak_to_peak",
    "hold_stats",
    "hold_windows",
    "jump_times",
    "reversal_overshoot_percent",
    "slip_events",
    "velocity_reversals",
]


def jump_times(t: ArrayLike, r: ArrayLike) -> NDArray[np.float64]:
    """Times at which the reference jumps, ``t[0]`` included (the first step from rest).

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times, s.
    r : array_like, shape (n,)
        Reference, rad (piecewise constant).

    Returns
    -------
    ndarray, shape (m,)
        ``t[0]`` and every sample time where ``r`` differs from the previous sample.
    """
    t = np.asarray(t, dtype=float)
    r = np.asarray(r, dtype=float)
    changes = np.flatnonzero(np.diff(r) != 0) + 1
    return np.concatenate(([t[0]], t[changes]))


def hold_windows(t: ArrayLike, r: ArrayLike, *, skip: float) -> list[tuple[float, float]]:
    """Hold windows ``[t_jump + skip, t_next_jump)``, s, the last one ending at ``t[-1]``.

    Windows shorter than half the hold (when ``skip`` is large) are dropped.
    """
    t = np.asarray(t, dtype=float)
    jumps = list(jump_times(t, r)) + [float(t[-1])]
    windows = []
    for start, end in zip(jumps[:-1], jumps[1:], strict=True):
        if end - (start + skip) >= 0.5 * (end - start) > 0:
            windows.append((start + skip, end))
    return windows


def velocity_reversals(w: ArrayLike, threshold: float) -> int:
    """Number of direction reversals of ``w``, counted with hysteresis ``±threshold``.

    A reversal is counted when ``w`` passes above ``+threshold`` after having been below
    ``-threshold`` or the other way round, so dithering inside the band does not count.

    Parameters
    ----------
    w : array_like, shape (n,)
        Velocity, rad/s.
    threshold : float
        Half-width of the dead band, rad/s, ``> 0``.
    """
    w = np.asarray(w, dtype=float)
    signs = np.sign(w[np.abs(w) > threshold])
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


def slip_events(w: ArrayLike, threshold: float) -> int:
    """Number of times ``|w|`` rises above ``threshold`` (breakaways from stick), rad/s."""
    moving = np.abs(np.asarray(w, dtype=float)) > threshold
    return int(np.count_nonzero(moving[1:] & ~moving[:-1]))


@dataclass(frozen=True)
class HoldStats:
    """Per-hold measures of one run (one entry per hold window, SI units).

    Attributes
    ----------
    windows : list of (float, float)
        The hold windows, s.
    abs_error_start, abs_error_max, abs_error_end : list of float
        ``|e|`` at the window's start, its maximum and its last sample, rad.
    time_of_max : list of float
        Time of ``max |e|`` from the window's start, s.
    mean_abs_error_first_half, mean_abs_error_second_half : list of float
        Mean ``|e|`` over each half of the window, rad.
    error_peak_to_peak : list of float
        ``max e − min e`` in the window, rad.
    reversals : list of int
        Velocity reversals (hysteresis ``±threshold``).
    slips : list of int
        Rises of ``|w|`` above ``threshold``.
    threshold : float
        Velocity threshold used, rad/s.
    """

    windows: list[tuple[float, float]]
    abs_error_start: list[float]
    abs_error_max: list[float]
    abs_error_end: list[float]
    time_of_max: list[float]
    mean_abs_error_first_half: list[float]
    mean_abs_error_second_half: list[float]
    error_peak_to_peak: list[float]
    reversals: list[int]
    slips: list[int]
    threshold: float

    def _require_windows(self, measure: str) -> None:
        if not self.windows:
            raise ParameterError(f"{measure}: there is no hold window (the run is too short)")

    @property
    def duration(self) -> float:
        """Total length of the windows, s; ValueError when there is none."""
        self._require_windows("hold duration")
        return float(sum(b - a for a, b in self.windows))

    @property
    def reversal_rate(self) -> float:
        """Velocity reversals per second over all windows, 1/s."""
        return sum(self.reversals) / self.duration

    @property
    def slip_rate(self) -> float:
        """Slip events per second over all windows, 1/s."""
        return sum(self.slips) / self.duration

    @property
    def max_peak_to_peak(self) -> float:
        """Largest error peak-to-peak over the windows, rad."""
        self._require_windows("error peak-to-peak")
        return max(self.error_peak_to_peak)

    @property
    def mean_abs_error(self) -> float:
        """Mean ``|e|`` over all windows (halves weighted equally), rad."""
        self._require_windows("mean |e|")
        both = self.mean_abs_error_first_half + self.mean_abs_error_second_half
        return float(np.mean(both))


def hold_stats(result: SimulationResult, *, skip: float, threshold: float) -> HoldStats:
    """Measures of ``result`` on its hold windows.

    Parameters
    ----------
    result : SimulationResult
        A run with a piecewise-constant reference (square wave or step).
    skip : float
        Time after each jump left out (the transient), s.
    threshold : float
        Velocity threshold of reversals and slips, rad/s (e.g. the Stribeck velocity).

    Raises
    ------
    ValueError
        A hold window holds fewer than two samples of each half (traces too coarse).
    """
    t = np.asarray(result.t)
    e = np.asarray(result["e"])
    w = np.asarray(result["w"])
    windows = hold_windows(t, result["r"], skip=skip)
    fields: dict[str, list] = {
        name: []
        for name in (
            "abs_error_start",
            "abs_error_max",
            "abs_error_end",
            "time_of_max",
            "mean_abs_error_first_half",
            "mean_abs_error_second_half",
            "error_peak_to_peak",
            "reversals",
            "slips",
        )
    }
    for start, end in windows:
        inside = (t >= start) & (t < end)
        ti, ei, wi = t[inside], e[inside], w[inside]
        ae = np.abs(ei)
        half = ti < 0.5 * (start + end)
        if not (half.any() and (~half).any()):
            raise ParameterError(
                f"the hold window [{start:g}, {end:g}) s has too few samples for its measures"
            )
        k = int(np.argmax(ae))
        fields["abs_error_start"].append(float(ae[0]))
        fields["abs_error_max"].append(float(ae[k]))
        fields["abs_error_end"].append(float(ae[-1]))
        fields["time_of_max"].append(float(ti[k] - start))
        fields["mean_abs_error_first_half"].append(float(ae[half].mean()))
        fields["mean_abs_error_second_half"].append(float(ae[~half].mean()))
        fields["error_peak_to_peak"].append(float(ei.max() - ei.min()))
        fields["reversals"].append(velocity_reversals(wi, threshold))
        fields["slips"].append(slip_events(wi, threshold))
    return HoldStats(windows=windows, threshold=threshold, **fields)


def reversal_overshoot_percent(result: SimulationResult) -> list[float]:
    """Position overshoot after each reference jump, percent of the jump.

    For the jump from ``r⁻`` to ``r⁺`` at ``t_j``, ``max (θ − r⁺) sgn(r⁺ − r⁻)`` until the
    next jump, over ``|r⁺ − r⁻|``, in percent (0 when ``θ`` never passes ``r⁺``; NaN
    when ``θ`` is not finite there, so that a broken trace cannot read as no overshoot).
    The first step from rest (``r⁻ = θ(0)``) is included.
    """
    t = np.asarray(result.t)
    r = np.asarray(result["r"])
    theta = np.asarray(result["theta"])
    jumps = list(jump_times(t, r)) + [np.inf]
    out = []
    for start, end in zip(jumps[:-1], jumps[1:], strict=True):
        inside = (t >= start) & (t < end)
        i0 = int(np.flatnonzero(inside)[0])
        before = theta[0] if i0 == 0 else r[i0 - 1]
        after = r[i0]
        step = after - before
        if step == 0:
            continue
        beyond = (theta[inside] - after) * np.sign(step)
        peak = float(beyond.max())
        # max(0.0, nan) would be 0.0: a non-finite trace must not read as "no overshoot".
        out.append(max(0.0, peak) / abs(step) * 100.0 if np.isfinite(peak) else np.nan)
    return out


def hold_peak_to_peak(result: SimulationResult, name: str, *, skip: float) -> list[float]:
    """``max − min`` of the series ``name`` in each hold of ``result``, in its unit.

    The windows are ``[t_j + skip, t_{j+1})`` from each jump time ``t_j`` of the reference
    (``t[0]`` included) to the next, the last one ending at ``t[-1]`` inclusive; a window
    with fewer than two samples (a jump at the run's end) is left out.

    Parameters
    ----------
    result : SimulationResult
        A run with a piecewise-constant reference.
    name : str
        A series of the trace (``"u"``, ``"e"``, ...).
    skip : float
        Time after each jump left out, s.

    Raises
    ------
    ParameterError
        No window holds two samples (the holds are shorter than ``skip``).
    """
    t = np.asarray(result.t)
    x = np.asarray(result[name])
    jumps = list(jump_times(t, result["r"]))
    out = []
    for k, start in enumerate(jumps):
        end = jumps[k + 1] if k + 1 < len(jumps) else np.inf
        xi = x[(t >= start + skip) & (t < end)]
        if xi.size >= 2:
            out.append(float(xi.max() - xi.min()))
    if not out:
        raise ParameterError(
            f"{result.scenario.name!r}: no hold has two samples {skip:g} s after its jump"
        )
    return out
