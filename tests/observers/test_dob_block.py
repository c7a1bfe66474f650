"""The disturbance observer as a block: ``d_hat = Q(s) [u - J s w]`` realised with states."""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from frictionlab.errors import ParameterError
from frictionlab.observers import DisturbanceObserver, dob
from frictionlab.plant import Plant


def _linear_system(obs, plant):
    """``(A, B, C, D)`` of the block with inputs ``(u, w)``, read off its functions (the
    block is linear, so unit vectors give the columns)."""
    p = obs.block_params(plant)
    A = np.array(
        [dob.dob_derivative(p, (), tuple(col), 0.0, 0.0, 0.0) for col in np.eye(2)]
    ).T
    B = np.array(
        [dob.dob_derivative(p, (), (0.0, 0.0), 0.0, 1.0, 0.0),
         dob.dob_derivative(p, (), (0.0, 0.0), 1.0, 0.0, 0.0)]
    ).T  # fmt: skip
    C = np.array([dob.dob_output(p, (), (1.0, 0.0), 0.0), dob.dob_output(p, (), (0.0, 1.0), 0.0)])
    D = np.array([0.0, dob.dob_output(p, (), (0.0, 0.0), 1.0)])
    return A, B, C, D


def test_order_1_functions_by_hand():
    # wq = 10 rad/s, J = 2: p = (a1, a0, cu, cw, b0, D) = (10, 0, 10, J wq² = 200, 0, -J wq).
    p = DisturbanceObserver(bandwidth=10.0, order=1).block_params(Plant(J=2.0))
    assert p == (10.0, 0.0, 10.0, 200.0, 0.0, -20.0)
    # q1 = 3, w = 0.5, u = 1: q1' = -10 * 3 + 10 * 1 + 200 * 0.5 = 80; q2' = 0.
    assert dob.dob_derivative(p, (), (3.0, 0.0), 0.5, 1.0, 0.0) == (80.0, 0.0)
    # d_hat = q1 - J wq w = 3 - 20 * 0.5 = -7.
    assert dob.dob_output(p, (), (3.0, 0.0), 0.5) == -7.0


def test_order_2_functions_by_hand():
    # wq = 10, zeta = 0.5, J = 2: (2 zeta wq, wq², 0, -J wq², wq², 0) = (10, 100, 0, -200, 100, 0).
    p = DisturbanceObserver(bandwidth=10.0, order=2, zeta=0.5).block_params(Plant(J=2.0))
    assert p == (10.0, 100.0, 0.0, -200.0, 100.0, 0.0)
    # q = (3, 4), w = 0.5, u = 1: q1' = -30 + 4 - 100 = -126; q2' = -300 + 100 = -200.
    assert dob.dob_derivative(p, (), (3.0, 4.0), 0.5, 1.0, 0.0) == (-126.0, -200.0)
    assert dob.dob_output(p, (), (3.0, 4.0), 0.5) == 3.0


@pytest.mark.parametrize(("order", "zeta"), [(1, 0.7), (2, 0.7071067811865476), (2, 1.3)])
def test_the_realisation_is_q_times_u_minus_J_s_w(order, zeta):
    # Frequency response C (jw I - A)^-1 B + D against Q(jw) [1, -J jw] (the defining
    # formula; Q = wq/(s + wq) or wq²/(s² + 2 zeta wq s + wq²)). Not at omega = 0 itself:
    # order 1's unused q2 is a mode at 0 (uncontrolled, unobserved), so jwI - A is singular
    # there; 1e-3 rad/s checks the DC gain Q(0) = 1.
    J, wq = 0.3, 40.0
    obs = DisturbanceObserver(bandwidth=wq, order=order, zeta=zeta)
    A, B, C, D = _linear_system(obs, Plant(J=J))
    for omega in (1e-3, 3.0, 40.0, 900.0):
        s = 1j * omega
        G = C @ np.linalg.solve(s * np.eye(2) - A, B) + D
        Q = wq / (s + wq) if order == 1 else wq**2 / (s * s + 2 * zeta * wq * s + wq**2)
        assert G == pytest.approx(np.array([Q, -J * s * Q]), rel=1e-12, abs=1e-12)


