"""Section 2.2 checks: (14), (21), (22), (30), (32)."""

import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st

from frictionlab.analysis import (
    DesignSpecificationError,
    analyse_stability,
    common_lyapunov_residual,
    default_exponential_bound,
    dwell_time_bound,
    error_system_eigenvalues,
    error_system_matrices,
    exponential_bound_constant,
    exponential_bound_tradeoff,
    is_observable,
    output_matrix,
    spectral_abscissa,
    switching,
)
from frictionlab.analysis.switching import _lyapunov_matrix as lyapunov_matrix

gains = st.floats(1e-3, 1e4)
S = np.diag([1.0, -1.0])


def test_matrices_of_14():
    A1, A2 = error_system_matrices(72.0, 1296.0)
    np.testing.assert_array_equal(A1, [[-72, -1], [1296, 0]])  # (14), w >= 0
    np.testing.assert_array_equal(A2, [[-72, 1], [-1296, 0]])  # (14), w < 0
    np.testing.assert_array_equal(S @ A1 @ S, A2)


@settings(max_examples=100, deadline=None)
@given(K=gains, L=gains)
def test_common_lyapunov_equation_21_holds_to_machine_precision(K, L):
    assert common_lyapunov_residual(K, L) < 1e-14
    P = lyapunov_matrix(L)
    C = output_matrix(K)
    for A in error_system_matrices(K, L):
        lhs = A.T @ P + P @ A
        np.testing.assert_allclose(lhs, -C.T @ C, atol=1e-14 * (K + 1))  # (23)


def test_lyapunov_residual_detects_a_wrong_P(monkeypatch):
    # With P = diag(1, L) instead of diag(1, 1/L), (21) fails unless L = 1. By hand:
    # A_1ᵀP + P A_1 + diag(2K, 0) = [[0, L² − 1], [L² − 1, 0]], Frobenius norm
    # sqrt(2)(L² − 1); the scale is 2‖A_1‖_F‖P‖_F + 2K = 2 sqrt(K² + 1 + L²) sqrt(1 + L²) + 2K
    # (A_2 gives the same).
    K, L = 72.0, 1296.0
    monkeypatch.setattr(switching, "_lyapunov_matrix", lambda L: np.diag([1.0, L]))
    expected = (
        math.sqrt(2) * (L**2 - 1) / (2 * math.sqrt(K**2 + 1 + L**2) * math.sqrt(1 + L**2) + 2 * K)
    )
    assert expected > 0.5  # 0.7068: far from the 1e-14 of the true P
    assert common_lyapunov_residual(K, L) == pytest.approx(expected, rel=1e-12)


def test_spectral_abscissa_of_heavily_overdamped_gains():
    # α = K/2 − sqrt(K²/4 − L) = L/(K/2 + sqrt(K²/4 − L)). K = 1e8, L = 1:
    # 1/(5e7 + sqrt(2.5e15 − 1)) = 1e-8 (1 + 1e-16); the difference form gave −7.45e-9.
    assert spectral_abscissa(1e8, 1.0) == pytest.approx(1e-8, rel=1e-15)
    np.testing.assert_allclose(error_system_eigenvalues(1e8, 1.0).real, [-1e8, -1e-8], rtol=1e-15)
    # K = 1e6, L = 1e-6: 1e-6/(5e5 + sqrt(2.5e11 − 1e-6)) = 1e-12 (the difference gave 0).
    assert spectral_abscissa(1e6, 1e-6) == pytest.approx(1e-12, rel=1e-15)


def test_gains_too_overdamped_to_analyse_are_refused():
    # ζ = K/(2 sqrt(L)) = 5e8 > 1e6 (ZETA_RANGE): a clear error, not ZeroDivisionError.
    with pytest.raises(DesignSpecificationError) as info:
        analyse_stability(1e6, 1e-6)
    assert info.value.parameter == "K" and "1e+06" in info.value.allowed


