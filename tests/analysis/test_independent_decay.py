"""The periodic decay rate's closed form against the monodromy matrix built with expm."""

import math

import numpy as np
import pytest
from scipy import linalg

import frictionlab as fl
from frictionlab import analysis as an


def _brute_force_rate(K, L, tau):
    """−ln ρ(e^{A_2τ} e^{A_1τ}) / (2τ), (14) written out, scipy's expm and eigvals."""
    A1 = np.array([[-K, -1.0], [L, 0.0]])
    A2 = np.array([[-K, 1.0], [-L, 0.0]])
    monodromy = linalg.expm(A2 * tau) @ linalg.expm(A1 * tau)
    return -math.log(max(abs(np.linalg.eigvals(monodromy)))) / (2 * tau)


@pytest.mark.parametrize(
    ("K", "L", "tau"),
    [
        (72.0, 1296.0, 0.01),  # the paper's design, ζ = 1
        (72.0, 1296.0, 0.2),  # long dwell: the rate approaches α = K/2
        (20.0, 1296.0, 0.05),  # under-damped
        (200.0, 1296.0, 0.02),  # over-damped
        (200.0, 9999.0, 1.2),  # over-damped, slow q = 1: aτ = 120 (logarithmic branch), qτ = 1.2
        (200.0, 9999.0, 0.4),  # the same, qτ = 0.4 < 1
        (200.0, 9000.0, 0.5),  # aτ = 50, qτ = 15.8
    ],
)
def test_periodic_rate_is_the_monodromy_rate(K, L, tau):
    # expm of a 2x2 with entries up to e^{-aτ}: 1e-12 relative of the rate (which is
    # O(a) here, no cancellation in −ln ρ).
    expected = _brute_force_rate(K, L, tau)
    assert an.periodic_decay_rate(K, L, [tau])[0] == pytest.approx(expected, rel=1e-9)


@pytest.mark.parametrize("tau", [0.0, -1e-3, math.nan, math.inf])
def test_dwell_times_must_be_finite_and_positive(tau):
    with pytest.raises(fl.ParameterError, match="tau must hold finite dwell times > 0 s"):
        an.periodic_decay_rate(72.0, 1296.0, [0.01, tau])


def _sup_weighted_norm(B, lam, horizon):
    """max over a dense grid of ‖expm(B t)‖₂ e^{λt} (t in [0, horizon])."""
    t = np.linspace(0.0, horizon, 4001)
    norms = np.linalg.norm(linalg.expm(B[None] * t[:, None, None]), ord=2, axis=(1, 2))
    return float(np.max(norms * np.exp(lam * t)))


@pytest.mark.parametrize("lam", [10.0, 40.0])
def test_injected_operator_and_its_constant_of_35(lam):
    # Lemma 2.1: A_i + L_i C has eigenvalues −λ and −2λ (ratio 2); (35)'s M is
    # sup_t ‖e^{(A_1+L_1C)t}‖ e^{λt} / λ², here by brute force on a grid (the weighted
    # norm decays like e^{−λt} past its peak: 20/λ is far enough; the grid max is within
    # ~1e-4 relative of the sup, so 1e-3).
    K, L = 72.0, 1296.0
    A1 = np.array([[-K, -1.0], [L, 0.0]])
    C = np.array([[math.sqrt(2 * K), 0.0]])
    L1, L2 = an.injection_gains(K=K, L=L, lam=lam, ratio=2.0)
    B1 = A1 + L1 @ C
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(B1).real), [-2 * lam, -lam], rtol=1e-9)
    np.testing.assert_allclose(L2, np.diag([1.0, -1.0]) @ L1, rtol=1e-15)
    M = an.injected_bound_constant(K=K, L=L, lam=lam, ratio=2.0)
    brute = _sup_weighted_norm(B1, lam, 20.0 / lam)
    assert M * lam**2 == pytest.approx(brute, rel=1e-3)
    assert brute <= M * lam**2 * (1 + 1e-9)


def test_uniform_dwell_needs_tau_max_at_least_tau_min():
    an.UniformDwell(1e-3, 1e-3)  # a point mass is allowed
    with pytest.raises(fl.ParameterError, match="tau_max must be finite and >= tau_min"):
        an.UniformDwell(2e-3, 1e-3)
    with pytest.raises(fl.ParameterError, match="tau_max"):
        an.UniformDwell(1e-3, math.inf)


def test_dwell_laws_are_immutable():
    import dataclasses

    with pytest.raises(dataclasses.FrozenInstanceError):
        an.UniformDwell(1e-3, 2e-3).tau_max = 1.0
    with pytest.raises(dataclasses.FrozenInstanceError):
        an.ShiftedExponentialDwell(1e-3, 2e-3).tau_min = 1.0
