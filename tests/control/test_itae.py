"""ITAE PID design (72) against the paper's printed coefficients (78)-(81)."""

import math

import numpy as np
import pytest

import frictionlab as fl
from frictionlab import GRAHAM_LATHROP_STEP, PID, itae_pid_gains, itae_polynomial

J = 3.8623e-4  # Table 2


def test_table_1_is_the_graham_lathrop_step_table():
    # Table 1 of the paper, orders 1-5, normalised coefficients from s^n down.
    assert GRAHAM_LATHROP_STEP[3] == (1.0, 1.75, 2.15, 1.0)
    assert GRAHAM_LATHROP_STEP[5] == (1.0, 2.8, 5.0, 5.5, 3.4, 1.0)
    for order, coefficients in GRAHAM_LATHROP_STEP.items():
        assert len(coefficients) == order + 1
        assert coefficients[0] == coefficients[-1] == 1.0


def test_itae_polynomial_scales_with_wn():
    wn = 10.0
    np.testing.assert_allclose(itae_polynomial(3, wn), [1.0, 17.5, 215.0, 1000.0])
    with pytest.raises(ValueError, match="order"):
        itae_polynomial(6, wn)
    with pytest.raises(ValueError, match="wn"):
        itae_polynomial(3, -1.0)
    # From PID.itae too, as the package's ParameterError (a ValueError), naming the range.
    with pytest.raises(fl.ParameterError, match=r"J must be a finite number > 0 kg·m², got -1"):
        fl.PID.itae(J=-1.0, wn=62.8)
    with pytest.raises(fl.ParameterError, match=r"wn must be a finite number > 0 rad/s"):
        fl.PID.itae(J=1e-3, wn=float("nan"))


def test_gains_match_printed_78_to_0_2_percent():
    # (78): C(s) = 3.28 + 0.04 s + 95.66/s at wn = 62.8 rad/s, printed to two decimals.
    # Derived by (72): Kp = 3.2749, Ki = 95.664, Kd = 0.04245. Ki and Kd agree within half a
    # unit of the last printed digit; Kp is 0.15 % off, more than rounding (3.2749 rounds to
    # 3.27), so the tolerance is 0.2 % relative (the paper's inconsistency, see
    # docs/paper-notes.md).
    Kp, Ki, Kd = itae_pid_gains(J, 62.8)
    assert abs(Ki - 95.66) <= 0.005
    assert abs(Kd - 0.04) <= 0.005
    assert Kp == pytest.approx(3.28, rel=2e-3)
    assert abs(Kp - 3.28) > 0.005  # documented: not a rounding difference


def test_gains_match_printed_80_only_to_about_0_1_percent():
    # (80): C(s) = 40.16 + 0.15 s + 4107.53/s, printed for "wn = 220 rad/s". By (72) with
    # wn = 220 we get Kp = 40.19, Ki = 4112.6, Kd = 0.1487: 0.08 % and 0.12 % away, more
    # than the printed rounding allows. DESIGN.md notes it; docs/paper-notes.md shows the
    # printed values are (72) at wn = 70*pi = 219.91 rad/s.
    Kp, Ki, Kd = itae_pid_gains(J, 220.0)
    assert Kp == pytest.approx(40.16, rel=2e-3)
    assert Ki == pytest.approx(4107.53, rel=2e-3)
    assert abs(Kd - 0.15) <= 0.005
    assert abs(Kp - 40.16) > 0.005  # not a rounding difference
    Kp_pi, Ki_pi, Kd_pi = itae_pid_gains(J, 70 * math.pi)
    assert abs(Kp_pi - 40.16) <= 0.005
    assert abs(Ki_pi - 4107.53) <= 0.1  # printed to 0.01; J's 5 digits limit Ki to ~0.1
    assert abs(Kd_pi - 0.15) <= 0.005


def test_pid_itae_and_prefilter_validation():
    pid = PID.itae(J, 62.8)
    assert pid.prefilter
    assert (pid.Kp, pid.Ki, pid.Kd) == pytest.approx(itae_pid_gains(J, 62.8))
    with pytest.raises(ValueError, match="pre-filter"):
        PID(Kp=1.0, Ki=1.0, Kd=0.0)
    PID(Kp=1.0, Ki=1.0, Kd=0.0, prefilter=False)
