"""Decay rate against dwell time: monodromy vs simulation of (13), bounds (30)–(32), (55)."""

import decimal
import math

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
from frictionlab.analysis.decay import smallest_mean_dwell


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


# Short dwell times: K τ = 7.2e-4 ... 7.2e-2 for the paper's K = 72. The review found
# 66.9 1/s at τ = 1e-5 (uniform U[τ/2, 3τ/2], 4000 intervals), above the bound K/2 = 36.
SHORT_TAU = [1e-5, 3e-5, 1e-4, 1e-3]


def _rate_bounds_hold(rate: float, K: float) -> bool:
    # 0 <= rate: V of (21) is non-increasing. rate <= K/2: det e^{A_i d} = e^{−K d}
    # (tr A_i = −K), so ‖Φ(t)‖ >= sqrt(det Φ(t)) = e^{−K t/2}; K/2 = α for ζ <= 1.
    return 0.0 <= rate <= K / 2


@pytest.mark.parametrize("tau", SHORT_TAU)
def test_degenerate_random_dwell_equals_periodic_for_short_dwell(tau):
    # U[τ, τ] is periodic switching: the estimate must be the closed form. The old
    # estimator gave 1.00 1/s at τ = 1e-5 (default 20 000 intervals) against 7.8e-7.
    # 1e-9 as in the τ = 0.03 test; measured 1e-14 (seeds 0, 1, 2).
    K, L = 72.0, 1296.0
    r = random_dwell_decay_rate(K, L, UniformDwell(tau, tau), seed=1)
    assert _rate_bounds_hold(r.rate, K)
    assert r.rate == pytest.approx(periodic_decay_rate(K, L, tau)[0], rel=1e-9)


def _small_dwell_rate(K: float, L: float, law) -> float:
    """Leading term of the rate for ``K·E[d] << 1`` and ``L·E[d]/K << 1`` (derived here).

    With ``x = e_w``, ``y = e_a/√L``, ``ω = √L``, (13) reads ``x' = −Kx − σωy``,
    ``y' = σωx``, and ``V = x² + y²`` of (21) obeys ``(ln V)' = −2K x²/V``: the rate is
    ``K⟨θ²/(1 + θ²)⟩``, ``θ = x/y``, with ``θ' = −Kθ − σω(1 + θ²)``. To leading order
    ``θ = −ωZ``, ``Z' = −KZ + σ``, so rate ``= K ω² ⟨Z²⟩ (1 + O(ω²⟨Z²⟩))`` and, for the
    stationary ``σ``, ``⟨Z²⟩ = Ĉ(K)/K`` with ``Ĉ`` the Laplace transform of the
    autocorrelation ``E[(−1)^{N(u)}]`` of the alternating renewal process:
    ``Ĉ(s) = 1/s − 2(1 − φ(s))/(E[d] s² (1 + φ(s)))``, ``φ(s) = E[e^{−sd}]``. Hence
    rate ``≈ L Ĉ(K)``; for small ``Kτ``, ``Ĉ(K) ≈ Var(d)/(2E[d])`` (``L τ/24`` for
    ``U[τ/2, 3τ/2]``), and ``K τ²/12`` for periodic switching, the known ``K L τ²/12``.
    Evaluated in 50-digit decimal arithmetic (the two terms of ``Ĉ`` nearly cancel).
    """
    D = decimal.Decimal
    with decimal.localcontext(decimal.Context(prec=50)):
        s = D(K)
        if isinstance(law, UniformDwell):
            lo, hi = D(law.tau_min), D(law.tau_max)
            if hi == lo:
                phi = (-s * lo).exp()
            else:
                phi = ((-s * lo).exp() - (-s * hi).exp()) / (s * (hi - lo))
            mean = (lo + hi) / 2
        else:
            t0, m = D(law.tau_min), D(law.mean_excess)
            phi = (-s * t0).exp() / (1 + s * m)
            mean = t0 + m
        c_hat = 1 / s - 2 * (1 - phi) / (mean * s * s * (1 + phi))
        return float(D(L) * c_hat)


