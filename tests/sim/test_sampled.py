"""Issue 19, item 1: the sampled-data loop (controller and observer at sample times, ZOH).

* as ``Ts -> 0`` the sampled loop converges to the continuous one at first order (the
  zero-order hold's order), measured over four sample times;
* the discrete observer block is the streaming observer's own step: fed the samples the
  loop took, the streaming observer gives the loop's estimates to the bit;
* invalid sample times are refused, each with its limit;
* a continuous scenario's loop module is the one it was (no sampled code in it).
"""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.observers import (
    ObserverState,
    StreamingAdaptiveObserver,
    StreamingFriedlandPark,
    StreamingMultiParameterObserver,
)
from frictionlab.sim import engine
from frictionlab.sim._codegen import loop_source
from frictionlab.sim.engine import loop_inputs

LUGRE = "paper-lugre-62.8-adaptive"


def _lugre(**values):
    """The paper's LuGre case, short and at the coarsest step its bristles allow."""
    base = {"settings.t_end": 0.3, "settings.dt": 1e-5}
    return fl.get_scenario(LUGRE).with_values({**base, **values})


# ------------------------------------------------------------------ convergence
def test_sampled_loop_converges_at_first_order_in_ts():
    # A smooth case: a 0.5 rad step on a light Coulomb + viscous plant, over 40 ms, in
    # which w stays positive (checked), so no switch of sgn(w) adds its own error and the
    # difference to the continuous loop is the hold's. A zero-order hold delays the
    # torque by Ts/2 on average: the state error is first order in Ts.
    scenario = fl.get_scenario("paper-coulomb-62.8-adaptive").with_values({
        "settings.t_end": 0.04, "settings.dt": 1e-6,
        "reference": {"kind": "step", "amplitude": 0.5},
        "friction": {"model": "coulomb", "Fc": 0.02, "Fv": 0.018},
    })  # fmt: skip
    continuous = fl.simulate(scenario)
    assert np.min(continuous["w"][1:]) > 0.0
    sample_times = (1e-5, 2e-5, 4e-5, 8e-5)
    errors, itae = [], []
    for ts in sample_times:
        run = fl.simulate(scenario.with_values({"controller.sample_time": ts}))
        errors.append(np.max(np.abs(run["theta"] - continuous["theta"])))
        itae.append(abs(run.metrics.itae - continuous.metrics.itae))
    slopes = np.diff(np.log(errors)) / np.diff(np.log(sample_times))
    itae_slopes = np.diff(np.log(itae)) / np.diff(np.log(sample_times))
    # Measured 1.001, 1.000, 0.999 (theta) on the development machine; the band admits
    # the second-order remainder of a first-order method over a factor of 8 in Ts and
    # refuses a second-order (2) or a non-convergent (0) loop.
    np.testing.assert_array_less(0.9, slopes)
    np.testing.assert_array_less(slopes, 1.1)
    np.testing.assert_array_less(0.9, itae_slopes)
    np.testing.assert_array_less(itae_slopes, 1.1)
    assert errors[0] < 1e-4 * 0.5  # 1.7e-5 rad measured at 10 kHz, of a 0.5 rad step


# ------------------------------------------------------------------ the discrete observer
def _fed(result, per_observer=1):
    """The samples the observer of a run took: the measured w at each of its instants and
    the mean torque held over the controller intervals since its last one (0 at the
    first), summed and divided as the loop does. A trace row at a sample instant shows
    the torque held from it on (with output_rate = 1/Ts every row is one)."""
    w, u = result["w"][:-1], result["u"][:-1]  # the last row is t_end, no sample
    fed = [0.0]
    for k in range(per_observer, len(u), per_observer):
        total = 0.0
        for j in range(k - per_observer, k):
            total += u[j]
        fed.append(total / per_observer)
    return w[::per_observer], np.array(fed)


def _streamed(observer, w, u):
    """The streaming observer over the samples; before each, its stored previous input set
    to the torque it is fed (under the hold, the input at both ends of the interval)."""
    F, states = [], []
    for wk, uk in zip(w, u, strict=True):
        snapshot = observer.state
        values = snapshot.values.copy()
        values[snapshot.names.index("u_prev")] = uk
        observer.state = ObserverState(snapshot.observer, snapshot.names, values)
        F.append(observer.step(float(wk), float(uk)))
        states.append(observer.state.values.copy())
    return np.array(F), np.array(states)


