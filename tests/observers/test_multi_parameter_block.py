"""The multi-parameter observer as a closed-loop block: its functions against its equations.

``w_hat' = -phi(w)'theta + K (w - w_hat) + u/J``, ``theta' = -Gamma phi(w) (w - w_hat)``,
``F_hat = J phi(w)'theta`` (docs/multi-parameter-observer.md, section 2).
"""

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from frictionlab.errors import ParameterError
from frictionlab.observers import MultiParameterObserver, _streaming_kernels, regressor
from frictionlab.observers import multi_parameter as mp
from frictionlab.plant import Plant

# Parameters (K, 1/J, J, gamma in slot order; a named tuple since issue 16) for K = 2,
# J = 0.5 and the terms coulomb (gain 10), viscous (4) and offset (3); the per-direction
# slots are absent (gain 0).
P = mp.MultiParameterParams(2.0, 2.0, 0.5, 10.0, 0.0, 0.0, 4.0, 3.0)
# w_hat = 0.5; theta: coulomb 1.0, viscous 0.2, offset -0.3 (force / J).
S = (0.5, 1.0, 0.0, 0.0, 0.2, -0.3)


def test_the_regressor_is_one_definition_for_the_streaming_kernels_and_the_block():
    # The streaming kernels compile the block functions themselves, not a copy.
    assert _streaming_kernels._regressors.py_func is regressor.regressors
    assert _streaming_kernels._regressor_friction.py_func is regressor.regressor_friction
    assert mp.regressors is regressor.regressors


@pytest.mark.parametrize(
    ("w", "expected"),
    [(0.3, (1.0, 1.0, 0.0)), (-2.0, (-1.0, 0.0, -1.0)), (0.0, (0.0, 0.0, 0.0))],
)
def test_regressors_against_the_table_of_terms(w, expected):
    # docs/multi-parameter-observer.md, section 1: sgn(w), [w > 0], -[w < 0]; sgn(0) = 0.
    assert regressor.regressors(w) == expected


def test_output_and_derivative_moving_forward_by_hand():
    w, u = 1.5, 0.4
    # phi = (1, 1, 0, 1.5, 1): phi'theta = 1.0 + 0.2 * 1.5 - 0.3 = 1.0; F_hat = J * 1.0.
    assert mp.multi_parameter_output(P, (), S, w) == pytest.approx(0.5, rel=1e-15)
    # e_w = 1.5 - 0.5 = 1; w_hat' = -1.0 + 2 * 1 + 0.4 * 2 = 1.8;
    # theta' = -(10 * 1 * 1, 0, 0, 4 * 1.5 * 1, 3 * 1) = (-10, 0, 0, -6, -3).
    d = mp.multi_parameter_derivative(P, (), S, w, u, 0.0)
    assert d == pytest.approx((1.8, -10.0, 0.0, 0.0, -6.0, -3.0), rel=1e-15)


def test_output_and_derivative_moving_backward_by_hand():
    w, u = -2.0, 0.4
    # phi = (-1, 0, -1, -2, 1): phi'theta = -1.0 - 0.4 - 0.3 = -1.7; F_hat = -0.85.
    assert mp.multi_parameter_output(P, (), S, w) == pytest.approx(-0.85, rel=1e-15)
    # e_w = -2.5; w_hat' = 1.7 - 5 + 0.8 = -2.5;
    # theta' = -(10 (-1)(-2.5), 0, 0, 4 (-2)(-2.5), 3 (-2.5)) = (-25, 0, 0, -20, 7.5).
    d = mp.multi_parameter_derivative(P, (), S, w, u, 0.0)
    assert d == pytest.approx((-2.5, -25.0, 0.0, 0.0, -20.0, 7.5), rel=1e-15)


def test_at_rest_only_the_offset_acts():
    # phi(0) = (0, 0, 0, 0, 1): F_hat = J * offset = 0.5 * -0.3; e_w = -0.5.
    assert mp.multi_parameter_output(P, (), S, 0.0) == pytest.approx(-0.15, rel=1e-15)
    d = mp.multi_parameter_derivative(P, (), S, 0.0, 0.0, 0.0)
    # w_hat' = 0.3 + 2 (-0.5) = -0.7; only the offset adapts: -3 * (-0.5) = 1.5.
    assert d == pytest.approx((-0.7, 0.0, 0.0, 0.0, 0.0, 1.5), rel=1e-15)


