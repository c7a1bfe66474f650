"""Gain design (62)–(66), its inverse and the exact second-order settling time."""

import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import signal

from frictionlab.analysis import (
    DesignSpecificationError,
    damping_from_overshoot,
    design_from_damping,
    design_from_gains,
    design_from_specs,
    exact_settling_time,
    paper_settling_time,
    second_order_overshoot,
)


def _step(zeta: float, wn: float, t: np.ndarray) -> np.ndarray:
    """Step response of wn²/(s² + 2ζωn s + ωn²) by scipy.signal, independent of our formulas."""
    _, y = signal.step(signal.lti([wn * wn], [1.0, 2.0 * zeta * wn, wn * wn]), T=t)
    return y


@settings(max_examples=60, deadline=None)
@given(zeta=st.floats(0.05, 3.0), wn=st.floats(1.0, 1000.0))
def test_design_then_inverse_returns_the_specification(zeta, wn):
    d = design_from_damping(zeta, wn)
    back = design_from_gains(d.K, d.L)
    assert back.zeta == pytest.approx(zeta, rel=1e-12)
    assert back.wn == pytest.approx(wn, rel=1e-12)
    assert back.settling_time_rule == d.settling_time_rule
    assert back.settling_time == pytest.approx(d.settling_time, rel=1e-6)
    assert back.overshoot_percent == pytest.approx(d.overshoot_percent, rel=1e-9, abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(ts=st.floats(1e-3, 100.0), po=st.floats(0.01, 90.0))
def test_design_from_specs_meets_them_by_the_paper_formulas(ts, po):
    d = design_from_specs(ts, po)
    back = design_from_gains(d.K, d.L)
    assert back.settling_time == pytest.approx(ts, rel=1e-9)
    assert back.overshoot_percent == pytest.approx(po, rel=1e-9)
    # (65) written with K and L, as printed in the paper.
    assert 100 * math.exp(-d.K * math.pi / math.sqrt(4 * d.L - d.K**2)) == pytest.approx(po)


def test_paper_gains_K72_L1296():
    # Paper section 4: K = 72, L = 1296 "correspond to ζ = 1"; (62) gives ωn = sqrt(1296) = 36.
    d = design_from_gains(72.0, 1296.0)
    assert d.zeta == 1.0
    assert d.wn == 36.0
    assert d.settling_time_rule == "(66)"
    assert d.settling_time == pytest.approx(6.0 / 36.0)  # (66): 6/ωn
    assert round(d.settling_time, 3) == 0.167  # the paper's "0.17 s"
    assert d.overshoot_percent == 0.0
    # The paper prints "ωn = 226.19 rad/s": that is 36·2π, to the printed digits.
    assert round(d.wn * 2 * math.pi, 2) == 226.19


def test_zero_overshoot_design_is_critically_damped_with_rule_66():
    # The CLI example of the issue: Ts = 0.17 s, PO = 0 -> ζ = 1, ωn = 6/0.17 (66).
    d = design_from_specs(0.17, 0.0)
    assert d.zeta == 1.0
    assert d.wn == pytest.approx(6.0 / 0.17)
    assert d.K == pytest.approx(2 * 6.0 / 0.17)
    assert d.L == pytest.approx((6.0 / 0.17) ** 2)


def test_exact_settling_time_critical_solves_its_equation():
    # ζ = 1: 1 − y = e^{−x}(1 + x) with x = ωn t; the 2 % time is the root of it.
    x = exact_settling_time(1.0, 1.0)
    assert math.exp(-x) * (1 + x) == pytest.approx(0.02, rel=1e-12)
    assert x == pytest.approx(5.834, abs=5e-4)  # textbook value 5.834/ωn


@pytest.mark.parametrize("zeta", [0.2, 0.5, 0.7, 0.9, 1.0, 1.5, 3.0])
def test_exact_settling_time_matches_a_dense_simulated_step(zeta):
    wn = 10.0
    ts = exact_settling_time(zeta, wn)
    t = np.linspace(0.0, 3 * ts, 60_001)
    outside = np.abs(_step(zeta, wn, t) - 1.0) >= 0.02
    last = t[np.flatnonzero(outside)[-1]]
    assert ts == pytest.approx(last, abs=2 * (t[1] - t[0]))


@pytest.mark.parametrize("zeta", [0.1, 0.4691, 0.8])
def test_overshoot_65_matches_simulated_peak(zeta):
    t = np.linspace(0.0, 20.0, 40_001)
    peak = _step(zeta, 1.0, t).max()
    assert second_order_overshoot(zeta) == pytest.approx(100 * (peak - 1), rel=1e-6)


def test_overshoot_inverse():
    assert damping_from_overshoot(second_order_overshoot(0.3)) == pytest.approx(0.3, rel=1e-12)
    assert damping_from_overshoot(0.0) == 1.0


def test_rules_by_damping():
    assert paper_settling_time(0.5, 1.0)[1] == "(64)"
    assert paper_settling_time(1.0, 1.0) == (6.0, "(66)")
    ts, rule = paper_settling_time(2.0, 1.0)
    assert rule == "exact" and ts == exact_settling_time(2.0, 1.0)


@pytest.mark.parametrize(
    ("call", "parameter"),
    [
        (lambda: design_from_specs(1.0, 100.0), "overshoot_percent"),
        (lambda: design_from_specs(1.0, -1.0), "overshoot_percent"),
        (lambda: design_from_specs(1.0, math.nan), "overshoot_percent"),
        (lambda: design_from_specs(0.0, 5.0), "settling_time"),
        (lambda: design_from_specs(-2.0, 5.0), "settling_time"),
        (lambda: design_from_damping(0.0, 36.0), "zeta"),
        (lambda: design_from_damping(math.inf, 36.0), "zeta"),
        (lambda: design_from_damping(1.0, math.nan), "wn"),
        (lambda: design_from_gains(-72.0, 1296.0), "K"),
        (lambda: design_from_gains(72.0, 0.0), "L"),
    ],
)
def test_impossible_requests_name_the_parameter_and_range(call, parameter):
    with pytest.raises(DesignSpecificationError) as info:
        call()
    assert isinstance(info.value, ValueError)
    assert info.value.parameter == parameter
    assert str(info.value).startswith(parameter)
    assert info.value.allowed in str(info.value)


@pytest.mark.parametrize("zeta", [0.0, -1.0, math.nan, 1e-7, 2e6])
def test_zeta_out_of_range_states_the_supported_range(zeta):
    # The same range whether ζ is out of (0, inf) or only out of the supported interval.
    with pytest.raises(DesignSpecificationError) as info:
        design_from_damping(zeta, 36.0)
    assert info.value.allowed == "[1e-06, 1e+06]"


@pytest.mark.parametrize(
    ("args", "option"),
    [
        # The reviewer's inputs: hang (ζ² overflow in the doubling loop), NaN into Brent,
        # "f(a) and f(b) must have different signs", math domain error, "L": null.
        (["--zeta", "1e200", "--wn", "1"], "--zeta"),
        (["--zeta", "1e300", "--wn", "1e300"], "--zeta"),
        (["--zeta", "1e10", "--wn", "1"], "--zeta"),
        (["--zeta", "1e-20", "--wn", "1"], "--zeta"),
        (["--K", "1e-200", "--L", "1e-200"], "--K"),
        (["--zeta", "1", "--wn", "1e200", "--json"], "--wn"),
        (["--settling-time", "1e-300", "--overshoot", "5"], "--settling-time"),
        (["--settling-time", "1", "--overshoot", "99.9999"], "--overshoot"),
    ],
)
def test_design_cli_refuses_extreme_input_without_hanging(args, option):
    # A subprocess with a timeout, so that a regression to an endless loop fails.
    proc = subprocess.run(
        [sys.executable, "-m", "frictionlab", "design", *args],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    assert proc.stderr.startswith(f"error: {option} must be a finite number in [")
    assert "Traceback" not in proc.stderr and proc.stdout == ""


def test_design_from_specs_with_subnormal_overshoot():
    # PO = 1e-310 (was a math domain error): ℓ = ln 100 − ln PO = 718.4, ζ = ℓ/sqrt(π² + ℓ²).
    d = design_from_specs(1.0, 1e-310)
    ell = math.log(100.0) + 310 * math.log(10.0)
    assert d.zeta == pytest.approx(ell / math.hypot(math.pi, ell), rel=1e-14)
    assert d.settling_time == pytest.approx(1.0, rel=1e-12)
    assert all(math.isfinite(v) for v in (d.K, d.L, d.wn, d.exact_settling_time))


@pytest.mark.parametrize("zeta", [1e-6, 0.3, 1.0, 7.0, 1e6])
@pytest.mark.parametrize("wn", [1e-100, 1.0, 1e100])
def test_design_is_finite_over_the_whole_documented_range(zeta, wn):
    # The corners of ZETA_RANGE × WN_RANGE (docs/analysis.md) and points inside.
    d = design_from_damping(zeta, wn)
    values = (d.K, d.L, d.settling_time, d.exact_settling_time, d.overshoot_percent)
    assert all(math.isfinite(v) for v in values)
    assert d.K > 0 and d.L > 0 and d.settling_time > 0 and d.exact_settling_time > 0


def test_exact_settling_time_of_a_heavily_overdamped_step():
    # ζ = 1e6: the slow pole is ωn(ζ − sqrt(ζ² − 1)) = ωn/(ζ + sqrt(ζ² − 1)); with
    # 1 − y ≈ (1 + ζ/s)/2 · e^{−slow·t}, (1 + ζ/s)/2 = 1 + O(ζ⁻²), the 2 % time is
    # ln(50)(ζ + sqrt(ζ² − 1))/ωn to 1e-12 (the old form gave ζ − s = 0: an endless loop).
    zeta = 1e6
    expected = math.log(50.0) * (zeta + math.sqrt(zeta * zeta - 1.0))
    assert exact_settling_time(zeta, 1.0) == pytest.approx(expected, rel=1e-12)


def test_settling_time_64_by_hand():
    # (64) as printed in the paper: Ts = −2 ln(0.02 sqrt(1 − ζ²))/K, K = 2ζωn.
    # ζ = 0.5, ωn = 1: K = 1, sqrt(0.75) = 0.8660254, 0.02·0.8660254 = 0.017320508,
    # ln(0.017320508) = −4.055864, Ts = 8.111728 s (hand computation, 7 digits; the
    # reviewer's 8.112 s).
    ts, rule = paper_settling_time(0.5, 1.0)
    assert rule == "(64)"
    assert ts == pytest.approx(8.111728, abs=1e-6)
    # ζ = 0.8, ωn = 10: K = 16, sqrt(0.36) = 0.6, ln(0.012) = −4.42285, Ts = 0.552856 s.
    assert paper_settling_time(0.8, 10.0)[0] == pytest.approx(0.552856, abs=1e-6)
    # (66) at ζ = 1: Ts = 6/ωn, ωn = 36 -> 1/6 s.
    assert paper_settling_time(1.0, 36.0)[0] == pytest.approx(1 / 6, rel=1e-15)


def test_overshoot_65_by_hand():
    # (65) as printed: PO = 100 exp(−Kπ/sqrt(4L − K²)). K = 1, L = 1 (ζ = 0.5):
    # sqrt(3) = 1.7320508, π/1.7320508 = 1.8137994, e^{−1.8137994} = 0.1630335 -> 16.30335 %.
    assert design_from_gains(1.0, 1.0).overshoot_percent == pytest.approx(16.30335, abs=1e-5)
    assert second_order_overshoot(0.5) == pytest.approx(16.30335, abs=1e-5)
    # K = 36, L = 1296 (ζ = 0.5, ωn = 36): same ζ, same 16.30335 %; Ts by (64):
    # −2 ln(0.017320508)/36 = 8.111728/36 = 0.225326 s.
    d = design_from_gains(36.0, 1296.0)
    assert d.overshoot_percent == pytest.approx(16.30335, abs=1e-5)
    assert d.settling_time == pytest.approx(0.225326, abs=1e-6)
    # The inverse of (65): PO = 16.30335 % -> ℓ = ln(100/16.30335) = 1.8137994,
    # ζ = ℓ/sqrt(π² + ℓ²) = 1.8137994/3.6275987 = 0.5000000.
    assert damping_from_overshoot(16.30335) == pytest.approx(0.5, abs=1e-6)
    # design_from_specs(Ts = 8.111728 s, PO = 16.30335 %) -> ζ = 0.5, K = 1, ωn = 1
    # (to the 7 digits of the inputs).
    spec = design_from_specs(8.111728, 16.30335)
    assert spec.K == pytest.approx(1.0, abs=1e-6) and spec.wn == pytest.approx(1.0, abs=1e-6)
