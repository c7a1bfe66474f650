"""Decay rate against dwell time: monodromy vs simulation of (13), bounds (30)–(32), (55)."""

import numpy as np
import pytest

from frictionlab.analysis import (
    ShiftedExponentialDwell,
    UniformDwell,
    decay_rate_curve,
    dwell_time_decay_lower_bound,
    error_system_matrices,
    fit_decay_rate,
    injected_decay_bound,
    injected_periodic_decay_rate,
    injection_gains,
    output_matrix,
    periodic_decay_rate,
    random_dwell_decay_rate,
    simulate_switching_error,
)


@pytest.mark.parametrize(("K", "L"), [(72.0, 1296.0), (20.0, 1296.0)])
@pytest.mark.parametrize("tau", [0.01, 0.02, 0.1])
def test_monodromy_rate_matches_simulation_of_13(K, L, tau):
    expected = periodic_decay_rate(K, L, tau)[0]
    # Enough periods for about 12 e-folds, so the bounded wobble of ln‖e‖ within a
    # period does not bias the slope; fitted at period ends (after A_1 then A_2).
    n_periods = int(np.clip(np.ceil(6.0 / (expected * tau)), 120, 3000))
    sim = simulate_switching_error(K, L, np.full(2 * n_periods, tau), e0=(1.0, -3.0))
    measured = fit_decay_rate(sim.switch_times[::2], sim.log_norm[::2])
    assert measured == pytest.approx(expected, rel=0.02)  # the 2 %


def test_periodic_rate_limits():
    K, L = 72.0, 1296.0
    # Long dwell: the time-invariant rate K/2 = 36; fast switching: the average diag(−K, 0), rate 0.
    assert periodic_decay_rate(K, L, 50.0)[0] == pytest.approx(36.0, rel=0.01)
    assert periodic_decay_rate(K, L, 1e-5)[0] < 1e-4


def test_degenerate_random_dwell_equals_periodic():
    K, L, tau = 72.0, 1296.0, 0.03
    r = random_dwell_decay_rate(K, L, UniformDwell(tau, tau), n_intervals=2000, seed=1)
    assert r.rate == pytest.approx(periodic_decay_rate(K, L, tau)[0], rel=1e-9)


@pytest.mark.parametrize(
    "law", [UniformDwell(0.01, 0.05), ShiftedExponentialDwell(0.01, 0.02)], ids=["uniform", "exp"]
)
def test_random_dwell_rate_matches_simulation_of_the_same_draws(law):
    K, L, seed, n, burn = 72.0, 1296.0, 7, 1000, 100
    est = random_dwell_decay_rate(K, L, law, n_intervals=n, seed=seed, burn_in=burn)
    # The estimator's first draws from default_rng(seed) are the intervals.
    durations = law.sample(np.random.default_rng(seed), burn + n)
    sim = simulate_switching_error(K, L, durations)
    measured = fit_decay_rate(sim.switch_times, sim.log_norm, discard_fraction=burn / (burn + n))
    assert est.rate == pytest.approx(measured, rel=0.02)
    assert est.stderr > 0


def test_lower_bound_is_below_the_exact_rate_and_positive_past_32():
    K, L = 72.0, 1296.0
    tau = np.geomspace(0.01, 3.0, 30)
    lower = dwell_time_decay_lower_bound(K, L, tau)
    exact = periodic_decay_rate(K, L, tau)
    defined = np.isfinite(lower)
    assert defined.any() and (~defined).any()
    assert np.all(lower[defined] <= exact[defined])
    # Positive iff τ exceeds the dwell-time bound (32) (up to the δ grid).
    curve = decay_rate_curve(K, L, tau, n_random=0)
    assert np.all(tau[defined] > curve.dwell_time_bound)
    assert np.all(defined[tau > 1.1 * curve.dwell_time_bound])


def test_injection_gains_place_eigenvalues():
    K, L, lam = 72.0, 1296.0, 10.0
    C = output_matrix(K)
    for A, Li in zip(error_system_matrices(K, L), injection_gains(K, L, lam), strict=True):
        np.testing.assert_allclose(np.sort(np.linalg.eigvals(A + Li @ C).real), [-2 * lam, -lam])
    with pytest.raises(ValueError, match="ratio"):
        injection_gains(K, L, lam, ratio=1.0)


@pytest.mark.parametrize("lam", [5.0, 36.0, 200.0])
def test_paper_bound_55_is_below_the_injected_operator_rate(lam):
    K, L = 72.0, 1296.0
    tau = np.geomspace(0.005, 2.0, 25)
    mu_hat = injected_decay_bound(K, L, tau, lam)
    exact = injected_periodic_decay_rate(K, L, tau, lam)
    ok = np.isfinite(mu_hat)
    assert ok.any()
    assert np.all(mu_hat[ok] <= exact[ok] + 1e-9)
