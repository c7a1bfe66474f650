"""Contract of the streaming observers: step() against run(), save/restore, refusals."""

from __future__ import annotations

import json

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.observers import (
    REGRESSOR_TERMS,
    ObserverState,
    StreamingAdaptiveObserver,
    StreamingFriedlandPark,
    StreamingMultiParameterObserver,
)

TS = 1e-3  # a 1 kHz log, the EMPS record's rate


def _signals(n: int = 3000, seed: int = 1) -> tuple[np.ndarray, np.ndarray]:
    """A velocity that moves both ways and a noisy input: nothing special about it."""
    rng = np.random.default_rng(seed)
    t = np.arange(n) * TS
    w = 0.2 * np.sin(2 * np.pi * 0.7 * t) + 0.05 * np.sin(2 * np.pi * 3.1 * t)
    u = 30 * np.sign(w) + 150 * w + rng.normal(0.0, 5.0, n)
    return w, u


def _observers():
    # Gains of the paper's design (K = 72, L = 1296) and, for the viscous term, scaled by
    # a typical speed 0.1 so that gamma·phi² is the same 1296 (the gain guidance).
    return [
        StreamingMultiParameterObserver(
            J=95.1089,
            K=72.0,
            gamma=(1296.0, 1296.0 / 0.1**2, 1296.0),
            Ts=TS,
            terms=("coulomb", "viscous", "offset"),
            theta0=(1.0, 2.0, -0.5),
            w_hat0=0.01,
        ),  # fmt: skip
        StreamingMultiParameterObserver(
            J=2.0, K=50.0, gamma=900.0, Ts=TS, terms=("coulomb_positive", "coulomb_negative")
        ),
        StreamingAdaptiveObserver(J=95.1089, K=72.0, L=1296.0, Ts=TS, a_c_hat0=0.1),
        StreamingFriedlandPark(J=95.1089, k=36.0, mu=1.0, Ts=TS, a_c_hat0=0.1),
        StreamingFriedlandPark(J=1.0, k=20.0, mu=1.5, Ts=TS),
    ]


@pytest.mark.parametrize("obs", _observers(), ids=lambda o: o.observer)
def test_step_and_run_give_identical_numbers(obs):
    w, u = _signals()
    trace = obs.run(w, u)
    final = obs.state
    obs.reset()
    stepped = np.array([obs.step(a, b) for a, b in zip(w, u, strict=True)])
    assert np.array_equal(stepped, trace.F_hat)  # bit for bit, not approximately
    assert obs.state == final
    for name, series in trace.parameters.items():
        assert series[-1] == obs.estimates[name]
    assert set(trace.parameters) == set(obs.parameter_names)


@pytest.mark.parametrize("obs", _observers(), ids=lambda o: o.observer)
def test_save_restore_reproduces_the_output_bit_for_bit(obs):
    w, u = _signals()
    obs.run(w[:1000], u[:1000])
    saved = obs.state
    first = obs.run(w[1000:], u[1000:]).F_hat
    # Restore from a JSON round trip of the snapshot, and continue step by step.
    obs.state = ObserverState.from_dict(json.loads(json.dumps(saved.to_dict())))
    again = np.array([obs.step(a, b) for a, b in zip(w[1000:], u[1000:], strict=True)])
    assert np.array_equal(first, again)
    obs.state = saved
    assert np.array_equal(obs.run(w[1000:], u[1000:]).F_hat, first)


def test_run_continues_from_the_current_state():
    w, u = _signals()
    whole = _observers()[0].run(w, u).F_hat
    obs = _observers()[0]
    parts = np.concatenate([obs.run(w[:1234], u[:1234]).F_hat, obs.run(w[1234:], u[1234:]).F_hat])
    assert np.array_equal(whole, parts)


def test_state_is_an_immutable_copy():
    obs = _observers()[2]
    s = obs.state
    with pytest.raises(ValueError):
        s.values[3] = 1.0
    obs.step(0.1, 1.0)
    obs.step(0.2, 1.0)
    assert s.values[2] == 0.0  # the snapshot did not follow the observer
    assert obs.state != s


def test_adaptive_is_the_multi_parameter_observer_with_one_coulomb_term():
    w, u = _signals()
    J, K, L = 3.8623e-4, 72.0, 1296.0  # the paper's plant and gains (Table 2, (62)-(63))
    paper = StreamingAdaptiveObserver(J=J, K=K, L=L, Ts=TS, a_c_hat0=0.0)
    multi = StreamingMultiParameterObserver(J=J, K=K, gamma=L, Ts=TS, terms=("coulomb",))
    a, b = paper.run(w * 100, u * 1e-3), multi.run(w * 100, u * 1e-3)
    assert np.array_equal(a.F_hat, b.F_hat)
    assert paper.a_c_hat == multi.state.values[-1]
    assert paper.estimates["coulomb"] == J * paper.a_c_hat


def test_first_sample_returns_the_initial_estimate():
    obs = StreamingMultiParameterObserver(
        J=2.0, K=72.0, gamma=100.0, Ts=TS, terms=("coulomb", "viscous", "offset"),
        theta0=(3.0, 4.0, 0.5),
    )  # fmt: skip
    # F_hat = Fc sgn(w) + Fv w + offset at the initial estimates, w = -0.5: -3 - 2 + 0.5.
    assert obs.step(-0.5, 10.0) == pytest.approx(-4.5, rel=1e-15)
    assert obs.estimates == pytest.approx({"coulomb": 3.0, "viscous": 4.0, "offset": 0.5})


