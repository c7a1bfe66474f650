"""Velocity and acceleration from a sampled, encoder-quantised position."""

import math

import numpy as np
import pytest
from scipy import signal as sps

from frictionlab._params import ParameterError
from frictionlab.estimation import (
    butterworth_cutoff,
    differentiate,
    savgol_cutoff,
    savgol_window_for,
)

TS = 1e-3  # s, 1 kHz as EMPS
T = np.arange(0.0, 10.0, TS)
AMPLITUDE, FREQUENCY = 0.2, 0.7  # m, Hz
OMEGA = 2 * np.pi * FREQUENCY
Q = AMPLITUDE * np.sin(OMEGA * T)
V = AMPLITUDE * OMEGA * np.cos(OMEGA * T)
A = -AMPLITUDE * OMEGA**2 * np.sin(OMEGA * T)


def rms(x):
    return float(np.sqrt(np.mean(x**2)))


def interior(d):
    return slice(d.border, T.size - d.border)


def test_butterworth_central_differences_on_a_smooth_signal():
    d = differentiate(Q, TS)
    s = interior(d)
    # At 0.7 Hz the filter pair passes the sine unchanged (|H|² = 1 − 1e-20 at f/fc =
    # 0.007); what is left is the central difference's truncation error, relative
    # (ωTs)²/6 for the velocity and (2ωTs)²/12 for the second (step 2 Ts) difference.
    assert rms(d.velocity[s] - V[s]) / (AMPLITUDE * OMEGA) < 2 * (OMEGA * TS) ** 2 / 6
    assert rms(d.acceleration[s] - A[s]) / (AMPLITUDE * OMEGA**2) < 2 * (OMEGA * TS) ** 2 / 3
    # The EMPS authors' design cut-off, 100 Hz; the pair is -3 dB at 90.15 Hz (see
    # test_reported_cutoff_is_the_minus_3db_point), so the border is ceil(5 / (90.15 Ts)).
    assert d.settings["design_cutoff_hz"] == 100.0 and d.border == 56


@pytest.mark.parametrize("method", ["butterworth", "savgol"])
@pytest.mark.parametrize("count", [1e-5, 1e-4])  # m per encoder count
def test_quantised_position(method, count):
    q = np.round(Q / count) * count
    d = differentiate(q, TS, method=method)
    s = interior(d)
    # Quantisation error: about white, variance count²/12 per sample.
    white = count / np.sqrt(12)
    if method == "butterworth":
        # Through an ideal low-pass at fc (the design cut-off: each pass is -3 dB there)
        # and a differentiator, the velocity noise is white · sqrt(2 Ts ∫0^fc (2πf)² df)
        # and the acceleration noise the same with (2πf)⁴: the bounds below. The filter
        # rolls off more gently than the ideal one near fc (velocity: up to 1.5 times)
        # and more steeply above it (acceleration: below).
        fc = d.settings["design_cutoff_hz"]
        v_bound = 1.5 * white * np.sqrt(2 * TS * (2 * np.pi) ** 2 * fc**3 / 3)
        a_bound = white * np.sqrt(2 * TS * (2 * np.pi) ** 4 * fc**5 / 5)
    else:
        # An FIR passes white noise with the gain ‖h‖₂: the velocity and acceleration
        # noise of the derivative filters themselves (the truncation error at 0.7 Hz is
        # far below it), within 10 % for the quantisation error's departure from white.
        window, order = d.settings["window"], d.settings["polyorder"]
        v_bound = 1.1 * white * np.linalg.norm(sps.savgol_coeffs(window, order, 1, TS))
        a_bound = 1.1 * white * np.linalg.norm(sps.savgol_coeffs(window, order, 2, TS))
    assert rms(d.velocity[s] - V[s]) < v_bound
    assert rms(d.acceleration[s] - A[s]) < a_bound
    # And the result is far better than the raw difference quotient, which jumps between
    # 0 and ±count/Ts.
    raw = np.diff(q) / TS
    v_mid = AMPLITUDE * OMEGA * np.cos(OMEGA * (T[:-1] + TS / 2))  # where raw is centred
    assert rms(d.velocity[s] - V[s]) < 0.5 * rms(raw - v_mid)


