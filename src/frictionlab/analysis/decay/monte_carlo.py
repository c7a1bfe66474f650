"""Monte-Carlo estimate of the decay rate of (13) under random dwell times.

The top Lyapunov exponent of the product of ``e^{A_σ d_k}``: the time average of the
exact decrements of ``sqrt(V)`` of (21) after a burn-in of ``40/K``, in independent
replicates (explicit seed); refused where the mean dwell time is too short for a
bounded cost. The method is described in ``docs/analysis.md`` ("Random dwell times").

References
----------
Paper eqs. (13)–(14), (19)–(21), (27)–(29), Remark 2.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from frictionlab.analysis._linalg2 import _phi
from frictionlab.analysis._validate import check_range
from frictionlab.analysis.decay.dwell_models import DwellDistribution
from frictionlab.analysis.switching import spectral_abscissa
from frictionlab.errors import ParameterError

__all__ = [
    "RandomDwellDecay",
    "random_dwell_decay_rate",
    "required_burn_in",
    "smallest_mean_dwell",
]


@dataclass(frozen=True)
class RandomDwellDecay:
    """Monte-Carlo estimate of the decay rate under random dwell times.

    Attributes
    ----------
    rate : float
        Lyapunov-exponent estimate ``−lim (1/t) ln‖Φ(t)‖``, 1/s: the mean of
        ``replicate_rates``.
    stderr : float
        Standard error of ``rate`` from the spread of the independent replicates
        (``std(ddof=1)/sqrt(n_replicates)``), 1/s.
    total_time : float
        Simulated time after the burn-in, all replicates together, s.
    n_intervals : int
        Dwell intervals per replicate after the burn-in.
    burn_in : int
        Dwell intervals per replicate discarded first.
    n_replicates : int
        Independent replicates (each with its own draws and initial vector).
    replicate_rates : ndarray, shape (n_replicates,)
        The estimate of each replicate, 1/s; replicate 0 uses the first
        ``burn_in + n_intervals`` draws of ``default_rng(seed)``.
    """

    rate: float
    stderr: float
    total_time: float
    n_intervals: int
    burn_in: int
    n_replicates: int
    replicate_rates: NDArray[np.float64]


# The Monte Carlo (docs/analysis.md, "Random dwell times"). Times in units of 1/K, the
# relaxation time of e_w (the direction of e relaxes at the Lyapunov gap K − 2·rate,
# ≈ K for short dwell times).
_BURN_IN_KT = 40.0  # discarded: a transient e^{−K t} is below e^{−40} when the sum starts
_STAT_KT = 500.0  # summed, per replicate: ~3 % relative standard error for 8 replicates
_MIN_BURN_IN = 200  # intervals; alignment at long dwell times, where K·d >> 1
_MIN_INTERVALS = 2000  # intervals per replicate; the spread of the draws at long dwell
_MAX_INTERVALS = 20_000_000  # default cost bound, all replicates, burn-in included
_QUAD_LIMIT = 1.0  # (K + sqrt(L))·d below this: Gram matrix by Gauss–Legendre
_CHUNK = 1 << 20  # intervals per vectorised chunk (all replicates)


def _check_count(name: str, value: object, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < minimum:
        raise ParameterError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return int(value)


def required_burn_in(K: float, distribution: DwellDistribution) -> int:
    """Smallest burn-in (intervals) ``random_dwell_decay_rate`` accepts: ``40/K`` of time.

    The component of the initial vector off the slow direction decays like ``e^{−Kt}``
    (the Lyapunov gap ``K − 2·rate`` is ``≈ K`` where dwell intervals are short); over
    ``40/K`` it falls below ``e^{−40}``. Its bias of the sum is linear in that residue
    (a cross term with the stationary ``e_w``): with ``20/K`` it was 2.6e-10 relative for
    periodic ``τ = 1e-5`` s (K = 72, L = 1296), with ``72/K`` 1e-14.
    """
    K = check_range("K", K)
    return max(1, math.ceil(_BURN_IN_KT / (K * distribution.mean)))


def smallest_mean_dwell(
    K: float, *, n_replicates: int = 8, max_intervals: int = _MAX_INTERVALS
) -> float:
    """Smallest mean dwell time, s, that ``random_dwell_decay_rate`` estimates by default.

    Its automatic burn-in and length, ``(40 + 500)/K`` of time per replicate, take
    ``540 n_replicates/(K E[d])`` intervals (plus rounding, at most 3 per replicate);
    with ``max_intervals`` that bounds ``E[d]``.
    """
    K = check_range("K", K)
    usable = max_intervals - 3 * n_replicates
    if usable <= 0:
        return math.inf
    return (_BURN_IN_KT + _STAT_KT) * n_replicates / (K * usable)


def _gl_nodes(cd_max: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gauss–Legendre rule for ``∫_0^d`` of the entire integrands of ``_gram``.

    The fewest nodes ``n`` with ``(2cd)^{2n−2} (2n)² (n!)⁴/((2n+1)((2n)!)³) <= 1e-18``,
    the remainder of the ``n``-point rule relative to ``G_11 ≈ w²d³/3`` (``c = K + √L``
    bounds the growth of the integrand's derivatives); at most 8 nodes for ``cd <= 1``.
    """
    for n in range(2, 9):
        const = math.factorial(n) ** 4 / ((2 * n + 1) * math.factorial(2 * n) ** 3)
        if (2.0 * cd_max) ** (2 * n - 2) * (2 * n) ** 2 * const <= 1e-18:
            break
    return np.polynomial.legendre.leggauss(n)