@settings(max_examples=50, deadline=None)
@given(K=gains, L=gains)
def test_observable_pairs_22(K, L):
    C = output_matrix(K)
    assert all(is_observable(A, C) for A in error_system_matrices(K, L))


def test_unobservable_pair_is_reported():
    # Measuring e_a of a diagonal system says nothing about e_w.
    assert not is_observable(np.diag([-1.0, -2.0]), np.array([[0.0, 1.0]]))


def test_eigenvalues_exact_double_root_at_zeta_one():
    np.testing.assert_array_equal(error_system_eigenvalues(72.0, 1296.0), [-36.0, -36.0])
    eig = error_system_eigenvalues(36.0, 1296.0)  # ζ = 0.5
    np.testing.assert_allclose(
        np.sort_complex(np.linalg.eigvals(error_system_matrices(36, 1296)[0])), eig
    )
    assert spectral_abscissa(36.0, 1296.0) == 18.0  # K/2 for ζ <= 1
    assert spectral_abscissa(200.0, 1296.0) == pytest.approx(100 - math.sqrt(100**2 - 1296))


@pytest.mark.parametrize(("K", "L"), [(72.0, 1296.0), (36.0, 1296.0), (200.0, 1296.0), (3.0, 0.5)])
def test_M_delta_bound_e_At_on_a_dense_grid(K, L):
    M, delta = default_exponential_bound(K, L)
    t = np.linspace(0.0, 12.0 / delta, 20_001)
    for A in error_system_matrices(K, L):
        # e^{A t_k} = (e^{A h})^k from scipy's Padé expm, independent of the closed form inside.
        step = scipy.linalg.expm(A * (t[1] - t[0]))
        E = np.empty((t.size, 2, 2))
        E[0] = np.eye(2)
        for k in range(1, t.size):
            E[k] = step @ E[k - 1]
        norms = np.linalg.norm(E, 2, axis=(1, 2))
        ratio = norms * np.exp(delta * t)
        assert ratio.max() <= M * (1 + 1e-9)  # (30) holds
        assert ratio.max() >= M * (1 - 1e-4)  # and M is the smallest such constant


def test_M_blows_up_at_the_spectral_abscissa_when_defective():
    # ζ = 1: e^{At} = e^{−36t}(I + tN), so M(δ) ~ ‖N‖/(e(α − δ)) -> inf as δ -> α = 36.
    K, L = 72.0, 1296.0
    gaps = np.array([1.0, 0.1, 0.01])
    M = np.array([exponential_bound_constant(K, L, 36.0 - g) for g in gaps])
    N = error_system_matrices(K, L)[0] + 36 * np.eye(2)
    np.testing.assert_allclose(M * gaps, np.linalg.norm(N, 2) / math.e, rtol=0.05)
    assert exponential_bound_constant(K, L, 36.0) == math.inf
    # Not defective (ζ = 0.5): M(α) is finite.
    assert math.isfinite(exponential_bound_constant(36.0, 1296.0, 18.0))


def test_default_delta_minimises_the_dwell_bound_over_the_tradeoff():
    K, L = 72.0, 1296.0
    M, delta = default_exponential_bound(K, L)
    deltas, Ms = exponential_bound_tradeoff(K, L, n=200)
    assert dwell_time_bound(M, delta) <= np.min(np.log(Ms) / deltas) * (1 + 1e-6)
    assert 0 < delta < 36.0


def test_analyse_stability_K72_L1296():
    a = analyse_stability(72.0, 1296.0)
    assert a.observable
    assert a.common_lyapunov_residual < 1e-15
    assert a.dwell_time_bound == pytest.approx(math.log(a.M) / a.delta)
    # Computed by this module (docs/analysis.md); guards against silent changes.
    assert a.M == pytest.approx(69.47, rel=1e-3)
    assert a.delta == pytest.approx(29.13, rel=1e-3)
    assert a.dwell_time_bound == pytest.approx(0.1456, rel=1e-3)
