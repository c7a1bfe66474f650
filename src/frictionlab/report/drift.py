"""Why â_c drifts down in every LuGre hold: a bias of the adaptive law (12).

In the LuGre holds of figures 4 and 5 the estimate ``â_c`` falls from ``Fc/J`` at
about 0.17 1/s. The computations here explain it:

1. **The plant slides, in a limit cycle faster than the observer.** The relay
   ``J â_c sgn(w)`` of (3) drives a velocity oscillation of about 1400 reversals per
   second (0.3–2 ms dwell times of ``sgn(w)``) against the bristle stiffness. Each half
   cycle the axis travels several bristle lengths ``h(w)/σ0`` (about 5.7 at
   ωn = 62.8 rad/s, 2.8 at 220), so the bristle state ``z`` swings towards
   ``±z_ss(w) = ±h(w)/σ0`` and the friction has the sign of ``w`` for most of each half
   cycle (:mod:`frictionlab.report.sliding`; the fields ``bristle_fraction``,
   ``friction_sign_fraction`` and ``travel_per_half_cycle`` of :class:`HoldDrift`). Its
   least-squares Coulomb level ``⟨F sgn w⟩/⟨sgn² w⟩`` over the hold
   (:attr:`HoldDrift.coulomb_level`, divided by ``J`` to compare with ``â_c``) follows
   ``â_c`` down: the friction meets the relay it is driven by.
2. **How (12) is biased.** With ``u = u_p + J â_c sgn(w)`` the relay terms cancel in the
   observer (2), ``ŵ' = u_p/J + K e_w``, so ``ŵ`` cannot follow an oscillation this far
   above ``K``: ``e_w ≈ w`` and (12) reads ``â_c' = −L sgn(w)(w − ŵ) ≈ −L |w|``, the
   estimate falls by ``L`` rad/s² per radian the axis travels, whatever the true
   friction. :func:`hold_drift` predicts each hold's fall as ``L·TV(θ)`` (``TV`` the
   total variation of the position over the hold) and compares it with the trace. Its
   rate ``L <|w|> / â_c`` grows as ``â_c`` falls. (At rest, ``w = 0``, ``sgn(0) = 0``
   and (12) leaves ``â_c`` unchanged: the fall needs the motion.)
3. **Why not the observer's own convergence.** The error system (13) converges at the
   decay rate of ``frictionlab stability`` for the dwell times of ``sgn(w)``; at the
   dwell times of the hold oscillation (0.4–2 ms from 1 s after the jump) that rate is
   ``≈ K L τ²/12``, a few thousandths of 1/s, and it *falls* as the oscillation speeds
   up while the drift's rate rises. :func:`dwell_decay_rate` computes it from the dwell
   times (an array; :func:`histogram_decay_rate` from a histogram). And the drift's rate
   is proportional to ``L`` and independent of ``K`` (the reproduction's gain runs),
   where (13)'s decay, ``≈ K L τ²/12``, would double with ``K``.

References
----------
Paper eqs. (2), (3), (12)–(14), (74)–(76), Remark 2.3 and Remark 2.7;
``docs/reproduction.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.analysis.decay.periodic import periodic_decay_rate
from frictionlab.analysis.dwell import switching_instants
from frictionlab.errors import ParameterError
from frictionlab.report.sliding import (
    coulomb_level,
    half_cycle_measures,
    plant_series,
)
from frictionlab.report.traces import hold_windows
from frictionlab.sim.result import SimulationResult

__all__ = [
    "HoldDrift",
    "drift_of_trace",
    "dwell_decay_rate",
    "histogram_decay_rate",
    "hold_drift",
    "predicted_estimate",
    "total_variation",
]


def dwell_decay_rate(
    dwells: ArrayLike, K: float, L: float, *, counts: ArrayLike | None = None
) -> float:
    """Decay rate of the error system (13) for switching with the given dwell times.

    Over a stretch of switching with dwell time about ``d`` the error decays by
    ``exp(−rate(d)·d)`` per interval, ``rate`` the exact periodic rate
    (:func:`frictionlab.periodic_decay_rate`); over the whole sequence the logarithm of
    the decay adds up, so the rate is the time-weighted mean
    ``Σ n_k d_k rate(d_k) / Σ n_k d_k``. Exact for periodic switching; for a slowly varying
    dwell time (the hold oscillation of the LuGre plant) it agrees with the product of the
    interval matrices to about 10 %. It depends only on the distribution of the dwell
    times, so a histogram (bin centres and counts) is enough.

    Parameters
    ----------
    dwells : array_like, shape (n,)
        Dwell times between consecutive sign changes of ``w``, s, finite and ``> 0``; or
        the centres of histogram bins.
    K, L : float
        Observer gains, 1/s and 1/s².
    counts : array_like, shape (n,), optional
        How many intervals each entry of ``dwells`` stands for (a histogram's counts),
        finite and ``>= 0``; default one each.

    Returns
    -------
    float
        Decay rate, 1/s (``≈ K L τ²/12`` for short dwell times ``τ``).

    Raises
    ------
    ParameterError
        Empty or invalid ``dwells``, ``counts`` of another length or negative, or all
        counts zero.

    Examples
    --------
    >>> round(dwell_decay_rate([1e-3, 1e-3], 72.0, 1296.0), 7)
    0.0077715
    """
    d = np.atleast_1d(np.asarray(dwells, dtype=float)).ravel()
    if d.size == 0 or not np.all(np.isfinite(d) & (d > 0.0)):
        raise ParameterError("dwells must hold at least one finite dwell time > 0 s")
    n = np.ones_like(d) if counts is None else np.asarray(counts, dtype=float).ravel()
    if n.shape != d.shape or not np.all(np.isfinite(n) & (n >= 0.0)):
        raise ParameterError(
            f"counts must be {d.size} finite numbers >= 0 (one per dwell), got {n.size}"
        )
    weight = n * d
    if not weight.sum() > 0.0:
        raise ParameterError("counts are all zero: no dwell time to average")
    rate = periodic_decay_rate(K, L, d)
    return float(np.sum(weight * rate) / np.sum(weight))


def histogram_decay_rate(
    edges: ArrayLike,
    counts: ArrayLike,
    K: float,
    L: float,
    *,
    max_dwell: float = math.inf,
) -> float:
    """:func:`dwell_decay_rate` of a histogram of dwell times (an engine's dwell record).

    Each bin stands at its geometric centre ``sqrt(lo·hi)`` (the bins are log-spaced).
    A whole run's record also holds the long dwell times of the moves between holds
    (seconds, where (13) decays at up to ``K/2``), which would dominate a time-weighted
    rate; ``max_dwell`` leaves out every bin that reaches beyond it. A last bin open
    above (upper edge ``inf``, as in :class:`frictionlab.sim.result.DwellHistogram`) is
    always left out.

    Parameters
    ----------
    edges : array_like, shape (m + 1,)
        Bin edges, s, increasing, ``> 0``; the last may be ``inf``.
    counts : array_like, shape (m,)
        Number of dwell times in each bin, ``>= 0``.
    K, L : float
        Observer gains, 1/s and 1/s².
    max_dwell : float
        Bins whose upper edge is above this are left out, s (default: none).

    Raises
    ------
    ParameterError
        Edges not increasing and positive, counts of another length, or no count left.

    Examples
    --------
    >>> round(histogram_decay_rate([0.99e-3, 1.01e-3], [10], 72.0, 1296.0), 6)
    0.007771
    """
    e = np.asarray(edges, dtype=float).ravel()
    n = np.asarray(counts, dtype=float).ravel()
    ok = e.size >= 2 and np.all(np.isfinite(e[:-1])) and not np.isnan(e[-1])
    if not (ok and e[0] > 0 and np.all(np.diff(e) > 0)):
        raise ParameterError(
            "edges must be at least two increasing bin edges > 0 s (finite but the last)"
        )
    if n.size != e.size - 1:
        raise ParameterError(f"counts must have {e.size - 1} entries (one per bin), got {n.size}")
    keep = (e[1:] <= max_dwell) & np.isfinite(e[1:])
    if not keep.any():
        raise ParameterError(f"no bin ends at or below max_dwell = {max_dwell!r} s")
    centres = np.sqrt(e[:-1] * e[1:])
    return dwell_decay_rate(centres[keep], K, L, counts=n[keep])


def total_variation(x: ArrayLike) -> float:
    """``Σ |x[i+1] − x[i]|``: the distance travelled by a sampled position, its unit.

    Parameters
    ----------
    x : array_like, shape (n,)
        Samples.

    Examples
    --------
    >>> total_variation([0.0, 1.0, -1.0, 0.0])
    4.0
    """
    return float(np.sum(np.abs(np.diff(np.asarray(x, dtype=float)))))


@dataclass(frozen=True)
class HoldDrift:
    """The estimate's drift in each hold, measured and predicted (SI units).

    Attributes
    ----------
    windows : list of (float, float)
        The hold windows, s.
    a_start, a_end : list of float
        ``â_c`` at each window's first and last sample, rad/s².
    fall_measured : list of float
        ``a_start − a_end``, rad/s².
    fall_predicted : list of float
        ``L·TV(θ)`` over the window: the fall (12) gives when ``e_w ≈ w``, rad/s².
    rate_measured : list of float
        ``ln(a_start/a_end)`` over the window's length, 1/s (NaN where an end is <= 0).
    rate_predicted : list of float
        ``L <|w|> / mean â_c`` over the window, 1/s.
    dwell_rate : list of float
        :func:`dwell_decay_rate` of the window's dwell times, 1/s (NaN with none).
    dwells : ndarray
        Every dwell time of ``sgn(w)`` inside the windows, s.
    K, L : float
        The observer's gains.
    a_mean : list of float
        Mean ``â_c`` over the window, rad/s².
    coulomb_level : list of float
        Least-squares Coulomb level of the plant's friction over the window,
        ``Σ F sgn(w) / Σ sgn(w)² / J``, rad/s² (the ``a_c`` that fits ``F ≈ J a_c sgn(w)``
        best, to compare with ``â_c``); empty without the friction in the trace.
    bristle_fraction : list of float
        Fraction of the time of the window's complete half cycles (between consecutive
        sign changes of ``w``) with ``z·sgn(w) >= BRISTLE_NEAR · h(w)/σ0``; empty without
        the bristle state.
    bristle_fraction_median : list of float
        The median over the window's half cycles of that fraction.
    friction_sign_fraction : list of float
        Fraction of the same time in which the friction has the sign of ``w``.
    travel_per_half_cycle : list of float
        ``TV(θ)`` over the complete half cycles over their number, rad.
    bristle_length : list of float
        Mean ``h(w)/σ0`` over the same samples, rad.
    """

    windows: list[tuple[float, float]]
    a_start: list[float]
    a_end: list[float]
    fall_measured: list[float]
    fall_predicted: list[float]
    rate_measured: list[float]
    rate_predicted: list[float]
    dwell_rate: list[float]
    dwells: NDArray[np.float64]
    K: float
    L: float
    a_mean: list[float] = field(default_factory=list)
    coulomb_level: list[float] = field(default_factory=list)
    bristle_fraction: list[float] = field(default_factory=list)
    bristle_fraction_median: list[float] = field(default_factory=list)
    friction_sign_fraction: list[float] = field(default_factory=list)
    travel_per_half_cycle: list[float] = field(default_factory=list)
    bristle_length: list[float] = field(default_factory=list)

    @property
    def worst_prediction_error(self) -> float:
        """``max |predicted − measured| / |measured|`` over the windows (inf for a 0 fall)."""
        if not self.windows:
            raise ParameterError("no hold window: the drift is not measured")
        return max(
            abs(p - m) / abs(m) if m != 0 else math.inf
            for p, m in zip(self.fall_predicted, self.fall_measured, strict=True)
        )


def drift_of_trace(
    t: ArrayLike,
    r: ArrayLike,
    theta: ArrayLike,
    w: ArrayLike,
    a_c_hat: ArrayLike,
    *,
    K: float,
    L: float,
    skip: float,
    friction: ArrayLike | None = None,
    inertia: float | None = None,
    z: ArrayLike | None = None,
    z_ss: ArrayLike | None = None,
) -> HoldDrift:
    """:class:`HoldDrift` of a trace of an adaptive-observer run, on its hold windows.

    Parameters
    ----------
    t, r, theta, w, a_c_hat : array_like, shape (n,)
        Time (s), reference (rad, piecewise constant), position (rad), velocity (rad/s) and
        the estimate (rad/s²). The trace must resolve the sign changes of ``w`` (the
        reproduction's 10 kHz trace does: five samples or more per dwell, dwell times
        within 0.1 % of those on the step grid).
    K, L : float
        The observer's gains, 1/s and 1/s².
    skip : float
        Time after each jump left out, s.
    friction : array_like, shape (n,), optional
        The plant's friction torque, N·m, with ``inertia`` (kg·m²): gives
        :attr:`HoldDrift.coulomb_level`.
    inertia : float, optional
        The plant's inertia ``J``, kg·m², ``> 0``.
    z, z_ss : array_like, shape (n,), optional
        The bristle state and its sliding deflection ``h(w)/σ0`` at each sample, rad:
        give the half-cycle measures (:attr:`HoldDrift.bristle_fraction` and the rest).

    Raises
    ------
    ParameterError
        Arrays of different lengths, ``friction`` without a positive ``inertia``, ``z``
        without ``z_ss``, or no hold window.
    """
    arrays = [np.asarray(x, dtype=float) for x in (t, r, theta, w, a_c_hat)]
    optional = {
        k: np.asarray(v, dtype=float)
        for k, v in (("friction", friction), ("z", z), ("z_ss", z_ss))
        if v is not None
    }
    if len({x.shape for x in [*arrays, *optional.values()]}) != 1:
        raise ParameterError(
            "t, r, theta, w, a_c_hat (and friction, z, z_ss where given) must have the same length"
        )
    if "friction" in optional and not (inertia is not None and inertia > 0):
        raise ParameterError(f"inertia must be a number > 0 kg·m² with friction, got {inertia!r}")
    if ("z" in optional) != ("z_ss" in optional):
        raise ParameterError("z and z_ss go together: the bristle state and h(w)/σ0")
    t, r, theta, w, a = arrays
    windows = hold_windows(t, r, skip=skip)
    if not windows:
        raise ParameterError("no hold window (is the run too short for the skip?)")
    fields: dict[str, list] = {
        k: []
        for k in (
            "a_start",
            "a_end",
            "fall_measured",
            "fall_predicted",
            "rate_measured",
            "rate_predicted",
            "dwell_rate",
            "a_mean",
        )
    }
    if "friction" in optional:
        fields["coulomb_level"] = []
    if "z" in optional:
        for k in ("bristle_fraction", "bristle_fraction_median", "friction_sign_fraction",
                  "travel_per_half_cycle", "bristle_length"):  # fmt: skip
            fields[k] = []
    all_dwells = []
    for start, end in windows:
        inside = (t >= start) & (t <= end)
        ti, ai, wi = t[inside], a[inside], w[inside]
        span = float(ti[-1] - ti[0])
        a0, a1 = float(ai[0]), float(ai[-1])
        travelled = total_variation(theta[inside])
        fields["a_start"].append(a0)
        fields["a_end"].append(a1)
        fields["fall_measured"].append(a0 - a1)
        fields["fall_predicted"].append(L * travelled)
        ok = a0 > 0 and a1 > 0 and span > 0
        fields["rate_measured"].append(math.log(a0 / a1) / span if ok else math.nan)
        mean_a = float(np.mean(ai))
        fields["a_mean"].append(mean_a)
        sign = np.sign(wi)
        if "friction" in optional:
            level = coulomb_level(optional["friction"][inside], sign)
            fields["coulomb_level"].append(level / inertia)
        if "z" in optional:
            for k, v in half_cycle_measures(
                theta[inside], sign, optional["z"][inside], optional["z_ss"][inside],
                optional.get("friction", optional["z"])[inside],
            ).items():  # fmt: skip
                fields[k].append(v)
        fields["rate_predicted"].append(
            L * travelled / span / mean_a if mean_a > 0 and span > 0 else math.nan
        )
        dwells = np.diff(switching_instants(ti, wi)) if ti.size >= 2 else np.empty(0)
        dwells = dwells[dwells > 0]
        all_dwells.append(dwells)
        fields["dwell_rate"].append(dwell_decay_rate(dwells, K, L) if dwells.size else math.nan)
    return HoldDrift(
        windows=windows, dwells=np.concatenate(all_dwells), K=float(K), L=float(L), **fields
    )


def hold_drift(result: SimulationResult, *, skip: float) -> HoldDrift:
    """:func:`drift_of_trace` of an adaptive-observer run (its gains from the scenario).

    Parameters
    ----------
    result : SimulationResult
        A run with the adaptive observer and a piecewise-constant reference.
    skip : float
        Time after each jump left out, s.

    The friction, where the trace has it (series ``friction``), gives the least-squares
    Coulomb level; on a plant with a bristle state ``z`` and a Stribeck curve ``h(w)``
    and stiffness ``sigma0`` (LuGre) the half-cycle measures too.

    Raises
    ------
    ParameterError
        The run's compensator has no gains ``K``, ``L``, or the run has no hold window.
    """
    comp = result.scenario.compensator
    K, L = getattr(comp, "K", None), getattr(comp, "L", None)
    if K is None or L is None:
        raise ParameterError(
            f"the drift is measured on an adaptive-observer run; {result.scenario.name!r} "
            f"has compensator {type(comp).__name__} without gains K, L"
        )
    return drift_of_trace(
        result.t,
        result["r"],
        result["theta"],
        result["w"],
        result["a_c_hat"],
        K=float(K),
        L=float(L),
        skip=skip,
        **plant_series(result),
    )


def predicted_estimate(result: SimulationResult, *, skip: float) -> NDArray[np.float64]:
    """``â_c`` as (12) gives it with ``e_w = w``: ``â_c(t_0) − L·TV(θ; t_0, t)`` per hold.

    Parameters
    ----------
    result : SimulationResult
        An adaptive-observer run with a piecewise-constant reference.
    skip : float
        Time after each jump left out, s; ``t_0`` is each window's first sample.

    Returns
    -------
    ndarray, shape of ``result.t``
        The prediction inside the hold windows, rad/s²; NaN outside them.

    References
    ----------
    Paper eq. (12); :func:`hold_drift`.
    """
    L = float(getattr(result.scenario.compensator, "L", math.nan))
    t = np.asarray(result.t)
    theta = np.asarray(result["theta"])
    a = np.asarray(result["a_c_hat"])
    out = np.full(t.shape, np.nan)
    for start, end in hold_windows(t, result["r"], skip=skip):
        idx = np.flatnonzero((t >= start) & (t <= end))
        if idx.size:
            steps = np.abs(np.diff(theta[idx]))
            out[idx] = a[idx[0]] - L * np.concatenate(([0.0], np.cumsum(steps)))
    return out