def test_order_1_leaves_the_second_state_at_zero():
    p = DisturbanceObserver(bandwidth=50.0, order=1).block_params(Plant(J=1.0))
    for u, w in ((1.0, 2.0), (-3.0, 0.5)):
        assert dob.dob_derivative(p, (), (0.7, 0.0), w, u, 0.0)[1] == 0.0


@pytest.mark.parametrize("order", [1, 2])
def test_initial_state_gives_no_disturbance_at_the_plants_speed(order):
    obs = DisturbanceObserver(bandwidth=25.0, order=order)
    plant = Plant(J=0.2, w0=1.5)
    p, s0 = obs.block_params(plant), obs.block_initial(plant)
    assert dob.dob_output(p, (), s0, 1.5) == pytest.approx(0.0, abs=1e-15)
    # ... and, at u = 0, d_hat' = q1' = 0 (no start-up kick from w0).
    assert dob.dob_derivative(p, (), s0, 1.5, 0.0, 0.0)[0] == pytest.approx(0.0, abs=1e-12)


@pytest.mark.parametrize("order", [1, 2])
def test_recovers_a_constant_disturbance_and_viscous_friction(order):
    # Plant J w' = u - F with F = 0.4 + 0.05 w (constant offset and viscous friction),
    # open-loop input u = 0.6 + 0.3 sin(3 t). d_hat = Q[F] exactly (u - J w' = F), so
    # after the filter's transient F - d_hat is the filter's lag error, about tau F'
    # with tau = 1/wq (order 1) or 2 zeta/wq (order 2) and |F'| <= 0.05 |w'|.
    J, wq = 0.01, 200.0
    obs = DisturbanceObserver(bandwidth=wq, order=order)
    plant = Plant(J=J)
    p = obs.block_params(plant)

    def u_of(t):
        return 0.6 + 0.3 * math.sin(3.0 * t)

    def rhs(t, x):
        w, q = x[0], (x[1], x[2])
        F = 0.4 + 0.05 * w
        return [(u_of(t) - F) / J, *dob.dob_derivative(p, (), q, w, u_of(t), 0.0)]

    sol = solve_ivp(rhs, (0.0, 3.0), [0.0, *obs.block_initial(plant)], method="LSODA",
                    rtol=1e-11, atol=1e-12, dense_output=True)  # fmt: skip
    t = np.linspace(1.0, 3.0, 401)
    x = sol.sol(t)
    F = 0.4 + 0.05 * x[0]
    d_hat = np.array([dob.dob_output(p, (), (a, b), w) for w, a, b in x.T])
    w_dot = np.array([rhs(ti, xi)[0] for ti, xi in zip(t, x.T, strict=True)])
    tau = 1.0 / wq if order == 1 else 2 * obs.zeta / wq
    bound = 1.2 * tau * 0.05 * np.max(np.abs(w_dot)) + 1e-9  # 20 % above the lag estimate
    assert np.max(np.abs(F - d_hat)) < bound
    # The constant part is recovered: the mean error is far below the 0.4 N·m offset.
    assert abs(np.mean(F - d_hat)) < 1e-3 * 0.4


def test_bad_parameters_are_refused_naming_the_parameter():
    with pytest.raises(ParameterError, match=r"DisturbanceObserver\.bandwidth"):
        DisturbanceObserver(bandwidth=0.0)
    with pytest.raises(ParameterError, match=r"DisturbanceObserver\.order"):
        DisturbanceObserver(bandwidth=1.0, order=3)
    with pytest.raises(ParameterError, match=r"DisturbanceObserver\.zeta"):
        DisturbanceObserver(bandwidth=1.0, zeta=-1.0)
    with pytest.raises(ParameterError, match=r"DisturbanceObserver\.J"):
        DisturbanceObserver(bandwidth=1.0, J=-2.0)


def test_the_compiled_functions_give_the_twins_numbers(compile_blocks):
    fns = compile_blocks(dob)
    p = DisturbanceObserver(bandwidth=10.0, order=2, zeta=0.5).block_params(Plant(J=2.0))
    assert fns["dob_derivative"](p, (), (3.0, 4.0), 0.5, 1.0, 0.0) == (-126.0, -200.0)
    assert fns["dob_output"](p, (), (3.0, 4.0), 0.5) == 3.0
    # No estimate and no velocity estimate: the roles are absent, not NaN stubs.
    assert set(fns) == {"dob_output", "dob_derivative"}
    assert DisturbanceObserver.kernel.roles == {"output", "derivative"}