def test_discrete_adaptive_block_is_the_streaming_observer_to_the_bit():
    scenario = _lugre(**{"controller.sample_time": 1e-3, "settings.output_rate": 1e3})
    result = fl.simulate(scenario)
    c = scenario.compensator
    observer = StreamingAdaptiveObserver(scenario.plant.J, c.K, c.L, 1e-3)
    F, states = _streamed(observer, *_fed(result))
    # names: w_prev, u_prev, started, w_hat, a_c_hat
    np.testing.assert_array_equal(F, result["friction_hat"][:-1])
    np.testing.assert_array_equal(states[:, 3], result["w_hat"][:-1])
    np.testing.assert_array_equal(states[:, 4], result["a_c_hat"][:-1])
    assert result.metrics.final_a_c_hat > 100.0  # it adapts (665.8 measured at 0.5 s)


def test_discrete_multi_parameter_block_is_the_streaming_observer_to_the_bit():
    # On the Coulomb plant with a viscous term (the LuGre one at dt = 1e-5 s diverges
    # with three terms, continuous too); gains by compare's rule (sim/defaults.py).
    from frictionlab.sim.defaults import default_compensator

    terms = ["coulomb", "viscous", "offset"]
    base = fl.get_scenario("paper-coulomb-62.8-adaptive").with_values({
        "settings.t_end": 0.3, "settings.dt": 1e-5, "friction.Fv": 0.018,
        "settings.output_rate": 2e3, "controller.sample_time": 5e-4,
    })  # fmt: skip
    table = {**default_compensator("multi-parameter", base, {"terms": terms}), "terms": terms}
    scenario = base.with_values({"compensator": table})
    result = fl.simulate(scenario)
    observer = StreamingMultiParameterObserver(scenario.plant.J, table["K"], table["gamma"],
                                               5e-4, terms)  # fmt: skip
    F, states = _streamed(observer, *_fed(result))
    np.testing.assert_array_equal(F, result["friction_hat"][:-1])
    np.testing.assert_array_equal(states[:, 3], result["w_hat"][:-1])
    for i, name in enumerate(observer.state.names):
        if name.startswith("theta_"):
            np.testing.assert_array_equal(states[:, i], result[f"compensator_{name}"][:-1])
    assert np.all(np.abs(states[-1, 4:]) > 0.0)  # every term adapts


def test_discrete_friedland_park_block_is_the_streaming_observer_to_the_bit():
    # The observer every second controller sample (compensator.sample_time = 2 Ts), fed
    # the torque held over the controller interval before its instant; F_hat held.
    scenario = fl.get_scenario("paper-lugre-62.8-friedland-park").with_values({
        "settings.t_end": 0.3, "settings.dt": 1e-5, "settings.output_rate": 2e3,
        "controller.sample_time": 5e-4, "compensator.sample_time": 1e-3,
    })  # fmt: skip
    result = fl.simulate(scenario)
    c = scenario.compensator
    observer = StreamingFriedlandPark(scenario.plant.J, c.k, c.mu, 1e-3)
    F, states = _streamed(observer, *_fed(result, per_observer=2))
    np.testing.assert_array_equal(F, result["friction_hat"][:-1:2])
    np.testing.assert_array_equal(F, result["friction_hat"][1:-1:2])  # held in between
    # The trace's a_c_hat is the block's estimate z_fp - k|w| of the state z_fp =
    # a_c_hat + k|w| set from the observer's: a_c_hat up to the rounding of k|w| (mu = 1).
    np.testing.assert_allclose(result["a_c_hat"][:-1:2], states[:, 3], rtol=0, atol=1e-12)
    assert abs(states[-1, 3]) > 10.0


# ------------------------------------------------------------------ chunks
def test_sampled_run_in_many_chunks_equals_one_call(monkeypatch):
    # 1024-step chunks cut the 100-step sample intervals anywhere.
    scenario = _lugre(**{"controller.sample_time": 1e-3, "settings.output_rate": 3000.0})
    monkeypatch.setattr(engine, "FIRST_CHUNK_STEPS", 10**9)
    one = fl.simulate(scenario)
    monkeypatch.setattr(engine, "FIRST_CHUNK_STEPS", 7)
    monkeypatch.setattr(engine, "CHUNK_SECONDS", 1e-12)
    many = fl.simulate(scenario)
    for key in one.series:
        np.testing.assert_array_equal(one[key], many[key])
    assert one.metrics == many.metrics