def test_per_direction_levels_each_act_in_their_direction():
    # Slots: coulomb_positive 2.0, coulomb_negative 3.0 (force / J), gains 5 and 7.
    p = mp.MultiParameterParams(1.0, 1.0, 1.0, 0.0, 5.0, 7.0, 0.0, 0.0)
    s = (0.0, 0.0, 2.0, 3.0, 0.0, 0.0)
    # Forward: F_hat = +2 (the positive level); backward: -3 (friction -Fc⁻).
    assert mp.multi_parameter_output(p, (), s, 0.1) == 2.0
    assert mp.multi_parameter_output(p, (), s, -0.1) == -3.0
    # Backward with e_w = -0.1: only coulomb_negative adapts, -7 * (-1) * (-0.1) = -0.7.
    d = mp.multi_parameter_derivative(p, (), s, -0.1, 0.0, 0.0)
    assert d[2] == 0.0 and d[3] == pytest.approx(-0.7, rel=1e-15)
    # The symmetric Coulomb estimate is the mean of the two levels: (2 + 3)/2.
    assert mp.multi_parameter_estimate(p, (), s, 0.1) == 2.5


def test_estimate_and_velocity_roles():
    assert mp.multi_parameter_estimate(P, (), S, 1.0) == 1.0  # theta_coulomb
    assert mp.multi_parameter_velocity(P, (), S) == 0.5


def test_the_single_coulomb_term_is_the_papers_observer():
    # Paper (2), (12), (3): w_hat' = -a sgn(w) + K e_w + u/J, a' = -L e_w sgn(w),
    # F_hat = J a sgn(w); K = 72, L = 1296, J = 3.8623e-4 (Table 2), a = 500, w_hat = 0.1.
    J, K, L, a, w_hat, w, u = 3.8623e-4, 72.0, 1296.0, 500.0, 0.1, -0.3, 0.05
    obs = MultiParameterObserver(terms=("coulomb",), K=K, gamma=(L,), theta0=(J * a,))
    plant = Plant(J=J)
    p, s = obs.block_params(plant), obs.block_initial(plant)
    s = (w_hat, *s[1:])
    d = mp.multi_parameter_derivative(p, (), s, w, u, 0.0)
    e_w = w - w_hat
    assert d[0] == pytest.approx(a + K * e_w + u / J, rel=1e-14)
    assert d[1] == pytest.approx(-L * e_w * -1.0, rel=1e-14)
    assert d[2:] == (0.0, 0.0, 0.0, 0.0)
    assert mp.multi_parameter_output(p, (), s, w) == pytest.approx(-J * a, rel=1e-14)


def test_the_compiled_functions_give_the_twins_numbers(compile_blocks):
    fns = compile_blocks(mp)
    for w in (1.5, -2.0, 0.0):
        assert fns["multi_parameter_output"](P, (), S, w) == mp.multi_parameter_output(
            P, (), S, w
        )
        assert fns["multi_parameter_derivative"](P, (), S, w, 0.4, 0.0) == (
            mp.multi_parameter_derivative(P, (), S, w, 0.4, 0.0)
        )
    assert fns["multi_parameter_estimate"](P, (), S, 1.0) == 1.0
    assert fns["multi_parameter_velocity"](P, (), S) == 0.5


