"""Exact decay rate of the switching error system (13) under periodic switching.

``A_1`` for ``τ``, then ``A_2`` for ``τ``, repeated: the rate is
``−ln ρ(Φ(τ)) / (2τ)`` with the monodromy matrix ``Φ(τ) = e^{A_2τ} e^{A_1τ}``, here in
closed form (derived in ``docs/analysis.md``), evaluated without cancellation and
without overflow. All rates are in 1/s, a decay ``‖e(t)‖ ~ e^{−rate·t}``.

References
----------
Paper eqs. (13)–(14), (27)–(29) and Remark 2.3.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.analysis._validate import check_range
from frictionlab.errors import ParameterError

__all__ = ["periodic_decay_rate"]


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
        raise ParameterError("tau must hold finite dwell times > 0 s")
    return _periodic_rate(K, L, tau)
