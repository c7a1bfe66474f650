"""A guaranteed decay rate for every switching signal with dwell time ``>= τ``.

``max_δ (δ − ln M(δ)/τ)``, which is (55) with the constants of (30) in place of those
of (35) (i.e. with no output injection), positive iff ``τ > min ln M/δ``.

References
----------
Paper eqs. (27), (30)–(32), (51)–(55).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.analysis.switching import exponential_bound_constant, spectral_abscissa

__all__ = ["dwell_time_decay_lower_bound"]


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
