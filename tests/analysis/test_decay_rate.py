"""Decay rate against dwell time: monodromy vs simulation of (13), bounds (30)–(32), (55)."""

import decimal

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


def _reference_periodic_rate(K: float, L: float, tau: float, digits: int = 120) -> float:
    """−ln ρ(S e^{A_1τ} S e^{A_1τ})/(2τ) in decimal arithmetic with ``digits`` digits.

    Independent of the closed form in the module: e^{A_1τ} by its Taylor series with
    scaling and squaring, the eigenvalues of the 2×2 product from trace and determinant.
    """
    D = decimal.Decimal

    def mul(X, Y):
        return [[X[i][0] * Y[0][j] + X[i][1] * Y[1][j] for j in (0, 1)] for i in (0, 1)]

    with decimal.localcontext(decimal.Context(prec=digits, Emin=-(10**9), Emax=10**9)):
        k, l_, t = D(float(K)), D(float(L)), D(float(tau))  # the exact binary inputs
        A = [[-k, D(-1)], [l_, D(0)]]
        h, squarings = t, 0
        while max(k, l_, D(1)) * h > D("0.01"):
            h /= 2
            squarings += 1
        Ah = [[x * h for x in row] for row in A]
        E = [[D(1), D(0)], [D(0), D(1)]]
        term = E
        for n in range(1, 400):
            term = [[x / n for x in row] for row in mul(term, Ah)]
            E = [[E[i][j] + term[i][j] for j in (0, 1)] for i in (0, 1)]
            if max(abs(x) for row in term for x in row) < D(10) ** (5 - digits):
                break
        for _ in range(squarings):
            E = mul(E, E)
        P = mul([[E[0][0], -E[0][1]], [-E[1][0], E[1][1]]], E)  # S E S E, S = diag(1, −1)
        tr = P[0][0] + P[1][1]
        disc = tr * tr / 4 - (P[0][0] * P[1][1] - P[0][1] * P[1][0])
        assert disc >= 0  # real eigenvalues
        rho = abs(tr) / 2 + disc.sqrt()
        return float(-rho.ln() / (2 * t))


# Gains: the paper's ζ = 1 (72, 1296), ζ = 0.5 (36, 1296), ζ = 2.78 (200, 1296),
# ζ = 5000 (1e4, 1), ζ = 2.12 (3, 0.5), ζ = 0.5 at ωn = 72 (72, 5184).
REFERENCE_GAINS = [
    (72.0, 1296.0),
    (36.0, 1296.0),
    (200.0, 1296.0),
    (1e4, 1.0),
    (3.0, 0.5),
    (72.0, 5184.0),
]


@pytest.mark.parametrize(("K", "L"), REFERENCE_GAINS)
@pytest.mark.parametrize("tau", [1e-30, 1e-12, 1e-9, 1e-7, 1e-5, 1e-3, 1e-2, 0.1, 1.0, 5.0])
def test_periodic_rate_matches_a_120_digit_reference(K, L, tau):
    # The old formula α − ln ρ/(2τ) (shifted product) gave 0.66 instead of 7.8e-15 at
    # τ = 1e-9 and 36 instead of 0 at τ ≤ 1e-12 for the paper's gains. 1e-13: rounding
    # of the inputs and of q² = K²/4 − L (docs/analysis.md), with margin.
    expected = _reference_periodic_rate(K, L, tau)
    assert periodic_decay_rate(K, L, tau)[0] == pytest.approx(expected, rel=1e-13)


@pytest.mark.parametrize(("K", "L"), REFERENCE_GAINS + [(1e8, 1.0), (1e6, 1e-6)])
def test_periodic_rate_is_nonnegative_and_quadratic_for_short_dwell(K, L):
    # (21) makes V non-increasing, so ρ <= 1 and the rate is >= 0 (exactly, no tolerance:
    # the closed form is a ratio of non-negative terms). Small τ: the leading term of the
    # series in docs/analysis.md, rate = K L τ²/12 (1 + O(τ² max(K²/4, |K²/4 − L|))).
    tau = np.geomspace(1e-150, 1e-6, 200)
    rate = periodic_decay_rate(K, L, tau)
    assert np.all(rate >= 0.0)
    small = tau * tau * max(K * K / 4, abs(K * K / 4 - L)) < 1e-8
    np.testing.assert_allclose(rate[small], K * L * tau[small] ** 2 / 12, rtol=1e-7)
    assert np.all(periodic_decay_rate(K, L, np.geomspace(1e-6, 1e4, 300)) >= 0.0)
