"""Issue 19, item 1: ``simulate --set controller.sample_time=...`` runs the sampled loop."""

import json

import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab.cli import app

runner = CliRunner()
ARGS = ["simulate", "--scenario", "paper-lugre-62.8-adaptive", "--t-end", "0.3", "--dt", "1e-5"]


def test_simulate_set_sample_time_runs_the_sampled_loop(tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(
        app, [*ARGS, "--out", str(out), "--json", "--set", "controller.sample_time=1e-3",
              "--set", "compensator.sample_time=2e-3"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output.strip().splitlines()[-1])
    assert payload["sampling"] == {"controller_sample_time": 1e-3, "compensator_sample_time": 2e-3}
    scenario = fl.get_scenario("paper-lugre-62.8-adaptive").with_values({
        "settings.t_end": 0.3, "settings.dt": 1e-5, "controller.sample_time": 1e-3,
        "compensator.sample_time": 2e-3,
    })  # fmt: skip
    api = fl.simulate(scenario)
    assert payload["metrics"]["itae"] == pytest.approx(api.metrics.itae, rel=1e-12)
    continuous = fl.simulate(scenario.with_values({"controller.sample_time": None,
                                                   "compensator.sample_time": None}))  # fmt: skip
    assert api.metrics.itae != pytest.approx(continuous.metrics.itae, rel=1e-3)


def test_simulate_set_refuses_a_sample_time_off_the_step_grid(tmp_path):
    result = runner.invoke(
        app, [*ARGS, "--out", str(tmp_path / "x"), "--set", "controller.sample_time=1.5e-5"]
    )
    assert result.exit_code == 2
    assert "--set: controller.sample_time (1.5e-05 s) must be a whole number" in result.output
    assert not (tmp_path / "x").exists()
