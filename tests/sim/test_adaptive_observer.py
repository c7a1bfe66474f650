"""The paper's adaptive observer on the Coulomb plant: convergence and Lyapunov (7)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import frictionlab as fl


def test_estimate_reaches_fc_over_j_by_5_s(paper_coulomb_adaptive_5s):
    result = paper_coulomb_adaptive_5s
    target = 0.285 / 3.8623e-4  # Fc / J of Table 2 = 737.90 rad/s²
    assert result.coulomb_target == pytest.approx(target, rel=1e-12)
    assert target == pytest.approx(737.9, abs=0.05)
    assert result.metrics.final_a_c_hat == pytest.approx(target, rel=1e-3)  # issue: 0.1 %
    late = result.t >= 4.0
    assert np.all(np.abs(result["a_c_hat"][late] / target - 1) < 1e-3)


PAPER_OBSERVER = fl.AdaptiveObserver(K=72.0, L=1296.0)


def _lyapunov_growth(dt, compensator=PAPER_OBSERVER, t_end=2.0):
    """Sum of the increases of V (7) between 10 kHz samples, and V(0)."""
    scenario = fl.get_scenario("paper-coulomb-62.8-adaptive").model_copy(
        update={"compensator": compensator}
    )
    V = fl.simulate(scenario, t_end=t_end, dt=dt, output_rate=1e4).lyapunov()
    increments = np.diff(V)
    return increments[increments > 0].sum(), V[0], V[-1]


def test_lyapunov_function_grows_only_by_integration_error():
    # (11): V' = -K e_w^2 <= 0 holds in continuous time, also in stick (Filippov). Fixed-step
    # RK4 across the sgn(w) switches of the stuck axis is first order, so V may rise by an
    # amount that halves with dt. Measured: 1.1e-3 at dt = 1 us, 2.7e-3 at 2 us (V(0) = 210).
    growth_1, V0, V_end = _lyapunov_growth(1e-6)
    growth_2, _, _ = _lyapunov_growth(2e-6)
    assert V0 == pytest.approx(737.9022862**2 / (2 * 1296), rel=1e-9)  # e_a(0)^2 / (2L)
    assert growth_1 < 1e-5 * V0
    assert 1.6 < growth_2 / growth_1 < 3.0  # first-order: it is integration error
    assert V_end < 1e-6 * V0


@settings(max_examples=10, deadline=None)
@given(K=st.floats(5.0, 400.0), L=st.floats(50.0, 40_000.0))
def test_lyapunov_nonincreasing_for_any_gains(K, L):
    observer = fl.AdaptiveObserver(K=K, L=L)
    growth_1, V0, _ = _lyapunov_growth(1e-6, observer, t_end=0.3)
    growth_2, _, _ = _lyapunov_growth(2e-6, observer, t_end=0.3)
    # Any rise of V is integration error: tiny, or first order in dt (halves with dt).
    assert growth_1 < 1e-3 * V0
    assert growth_1 < 1e-12 * V0 or 1.4 < growth_2 / growth_1 < 3.0


def test_settling_and_overshoot_metrics_of_the_estimate(paper_coulomb_adaptive_5s):
    m = paper_coulomb_adaptive_5s.metrics
    # zeta = 1 by (62)-(63): no overshoot in theory; the switching adds little.
    assert m.a_c_hat_overshoot_percent < 1.0
    # (66) promises 6/36 = 0.167 s; the exact 2 % settling time of the linear error system
    # at zeta = 1 is 5.834/36 = 0.162 s (exact_settling_time). The switching can only slow
    # it (e_a is frozen while w = 0: the error matrix is diag(-K, 0) there; paper fig. 3),
    # and not beyond 3 x (66): measured 0.3395 s at dt = 1 us and 0.3396 s at 2 us.
    linear = fl.analysis.exact_settling_time(1.0, 36.0)
    assert linear <= m.a_c_hat_settling_time < 3 * 6.0 / 36.0


@pytest.mark.parametrize("mode", ["adaptive", "friedland-park"])
def test_estimate_metrics_are_taken_on_the_step_grid(mode):
    from frictionlab.sim.metrics import percent_overshoot, settling_time

    # An under-damped design (zeta = 0.3 at 36 rad/s by (62)-(63): K = 21.6, L = 1296), so
    # that a_c_hat overshoots and settles (Ts* = 1.015 s in the design table, docs/reproduction.md);
    # 1.5 s at dt = 1e-5 s, 150 001 grid points.
    scenario = fl.paper_scenario("coulomb-62.8", mode)
    if mode == "adaptive":
        scenario = scenario.model_copy(
            update={"compensator": fl.AdaptiveObserver(K=21.6, L=1296.0)}
        )
    dense = fl.simulate(scenario, t_end=1.5, dt=1e-5, output_rate=1e5)  # every step
    coarse = fl.simulate(scenario, t_end=1.5, dt=1e-5, output_rate=50.0)  # every 20 ms
    target = dense.coulomb_target
    t, a = dense.t, dense["a_c_hat"]
    # The kernel's metrics are those of the trace of every step, whatever the trace rate.
    for run in (dense, coarse):
        assert run.metrics.a_c_hat_overshoot_percent == pytest.approx(
            percent_overshoot(a, target), rel=1e-12, abs=1e-12
        )
        expected = settling_time(t, a, target)
        if expected is None:
            assert run.metrics.a_c_hat_settling_time is None
        else:
            assert run.metrics.a_c_hat_settling_time == pytest.approx(expected, abs=1e-12)
    if mode == "adaptive":
        assert dense.metrics.a_c_hat_overshoot_percent > 5.0  # it does overshoot
        assert dense.metrics.a_c_hat_settling_time is not None
        # The 20 ms trace alone would have missed part of the peak.
        assert (
            percent_overshoot(coarse["a_c_hat"], target) < dense.metrics.a_c_hat_overshoot_percent
        )


def test_observer_states_obey_2_and_12_with_the_papers_gains():
    # An independent check of the implemented laws (the kernel twin shares their code):
    # while w > 0 holds sgn(w) = 1, so by (12) a_c_hat' = -L (w - w_hat) and by (2)
    # w_hat' = u/J - a_c_hat + K (w - w_hat). Integrate the right-hand sides of the
    # recorded trace (every step, trapezoid) over the longest stretch with w > 0.01 rad/s
    # and compare with the change of the states. Measured: 3e-11 and 8e-11 relative.
    J, K, L = 3.8623e-4, 72.0, 1296.0  # Table 2; the paper's design
    result = fl.simulate(
        fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=0.2, dt=1e-6, output_rate=1e6
    )
    t, w, w_hat, a_c_hat, u = (result[k] for k in ("t", "w", "w_hat", "a_c_hat", "u"))
    moving = np.concatenate(([0], (w > 0.01).astype(int), [0]))
    edges = np.flatnonzero(np.diff(moving))
    start, stop = max(zip(edges[::2], edges[1::2], strict=True), key=lambda e: e[1] - e[0])
    assert t[stop - 1] - t[start] > 0.03  # a long enough stretch (0.106-0.166 s here)
    s = slice(start, stop)
    change_a = a_c_hat[s][-1] - a_c_hat[s][0]
    assert abs(change_a) > 100.0  # the estimate moves a lot here (380 rad/s²)
    assert change_a == pytest.approx(-L * np.trapezoid(w[s] - w_hat[s], t[s]), rel=1e-6)
    change_w = w_hat[s][-1] - w_hat[s][0]
    rhs = u[s] / J - a_c_hat[s] + K * (w[s] - w_hat[s])
    assert change_w == pytest.approx(np.trapezoid(rhs, t[s]), rel=1e-6)


def test_estimate_starting_at_the_target_uses_a_band_of_the_target():
    # With a_c_hat(0) = Fc/J there is no initial distance; the 2 % band is then 2 % of
    # Fc/J (frictionlab.sim.metrics.settling_time). An observer inertia 1 % or 5 % too
    # large makes a_c_hat settle at Fc/J_obs, 1 % or 4.8 % below Fc/J (measured): inside
    # the band from the start (settled at 0 s), or never inside it (not settled).
    scenario = fl.get_scenario("paper-coulomb-62.8-adaptive")
    target = 0.285 / 3.8623e-4  # Fc / J of Table 2
    for factor, settled in ((1.01, 0.0), (1.05, None)):
        observer = fl.AdaptiveObserver(K=72.0, L=1296.0, a_c_hat0=target, J=3.8623e-4 * factor)
        result = fl.simulate(
            scenario.model_copy(update={"compensator": observer}), t_end=1.0, dt=1e-5
        )
        assert result.metrics.a_c_hat_settling_time == settled
        assert result.metrics.a_c_hat_overshoot_percent == 0.0
