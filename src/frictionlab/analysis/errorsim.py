"""Direct simulation of the switching error system (13), independent of the monodromy.

Integrates ``ė = A_σ(t) e`` with ``scipy.integrate.solve_ivp`` one dwell interval at
a time (no step straddles a switch), renormalising ``e`` at the end of each interval
so that decays over hundreds of e-folds stay in floating point range.

References
----------
Paper eqs. (13)–(17), (25)–(27).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.integrate import solve_ivp

from frictionlab.analysis.switching import error_system_matrices

__all__ = ["ErrorSimulation", "fit_decay_rate", "simulate_switching_error"]


@dataclass(frozen=True)
class ErrorSimulation:
    """Log-norm of ``e`` at the switching instants.

    Attributes
    ----------
    switch_times : ndarray, shape (n + 1,)
        ``t_0 = 0, t_1, ..., t_n``, s.
    log_norm : ndarray, shape (n + 1,)
        ``ln ‖e(t_k)‖₂`` (``e`` in rad/s and rad/s²).
    """

    switch_times: NDArray[np.float64]
    log_norm: NDArray[np.float64]


def simulate_switching_error(
    K: float,
    L: float,
    durations: ArrayLike,
    e0: ArrayLike = (1.0, 1.0),
    *,
    first: int = 1,
    rtol: float = 1e-11,
    atol: float = 1e-14,
    method: str = "DOP853",
) -> ErrorSimulation:
    """Simulate (13) with ``σ`` alternating between 1 and 2 after each duration.

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    durations : array_like, shape (n,)
        Lengths of the intervals between sign changes of ``w``, s.
    e0 : array_like, shape (2,), optional
        Initial error ``[e_w, e_a]``, rad/s and rad/s².
    first : {1, 2}, optional
        ``σ`` on the first interval.
    rtol, atol : float, optional
        Tolerances of ``solve_ivp``; ``atol`` applies to the renormalised state.
    method : str, optional
        ``solve_ivp`` method.

    Returns
    -------
    ErrorSimulation
    """
    A = error_system_matrices(K, L)
    durations = np.asarray(durations, dtype=float)
    e = np.asarray(e0, dtype=float).copy()
    log_scale = math.log(np.linalg.norm(e))
    e /= np.linalg.norm(e)
    times = np.concatenate(([0.0], np.cumsum(durations)))
    logs = np.empty(times.size)
    logs[0] = log_scale
    sigma = first - 1
    for k, d in enumerate(durations):
        Ak = A[sigma]
        sol = solve_ivp(
            lambda _t, y, Ak=Ak: Ak @ y,
            (0.0, d),
            e,
            method=method,
            rtol=rtol,
            atol=atol,
        )
        e = sol.y[:, -1]
        n = np.linalg.norm(e)
        log_scale += math.log(n)
        logs[k + 1] = log_scale
        e = e / n
        sigma = 1 - sigma
    return ErrorSimulation(times, logs)


def fit_decay_rate(
    times: ArrayLike, log_norm: ArrayLike, *, discard_fraction: float = 0.2
) -> float:
    """Decay rate ``−d ln‖e‖/dt`` by least squares, after discarding the transient.

    Parameters
    ----------
    times : array_like, shape (n,)
        s.
    log_norm : array_like, shape (n,)
        ``ln ‖e‖``.
    discard_fraction : float, optional
        Leading fraction of the samples left out.

    Returns
    -------
    float
        1/s.
    """
    t = np.asarray(times, dtype=float)
    y = np.asarray(log_norm, dtype=float)
    start = int(discard_fraction * t.size)
    slope = np.polyfit(t[start:], y[start:], 1)[0]
    return float(-slope)
