"""The switching error system (13)–(14): Lyapunov, observability, (30)–(32).

``e = [e_w, e_a]`` (rad/s, rad/s²) obeys ``ė = A_σ(t) e`` with
``A_1 = [[−K, −1], [L, 0]]`` (``w >= 0``) and ``A_2 = [[−K, 1], [−L, 0]]``
(``w < 0``). ``A_2 = S A_1 S`` with the orthogonal ``S = diag(1, −1)``, so
``‖e^{A_2 t}‖₂ = ‖e^{A_1 t}‖₂``: every norm bound below is computed once, on ``A_1``.

The norm is the Euclidean 2-norm of ``e`` in its own units, as in (30); the constant
``M`` depends on that choice (in the ``P``-norm of (19) both subsystems are
non-expansive, ``M = 1`` at ``δ = 0``).

References
----------
Paper, section 2.2, eqs. (13)–(14), (19)–(23), (30)–(32).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize_scalar

from frictionlab.analysis._linalg2 import sup_weighted_norm
from frictionlab.analysis._validate import check_gains, check_range
from frictionlab.errors import ParameterError

__all__ = [
    "StabilityAnalysis",
    "analyse_stability",
    "common_lyapunov_residual",
    "default_exponential_bound",
    "dwell_time_bound",
    "error_system_eigenvalues",
    "error_system_matrices",
    "exponential_bound_constant",
    "exponential_bound_tradeoff",
    "is_observable",
    "output_matrix",
    "spectral_abscissa",
]

SIGN_FLIP = np.diag([1.0, -1.0])


def error_system_matrices(K: float, L: float) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The two subsystem matrices ``A_1`` (``w >= 0``) and ``A_2`` (``w < 0``), (14).

    Parameters
    ----------
    K : float
        Observer gain, 1/s, ``K > 0``.
    L : float
        Adaptation gain, 1/s², ``L > 0``.

    Returns
    -------
    A1, A2 : ndarray, shape (2, 2)

    References
    ----------
    Paper eq. (14).
    """
    K = check_range("K", K)
    L = check_range("L", L)
    A1 = np.array([[-K, -1.0], [L, 0.0]])
    return A1, SIGN_FLIP @ A1 @ SIGN_FLIP


def output_matrix(K: float) -> NDArray[np.float64]:
    """``C = [sqrt(2K), 0]`` of (22), shape (1, 2)."""
    K = check_range("K", K)
    return np.array([[math.sqrt(2.0 * K), 0.0]])


def _lyapunov_matrix(L: float) -> NDArray[np.float64]:
    """``P = diag(1, L_1)`` with ``L_1 = 1/L``, (19); ``V = eᵀPe/2`` (20)."""
    L = check_range("L", L)
    return np.diag([1.0, 1.0 / L])


def common_lyapunov_residual(K: float, L: float) -> float:
    """Relative residual of the common Lyapunov equation (21), maximised over ``i``.

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².

    Returns
    -------
    float
        ``max_i ‖A_iᵀP + P A_i + diag(2K, 0)‖_F / (2‖A_i‖_F‖P‖_F + 2K)``; of the
        order of machine precision when (21) holds.

    References
    ----------
    Paper eqs. (19), (21), (23).
    """
    P = _lyapunov_matrix(L)
    Q = np.diag([2.0 * K, 0.0])
    worst = 0.0
    for A in error_system_matrices(K, L):
        residual = np.linalg.norm(A.T @ P + P @ A + Q)
        scale = 2.0 * np.linalg.norm(A) * np.linalg.norm(P) + 2.0 * K
        worst = max(worst, float(residual / scale))
    return worst


def is_observable(A: NDArray[np.float64], C: NDArray[np.float64]) -> bool:
    """Whether ``(A, C)`` is observable: ``[C; CA]`` has full rank 2.

    Parameters
    ----------
    A : ndarray, shape (2, 2)
    C : ndarray, shape (1, 2)

    Returns
    -------
    bool
        Rank decided by ``numpy.linalg.matrix_rank`` (SVD, default tolerance).

    References
    ----------
    Paper, text after (23); for (14), (22) ``det [C; CA_i] = ∓2K ≠ 0``.
    """
    O = np.vstack([C, C @ A])  # noqa: E741
    return bool(np.linalg.matrix_rank(O) == A.shape[0])


