"""The discretisation's Lyapunov property and its stated limits.

On the exact discrete model the scheme gives ``V_k - V_{k-1} = -K Ts e_m²`` with
``V = ½ e_w² + ½ theta~' Gamma^-1 theta~`` and ``e_m`` the mean velocity error over the
interval, the discrete twin of (11) (docs/multi-parameter-observer.md). The limits
``K·Ts <= 2`` and ``phi'Gamma phi·Ts² <= 4`` are where a discrete error pole reaches the
imaginary axis of the z-plane (z = 0 for a real pole); both are enforced.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import frictionlab as fl
from frictionlab.observers import (
    StreamingAdaptiveObserver,
    StreamingFriedlandPark,
    StreamingMultiParameterObserver,
)
from frictionlab.observers import _streaming_kernels as kern

TS = 1e-3

TERM_SETS = [
    ("coulomb",),
    ("coulomb", "viscous", "offset"),
    ("coulomb_positive", "coulomb_negative"),
    ("coulomb_positive", "coulomb_negative", "viscous"),
    ("coulomb_positive", "viscous", "offset"),
    ("viscous", "offset"),
]


def _phi(term: str, w: float) -> float:
    return {
        "coulomb": float(np.sign(w)),
        "coulomb_positive": float(w > 0),
        "coulomb_negative": -float(w < 0),
        "viscous": w,
        "offset": 1.0,
    }[term]


@st.composite
def _cases(draw):
    terms = draw(st.sampled_from(TERM_SETS))
    m = len(terms)
    gains = st.floats(0.1, 1e5)  # bounded part <= 2e5, viscous · 2² <= 4e5: s Ts² < 4
    speed = st.one_of(st.floats(-2.0, 2.0), st.just(0.0))
    value = st.floats(-50.0, 50.0)
    return {
        "terms": terms,
        "K": draw(st.floats(0.1, 2.0 / TS)),
        "gamma": draw(st.lists(gains, min_size=m, max_size=m)),
        "theta": draw(st.lists(value, min_size=m, max_size=m)),  # true, force / J
        "theta0": draw(st.lists(value, min_size=m, max_size=m)),
        "w": draw(st.lists(speed, min_size=2, max_size=40)),
        "w_hat0": draw(speed),
        "u0": draw(value),
    }


@settings(max_examples=200, deadline=None)
@given(_cases())
def test_lyapunov_function_does_not_grow_on_the_exact_discrete_model(case):
    terms, J = case["terms"], 2.5
    theta, gamma, w = np.array(case["theta"]), np.array(case["gamma"]), case["w"]
    obs = StreamingMultiParameterObserver(
        J=J, K=case["K"], gamma=gamma, Ts=TS, terms=terms,
        theta0=[J * v for v in case["theta0"]], w_hat0=case["w_hat0"],
    )  # fmt: skip
    # The exact discrete model: w_k - w_{k-1} = Ts (-phi(w_m)'theta + u_m/J), the plant
    # equation under the observer's own rule. Any velocity sequence is such a plant for
    # the input u_m = J ((w_k - w_{k-1})/Ts + phi(w_m)'theta), u_m = (u_{k-1} + u_k)/2.
    u = [case["u0"]]
    for a, b in zip(w, w[1:], strict=False):
        w_m = 0.5 * (a + b)
        u_m = J * (
            (b - a) / TS + sum(_phi(t, w_m) * th for t, th in zip(terms, theta, strict=True))
        )
        u.append(2.0 * u_m - u[-1])

    def lyapunov(w_k):
        e_w = w_k - obs.w_hat
        e_th = theta - np.array([obs.estimates[t] for t in terms]) / J
        return 0.5 * e_w**2 + 0.5 * np.sum(e_th**2 / gamma), e_w

    obs.step(w[0], u[0])
    V, e_w = lyapunov(w[0])
    for w_k, u_k in zip(w[1:], u[1:], strict=True):
        obs.step(w_k, u_k)
        V_new, e_w_new = lyapunov(w_k)
        e_m = 0.5 * (e_w + e_w_new)
        # Round-off: u_m is rebuilt from u_k with relative error ~1e-16 of |u| <= J 4e3/Ts.
        tol = 1e-9 * (1.0 + V)
        assert V_new <= V + tol
        assert V_new - V == pytest.approx(-case["K"] * TS * e_m**2, abs=tol)
        V, e_w = V_new, e_w_new


def _error_map(K, gamma, terms, w_star, Ts=TS):
    """The scheme's one-step map of the error (e_w, theta~) at a constant velocity w*.

    With true theta = 0, u = 0 the plant stays at w*, the state map is affine with the
    fixed point (w*, 0), and the error map is its linear part, built column by column
    from the compiled update."""
    g = np.zeros(kern.N_SLOTS)
    slots = [fl.REGRESSOR_TERMS.index(t) for t in terms]
    g[slots] = gamma

    def advance(x):
        th = tuple(x[1:])
        # Plant at rest in the error's frame: true theta = 0, u = 0, w = w* constant.
        w_hat, th, _ = kern.multi_parameter_update(x[0], th, tuple(g), K, 1.0, Ts, w_star, 0.0)
        return np.array([w_hat, *th])

    base = advance(np.zeros(1 + kern.N_SLOTS))
    cols = [advance(np.eye(1 + kern.N_SLOTS)[i]) - base for i in range(1 + kern.N_SLOTS)]
    keep = [0, *[1 + s for s in slots]]
    return np.array(cols).T[np.ix_(keep, keep)]


def test_the_limits_are_where_the_discrete_poles_reach_the_imaginary_axis():
    # K·Ts = 2 with a tiny gamma: the e_w pole goes through z = 0 and then negative real.
    for KTs, sign in ((1.9, 1), (2.1, -1)):
        poles = np.linalg.eigvals(_error_map(KTs / TS, [1e-6], ("coulomb",), 0.3))
        assert np.sign(np.min(poles.real)) == sign
    # phi'Gamma phi Ts² = 4 with a small K: complex poles, real part 0 at the limit.
    for sTs2, sign in ((3.9, 1), (4.1, -1)):
        poles = np.linalg.eigvals(_error_map(1e-3, [sTs2 / TS**2], ("coulomb",), 0.3))
        assert np.sign(np.min(poles.real)) == sign
    # Unconditional stability: far beyond both limits the poles stay inside the unit disc.
    poles = np.linalg.eigvals(
        _error_map(50.0 / TS, [400.0 / TS**2, 1.0], ("coulomb", "offset"), 1.0)
    )
    assert np.max(np.abs(poles)) <= 1.0 + 1e-12


def test_k_ts_limit_is_enforced_with_the_bounds_in_the_message():
    StreamingAdaptiveObserver(J=1.0, K=2.0 / TS, L=1.0, Ts=TS)  # at the limit: accepted
    with pytest.raises(fl.ParameterError) as info:
        StreamingAdaptiveObserver(J=1.0, K=72.0, L=1296.0, Ts=0.03)
    message = str(info.value)
    # 2/72 = 0.0277778 s and 2/0.03 = 66.6667 1/s.
    assert "StreamingAdaptiveObserver.K: K·Ts = 2.16 exceeds 2" in message
    assert "Ts <= 0.0277778 s" in message and "K <= 66.6667" in message


def test_gamma_ts2_limit_is_enforced_with_the_bounds_in_the_message():
    StreamingAdaptiveObserver(J=1.0, K=1.0, L=4.0 / TS**2, Ts=TS)  # at the limit: accepted
    with pytest.raises(fl.ParameterError) as info:
        StreamingAdaptiveObserver(J=1.0, K=1.0, L=1296.0, Ts=0.06)
    # L Ts² = 1296 · 0.0036 = 4.6656; Ts <= 2/36 = 0.0555556 s; L <= 4/0.0036 = 1111.11.
    assert "StreamingAdaptiveObserver.L: L·Ts² = 4.6656 exceeds 4" in str(info.value)
    assert "Ts <= 0.0555556 s or L <= 1111.11" in str(info.value)
    # Coulomb and offset regressors are both 1 in size: their gains add up...
    with pytest.raises(fl.ParameterError, match=r"\(gamma\[coulomb\] \+ gamma\[offset\]\)·Ts²"):
        StreamingMultiParameterObserver(
            J=1.0, K=1.0, gamma=3.0 / TS**2, Ts=TS, terms=("coulomb", "offset")
        )
    # ...while the per-direction levels are never both active: the larger one counts.
    StreamingMultiParameterObserver(
        J=1.0, K=1.0, gamma=3.0 / TS**2, Ts=TS, terms=("coulomb_positive", "coulomb_negative")
    )


def test_viscous_speed_limit_is_enforced_per_sample():
    # gamma_c Ts² = 1 leaves 3 for gamma_v w² Ts²: |w| <= sqrt(3/(1e6 · 1e-6)) = 1.73205.
    obs = StreamingMultiParameterObserver(
        J=1.0, K=1.0, gamma=(1e6, 1e6), Ts=TS, terms=("coulomb", "viscous")
    )
    assert obs.speed_limit == pytest.approx(np.sqrt(3.0), rel=1e-14)
    obs.run([0.0, 1.7, -1.73], [0.0, 0.0, 0.0])
    with pytest.raises(fl.ParameterError) as info:
        obs.run([0.0, 0.5, 1.8, 0.1], np.zeros(4))
    message = str(info.value)
    # (1e6 + 1e6 · 1.8²) · 1e-6 = 4.24; Ts <= 2/sqrt(4.24e6) = 9.71286e-4 s;
    # gamma_v <= (4e6 - 1e6)/1.8² = 925926.
    assert "|w| = 1.8 at sample 2 exceeds the speed limit 1.73205" in message
    assert "= 4.24 > 4" in message and "Ts <= 0.000971286 s" in message and "925926" in message
    with pytest.raises(fl.ParameterError, match="exceeds the speed limit"):
        obs.step(-2.0, 0.0)


def test_friedland_park_limits():
    StreamingFriedlandPark(J=1.0, k=2.0 / TS, mu=1.0, Ts=TS)  # at the limit
    with pytest.raises(fl.ParameterError, match=r"StreamingFriedlandPark\.k: k·Ts = 3 exceeds 2"):
        StreamingFriedlandPark(J=1.0, k=3.0 / TS, mu=1.0, Ts=TS)
    # mu = 2: G = 2 k |w| <= 2/Ts gives |w| <= 1/(k Ts) = 10 for k = 100.
    obs = StreamingFriedlandPark(J=1.0, k=100.0, mu=2.0, Ts=TS)
    assert obs.speed_limit == pytest.approx(10.0, rel=1e-14)
    with pytest.raises(fl.ParameterError, match="at sample 1 exceeds the speed limit 10"):
        obs.run([1.0, 11.0], [0.0, 0.0])
