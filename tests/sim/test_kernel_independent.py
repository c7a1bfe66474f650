"""The kernel's right-hand side and metrics against expectations computed here.

Nothing below is compared with the kernel's own numbers: the derivatives against the
paper's equations written out by hand, the metrics against closed forms and against
scipy's integrals of a trace recorded at every step, the Friedland–Park estimate against
its error dynamics (59). Every problem is short (at most a few thousand RK4 steps), so
the file also runs with ``NUMBA_DISABLE_JIT=1``, as the mutation run of
``tools/mutation.py`` does (see ``docs/testing.md``).
"""

import math

import numpy as np
import pytest
from scipy import integrate

import frictionlab as fl
from frictionlab.sim import kernel
from frictionlab.sim.engine import loop_inputs

J = 3.8623e-4  # Table 2 of the paper, kg·m²


def _plain(function):
    """The pure-Python body of a kernel function (itself when numba's JIT is off)."""
    return getattr(function, "py_func", function)


# The states below are written in the paper's order; each combination of blocks keeps
# only the states it has (docs/blocks.md), found here by name.
_PAPER_ORDER = ("theta", "w", "friction.z", "controller.r_f", "controller.r_f_dot",
                "controller.pid_integral", ("compensator.w_hat", "compensator.z_fp"),
                "compensator.a_c_hat")  # fmt: skip


def _index(inputs):
    """For each of the 8 paper-order states, its index in the loop's state (or None)."""
    out = []
    for name in _PAPER_ORDER:
        names = name if isinstance(name, tuple) else (name,)
        found = [inputs.state_names.index(n) for n in names if n in inputs.state_names]
        out.append(found[0] if found else None)
    return out


def _evaluate(scenario, x8, t):
    """The loop's rhs at the paper-order state ``x8``: ``(dx8, r, r_f, F, F_hat, u)``."""
    inputs = loop_inputs(scenario)
    loop = kernel.compiled_loop(inputs.layout)
    index = _index(inputs)
    x = [0.0] * loop.NX
    for value, i in zip(x8, index, strict=True):
        if i is not None:
            x[i] = value
    dx, r, rf, F, F_hat, u, _ = _plain(loop.rhs)(tuple(x), t, t, inputs.P, 0)
    dx8 = [0.0 if i is None else dx[i] for i in index]
    return dx8, r, rf, F, F_hat, u


def _coulomb_estimate(scenario, w, obs0, obs1):
    inputs = loop_inputs(scenario)
    loop = kernel.compiled_loop(inputs.layout)
    index = _index(inputs)
    x = [0.0] * loop.NX
    for value, i in zip((0, w, 0, 0, 0, 0, obs0, obs1), index, strict=True):
        if i is not None:
            x[i] = value
    return _plain(loop.coulomb_estimate)(tuple(x), inputs.P)


def _scenario(friction, compensator, reference, *, controller=None, plant=None, **settings):
    return fl.Scenario(
        plant=plant or fl.Plant(J=J),
        friction=friction,
        controller=controller or fl.ITAEPID(wn=62.8),
        compensator=compensator,
        reference=reference,
        settings=fl.SimulationSettings(**settings),
    )


# --- the right-hand side, term by term --------------------------------------------------

STATES = [
    # theta, w, z, r_f, r_f', xi, obs0, obs1
    (0.01, 0.3, 1e-5, 0.02, 0.1, 1e-4, 0.25, 40.0),
    (-0.02, -0.7, -2e-5, -0.01, -0.3, -2e-4, -0.5, 25.0),
    (0.003, 0.0, 0.0, 0.004, 0.0, 0.0, 0.1, 10.0),  # w = 0: sgn(0) = 0
    (0.05, 4.0, 3e-5, 0.049, 0.2, 1e-3, 3.9, 60.0),  # beyond the Stribeck region
]
FRICTIONS = {
    "coulomb": fl.Coulomb(Fc=0.023, Fv=1e-4),
    "stribeck": fl.StribeckViscous(Fc=0.023, Fs=0.03, ws=0.4, Fv=1e-4),
    "lugre": fl.LuGre(Fc=0.023, Fs=0.03, ws=0.4, Fv=1e-4, sigma0=400.0, sigma1=0.9),
}
COMPENSATORS = {
    "none": fl.NoCompensation(),
    "fixed": fl.FixedCompensation(friction=fl.StribeckViscous(Fc=0.02, Fs=0.028, ws=0.5, Fv=2e-4)),
    "adaptive": fl.AdaptiveObserver(K=72.0, L=1296.0),
    "friedland-park": fl.FriedlandPark(k=36.0, mu=1.5),
    "friedland-park-mu2": fl.FriedlandPark(k=36.0, mu=2.0),  # the x*x branch of |w|^mu
}


