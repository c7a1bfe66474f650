"""The ITAE prototypes against the published table and against the ITAE they minimise.

Independent of ``frictionlab.control.itae``'s own constants: the table below is copied
from the literature, and the optimality check integrates ``t|e|`` of each prototype's
step response with scipy.
"""

import math

import numpy as np
import pytest
from scipy import integrate, signal

import frictionlab as fl
from frictionlab.control import GRAHAM_LATHROP_STEP, ITAEPID, PID, itae_pid_gains, itae_polynomial

# Graham, D. & Lathrop, R. C. (1953), "The synthesis of 'optimum' transient response:
# criteria and standard forms", Trans. AIEE 72(II), 273-288, step-input ITAE forms;
# reprinted in Dorf & Bishop, *Modern Control Systems*, table "The optimum coefficients
# of T(s) based on the ITAE criterion for a step input", and as Table 1 of the paper.
# Normalised coefficients of s^n + c_{n-1} s^{n-1} + ... + 1, from s^n down.
PUBLISHED = {
    1: (1.0, 1.0),
    2: (1.0, 1.4, 1.0),
    3: (1.0, 1.75, 2.15, 1.0),
    4: (1.0, 2.1, 3.4, 2.7, 1.0),
    5: (1.0, 2.8, 5.0, 5.5, 3.4, 1.0),
}


@pytest.mark.parametrize("order", sorted(PUBLISHED))
def test_every_order_is_the_published_table(order):
    assert GRAHAM_LATHROP_STEP[order] == PUBLISHED[order]


def test_the_table_has_exactly_orders_1_to_5():
    assert sorted(GRAHAM_LATHROP_STEP) == [1, 2, 3, 4, 5]
    for order in (0, 6):
        with pytest.raises(fl.ParameterError, match=r"order must be one of 1\.\.5"):
            itae_polynomial(order, 1.0)


@pytest.mark.parametrize("order", sorted(PUBLISHED))
def test_polynomial_scales_every_coefficient_by_its_power_of_wn(order):
    # s^n + c_{n-1} wn s^{n-1} + ... + wn^n: coefficient k (from s^n down) times wn^k.
    wn = 3.0
    expected = [c * wn**k for k, c in enumerate(PUBLISHED[order])]
    np.testing.assert_allclose(itae_polynomial(order, wn), expected, rtol=1e-15)


def _itae_of_prototype(coefficients) -> float:
    """ITAE of the unit step response of ``1/(normalised polynomial)``, wn = 1."""
    t = np.linspace(0.0, 30.0, 6001)  # settled well before t = 30/wn for orders 1-5
    _, y = signal.step(signal.lti([coefficients[-1]], list(coefficients)), T=t)
    return float(integrate.trapezoid(t * np.abs(1.0 - y), t))


@pytest.mark.parametrize("order", [2, 3, 4, 5])
def test_each_prototype_is_near_a_minimum_of_itae(order):
    # Graham & Lathrop found the forms by analogue computation: each is within ~2 % of a
    # local minimum of ITAE (computed here: order 2 improves 1.7 % at c_1 = 1.54, the known
    # optimum 2ζ ≈ 1.5; the others lose >= 3 % at any ±10 % change of one coefficient).
    # A coefficient changed by ±1 (a misprint) costs 21 % or more.
    base = _itae_of_prototype(PUBLISHED[order])
    for k in range(1, order):
        for factor in (0.9, 1.1):
            perturbed = list(PUBLISHED[order])
            perturbed[k] *= factor
            assert base <= 1.02 * _itae_of_prototype(perturbed), (order, k, factor)
    # And the package's coefficients give the same ITAE as the published ones.
    ours = itae_polynomial(order, 1.0)
    assert _itae_of_prototype(ours) == pytest.approx(base, rel=1e-12)


def test_first_order_itae_is_one():
    # e = exp(-t): ITAE = ∫ t e^{-t} dt = 1 (per unit step, wn = 1); the trapezoid rule
    # at h = 5e-3 is off by h²/12 [f']_0^∞ = 2.1e-6.
    assert _itae_of_prototype(itae_polynomial(1, 1.0)) == pytest.approx(1.0, rel=5e-6)


@pytest.mark.parametrize("wn", [0.0, -0.5, -1.0, math.nan, math.inf])
def test_wn_out_of_range_is_refused(wn):
    with pytest.raises(fl.ParameterError, match=r"wn must be a finite number > 0 rad/s"):
        itae_polynomial(3, wn)


@pytest.mark.parametrize("J", [0.0, -0.5, math.nan])
def test_J_out_of_range_is_refused(J):
    with pytest.raises(fl.ParameterError, match=r"J must be a finite number > 0 kg·m²"):
        itae_pid_gains(J, 10.0)


def test_small_positive_wn_and_J_are_accepted():
    # The range is open at 0 only: 0.5 (below 1) is valid for both.
    np.testing.assert_allclose(itae_polynomial(3, 0.5), [1.0, 0.875, 0.5375, 0.125])
    Kp, Ki, Kd = itae_pid_gains(0.5, 0.5)
    # (72): Kp = J 2.15 wn², Ki = J wn³, Kd = J 1.75 wn.
    assert (Kp, Ki, Kd) == pytest.approx((0.5 * 2.15 * 0.25, 0.5 * 0.125, 0.5 * 1.75 * 0.5))


def test_overflow_is_refused():
    with pytest.raises(fl.ParameterError, match="overflows"):
        itae_polynomial(5, 1e70)  # 1e350 > float max
    with pytest.raises(fl.ParameterError, match="overflow"):
        itae_pid_gains(1e300, 1e10)  # J Ki = 1e330


def test_closed_loop_poles_are_the_third_order_prototype():
    # (71): J s³ + Kd s² + Kp s + Ki = J (s³ + 1.75 wn s² + 2.15 wn² s + wn³).
    J, wn = 2.0, 7.0
    Kp, Ki, Kd = itae_pid_gains(J, wn)
    np.testing.assert_allclose(np.array([J, Kd, Kp, Ki]) / J, [1.0, 1.75 * 7, 2.15 * 49, 343])


def test_pid_gain_ranges_and_prefilter_rule():
    # Gains >= 0; the pre-filter needs Kd > 0 and Ki > 0 (73).
    PID(Kp=0.0, Ki=0.0, Kd=0.0, prefilter=False)
    for name in ("Kp", "Ki", "Kd"):
        gains = {"Kp": 1.0, "Ki": 1.0, "Kd": 1.0, name: -0.5}
        with pytest.raises(fl.ParameterError, match=name):
            PID(**gains, prefilter=False)
    for Kd, Ki in ((0.0, 1.0), (1.0, 0.0)):
        with pytest.raises(fl.ParameterError, match="pre-filter"):
            PID(Kp=1.0, Ki=Ki, Kd=Kd)
    assert PID(Kp=1.0, Ki=1e-12, Kd=1e-12).prefilter


def test_itae_pid_resolves_with_the_plant_inertia():
    controller = ITAEPID(wn=10.0, prefilter=False)
    pid = controller.resolve(0.25)
    assert (pid.Kp, pid.Ki, pid.Kd) == pytest.approx(itae_pid_gains(0.25, 10.0), rel=1e-15)
    assert pid.prefilter is False
    assert PID.itae(0.25, 10.0, prefilter=False).prefilter is False
    fixed = PID(Kp=1.0, Ki=2.0, Kd=3.0)
    assert fixed.resolve(123.0) is fixed
    with pytest.raises(fl.ParameterError, match="wn"):
        ITAEPID(wn=0.0)
    assert ITAEPID(wn=0.5).wn == 0.5  # open at 0 only
