"""Decay rate of the switching error system against dwell time (Remark 2.3).

* Periodic switching, ``A_1`` for ``τ`` then ``A_2`` for ``τ``: the exact rate is
  ``−ln ρ(Φ(τ)) / (2τ)`` with the monodromy matrix ``Φ(τ) = e^{A_2τ} e^{A_1τ}``.
* Random dwell times: the top Lyapunov exponent of the product of ``e^{A_σ d_k}``,
  estimated with renormalisation (Monte Carlo, explicit seed).
* A guaranteed lower bound for every signal with dwell time ``>= τ``:
  ``max_δ (δ − ln M(δ)/τ)``, which is (55) with the constants of (30) in place of
  those of (35) (i.e. with no output injection), positive iff ``τ > min ln M/δ``.
* The paper's (55) itself, ``μ̂ = λ − ln(M λ²)/τ``, with ``M`` of Lemma 2.1 computed
  numerically. It bounds the transition matrix (46) of the *injected* operator
  ``A_σ + L_σ C``, not ``e`` directly, and grows without bound with ``λ``, so it
  is evaluated for a given ``λ``.

All rates are in 1/s, a decay ``‖e(t)‖ ~ e^{−rate·t}``.

References
----------
Paper eqs. (13)–(14), (27)–(32), (35), (46), (51)–(55) and Remark 2.3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.analysis._linalg2 import expm2, sup_weighted_norm
from frictionlab.analysis._validate import check_range
from frictionlab.analysis.switching import (
    SIGN_FLIP,
    error_system_matrices,
    exponential_bound_constant,
    output_matrix,
    spectral_abscissa,
)

__all__ = [
    "RandomDwellDecay",
    "ShiftedExponentialDwell",
    "UniformDwell",
    "dwell_time_decay_lower_bound",
    "injected_bound_constant",
    "injected_decay_bound",
    "injected_periodic_decay_rate",
    "injection_gains",
    "periodic_decay_rate",
    "random_dwell_decay_rate",
]


# Above this a·τ (a = K/2) the rate is evaluated in logarithms, so nothing overflows.
_LOG_REGIME = 30.0


def _sinh_over(q2: float, t: float) -> float:
    """``sinh(qt)/q`` for ``q² = q2`` (``sin(wt)/w`` for ``q2 < 0``, ``t`` for 0)."""
    if q2 > 0.0:
        q = math.sqrt(q2)
        return math.sinh(q * t) / q
    if q2 < 0.0:
        w = math.sqrt(-q2)
        return math.sin(w * t) / w
    return t


def _excess_over_tau(a: float, L: float, q2: float, t: float, s: float) -> float:
    """``D/t`` with ``D = sinh(at)/a − |s|``, ``s = sinh(qt)/q``, without cancellation.

    For ``t² max(a², |q²|) <= 1`` the series ``D = Σ_{n>=1} t^{2n+1}/(2n+1)! (a^{2n} −
    q^{2n})`` with ``a^{2n} − q^{2n} = L h_n``, ``h_1 = 1``, ``h_{n+1} = a² h_n + q^{2n}``
    (as ``a² − q² = L``); its first term ``L t³/6`` dominates. Beyond, the difference is
    taken directly (the two terms differ by a factor >= 1.1), or, for ``q > a/2``
    (over-damped), as ``2 cosh((a+q)t/2) sinh((a−q)t/2)/a − sinh(qt)(a−q)/(aq)``.
    """
    if t * t * max(a * a, abs(q2)) <= 1.0:
        h, qpow, t2, power, fact, total = 1.0, q2, t * t, t * t, 6.0, 0.0
        for n in range(1, 40):
            term = L * h * power / fact
            total += term
            if abs(term) <= 1e-18 * abs(total):
                break
            h = a * a * h + qpow
            qpow *= q2
            power *= t2
            fact *= (2 * n + 2) * (2 * n + 3)
        return total
    if q2 > 0.0 and q2 > 0.25 * a * a:
        q = math.sqrt(q2)
        a_minus_q = L / (a + q)
        D = 2.0 * math.cosh(0.5 * (a + q) * t) * math.sinh(0.5 * a_minus_q * t) / a - math.sinh(
            q * t
        ) * a_minus_q / (a * q)
        return D / t
    return (math.sinh(a * t) / a - abs(s)) / t


def _periodic_rate_scalar(K: float, L: float, t: float) -> float:
    a = 0.5 * K
    q2 = a * a - L
    at = a * t
    if at > _LOG_REGIME:
        if q2 <= 0.0:
            # asinh(a|s|) <= asinh(at) <= 0.12 at here: no cancellation.
            return (at - math.asinh(a * abs(_sinh_over(q2, t)))) / t
        # Over-damped: asinh(y), y = (a/q) sinh(qt), in logarithms; a − q = L/(a + q).
        q = math.sqrt(q2)
        qt = q * t
        a_minus_q = L / (a + q)
        log_a_over_q = math.log1p(a_minus_q / q)
        if qt > 1.0:
            log1m = math.log1p(-math.exp(-2.0 * qt))
            log_y = log_a_over_q + qt + log1m - math.log(2.0)
        else:
            log_y = log_a_over_q + math.log(math.sinh(qt))
        w = math.exp(-2.0 * log_y)  # 1/y²; asinh(y) = ln(2y) + log1p(w/(2(sqrt(1+w)+1)))
        corr = math.log1p(w / (2.0 * (math.sqrt(1.0 + w) + 1.0)))
        if qt > 1.0:
            f = a_minus_q * t - log_a_over_q - log1m - corr
        else:
            f = at - math.log(2.0) - log_y - corr
        return f / t
    s = _sinh_over(q2, t)
    Y, y = math.sinh(at), a * abs(s)
    # f = at − asinh(y) = asinh(Y) − asinh(y) = asinh((Y² − y²)/(Y√(1+y²) + y√(1+Y²))),
    # Y² − y² = a D (Y + y): no difference of nearly equal numbers is formed.
    R = (
        a
        * _excess_over_tau(a, L, q2, t, s)
        * ((Y + y) / (Y * math.hypot(1.0, y) + y * math.hypot(1.0, Y)))
    )
    arg = R * t
    return R * (math.asinh(arg) / arg) if arg > 0.0 else R


def _periodic_rate(K: float, L: float, tau: NDArray[np.float64]) -> NDArray[np.float64]:
    """Exact rate of ``A = [[−K, −1], [L, 0]]`` for ``τ``, ``S A S`` for ``τ``, repeated.

    Closed form (derived in ``docs/analysis.md``): with ``a = K/2``, ``q² = a² − L``
    and ``s = sinh(qτ)/q``, the monodromy ``Φ = S e^{Aτ} S e^{Aτ}`` has
    ``det Φ = e^{−2Kτ}`` and ``tr(e^{Kτ}Φ) = 2 + K²s²``, so
    ``ρ(Φ) = e^{−Kτ} e^{2 asinh(a|s|)}`` and the rate is ``a − asinh(a|s|)/τ``,
    evaluated without cancellation (``_excess_over_tau``) and without overflow.
    It is ``>= 0`` (``|s| <= sinh(aτ)/a``) and ``≈ K L τ²/12`` for small ``τ``.
    """
    return np.array([_periodic_rate_scalar(K, L, float(t)) for t in tau])


def periodic_decay_rate(K: float, L: float, tau: ArrayLike) -> NDArray[np.float64]:
    """Exact decay rate of (13) under periodic switching with dwell time ``τ``.

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    tau : array_like, shape (n,)
        Dwell times, s, ``> 0``: ``A_1`` for ``τ``, then ``A_2`` for ``τ``, ...

    Returns
    -------
    ndarray, shape (n,)
        ``−ln ρ(e^{A_2τ} e^{A_1τ}) / (2τ)``, 1/s. Tends to the time-invariant rate
        ``α`` (``K/2`` for ζ <= 1) for long ``τ`` and to 0 for ``τ → 0`` (the average
        ``(A_1 + A_2)/2 = diag(−K, 0)`` does not decay in ``e_a``).

    References
    ----------
    Paper eqs. (27)–(29) and Remark 2.3.
    """
    K = check_range("K", K)
    L = check_range("L", L)
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    if not np.all(np.isfinite(tau) & (tau > 0.0)):
        raise ValueError("tau must hold finite dwell times > 0 s")
    return _periodic_rate(K, L, tau)


@dataclass(frozen=True)
class UniformDwell:
    """Dwell times drawn uniformly from ``[tau_min, tau_max]``, s."""

    tau_min: float
    tau_max: float

    def __post_init__(self) -> None:
        check_range("tau_min", self.tau_min)
        if not (math.isfinite(self.tau_max) and self.tau_max >= self.tau_min):
            raise ValueError(f"tau_max must be finite and >= tau_min; got {self.tau_max!r}")

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` dwell times, s."""
        return rng.uniform(self.tau_min, self.tau_max, size=n)