def test_block_layout_places_each_term_in_its_slot():
    obs = MultiParameterObserver(
        terms=("viscous", "coulomb_negative"), K=3.0, gamma=(4.0, 5.0), theta0=(0.2, 0.6),
        w_hat0=0.1, J=2.0,
    )  # fmt: skip
    # Slots: coulomb, coulomb_positive, coulomb_negative, viscous, offset.
    assert obs.block_params(Plant(J=9.0)) == (3.0, 0.5, 2.0, 0.0, 0.0, 5.0, 4.0, 0.0)
    # theta0 / J with the observer's own J = 2.
    assert obs.block_initial(Plant(J=9.0)) == (0.1, 0.0, 0.0, 0.3, 0.1, 0.0)
    names = [s.name for s in obs.block_states()]
    assert names == [
        "w_hat", "theta_coulomb", "theta_coulomb_positive", "theta_coulomb_negative",
        "theta_viscous", "theta_offset",
    ]  # fmt: skip
    assert len(obs.block_initial(Plant(J=1.0))) == len(names)
    # J = None: the plant's inertia.
    plain = MultiParameterObserver(terms=("coulomb",), K=1.0, gamma=(1.0,))
    assert plain.block_params(Plant(J=4.0))[1:3] == (0.25, 4.0)
    assert all(math.isfinite(v) for v in plain.block_params(Plant(J=4.0)))


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        (dict(terms=("coulomb", "coulomb_positive"), K=1.0, gamma=(1.0, 1.0)), "terms"),
        (dict(terms=("coulomb", "coulomb"), K=1.0, gamma=(1.0, 1.0)), "terms"),
        (dict(terms=("stiction",), K=1.0, gamma=(1.0,)), "allowed, each once: coulomb"),
        (
            dict(
                terms=("coulomb_positive", "coulomb_negative", "offset"),
                K=1.0,
                gamma=(1.0, 1.0, 1.0),
            ),
            "offset",
        ),
        (dict(K=0.0, gamma=(1.0, 1.0, 1.0)), "MultiParameterObserver.K"),
        (dict(K=1.0, gamma=(1.0, -1.0, 1.0)), "gamma: every gain must be > 0"),
        (dict(K=1.0, gamma=(1.0,)), "gamma: needs one value per term"),
        (dict(K=1.0, gamma=(1.0, 1.0, 1.0), theta0=(0.0,)), "theta0: needs one value"),
        (dict(K=1.0, gamma=(1.0, 1.0, 1.0), J=0.0), "MultiParameterObserver.J"),
    ],
)
def test_bad_parameters_are_refused_naming_the_parameter(kwargs, fragment):
    with pytest.raises(ParameterError, match=fragment):
        MultiParameterObserver(**kwargs)


def _w(t):
    return 0.5 * math.sin(math.pi * t) + 0.2 * math.sin(2 * math.pi * 1.7 * t)


def _w_dot(t):
    return 0.5 * math.pi * math.cos(math.pi * t) + 0.68 * math.pi * math.cos(3.4 * math.pi * t)


@pytest.mark.parametrize(
    ("terms", "friction", "true"),
    [
        # Per-direction levels Fc⁺ = 2, Fc⁻ = 3 (friction -3 backwards) and Fv = 0.5.
        (
            ("coulomb_positive", "coulomb_negative", "viscous"),
            lambda w: (2.0 if w > 0 else -3.0 if w < 0 else 0.0) + 0.5 * w,
            {"coulomb_positive": 2.0, "coulomb_negative": 3.0, "viscous": 0.5},
        ),
        # Symmetric Fc = 2, Fv = 0.5 and an offset 0.4.
        (
            ("coulomb", "viscous", "offset"),
            lambda w: 2.0 * np.sign(w) + 0.5 * w + 0.4,
            {"coulomb": 2.0, "viscous": 0.5, "offset": 0.4},
        ),
    ],
)
def test_the_block_recovers_every_term_on_a_plant_of_its_model(terms, friction, true):
    # J = 1; the velocity w(t) moves both ways at two frequencies (range of speeds for the
    # viscous term) and u(t) = J w' + F(w) is the plant's input (inverse dynamics), so
    # (w, u) is exactly what the plant would produce. Gains by docs section 4 with
    # wn = 10, zeta = 1: K = 20, Gamma = 100 / mean(phi²) (per-direction 0.5 of the
    # time: 200; viscous mean(w²) = 0.5²/2 + 0.2²/2 = 0.145).
    gain = {"coulomb": 100.0, "coulomb_positive": 200.0, "coulomb_negative": 200.0,
            "viscous": 100.0 / 0.145, "offset": 100.0}  # fmt: skip
    obs = MultiParameterObserver(terms=terms, K=20.0, gamma=tuple(gain[t] for t in terms))
    plant = Plant(J=1.0)
    p = obs.block_params(plant)

    def rhs(t, s):
        w = _w(t)
        return mp.multi_parameter_derivative(p, (), tuple(s), w, _w_dot(t) + friction(w), 0.0)

    sol = solve_ivp(rhs, (0.0, 60.0), obs.block_initial(plant), rtol=1e-8, atol=1e-10,
                    max_step=0.01)  # fmt: skip
    final = dict(zip([s.name for s in obs.block_states()], sol.y[:, -1], strict=True))
    # Measured 1e-6 relative at 60 s (the slowest averaged rate of docs section 4 is
    # about 0.3 1/s here); 1e-4 leaves room for the integrator.
    for term, value in true.items():
        assert final[f"theta_{term}"] == pytest.approx(value, rel=1e-4)
    absent = set(regressor.REGRESSOR_TERMS) - set(terms)
    assert all(final[f"theta_{term}"] == 0.0 for term in absent)