def test_small_dwell_expansion_reproduces_the_periodic_closed_form():
    # Checks the expansion on the case with an exact answer: relative error O(L τ²)
    # (the O(ω²⟨Z²⟩) term, ⟨Z²⟩ = τ²/12); measured 6.5e-7 at τ = 1e-4, 6.5e-5 at 1e-3.
    K, L = 72.0, 1296.0
    for tau in (1e-4, 1e-3):
        expected = periodic_decay_rate(K, L, tau)[0]
        assert _small_dwell_rate(K, L, UniformDwell(tau, tau)) == pytest.approx(
            expected, rel=L * tau * tau
        )


@pytest.mark.parametrize("tau", [1e-5, 1e-4])
@pytest.mark.parametrize("kind", ["uniform", "exp"])
def test_short_dwell_random_rate_matches_the_small_dwell_expansion(tau, kind):
    # Nondegenerate laws with mean τ: U[τ/2, 3τ/2] and τ/2 + Exp(τ/2). The expansion's
    # remainder is O(L Ĉ(K)/K) <= 2.3e-4 relative here (Ĉ(K) <= 0.0163 1/s); the
    # Monte Carlo's own error is its stderr (16 seeds at τ = 1e-4: z-scores with sd
    # 0.92 and 1.03, pooled agreement 0.1 % and 0.05 %). 5 stderr: a t-distribution
    # with 7 degrees of freedom (8 replicates) exceeds 5 with probability 0.2 %.
    K, L = 72.0, 1296.0
    law = (
        UniformDwell(0.5 * tau, 1.5 * tau)
        if kind == "uniform"
        else (ShiftedExponentialDwell(0.5 * tau, 0.5 * tau))
    )
    r = random_dwell_decay_rate(K, L, law, seed=4)
    expected = _small_dwell_rate(K, L, law)
    assert _rate_bounds_hold(r.rate, K)
    assert abs(r.rate - expected) <= 5 * r.stderr + 3e-4 * expected
    # The default length targets ~2 % (500/K of time per replicate, 8 replicates).
    assert 0.0 < r.stderr <= 0.05 * r.rate


def test_quoted_stderr_matches_the_spread_over_seeds():
    # Honest error bar: 8 independent seeds at τ = 1e-4 (U[τ/2, 3τ/2]). Each stderr is
    # the sd of its own estimate, so the sample sd of the 8 rates is compared with the
    # root-mean-square stderr. For 8 normal draws sd/σ lies in [0.4, 1.7] with
    # probability 0.99 (chi-square, 7 degrees of freedom); the quoted stderr is itself
    # estimated from 8 replicates, hence the wider [0.33, 3]. (The old batch-means
    # stderr at τ = 1e-5 was 2.3 1/s around 66.9, for a true 5.4e-4.)
    K, L, tau = 72.0, 1296.0, 1e-4
    law = UniformDwell(0.5 * tau, 1.5 * tau)
    runs = [random_dwell_decay_rate(K, L, law, seed=100 + k) for k in range(8)]
    rates = np.array([r.rate for r in runs])
    quoted = math.sqrt(np.mean([r.stderr**2 for r in runs]))
    assert 0.33 <= rates.std(ddof=1) / quoted <= 3.0
    # Precise, too: the default length targets ~2 % (measured 2.8 % at this τ); the old
    # estimator's 8 seeds here averaged 0.035 1/s against the true 0.0055.
    assert quoted <= 0.05 * rates.mean()
    # And the error it predicts for the pooled mean is the actual error against the
    # small-dwell expansion (remainder 3e-4 relative, as above); 4 sd: probability 6e-5.
    expected = _small_dwell_rate(K, L, law)
    assert abs(rates.mean() - expected) <= 4 * quoted / math.sqrt(8) + 3e-4 * expected