# ------------------------------------------------------------------ refusals
_POSITIVE = "Input should be greater than 0"

@pytest.mark.parametrize(
    ("values", "message"),
    [
        ({"controller.sample_time": 0.0}, f"controller.itae.sample_time: {_POSITIVE}"),
        ({"controller.sample_time": -1e-3}, f"controller.itae.sample_time: {_POSITIVE}"),
        ({"compensator.sample_time": 0.0}, f"compensator.adaptive.sample_time: {_POSITIVE}"),
        ({"controller.sample_time": 1.5e-5},
         "controller.sample_time (1.5e-05 s) must be a whole number of RK4 steps settings.dt "
         "(1e-05 s), at least one; the nearest are 1e-05 s and 2e-05 s"),
        ({"controller.sample_time": 1e-6},
         "controller.sample_time (1e-06 s) must be a whole number of RK4 steps settings.dt "
         "(1e-05 s), at least one"),
        ({"controller.sample_time": 1e-3, "compensator.sample_time": 1.5e-3},
         "compensator.sample_time (0.0015 s) must equal controller.sample_time (0.001 s) or "
         "be a whole multiple of it; the nearest are 0.001 s and 0.002 s"),
        ({"controller.sample_time": 1e-3, "compensator.sample_time": 5e-4},
         "compensator.sample_time (0.0005 s) must equal controller.sample_time (0.001 s)"),
        ({"compensator.sample_time": 1e-3}, "compensator.sample_time (0.001 s) needs a sampled "
         "controller: set controller.sample_time too"),
        # K Ts <= 2 of the streaming observer's implicit midpoint rule (K = 72)
        ({"controller.sample_time": 0.05},
         "compensator.sample_time = 0.05 s: the discrete adaptive observer refuses its gains: "
         "StreamingAdaptiveObserver.K: K·Ts = 3.6 exceeds 2, the limit of the discretisation"),
    ],
)
def test_invalid_sample_times_are_refused_with_their_limits(values, message):
    with pytest.raises(fl.ParameterError) as info:
        _lugre(**values)
    assert message in str(info.value)


def test_adaptation_gain_beyond_the_limit_is_refused():
    # L Ts² <= 4: L = 1296 allows Ts <= 2/36 s; K = 1 keeps K Ts below its limit.
    with pytest.raises(fl.ParameterError, match=r"L·Ts² = 4\.0\d* exceeds 4.*use Ts <= 0\.0555556"):
        _lugre(**{"compensator.K": 1.0, "controller.sample_time": 0.05556, "settings.dt": 2e-5})


@pytest.mark.parametrize("kind", ["dob", "adaptive-smooth", "lugre-observer"])
def test_compensator_without_a_discrete_form_is_refused(kind):
    from frictionlab.sim.defaults import default_compensator

    base = _lugre()
    table = default_compensator(kind, base)
    with pytest.raises(fl.ParameterError, match=rf"compensator.{kind}: has no discrete form"):
        base.with_values({"compensator": table, "controller.sample_time": 1e-3})


def test_a_speed_beyond_the_observers_limit_stops_the_run_with_the_limit():
    # Friedland-Park with mu = 2 at Ts = 1 ms: k mu |w| Ts <= 2 means |w| <= 2 rad/s at
    # k = 500; the paper's first move reaches 2.3 rad/s (measured).
    fp = {"kind": "friedland-park", "k": 500.0, "mu": 2.0}
    scenario = _lugre(**{"controller.sample_time": 1e-3, "compensator": fp})
    with pytest.raises(fl.SimulationError, match=r"speed limit 2 of the discretisation"):
        fl.simulate(scenario)


# ------------------------------------------------------------------ continuous unchanged
def test_a_continuous_loop_module_holds_no_sampled_code():
    # Absent sample times generate the module they did before (its text, hence its hash
    # and numba's cache, unchanged: the v0.1.0 parity test runs it).
    continuous = loop_source(loop_inputs(fl.get_scenario(LUGRE)).layout)
    assert "run_sampled" not in continuous and "hold[0]" not in continuous
    sampled = loop_source(loop_inputs(_lugre(**{"controller.sample_time": 1e-3})).layout)
    assert "run_sampled" in sampled and "multi_parameter_step" in sampled


