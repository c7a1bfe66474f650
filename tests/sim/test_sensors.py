"""The sensor models of the sampled loop, each against a hand calculation.

frictionlab.sim.sensors / _sensor_kernels: encoder quantisation, velocity by difference
and by the tracking loop, delay, predictor, and the parameters' checks. The noise is in
test_sensors_noise.py.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from frictionlab.errors import FrictionLabError, ParameterError
from frictionlab.sim import _sensor_kernels as kern
from frictionlab.sim.sensors import MAX_DELAY_SAMPLES, Sensor, measure

TS = 1e-3  # the paper's case at 1 kHz (issue 19)


def _ramp(v: float, n: int, theta0: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    k = np.arange(n)
    return theta0 + v * TS * k, np.full(n, v)


# -- encoder --------------------------------------------------------------------------


def test_difference_velocity_takes_only_multiples_of_q_over_ts():
    """At a constant speed v the backward difference of counts sees only ``m q/Ts`` and
    ``(m+1) q/Ts`` with ``m = floor(v Ts / q)``, in the proportion of ``frac(v Ts/q)``:
    the velocity resolution of an encoder of step q at Ts is q/Ts (issue 19)."""
    sensor = Sensor(counts_per_rev=1000, velocity="difference")
    q = 2 * math.pi / 1000
    v = 3.37 * q / TS  # 3.37 counts a sample
    n = 2001
    theta, w = _ramp(v, n, theta0=0.123 * q)
    _, w_m = measure(sensor.resolve(TS, 10.0, 1.0), theta, w)
    counts = w_m[1:] / (q / TS)
    assert np.allclose(counts, np.round(counts), rtol=0, atol=1e-9)
    assert set(np.round(counts).astype(int)) == {3, 4}
    # Telescoping: the counts over n - 1 samples are floor of the travel, so the share
    # of 4s is 0.37 to within one sample in n - 1.
    assert abs(np.mean(np.round(counts) == 4) - 0.37) <= 1.0 / (n - 1)
    assert w_m[0] == 0.0  # the first sample has no previous count: at rest


def test_quantisation_error_is_within_one_step_below_the_position():
    """Floor quantisation: ``0 <= theta - theta_q < q`` (up to the rounding of
    ``q floor(theta/q)``, a few ulps of theta), rotary and linear."""
    rng = np.random.default_rng(19)
    theta = rng.uniform(-50.0, 50.0, 5000)
    for sensor, q in (
        (Sensor(counts_per_rev=4096), 2 * math.pi / 4096),
        (Sensor(counts_per_m=1e6), 1e-6),
    ):
        assert sensor.step == q
        theta_m, _ = measure(sensor.resolve(TS, 10.0, 1.0), theta, np.zeros_like(theta))
        err = theta - theta_m
        slack = 4 * np.finfo(float).eps * np.abs(theta)
        assert np.all(err >= -slack) and np.all(err < q + slack)
        # Every measured position is a whole number of steps.
        assert np.allclose(theta_m / q, np.round(theta_m / q), rtol=0, atol=1e-6)
        # The error spreads over the whole step (uniform positions): not a constant bias.
        assert err.min() < 0.01 * q and err.max() > 0.99 * q


def test_no_encoder_and_plant_velocity_pass_the_truth_through():
    theta, w = _ramp(0.7, 50)
    theta_m, w_m = measure(Sensor().resolve(TS, 1.0, 1.0), theta, w)
    assert np.array_equal(theta_m, theta) and np.array_equal(w_m, w)


# -- tracking loop ----------------------------------------------------------------------


def test_tracking_loop_is_dead_beat_at_omega_ts_one():
    """At omega Ts = 1 the ramp-error matrix ``[[1 - 2c, Ts], [-c²/Ts, 1]]`` (c = omega Ts)
    is nilpotent: from theta_e = theta0, w_e = 0, the loop's velocity is exact from the
    second sample on (hand calculation: sample 1 gives e = v Ts, w_e = omega² Ts e = v)."""
    v = 2.5
    theta, w = _ramp(v, 20, theta0=0.4)
    sensor = Sensor(velocity="tracking", velocity_bandwidth=1.0 / TS)
    _, w_m = measure(sensor.resolve(TS, 1.0, 1.0), theta, w)
    assert w_m[0] == 0.0
    assert np.allclose(w_m[1:], v, rtol=1e-12, atol=0)


@pytest.mark.parametrize("c", [0.05, 0.5, 1.5, 1.99])
def test_tracking_error_decays_as_the_double_pole_one_minus_omega_ts(c):
    """The velocity error on a ramp is the second component of ``A^(k+1) (0, v)`` with
    A the matrix above, whose eigenvalues are both ``1 - c``: below the limit c < 2 it
    decays (at c = 1.99 slowly and alternating in sign)."""
    v = 1.0
    n = 400
    theta, w = _ramp(v, n)
    sensor = Sensor(velocity="tracking", velocity_bandwidth=c / TS)
    _, w_m = measure(sensor.resolve(TS, 10.0, 1.0), theta, w)
    A = np.array([[1 - 2 * c, TS], [-c * c / TS, 1.0]])
    assert np.allclose(np.linalg.eigvals(A), 1 - c, atol=1e-6)
    x = np.array([0.0, v])
    expected = []
    for _ in range(n):
        x = A @ x
        expected.append(x[1])
    assert np.allclose(v - w_m, expected, rtol=1e-9, atol=1e-9 * v)
    assert abs(v - w_m[-1]) < abs(1 - c) ** (n // 2) * v * n + 1e-12


def test_tracking_loop_beyond_the_limit_diverges():
    """Why 2/Ts is refused: at omega Ts = 2.01 (kernel called directly, past the check)
    the error grows as |1 - c|^k k."""
    v, n = 1.0, 300
    theta, w = _ramp(v, n)
    p = Sensor(velocity="tracking", velocity_bandwidth=1.0).resolve(TS, 10.0, 1.0)
    omega = 2.01 / TS
    p = p._replace(k1=2 * omega, k2=omega * omega)
    _, w_m = measure(p, theta, w)
    assert abs(v - w_m[-1]) > 1.01 ** (n - 2) * v


# -- delay and predictor ------------------------------------------------------------------


def test_delay_shifts_the_measurement_by_exactly_d_over_ts_samples():
    """A delay d gives out[k] = in[max(k - d/Ts, 0)], bit for bit, with every other
    effect on (the delay line starts full of the first sample)."""
    rng = np.random.default_rng(3)
    n = 300
    w = np.cumsum(rng.normal(0.0, 0.05, n))
    theta = 0.01 + np.cumsum(w) * TS
    common = {"counts_per_rev": 2000, "velocity": "difference", "velocity_noise": 0.02}
    undelayed = measure(Sensor(**common).resolve(TS, 1.0, 1.0), theta, w)
    for d in (1, 7, 40):
        delayed = measure(Sensor(**common, delay=d * TS).resolve(TS, 1.0, 1.0), theta, w)
        for now, late in zip(undelayed, delayed, strict=True):
            assert np.array_equal(late[d:], now[:-d])
            assert np.all(late[:d] == now[0])


def _frictionless_axis(n: int, J: float, F: float, seed: int = 5):
    """Exact samples of ``J w' = u - F`` under a zero-order-held u: ``w_{k+1} = w_k +
    Ts (u_k - F)/J``, ``theta_{k+1} = theta_k + Ts w_k + Ts² (u_k - F)/(2 J)``."""
    rng = np.random.default_rng(seed)
    u = rng.normal(0.0, 1.0, n)
    a = (u - F) / J
    w = np.concatenate([[0.3], 0.3 + np.cumsum(a[:-1] * TS)])
    theta = np.empty(n)
    theta[0] = 0.2
    for k in range(n - 1):
        theta[k + 1] = theta[k] + TS * w[k] + 0.5 * TS * TS * a[k]
    return theta, w, u


@pytest.mark.parametrize("F", [0.0, 0.35])
def test_predictor_recovers_the_undelayed_measurement(F):
    """With the plant's friction known (F_hat = F: 0 for the frictionless axis) the
    predictor gives back theta(t_k) and w(t_k) to rounding (sums of d = 25 terms: 1e-12
    relative to the signal's scale), where the delayed reading is off by the velocity
    change over 25 ms."""
    J, n, d = 2e-3, 400, 25
    theta, w, u = _frictionless_axis(n, J, F)
    f_hat = np.full(n, F)
    plain = Sensor(delay=d * TS).resolve(TS, 1.0, J)
    predicted = Sensor(delay=d * TS, predictor=True).resolve(TS, 1.0, J)
    theta_d, w_d = measure(plain, theta, w, u, f_hat)
    theta_p, w_p = measure(predicted, theta, w, u, f_hat)
    scale_w, scale_theta = np.max(np.abs(w)), np.max(np.abs(theta))
    assert np.max(np.abs(w_d - w)) > 100 * 1e-12 * scale_w  # the delay is visible
    assert np.allclose(w_p, w, rtol=0, atol=1e-12 * scale_w)
    assert np.allclose(theta_p, theta, rtol=0, atol=1e-12 * scale_theta)


def test_predictor_with_a_wrong_friction_estimate_errs_by_its_integral():
    """F_hat = F + 0.1: the predicted velocity is off by ``Ts min(k, d) 0.1 / J`` (the
    model error integrated over the delay, or over the samples so far)."""
    J, n, d = 2e-3, 200, 10
    theta, w, u = _frictionless_axis(n, J, 0.0)
    p = Sensor(delay=d * TS, predictor=True).resolve(TS, 1.0, J)
    _, w_p = measure(p, theta, w, u, np.full(n, 0.1))
    assert np.allclose(w - w_p, TS * 0.1 / J * np.minimum(np.arange(n), d), atol=1e-12)


def test_a_run_cut_in_two_is_the_same_run():
    """The state array is the sensor's whole memory (noise indexed by sample count)."""
    theta, w, u = _frictionless_axis(120, 1e-3, 0.0)
    p = Sensor(
        counts_per_rev=500, velocity="tracking", velocity_bandwidth=300.0, velocity_noise=0.1,
        seed=9, delay=4 * TS, predictor=True,
    ).resolve(TS, 1.0, 1e-3)  # fmt: skip
    whole = measure(p, theta, w, u)
    tup = tuple(p)
    state = np.zeros(kern.state_size(4))
    kern.sensor_reset(state, tup, theta[0])
    out = np.empty((2, 120))
    for k in range(120):
        up = u[k - 1] if k else 0.0
        out[:, k] = kern.sensor_step(state, tup, theta[k], w[k], up, 0.0)
    assert np.array_equal(out[0], whole[0]) and np.array_equal(out[1], whole[1])


# -- parameters ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("values", "needle"),
    [
        ({"counts_per_rev": 0}, "counts_per_rev"),
        ({"counts_per_rev": -4}, "greater than or equal to 1"),
        ({"counts_per_rev": 2.5}, "counts_per_rev"),
        ({"counts_per_m": 0.0}, "counts_per_m"),
        ({"counts_per_rev": 1000, "counts_per_m": 1e5}, "not both"),
        ({"velocity_noise": -0.01}, "velocity_noise"),
        ({"delay": -1e-3}, "delay"),
        ({"seed": -1}, "seed"),
        ({"seed": 2**32}, "seed"),
        ({"velocity": "tracking"}, "velocity_bandwidth: required"),
        ({"velocity_bandwidth": 100.0}, "only used with velocity = 'tracking'"),
        ({"velocity": "tracking", "velocity_bandwidth": -5.0}, "velocity_bandwidth"),
        ({"velocity": "kalman"}, "velocity"),
        ({"predictor": 1}, "predictor"),
    ],
)
def test_invalid_parameters_are_refused_naming_them(values, needle):
    with pytest.raises(ParameterError, match="Sensor") as info:
        Sensor(**values)
    assert needle in str(info.value)
    assert isinstance(info.value, FrictionLabError)


