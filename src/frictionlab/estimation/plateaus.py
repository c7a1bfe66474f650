"""Constant-velocity plateaus of a measured log, each reduced to one robust point.

A constant-velocity experiment holds the axis at one speed after another (one file per
speed, or one log with several plateaus). Each plateau gives one point of the
steady-state friction map: the velocity and the input (the torque or force that holds
the axis at that speed against friction) at that speed. :func:`find_plateaus` finds the
plateaus, cuts the transient at the start of each, and reduces each to robust levels:

1. **Detection.** ``v_m``, the velocity through a running median of
   :data:`WINDOW_FRACTION` of the log (5 to 51 samples, odd), is immune to single
   corrupt samples. A sample is steady where the range of ``v_m`` over that window is
   within ``max(STEADY_NOISE · sigma, STEADY_RELATIVE · |v_m|)``, with ``sigma`` the
   robust noise (MAD of ``v − v_m``, at least the velocity's resolution: a velocity
   differenced from encoder counts moves in whole steps). Runs of steady samples are
   the plateaus; one at rest (``|v| <= STEADY_NOISE · sigma``: no sliding friction
   there), one with fewer than ``min_samples`` samples after the cut and one whose
   level still drifts after it by more than twice that tolerance (a slow ramp) are set
   aside, with the reason. Stick-slip or a limit cycle is no plateau: the running median
   follows a slow one, and a fast one makes the noise estimate as large as the speed
   (then "no sliding"). A position differentiated at a low cut-off can hide a fast one:
   prefer the velocity column where the drive records one.
2. **Transient cut.** The first ``settle`` seconds of each plateau are dropped; by
   default (``settle=None``) the first :data:`DEFAULT_SETTLE_FRACTION` (20 %) of its
   duration, which removes a controller's overshoot after a step and keeps most of the
   plateau.
3. **Robust level.** For the velocity and the input alike, the median and the MAD
   (scaled by 1.4826, a standard deviation for Gaussian noise); a sample whose modified
   z-score ``|x − median| / MAD`` (Iglewicz & Hoaglin 1993) exceeds :data:`OUTLIER_Z`
   (5: their 3.5 is meant for small samples, and a plateau of hundreds of samples
   would lose a Gaussian sample to it now and then) in either signal is set aside from
   both, and reported. The level is the mean of
   the rest, its spread their standard deviation, ``n`` their count. One corrupt sample
   (a hand-edited value, a dropped digit) therefore does not move the level.

References
----------
Iglewicz, B. & Hoaglin, D. C. (1993), *How to Detect and Handle Outliers*, ASQC
Quality Press (the modified z-score).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ParameterError
from frictionlab.io.logs import LogError, MeasuredLog

__all__ = [
    "DEFAULT_SETTLE_FRACTION",
    "OUTLIER_Z",
    "Plateau",
    "PlateauSearch",
    "find_plateaus",
    "resolution",
    "robust_level",
]

DEFAULT_SETTLE_FRACTION = 0.2
"""Share of each plateau's duration cut at its start when no ``settle`` time is given."""
OUTLIER_Z = 5.0
"""Modified z-score above which a sample is set aside: 5 robust sigmas, which a Gaussian
sample exceeds with probability 6e-7 (a plateau of 10^4 samples loses none to noise),
where a corrupt sample (a dropped digit, a hand-edited value) lies far beyond."""
WINDOW_FRACTION = 0.02
"""The running median spans this share of the log (5 to 51 samples, odd)."""
STEADY_NOISE = 8.0
"""A steady window's velocity range is within this many noise sigmas ..."""
STEADY_RELATIVE = 0.05
"""... or within this share of the speed, whichever is larger."""
MAX_OUTLIERS_LISTED = 20
"""Most set-aside samples listed per plateau (all are counted)."""

_MAD_SCALE = 1.4826  # MAD -> standard deviation for Gaussian noise


@dataclass(frozen=True)
class Plateau:
    """One constant-velocity plateau, reduced to robust levels.

    Attributes
    ----------
    file : Path
        The log it was found in.
    t_start, t_end : float
        Time of the first and last sample used (after the transient cut), s.
    velocity, velocity_std : float
        Robust level and spread of the velocity, rad/s or m/s.
    force, force_std : float
        Robust level and spread of the input (``gain · column``), N·m or N.
    n : int
        Samples in the levels (after the cut, without the outliers).
    n_cut : int
        Samples dropped as the transient at the start.
    outliers : tuple of (float, float, float)
        ``(t, velocity, force)`` of the set-aside samples, at most
        :data:`MAX_OUTLIERS_LISTED`.
    n_outliers : int
        How many samples were set aside in all.
    """

    file: Path
    t_start: float
    t_end: float
    velocity: float
    velocity_std: float
    force: float
    force_std: float
    n: int
    n_cut: int
    outliers: tuple[tuple[float, float, float], ...]
    n_outliers: int

    def to_dict(self) -> dict:
        """The point as map.json holds it (``file``, ``velocity``, ... ``n``, ...)."""
        return {
            "file": str(self.file),
            "velocity": self.velocity,
            "velocity_std": self.velocity_std,
            "force": self.force,
            "force_std": self.force_std,
            "n": self.n,
            "t_start": self.t_start,
            "t_end": self.t_end,
            "n_cut": self.n_cut,
            "n_outliers": self.n_outliers,
            "outliers": [{"t": t, "velocity": v, "force": f} for t, v, f in self.outliers],
        }


