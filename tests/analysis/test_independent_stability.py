"""Section 2.2's numbers against brute force computed here, not by the package.

``M(δ)`` of (30) against the maximum of ``‖expm(A_i t)‖₂ e^{δt}`` on a dense grid
(scipy.linalg.expm), the dwell-time bound (32) against a grid search over ``δ``, the
eigenvalues, (21) and observability against numpy.
"""

import math

import numpy as np
import pytest
from scipy import linalg

import frictionlab as fl
from frictionlab import analysis as an
from frictionlab.analysis.switching import _lyapunov_matrix

# (K, L): the paper's ζ = 1 design (Remark after Fig. 2), under- and over-damped gains.
GAINS = [(72.0, 1296.0), (20.0, 1296.0), (200.0, 1296.0)]


def _matrices(K, L):
    # (14), written out: A_1 for w >= 0, A_2 for w < 0.
    return np.array([[-K, -1.0], [L, 0.0]]), np.array([[-K, 1.0], [-L, 0.0]])


def _alpha(K, L):
    return -max(np.linalg.eigvals(_matrices(K, L)[0]).real)


def _log_norm_grid(A, t0, h, n):
    """``ln ‖expm(A t)‖₂`` at ``t = t0 + k h``, k < n: one expm per step, then its powers,
    renormalised at every step (the norm itself underflows far out: e^{−αt})."""
    step = linalg.expm(A * h)
    E = linalg.expm(A * t0)
    log_scale = np.empty(n)
    stack = np.empty((n, 2, 2))
    total = 0.0
    for k in range(n):
        if k:
            E = step @ E
        size = math.hypot(*E.ravel())  # Frobenius: only to keep E near 1
        E = E / size
        total += math.log(size)
        log_scale[k] = total
        stack[k] = E
    return log_scale + np.log(np.linalg.norm(stack, ord=2, axis=(1, 2)))


def _brute_force_M(A, delta, alpha):
    """max over a dense grid of ‖expm(A t)‖₂ e^{δt}, refined around the coarse maximum."""
    # Past ~40/(α − δ) the weight has decayed by e^{-40}; at δ ≈ α (ζ != 1: the weighted
    # norm is periodic or tends to its limit) 40/α is enough.
    gap = alpha - delta
    horizon = 40.0 / gap if gap > 1e-6 * alpha else 40.0 / alpha
    n = 2001
    h = horizon / (n - 1)

    def log_weighted(t0, step, count):
        # In logarithms: e^{δt} alone overflows at the end of the horizon.
        return _log_norm_grid(A, t0, step, count) + delta * (t0 + step * np.arange(count))

    values = log_weighted(0.0, h, n)
    i = int(np.argmax(values))
    start = max(i - 1, 0) * h
    return math.exp(max(values.max(), log_weighted(start, 2 * h / 500, 501).max()))


@pytest.mark.parametrize(("K", "L"), GAINS)
@pytest.mark.parametrize("fraction", [0.0, 0.3, 0.7, 0.95])
def test_M_of_30_is_the_supremum_of_the_weighted_norm(K, L, fraction):
    alpha = _alpha(K, L)
    delta = fraction * alpha
    M = an.exponential_bound_constant(K, L, delta)
    for A in _matrices(K, L):
        brute = _brute_force_M(A, delta, alpha)
        # The grid maximum is below the supremum; the refined grid (spacing 4e-3 of the
        # coarse one) is within ~1e-8 relative of it at a smooth maximum, exact when the
        # maximum is at t = 0. Under-damped at δ near α the weighted norm has many nearly
        # equal maxima and the coarse one may pick a neighbour: measured 1.1e-6, so 1e-5.
        assert brute <= M * (1 + 1e-9)
        assert M == pytest.approx(brute, rel=1e-5)
    assert M >= 1.0  # t = 0 is in the supremum


def test_M_is_infinite_beyond_the_spectral_abscissa():
    K, L = 20.0, 1296.0
    alpha = _alpha(K, L)  # K/2 = 10 for ζ < 1
    assert an.spectral_abscissa(K, L) == pytest.approx(alpha, rel=1e-14)
    assert math.isinf(an.exponential_bound_constant(K, L, 1.01 * alpha))
    # ζ = 1 is defective: ‖e^{At}‖ ~ t e^{−αt}, so M(α) is infinite too.
    assert math.isinf(an.exponential_bound_constant(72.0, 1296.0, 36.0))
    # ζ < 1 is not: M(α) is finite (the weighted norm is periodic in t).
    assert math.isfinite(an.exponential_bound_constant(K, L, alpha))