def _sgn(x):
    return 0.0 if x == 0 else math.copysign(1.0, x)


def _friction(model, w, z):
    """(F, z') by (74)-(77), N·m and rad/s."""
    if isinstance(model, fl.Coulomb):
        return model.Fc * _sgn(w) + model.Fv * w, 0.0
    h = model.Fc + (model.Fs - model.Fc) * math.exp(-((w / model.ws) ** 2))  # (76)
    if isinstance(model, fl.StribeckViscous):
        return h * _sgn(w) + model.Fv * w, 0.0  # (77)
    zdot = w - model.sigma0 * abs(w) * z / h  # (74)
    return model.sigma0 * z + model.sigma1 * zdot + model.Fv * w, zdot  # (75)


def _expected_derivative(scenario, x, r):
    """The closed loop written out from the paper: (1), (2), (3), (12), (56)-(57), (70), (73)."""
    theta, w, z, rf, rfd, xi, o0, o1 = x
    pid = scenario.controller.resolve(J)
    comp = scenario.compensator
    F, dz = _friction(scenario.friction, w, z)
    if isinstance(comp, fl.NoCompensation):
        F_hat = 0.0
    elif isinstance(comp, fl.FixedCompensation):
        F_hat = _friction(comp.friction, w, 0.0)[0]
    elif isinstance(comp, fl.AdaptiveObserver):
        F_hat = J * o1 * _sgn(w)  # (3)
    else:
        a_hat = o0 - comp.k * abs(w) ** comp.mu  # (56)
        F_hat = J * a_hat * _sgn(w)
    e = rf - theta
    u = pid.Kp * e + pid.Ki * xi + pid.Kd * (rfd - w) + F_hat  # (70)
    d_obs0 = d_obs1 = 0.0
    if isinstance(comp, fl.AdaptiveObserver):
        d_obs0 = -o1 * _sgn(w) + comp.K * (w - o0) + u / J  # (2)
        d_obs1 = -comp.L * (w - o0) * _sgn(w)  # (12)
    elif isinstance(comp, fl.FriedlandPark):
        a_hat = o0 - comp.k * abs(w) ** comp.mu
        g_prime = comp.k * comp.mu * abs(w) ** (comp.mu - 1.0) * _sgn(w)
        d_obs0 = g_prime * (u / J - a_hat * _sgn(w))  # (57)
    d_rfd = (pid.Ki * (r - rf) - pid.Kp * rfd) / pid.Kd  # (73)
    return np.array([w, (u - F) / J, dz, rfd, d_rfd, e, d_obs0, d_obs1]), F, F_hat, u


@pytest.mark.parametrize("friction", sorted(FRICTIONS))
@pytest.mark.parametrize("compensator", sorted(COMPENSATORS))
def test_right_hand_side_is_the_papers_closed_loop(friction, compensator):
    scenario = _scenario(
        FRICTIONS[friction], COMPENSATORS[compensator], fl.Step(amplitude=0.03, time=0.0)
    )
    for x in STATES:
        dx, r, rf, F, F_hat, u = _evaluate(scenario, x, 0.1)
        expected, F_ref, F_hat_ref, u_ref = _expected_derivative(scenario, x, 0.03)
        # 1e-12 relative: the kernel multiplies by stored reciprocals (1/J, 1/Kd) and reads
        # LuGre's 1/h from a table accurate to ~1e-15 (frictionlab.friction.tables); an
        # absolute floor of 1e-12 of the largest term covers terms that cancel to ~0.
        atol = 1e-12 * np.abs(expected).max()
        np.testing.assert_allclose(np.array(dx), expected, rtol=1e-12, atol=atol)
        assert (r, rf) == (0.03, x[3])
        assert F == pytest.approx(F_ref, rel=1e-12, abs=1e-18)
        assert F_hat == pytest.approx(F_hat_ref, rel=1e-12, abs=1e-18)
        assert u == pytest.approx(u_ref, rel=1e-12, abs=1e-18)


