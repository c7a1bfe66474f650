"""Hold-window measures on hand-made traces whose answers are known."""

import numpy as np
import pytest

from frictionlab.report.traces import (
    hold_stats,
    hold_windows,
    jump_times,
    reversal_overshoot_percent,
    slip_events,
    velocity_reversals,
)


class FakeResult:
    """The few members of a SimulationResult that the measures read."""

    def __init__(self, series):
        self.series = series
        self.t = series["t"]

    def __getitem__(self, name):
        return self.series[name]


def square(t, period=10.0, amplitude=0.02):
    return np.where((t % period) < period / 2, amplitude, -amplitude)


def test_jump_times_and_windows_of_a_square_wave():
    t = np.arange(0, 20.0, 1e-3)
    r = square(t)
    np.testing.assert_allclose(jump_times(t, r), [0.0, 5.0, 10.0, 15.0], atol=1e-9)
    windows = hold_windows(t, r, skip=1.0)
    assert len(windows) == 4
    assert windows[1] == pytest.approx((6.0, 10.0))
    assert windows[-1][1] == pytest.approx(t[-1])
    # A skip longer than half the hold leaves no window.
    assert hold_windows(t, r, skip=3.0) == []


def test_velocity_reversals_count_with_hysteresis():
    t = np.linspace(0, 1, 10_001)
    w = 0.1 * np.sin(2 * np.pi * 5 * t)  # 5 Hz: 10 sign changes in 1 s, 9 between extremes
    assert velocity_reversals(w, 0.05) == 9
    # Dither inside the band is not a reversal.
    assert velocity_reversals(w * 0.1, 0.05) == 0
    assert velocity_reversals(w + 0.004 * np.sin(2 * np.pi * 500 * t), 0.05) == 9


def test_slip_events_count_breakaways():
    w = np.zeros(1000)
    w[100:120] = 0.5
    w[400:410] = -0.3
    w[800:] = 0.2
    assert slip_events(w, 0.01) == 3


def test_hold_stats_of_a_growing_error():
    t = np.arange(0, 20.0, 1e-3)
    r = square(t)
    since_jump = t % 5.0
    e = 1e-3 * since_jump  # grows linearly through every hold, 1 mrad/s
    w = np.zeros_like(t)
    stats = hold_stats(FakeResult({"t": t, "r": r, "e": e, "w": w}), skip=1.0, threshold=0.01)
    assert stats.abs_error_start == pytest.approx([1e-3] * 4, rel=1e-6)
    assert stats.abs_error_end == pytest.approx([5e-3 - 1e-6] * 4, rel=1e-3)
    assert stats.time_of_max == pytest.approx([4.0 - 1e-3] * 4, abs=2e-3)
    assert all(
        b > a
        for a, b in zip(
            stats.mean_abs_error_first_half, stats.mean_abs_error_second_half, strict=True
        )
    )
    assert stats.reversal_rate == 0.0
    assert stats.duration == pytest.approx(16.0, abs=2e-3)


def test_reversal_overshoot_of_a_trace_with_known_overshoots():
    t = np.arange(0, 20.0, 1e-3)
    r = square(t)  # +20 mrad from rest, then jumps of 40 mrad at 5, 10, 15 s
    since_jump = t % 5.0
    bump = np.exp(-(((since_jump - 0.5) / 0.1) ** 2))  # peaks at 1, 0.5 s after each jump
    direction = np.sign(np.diff(np.concatenate(([0.0], r[::5000]))))[(t // 5).astype(int)]
    # Beyond r⁺ by 30 % of the 20 mrad first step; 10 % and 25 % of the 40 mrad jumps;
    # at 10 s the response stays short of r⁺ (no overshoot).
    beyond = np.array([0.3 * 0.02, 0.1 * 0.04, -0.1 * 0.04, 0.25 * 0.04])[(t // 5).astype(int)]
    theta = r + direction * beyond * bump
    theta[0] = 0.0  # from rest
    got = reversal_overshoot_percent(FakeResult({"t": t, "r": r, "theta": theta}))
    assert got == pytest.approx([30.0, 10.0, 0.0, 25.0], rel=1e-6)
    # A non-finite trace reads as NaN, not as "no overshoot".
    theta[12_000] = np.nan
    assert np.isnan(reversal_overshoot_percent(FakeResult({"t": t, "r": r, "theta": theta}))[2])


def test_hold_stats_refuse_a_window_without_samples():
    # One sample in the hold window [0.3, 5) s, at 3 s: its first half [0.3, 2.65) is empty.
    t = np.array([0.0, 3.0, 5.0, 8.0, 10.0, 13.0, 15.0, 18.0])
    r = square(t)
    zeros = np.zeros_like(t)
    result = FakeResult({"t": t, "r": r, "e": zeros, "w": zeros})
    with pytest.raises(ValueError, match="too few samples"):
        hold_stats(result, skip=0.3, threshold=0.01)
