"""The observer design (62)-(66) against the sampled step response, not the package.

The step response of ``ωn²/(s² + 2ζωn s + ωn²)`` is sampled densely with scipy.signal;
overshoot and settling time are read off it.
"""

import math

import numpy as np
import pytest
from scipy import signal

import frictionlab as fl
from frictionlab import analysis as an
from frictionlab.analysis.design import WN_RANGE


def _step(zeta, wn, t_end_over_wn=60.0, n=60001):
    t = np.linspace(0.0, t_end_over_wn / wn, n)
    _, y = signal.step(signal.lti([wn * wn], [1.0, 2 * zeta * wn, wn * wn]), T=t)
    return t, y


@pytest.mark.parametrize("zeta", [0.2, 0.5, 0.69, 0.9, 1.0, 1.5, 4.0])
def test_overshoot_and_exact_settling_time_of_the_sampled_step_response(zeta):
    wn = 36.0
    t, y = _step(zeta, wn, t_end_over_wn=60.0 if zeta < 2 else 200.0)
    po = max(0.0, (y.max() - 1.0) * 100.0)
    # Sampling dt = 1e-3/ωn: the sampled peak is below the true one by at most
    # |y''| (dt/2)²/2 <= ωn² dt²/8 = 1.25e-7, i.e. 1.25e-5 in percent.
    assert an.second_order_overshoot(zeta) == pytest.approx(po, abs=2e-5)
    outside = np.flatnonzero(np.abs(y - 1.0) >= 0.02)
    ts_brute = t[outside[-1]]
    dt = t[1] - t[0]
    assert an.exact_settling_time(zeta, wn) == pytest.approx(ts_brute, abs=1.01 * dt)


@pytest.mark.parametrize("zeta", [0.3, 0.7, 0.95])
def test_paper_rule_64_is_the_envelope_crossing(zeta):
    # (64): the envelope e^{−ζωn t}/sqrt(1−ζ²) of the step error equals 0.02 at Ts.
    wn = 50.0
    ts, rule = an.paper_settling_time(zeta, wn)
    assert rule == "(64)"
    assert math.exp(-zeta * wn * ts) / math.sqrt(1 - zeta**2) == pytest.approx(0.02, rel=1e-12)
    # The envelope bounds the error, so the exact settling time is not later.
    assert an.exact_settling_time(zeta, wn) <= ts * (1 + 1e-12)


def test_critical_damping_uses_rule_66_and_over_damping_the_exact_time():
    assert an.paper_settling_time(1.0, 36.0) == (pytest.approx(6.0 / 36.0, rel=1e-15), "(66)")
    # ζ within CRITICAL_DAMPING_RTOL = 1e-9 of 1 counts as critical; 1e-6 away does not.
    assert an.paper_settling_time(1.0 + 5e-10, 36.0)[1] == "(66)"
    assert an.paper_settling_time(1.0 + 1e-6, 36.0)[1] == "exact"
    assert an.paper_settling_time(1.0 - 1e-6, 36.0)[1] == "(64)"
    ts, rule = an.paper_settling_time(2.0, 36.0)
    assert rule == "exact" and ts == an.exact_settling_time(2.0, 36.0)
    # The exact ζ = 1 value, 5.834/ωn (docs): 1 − (1 + x) e^{−x} = 0.98 at x = 5.8339.
    x = an.exact_settling_time(1.0, 1.0)
    assert (1 + x) * math.exp(-x) == pytest.approx(0.02, rel=1e-12)


@pytest.mark.parametrize(("zeta", "wn"), [(1.0, 36.0), (0.5, 10.0), (3.0, 200.0)])
def test_gains_62_63_and_their_inverse(zeta, wn):
    d = an.design_from_damping(zeta, wn)
    assert d.K == pytest.approx(2 * zeta * wn, rel=1e-15)  # (63)
    assert d.L == pytest.approx(wn * wn, rel=1e-15)  # (62)
    back = an.design_from_gains(d.K, d.L)
    assert back.zeta == pytest.approx(zeta, rel=1e-14)
    assert back.wn == pytest.approx(wn, rel=1e-14)
    assert back.settling_time == pytest.approx(d.settling_time, rel=1e-9)
    # The closed loop's characteristic polynomial is s² + K s + L (section 2.3).
    np.testing.assert_allclose(
        np.poly(np.array([[-d.K, -1.0], [d.L, 0.0]])), [1.0, d.K, d.L], rtol=1e-12
    )


@pytest.mark.parametrize(("ts", "po"), [(0.17, 0.0), (0.1, 5.0), (0.5, 25.0), (2.0, 60.0)])
def test_design_from_specs_meets_the_specs_on_the_sampled_response(ts, po):
    d = an.design_from_specs(ts, po)
    t, y = _step(d.zeta, d.wn)
    measured_po = max(0.0, (y.max() - 1.0) * 100.0)
    assert measured_po == pytest.approx(po, abs=2e-5)  # (65) is exact; sampling as above
    assert d.settling_time == pytest.approx(ts, rel=1e-12)  # the paper's rule, inverted
    assert an.damping_from_overshoot(po) == pytest.approx(d.zeta, rel=1e-14)


def test_design_ranges_are_refused_with_the_parameter_named():
    with pytest.raises(an.DesignSpecificationError, match="overshoot_percent") as info:
        an.design_from_specs(0.1, 100.0)
    assert isinstance(info.value, fl.errors.FrictionLabError)
    with pytest.raises(an.DesignSpecificationError, match="settling_time"):
        an.design_from_specs(0.0, 5.0)
    assert an.damping_from_overshoot(0.0) == 1.0
    with pytest.raises(an.DesignSpecificationError, match="overshoot_percent"):
        an.damping_from_overshoot(-1e-9)
    with pytest.raises(an.DesignSpecificationError, match="zeta"):
        an.second_order_overshoot(0.0)
    assert an.second_order_overshoot(1.0) == 0.0


def test_design_is_immutable():
    import dataclasses

    d = an.design_from_damping(1.0, 36.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.K = 1.0


def test_range_edges_of_the_design_functions():
    # Overshoot in [0, 100): 100 itself is refused by every function that takes it.
    with pytest.raises(an.DesignSpecificationError, match=r"overshoot_percent.*\[0, 100\)"):
        an.damping_from_overshoot(100.0)
    # The settling band of exact_settling_time is a fraction in [1e-12, 0.5].
    for tolerance in (0.0, 0.6):
        with pytest.raises(an.DesignSpecificationError, match="tolerance"):
            an.exact_settling_time(1.0, 1.0, tolerance)
    # The smallest settling time accepted for PO = 0 is 6/ωn_max (66), closed at the edge.
    ts_min = 6.0 / WN_RANGE[1]
    assert an.design_from_specs(ts_min, 0.0).wn == pytest.approx(WN_RANGE[1])
    # The largest overshoot is that of ζ = ZETA_RANGE[0] = 1e-6: 99.99969 % (65).
    with pytest.raises(an.DesignSpecificationError, match=r"\[0, 99\.9996") as info:
        an.design_from_specs(1.0, 99.99999)
    assert info.value.parameter == "overshoot_percent"
