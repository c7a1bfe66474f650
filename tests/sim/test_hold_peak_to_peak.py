"""hold_peak_to_peak: the peak-to-peak of a signal in the settled part of each hold."""

import numpy as np
import pytest

from frictionlab.errors import ParameterError
from frictionlab.sim.metrics import hold_peak_to_peak


def test_windows_start_settle_after_each_jump_and_end_at_the_next():
    # A square wave with half period 5 s sampled at 0.5 s; y oscillates with amplitude 3
    # in the first 2 s after each jump (the move) and with amplitude 0.1 * (j + 1) in
    # hold j afterwards: the settled windows [t_j + 2.5, t_j + 5) see only the latter.
    t = np.arange(0.0, 20.0 + 1e-9, 0.5)
    r = np.where((t // 5) % 2 == 0, 0.02, -0.02)
    j = np.minimum(t // 5, 3)
    since = t - 5 * j
    alternating = np.where(np.arange(t.size) % 2 == 0, 1.0, -1.0)
    y = np.where(since < 2.0, 3.0, 0.1 * (j + 1)) * alternating
    # Peak-to-peak 2 * amplitude: 0.2, 0.4, 0.6, 0.8 (the last hold includes t = 20).
    assert hold_peak_to_peak(t, y, r, settle=2.5) == pytest.approx([0.2, 0.4, 0.6, 0.8])
    # settle = 0 takes the whole holds, moves included: 2 * 3 in each.
    assert hold_peak_to_peak(t, y, r, settle=0.0) == pytest.approx([6.0] * 4)


def test_a_window_with_fewer_than_two_samples_is_left_out():
    t = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
    r = np.array([1.0, 1.0, 1.0, -1.0, -1.0])
    y = np.array([0.0, 5.0, 7.0, 1.0, 4.0])
    # Hold 1: t >= 1 -> [5, 7]: 2; hold 2 (t = 3, 4): t >= 4 holds one sample -> dropped.
    assert hold_peak_to_peak(t, y, r, settle=1.0).tolist() == [2.0]


@pytest.mark.parametrize(
    ("t", "y", "r", "settle", "fragment"),
    [
        ([0.0, 1.0], [0.0], [0.0, 0.0], 0.0, "same length|one length"),
        ([0.0], [0.0], [0.0], 0.0, "one length >= 2"),
        ([0.0, 1.0], [0.0, 1.0], [0.0, 0.0], -1.0, r"settle: must be finite and >= 0"),
        ([0.0, 1.0], [0.0, 1.0], [0.0, 0.0], float("nan"), "settle"),
        ([0.0, 1.0], [0.0, 1.0], [0.0, 0.0], 5.0, "no hold window"),
    ],
)
def test_bad_input_is_refused(t, y, r, settle, fragment):
    with pytest.raises(ParameterError, match=fragment):
        hold_peak_to_peak(np.array(t), np.array(y), np.array(r), settle=settle)
