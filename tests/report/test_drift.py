"""The drift computation (frictionlab.report.drift) on inputs whose answer is known by hand.

* ``dwell_decay_rate``: the periodic rate of (13) is ``a − asinh(a|s|)/τ`` with
  ``a = K/2`` (docs/analysis.md); at K = 72, L = 1296 (ζ = 1, ``q = 0``) ``s = τ``, so
  ``rate(τ) = 36 − asinh(36τ)/τ``, evaluated below by the series
  ``asinh x = x − x³/6 + 3x⁵/40 − 15x⁷/336 + 105x⁹/3456``.
* ``drift_of_trace``: a synthetic hold in which θ = A sin(2π f t) and the estimate falls
  exactly as (12) with ``e_w = w`` makes it fall, ``â = a0 − L ∫|w| dt``; over whole
  periods ``∫|w| dt = 4 A f t``.
"""

import math

import numpy as np
import pytest

from frictionlab.errors import ParameterError
from frictionlab.report.drift import (
    drift_of_trace,
    dwell_decay_rate,
    histogram_decay_rate,
    hold_drift,
    predicted_estimate,
    total_variation,
)
from frictionlab.report.sliding import windowed_coulomb_level

K, L = 72.0, 1296.0  # the paper's observer gains

# rate(1 ms) = 36 − asinh(0.036)/1e-3; asinh(0.036) = 0.036 − 7.776e-6 + 4.5349632e-9
# − 3.4984e-12 = 0.0359922285314648 (series above, by hand), so rate = 0.0077714685352.
RATE_1MS = 0.0077714685352
# rate(2 ms) = 36 − asinh(0.072)/2e-3; asinh(0.072) = 0.072 − 6.2208e-5 + 1.451188224e-7
# − 4.47795e-10 + 1.58e-12 = 0.0719379366726, so rate = 36 − 35.9689683363 = 0.0310316637.
RATE_2MS = 0.0310316637


def test_periodic_dwell_times_give_the_periodic_rate():
    assert dwell_decay_rate([1e-3] * 7, K, L) == pytest.approx(RATE_1MS, rel=1e-9)
    assert dwell_decay_rate([2e-3], K, L) == pytest.approx(RATE_2MS, rel=1e-9)


def test_two_dwell_times_average_weighted_by_time():
    # Equal numbers of 1 ms and 2 ms intervals: the 2 ms ones last twice as long, so the
    # rate is (1·RATE_1MS + 2·RATE_2MS)/3 = 0.0232782653.
    expected = (RATE_1MS + 2 * RATE_2MS) / 3
    assert dwell_decay_rate([1e-3, 2e-3, 1e-3, 2e-3], K, L) == pytest.approx(expected, rel=1e-8)
    # The same from a histogram: bins at 1 and 2 ms with 5 counts each.
    assert dwell_decay_rate([1e-3, 2e-3], K, L, counts=[5, 5]) == pytest.approx(expected, rel=1e-8)
    # Counts 2 and 1: equal time in each, the plain mean of the two rates.
    both = dwell_decay_rate([1e-3, 2e-3], K, L, counts=[2, 1])
    assert both == pytest.approx((RATE_1MS + RATE_2MS) / 2, rel=1e-8)


def test_short_dwell_times_decay_like_k_l_tau_squared_over_12():
    # rate ≈ K L τ²/12 for short τ (docs/analysis.md): 72·1296·1e-10/12 = 7.776e-7 1/s.
    assert dwell_decay_rate([1e-5], K, L) == pytest.approx(7.776e-7, rel=1e-4)


@pytest.mark.parametrize(
    ("dwells", "counts"),
    [([], None), ([1e-3, -1e-3], None), ([np.nan], None), ([1e-3], [1, 2]), ([1e-3], [0]),
     ([1e-3], [-1])],
)  # fmt: skip
def test_bad_dwell_times_or_counts_are_refused(dwells, counts):
    with pytest.raises(ParameterError):
        dwell_decay_rate(dwells, K, L, counts=counts)