def error_system_eigenvalues(K: float, L: float) -> NDArray[np.complex128]:
    """Common eigenvalues of ``A_1`` and ``A_2``: roots of ``s² + K s + L``, 1/s.

    Computed from the quadratic formula, so the double root ``−K/2`` at ``K² = 4L``
    (ζ = 1) is exact (a general eigen-solver splits it by about ``sqrt(eps)``).

    Returns
    -------
    ndarray, shape (2,), complex
        Ordered by real part, then imaginary part.

    References
    ----------
    Paper, section 2.3: ``|sI − A_i| = s² + K s + L``.
    """
    K = check_range("K", K)
    L = check_range("L", L)
    disc = 0.25 * K * K - L
    if disc >= 0.0:
        r = math.sqrt(disc)
        # The root nearer 0 as L/(−K/2 − r): no cancellation for heavily over-damped gains.
        return np.array([-0.5 * K - r, -L / (0.5 * K + r)], dtype=complex)
    w = math.sqrt(-disc)
    return np.array([complex(-0.5 * K, -w), complex(-0.5 * K, w)])


def spectral_abscissa(K: float, L: float) -> float:
    """Decay rate ``α = −max Re λ(A_i)`` of the time-invariant subsystems, 1/s.

    ``α = K/2`` for ``K² <= 4L`` (ζ <= 1), ``K/2 − sqrt(K²/4 − L)`` otherwise, computed
    as ``L/(K/2 + sqrt(K²/4 − L))`` (no cancellation for heavily over-damped gains).
    """
    K = check_range("K", K)
    L = check_range("L", L)
    disc = 0.25 * K * K - L
    # K/2 − sqrt(K²/4 − L) = L/(K/2 + sqrt(K²/4 − L)), without the cancellation.
    return 0.5 * K if disc <= 0.0 else L / (0.5 * K + math.sqrt(disc))


def exponential_bound_constant(K: float, L: float, delta: float) -> float:
    """The smallest ``M`` with ``‖e^{A_i t}‖₂ <= M e^{−δt}`` for all ``t >= 0``, (30).

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    delta : float
        Decay rate, 1/s, ``0 <= δ <= α`` (``α`` = ``spectral_abscissa``).

    Returns
    -------
    float
        ``M(δ) = sup_t ‖e^{A_1 t}‖₂ e^{δt}`` (same for ``A_2``); ``inf`` for
        ``δ > α`` and, in the defective case ``ζ = 1``, for ``δ = α``.

    References
    ----------
    Paper eq. (30).
    """
    A1, _ = error_system_matrices(K, L)
    return sup_weighted_norm(A1, float(delta))[0]