HALF_POWER = 1 / math.sqrt(2)  # the amplitude at -3 dB


def _bisect(amplitude, low, high, level=HALF_POWER):
    """Frequency in [low, high] where a falling amplitude crosses ``level``, by bisection."""
    assert amplitude(low) > level > amplitude(high)
    for _ in range(200):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if amplitude(mid) > level else (low, mid)
    return 0.5 * (low + high)


def _fir_amplitude(h, ts):
    """|Σ h_k e^(−jωk Ts)| of an FIR, evaluated term by term (not through scipy)."""
    k = np.arange(len(h))
    return lambda f: abs(np.sum(h * np.exp(-2j * np.pi * f * ts * k)))


def _sos_squared_amplitude(sos, ts):
    """|H(e^(jω))|² of a cascade of biquads, evaluated section by section."""

    def amplitude(f):
        z1 = np.exp(-2j * np.pi * f * ts)
        h = 1.0 + 0j
        for b0, b1, b2, a0, a1, a2 in sos:
            h *= (b0 + b1 * z1 + b2 * z1**2) / (a0 + a1 * z1 + a2 * z1**2)
        return abs(h) ** 2

    return amplitude


@pytest.mark.parametrize(("cutoff", "ts"), [(100.0, 1e-3), (30.0, 1e-3), (2.0e3, 1e-4),
                                            (0.4, 1e-2)])  # fmt: skip
def test_reported_cutoff_is_the_minus_3db_point_of_the_butterworth_pair(cutoff, ts):
    q = np.sin(2 * np.pi * 0.01 / ts * np.arange(2000) * ts)
    d = differentiate(q, ts, cutoff=cutoff)
    sos = sps.butter(4, cutoff, output="sos", fs=1 / ts)
    expected = _bisect(_sos_squared_amplitude(sos, ts), 0.0, 0.5 / ts * (1 - 1e-9))
    assert d.cutoff == pytest.approx(expected, rel=0.01)  # the issue's 1 %
    assert d.settings["cutoff_hz"] == d.cutoff and d.settings["design_cutoff_hz"] == cutoff
    # The bilinear transform's closed form: tan(pi f Ts) = tan(pi fc Ts)(sqrt2 - 1)^(1/8).
    closed = math.atan(math.tan(math.pi * cutoff * ts) * (math.sqrt(2) - 1) ** 0.125)
    assert d.cutoff == pytest.approx(closed / (math.pi * ts), rel=1e-6)
    assert d.border == math.ceil(5 / (d.cutoff * ts))


def test_the_issues_cutoffs():
    # Issue 20: the forward-backward Butterworth at 100 Hz is -3 dB at 90 Hz, the
    # 17-point cubic Savitzky-Golay filter at 63 Hz (Schafer's rule said 95 Hz).
    assert butterworth_cutoff(100.0, 1e-3) == pytest.approx(90.0, abs=0.5)
    assert savgol_cutoff(17, 3, 1e-3) == pytest.approx(63.0, abs=0.5)