def test_without_prefilter_the_reference_and_its_rate_enter_directly():
    # prefilter off: r_f = r, r_f' = r' (a sine: r' = A ω cos), r_f's states stay put.
    pid = fl.PID(Kp=2.0, Ki=30.0, Kd=0.05, prefilter=False)
    sine = fl.Sine(amplitude=0.02, frequency=5.0, phase=0.3)
    scenario = _scenario(FRICTIONS["coulomb"], COMPENSATORS["none"], sine, controller=pid)
    x = STATES[0]
    t = 0.037
    dx, r, rf, F, F_hat, u = _evaluate(scenario, x, t)
    om = 2 * math.pi * 5.0
    r_ref = 0.02 * math.sin(om * t + 0.3)
    rd_ref = 0.02 * om * math.cos(om * t + 0.3)
    assert r == rf == pytest.approx(r_ref, rel=1e-14)
    u_ref = 2.0 * (r_ref - x[0]) + 30.0 * x[5] + 0.05 * (rd_ref - x[1])
    assert u == pytest.approx(u_ref, rel=1e-13)
    assert dx[3] == dx[4] == 0.0
    assert dx[5] == pytest.approx(r_ref - x[0], rel=1e-13)


def test_coulomb_estimate_of_each_compensator():
    for name, comp in COMPENSATORS.items():
        scenario = _scenario(FRICTIONS["coulomb"], comp, fl.Step(amplitude=0.01))
        got = _coulomb_estimate(scenario, -0.4, 2.0, 35.0)
        if name == "none":  # no estimate role (issue 16: absent, not a stub): NaN
            assert math.isnan(got), name
            continue
        expected = {
            "fixed": 0.02 / J,  # Fc_hat / J
            "adaptive": 35.0,  # a_c_hat is the state
            "friedland-park": 2.0 - 36.0 * 0.4**1.5,  # (56): z - k|w|^mu
            "friedland-park-mu2": 2.0 - 36.0 * 0.4**2,
        }[name]
        assert got == pytest.approx(expected, rel=1e-14, abs=0.0), name


# --- metrics against closed forms -------------------------------------------------------


def _open_loop(reference, **settings):
    """Zero gains, no friction at rest (sgn(0) = 0): theta stays 0, so e = r exactly."""
    pid = fl.PID(Kp=0.0, Ki=0.0, Kd=0.0, prefilter=False)
    return fl.simulate(
        _scenario(fl.Coulomb(Fc=0.01), fl.NoCompensation(), reference, controller=pid, **settings)
    )


def test_metrics_of_a_constant_error_are_the_closed_forms():
    # e(t) = A on [0, T]: ITAE = A T²/2 (68), IAE = A T, ISE = A² T, rms = A, max|e| = A.
    # The trapezoid rule is exact for these (linear) integrands.
    A, T = 0.02, 0.05
    result = _open_loop(fl.Step(amplitude=A, time=0.0), dt=1e-3, t_end=T, output_rate=1e3)
    np.testing.assert_array_equal(result.series["theta"], 0.0)
    m = result.metrics
    assert m.itae == pytest.approx(A * T**2 / 2, rel=1e-12)
    assert m.iae == pytest.approx(A * T, rel=1e-12)
    assert m.rms_error == pytest.approx(A, rel=1e-12)
    assert m.max_abs_error == pytest.approx(A, rel=1e-15)


