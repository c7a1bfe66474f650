"""Inverse-model least squares: exact algebra, excitation warnings, a simulated axis."""

import warnings
from pathlib import Path

import numpy as np
import pytest

from frictionlab._params import ParameterError
from frictionlab.estimation import (
    ExcitationWarning,
    differentiate,
    estimate_friction,
    friction_regressor,
    identify_least_squares,
)
from frictionlab.io.logs import AXES, MeasuredLog

RNG_SEED = 7


def exact_data(n=2000, seed=RNG_SEED):
    """Velocity moving both ways over many speeds, an acceleration, and u exactly linear
    in the parameters J = 2, Fc = 0.3, Fv = 0.1, offset = -0.05 plus seeded noise."""
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 10, n)
    v = np.sin(2 * np.pi * 0.3 * t) + 0.4 * np.sin(2 * np.pi * 0.77 * t)
    a = np.gradient(v, t)
    u = 2.0 * a + 0.3 * np.sign(v) + 0.1 * v - 0.05 + 0.01 * rng.standard_normal(n)
    return v, a, u


def test_statistics_match_the_textbook_formulas():
    v, a, u = exact_data()
    r = identify_least_squares(v, a, u)
    # Independent computation: normal equations and sigma² = |e|²/(m - p).
    X = np.column_stack([a, np.sign(v), v, np.ones_like(v)])
    beta = np.linalg.solve(X.T @ X, X.T @ u)
    e = u - X @ beta
    sigma2 = e @ e / (X.shape[0] - X.shape[1])
    std = np.sqrt(sigma2 * np.diag(np.linalg.inv(X.T @ X)))
    got = [r.values[k] for k in ("inertia", "coulomb", "viscous", "offset")]
    np.testing.assert_allclose(got, beta, rtol=1e-10)
    np.testing.assert_allclose([r.std[k] for k in ("inertia", "coulomb", "viscous", "offset")],
                               std, rtol=1e-8)  # fmt: skip
    assert r.condition_number == pytest.approx(np.linalg.cond(X), rel=1e-10)
    assert r.relative_error == pytest.approx(np.linalg.norm(e) / np.linalg.norm(u), rel=1e-10)
    # And the noise of 0.01 is what the residual says.
    assert r.residual_std == pytest.approx(0.01, rel=0.1)


def test_fixed_inertia_is_kept_and_the_rest_identified():
    v, a, u = exact_data()
    r = identify_least_squares(v, a, u, inertia=2.0)
    assert r.values["inertia"] == 2.0 and r.std["inertia"] == 0.0 and r.inertia_fixed
    # Noise 0.01 over 2000 samples: std of Fc about 0.01/sqrt(2000) = 2e-4; 5e-3 is 25σ.
    assert r.values["coulomb"] == pytest.approx(0.3, abs=5e-3)
    assert r.values["viscous"] == pytest.approx(0.1, abs=5e-3)


def test_per_direction_coulomb_levels():
    v, a, _ = exact_data()
    # Friction 0.4 going forwards, 0.2 backwards (both as positive magnitudes).
    u = 2.0 * a + 0.4 * (v > 0) - 0.2 * (v < 0) + 0.1 * v
    r = identify_least_squares(v, a, u, terms=("coulomb_positive", "coulomb_negative", "viscous"))
    assert r.values["coulomb_positive"] == pytest.approx(0.4, rel=1e-9)
    assert r.values["coulomb_negative"] == pytest.approx(0.2, rel=1e-9)
    np.testing.assert_array_equal(
        friction_regressor(np.array([-1.0, 0.0, 2.0]), "coulomb_negative"), [-1.0, 0.0, 0.0]
    )


def test_motion_in_one_direction_warns_that_offset_and_coulomb_are_not_separable():
    v, a, u = exact_data()
    v = np.abs(v) + 0.1  # always forwards: sgn(v) = 1 = the offset's regressor
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ExcitationWarning)
        r = identify_least_squares(v, a, u)
    issued = [str(w.message) for w in caught if w.category is ExcitationWarning]
    assert issued == list(r.warnings) and len(issued) == 2  # one per term, as warnings too
    assert issued[0].startswith("coulomb is not excited: the log moves in the positive "
                                "direction only")  # fmt: skip
    assert issued[1].startswith("offset is not excited")
    assert r.std["coulomb"] == np.inf and r.std["offset"] == np.inf  # undetermined
    assert np.isfinite(r.std["viscous"]) and np.isfinite(r.std["inertia"])


def test_a_single_speed_warns_that_viscous_is_not_identifiable():
    t = np.linspace(0, 10, 2000)
    v = np.where(np.sin(2 * np.pi * 0.5 * t) >= 0, 0.2, -0.2)  # ±0.2 only: v = 0.2 sgn(v)
    a = np.random.default_rng(RNG_SEED).standard_normal(t.size)
    u = a + 0.3 * np.sign(v) + 0.1 * v
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", ExcitationWarning)
        r = identify_least_squares(v, a, u)
    assert [str(w.message) for w in caught] == list(r.warnings)
    # In the model's term order: the Coulomb level, the other side of the same
    # collinearity (v = 0.2 sgn(v)), by the general test; viscous by its cause.
    assert r.warnings[0].startswith("coulomb is not excited: its regressor is nearly a "
                                    "combination")  # fmt: skip
    assert r.warnings[1].startswith("viscous is not excited: the log runs at a single speed")
    assert len(r.warnings) == 2


