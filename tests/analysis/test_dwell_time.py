"""Switching instants (16) and dwell-time statistics of constructed signals."""

import numpy as np
import pytest

from frictionlab.analysis import dwell_time_statistics, switching_instants

# Known switching instants; intervals 0.3, 0.05, 0.2, 0.11, 0.4 s (chosen for the test).
CROSSINGS = np.array([0.1, 0.4, 0.45, 0.65, 0.76, 1.16])


def _zigzag(t: np.ndarray) -> np.ndarray:
    """Piecewise-linear w with zeros exactly at CROSSINGS, kinks midway between them.

    Linear between the two samples around each zero, so linear interpolation is exact.
    """
    knots = np.concatenate(([0.0], CROSSINGS, [1.3]))
    mids = 0.5 * (knots[1:] + knots[:-1])
    signs = (-1.0) ** np.arange(mids.size)  # + before the first zero, then alternating
    x = np.concatenate((knots, mids))
    y = np.concatenate((np.zeros(knots.size), signs * 0.5 * np.diff(knots)))
    order = np.argsort(x)
    x, y = x[order], y[order]
    y[0] = y[1] * 1.0  # start away from zero: w(0) = w at the first peak
    y[-1] = y[-2]
    return np.interp(t, x, y)


def test_instants_of_a_constructed_signal():
    t = np.arange(0.0, 1.3, 0.0007)  # grid that contains none of CROSSINGS
    found = switching_instants(t, _zigzag(t))
    np.testing.assert_allclose(found, CROSSINGS, atol=1e-12)


def test_statistics_and_proposition_22():
    t = np.arange(0.0, 1.3, 0.0007)
    w = _zigzag(t)
    s = dwell_time_statistics(t, w, required_dwell_time=0.04)
    np.testing.assert_allclose(s.intervals, [0.05, 0.11, 0.2, 0.3, 0.4], atol=1e-12)
    assert s.minimum == pytest.approx(0.05)
    assert s.median == pytest.approx(0.2)
    assert s.count == 6
    assert s.histogram_counts.sum() == 5
    assert s.satisfies_dwell_condition is True
    assert dwell_time_statistics(t, w, required_dwell_time=0.06).satisfies_dwell_condition is False


def test_zero_sample_counts_as_nonnegative():
    # (16): w = 0 is σ = 1, so 1 -> 0 is no switch, 0 -> −1 switches at the zero sample.
    t = np.array([0.0, 1.0, 2.0, 3.0])
    w = np.array([1.0, 0.0, -1.0, -2.0])
    np.testing.assert_array_equal(switching_instants(t, w), [1.0])
    assert switching_instants(t, np.array([1.0, 0.0, 0.0, 2.0])).size == 0


def test_deadband_ignores_chatter():
    # Slow sign change at t = 1 with chatter of amplitude 0.01 rad/s around it.
    t = np.linspace(0.0, 2.0, 20_001)
    w = -(t - 1.0) + 0.01 * np.sin(2 * np.pi * 200 * t)
    raw = switching_instants(t, w)
    assert raw.size > 1  # chatter shows up as several switches
    clean = switching_instants(t, w, deadband=0.05)
    assert clean.size == 1
    assert clean[0] == pytest.approx(raw[-1])  # the last zero crossing before leaving the band
    assert abs(clean[0] - 1.0) < 0.011


def test_no_switch_gives_undetermined_condition():
    t = np.linspace(0, 1, 11)
    s = dwell_time_statistics(t, np.ones_like(t), required_dwell_time=0.1)
    assert s.count == 0 and np.isnan(s.minimum) and s.satisfies_dwell_condition is None


def test_bad_signals_rejected():
    with pytest.raises(ValueError, match="same length"):
        switching_instants([0, 1, 2], [1, 2])
    with pytest.raises(ValueError, match="increasing"):
        switching_instants([0, 2, 1], [1, -1, 1])
    with pytest.raises(ValueError, match="deadband"):
        switching_instants([0, 1], [1, -1], deadband=-1)


def test_proposition_22_is_strict_at_equality():
    # Prop. 2.2 asks τ_D > ln M/δ. Samples at binary-exact times with w = 0 on a sample:
    # σ: 1 (w = 1), 1 (w = 0), 2 (w = −1) -> switch at the zero sample t = 0.25 exactly;
    # 2 -> 1 between t = 0.5 (w = −1) and 0.75 (w = 0): chord zero at 0.75 exactly.
    # The interval is 0.5 s exactly, equal to the required 0.5 s: not satisfied.
    t = np.array([0.0, 0.25, 0.5, 0.75, 1.0])
    w = np.array([1.0, 0.0, -1.0, 0.0, 1.0])
    s = dwell_time_statistics(t, w, required_dwell_time=0.5)
    np.testing.assert_array_equal(s.switching_times, [0.25, 0.75])
    assert s.minimum == 0.5
    assert s.satisfies_dwell_condition is False
    assert dwell_time_statistics(t, w, required_dwell_time=0.4999).satisfies_dwell_condition


def test_resolution_flag_tells_a_log_too_coarse_for_its_switching():
    # Shortest interval 0.05 s (CROSSINGS): resolved at 0.7 ms sampling (71 samples);
    # at 30 ms sampling it is within 2 samples, so faster switching could hide.
    fine = np.arange(0.0, 1.3, 0.0007)
    s = dwell_time_statistics(fine, _zigzag(fine))
    assert s.sample_interval == pytest.approx(0.0007)
    assert s.resolved is True
    coarse = np.arange(0.0, 1.3, 0.03)
    assert dwell_time_statistics(coarse, _zigzag(coarse)).resolved is False
    # Chatter at every sample, as a 1 kHz log of the LuGre adaptive run shows.
    t = np.arange(0.0, 0.1, 1e-3)
    chatter = dwell_time_statistics(t, (-1.0) ** np.arange(t.size))
    assert chatter.minimum == pytest.approx(1e-3) and chatter.resolved is False
    assert dwell_time_statistics(t, np.ones_like(t)).resolved is None  # no switch