@pytest.mark.parametrize(
    ("terms", "what"),
    [
        (("coulomb", "coulomb_positive"), "cannot be combined"),
        (("coulomb", "coulomb_negative", "offset"), "cannot be combined"),
        (("coulomb_positive", "coulomb_negative", "offset"), "offset cannot be combined"),
        (("viscous", "viscous"), "empty or repeated"),
        ((), "empty or repeated"),
        (("stribeck",), "unknown stribeck"),
    ],
)
def test_invalid_term_combinations_are_refused(terms, what):
    with pytest.raises(fl.ParameterError) as info:
        StreamingMultiParameterObserver(J=1.0, K=72.0, gamma=1.0, Ts=TS, terms=terms)
    message = str(info.value)
    assert "StreamingMultiParameterObserver.terms" in message and what in message
    assert ", ".join(REGRESSOR_TERMS) in message


def test_bad_values_name_the_argument():
    cases = [
        (lambda: StreamingAdaptiveObserver(J=1.0, K=-1.0, L=1.0, Ts=TS), ".K:"),
        (lambda: StreamingAdaptiveObserver(J=1.0, K=1.0, L=0.0, Ts=TS), ".L:"),
        (lambda: StreamingAdaptiveObserver(J=0.0, K=1.0, L=1.0, Ts=TS), ".J:"),
        (lambda: StreamingAdaptiveObserver(J=1.0, K=1.0, L=1.0, Ts=float("nan")), ".Ts:"),
        (lambda: StreamingFriedlandPark(J=1.0, k=1.0, mu=0.5, Ts=TS), ".mu:"),
        (
            lambda: StreamingMultiParameterObserver(
                J=1.0, K=1.0, gamma=(1.0, 2.0), Ts=TS, terms=("coulomb",)
            ),
            ".gamma:",
        ),
    ]
    for build, where in cases:
        with pytest.raises(fl.ParameterError, match=where.replace(".", r"\.")):
            build()


def test_non_finite_samples_are_refused_and_leave_the_state_alone():
    obs = _observers()[0]
    w, u = _signals()
    obs.run(w[:10], u[:10])
    before = obs.state
    w_bad = w.copy()
    w_bad[7] = np.nan
    with pytest.raises(fl.ParameterError, match="w: must be finite at sample 7"):
        obs.run(w_bad, u)
    assert obs.state == before
    with pytest.raises(fl.ParameterError, match="u: must be finite"):
        obs.step(0.1, np.inf)
    assert obs.state == before


def test_restoring_a_state_of_another_observer_is_refused():
    multi, paper = _observers()[0], _observers()[2]
    with pytest.raises(fl.ParameterError, match="state: belongs to a adaptive observer"):
        multi.state = paper.state
    with pytest.raises(fl.ParameterError, match="ObserverState: needs exactly the keys"):
        ObserverState.from_dict({"observer": "adaptive", "values": [0.0]})
    with pytest.raises(fl.ParameterError, match="ObserverState.values: must be"):
        ObserverState.from_dict({"observer": "adaptive", "names": ["w_prev"], "values": ["0"]})
    with pytest.raises(fl.ParameterError, match="ObserverState.names: must be a list"):
        ObserverState.from_dict({"observer": "adaptive", "names": "w_prev", "values": [0.0]})
    with pytest.raises(fl.ParameterError, match="ObserverState.values: must be 2 finite"):
        ObserverState.from_dict({"observer": "adaptive", "names": ["a", "b"], "values": [0.0]})


def test_another_kernel_can_call_the_per_sample_step():
    # The sampled closed loop (issue 8) will call the step from its own compiled loop.
    from numba import njit

    from frictionlab.observers import _streaming_kernels as kern

    @njit
    def loop(state, gamma, K, J, Ts, w, u, out):
        for k in range(w.shape[0]):
            out[k] = kern.multi_parameter_step(state, gamma, K, J, 1.0 / J, Ts, w[k], u[k])

    obs = _observers()[0]
    w, u = _signals()
    state, out = obs._state.copy(), np.empty_like(w)  # the initial state
    loop(state, obs._gamma, obs._K, obs._J, obs._Ts, w, u, out)
    assert np.array_equal(out, obs.run(w, u).F_hat)
    assert np.array_equal(state, obs._state)


@pytest.mark.parametrize("obs", _observers()[2:4], ids=lambda o: o.observer)
def test_strings_and_booleans_are_refused_not_converted(obs):
    for w, u in (("0.1", 1.0), (0.1, True), (None, 1.0)):
        with pytest.raises(fl.ParameterError, match="must be a number"):
            obs.step(w, u)
    with pytest.raises(fl.ParameterError, match="w: must be numbers"):
        obs.run(["0.1", "0.2"], [1.0, 1.0])
    with pytest.raises(fl.ParameterError, match="u: must be numbers"):
        obs.run([0.1, 0.2], [True, False])
    obs.reset()  # numbers of any kind are taken
    obs.step(0.2, 1.0)
    first = obs.step(np.float32(0.5), 3)
    obs.reset()
    obs.step(0.2, 1.0)
    assert obs.step(0.5, 3.0) == first  # 0.5 is exact in float32


@pytest.mark.parametrize(
    "make",
    [lambda: StreamingMultiParameterObserver(J=0.05, K=72.0, gamma=(25.0, 3000.0, 25.0), Ts=1e-3),
     lambda: StreamingFriedlandPark(J=0.05, k=9.0, mu=3.0, Ts=1e-3)],
    ids=["multi-parameter", "friedland-park"],
)  # fmt: skip
@pytest.mark.parametrize("w", [1e308, -1e200])
def test_a_speed_whose_gain_overflows_is_refused_in_words(make, w):
    # Issue 20: |w|² (and |w|^(mu-1)) raised OverflowError while the message was composed.
    observer = make()
    with pytest.raises(fl.ParameterError, match=r"exceeds the speed limit .* overflows a float"):
        observer.step(w, 1e308)