def test_total_variation_is_the_distance_travelled():
    # 0 → 1 → −1 → 0: 1 + 2 + 1.
    assert total_variation([0.0, 1.0, -1.0, 0.0]) == 4.0


class FakeResult:
    """What the drift functions read from a SimulationResult."""

    def __init__(self, t, series, compensator):
        self.t = t
        self._series = series
        self.scenario = type("S", (), {"compensator": compensator, "name": "fake"})()

    def __getitem__(self, name):
        return self._series[name]


class Gains:
    K, L = 72.0, 1296.0


A, F = 1e-4, 100.0  # oscillation amplitude (rad) and frequency (Hz) of the synthetic hold
A0 = 737.9  # â_c at t = 0, rad/s²


def synthetic(l_effective=L):
    """A 10 s run, r jumping at 5 s, θ = A sin(2π F t), â = A0 − l_effective·4 A F t.

    ``â`` falls as (12) makes it fall when ``e_w = w`` (``∫|w| dt = 4 A F t`` over whole
    periods) with gain ``l_effective`` instead of L.
    """
    t = np.arange(100_001) * 1e-4  # 0 … 10 s, 100 samples per period (the extremes on it)
    r = np.where(t < 5.0, 0.02, -0.02)
    theta = A * np.sin(2 * np.pi * F * t)
    w = 2 * np.pi * F * A * np.cos(2 * np.pi * F * t)
    a = A0 - l_effective * 4 * A * F * t
    return t, r, theta, w, a


def test_a_fall_of_l_times_the_distance_travelled_is_predicted_exactly():
    d = drift_of_trace(*synthetic(), K=K, L=L, skip=0.3)
    assert d.windows == [(0.3, 5.0), (5.3, 10.0)]
    # Each window is 4.7 s = 470 periods: TV = 470·4A = 0.188 rad, L·TV = 243.648 rad/s².
    assert d.fall_predicted == pytest.approx([243.648, 243.648], rel=1e-9)
    assert d.fall_measured == pytest.approx([243.648, 243.648], rel=1e-9)
    assert d.worst_prediction_error < 1e-9
    # â(0.3) = 737.9 − 1296·0.04·0.3 = 722.348, â(5) = 737.9 − 259.2 = 478.7.
    assert d.a_start[0] == pytest.approx(722.348) and d.a_end[0] == pytest.approx(478.7)
    assert d.rate_measured[0] == pytest.approx(math.log(722.348 / 478.7) / 4.7, rel=1e-9)
    # L<|w|>/mean â: <|w|> = 4AF = 0.04 rad/s, mean â over the window (722.348 + 478.7)/2.
    assert d.rate_predicted[0] == pytest.approx(1296 * 0.04 / 600.524, rel=1e-4)
    # sgn(w) changes every half period, 5 ms: 940 intervals in each window (minus the
    # partial ones at its ends), each at the periodic rate of 5 ms.
    assert d.dwells == pytest.approx(5e-3, rel=1e-9)
    assert 2 * 938 <= d.dwells.size <= 2 * 940
    five_ms = 36 - math.asinh(36 * 5e-3) / 5e-3  # rate(τ) = a − asinh(aτ)/τ at ζ = 1
    assert d.dwell_rate == pytest.approx([five_ms, five_ms], rel=1e-9)


def test_a_slower_fall_shows_as_a_prediction_error():
    # â falls with 0.9 L: measured 219.2832, predicted 243.648, |243.648/219.2832 − 1| = 1/9.
    d = drift_of_trace(*synthetic(0.9 * L), K=K, L=L, skip=0.3)
    assert d.worst_prediction_error == pytest.approx(1 / 9, rel=1e-6)