def test_sample_time_from_a_scenario_file(tmp_path):
    text = (
        'name = "sampled"\n[plant]\nJ = 3.8623e-4\n[friction]\nmodel = "coulomb"\nFc = 0.285\n'
        '[controller]\nkind = "itae"\nwn = 62.8\nsample_time = 1e-3\n'
        '[compensator]\nkind = "adaptive"\nK = 72.0\nL = 1296.0\nsample_time = 2e-3\n'
        "[settings]\nt_end = 0.1\ndt = 1e-5\n"
    )
    path = tmp_path / "sampled.toml"
    path.write_text(text, encoding="utf-8")
    scenario = fl.load_scenario(path)
    assert scenario.sampling.controller == 1e-3
    assert scenario.sampling.compensator == 2e-3 and scenario.sampling.per_observer == 2


# ------------------------------------------------------------------ dopri5
def test_dopri5_takes_the_samples_at_its_hard_stops_and_agrees_with_fine_rk4():
    # The sample instants are hard stops of dopri5 (with the reference's jumps); between
    # them u is held, so with a trace row every 0.1 ms each 1 ms interval shows one u.
    scenario = fl.get_scenario(LUGRE).with_values({
        "settings.t_end": 0.3, "settings.dt": 1e-6, "settings.output_rate": 1e4,
        "controller.sample_time": 1e-3,
    })  # fmt: skip
    rk4 = fl.simulate(scenario)
    dopri5 = fl.simulate(scenario, integrator="dopri5")
    u = dopri5["u"][:-1].reshape(-1, 10)  # rows k/1e4 s: ten per sample interval
    np.testing.assert_array_equal(u, np.repeat(u[:, :1], 10, axis=1))
    # RK4 at 1 us against dopri5 at rtol 1e-8 on the same sampled loop: measured 1.2e-9
    # rad over 1 s and ITAE to 2e-7 relative (RK4's first order across sgn(w) dominates).
    assert np.max(np.abs(dopri5["theta"] - rk4["theta"])) < 1e-7
    assert dopri5.metrics.itae == pytest.approx(rk4.metrics.itae, rel=1e-5)
    assert dopri5.metrics.final_a_c_hat == pytest.approx(rk4.metrics.final_a_c_hat, rel=1e-5)


def test_a_sampled_loop_compiled_first_leaves_the_streaming_step_its_own_options(tmp_path):
    # numba compiles a function first met as a callee with the caller's options and
    # caches it so: the loop's fastmath contraction would end up in the streaming
    # observer's step (its step and run then differ in the last bit). A fresh process
    # with empty caches compiles a sampled loop first, then checks the streaming
    # observer's step against its run, to the bit.
    import os
    import subprocess
    import sys

    code = """
import numpy as np
import frictionlab as fl
from frictionlab.observers import StreamingMultiParameterObserver
s = fl.get_scenario("paper-lugre-62.8-adaptive").with_values(
    {"settings.t_end": 0.002, "settings.dt": 1e-5, "controller.sample_time": 1e-3})
fl.simulate(s)
rng = np.random.default_rng(3)
w = 0.5 * np.sin(np.linspace(0, 20, 3000)) + 0.01 * rng.standard_normal(3000)
u = 0.02 * np.sign(w) + 1e-3 * rng.standard_normal(3000)
obs = StreamingMultiParameterObserver(3.8623e-4, 72.0, (1296.0, 5184.0, 100.0), 1e-3)
stepped = np.array([obs.step(a, b) for a, b in zip(w.tolist(), u.tolist())])
obs.reset()
print(np.array_equal(stepped, obs.run(w, u).F_hat))
"""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
           "FRICTIONLAB_KERNEL_DIR": str(tmp_path / "loops")}  # fmt: skip
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         env=env, check=False, timeout=600)  # fmt: skip
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().splitlines()[-1] == "True"


def test_with_dopri5_a_speed_beyond_the_observers_limit_stops_the_run_with_the_limit():
    fp = {"kind": "friedland-park", "k": 500.0, "mu": 2.0}  # |w| <= 2 rad/s at 1 kHz
    scenario = _lugre(**{"controller.sample_time": 1e-3, "compensator": fp,
                         "settings.integrator": "dopri5"})  # fmt: skip
    with pytest.raises(fl.SimulationError, match=r"t = 0\.15\d* s .*speed limit 2 of the"):
        fl.simulate(scenario)
