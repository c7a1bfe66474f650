"""Edges of a run: trace rows and t_end, references at the last sample, unstable loops."""

import numpy as np
import pytest

import frictionlab as fl


def test_trace_always_ends_at_t_end():
    scenario = fl.get_scenario("paper-coulomb-62.8-adaptive")
    result = fl.simulate(scenario, t_end=2.0, dt=1e-5, output_rate=0.7)  # 1/0.7 s samples
    np.testing.assert_allclose(result.t, [0.0, 1e-5 * 142857, 2.0])
    one_sample = fl.simulate(scenario, t_end=0.01, dt=1e-4, output_rate=10.0)
    np.testing.assert_allclose(one_sample.t, [0.0, 0.01])  # start and end only


def test_last_sample_keeps_the_last_steps_reference():
    # The square wave jumps at t = 20 s exactly; no step follows, so the last sample
    # (and the error metrics) must not show the next half period.
    scenario = fl.get_scenario("paper-lugre-62.8-none").model_copy(
        update={"controller": fl.ITAEPID(wn=62.8, prefilter=False)}
    )
    result = fl.simulate(scenario, t_end=10.0, dt=1e-5)
    assert result["r"][-1] == -0.02  # held since 5 s; +0.02 starts only after 10 s
    theta_end = result["theta"][-1]
    assert abs(theta_end + 0.02) < 0.01  # the axis sits near -0.02 rad (hunting)
    assert result["e"][-1] == pytest.approx(-0.02 - theta_end)  # not +0.02 - theta
    # The fine-grid maximum is the jump at 5 s, which the trace also holds.
    assert result.metrics.max_abs_error == pytest.approx(np.abs(result["e"]).max(), rel=1e-3)


def test_unstable_loop_is_an_error_not_an_infinite_metric():
    # Pure integral control of an inertia: a double integrator with an integrator in the
    # loop, unstable for any Ki > 0; the state grows like exp(t (Ki/J)^(1/3)).
    scenario = fl.Scenario(
        plant=fl.Plant(J=3.8623e-4),
        friction=fl.Coulomb(Fc=0.285),
        controller=fl.PID(Kp=0.0, Ki=1e3, Kd=0.0, prefilter=False),
        reference=fl.Step(amplitude=0.01),
        settings=fl.SimulationSettings(t_end=8.0, dt=1e-4),
    )
    with pytest.raises(fl.SimulationError, match="unstable|non-finite"):
        fl.simulate(scenario)


@pytest.mark.parametrize(
    ("kwargs", "pattern"),
    [
        ({"t_end": 2.6, "dt": 1.0}, "whole number of steps"),
        ({"t_end": 1e4, "dt": 1e-6, "output_rate": 1e6}, "trace samples"),
        ({"t_end": 1e5, "dt": 1e-6}, "steps; at most"),
    ],
)
def test_settings_out_of_range(kwargs, pattern):
    with pytest.raises(fl.ParameterError, match=pattern):
        fl.SimulationSettings(**kwargs)


def test_huge_itae_bandwidth_names_the_controller():
    with pytest.raises(fl.ParameterError, match=r"controller: .*wn = 1e\+200"):
        fl.Scenario(
            plant=fl.Plant(J=1e-3), friction=fl.Coulomb(Fc=0.1), controller=fl.ITAEPID(wn=1e200)
        )


def test_convergence_check_compares_positions_on_mismatched_grids():
    scenario = fl.get_scenario("paper-lugre-62.8-adaptive")
    # dt = 6e-6 s: samples every 167 steps at dt and 333 at dt/2, so the grids differ.
    report = fl.check_convergence(scenario.with_settings(t_end=0.3, dt=6e-6, output_rate=1e3))
    assert report.max_position_difference > 0
    # docs/architecture.md promises the metrics agree to about 0.1 % between dt and dt/2;
    # measured 5.7e-6 here.
    assert report.relative_change["itae"] < 1e-3


def test_convergence_summary_says_what_the_numbers_support():
    import dataclasses

    scenario = fl.get_scenario("paper-lugre-62.8-adaptive").with_settings(t_end=0.1, dt=1e-5)
    report = fl.check_convergence(scenario)
    amplitude = 0.02  # the paper's square wave, rad
    # The same runs, read with made-up drifts and changes on each side of the thresholds.
    close = dataclasses.replace(report, max_position_difference=1e-4 * amplitude)
    assert "trajectories agree to 1.0e-04 of the amplitude" in close.summary()
    drifting = dataclasses.replace(report, max_position_difference=0.5 * amplitude)
    assert "trajectories drift apart (5.0e-01" in drifting.summary()
    assert "compare metrics, not late trajectories" in drifting.summary()
    changes = {**report.relative_change, "iae": 0.2}
    coarse = dataclasses.replace(drifting, relative_change=changes)
    text = coarse.summary()
    assert "metrics NOT converged at tolerance 0.01 (largest change: iae, 2.00e-01)" in text
    assert "try dt = 2.5e-06 s" in text and "compare metrics" not in text
