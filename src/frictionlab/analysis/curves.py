"""The decay-rate-against-dwell-time curve of Remark 2.3, as one result object.

References
----------
Paper, Remark 2.3, eqs. (30)–(32), (55); section 2.3 for the time-invariant rate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.analysis.decay import (
    UniformDwell,
    dwell_time_decay_lower_bound,
    injected_decay_bound,
    injected_periodic_decay_rate,
    periodic_decay_rate,
    random_dwell_decay_rate,
    smallest_mean_dwell,
)
from frictionlab.analysis.switching import (
    default_exponential_bound,
    dwell_time_bound,
    spectral_abscissa,
)

__all__ = ["DecayRateCurve", "decay_rate_curve", "default_dwell_grid"]


@dataclass(frozen=True)
class DecayRateCurve:
    """Decay rate of (13) against dwell time, with the theory's predictions.

    Attributes
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    tau : ndarray, shape (n,)
        Dwell times, s.
    periodic : ndarray, shape (n,)
        Exact rate for periodic switching (monodromy), 1/s.
    lower_bound : ndarray, shape (n,)
        Guaranteed rate ``max_δ (δ − ln M(δ)/τ)`` from (30)–(32), ``nan`` where none.
    injected_bound : ndarray, shape (n,)
        The paper's (55) for the injected operator ``A_σ + L_σC`` at
        ``λ = injected_lambda``: a rate of that operator, not a bound on the rate of ``e``.
    injected_periodic : ndarray, shape (n,)
        Exact periodic-switching rate of the injected operator, which (55) bounds, 1/s.
    injected_lambda : float
        ``λ`` of ``injected_bound``, 1/s (the time-invariant rate ``α``).
    time_invariant_rate : float
        ``α = −max Re λ(A_i)`` (``K/2`` for ζ <= 1), 1/s.
    dwell_time_bound : float
        ``ln M/δ`` of (32), s.
    random_tau : ndarray, shape (m,)
        Mean dwell times of the Monte-Carlo points, s (dwell ~ U[τ/2, 3τ/2]); only grid
        points with ``τ >= smallest_mean_dwell(K)``, where the estimate is affordable.
    random_rate, random_stderr : ndarray, shape (m,)
        Lyapunov-exponent estimates and their standard errors, 1/s.
    """

    K: float
    L: float
    tau: NDArray[np.float64]
    periodic: NDArray[np.float64]
    lower_bound: NDArray[np.float64]
    injected_bound: NDArray[np.float64]
    injected_periodic: NDArray[np.float64]
    injected_lambda: float
    time_invariant_rate: float
    dwell_time_bound: float
    random_tau: NDArray[np.float64]
    random_rate: NDArray[np.float64]
    random_stderr: NDArray[np.float64]


def default_dwell_grid(K: float, L: float, n: int = 40) -> NDArray[np.float64]:
    """Geometric grid of dwell times ``[0.02/α, 40/α]``, s (``α`` the subsystem rate)."""
    alpha = spectral_abscissa(K, L)
    return np.geomspace(0.02 / alpha, 40.0 / alpha, n)


def decay_rate_curve(
    K: float,
    L: float,
    tau: ArrayLike | None = None,
    *,
    n_random: int = 8,
    n_intervals: int | None = None,
    seed: int = 0,
) -> DecayRateCurve:
    """Compute the decay-rate curve for gains ``K``, ``L``.

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    tau : array_like, optional
        Dwell times, s; default ``default_dwell_grid(K, L)``.
    n_random : int, optional
        Number of Monte-Carlo points (random dwell ``U[τ/2, 3τ/2]``), spread over the
        grid points with ``τ >= smallest_mean_dwell(K)`` (below it the estimate would
        need more than ``max_intervals`` intervals and is refused); 0 for none.
    n_intervals : int, optional
        Intervals per replicate of each Monte-Carlo point; default automatic
        (``random_dwell_decay_rate``).
    seed : int, optional
        Seed of the first Monte-Carlo point (point ``k`` uses ``seed + k``).

    Returns
    -------
    DecayRateCurve
    """
    tau = default_dwell_grid(K, L) if tau is None else np.asarray(tau, dtype=float)
    alpha = spectral_abscissa(K, L)
    M, delta = default_exponential_bound(K, L)
    affordable = tau[tau >= smallest_mean_dwell(K)]
    if n_random and affordable.size:
        idx = np.unique(np.linspace(0, affordable.size - 1, n_random).round().astype(int))
        random_tau = affordable[idx]
    else:
        random_tau = np.empty(0)
    estimates = [
        random_dwell_decay_rate(
            K, L, UniformDwell(0.5 * tk, 1.5 * tk), n_intervals=n_intervals, seed=seed + k
        )
        for k, tk in enumerate(random_tau)
    ]
    return DecayRateCurve(
        K=float(K),
        L=float(L),
        tau=tau,
        periodic=periodic_decay_rate(K, L, tau),
        lower_bound=dwell_time_decay_lower_bound(K, L, tau),
        injected_bound=injected_decay_bound(K, L, tau, alpha),
        injected_periodic=injected_periodic_decay_rate(K, L, tau, alpha),
        injected_lambda=alpha,
        time_invariant_rate=alpha,
        dwell_time_bound=dwell_time_bound(M, delta),
        random_tau=random_tau,
        random_rate=np.array([e.rate for e in estimates]),
        random_stderr=np.array([e.stderr for e in estimates]),
    )
