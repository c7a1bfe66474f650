"""Velocity and acceleration from a sampled, encoder-quantised position."""

import numpy as np
import pytest

from frictionlab._params import ParameterError
from frictionlab.estimation import differentiate, savgol_window_for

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
    assert d.settings["cutoff_hz"] == 100.0 and d.border == 50  # EMPS authors' 100 Hz, 50


@pytest.mark.parametrize("method", ["butterworth", "savgol"])
@pytest.mark.parametrize("count", [1e-5, 1e-4])  # m per encoder count
def test_quantised_position(method, count):
    q = np.round(Q / count) * count
    d = differentiate(q, TS, method=method)
    s = interior(d)
    # Quantisation error: about white, variance count²/12 per sample. Through an ideal
    # low-pass at fc and a differentiator, the velocity noise is
    # count/√12 · sqrt(2 Ts ∫0^fc (2πf)² df) and the acceleration noise the same with
    # (2πf)⁴: the bounds below. Both filters roll off more gently than the ideal one near
    # fc (velocity: up to 1.5 times) and more steeply above it (acceleration: below).
    fc = d.cutoff
    white = count / np.sqrt(12) * np.sqrt(2 * TS)
    v_bound = white * np.sqrt((2 * np.pi) ** 2 * fc**3 / 3)
    a_bound = white * np.sqrt((2 * np.pi) ** 4 * fc**5 / 5)
    assert rms(d.velocity[s] - V[s]) < 1.5 * v_bound
    assert rms(d.acceleration[s] - A[s]) < a_bound
    # And the result is far better than the raw difference quotient, which jumps between
    # 0 and ±count/Ts.
    raw = np.diff(q) / TS
    v_mid = AMPLITUDE * OMEGA * np.cos(OMEGA * (T[:-1] + TS / 2))  # where raw is centred
    assert rms(d.velocity[s] - V[s]) < 0.5 * rms(raw - v_mid)


def test_savgol_window_follows_schafers_rule():
    # fc/(fs/2) = (N + 1)/(3.2 M − 4.6): N = 3, fc/(fs/2) = 0.2 gives M = 7.69 -> 8,
    # window 2M + 1 = 17 (Schafer 2011).
    assert savgol_window_for(100.0, 1e-3, 3) == 17
    d = differentiate(Q, TS, method="savgol")
    assert d.settings["window"] == 17 and d.settings["polyorder"] == 3
    assert d.cutoff == pytest.approx(4 / (3.2 * 8 - 4.6) * 500)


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