def exponential_bound_tradeoff(
    K: float, L: float, deltas: NDArray[np.float64] | None = None, *, n: int = 60
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The trade-off curve ``M(δ)`` of (30) for ``δ`` in ``(0, α)``.

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    deltas : ndarray, optional
        Decay rates, 1/s. Default: ``α · linspace(0.01, 0.99, n)``.
    n : int, optional
        Number of default grid points.

    Returns
    -------
    deltas : ndarray, shape (n,)
    M : ndarray, shape (n,)
    """
    alpha = spectral_abscissa(K, L)
    if deltas is None:
        deltas = alpha * np.linspace(0.01, 0.99, n)
    deltas = np.asarray(deltas, dtype=float)
    M = np.array([exponential_bound_constant(K, L, d) for d in deltas])
    return deltas, M


def default_exponential_bound(K: float, L: float) -> tuple[float, float]:
    """The pair ``(M, δ)`` of (30) that minimises the dwell-time bound ``ln M / δ`` (32).

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².

    Returns
    -------
    M : float
        ``M(δ)``, dimensionless, ``>= 1``.
    delta : float
        The minimising decay rate, 1/s, in ``(0, α]`` (``α`` reached only where
        ``M(α)`` is finite, i.e. not for ζ = 1).

    Notes
    -----
    ``ln M(δ)/δ`` is minimised with a bounded Brent search over ``δ/α`` in
    ``[10⁻⁴, 1 − 10⁻⁹]``; the end point ``δ = α`` is also tried where ``M(α) < ∞``.

    References
    ----------
    Paper eqs. (30), (32).
    """
    alpha = spectral_abscissa(K, L)

    def objective(x: float) -> float:
        M = exponential_bound_constant(K, L, x * alpha)
        return math.log(M) / (x * alpha) if np.isfinite(M) else math.inf

    res = minimize_scalar(
        objective, bounds=(1e-4, 1.0 - 1e-9), method="bounded", options={"xatol": 1e-10}
    )
    best_x, best = float(res.x), float(res.fun)
    at_alpha = objective(1.0)
    if at_alpha < best:
        best_x = 1.0
    delta = best_x * alpha
    return exponential_bound_constant(K, L, delta), delta


def dwell_time_bound(M: float, delta: float) -> float:
    """Sufficient dwell time of Proposition 2.2: ``τ_D > ln M / δ``, (32), in s."""
    if not (M >= 1.0 and delta > 0.0):
        raise ParameterError(f"need M >= 1 and delta > 0, got M={M!r}, delta={delta!r}")
    return math.log(M) / delta


@dataclass(frozen=True)
class StabilityAnalysis:
    """What section 2.2 says about the error system for given gains.

    Attributes
    ----------
    K, L : float
        Observer gains, 1/s and 1/s².
    A1, A2 : ndarray, shape (2, 2)
        Subsystem matrices (14).
    eigenvalues : ndarray, shape (2,), complex
        Common eigenvalues of ``A_1`` and ``A_2``, 1/s.
    spectral_abscissa : float
        ``α = −max Re λ``, 1/s: the decay rate of each time-invariant subsystem.
    common_lyapunov_residual : float
        Relative residual of (21).
    observable : bool
        Whether both ``(A_i, C)`` with ``C`` of (22) are observable.
    M, delta : float
        Constants of (30), chosen by ``default_exponential_bound``.
    dwell_time_bound : float
        ``ln M / δ`` of (32), s.

    References
    ----------
    Paper, section 2.2, eqs. (14), (21), (22), (30), (32).
    """

    K: float
    L: float
    A1: NDArray[np.float64]
    A2: NDArray[np.float64]
    eigenvalues: NDArray[np.complex128]
    spectral_abscissa: float
    common_lyapunov_residual: float
    observable: bool
    M: float
    delta: float
    dwell_time_bound: float


def analyse_stability(K: float, L: float) -> StabilityAnalysis:
    """Run the checks of section 2.2 for gains ``K``, ``L``.

    Parameters
    ----------
    K, L : float
        Observer gains, 1/s and 1/s²: ``L`` in ``[1e-200, 1e200]`` and
        ``ζ = K/(2 sqrt(L))`` in ``[1e-6, 1e6]`` (the ranges of the gain design).

    Returns
    -------
    StabilityAnalysis

    Raises
    ------
    DesignSpecificationError
        Gains outside those ranges (e.g. ``K = 1e6, L = 1e-6``, ``α = 1e-12`` 1/s).

    References
    ----------
    Paper eqs. (14), (21), (22), (30), (32).
    """
    K, L = check_gains(K, L)
    A1, A2 = error_system_matrices(K, L)
    C = output_matrix(K)
    eig = error_system_eigenvalues(K, L)
    M, delta = default_exponential_bound(K, L)
    return StabilityAnalysis(
        K=float(K),
        L=float(L),
        A1=A1,
        A2=A2,
        eigenvalues=eig.astype(complex),
        spectral_abscissa=spectral_abscissa(K, L),
        common_lyapunov_residual=common_lyapunov_residual(K, L),
        observable=is_observable(A1, C) and is_observable(A2, C),
        M=M,
        delta=delta,
        dwell_time_bound=dwell_time_bound(M, delta),
    )
