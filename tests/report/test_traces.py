"""Hold-window measures on hand-made traces whose answers are known."""

import numpy as np
import pytest

from frictionlab.report.traces import (
    hold_stats,
    hold_windows,
    jump_times,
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
