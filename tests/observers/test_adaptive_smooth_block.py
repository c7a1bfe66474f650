"""The chatter-free adaptive observer as a block: its functions against its equations.

``sigma = sat(w_hat/eps)``, ``w_hat' = -a sigma + K (w - w_hat) + u/J``,
``a' = -L (w - w_hat) sgn(w_hat) [|w_hat| > eps]``, ``F_hat = J a sigma``.
"""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from frictionlab.errors import ParameterError
from frictionlab.observers import SmoothAdaptiveObserver
from frictionlab.observers import adaptive_smooth as sm
from frictionlab.plant import Plant

# K = 2, L = 10, J = 0.5, eps = 0.01: p = (K, L, 1/J, J, 1/eps).
P = SmoothAdaptiveObserver(K=2.0, L=10.0, epsilon=0.01, J=0.5).block_params(Plant(J=9.0))


def test_parameter_layout_uses_the_observers_own_inertia():
    assert P == (2.0, 10.0, 2.0, 0.5, 100.0)
    plain = SmoothAdaptiveObserver(K=2.0, L=10.0, epsilon=0.01)
    assert plain.block_params(Plant(J=4.0))[2:4] == (0.25, 4.0)


def test_inside_the_layer_by_hand():
    # w_hat = 0.005: sigma = 0.5, adaptation frozen. a = 3, w = 0.02, u = 0.4.
    s, w, u = (0.005, 3.0), 0.02, 0.4
    assert sm.smooth_output(P, (), s, w) == pytest.approx(0.5 * 3.0 * 0.5, rel=1e-15)
    # e_w = 0.015: w_hat' = -3 * 0.5 + 2 * 0.015 + 0.4 * 2 = -0.67; a' = 0.
    assert sm.smooth_derivative(P, (), s, w, u, 0.0) == pytest.approx((-0.67, 0.0), rel=1e-14)


def test_outside_the_layer_it_is_the_papers_observer_on_sgn_w_hat():
    # w_hat = 0.05 > eps: sigma = 1; a = 3, w = 0.02, u = 0.4; e_w = -0.03.
    s, w, u = (0.05, 3.0), 0.02, 0.4
    assert sm.smooth_output(P, (), s, w) == 1.5  # J a
    # Paper (2), (12) with sgn(w_hat) = 1: w_hat' = -3 + 2 (-0.03) + 0.8 = -2.26,
    # a' = -10 (-0.03) (1) = 0.3.
    assert sm.smooth_derivative(P, (), s, w, u, 0.0) == pytest.approx((-2.26, 0.3), rel=1e-14)
    # Moving backwards: sigma = -1, the adaptation's sign -1: a' = -10 * 0.07 * -1 = 0.7.
    s = (-0.05, 3.0)
    assert sm.smooth_output(P, (), s, 0.02) == -1.5
    assert sm.smooth_derivative(P, (), s, 0.02, u, 0.0) == pytest.approx(
        (3.0 + 2 * 0.07 + 0.8, 0.7), rel=1e-14
    )


def test_the_switch_at_the_edges_of_the_layer():
    # sat(±1) = ±1 exactly; the adaptation starts strictly outside the layer.
    assert sm.smooth_switch(0.01, 100.0) == (1.0, 0.0)
    assert sm.smooth_switch(-0.01, 100.0) == (-1.0, 0.0)
    assert sm.smooth_switch(0.0, 100.0) == (0.0, 0.0)
    assert sm.smooth_switch(0.0100001, 100.0) == (1.0, 1.0)


@given(
    w_hat_1=st.floats(-0.05, 0.05, allow_nan=False),
    w_hat_2=st.floats(-0.05, 0.05, allow_nan=False),
    a=st.floats(0.0, 2000.0, allow_nan=False),
    w=st.floats(-1.0, 1.0, allow_nan=False),
)
def test_the_compensation_is_lipschitz_in_w_hat_and_ignores_the_measured_velocity(
    w_hat_1, w_hat_2, a, w
):
    # |F_hat(w_hat_1) - F_hat(w_hat_2)| <= J a / eps |w_hat_1 - w_hat_2|: no jump, the
    # property the chatter-free argument rests on; and F_hat does not depend on w.
    f1 = sm.smooth_output(P, (), (w_hat_1, a), w)
    f2 = sm.smooth_output(P, (), (w_hat_2, a), 0.0)
    assert abs(f1 - f2) <= 0.5 * a * 100.0 * abs(w_hat_1 - w_hat_2) * (1 + 1e-12) + 1e-15


def test_the_observer_sees_only_the_pid_torque():
    # Same sigma in the observer and in F_hat: -a sigma + u/J = u_p/J for u = u_p + F_hat,
    # so w_hat' does not depend on a (paper form's property, kept).
    u_p, w = 0.3, 0.02
    for w_hat in (0.004, 0.05, -0.2):
        rates = []
        for a in (0.0, 700.0):
            F_hat = sm.smooth_output(P, (), (w_hat, a), w)
            rates.append(sm.smooth_derivative(P, (), (w_hat, a), w, u_p + F_hat, 0.0)[0])
        assert rates[0] == pytest.approx(rates[1], rel=1e-12, abs=1e-12)