def _interval_factors(K: float, L: float, alpha: float, d: NDArray[np.float64], odd0: int):
    """Shifted factors ``e^{(B_σ + αI) d}`` and Gram matrices ``G`` for ``d`` (R, m).

    ``B_1 = [[−K, −w], [w, 0]]``, ``w = √L``: (14) in the coordinates ``(e_w, e_a/√L)``,
    where the norm is ``sqrt(V)`` of (21); ``B_2 = S B_1 S``, interval ``j`` of a row
    is ``B_1`` for ``j + odd0`` even. ``G = ∫_0^d r(t)ᵀ r(t) dt``, ``r`` the first row
    of ``e^{B t}``, so that ``e^{Bd}ᵀ e^{Bd} = I − 2K G`` (``B + Bᵀ = diag(−2K, 0)``,
    the identity behind (21)). Returned as components ``E = (e00, e01, e10, e11)``,
    ``G = (g00, g01, g11)``, each of shape (R, m).

    For ``(K + w) d <= 1``, ``G`` by Gauss–Legendre quadrature of
    ``r(t) = e^{−at}(cosh qt − a sinh(qt)/q, −w sinh(qt)/q)``: every diagonal term is
    ``>= 0``, so ``G`` keeps its relative accuracy when tiny (``G_11 ≈ w² d³/3``),
    where ``(I − EᵀE)/(2K)`` would cancel; that form is used for longer intervals.
    """
    a, w = 0.5 * K, math.sqrt(L)
    q2 = a * a - L
    c, s = _phi(alpha - a, q2, d)  # e^{(B + αI)d} = c I + s N, N = B + aI = [[−a, −w], [w, a]]
    e00, e01, e10, e11 = c - a * s, -w * s, w * s, c + a * s
    g00, g01, g11 = np.empty_like(d), np.empty_like(d), np.empty_like(d)
    short = (K + w) * d <= _QUAD_LIMIT
    every = bool(short.all())
    if every or short.any():
        ds = d if every else d[short]
        xs, ws = _gl_nodes((K + w) * float(ds.max()))
        h00, h01, h11 = np.zeros_like(ds), np.zeros_like(ds), np.zeros_like(ds)
        for x, wt in zip(xs, ws, strict=True):
            cn, sn = _phi(-a, q2, 0.5 * ds * (1.0 + x))
            r0, r1 = cn - a * sn, -w * sn
            h00 += wt * r0 * r0
            h01 += wt * r0 * r1
            h11 += wt * r1 * r1
        half = 0.5 * ds
        if every:
            g00, g01, g11 = half * h00, half * h01, half * h11
        else:
            g00[short], g01[short], g11[short] = half * h00, half * h01, half * h11
    long = ~short
    if not every:
        f = np.exp(-2.0 * alpha * d[long])  # unshift: e^{Bd} = e^{−αd} e^{(B + αI)d}
        x00, x01, x10, x11 = e00[long], e01[long], e10[long], e11[long]
        g00[long] = (1.0 - f * (x00 * x00 + x10 * x10)) / (2.0 * K)
        g01[long] = -f * (x00 * x01 + x10 * x11) / (2.0 * K)
        g11[long] = (1.0 - f * (x01 * x01 + x11 * x11)) / (2.0 * K)
    first_odd = (odd0 + 1) % 2  # S B_1 S: off-diagonals negated
    for arr in (e01, e10, g01):
        arr[:, first_odd::2] *= -1.0
    return [e00, e01, e10, e11], [g00, g01, g11]