@dataclass(frozen=True)
class PlateauSearch:
    """The plateaus of one log and what was set aside.

    Attributes
    ----------
    plateaus : tuple of Plateau
    skipped : tuple of str
        One line per steady stretch not used, with its time span and the reason.
    settle : float or None
        The transient cut asked for, s (``None``: :data:`DEFAULT_SETTLE_FRACTION`).
    """

    plateaus: tuple[Plateau, ...]
    skipped: tuple[str, ...] = field(default=())
    settle: float | None = None


def robust_level(values: NDArray[np.float64]) -> tuple[float, float, NDArray[np.bool_]]:
    """Median and MAD of ``values``, and which samples are not corrupt spikes.

    A sample is set aside when it lies more than :data:`OUTLIER_Z` robust sigmas
    (``scale``) off the median *and* jumps away from both its neighbours by more than
    :data:`OUTLIER_Z` robust sigmas of the sample-to-sample differences (``1.4826 ·
    MAD(diff) / sqrt(2)``, at least the resolution): a spike, as a hand-edited value or
    a dropped digit makes. The second condition keeps the peaks of a smooth ripple (an
    encoder's quantisation through a filter, a cogging torque), which are far in the
    tails of the level's distribution but move with their neighbours.

    Returns
    -------
    median, scale : float
        The median and ``1.4826 · MAD`` (the mean absolute deviation scaled by
        ``sqrt(pi/2)`` when the MAD is 0), at least the signal's :func:`resolution`
        (a quantised signal's step is no outlier); 0 for a constant signal.
    inliers : ndarray of bool
        The samples that are not spikes.

    Examples
    --------
    >>> import numpy as np
    >>> from frictionlab.estimation.plateaus import robust_level
    >>> med, scale, keep = robust_level(np.array([1.0, 1.1, 0.9, 50.0, 1.0, 1.05]))
    >>> float(med), keep.tolist()
    (1.025, [True, True, True, False, True, True])
    """
    x = np.asarray(values, dtype=np.float64)
    med = float(np.median(x))
    dev = np.abs(x - med)
    scale = _MAD_SCALE * float(np.median(dev))
    if scale == 0.0:
        scale = float(np.sqrt(np.pi / 2.0) * np.mean(dev))
    # A quantised signal (an encoder's velocity, a current in steps) moves by whole steps:
    # a step is not an outlier, so the scale is at least the signal's resolution.
    step = resolution(x)
    scale = max(scale, step)
    if scale == 0.0 or x.size < 3:
        return med, scale, np.ones(x.size, dtype=bool)
    d = np.diff(x)
    jump = max(_MAD_SCALE * float(np.median(np.abs(d))) / np.sqrt(2.0), step)
    left = x - np.concatenate(([x[1]], x[:-1]))  # the first sample: against its one neighbour
    right = x - np.concatenate((x[1:], [x[-2]]))
    spike = (np.sign(left) == np.sign(right)) & (
        np.minimum(np.abs(left), np.abs(right)) > OUTLIER_Z * jump
    )
    return med, scale, ~(spike & (dev > OUTLIER_Z * scale))


def resolution(values: NDArray[np.float64]) -> float:
    """The smallest difference between two values: a quantised signal's step.

    Differences below 1e-6 of the largest ``|value|`` (rounding) do not count.

    Examples
    --------
    >>> import numpy as np
    >>> from frictionlab.estimation.plateaus import resolution
    >>> resolution(np.array([0.0, 0.5, 0.5, 1.5, 0.0]))
    0.5
    """
    x = np.unique(values)
    steps = np.diff(x)
    # rounding leaves differences of a few ulps between equal steps: not a resolution
    steps = steps[steps > 1e-6 * float(np.max(np.abs(x)))] if x.size else steps
    return float(steps.min()) if steps.size else 0.0


def _window(n: int) -> int:
    w = int(round(WINDOW_FRACTION * n))
    w = min(51, max(5, w))
    return w if w % 2 else w + 1