def test_delay_not_a_multiple_of_the_sample_time_names_both():
    with pytest.raises(ParameterError) as info:
        Sensor(delay=1.5e-3).resolve(1e-3, 1.0, 1.0, ts_name="controller.sample_time")
    msg = str(info.value)
    assert "sensor.delay" in msg and "controller.sample_time = 0.001 s" in msg
    assert "0.001 s and 0.002 s" in msg  # the nearest multiples
    # Decimal multiples that are not exact in binary are accepted: 3e-3 / 1e-3.
    assert Sensor(delay=3e-3).resolve(1e-3, 1.0, 1.0).delay == 3.0


def test_delay_as_long_as_the_run_or_too_long_is_refused():
    with pytest.raises(ParameterError, match=r"sensor.delay: 0.5 s is not shorter than the run"):
        Sensor(delay=0.5).resolve(1e-3, 0.5, 1.0)
    with pytest.raises(ParameterError, match=f"at most {MAX_DELAY_SAMPLES} samples"):
        Sensor(delay=(MAX_DELAY_SAMPLES + 1) * 1e-5).resolve(1e-5, 100.0, 1.0)


def test_tracking_bandwidth_at_the_stability_limit_is_refused_with_the_limit():
    Sensor(velocity="tracking", velocity_bandwidth=1999.0).resolve(TS, 1.0, 1.0)
    with pytest.raises(ParameterError) as info:
        Sensor(velocity="tracking", velocity_bandwidth=2000.0).resolve(TS, 1.0, 1.0)
    msg = str(info.value)
    assert "sensor.velocity_bandwidth" in msg and "velocity_bandwidth < 2000 rad/s" in msg