def test_well_excited_data_give_no_warning():
    v, a, u = exact_data()
    with warnings.catch_warnings():
        warnings.simplefilter("error", ExcitationWarning)
        assert identify_least_squares(v, a, u).warnings == ()


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"terms": ("coulomb", "coulomb_positive", "coulomb_negative")}, "exclude each other"),
        ({"terms": ("coulomb_positive",)}, "go together"),
        ({"terms": ("coulomb_positive", "coulomb_negative", "offset")}, "not identifiable"),
        ({"terms": ("stribeck",)}, r"unknown term\(s\) stribeck"),
        ({"inertia": 0.0}, r"--inertia must be a finite number > 0"),
        ({"decimation": 0}, r"--decimation must be an integer >= 1"),
    ],
)
def test_bad_settings(kwargs, message):
    v, a, u = exact_data()
    with pytest.raises(ParameterError, match=message):
        identify_least_squares(v, a, u, **kwargs)


def synthetic_log(data):
    t = data["t"]
    return MeasuredLog(Path("synthetic.csv"), t, float((t[-1] - t[0]) / (t.size - 1)),
                       data["position"], None, data["input"], {}, 1.0, AXES["rotary"])  # fmt: skip


@pytest.mark.parametrize("method", ["butterworth", "savgol"])
def test_recovers_the_simulated_axis(synthetic_axis_log, method):
    truth = synthetic_axis_log["truth"]
    result = estimate_friction(synthetic_log(synthetic_axis_log), method=method)
    ls = result.least_squares
    # Tolerances: the log is deterministic (seeded), so they bound the method's bias on a
    # 16-bit encoder, not luck. Least squares reports std 0.02 % (J), 0.12 % (Fc), 0.07 %
    # (Fv), 0.7 % (offset) of the true values; the zero-phase filters add a bias at the
    # velocity reversals, where the Coulomb force jumps (measured: below 0.5 % for J, Fc,
    # Fv with either method). 1 % for J, Fc, Fv and 3 % (≈ 4 std) for the offset.
    assert ls.values["inertia"] == pytest.approx(truth["J"], rel=0.01)
    assert ls.values["coulomb"] == pytest.approx(truth["Fc"], rel=0.01)
    assert ls.values["viscous"] == pytest.approx(truth["Fv"], rel=0.01)
    assert ls.values["offset"] == pytest.approx(truth["offset"], rel=0.03)
    assert ls.warnings == ()
    # The multi-parameter observer on the same log (default gains: settling time 0.44 s,
    # the time between the log's 44 reversals), its tail mean: fed the simulator's true
    # velocity it ends 0.4 % (Fc) and 0.3 % (Fv) from the truth; with the filtered,
    # quantised velocity 1.2 % (Fc) and 0.8 % (Fv) (the filter rounds the velocity at
    # each reversal, where the Coulomb force jumps). Tolerances 4 % (Fc), 3 % (Fv) and,
    # for the offset, whose tail spread is up to 4.4 % of its value (its mean is
    # within 0.1 %), 8 %.
    mp = result.observers["multi-parameter"].values
    assert mp["coulomb"] == pytest.approx(truth["Fc"], rel=0.04)
    assert mp["viscous"] == pytest.approx(truth["Fv"], rel=0.03)
    assert mp["offset"] == pytest.approx(truth["offset"], rel=0.08)
    # Its force reconstruction is as good as least squares' to within 1 % of |u|.
    assert result.errors["multi_parameter"] < result.errors["least_squares"] + 0.01


def test_decimation_default_is_the_emps_authors_factor(synthetic_axis_log):
    # fs/fc = 1000/100 = 10 = round(0.8 fnyq / (2·20 Hz)) in the authors' script.
    result = estimate_friction(synthetic_log(synthetic_axis_log), observers=())
    assert result.least_squares.decimation == 10
    d = differentiate(synthetic_axis_log["position"], 1e-3)
    # Five periods of the pair's -3 dB point, 90.15 Hz: ceil(5 · 1000 / 90.15) = 56.
    assert result.settings["least_squares"]["border_samples"] == d.border == 56


def test_a_velocity_log_is_differentiated_once(synthetic_axis_log):
    # A log with the velocity (the simulator's own, exact) instead of the position: the
    # acceleration is its one derivative; least squares then meets the truth as closely
    # as from the 16-bit position (same 1 %/3 % tolerances as above).
    d, truth = synthetic_axis_log, synthetic_axis_log["truth"]
    log = MeasuredLog(Path("velocity.csv"), d["t"], 1e-3, None, d["w"], d["input"], {}, 1.0,
                      AXES["rotary"])  # fmt: skip
    result = estimate_friction(log, observers=())
    assert result.settings["differentiation"]["differentiated"] == "velocity"
    ls = result.least_squares.values
    assert ls["inertia"] == pytest.approx(truth["J"], rel=0.01)
    assert ls["coulomb"] == pytest.approx(truth["Fc"], rel=0.01)
    assert ls["viscous"] == pytest.approx(truth["Fv"], rel=0.01)
    assert ls["offset"] == pytest.approx(truth["offset"], rel=0.03)


def test_the_offset_column_is_decimated_like_the_others():
    # The offset's constant column is not filtered (it needs no filter) but must carry the
    # filter pair's DC gain like every other column, or the offset estimate is off by it
    # (0.05 dB ripple, squared: 1.15 %). Compare with decimating an explicit ones column.
    from frictionlab.estimation.least_squares import _dc_gain, _decimate

    ones = np.ones(5000)
    np.testing.assert_allclose(_decimate(ones, 10), _dc_gain(10), rtol=1e-12)
    # Noise-free u, exactly linear in the columns: filtering is linear, so the decimated
    # system is still exact and least squares must return the parameters to rounding.
    v, a, _ = exact_data()
    u = 2.0 * a + 0.3 * np.sign(v) + 0.1 * v - 0.05
    r = identify_least_squares(v, a, u, decimation=10)
    assert r.values["offset"] == pytest.approx(-0.05, rel=1e-9)
    assert r.values["coulomb"] == pytest.approx(0.3, rel=1e-9)