def test_itae_of_a_sine_error_is_the_integral_of_t_abs_sin():
    # e(t) = A sin(ωt) over 3 periods; ∫_0^{3T} t|sin ωt| dt by quad on each half period.
    # The kernel's trapezoid on dt = 1e-4 (ωdt = 6.3e-3) is off by about (ωdt)²/12 ≈ 3e-6.
    A, f = 0.01, 10.0
    T_end = 3 / f
    result = _open_loop(fl.Sine(amplitude=A, frequency=f), dt=1e-4, t_end=T_end)
    om = 2 * math.pi * f
    halves = np.arange(0.0, T_end + 1e-12, 0.5 / f)
    itae = sum(
        integrate.quad(lambda t: t * A * abs(math.sin(om * t)), a, b, epsabs=0, epsrel=1e-13)[0]
        for a, b in zip(halves[:-1], halves[1:], strict=True)
    )
    iae = A * 2 / om * 6  # six half periods, each ∫|sin| = 2/ω
    ise = A**2 * T_end / 2
    m = result.metrics
    assert m.itae == pytest.approx(itae, rel=2e-5)
    assert m.iae == pytest.approx(iae, rel=2e-5)
    assert m.rms_error == pytest.approx(math.sqrt(ise / T_end), rel=2e-5)
    assert m.max_abs_error == pytest.approx(A, rel=1e-6)  # the peak falls within ωdt²/2


def test_max_abs_error_counts_the_first_sample():
    # A step down from the initial error: e(0) = 0.03 is the largest, at t = 0 only.
    result = _open_loop(fl.Step(amplitude=-0.02, offset=0.03, time=1e-3), dt=1e-3, t_end=0.01)
    assert result.metrics.max_abs_error == pytest.approx(0.03, rel=1e-15)


# --- metrics against scipy on a trace recorded at every step ----------------------------


@pytest.fixture(scope="module")
def adaptive_run():
    # The paper's Coulomb case, short and coarse: 1500 steps, a trace sample at each.
    scenario = _scenario(
        fl.Coulomb(Fc=0.023),
        fl.AdaptiveObserver(K=72.0, L=1296.0),
        fl.SquareWave(amplitude=0.02, frequency=20.0),
        dt=1e-4,
        t_end=0.15,
        output_rate=1e4,
    )
    return scenario, fl.simulate(scenario)


def test_error_metrics_are_scipys_integrals_of_the_trace(adaptive_run):
    _, result = adaptive_run
    t, e = result.series["t"], result.series["e"]
    assert t.size == 1501  # every step (the kernel's grid)
    # With the pre-filter e = r_f - theta is continuous, so the trapezoid of the trace is
    # the kernel's rule on the same points: agreement to rounding (1e-12 relative).
    m = result.metrics
    assert m.itae == pytest.approx(integrate.trapezoid(t * np.abs(e), t), rel=1e-12)
    assert m.iae == pytest.approx(integrate.trapezoid(np.abs(e), t), rel=1e-12)
    ise = integrate.trapezoid(e * e, t)
    assert m.rms_error == pytest.approx(math.sqrt(ise / t[-1]), rel=1e-12)
    assert m.max_abs_error == np.abs(e).max()
    # And Simpson's rule, a different quadrature, agrees to its O(dt²) difference.
    assert m.itae == pytest.approx(integrate.simpson(t * np.abs(e), x=t), rel=1e-3)
    # The t weight of (68) matters: ITAE is not IAE times anything constant here.
    assert m.itae < t[-1] * m.iae


def test_estimate_overshoot_and_settling_are_those_of_the_trace(adaptive_run):
    scenario, result = adaptive_run
    a = result.series["a_c_hat"]
    t = result.series["t"]
    target = 0.023 / J  # Fc / J
    distance = target - a[0]
    overshoot = max(0.0, float(np.max((a - target) * np.sign(distance)))) / abs(distance) * 100
    assert result.metrics.a_c_hat_overshoot_percent == pytest.approx(overshoot, rel=1e-12)
    outside = np.flatnonzero(np.abs(a - target) > 0.02 * abs(distance))  # 2 % band
    if outside.size and outside[-1] == t.size - 1:
        assert result.metrics.a_c_hat_settling_time is None
    else:
        assert result.metrics.a_c_hat_settling_time == pytest.approx(t[outside[-1] + 1])