def test_predicted_estimate_restarts_in_every_hold_and_is_nan_between():
    t, r, theta, w, a = synthetic()
    res = FakeResult(t, {"r": r, "theta": theta, "w": w, "a_c_hat": a}, Gains())
    p = predicted_estimate(res, skip=0.3)
    assert np.isnan(p[t < 0.3]).all() and np.isnan(p[(t > 5.0) & (t < 5.3)]).all()
    inside = (t >= 0.3) & (t <= 5.0)
    # The prediction is the trace itself here (â falls exactly by L·TV): 722.348 → 478.7.
    assert p[inside][0] == pytest.approx(722.348) and p[inside][-1] == pytest.approx(478.7)
    assert np.max(np.abs(p[inside] - a[inside])) < 0.06  # TV is exact at the extremes only


def test_hold_drift_needs_an_observer_with_gains():
    t, r, theta, w, a = synthetic()
    series = {"r": r, "theta": theta, "w": w, "a_c_hat": a}
    assert hold_drift(FakeResult(t, series, Gains()), skip=0.3).K == 72.0
    with pytest.raises(ParameterError, match="gains K, L"):
        hold_drift(FakeResult(t, series, object()), skip=0.3)


def test_no_hold_window_is_an_error():
    t, r, theta, w, a = synthetic()
    with pytest.raises(ParameterError, match="no hold window"):
        drift_of_trace(t, r, theta, w, a, K=K, L=L, skip=4.0)  # skip > half the hold
    with pytest.raises(ParameterError, match="same length"):
        drift_of_trace(t, r, theta[:-1], w, a, K=K, L=L, skip=0.3)


def test_a_histogram_gives_the_rate_of_its_bin_centres_and_cuts_long_dwells():
    # Narrow log bins around 1 ms and 2 ms (centres sqrt(lo·hi) = 1 and 2 ms to 1e-5),
    # 5 counts each: (RATE_1MS + 2 RATE_2MS)/3 as above, to the bins' width.
    edges = [0.999e-3, 1.001e-3, 1.998e-3, 2.002e-3]
    counts = [5, 0, 5]
    expected = (RATE_1MS + 2 * RATE_2MS) / 3
    assert histogram_decay_rate(edges, counts, K, L) == pytest.approx(expected, rel=1e-5)
    # A move between holds: one 3 s dwell, where (13) decays at ≈ K/2 − asinh(108)/3 ≈
    # 34.2 1/s; time-weighted it dominates, and max_dwell leaves it out.
    edges, counts = [0.999e-3, 1.001e-3, 2.9, 3.1], [5, 0, 1]
    assert histogram_decay_rate(edges, counts, K, L) > 30
    assert histogram_decay_rate(edges, counts, K, L, max_dwell=0.1) == pytest.approx(
        RATE_1MS, rel=1e-5
    )
    # The engine's record ends with a bin open above (edge inf): always left out.
    edges, counts = [0.999e-3, 1.001e-3, 2.9, np.inf], [5, 0, 1]
    assert histogram_decay_rate(edges, counts, K, L) == pytest.approx(RATE_1MS, rel=1e-5)
    with pytest.raises(ParameterError):
        histogram_decay_rate([1e-3, 1e-3], [1], K, L)  # not increasing
    with pytest.raises(ParameterError):
        histogram_decay_rate([1e-3, np.inf, 2e-3], [1, 1], K, L)  # inf not last
    with pytest.raises(ParameterError):
        histogram_decay_rate([1e-3, 2e-3], [1, 2], K, L)  # one count too many
    with pytest.raises(ParameterError):
        histogram_decay_rate([1e-3, 2e-3], [1], K, L, max_dwell=1e-4)  # nothing left


def sliding(c=500.0, J=3.8623e-4, z_ss=8e-6):
    """The synthetic hold of :func:`synthetic` with a bristle state and a friction.

    ``z = 0.95 z_ss sgn(w)`` where ``|cos(2π F t)| ≥ 1/2`` and ``−0.5 z_ss sgn(w)``
    elsewhere: near its sliding deflection for 2/3 of each half cycle (``|cos φ| ≥ 1/2``
    for ``|φ| ≤ π/3`` of each half period π). The friction is ``J c sgn(w)`` plus
    0.01 N·m ``sin(2π F t)``, which is orthogonal to ``sgn(w) = sgn(cos)`` over whole
    periods: its least-squares Coulomb level is ``c``.
    """
    t, r, theta, w, a = synthetic()
    phase = np.cos(2 * np.pi * F * t)
    z = np.where(np.abs(phase) >= 0.5, 0.95, -0.5) * z_ss * np.sign(w)
    friction = J * c * np.sign(w) + 0.01 * np.sin(2 * np.pi * F * t)
    return (t, r, theta, w, a), {"friction": friction, "inertia": J, "z": z,
                                 "z_ss": np.full_like(t, z_ss)}  # fmt: skip


