"""Closed-form exponential and norms of real 2×2 matrices (private helpers).

Every matrix of the error system (13) and of its output injection (35) is a real
2×2 matrix, so ``e^{At}`` has a closed form that is exact in the defective
(repeated-eigenvalue) case and cheap on a whole time grid at once. With
``m = tr(A)/2``, ``q² = m² − det(A)`` and ``N = A − m I`` (Cayley–Hamilton gives
``N² = q² I``)::

    e^{At} = e^{mt} ( cosh(qt) I + sinh(qt)/q · N )

which reads ``cos``/``sin`` for ``q² < 0`` and ``1``/``t`` for ``q² = 0``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq, minimize_scalar

__all__ = ["expm2", "norm2", "sup_weighted_norm"]

# Above this q·t the hyperbolic terms are evaluated as sums of decaying exponentials.
_LARGE_ARGUMENT = 20.0
_GRID_POINTS = 3000


def _phi(m: float, q2: float, t: NDArray[np.float64]) -> tuple[NDArray, NDArray]:
    """``(e^{mt} cosh(qt), e^{mt} sinh(qt)/q)`` for ``q² = q2``, stable for large ``t``."""
    if q2 > 0.0:
        q = np.sqrt(q2)
        x = q * t
        c = 0.5 * (np.exp((m + q) * t) + np.exp((m - q) * t))
        with np.errstate(over="ignore", invalid="ignore"):
            small = np.exp(m * t) * np.sinh(np.minimum(x, _LARGE_ARGUMENT)) / q
        large = (np.exp((m + q) * t) - np.exp((m - q) * t)) / (2.0 * q)
        s = np.where(x < _LARGE_ARGUMENT, small, large)
        return c, s
    if q2 < 0.0:
        w = np.sqrt(-q2)
        decay = np.exp(m * t)
        return decay * np.cos(w * t), decay * np.sin(w * t) / w
    decay = np.exp(m * t)
    return decay, t * decay


def expm2(A: ArrayLike, t: ArrayLike) -> NDArray[np.float64]:
    """Matrix exponential ``e^{A t}`` of a real 2×2 matrix on a grid of times.

    Parameters
    ----------
    A : array_like, shape (2, 2)
        Real matrix, units 1/s.
    t : array_like, shape (n,) or scalar
        Times, s, ``t >= 0``.

    Returns
    -------
    ndarray, shape (n, 2, 2) (or (2, 2) for scalar ``t``)
        ``e^{A t_k}``, exact up to rounding, including the defective case.
    """
    A = np.asarray(A, dtype=float)
    t_arr = np.asarray(t, dtype=float)
    scalar = t_arr.ndim == 0
    t_arr = np.atleast_1d(t_arr)
    m = 0.5 * (A[0, 0] + A[1, 1])
    q2 = m * m - (A[0, 0] * A[1, 1] - A[0, 1] * A[1, 0])
    N = A - m * np.eye(2)
    c, s = _phi(m, q2, t_arr)
    out = c[:, None, None] * np.eye(2) + s[:, None, None] * N
    return out[0] if scalar else out


def norm2(E: ArrayLike) -> NDArray[np.float64]:
    """Spectral norm (largest singular value) of a stack of 2×2 matrices.

    Parameters
    ----------
    E : array_like, shape (..., 2, 2)

    Returns
    -------
    ndarray, shape (...)
        ``σ_max = sqrt((‖E‖_F² + sqrt(‖E‖_F⁴ − 4 det² )) / 2)``.
    """
    E = np.asarray(E, dtype=float)
    fro2 = np.sum(E * E, axis=(-2, -1))
    det = E[..., 0, 0] * E[..., 1, 1] - E[..., 0, 1] * E[..., 1, 0]
    disc = np.sqrt(np.maximum(fro2 * fro2 - 4.0 * det * det, 0.0))
    return np.sqrt(0.5 * (fro2 + disc))


def _horizon(gamma: float, n: float, cap: float) -> float:
    """A time ``T`` past which ``e^{-γt}(1 + n·min(t, cap)) <= 1``."""
    if n <= gamma:
        return 0.0
    # ln(1 + n t) = γ t has one positive root (left side concave, slope n > γ at 0).
    g = lambda t: np.log1p(n * t) - gamma * t  # noqa: E731
    lo = max(1.0 / gamma - 1.0 / n, 1e-300)
    hi = 2.0 * lo + 1.0 / gamma
    while g(hi) > 0.0:
        hi *= 2.0
    t1 = brentq(g, lo, hi, xtol=1e-12 * hi)
    t2 = np.log1p(n * cap) / gamma if np.isfinite(cap) else np.inf
    return float(min(t1, t2))


def sup_weighted_norm(A: ArrayLike, rate: float) -> tuple[float, float]:
    """Supremum over ``t >= 0`` of ``‖e^{A t}‖₂ e^{rate·t}`` and where it is reached.

    This is the smallest ``M`` with ``‖e^{At}‖₂ <= M e^{-rate·t}`` for all ``t >= 0``
    (the constant of (30) for ``δ = rate``).

    Parameters
    ----------
    A : array_like, shape (2, 2)
        Real matrix, 1/s.
    rate : float
        Decay rate ``δ``, 1/s.

    Returns
    -------
    M : float
        The supremum, ``>= 1``; ``inf`` where it is unbounded (``rate`` above the
        spectral abscissa ``α = −max Re λ``, or equal to it for a defective matrix).
    t_star : float
        Time of the maximum, s (``inf`` when the supremum is a limit at ``t → ∞``).

    Notes
    -----
    With ``B = A + rate·I``, ``f(t) = ‖e^{Bt}‖``. For complex eigenvalues
    ``f(t + π/ω) = e^{m_B π/ω} f(t)``, so the supremum lies in the first half period.
    Otherwise ``f(t) <= e^{-γt}(1 + ‖N‖ min(t, 1/(2q)))`` with ``γ = α − rate`` gives
    a horizon beyond which ``f < 1 = f(0)``. The maximum over a dense grid on
    ``[0, horizon]`` (uniform and geometric) is refined with a bounded Brent search.
    """
    A = np.asarray(A, dtype=float)
    B = A + rate * np.eye(2)
    m = 0.5 * (B[0, 0] + B[1, 1])
    q2 = m * m - (B[0, 0] * B[1, 1] - B[0, 1] * B[1, 0])
    N = B - m * np.eye(2)
    n = float(norm2(N))
    limit = 0.0
    if q2 < 0.0:
        if m > 0.0:
            return np.inf, np.inf
        horizon = np.pi / np.sqrt(-q2)
    elif q2 == 0.0:
        if n == 0.0:
            return (1.0, 0.0) if m <= 0.0 else (np.inf, np.inf)
        if m >= 0.0:
            return np.inf, np.inf
        horizon = _horizon(-m, n, np.inf)
    else:
        q = np.sqrt(q2)
        gamma = -(m + q)
        if gamma < 0.0:
            return np.inf, np.inf
        if gamma == 0.0:
            # e^{Bt} = P1 + e^{-2qt} P2 tends to the spectral projector P1.
            P1 = 0.5 * (np.eye(2) + N / q)
            P2 = 0.5 * (np.eye(2) - N / q)
            limit = float(norm2(P1))
            horizon = np.log(max(float(norm2(P2)), 1.0) * 1e16) / (2.0 * q)
        else:
            horizon = _horizon(gamma, n, 1.0 / (2.0 * q))
    if horizon <= 0.0:
        return 1.0, 0.0
    grid = np.unique(
        np.concatenate(
            (
                [0.0],
                np.linspace(0.0, horizon, _GRID_POINTS),
                np.geomspace(horizon * 1e-9, horizon, _GRID_POINTS),
            )
        )
    )
    values = norm2(expm2(B, grid))
    k = int(np.argmax(values))
    best, t_best = float(values[k]), float(grid[k])
    lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
    if hi > lo:
        res = minimize_scalar(
            lambda t: -float(norm2(expm2(B, t))),
            bounds=(lo, hi),
            method="bounded",
            options={"xatol": 1e-14 * max(hi, 1e-300)},
        )
        if -res.fun > best:
            best, t_best = float(-res.fun), float(res.x)
    if limit > best:
        return limit, np.inf
    return max(best, 1.0), t_best