def test_estimate_and_velocity_roles():
    # The paper observer's functions serve: the states are the same (w_hat, a_c_hat).
    kernel = SmoothAdaptiveObserver.kernel
    assert kernel.function("estimate")(P, (), (0.1, 737.9), 0.0) == 737.9
    assert kernel.function("velocity")(P, (), (0.1, 737.9)) == 0.1


def test_the_compiled_functions_give_the_twins_numbers(compile_blocks):
    fns = compile_blocks(sm)
    for s in ((0.005, 3.0), (0.05, 3.0), (-0.05, 3.0)):
        assert fns["smooth_output"](P, (), s, 0.02) == sm.smooth_output(P, (), s, 0.02)
        assert fns["smooth_derivative"](P, (), s, 0.02, 0.4, 0.0) == (
            sm.smooth_derivative(P, (), s, 0.02, 0.4, 0.0)
        )
    assert fns["adaptive_estimate"](P, (), (0.1, 2.0), 0.0) == 2.0


@pytest.mark.parametrize("name", ["K", "L", "epsilon", "J"])
def test_bad_parameters_are_refused_naming_the_parameter(name):
    kwargs = {"K": 72.0, "L": 1296.0, "epsilon": 0.01, name: 0.0}
    with pytest.raises(ParameterError, match=rf"SmoothAdaptiveObserver\.{name}"):
        SmoothAdaptiveObserver(**kwargs)


def _lyapunov_rate(K, L, J, eps, a_c, w, w_hat, a_hat, u_p):
    """``(V', e_w)`` of ``V = e_w²/2 + (a_c - a_hat)²/(2L)`` on the Coulomb plant.

    The rates come from the block's own functions: the plant is ``J w' = u - J a_c
    sgn(w)`` with ``u = u_p + F_hat`` (paper (1), (6) with Fv = 0).
    """
    p = SmoothAdaptiveObserver(K=K, L=L, epsilon=eps, J=J).block_params(Plant(J=J))
    s = (w_hat, a_hat)
    u = u_p + sm.smooth_output(p, (), s, w)
    w_hat_rate, a_hat_rate = sm.smooth_derivative(p, (), s, w, u, 0.0)
    sgn_w = (w > 0) - (w < 0)
    w_rate = u / J - a_c * sgn_w
    e_w, a_tilde = w - w_hat, a_c - a_hat
    return e_w * (w_rate - w_hat_rate) + a_tilde * (-a_hat_rate) / L, e_w


_STATES = {
    "a_c": st.floats(0.0, 1000.0),
    "w": st.one_of(st.just(0.0), st.floats(-1.0, 1.0)),
    "a_hat": st.floats(-1000.0, 2000.0),
    "u_p": st.floats(-1.0, 1.0),
}


@given(w_hat=st.floats(0.0100001, 1.0), sign=st.sampled_from((-1.0, 1.0)), **_STATES)
def test_outside_the_layer_the_lyapunov_function_decreases_lag_included(
    w_hat, sign, a_c, w, a_hat, u_p
):
    # docs/chatter-free-compensation.md step 3: outside |w_hat| > eps, V' <= -K e_w²,
    # with V' = -K e_w² - 2 a_c |e_w| where w lags (opposite sign) and -a_c |e_w| at w = 0.
    K, eps = 72.0, 0.01  # the paper's K; Table 2's ws as eps
    rate, e_w = _lyapunov_rate(K, 1296.0, 3.86e-4, eps, a_c, w, sign * w_hat, a_hat, u_p)
    scale = 1e-9 * (K * e_w**2 + a_c * abs(e_w) + 1.0)
    assert rate <= -K * e_w**2 + scale
    if w * sign < 0:
        assert rate == pytest.approx(-K * e_w**2 - 2.0 * a_c * abs(e_w), rel=1e-9, abs=1e-9)


@given(w_hat=st.floats(-0.01, 0.01), **_STATES)
def test_the_lyapunov_rate_is_the_documented_formula(w_hat, a_c, w, a_hat, u_p):
    # V' = -K e_w² - a_tilde e_w (sigma - sigma_a) - a_c e_w (sgn(w) - sigma); in the
    # layer sigma = w_hat/eps and sigma_a = 0 (the adaptation frozen).
    K, L, J, eps = 72.0, 1296.0, 3.86e-4, 0.01
    rate, e_w = _lyapunov_rate(K, L, J, eps, a_c, w, w_hat, a_hat, u_p)
    sigma = w_hat / eps
    sgn_w = (w > 0) - (w < 0)
    formula = -K * e_w**2 - (a_c - a_hat) * e_w * sigma - a_c * e_w * (sgn_w - sigma)
    assert rate == pytest.approx(formula, rel=1e-9, abs=1e-9 * (abs(formula) + 1.0))


def test_inside_the_layer_the_lyapunov_function_can_grow():
    # The documented counter-example: exact estimate, w_hat = eps/2, 0 < w < w_hat:
    # V' = -K e_w² + a_c |e_w|/2 > 0 (a_c = Fc/J = 737.9 rad/s², Table 2 / the paper's J).
    K, eps, a_c = 72.0, 0.01, 737.9
    w_hat, w = 0.005, 0.002
    rate, e_w = _lyapunov_rate(K, 1296.0, 3.86e-4, eps, a_c, w, w_hat, a_c, 0.1)
    assert e_w == pytest.approx(-0.003)
    assert rate == pytest.approx(-K * e_w**2 + a_c * abs(e_w) / 2, rel=1e-9)
    assert rate > 0
