"""The LuGre observer (Canudas de Wit et al. 1995) as a block: functions against equations.

``z_hat' = w - sigma0 |w| z_hat / h(w) + k e`` (``e = r_f - theta``, the negative of the
paper's position error ``x - x_d``), ``F_hat = sigma0 z_hat + sigma1 (w - sigma0 |w|
z_hat / h(w)) + Fv w``, ``h(w) = Fc + (Fs - Fc) exp(-(w/ws)²)``.
"""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.integrate import solve_ivp

from frictionlab.errors import ParameterError
from frictionlab.friction.models import LuGre
from frictionlab.observers import LuGreObserver
from frictionlab.observers import lugre_observer as lo

# sigma0 = 2, sigma1 = 0.5, Fv = 0.1, Fc = 1, Fs = 1.5, ws = 1, k = 3.
MODEL = LuGre(Fc=1.0, Fs=1.5, ws=1.0, Fv=0.1, sigma0=2.0, sigma1=0.5)
OBS = LuGreObserver(friction=MODEL, k=3.0)
P = OBS.block_params(None)


def test_parameter_layout():
    assert P == (2.0, 0.5, 0.1, 1.0, 0.5, 1.0, 3.0)


def test_output_and_derivative_by_hand():
    z_hat, w, e = 0.25, 1.0, 0.1
    h = 1.0 + 0.5 * math.exp(-1.0)  # h(1) with Fc = 1, Fs = 1.5, ws = 1
    rate = 1.0 - 2.0 * 1.0 * 0.25 / h  # w - sigma0 |w| z_hat / h
    assert lo.lugre_observer_derivative(P, (), (z_hat,), w, 0.0, e) == pytest.approx(
        (rate + 3.0 * 0.1,), rel=1e-15
    )
    expected = 2.0 * 0.25 + 0.5 * rate + 0.1 * 1.0
    assert lo.lugre_observer_output(P, (), (z_hat,), w) == pytest.approx(expected, rel=1e-15)


def test_at_rest_the_error_alone_drives_z_hat():
    # w = 0: the bristle rate is 0, z_hat' = k e, F_hat = sigma0 z_hat.
    assert lo.lugre_observer_derivative(P, (), (0.25,), 0.0, 7.0, -0.2) == (3.0 * -0.2,)
    assert lo.lugre_observer_output(P, (), (0.25,), 0.0) == 2.0 * 0.25


def test_the_paper_sign_convention_of_the_error():
    # Position lagging behind the reference (theta < r_f, e > 0) raises z_hat and with it
    # F_hat, pushing forward: the paper's -k (x - x_d) with x - x_d = -e.
    assert lo.lugre_observer_derivative(P, (), (0.0,), 0.0, 0.0, 0.01)[0] > 0


@given(
    w=st.floats(-5.0, 5.0, allow_nan=False),
    z=st.floats(-2.0, 2.0, allow_nan=False),
)
def test_the_model_part_is_the_friction_models_own_lugre(w, z):
    # With e = 0 the observer is the LuGre model of frictionlab.friction.models (74)-(75),
    # an independent implementation.
    rate = lo.lugre_observer_derivative(P, (), (z,), w, 0.0, 0.0)[0]
    assert rate == pytest.approx(MODEL.bristle_rate(w, z), rel=1e-12, abs=1e-12)
    force = lo.lugre_observer_output(P, (), (z,), w)
    assert force == pytest.approx(MODEL.dynamic_force(w, z), rel=1e-12, abs=1e-12)


def test_estimate_and_velocity_are_declared_absent():
    # Issue 16: a role a block lacks is absent (no NaN stub); the trace's a_c_hat and
    # w_hat are then NaN and final_a_c_hat is None, decided by the engine.
    assert lo.LuGreObserver.kernel.roles == {"output", "derivative"}


def test_the_compiled_functions_give_the_twins_numbers(compile_blocks):
    fns = compile_blocks(lo)
    for w in (1.0, -0.3, 0.0):
        assert fns["lugre_observer_output"](P, (), (0.25,), w) == lo.lugre_observer_output(
            P, (), (0.25,), w
        )
        assert fns["lugre_observer_derivative"](P, (), (0.25,), w, 0.0, 0.1) == (
            lo.lugre_observer_derivative(P, (), (0.25,), w, 0.0, 0.1)
        )


def test_z_hat_converges_to_the_bristle_state_on_a_lugre_plant_of_its_model():
    # Plant friction: the paper's LuGre (Table 2) driven by a velocity w(t) = 0.05 sin(2 pi t)
    # rad/s; observer with the true parameters, k = 0 and a wrong start z_hat(0) = 1e-5 rad.
    # z_tilde' = -sigma0 |w|/h z_tilde (its own error equation) decays whenever w moves.
    true = LuGre(Fc=0.285, Fs=0.335, ws=0.01, Fv=0.018, sigma0=3.5e4, sigma1=0.1)
    obs = LuGreObserver(friction=true, k=0.0, z_hat0=1e-5)
    p = obs.block_params(None)

    def rhs(t, x):
        w = 0.05 * math.sin(2 * math.pi * t)
        z_hat_rate = lo.lugre_observer_derivative(p, (), (x[1],), w, 0.0, 0.0)[0]
        return [true.bristle_rate(w, x[0]), z_hat_rate]

    sol = solve_ivp(rhs, (0.0, 2.0), [0.0, 1e-5], method="LSODA", rtol=1e-10, atol=1e-14,
                    dense_output=True)  # fmt: skip
    t = np.linspace(1.0, 2.0, 201)
    z, z_hat = sol.sol(t)
    w = 0.05 * np.sin(2 * np.pi * t)
    F = [true.dynamic_force(wi, zi) for wi, zi in zip(w, z, strict=True)]
    F_hat = [lo.lugre_observer_output(p, (), (zh,), wi) for wi, zh in zip(w, z_hat, strict=True)]
    # After one period the initial error 1e-5 rad (about 1.2 Fc/sigma0) is gone to the
    # integration tolerance: z_tilde decays by exp(-int sigma0 |w|/h dt), a factor below
    # exp(-sigma0 * (0.1/pi) / 0.335) = exp(-3300) per period.
    assert np.max(np.abs(z - z_hat)) < 1e-10
    assert np.max(np.abs(np.subtract(F, F_hat))) < 1e-5 * 0.285


def test_bad_parameters_are_refused_naming_the_parameter():
    with pytest.raises(ParameterError, match=r"LuGreObserver\.k"):
        LuGreObserver(friction=MODEL, k=-1.0)
    with pytest.raises(ParameterError, match="friction"):
        LuGreObserver(k=1.0)