@pytest.mark.parametrize(("K", "L"), GAINS)
def test_dwell_time_bound_is_the_minimum_of_ln_M_over_delta(K, L):
    alpha = _alpha(K, L)
    A1, _ = _matrices(K, L)
    # δ/α on a grid including 1: for distinct eigenvalues M(α) is finite and the
    # minimum of ln M/δ can be there (ζ = 1: M(α) = inf).
    grid = alpha * np.linspace(0.04, 1.0, 25)
    brute = [math.log(_brute_force_M(A1, d, alpha)) / d for d in grid]
    best = min(brute)
    result = an.analyse_stability(K, L)
    # The package minimises over continuous δ: its bound is not above the grid's
    # minimum (up to the brute force's 1e-6 relative in M), and not far below it (the
    # spacing α/25 costs at most ~1 % of a smooth minimum).
    assert result.dwell_time_bound <= best * (1 + 1e-6)
    assert result.dwell_time_bound == pytest.approx(best, rel=1e-2)
    # And its (M, δ) pair is a true pair of (30): M is the brute-force supremum at δ.
    assert result.M == pytest.approx(_brute_force_M(A1, result.delta, alpha), rel=1e-6)
    assert result.dwell_time_bound == pytest.approx(math.log(result.M) / result.delta, rel=1e-12)
    assert 0.0 < result.delta <= alpha * (1 + 1e-12)


def test_dwell_time_bound_formula_and_its_range():
    # (32): τ_D = ln M / δ.
    assert an.dwell_time_bound(math.e**2, 4.0) == pytest.approx(0.5, rel=1e-15)
    assert an.dwell_time_bound(1.0, 1e-3) == 0.0  # M = 1 allowed: no dwell time needed
    for M, delta in ((0.999, 1.0), (2.0, 0.0), (2.0, -1.0), (math.nan, 1.0)):
        with pytest.raises(fl.ParameterError, match="need M >= 1 and delta > 0"):
            an.dwell_time_bound(M, delta)
    with pytest.raises(fl.errors.FrictionLabError):
        an.dwell_time_bound(0.5, 1.0)


@pytest.mark.parametrize(("K", "L"), GAINS)
def test_eigenvalues_lyapunov_and_observability_against_numpy(K, L):
    A1, A2 = _matrices(K, L)
    np.testing.assert_array_equal(an.error_system_matrices(K, L)[0], A1)
    np.testing.assert_array_equal(an.error_system_matrices(K, L)[1], A2)
    roots = np.sort_complex(np.roots([1.0, K, L]).astype(complex))
    # np.roots splits the double root of ζ = 1 by ~sqrt(eps)·K: 1e-6 relative.
    np.testing.assert_allclose(an.error_system_eigenvalues(K, L), roots, rtol=1e-6)
    # (19)-(21): P = diag(1, 1/L) solves A_iᵀP + P A_i = −diag(2K, 0) for both i.
    P = np.diag([1.0, 1.0 / L])
    for A in (A1, A2):
        np.testing.assert_allclose(A.T @ P + P @ A, np.diag([-2.0 * K, 0.0]), atol=1e-12 * K)
    np.testing.assert_allclose(_lyapunov_matrix(L), P, rtol=1e-15)
    assert an.common_lyapunov_residual(K, L) < 1e-15
    C = np.array([[math.sqrt(2 * K), 0.0]])  # (22)
    np.testing.assert_allclose(an.output_matrix(K), C, rtol=1e-15)
    result = an.analyse_stability(K, L)
    assert result.observable
    assert result.spectral_abscissa == pytest.approx(_alpha(K, L), rel=1e-6)


def test_a_wrong_lyapunov_matrix_has_a_residual():
    # The residual is a measure, not a constant: for A_1 with a P of the wrong L it is
    # |L' − L|·(off-diagonal), O(1) relative here.
    assert an.common_lyapunov_residual(72.0, 1296.0) < 1e-15
    A1, _ = _matrices(72.0, 1296.0)
    P_wrong = np.diag([1.0, 1.0 / 1000.0])
    assert np.abs(A1.T @ P_wrong + P_wrong @ A1 + np.diag([144.0, 0.0])).max() > 0.1


def test_unobservable_pair_is_detected():
    A = np.array([[-1.0, 0.0], [0.0, -2.0]])
    assert not an.is_observable(A, np.array([[1.0, 0.0]]))  # e_2 never reaches y
    assert an.is_observable(A + np.array([[0.0, 1.0], [0.0, 0.0]]), np.array([[1.0, 0.0]]))


@pytest.mark.parametrize("disc", [0.5, -0.5, 1e-3])
def test_eigenvalues_near_critical_damping(disc):
    # K²/4 − L within 1 of 0 (either sign): the branch between real and complex roots.
    L = 100.0
    K = 2.0 * math.sqrt(L + disc)
    roots = np.sort_complex(np.roots([1.0, K, L]).astype(complex))
    np.testing.assert_allclose(an.error_system_eigenvalues(K, L), roots, rtol=1e-12)
    assert an.spectral_abscissa(K, L) == pytest.approx(-roots.real.max(), rel=1e-12)


def test_tradeoff_curve_defaults_and_keywords():
    # The default grid is 60 points of δ/α in [0.01, 0.99]; K, L may be given by name.
    deltas, M = an.exponential_bound_tradeoff(K=72.0, L=1296.0)
    assert deltas.shape == M.shape == (60,)
    np.testing.assert_allclose(deltas / 36.0, np.linspace(0.01, 0.99, 60), rtol=1e-14)
    assert np.all(np.diff(M) > 0)  # a faster guaranteed decay costs a larger M


def test_stability_analysis_is_immutable():
    import dataclasses

    result = an.analyse_stability(72.0, 1296.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        result.M = 1.0