def _compose_blocks(E, G, T, alpha: float, b: int):
    """Products of ``b`` consecutive factors (later on the left), by pairwise halving.

    ``(E_2, G_2)∘(E_1, G_1) = (E_2E_1, G_1 + E_1ᵀG_2E_1)`` (shifted ``E``: the second
    term times ``e^{−2αT_1}``): a sum of positive semi-definite terms, nothing cancels.
    """
    while b > 1:
        a00, a01, a10, a11 = (x[:, 0::2] for x in E)  # earlier
        b00, b01, b10, b11 = (x[:, 1::2] for x in E)  # later
        g00, g01, g11 = (x[:, 1::2] for x in G)
        T1 = T[:, 0::2]
        f = np.exp(-2.0 * alpha * T1)
        # H = G_2 E_1, then E_1ᵀ H.
        h00, h01 = g00 * a00 + g01 * a10, g00 * a01 + g01 * a11
        h10, h11 = g01 * a00 + g11 * a10, g01 * a01 + g11 * a11
        G = [
            G[0][:, 0::2] + f * (a00 * h00 + a10 * h10),
            G[1][:, 0::2] + f * (a00 * h01 + a10 * h11),
            G[2][:, 0::2] + f * (a01 * h01 + a11 * h11),
        ]
        E = [
            b00 * a00 + b01 * a10,
            b00 * a01 + b01 * a11,
            b10 * a00 + b11 * a10,
            b10 * a01 + b11 * a11,
        ]
        T = T1 + T[:, 1::2]
        b //= 2
    return E, G, T