def test_settling_time_of_an_estimate_that_settles():
    # The adaptive observer on a plant that keeps moving (a sine), long enough to settle:
    # settling time = the first step from which a_c_hat stays in the 2 % band.
    scenario = _scenario(
        fl.Coulomb(Fc=0.023),
        fl.AdaptiveObserver(K=72.0, L=1296.0),
        fl.Sine(amplitude=0.05, frequency=2.0),
        dt=2e-4,
        t_end=0.6,
        output_rate=5e3,
    )
    result = fl.simulate(scenario)
    a, t = result.series["a_c_hat"], result.series["t"]
    target = 0.023 / J
    outside = np.flatnonzero(np.abs(a - target) > 0.02 * abs(target - a[0]))
    assert outside[-1] < t.size - 1, "the test needs an estimate that settles"
    assert result.metrics.a_c_hat_settling_time == pytest.approx(t[outside[-1] + 1], rel=1e-12)
    overshoot = max(0.0, float(np.max(a - target))) / target * 100  # a[0] = 0 below target
    assert result.metrics.a_c_hat_overshoot_percent == pytest.approx(overshoot, rel=1e-12)
    assert result.metrics.final_a_c_hat == pytest.approx(target, rel=0.02)


# --- Friedland–Park against its error dynamics (59) -------------------------------------


@pytest.mark.parametrize("mu", [1.0, 1.5])
def test_friedland_park_error_obeys_59_and_converges_to_fc_over_j(mu):
    # On the Coulomb plant (Fv = 0) the error e_a = Fc/J - a_c_hat of (56)-(57) obeys
    # e_a' = -k mu |w|^(mu-1) e_a while w != 0 (59), so ln(e_a(t)/e_a(0)) is
    # -∫ k mu |w|^(mu-1) dt along the trajectory. The plant is kept moving one way (w0 =
    # 5 rad/s, following r = 1.6 sin(πt), a quarter period of 0.5 s), so w never changes
    # sign and RK4 stays fourth order (a sign change would make it first order, and a
    # stuck plant chatters).
    k = 36.0
    ramp = fl.Sine(amplitude=1.6, frequency=0.5)
    scenario = _scenario(
        fl.Coulomb(Fc=0.023),
        fl.FriedlandPark(k=k, mu=mu),
        ramp,
        controller=fl.PID.itae(J, 62.8, prefilter=False),
        plant=fl.Plant(J=J, w0=1.6 * math.pi),
        dt=1e-4,
        t_end=0.3,
        output_rate=1e4,
    )
    result = fl.simulate(scenario)
    t, w, a = result.series["t"], result.series["w"], result.series["a_c_hat"]
    assert np.all(w > 0), "the premise: w keeps its sign"
    target = 0.023 / J
    e = target - a
    assert e[0] == pytest.approx(target)  # a_c_hat(0) = 0
    rate = k * mu * np.abs(w) ** (mu - 1.0)
    predicted = e[0] * np.exp(-integrate.cumulative_trapezoid(rate, t, initial=0.0))
    # The trapezoid of the rate on the 1e-4 s trace is exact for mu = 1 (constant rate)
    # and off by ~dt² |rate''|/12 per unit time otherwise: 1e-6 of e(0) bounds both.
    np.testing.assert_allclose(e, predicted, rtol=0, atol=1e-6 * e[0])
    # e^{-k t} at least (|w| >= 1 here for mu = 1.5): below 1e-4 of e(0) by t = 0.3 s.
    assert abs(e[-1]) < 1e-4 * e[0]
    assert result.metrics.final_a_c_hat == pytest.approx(target, rel=1e-4)


def test_metrics_of_a_step_error_count_the_jump_on_its_step_boundary():
    # e = r: 0 before t_s, A after (zero gains, no pre-filter); t_s on the step grid, so
    # the jump falls on a step boundary and each step holds one value (the reference is
    # held over a step at its midpoint): IAE = A (T − t_s), ITAE = A (T² − t_s²)/2.
    A, t_s, T = 0.02, 0.02, 0.05
    result = _open_loop(fl.Step(amplitude=A, time=t_s), dt=1e-3, t_end=T)
    m = result.metrics
    assert m.iae == pytest.approx(A * (T - t_s), rel=1e-12)
    assert m.itae == pytest.approx(A * (T**2 - t_s**2) / 2, rel=1e-12)
    assert m.rms_error == pytest.approx(math.sqrt(A**2 * (T - t_s) / T), rel=1e-12)