@pytest.mark.parametrize("bad", [0.0, -1e-3, math.nan, math.inf])
def test_invalid_sample_time_is_refused(bad):
    with pytest.raises(ParameterError, match="Ts: must be a finite number > 0"):
        Sensor().resolve(bad, 1.0, 1.0)


def test_measure_refuses_non_finite_and_mismatched_samples():
    p = Sensor().resolve(TS, 1.0, 1.0)
    with pytest.raises(ParameterError, match="theta: must be finite"):
        measure(p, [0.0, math.nan], [0.0, 0.0])
    with pytest.raises(ParameterError, match=r"w: shape \(3,\)"):
        measure(p, [0.0, 1.0], [0.0, 0.0, 0.0])


def test_the_packed_memory_the_loop_carries_is_the_same_sensor():
    """:func:`memory` + :func:`sensor_sample` (one array: the loop's form) give the
    numbers of :func:`measure`, bit for bit."""
    theta, w, u = _frictionless_axis(80, 1e-3, 0.0)
    p = Sensor(
        counts_per_rev=800, velocity="difference", velocity_noise=0.05, delay=3 * TS,
        predictor=True,
    ).resolve(TS, 1.0, 1e-3)  # fmt: skip
    whole = measure(p, theta, w, u)
    mem = kern.memory(tuple(p), theta[0])
    assert mem.shape == (kern.N_PARAMS + kern.state_size(3),)
    got = np.array(
        [kern.sensor_sample(mem, theta[k], w[k], u[k - 1] if k else 0.0, 0.0) for k in range(80)]
    )
    assert np.array_equal(got[:, 0], whole[0]) and np.array_equal(got[:, 1], whole[1])


