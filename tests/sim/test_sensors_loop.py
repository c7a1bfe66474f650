"""The sensors wired into the sampled loop: the scenario's ``[sensor]`` table, its checks
against the sample time and the run, and what the loop does with the measurement."""

from __future__ import annotations

import numpy as np
import pytest

from frictionlab.control.pid import ITAEPID
from frictionlab.errors import ParameterError
from frictionlab.friction.models import Coulomb
from frictionlab.observers.compensators import NoCompensation
from frictionlab.plant import Plant
from frictionlab.sim import run_batch
from frictionlab.sim.engine import simulate
from frictionlab.sim.paper import get_scenario
from frictionlab.sim.scenario import Scenario, SimulationSettings
from frictionlab.sim.sensors import Sensor

TS = 1e-3


def _frictionless(sensor: dict | None = None) -> Scenario:
    """The paper's axis and ITAE PID (wn = 62.8) at 1 kHz with no friction and no
    compensation, 0.3 s of the square wave's first level (the reference's step at 0)."""
    return Scenario(
        name="frictionless-1khz",
        plant=Plant(J=3.8623e-4),
        friction=Coulomb(Fc=0.0),
        controller=ITAEPID(wn=62.8, sample_time=TS),
        compensator=NoCompensation(),
        settings=SimulationSettings(t_end=0.3, dt=1e-5),
        sensor=Sensor(**(sensor or {})),
    )


def test_predictor_gives_back_the_undelayed_loop_for_a_frictionless_plant():
    """Frictionless plant, no compensation (F = F_hat = 0): under the zero-order hold the
    predictor's model is the plant itself (RK4 integrates the constant acceleration of a
    sample interval exactly), so the loop with a 5-sample delay and the predictor is the
    undelayed loop to rounding (1e-11 rad on a 0.02 rad motion); without the predictor
    the delay changes the run by far more."""
    ideal = simulate(_frictionless())
    delayed = simulate(_frictionless({"delay": 5 * TS}))
    predicted = simulate(_frictionless({"delay": 5 * TS, "predictor": True}))
    assert np.allclose(predicted["theta"], ideal["theta"], rtol=0, atol=1e-11)
    assert np.allclose(predicted["u"], ideal["u"], rtol=0, atol=1e-9)
    assert np.max(np.abs(delayed["theta"] - ideal["theta"])) > 1e-4
    assert delayed.metrics.itae > 1.05 * ideal.metrics.itae
    assert abs(predicted.metrics.itae / ideal.metrics.itae - 1) < 1e-8


def test_dotted_sensor_paths_set_one_effect_as_a_table_does():
    """``with_values({"sensor.delay": ...})`` (and so ``--set sensor.delay=...``) on a
    scenario without a ``[sensor]`` table: the default sensor is a table of its own."""
    base = _frictionless()
    assert base.sensor.is_ideal
    dotted = base.with_values({"sensor.delay": 5 * TS, "sensor.predictor": True})
    assert dotted.sensor == Sensor(delay=5 * TS, predictor=True)
    assert dotted == base.with_values({"sensor": {"delay": 5 * TS, "predictor": True}})


def test_noise_is_the_same_in_worker_processes_and_in_this_one():
    """The seeded noise is a function of (seed, sample): a run in a batch's worker
    process gives this process's metrics exactly; another seed another run."""
    base = get_scenario("paper-lugre-62.8-adaptive").with_values(
        {"controller.sample_time": TS, "settings.t_end": 0.2, "settings.dt": 1e-5}
    )
    noisy = base.with_values({"sensor": {"velocity_noise": 0.01, "seed": 3}})
    other = base.with_values({"sensor": {"velocity_noise": 0.01, "seed": 4}})
    here = simulate(noisy)
    there, there_other = run_batch([noisy, other], jobs=2, progress=False)
    assert here.metrics == there.metrics
    assert np.array_equal(here["a_c_hat"], there["a_c_hat"])
    assert there_other.metrics.final_a_c_hat != there.metrics.final_a_c_hat


def test_a_sensor_needs_the_sampled_loop():
    base = get_scenario("paper-lugre-62.8-adaptive")
    with pytest.raises(ParameterError, match="sensor: the sensors act in the sampled loop"):
        base.with_values({"sensor": {"delay": 1e-3}})


@pytest.mark.parametrize(
    ("sensor", "needle"),
    [
        ({"delay": 1.5e-3}, "sensor.delay: 0.0015 s is not a whole number of sample times "
         "controller.sample_time = 0.001 s"),
        ({"delay": 0.3}, "sensor.delay: 0.3 s is not shorter than the run, settings.t_end = 0.3 s"),
        ({"delay": -1e-3}, "sensor.delay: Input should be greater than or equal to 0"),
        ({"velocity": "tracking", "velocity_bandwidth": 2500.0},
         "use velocity_bandwidth < 2000 rad/s"),
        ({"velocity_noise": -1.0}, "sensor.velocity_noise"),
        ({"counts_per_rev": 0}, "sensor.counts_per_rev"),
        ({"count_per_rev": 10}, "sensor.count_per_rev: unknown parameter; allowed: counts_per_rev"),
    ],
)  # fmt: skip
def test_a_scenarios_sensor_is_refused_naming_the_keys(sensor, needle):
    base = _frictionless()
    with pytest.raises(ParameterError) as info:
        base.with_values({"sensor": sensor})
    assert needle in str(info.value)


def test_a_sensor_table_in_a_scenario_file(tmp_path):
    from frictionlab.io import load_scenario

    path = tmp_path / "axis.toml"
    path.write_text(
        'name = "axis"\n[plant]\nJ = 3.8623e-4\n[friction]\nmodel = "coulomb"\nFc = 0.285\n'
        '[controller]\nkind = "itae"\nwn = 62.8\nsample_time = 1e-3\n'
        "[settings]\nt_end = 1.0\ndt = 1e-5\n"
        '[sensor]\ncounts_per_rev = 4096\nvelocity = "tracking"\nvelocity_bandwidth = 300.0\n'
        "delay = 2e-3\npredictor = true\n",
        encoding="utf-8",
    )
    scenario = load_scenario(path)
    assert scenario.sensor == Sensor(
        counts_per_rev=4096, velocity="tracking", velocity_bandwidth=300.0, delay=2e-3,
        predictor=True,
    )  # fmt: skip
    path.write_text(path.read_text().replace("2e-3", "2.5e-3"), encoding="utf-8")
    with pytest.raises(ParameterError, match=r"axis.toml: sensor.delay: 0.0025 s"):
        load_scenario(path)


def test_a_delay_longer_than_two_steps_does_not_stop_the_compile_run():
    """A new loop is compiled by a run of two steps (sim/_precompile.py, run_batch's
    workers), which a delay longer than two steps would fail: that run takes the ideal
    sensor, whose loop is the same module."""
    from frictionlab.sim import _precompile
    from frictionlab.sim._inputs import loop_inputs

    scenario = _frictionless({"delay": 5 * TS, "velocity_noise": 0.01})
    with pytest.raises(ParameterError, match="sensor.delay: 0.005 s is not shorter than the run"):
        simulate(scenario, t_end=2 * scenario.settings.dt)
    stand_in = _precompile.two_step_scenario(scenario)
    assert stand_in.sensor.is_ideal and stand_in.settings == scenario.settings
    assert loop_inputs(stand_in).layout == loop_inputs(scenario).layout
    _precompile.warm_run(scenario)  # no error