def test_an_estimate_that_starts_on_its_target_has_settled_at_zero():
    # The adaptive observer started at the plant's state and at a_c_hat(0) = Fc/J, the
    # plant moving one way (as in the (59) test): its error system (13) starts at e = 0 and
    # stays there, so the estimate never leaves its band: settling time 0, overshoot 0.
    target = 0.023 / J
    w0 = 1.6 * math.pi
    scenario = _scenario(
        fl.Coulomb(Fc=0.023),
        fl.AdaptiveObserver(K=72.0, L=1296.0, w_hat0=w0, a_c_hat0=target),
        fl.Sine(amplitude=1.6, frequency=0.5),
        controller=fl.PID.itae(J, 62.8, prefilter=False),
        plant=fl.Plant(J=J, w0=w0),
        dt=1e-4,
        t_end=0.05,
    )
    m = fl.simulate(scenario).metrics
    assert m.a_c_hat_settling_time == 0.0
    assert m.a_c_hat_overshoot_percent == 0.0
    assert m.final_a_c_hat == pytest.approx(target, rel=1e-12)


def test_constant_error_with_the_plant_off_zero():
    # theta0 = 0.005 rad, at rest and stuck (zero gains, sgn(0) = 0): e = A - theta0.
    A, T, theta0 = 0.02, 0.05, 0.005
    pid = fl.PID(Kp=0.0, Ki=0.0, Kd=0.0, prefilter=False)
    result = fl.simulate(
        _scenario(
            fl.Coulomb(Fc=0.01),
            fl.NoCompensation(),
            fl.Step(amplitude=A),
            controller=pid,
            plant=fl.Plant(J=J, theta0=theta0),
            dt=1e-3,
            t_end=T,
        )
    )
    assert result.metrics.iae == pytest.approx((A - theta0) * T, rel=1e-12)
    assert result.metrics.max_abs_error == pytest.approx(A - theta0, rel=1e-14)


def test_the_trace_starts_at_the_initial_state_and_ends_at_t_end():
    # LuGre with z0 and w0 != 0, 50 steps, a sample every 3 steps (50 % 3 != 0): rows at
    # t = 0, 3 dt, ..., 48 dt and the final state at t_end = 50 dt.
    friction = fl.LuGre(Fc=0.023, Fs=0.03, ws=0.4, Fv=1e-4, sigma0=400.0, sigma1=0.9, z0=3e-5)
    scenario = _scenario(
        friction,
        fl.AdaptiveObserver(K=72.0, L=1296.0, w_hat0=0.2, a_c_hat0=5.0),
        fl.Step(amplitude=0.01),
        plant=fl.Plant(J=J, theta0=0.004, w0=0.1),
        dt=1e-4,
        t_end=5e-3,
        output_rate=1 / 3e-4,
    )
    series = fl.simulate(scenario).series
    np.testing.assert_allclose(series["t"], np.r_[np.arange(17) * 3e-4, 5e-3], rtol=1e-12)
    assert series["theta"][0] == 0.004
    assert series["w"][0] == 0.1
    assert series["z"][0] == 3e-5
    assert series["r_f"][0] == 0.004  # the pre-filter starts at rest at theta0
    assert series["w_hat"][0] == 0.2
    assert series["a_c_hat"][0] == 5.0


def test_a_step_at_t_end_is_not_in_the_last_sample():
    # The last sample holds the reference of the last step (midpoint t_end - dt/2), so a
    # step exactly at t_end does not show; 50 steps, a sample every 3.
    result = _open_loop(
        fl.Step(amplitude=0.02, time=0.05), dt=1e-3, t_end=0.05, output_rate=1e3 / 3
    )
    assert result.series["t"][-1] == pytest.approx(0.05)
    np.testing.assert_array_equal(result.series["r"], 0.0)
    assert result.metrics.iae == 0.0