def test_ideal_only_with_every_effect_off():
    """The ideal sensor (the scenario's default) measures the truth; the predictor over
    no delay predicts nothing."""
    assert Sensor().is_ideal and Sensor(predictor=True).is_ideal
    assert Sensor(predictor=True).resolve(TS, 1.0, 1.0).predictor == 0.0
    for effect in (
        {"counts_per_rev": 4096},
        {"counts_per_m": 1e5},
        {"velocity": "difference"},
        {"velocity": "tracking", "velocity_bandwidth": 100.0},
        {"velocity_noise": 1e-6},
        {"delay": 1e-3},
    ):
        assert not Sensor(**effect).is_ideal


def test_the_kernels_indices_and_codes_are_the_parameters():
    """_sensor_kernels writes its indices and velocity codes out (numba's cache of the
    file sees only the file); they must be SensorParams' order and sensors' codes."""
    from frictionlab.sim import sensors

    fields = sensors.SensorParams._fields
    assert kern.N_PARAMS == len(fields)
    for name in fields:
        index = {"Ts": "TS", "inv_Ts": "INV_TS", "inv_J": "INV_J", "predictor": "PREDICT"}
        assert getattr(kern, f"P_{index.get(name, name.upper())}") == fields.index(name)
    assert (kern.MODE_DIFFERENCE, kern.MODE_TRACKING) == (
        sensors.MODE_DIFFERENCE,
        sensors.MODE_TRACKING,
    )