def test_random_dwell_rate_is_deterministic_for_a_seed():
    K, L, law = 72.0, 1296.0, UniformDwell(0.5e-5, 1.5e-5)
    a = random_dwell_decay_rate(K, L, law, seed=11)
    b = random_dwell_decay_rate(K, L, law, seed=11)
    c = random_dwell_decay_rate(K, L, law, seed=12)
    assert a.rate == b.rate and a.stderr == b.stderr
    np.testing.assert_array_equal(a.replicate_rates, b.replicate_rates)
    assert c.rate != a.rate
    # Another seed gives the same rate within the quoted errors (5 combined stderr), and
    # those errors are useful (the default length targets ~2 %; the old estimator
    # quoted 1.2 around 1.3 1/s here, for a true 5.4e-4).
    assert abs(a.rate - c.rate) <= 5 * math.hypot(a.stderr, c.stderr)
    assert a.stderr <= 0.05 * a.rate
    # Replicates are independent draws: their rates differ, and all obey the bounds
    # (the old estimator's 66.9 1/s at this τ broke the upper one).
    assert np.unique(a.replicate_rates).size == a.n_replicates
    assert all(_rate_bounds_hold(x, K) for x in a.replicate_rates)


def test_random_dwell_rate_refuses_what_it_cannot_estimate():
    K, L = 72.0, 1296.0
    # 8 replicates × (40 + 500)/(K E[d]) intervals: above 2e7 for E[d] < 3.0e-6 s.
    assert smallest_mean_dwell(K) == pytest.approx(540 * 8 / (K * (2e7 - 24)))
    with pytest.raises(ValueError, match=r"mean dwell time 1e-06 s is too short.*mean >= 3e-06"):
        random_dwell_decay_rate(K, L, UniformDwell(1e-6, 1e-6), seed=0)
    # A burn-in shorter than 40/K of time (the review's 200 intervals at τ = 1e-5) would
    # sum the initial transient: refused, naming the parameter and the minimum.
    with pytest.raises(ValueError, match=r"burn_in must be >= 55556 intervals"):
        random_dwell_decay_rate(K, L, UniformDwell(1e-5, 1e-5), seed=0, burn_in=200)
    with pytest.raises(ValueError, match="n_replicates must be an integer >= 2"):
        random_dwell_decay_rate(K, L, UniformDwell(0.01, 0.02), seed=0, n_replicates=1)
    with pytest.raises(ValueError, match="n_intervals must be an integer >= 1"):
        random_dwell_decay_rate(K, L, UniformDwell(0.01, 0.02), seed=0, n_intervals=0)


def test_curve_places_monte_carlo_points_only_where_affordable():
    K, L = 72.0, 1296.0
    tau = np.geomspace(1e-7, 1e-2, 6)  # 1e-7, 1e-6 below smallest_mean_dwell(72) = 3e-6
    curve = decay_rate_curve(K, L, tau, n_random=6)
    np.testing.assert_array_equal(curve.random_tau, tau[2:])
    assert all(_rate_bounds_hold(x, K) for x in curve.random_rate)


@pytest.mark.parametrize(
    "law", [UniformDwell(0.01, 0.05), ShiftedExponentialDwell(0.01, 0.02)], ids=["uniform", "exp"]
)
def test_random_dwell_rate_matches_simulation_of_the_same_draws(law):
    K, L, seed, n, burn = 72.0, 1296.0, 7, 1000, 100
    est = random_dwell_decay_rate(K, L, law, n_intervals=n, seed=seed, burn_in=burn)
    # Replicate 0 of the estimator uses the first draws from default_rng(seed).
    durations = law.sample(np.random.default_rng(seed), burn + n)
    sim = simulate_switching_error(K, L, durations)
    measured = fit_decay_rate(sim.switch_times, sim.log_norm, discard_fraction=burn / (burn + n))
    assert est.replicate_rates[0] == pytest.approx(measured, rel=0.02)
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