def _run(K, L, alpha, d, v, b, odd0, accumulate):
    """Apply the intervals ``d`` (R, m) to the unit vectors ``v`` (R, 2) in blocks of ``b``.

    Returns the new ``v`` and, per replicate, the summed decrement ``−ln(‖Πv‖/‖v‖)`` and
    time (zeros unless ``accumulate``). Norm: ``‖(e_w, e_a/√L)‖ = sqrt(V)`` of (21),
    non-increasing; a block's decrement is ``−½ log1p(−2K vᵀGv)`` while
    ``2K vᵀGv < 1/2``, ``αT − ln‖E_shifted v‖`` otherwise (both without cancellation).
    """
    R, m = d.shape
    total = np.zeros(R)
    time = np.zeros(R)
    per_chunk = max(b, (_CHUNK // (R * b)) * b)
    x, y = v[:, 0].copy(), v[:, 1].copy()
    for start in range(0, m, per_chunk):
        dc = d[:, start : start + per_chunk]
        pad = (-dc.shape[1]) % b
        if pad:  # identity factors: E = I, G = 0, T = 0
            dc = np.concatenate([dc, np.zeros((R, pad))], axis=1)
        E, G = _interval_factors(K, L, alpha, dc, odd0 + start)
        E, G, T = _compose_blocks(E, G, dc, alpha, b)
        e00, e01, e10, e11 = E
        g00, g01, g11 = G
        dec = np.empty_like(T)
        for k in range(T.shape[1]):
            wgt = (2.0 * K) * (g00[:, k] * x * x + 2.0 * g01[:, k] * x * y + g11[:, k] * y * y)
            u0 = e00[:, k] * x + e01[:, k] * y
            u1 = e10[:, k] * x + e11[:, k] * y
            n = np.hypot(u0, u1)
            x, y = u0 / n, u1 / n
            if accumulate:
                dec[:, k] = np.where(
                    wgt < 0.5,
                    -0.5 * np.log1p(-np.clip(wgt, 0.0, 0.5)),
                    alpha * T[:, k] - np.log(n),
                )
        if accumulate:
            total += dec.sum(axis=1)
            time += T.sum(axis=1)
    return np.stack([x, y], axis=1), total, time


def random_dwell_decay_rate(
    K: float,
    L: float,
    distribution: DwellDistribution,
    *,
    seed: int,
    n_intervals: int | None = None,
    burn_in: int | None = None,
    n_replicates: int = 8,
    max_intervals: int = _MAX_INTERVALS,
) -> RandomDwellDecay:
    """Decay rate of (13) when the dwell times are random (alternating ``A_1``, ``A_2``).

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    distribution : DwellDistribution
        Law of the intervals between sign changes of ``w`` (``UniformDwell``,
        ``ShiftedExponentialDwell`` or any object with ``mean`` and ``sample``).
    seed : int
        Seed of ``numpy.random.default_rng`` (draws, then the initial vectors).
    n_intervals : int, optional
        Intervals per replicate after the burn-in, ``>= 1``; default
        ``max(2000, 500/(K E[d]))`` (``500/K`` of time: the estimate is a time average
        whose correlation time is ``~1/K``).
    burn_in : int, optional
        Intervals per replicate discarded first, ``>= required_burn_in(K, distribution)``
        (``40/K`` of time); default ``max(200, required_burn_in)``.
    n_replicates : int, optional
        Independent replicates, ``>= 2``, for the standard error.
    max_intervals : int, optional
        Cost bound: ``n_replicates (burn_in + n_intervals)`` may not exceed it.

    Returns
    -------
    RandomDwellDecay

    Raises
    ------
    ParameterError
        For counts out of range, a burn-in shorter than ``40/K`` of time, and a mean
        dwell time so short that the estimate would exceed ``max_intervals`` intervals
        (``smallest_mean_dwell(K)``, 3.0e-6 s for ``K = 72``): there a shorter run
        would return the initial transient, not the rate.

    Notes
    -----
    In the coordinates ``(e_w, e_a/√L)`` the norm is ``sqrt(V)`` of (21), and over an
    interval ``ln V`` drops by exactly ``−log1p(−2K vᵀGv)``, ``G`` the Gram matrix of
    ``e_w`` (``dV/dt = −2K e_w²``). So each decrement is ``>= 0`` and is computed without
    cancellation even when it is ``~1e-15`` (``rate ≈ K L τ²/12`` under near-periodic
    fast switching); the estimate is ``Σ decrements / Σ d`` after the burn-in, which
    converges after many ``1/K`` relaxation times, not after e-folds of the (possibly
    tiny) rate. The product is renormalised every block of ``b ~ 1/(K E[d])`` intervals
    (formed by pairwise products), so nothing under- or overflows.

    References
    ----------
    Paper eqs. (13)–(14), (19)–(21), (27)–(29), Remark 2.3.
    """
    alpha = spectral_abscissa(K, L)
    K, L = float(K), float(L)
    if not isinstance(distribution, DwellDistribution):
        raise ParameterError(
            "distribution must be a DwellDistribution (a mean, s, and sample(rng, n)); "
            f"got {type(distribution).__name__}"
        )
    n_replicates = _check_count("n_replicates", n_replicates, 2)
    max_intervals = _check_count("max_intervals", max_intervals, 1)
    mean = distribution.mean
    k_mean = K * mean
    need_burn = required_burn_in(K, distribution)
    if burn_in is None:
        burn_in = max(_MIN_BURN_IN, need_burn)
    else:
        burn_in = _check_count("burn_in", burn_in, 1)
        if burn_in < need_burn:
            raise ParameterError(
                f"burn_in must be >= {need_burn} intervals (40/K = {_BURN_IN_KT / K:.4g} s of "
                f"time at mean dwell {mean:.4g} s) for K = {K:g}; got {burn_in}"
            )
    if n_intervals is None:
        n_intervals = max(_MIN_INTERVALS, math.ceil(_STAT_KT / k_mean))
        n_intervals += n_intervals % 2  # whole periods when the law degenerates
    else:
        n_intervals = _check_count("n_intervals", n_intervals, 1)
    cost = n_replicates * (burn_in + n_intervals)
    if cost > max_intervals:
        floor = smallest_mean_dwell(K, n_replicates=n_replicates, max_intervals=max_intervals)
        raise ParameterError(
            f"mean dwell time {mean:.4g} s is too short for K = {K:g}: the estimate "
            f"needs {cost} intervals ({n_replicates} replicates x ({burn_in} + "
            f"{n_intervals})), above max_intervals = {max_intervals}; allowed: mean "
            f">= {floor:.3g}"
            " s with the default lengths (or raise max_intervals)"
        )
    rng = np.random.default_rng(seed)
    d = distribution.sample(rng, n_replicates * (burn_in + n_intervals))
    d = d.reshape(n_replicates, burn_in + n_intervals)
    v = rng.standard_normal((n_replicates, 2))
    v /= np.hypot(v[:, 0], v[:, 1])[:, None]
    b = 1
    while k_mean < 0.5 and 2 * b * k_mean <= 1.0:
        b *= 2
    v, _, _ = _run(K, L, alpha, d[:, :burn_in], v, b, 0, False)
    _, dec, time = _run(K, L, alpha, d[:, burn_in:], v, b, burn_in, True)
    rates = dec / time
    return RandomDwellDecay(
        rate=float(rates.mean()),
        stderr=float(rates.std(ddof=1) / math.sqrt(n_replicates)),
        total_time=float(time.sum()),
        n_intervals=n_intervals,
        burn_in=burn_in,
        n_replicates=n_replicates,
        replicate_rates=rates,
    )