@pytest.mark.parametrize(("window", "polyorder"), [(17, 3), (13, 3), (31, 2), (9, 4), (41, 6)])
def test_reported_cutoff_is_the_minus_3db_point_of_the_savgol_filter(window, polyorder):
    d = differentiate(Q, TS, method="savgol", window=window, polyorder=polyorder)
    h = sps.savgol_coeffs(window, polyorder)
    amplitude = _fir_amplitude(h, TS)
    # The first crossing: bracket it on a fine grid from DC, then bisect.
    grid = np.linspace(0.0, 0.5 / TS, 20001)
    k = next(i for i, f in enumerate(grid) if amplitude(f) < 1 / math.sqrt(2))
    expected = _bisect(amplitude, grid[k - 1], grid[k])
    assert d.cutoff == pytest.approx(expected, rel=0.01)  # the issue's 1 %
    assert d.settings["cutoff_hz"] == d.cutoff
    assert d.border == max(math.ceil(5 / (d.cutoff * TS)), window // 2)


@pytest.mark.parametrize("method", ["butterworth", "savgol"])
def test_a_sine_at_the_reported_cutoff_comes_out_at_half_power(method):
    # What the cut-off means on a signal: smoothing a velocity log (of="velocity"
    # returns the smoothed signal) leaves a sine at the reported frequency at 1/sqrt(2)
    # of its amplitude, away from the ends.
    fc = differentiate(Q, TS, method=method).cutoff
    t = np.arange(20000) * TS
    smoothed = differentiate(np.sin(2 * np.pi * fc * t), TS, of="velocity", method=method)
    middle = smoothed.velocity[5000:15000]
    assert np.max(np.abs(middle)) == pytest.approx(1 / math.sqrt(2), rel=0.01)


def test_savgol_window_has_the_minus_3db_point_closest_to_the_cutoff():
    # Default: the smoothing of the Butterworth default (-3 dB at 90.15 Hz): of the
    # cubic windows, 11 is -3 dB at 98.6 Hz and 13 at 83.0 Hz; 13 is closer (ratio).
    d = differentiate(Q, TS, method="savgol")
    assert d.settings["window"] == 13 and d.settings["polyorder"] == 3
    for target in (20.0, 63.1, 140.0):
        window = savgol_window_for(target, TS, 3)
        here = savgol_cutoff(window, 3, TS)
        for other in (window - 2, window + 2):
            if other > 3:
                there = savgol_cutoff(other, 3, TS)
                assert max(here / target, target / here) <= max(there / target, target / there)
    assert savgol_window_for(63.1, TS, 3) == 17


def test_savgol_cutoff_needing_a_window_longer_than_the_log_is_refused():
    with pytest.raises(ParameterError, match=r"--cutoff 0.01 Hz needs a Savitzky–Golay window "
                                             r"longer than the log \(10000 samples"):  # fmt: skip
        differentiate(Q, TS, method="savgol", cutoff=0.01)


def test_savgol_cutoff_and_window_together_are_refused():
    with pytest.raises(ParameterError, match=r"--cutoff and --window: give one of them"):
        differentiate(Q, TS, method="savgol", cutoff=50.0, window=17)


def test_acceleration_from_a_velocity_log():
    d = differentiate(V, TS, of="velocity")
    s = interior(d)
    np.testing.assert_allclose(d.velocity[s], V[s], atol=1e-9 * AMPLITUDE * OMEGA)
    assert rms(d.acceleration[s] - A[s]) / (AMPLITUDE * OMEGA**2) < 2 * (OMEGA * TS) ** 2 / 6
    assert d.settings["differentiated"] == "velocity"


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"cutoff": 500.0}, r"--cutoff must be in \(0, 500\) Hz, below the Nyquist"),
        ({"cutoff": -1.0}, r"--cutoff must be in \(0, 500\) Hz"),
        ({"method": "spline"}, r"unknown method 'spline'; allowed: butterworth, savgol"),
        ({"method": "savgol", "window": 16}, r"--window must be an odd integer"),
        ({"method": "savgol", "window": 3, "polyorder": 3}, r"greater than --polyorder 3"),
        ({"method": "savgol", "polyorder": 9}, r"--polyorder must be an integer in \[2, 6\]"),
    ],
)
def test_out_of_range_settings_are_refused_with_their_limits(kwargs, message):
    with pytest.raises(ParameterError, match=message):
        differentiate(Q, TS, **kwargs)


@pytest.mark.parametrize("ts", [0.0, -1e-3, float("nan")])
def test_out_of_range_sample_time(ts):
    with pytest.raises(ParameterError, match=r"sample time must be a finite number > 0 s"):
        differentiate(Q, ts)


def test_too_few_samples_for_the_filter():
    # sosfiltfilt pads 3 (2 sections + 1) = 15 samples at each end (order 4: 2 sections).
    with pytest.raises(ParameterError, match=r"too few samples for the Butterworth filter: 15"):
        differentiate(Q[:15], TS)