@dataclass(frozen=True)
class ShiftedExponentialDwell:
    """Dwell times ``tau_min + Exp(mean_excess)``, s: a Poisson process with dead time."""

    tau_min: float
    mean_excess: float

    def __post_init__(self) -> None:
        check_range("tau_min", self.tau_min)
        check_range("mean_excess", self.mean_excess)

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` dwell times, s."""
        return self.tau_min + rng.exponential(self.mean_excess, size=n)


@dataclass(frozen=True)
class RandomDwellDecay:
    """Monte-Carlo estimate of the decay rate under random dwell times.

    Attributes
    ----------
    rate : float
        Lyapunov-exponent estimate ``−lim (1/t) ln‖Φ(t)‖``, 1/s.
    stderr : float
        Standard error from batch means, 1/s.
    total_time : float
        Simulated time, s.
    n_intervals : int
        Number of dwell intervals used (after the burn-in).
    """

    rate: float
    stderr: float
    total_time: float
    n_intervals: int


def random_dwell_decay_rate(
    K: float,
    L: float,
    distribution: UniformDwell | ShiftedExponentialDwell,
    *,
    n_intervals: int = 20_000,
    seed: int,
    n_batches: int = 20,
    burn_in: int = 200,
) -> RandomDwellDecay:
    """Decay rate of (13) when the dwell times are random (alternating ``A_1``, ``A_2``).

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    distribution : UniformDwell or ShiftedExponentialDwell
        Law of the intervals between sign changes of ``w``.
    n_intervals : int, optional
        Intervals in the estimate.
    seed : int
        Seed of ``numpy.random.default_rng`` (draws and the initial vector).
    n_batches : int, optional
        Batches for the standard error.
    burn_in : int, optional
        Intervals discarded first, while the vector aligns with the top Oseledets
        direction.

    Returns
    -------
    RandomDwellDecay

    Notes
    -----
    ``v ← e^{A_σ d_k} v / ‖·‖`` accumulates ``Σ ln‖e^{A_σ d_k} v‖``; the rate is
    ``α − Σ ln(growth of the shifted factors) / Σ d_k``, with factors
    ``e^{(A + αI) d}`` so that nothing underflows.

    References
    ----------
    Paper eqs. (27)–(29), Remark 2.3.
    """
    A1, _ = error_system_matrices(K, L)
    alpha = spectral_abscissa(K, L)
    rng = np.random.default_rng(seed)
    d = distribution.sample(rng, burn_in + n_intervals)
    E = expm2(A1 + alpha * np.eye(2), d)
    E[1::2] = SIGN_FLIP @ E[1::2] @ SIGN_FLIP
    v = rng.standard_normal(2)
    v /= np.linalg.norm(v)
    logs = np.empty(d.size)
    for k in range(d.size):
        v = E[k] @ v
        n = math.hypot(v[0], v[1])
        logs[k] = math.log(n)
        v /= n
    logs, d = logs[burn_in:], d[burn_in:]
    rate = alpha - logs.sum() / d.sum()
    batches = np.array_split(np.arange(d.size), n_batches)
    batch_rates = np.array([alpha - logs[b].sum() / d[b].sum() for b in batches])
    stderr = float(batch_rates.std(ddof=1) / math.sqrt(n_batches))
    return RandomDwellDecay(float(rate), stderr, float(d.sum()), int(d.size))


def dwell_time_decay_lower_bound(
    K: float, L: float, tau: ArrayLike, *, n_delta: int = 400
) -> NDArray[np.float64]:
    """Guaranteed decay rate for any switching with dwell time ``>= τ``, via (30)–(32).

    ``‖φ(t)‖ <= M^{k+1} e^{−δ t}`` with ``k <= t/τ + 1`` switchings (27), (53) gives
    ``‖φ(t)‖ <= M² e^{−(δ − ln M/τ) t}``: the rate ``max_δ (δ − ln M(δ)/τ)``. This is
    (55) with ``(δ, M(δ))`` of (30) in place of ``(λ, Mλ²)`` of (35).

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    tau : array_like, shape (n,)
        Dwell times, s.
    n_delta : int, optional
        Grid of ``δ/α`` in ``[0.0025, 1]`` on which the maximum is taken (each grid
        point gives a valid bound, so the grid maximum is one too).

    Returns
    -------
    ndarray, shape (n,)
        Lower bound, 1/s; ``nan`` where no ``δ`` gives a positive rate (``τ`` at or
        below the dwell-time bound (32)).

    References
    ----------
    Paper eqs. (27), (30)–(32), (51)–(55).
    """
    alpha = spectral_abscissa(K, L)
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    deltas = alpha * np.linspace(0.0025, 1.0, n_delta)
    log_M = np.log([exponential_bound_constant(K, L, dl) for dl in deltas])
    with np.errstate(invalid="ignore"):
        rates = deltas[None, :] - log_M[None, :] / tau[:, None]
    best = np.max(np.where(np.isfinite(rates), rates, -np.inf), axis=1)
    return np.where(best > 0.0, best, np.nan)


def injection_gains(
    K: float, L: float, lam: float, *, ratio: float = 2.0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Output-injection gains ``L_i`` placing the eigenvalues of ``A_i + L_i C`` at
    ``−λ`` and ``−ratio·λ``, (35).

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    lam : float
        Target decay rate ``λ``, 1/s.
    ratio : float, optional
        Second eigenvalue as a multiple of the first, ``> 1``. Both at ``−λ``
        (``ratio = 1``) is not allowed: ``A_i + L_i C`` keeps the column ``[∓1, 0]ᵀ``,
        so it cannot be ``−λI``; it would be a Jordan block and
        ``‖e^{(A+LC)t}‖ e^{λt} ~ t`` is unbounded, so no finite ``M`` satisfies (35).

    Returns
    -------
    L1, L2 : ndarray, shape (2, 1)
        ``A_1 + L_1 C = [[−(1+r)λ, −1], [rλ², 0]]`` and ``L_2 = S L_1``.

    References
    ----------
    Paper, Lemma 2.1, Corollary 2.1, eq. (35); Cheng et al. (2005), Lemma 3.2.
    """
    lam = check_range("lam", lam)
    if not (math.isfinite(ratio) and ratio > 1.0):
        raise ValueError(f"ratio must be a finite number in (1, inf); got {ratio!r}")
    c = float(output_matrix(K)[0, 0])
    L = check_range("L", L)
    # trace(A_1 + L_1 C) = −K + c l1 = −(1 + r)λ;  det = L + c l2 = rλ².
    L1 = np.array([[(K - (1.0 + ratio) * lam) / c], [(ratio * lam * lam - L) / c]])
    return L1, SIGN_FLIP @ L1


def _injected_matrices(K: float, L: float, lam: float, ratio: float):
    A1, A2 = error_system_matrices(K, L)
    C = output_matrix(K)
    L1, L2 = injection_gains(K, L, lam, ratio=ratio)
    return A1 + L1 @ C, A2 + L2 @ C


def injected_bound_constant(K: float, L: float, lam: float, *, ratio: float = 2.0) -> float:
    """The smallest ``M`` of (35) for this ``λ``: ``sup_t ‖e^{(A_i+L_iC)t}‖ e^{λt} / λ²``.

    Lemma 2.1 asserts one ``M`` for all ``λ``; numerically the smallest constant
    depends on ``λ`` (it grows like ``1/λ`` for large ``λ`` and ``1/λ³`` for small),
    so it is returned per ``λ``. The gains are those of ``injection_gains``.

    Returns
    -------
    float
        Dimensionless when ``λ`` is in 1/s, as in (35).

    References
    ----------
    Paper eqs. (35), (36).
    """
    B1, _ = _injected_matrices(K, L, lam, ratio)
    return sup_weighted_norm(B1, lam)[0] / (lam * lam)


def injected_decay_bound(
    K: float, L: float, tau: ArrayLike, lam: float, *, ratio: float = 2.0
) -> NDArray[np.float64]:
    """The paper's decay estimate (55), ``μ̂ = λ − ln(M λ²)/τ``, for a given ``λ``.

    It is a conservative rate for the transition matrix (46) of the injected operator
    ``A_σ + L_σ C``, not for ``e`` itself: ``sup_λ μ̂ = +∞`` (``ln(Mλ²)`` grows like
    ``ln λ``), while the error system's own rate is finite. Use it to see how
    conservative the estimate is against ``injected_periodic_decay_rate``.

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    tau : array_like, shape (n,)
        Dwell times, s.
    lam : float
        Injection rate ``λ``, 1/s.
    ratio : float, optional
        See ``injection_gains``.

    Returns
    -------
    ndarray, shape (n,)
        ``μ̂``, 1/s; ``nan`` where it is not positive ((49) fails).

    References
    ----------
    Paper eqs. (35), (46)–(49), (51)–(55).
    """
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    M = injected_bound_constant(K, L, lam, ratio=ratio)
    mu = lam - math.log(M * lam * lam) / tau
    return np.where(mu > 0.0, mu, np.nan)


def injected_periodic_decay_rate(
    K: float, L: float, tau: ArrayLike, lam: float, *, ratio: float = 2.0
) -> NDArray[np.float64]:
    """Exact periodic-switching decay rate of the injected operator ``A_σ + L_σ C`` (46).

    Parameters
    ----------
    K, L, lam, ratio
        As in ``injected_decay_bound``.
    tau : array_like, shape (n,)
        Dwell times, s.

    Returns
    -------
    ndarray, shape (n,)
        1/s; (55) is below it wherever (55) is positive.
    """
    B1, _ = _injected_matrices(K, L, lam, ratio)
    tau = np.atleast_1d(np.asarray(tau, dtype=float))
    # B1 = [[−(1+r)λ, −1], [rλ², 0]]: the form of A_1, and B2 = S B1 S.
    return _periodic_rate(-float(B1[0, 0]), float(B1[1, 0]), tau)