def _runs(mask: NDArray[np.bool_]) -> list[tuple[int, int]]:
    """``[start, stop)`` of each run of True."""
    edges = np.diff(np.concatenate(([0], mask.astype(np.int8), [0])))
    return list(zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True))


def find_plateaus(
    log: MeasuredLog, *, settle: float | None = None, min_samples: int = 20
) -> PlateauSearch:
    """The constant-velocity plateaus of ``log``, each reduced to robust levels.

    Parameters
    ----------
    log : MeasuredLog
        With a velocity and an input column.
    settle : float, optional
        Transient cut at the start of each plateau, s, ``>= 0``. Default: the first
        :data:`DEFAULT_SETTLE_FRACTION` (20 %) of each plateau's duration.
    min_samples : int, optional
        Fewest samples a plateau keeps after the cut, at least 3; default 20.

    Returns
    -------
    PlateauSearch

    Raises
    ------
    LogError
        No velocity or no input in the log.
    ParameterError
        ``settle`` or ``min_samples`` out of range.
    """
    from scipy.ndimage import maximum_filter1d, median_filter, minimum_filter1d

    if log.velocity is None or log.input is None:
        raise LogError(
            f"{log.path}: a static map needs the velocity and the input: --columns "
            "time=NAME,velocity=NAME,input=NAME"
        )
    if settle is not None and not (np.isfinite(settle) and settle >= 0.0):
        raise ParameterError(f"--settle must be a finite time >= 0 s; got {settle!r}")
    if min_samples < 3:
        raise ParameterError(f"--min-samples must be at least 3; got {min_samples}")
    t, v, u = log.t, log.velocity, log.input
    n = t.size
    w = _window(n)
    v_m = median_filter(v, size=w, mode="nearest")
    sigma = max(_MAD_SCALE * float(np.median(np.abs(v - v_m))), resolution(v))
    floor = 1e-9 * max(float(np.max(np.abs(v_m))), 1e-300)
    noise = max(STEADY_NOISE * sigma, floor)
    tol = np.maximum(noise, STEADY_RELATIVE * np.abs(v_m))
    spread = maximum_filter1d(v_m, w, mode="nearest") - minimum_filter1d(v_m, w, mode="nearest")
    plateaus: list[Plateau] = []
    skipped: list[str] = []
    for a, b in _runs(spread <= tol):
        if b - a < min_samples:
            continue  # a moment of a ramp or a transient, not a stretch worth reporting
        span = f"{log.path.name} t = {t[a]:.6g} to {t[b - 1]:.6g} s"
        level = float(np.median(v_m[a:b]))
        if abs(level) <= noise:
            skipped.append(
                f"{span}: no sliding (at rest, or stick-slip: |v| within {STEADY_NOISE:g} x "
                f"the noise or the velocity's step, {noise:.3g} {log.axis.velocity})"
            )
            continue
        cut = DEFAULT_SETTLE_FRACTION * (t[b - 1] - t[a]) if settle is None else settle
        start = a + int(np.searchsorted(t[a:b], t[a] + cut, side="left"))
        if b - start < min_samples:
            skipped.append(
                f"{span}: {b - start} sample(s) after the {cut:.3g} s transient cut, "
                f"fewer than {min_samples}"
            )
            continue
        drift = float(np.max(v_m[start:b]) - np.min(v_m[start:b]))
        allowed = 2.0 * max(noise, STEADY_RELATIVE * abs(level))
        if drift > allowed:
            skipped.append(
                f"{span}: drifts by {drift:.3g} {log.axis.velocity} after the cut (more "
                f"than {allowed:.3g}), not a plateau"
            )
            continue
        plateaus.append(_reduce(log.path, t, v, u, a, start, b))
    return PlateauSearch(tuple(plateaus), tuple(skipped), settle)


def _reduce(path: Path, t, v, u, a: int, start: int, b: int) -> Plateau:
    tv, vv, uv = t[start:b], v[start:b], u[start:b]
    _, _, keep_v = robust_level(vv)
    _, _, keep_u = robust_level(uv)
    keep = keep_v & keep_u
    out = np.flatnonzero(~keep)
    listed = tuple((float(tv[k]), float(vv[k]), float(uv[k])) for k in out[:MAX_OUTLIERS_LISTED])
    m = int(keep.sum())
    ddof = 1 if m > 1 else 0
    return Plateau(
        file=path,
        t_start=float(tv[0]),
        t_end=float(tv[-1]),
        velocity=float(np.mean(vv[keep])),
        velocity_std=float(np.std(vv[keep], ddof=ddof)),
        force=float(np.mean(uv[keep])),
        force_std=float(np.std(uv[keep], ddof=ddof)),
        n=m,
        n_cut=int(start - a),
        outliers=listed,
        n_outliers=int(out.size),
    )
