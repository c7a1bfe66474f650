"""The paper's decay estimate (55) with the output injection of Lemma 2.1.

``μ̂ = λ − ln(M λ²)/τ``, with ``M`` of Lemma 2.1 computed numerically. It bounds the
transition matrix (46) of the *injected* operator ``A_σ + L_σ C``, not ``e`` directly,
and grows without bound with ``λ``, so it is evaluated for a given ``λ``.

References
----------
Paper, Lemma 2.1, Corollary 2.1, eqs. (35), (36), (46)–(55).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.analysis._linalg2 import sup_weighted_norm
from frictionlab.analysis._validate import check_range
from frictionlab.analysis.decay.periodic import _periodic_rate
from frictionlab.analysis.switching import SIGN_FLIP, error_system_matrices, output_matrix
from frictionlab.errors import ParameterError

__all__ = [
    "injected_bound_constant",
    "injected_decay_bound",
    "injected_periodic_decay_rate",
    "injection_gains",
]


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
        raise ParameterError(f"ratio must be a finite number in (1, inf); got {ratio!r}")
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
