"""The streaming observers against the continuous-time equations and against plants.

* Order: as ``Ts -> 0`` the discrete observers approach the continuous observer (solved
  by scipy's DOP853 at tolerance 1e-12 on the same continuous signals) with slope 2 in
  log(error) against log(Ts), the order of the implicit midpoint rule.
* Plants simulated here with ``solve_ivp`` (events at ``w = 0``, moving both ways): the
  multi-parameter observer finds Fc, Fv and the offset, the paper's observer Fc/J, and
  Friedland–Park's error follows (59).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from frictionlab.observers import (
    StreamingAdaptiveObserver,
    StreamingFriedlandPark,
    StreamingMultiParameterObserver,
)

# Sample times 10, 5, 2.5, 1.25 ms: each divides 0.5 s, so the zero crossings of the
# switching signal below (every 0.5 s) fall on sample boundaries for all of them.
SAMPLE_TIMES = (1 / 100, 1 / 200, 1 / 400, 1 / 800)


def _slope(errors: list[float]) -> float:
    return float(np.polyfit(np.log(SAMPLE_TIMES), np.log(errors), 1)[0])


def _regressor(terms, w):
    table = {
        "coulomb": np.sign(w),
        "coulomb_positive": float(w > 0),
        "coulomb_negative": -float(w < 0),
        "viscous": w,
        "offset": 1.0,
    }
    return np.array([table[t] for t in terms])


def _continuous_multi(terms, J, K, gamma, x0, w_of, u_of, segments, t_eval):
    """The continuous observer ``w_hat' = -phi'theta + K e + u/J``, ``theta' = -Gamma phi e``
    solved segment by segment (the sign is constant inside each), DOP853 at 1e-12."""
    gamma = np.asarray(gamma, dtype=float)
    x, out = np.asarray(x0, dtype=float), []
    for a, b, sign in segments:

        def rhs(t, y, sign=sign):
            w = w_of(t)
            p = _regressor(terms, sign * abs(w))
            e = w - y[0]
            return np.concatenate([[-p @ y[1:] + K * e + u_of(t) / J], -gamma * p * e])

        inside = t_eval[(t_eval >= a) & (t_eval < b)] if b < t_eval[-1] else t_eval[t_eval >= a]
        sol = solve_ivp(rhs, (a, b), x, method="DOP853", rtol=1e-12, atol=1e-12, dense_output=True)
        out.append(sol.sol(inside))
        x = sol.y[:, -1]
    return np.concatenate(out, axis=1)


def _discrete_errors(make, terms, J, x0, w_of, u_of, segments, T):
    errors = []
    for Ts in SAMPLE_TIMES:
        t = np.arange(round(T / Ts) + 1) * Ts
        ref = _continuous_multi(terms, J, *make(Ts, reference=True), x0, w_of, u_of, segments, t)
        obs = make(Ts)
        trace = obs.run(w_of(t), u_of(t))
        got = [trace.w_hat] + [trace.parameters[name] / J for name in obs.parameter_names]
        errors.append(max(np.max(np.abs(g - r)) for g, r in zip(got, ref, strict=True)))
    return errors


def test_multi_parameter_is_second_order_on_a_smooth_signal():
    # w > 0 throughout, so the regressor is smooth; gains of the paper's design with the
    # viscous gain scaled by the typical speed 0.3 (gain guidance).
    J, K, gamma = 2.0, 72.0, (1296.0, 1296.0 / 0.3**2, 1296.0)
    terms = ("coulomb", "viscous", "offset")
    x0 = (0.1, 0.5, 1.0, -0.2)  # w_hat0, theta0 / J

    def make(Ts, reference=False):
        if reference:
            return K, gamma
        return StreamingMultiParameterObserver(
            J=J, K=K, gamma=gamma, Ts=Ts, terms=terms,
            theta0=tuple(J * v for v in x0[1:]), w_hat0=x0[0],
        )  # fmt: skip

    def w_of(t):
        return 0.3 + 0.2 * np.sin(2 * np.pi * 1.3 * t)

    def u_of(t):
        return 5 * np.sin(2 * np.pi * 0.7 * t) + 2

    errors = _discrete_errors(make, terms, J, x0, w_of, u_of, [(0.0, 2.0, 1.0)], 2.0)
    assert 1.9 < _slope(errors) < 2.1, errors
    # Measured slope 2.003, errors 0.41 ... 6.3e-3 (state units; theta_viscous ~ 2 of them).


@pytest.mark.parametrize("which", ["adaptive", "per-direction"])
def test_order_two_when_the_sign_switches_on_sample_boundaries(which):
    # w = 0.2 sin(2 pi t) switches every 0.5 s, on a sample boundary for every Ts.
    J, K, L = 3.8623e-4, 72.0, 1296.0  # the paper's plant inertia and gains (Table 2)

    def w_of(t):
        return 0.2 * np.sin(2 * np.pi * t)

    def u_of(t):
        return 0.3 * np.cos(2 * np.pi * t) + 0.1

    segments = [(0.0, 0.5, 1.0), (0.5, 1.0, -1.0), (1.0, 1.5, 1.0), (1.5, 2.0, -1.0)]
    if which == "adaptive":
        terms, x0 = ("coulomb",), (0.0, 100.0)

        def make(Ts, reference=False):
            if reference:
                return K, (L,)
            return StreamingAdaptiveObserver(J=J, K=K, L=L, Ts=Ts, a_c_hat0=100.0)
    else:
        terms, x0 = ("coulomb_positive", "coulomb_negative", "viscous"), (0.0, 300.0, 200.0, 0.0)
        gamma = (L, L, L / 0.2**2)

        def make(Ts, reference=False):
            if reference:
                return K, gamma
            return StreamingMultiParameterObserver(
                J=J, K=K, gamma=gamma, Ts=Ts, terms=terms, theta0=(J * 300.0, J * 200.0, 0.0)
            )

    errors = _discrete_errors(make, terms, J, x0, w_of, u_of, segments, 2.0)
    assert 1.9 < _slope(errors) < 2.1, errors


def test_friedland_park_is_second_order():
    # g = k w^2 (mu = 2) on w > 0: the observer's z-equation is smooth.
    J, k, mu = 2.0, 20.0, 2.0

    def w_of(t):
        return 0.8 + 0.3 * np.sin(2 * np.pi * 1.1 * t)

    def u_of(t):
        return 3 * np.cos(2 * np.pi * 0.6 * t)

    def rhs(t, y):
        w = w_of(t)
        g, dg = k * w**mu, k * mu * w ** (mu - 1)
        return [dg * (u_of(t) / J - (y[0] - g))]

    errors = []
    for Ts in SAMPLE_TIMES:
        t = np.arange(round(2.0 / Ts) + 1) * Ts
        z0 = 0.5 + k * w_of(0.0) ** mu  # a_c_hat0 = 0.5
        ref = solve_ivp(rhs, (0, 2.0), [z0], method="DOP853", rtol=1e-12, atol=1e-12, t_eval=t)
        a_ref = ref.y[0] - k * w_of(t) ** mu
        obs = StreamingFriedlandPark(J=J, k=k, mu=mu, Ts=Ts, a_c_hat0=0.5)
        got = obs.run(w_of(t), u_of(t)).parameters["coulomb"] / J
        errors.append(np.max(np.abs(got - a_ref)))
    assert 1.9 < _slope(errors) < 2.1, errors


# --- Plants --------------------------------------------------------------------------

# The EMPS benchmark authors' identification (symmetric IDIM-LS; see issue 7): a linear
# axis, kg, N, N·s/m. Used here only as realistic magnitudes.
M, FC, FV, OFFSET = 95.1089, 20.3935, 203.5034, -3.1648
TS = 1e-3  # the EMPS record's 1 kHz


def _input(t):
    """Two sines about the offset: the axis moves both ways at a range of speeds."""
    return OFFSET + 100 * np.sin(2 * np.pi * 0.5 * t) + 40 * np.sin(2 * np.pi * 1.7 * t + 0.3)


def _simulate_plant(Fc, Fv, offset, T):
    """``M w' = u - Fc sgn(w) - Fv w - offset`` from w(0) = 0.2, sampled at TS.

    Integrated between zero crossings with the sign fixed (DOP853, rtol 1e-11, events at
    w = 0). At every crossing the net force must carry the axis through (no sticking:
    this plant has no stiction model), which the simulation asserts.
    """
    pieces, t0, w0, sign = [], 0.0, 0.2, 1.0
    while True:

        def rhs(t, x, s=sign):
            return [(_input(t) - offset - Fc * s - Fv * x[0]) / M]

        def crossing(t, x):
            return x[0]

        crossing.terminal, crossing.direction = True, -sign
        sol = solve_ivp(
            rhs, (t0, T), [w0], method="DOP853", rtol=1e-11, atol=1e-13, events=crossing,
            dense_output=True,
        )  # fmt: skip
        pieces.append((t0, sol.t[-1], sol.sol))
        if sol.status != 1:
            break
        t0 = sol.t_events[0][0]
        net = _input(t0) - offset
        assert abs(net) > Fc, f"the axis would stick at t = {t0}"
        sign, w0 = float(np.sign(net)), 0.0
    t = np.arange(round(T / TS) + 1) * TS
    w = np.empty_like(t)
    for a, b, dense in pieces:
        inside = (t >= a) & (t <= b)
        w[inside] = dense(t[inside])[0]
    return t, w, _input(t), len(pieces) - 1


@pytest.fixture(scope="module")
def friction_plant():
    return _simulate_plant(FC, FV, OFFSET, 60.0)


@pytest.fixture(scope="module")
def coulomb_plant():
    return _simulate_plant(FC, 0.0, 0.0, 60.0)


def _late_mean(series):
    return float(np.mean(series[int(0.8 * series.size) :]))


def test_multi_parameter_observer_finds_coulomb_viscous_and_offset(friction_plant):
    t, w, u, crossings = friction_plant
    assert crossings > 50 and w.min() < -0.2 and w.max() > 0.25  # both ways, range of speeds
    # Gain guidance (docs/multi-parameter-observer.md): zeta = 1, wn = 10 rad/s for every
    # term at its typical regressor size (1 for sgn and offset, the RMS speed for viscous).
    wn, w_typ = 10.0, float(np.sqrt(np.mean(w**2)))
    obs = StreamingMultiParameterObserver(
        J=M, K=2 * wn, gamma=(wn**2, wn**2 / w_typ**2, wn**2), Ts=TS,
        terms=("coulomb", "viscous", "offset"),
    )  # fmt: skip
    trace = obs.run(w, u)
    # Tolerance 1 % of each value. The samples are exact (solve_ivp at 1e-11), so what is
    # left is the discretisation: between crossings the O(Ts²) error (about 1e-4
    # relative, see the order tests); at each of the ~59 crossings the regressor held
    # over one sample is wrong over part of it, a velocity-error kick of at most
    # 2 (Fc/M) Ts which the adaptation turns into a kick of at most (gamma_c/K) 2 (Fc/M) Ts
    # = 5 · 4.3e-4 = 2.1e-3 m/s², 1.0 % of Fc/M, of either sign and decaying between
    # crossings. The mean over the last 20 % (12 s, ~12 crossings) lies within one kick.
    # (Measured: 0.15 %, 0.11 %, 0.02 %.)
    for name, true in (("coulomb", FC), ("viscous", FV), ("offset", OFFSET)):
        assert _late_mean(trace.parameters[name]) == pytest.approx(true, rel=0.01), name


def test_per_direction_coulomb_levels_are_found(friction_plant):
    t, w, u, _ = friction_plant
    wn, w_typ = 10.0, float(np.sqrt(np.mean(w**2)))
    obs = StreamingMultiParameterObserver(
        J=M, K=2 * wn, gamma=(wn**2, wn**2, wn**2 / w_typ**2), Ts=TS,
        terms=("coulomb_positive", "coulomb_negative", "viscous"),
    )  # fmt: skip
    trace = obs.run(w, u)
    # The plant's friction for w > 0 is Fc + offset, for w < 0 -(Fc - offset): the
    # per-direction levels absorb the offset. Tolerance 1 % as above (measured 0.19 %,
    # 0.14 %, 0.11 %).
    assert _late_mean(trace.parameters["coulomb_positive"]) == pytest.approx(FC + OFFSET, rel=0.01)
    assert _late_mean(trace.parameters["coulomb_negative"]) == pytest.approx(FC - OFFSET, rel=0.01)
    assert _late_mean(trace.parameters["viscous"]) == pytest.approx(FV, rel=0.01)


def test_paper_observer_converges_to_fc_over_j(coulomb_plant):
    t, w, u, _ = coulomb_plant
    obs = StreamingAdaptiveObserver(J=M, K=72.0, L=1296.0, Ts=TS)  # the paper's gains
    obs.run(w, u)
    # The crossing kicks of the test above are at most (L/K) 2 (Fc/M) Ts = 7.7e-3 m/s²
    # here, and decay at K/2 = 36 1/s; the last crossing is 0.71 s before the end
    # (e^-25). What is left is the bias from the input's trapezoid error in the plant's
    # velocity increments, Ts² |u''| / (12 M) <= 1e-6 · 5.5e3 / 1141 = 4.8e-6 m/s²
    # (|u''| <= 100 (pi)² + 40 (3.4 pi)²), 2.2e-5 of Fc/M; tolerance 2e-4 (measured 5e-6).
    assert obs.a_c_hat == pytest.approx(FC / M, rel=2e-4)
    assert obs.estimates["coulomb"] == pytest.approx(FC, rel=2e-4)


@pytest.mark.parametrize(("k", "mu"), [(36.0, 1.0), (20.0, 2.0)])
def test_friedland_park_follows_its_error_dynamics(coulomb_plant, k, mu):
    t, w, u, _ = coulomb_plant
    n = 1500  # the first 1.5 s: the error decays from Fc/M to e^-(k ∫G) of it
    obs = StreamingFriedlandPark(J=M, k=k, mu=mu, Ts=TS, a_c_hat0=0.0)
    e_a = FC / M - obs.run(w[:n], u[:n]).parameters["coulomb"] / M
    # (59): e_a' = -k mu |w|^(mu-1) e_a, so e_a(t) = e_a(0) exp(-∫ k mu |w|^(mu-1) dt),
    # the integral by the trapezoid rule on the samples.
    G = k * mu * np.abs(w[:n]) ** (mu - 1)
    integral = np.concatenate([[0.0], np.cumsum(0.5 * (G[1:] + G[:-1]) * TS)])
    predicted = (FC / M) * np.exp(-integral)
    # Tolerance 2e-4 of e_a(0); the window has no zero crossing. Three terms: the
    # discrete error map (1 - hG)/(1 + hG) against exp(-G Ts) differs by (G Ts)³/12 per
    # step, at most e_a(0) (G Ts)²/(12 e) = 4e-5 e_a(0) over the decay (G = 36 1/s);
    # the input's trapezoid error, Ts³ |u''| / (12 M) per step times g' <= 36, damped at
    # G: <= 2.2e-5 e_a(0); the prediction's own trapezoid integral of G: <= 2.5e-5.
    # (Measured: 3.5e-5 and 4.3e-5.)
    assert np.max(np.abs(e_a - predicted)) < 2e-4 * (FC / M)
    assert abs(e_a[-1]) < 0.02 * FC / M  # and it did decay


def test_offset_and_coulomb_are_not_separated_by_motion_one_way():
    # The excitation the docs state: with w > 0 throughout, sgn(w) = 1 and the offset's
    # regressor 1 coincide, so only Fc + offset is observable. With equal gains the
    # update moves both estimates by the same amount each sample (theta' = -Gamma phi e_w
    # with phi = (1, 1)): their difference keeps its initial value, here exactly.
    t = np.arange(150_000) * TS
    w = 0.2 + 0.15 * np.sin(np.pi * t)
    u = M * 0.15 * np.pi * np.cos(np.pi * t) + FC + FV * w + OFFSET  # inverse dynamics
    # wn = 3 rad/s, near the excitation's pi rad/s: the slow (separating) mode has about
    # the averaged rate lambda_min(Gamma R)/K of the docs' gain guidance, 0.27 1/s here
    # (coulomb and offset acting as one term of gain 2 wn²); measured 0.15 1/s.
    wn, w_typ = 3.0, 0.2
    obs = StreamingMultiParameterObserver(
        J=M, K=2 * wn, gamma=(wn**2, wn**2 / w_typ**2, wn**2), Ts=TS,
        terms=("coulomb", "viscous", "offset"), theta0=(5.0, 0.0, 1.0),
    )  # fmt: skip
    p = obs.run(w, u).parameters
    difference = p["coulomb"] - p["offset"]
    assert np.max(np.abs(difference - 4.0)) < 1e-9  # 5 - 1, to round-off of 1.5e5 updates
    # The sum and the viscous term are excited (speeds 0.05-0.35 m/s) and converge: after
    # 120 s at >= 0.15 1/s the initial error (100 %) is below 2e-8. No crossings, and the
    # samples are exact (inverse dynamics), so what is left is the scheme's bias from the
    # input's trapezoid error, Ts² |u''| / (12 M) = 1e-6 · 743 / 1141 = 6.5e-7 m/s², 4e-6
    # of (Fc + offset)/M: tolerance 1e-4 (measured 2.2e-6 and 1.1e-6).
    assert _late_mean(p["coulomb"] + p["offset"]) == pytest.approx(FC + OFFSET, rel=1e-4)
    assert _late_mean(p["viscous"]) == pytest.approx(FV, rel=1e-4)


def _separation_rate(wn: float) -> tuple[float, float]:
    """Measured and averaged decay rates (1/s) of the viscous error, coulomb + viscous,
    on w = 0.2 + 0.1 sin(pi t) m/s (one way: the Coulomb/viscous split is the slow mode)."""
    t = np.arange(200_000) * TS
    w = 0.2 + 0.1 * np.sin(np.pi * t)
    u = M * 0.1 * np.pi * np.cos(np.pi * t) + FC + FV * w  # inverse dynamics, exact
    gamma = np.array([wn**2, wn**2 / 0.2**2])
    obs = StreamingMultiParameterObserver(
        J=M, K=2 * wn, gamma=gamma, Ts=TS, terms=("coulomb", "viscous"), theta0=(5.0, 0.0)
    )
    error = np.abs(obs.run(w, u).parameters["viscous"] - FV)
    measured = float(np.log(error[20_000] / error[100_000]) / 80.0)  # from 20 s to 100 s
    phi = np.stack([np.ones_like(w), w])
    averaged = float(np.min(np.linalg.eigvals(np.diag(gamma) @ (phi @ phi.T / w.size)).real))
    return measured, averaged / (2 * wn)


def test_high_gains_slow_the_separation_of_terms():
    # The docs' caution: averaging gives the slow (separating) mode the rate
    # lambda_min(Gamma R)/K while wn is below the motion's frequency (pi rad/s here), and
    # raising the gains beyond it makes the separation slower, not faster.
    slow_measured, slow_averaged = _separation_rate(2.0)
    fast_measured, fast_averaged = _separation_rate(36.0)
    # wn = 2: measured 0.0604 against the averaged 0.0605 1/s; 10 % allows for the
    # error of averaging, which is not small at wn/omega = 0.64.
    assert slow_measured == pytest.approx(slow_averaged, rel=0.1)
    # wn = 36: averaging promises 18x more (1.09 1/s), the observer does 5x less (0.011).
    assert fast_averaged > 10 * slow_averaged
    assert fast_measured < slow_measured / 3