def test_half_cycle_bristle_fraction_and_least_squares_coulomb_level():
    arrays, plant = sliding()
    d = drift_of_trace(*arrays, K=K, L=L, skip=0.3, **plant)
    # 2/3 of each half cycle near z_ss (docstring of sliding); 50 samples per half cycle
    # put the edges of the |cos| ≥ 1/2 stretch within a sample: ±1/50.
    assert d.bristle_fraction == pytest.approx([2 / 3, 2 / 3], abs=0.02)
    assert d.bristle_fraction_median == pytest.approx([2 / 3, 2 / 3], abs=0.02)
    # J·500 = 0.193 N·m > 0.01 N·m: the friction always has the sign of w.
    assert d.friction_sign_fraction == [1.0, 1.0]
    # ⟨F sgn w⟩/⟨sgn²⟩/J = 500 rad/s²: the sine term averages out over whole periods
    # (the windows hold 470 whole periods and a fraction: 1e-3 relative at most).
    assert d.coulomb_level == pytest.approx([500.0, 500.0], rel=2e-3)
    # θ = A sin: 2A = 0.2 mrad per half cycle, against the 8 µrad bristle length.
    assert d.travel_per_half_cycle == pytest.approx([2e-4, 2e-4], rel=1e-3)
    assert d.bristle_length == pytest.approx([8e-6, 8e-6])
    # Mean â over the window (722.348 + 478.7)/2 (â falls linearly, test above).
    assert d.a_mean[0] == pytest.approx(600.524, rel=1e-4)


def test_the_half_cycle_measures_need_their_partners():
    arrays, plant = sliding()
    with pytest.raises(ParameterError, match="inertia"):
        drift_of_trace(*arrays, K=K, L=L, skip=0.3, friction=plant["friction"])
    with pytest.raises(ParameterError, match="z and z_ss"):
        drift_of_trace(*arrays, K=K, L=L, skip=0.3, z=plant["z"])
    with pytest.raises(ParameterError, match="same length"):
        drift_of_trace(*arrays, K=K, L=L, skip=0.3, z=plant["z"][:-1], z_ss=plant["z_ss"])
    # Without them the measures are left empty, not invented.
    d = drift_of_trace(*arrays, K=K, L=L, skip=0.3)
    assert d.coulomb_level == [] and d.bristle_fraction == []


def test_windowed_coulomb_level_follows_the_friction_and_breaks_between_holds():
    arrays, plant = sliding()
    t, r, theta, w, a = arrays
    run = FakeResult(t, {"r": r, "w": w, "friction": plant["friction"]}, Gains())
    run.series = run._series
    run.scenario.plant = type("P", (), {"J": plant["inertia"]})()
    mids, levels = windowed_coulomb_level(run, skip=0.3, width=0.5)
    # [0.3, 5) in 0.5 s stretches from 0.3, 0.8, …, 4.3 (nine; the 0.2 s left from 4.8 on,
    # shorter than half a stretch, is left out), then a NaN at the hold's end; twice.
    assert mids.size == 2 * (9 + 1) and np.isnan(levels[9]) and np.isnan(levels[-1])
    finite = levels[np.isfinite(levels)]
    assert finite == pytest.approx(500.0, rel=2e-2)  # 50 whole periods per stretch
    with pytest.raises(ParameterError, match="width"):
        windowed_coulomb_level(run, skip=0.3, width=0.0)