def test_a_jump_one_step_before_t_end_counts_over_the_last_step():
    # The last step [T - dt, T] holds A: IAE = A dt, ITAE = A (T² - (T-dt)²)/2.
    A, T, dt = 0.02, 0.05, 1e-3
    result = _open_loop(fl.Step(amplitude=A, time=T - dt), dt=dt, t_end=T)
    assert result.metrics.iae == pytest.approx(A * dt, rel=1e-9)
    assert result.metrics.itae == pytest.approx(A * (T**2 - (T - dt) ** 2) / 2, rel=1e-9)


def test_a_blow_up_is_reported_at_the_first_non_finite_step():
    # w0 = 1e307: the first stage's w' = (u - F)/J = -(Kd/J) w0 = -110 w0 overflows, so
    # step 0 is the first non-finite one, and the message says so.
    scenario = _scenario(
        fl.Coulomb(Fc=0.023),
        fl.NoCompensation(),
        fl.Step(amplitude=0.01),
        plant=fl.Plant(J=J, w0=1e307),
        dt=1e-4,
        t_end=1e-3,
    )
    with pytest.raises(fl.SimulationError, match=r"\(step 0 of 10,"):
        fl.simulate(scenario)


def _second_order_error(zeta, wn, t):
    """e(t)/e(0) of e'' + 2ζωn e' + ωn² e = 0, e'(0) = 0 (under-damped)."""
    wd = wn * math.sqrt(1 - zeta**2)
    return np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta * wn / wd * np.sin(wd * t))


# Start as a fraction of Fc/J = 59.55 rad/s²: below, above, and 0.5 rad/s² below (a
# distance under 1 rad/s²).
@pytest.mark.parametrize("start", [0.5, 3.0, 1.0 - 0.5 / (0.023 / J)])
@pytest.mark.parametrize("compensator", ["adaptive", "friedland-park"])
def test_estimate_overshoot_and_settling_on_a_plant_moving_one_way(start, compensator):
    # The plant moves one way (w > 0) and the observer starts at the plant's velocity, so
    # the estimation error of the adaptive observer obeys e_a'' + K e_a' + L e_a = 0
    # (13)-(14) with e_a'(0) = 0: under-damped gains K = 20, L = 1296 (ζ = 0.278) give an
    # overshoot of a_c_hat past Fc/J of 100 exp(−ζπ/√(1−ζ²)) % (65), from below (start =
    # 0.5 Fc/J) or from above (3 Fc/J); and Friedland–Park's e_a = e_a(0) e^{−kt} (59)
    # none. The kernel's step-grid metrics against these, and against the trace.
    target = 0.023 / J
    w0 = 1.6 * math.pi
    if compensator == "adaptive":
        comp = fl.AdaptiveObserver(K=20.0, L=1296.0, w_hat0=w0, a_c_hat0=start * target)
    else:
        comp = fl.FriedlandPark(k=36.0, mu=1.0, a_c_hat0=start * target)
    scenario = _scenario(
        fl.Coulomb(Fc=0.023),
        comp,
        fl.Sine(amplitude=1.6, frequency=0.5),
        controller=fl.PID.itae(J, 62.8, prefilter=False),
        plant=fl.Plant(J=J, w0=w0),
        dt=1e-4,
        t_end=0.4,
        output_rate=1e4,
    )
    result = fl.simulate(scenario)
    assert np.all(result.series["w"] > 0)
    t, a = result.series["t"], result.series["a_c_hat"]
    e0 = target - start * target
    if compensator == "adaptive":
        zeta, wn = 20.0 / (2 * 36.0), 36.0
        expected_po = 100 * math.exp(-zeta * math.pi / math.sqrt(1 - zeta**2))
        model = e0 * _second_order_error(zeta, wn, t)
    else:
        expected_po = 0.0
        model = e0 * np.exp(-36.0 * t)
    np.testing.assert_allclose(target - a, model, rtol=0, atol=1e-6 * abs(e0))
    m = result.metrics
    # The peak on the 1e-4 s grid is within (ωd dt)²/2 = 6e-6 of the true one (relative).
    assert m.a_c_hat_overshoot_percent == pytest.approx(expected_po, rel=1e-4, abs=1e-9)
    outside = np.flatnonzero(np.abs(model) > 0.02 * abs(e0))
    assert m.a_c_hat_settling_time == pytest.approx(t[outside[-1] + 1], abs=1.01e-4)
