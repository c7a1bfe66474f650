"""The ``scenarios``, ``simulate`` and ``compare`` commands."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab.cli import app
from frictionlab.sim.series import SERIES

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def test_scenarios_lists_the_nine_paper_cases_and_friedland_park():
    result = runner.invoke(app, ["scenarios"])
    assert result.exit_code == 0
    for case in ("coulomb-62.8", "lugre-62.8", "lugre-220"):
        for mode in ("none", "fixed", "adaptive", "friedland-park"):
            assert f"paper-{case}-{mode}" in result.output


def test_simulate_builtin_writes_metrics_trace_and_figure(tmp_path):
    out = tmp_path / "run"
    result = runner.invoke(
        app,
        ["simulate", "--scenario", "paper-coulomb-62.8-adaptive", "--out", str(out),
         "--t-end", "0.5", "--dt", "1e-5"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    metrics = json.loads((out / "metrics.json").read_text())
    assert set(metrics) == {
        "itae", "iae", "rms_error", "max_abs_error", "final_a_c_hat",
        "a_c_hat_settling_time", "a_c_hat_overshoot_percent",
    }  # fmt: skip
    header = (out / "trace.csv").read_text().splitlines()[0].split(",")
    assert header == [*SERIES, "compensator_w_hat", "compensator_a_c_hat"]
    table = np.genfromtxt(out / "trace.csv", delimiter=",", names=True)
    assert table["t"][-1] == pytest.approx(0.5)
    assert (out / "figure.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # The CLI and the API give the same numbers.
    api = fl.simulate(fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=0.5, dt=1e-5)
    assert metrics["itae"] == pytest.approx(api.metrics.itae, rel=1e-12)


def test_toml_file_is_the_builtin_scenario():
    from_file = fl.load_scenario(ROOT / "scenarios" / "paper-lugre-62.8-adaptive.toml")
    builtin = fl.get_scenario("paper-lugre-62.8-adaptive")
    assert from_file.model_dump(exclude={"description"}) == builtin.model_dump(
        exclude={"description"}
    )


def test_user_scenario_file_runs(tmp_path):
    path = ROOT / "scenarios" / "my-axis-stribeck-fixed.toml"
    result = runner.invoke(app, ["simulate", str(path), "--out", str(tmp_path), "--t-end", "0.2"])
    assert result.exit_code == 0, result.output
    assert json.loads((tmp_path / "metrics.json").read_text())["final_a_c_hat"] == pytest.approx(
        0.45 / 2.0e-3  # the fixed model's Fc_hat / J
    )


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            ("J = 3.8623e-4", "J = 3.8623e-4\nmass = 2.0"),
            "plant.mass: unknown parameter; allowed: J, theta0, w0 ",
        ),
        # Inside a discriminated union the allowed keys are those of the tagged member.
        (
            ("sigma0 = 3.5e4", "sigma_0 = 3.5e4"),
            "friction.lugre.sigma_0: unknown parameter; allowed: Fc, Fs, ws, Fv, model, sigma0,",
        ),
        (("Fc = 0.285", 'Fc = "a lot"'), "friction.lugre.Fc: must be a number, not a string"),
        (("K = 72.0", "K = -72.0"), "compensator.adaptive.K: Input should be greater than 0"),
        (("dt = 1e-6", "dt = 30.0"), "settings: dt (30.0 s) must be <= t_end"),
        (('model = "lugre"', 'model = "no-such-model"'), "friction: Input tag 'no-such-model'"),
        (("wn = 62.8  ", "wn = nan  "), "controller.itae.wn: must be a finite number"),
        (("[plant]", "[plant"), "invalid TOML"),
        # Values pydantic would quietly convert are refused.
        (("J = 3.8623e-4", "J = true"), "plant.J: must be a number, not a boolean (got True)"),
        (("Fs = 0.335", 'Fs = "0.335"'), "friction.lugre.Fs: must be a number, not a string"),
    ],
)
def test_bad_scenario_file_names_the_key(tmp_path, edit, message):
    text = (ROOT / "scenarios" / "paper-lugre-62.8-adaptive.toml").read_text()
    assert edit[0] in text
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(edit[0], edit[1], 1))
    result = runner.invoke(app, ["simulate", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert message in result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "o").exists()


def test_error_line_is_the_one_the_readme_shows(tmp_path, monkeypatch):
    readme = (ROOT / "README.md").read_text()
    shown = next(line for line in readme.splitlines() if line.startswith("error: bad.toml: "))
    text = (ROOT / "scenarios" / "paper-lugre-62.8-adaptive.toml").read_text()
    monkeypatch.chdir(tmp_path)
    Path("bad.toml").write_text(text.replace("K = 72.0", "K = -72.0", 1))
    result = runner.invoke(app, ["simulate", "bad.toml", "--out", "o"])
    assert result.exit_code == 2
    assert result.output.strip() == shown


def test_unknown_scenario_and_bad_options_fail_cleanly(tmp_path):
    result = runner.invoke(app, ["simulate", "--scenario", "paper-nope", "--out", str(tmp_path)])
    assert result.exit_code == 2
    assert "unknown scenario 'paper-nope'" in result.output
    result = runner.invoke(
        app, ["simulate", "--scenario", "paper-lugre-220-none", "--dt", "0", "--out", str(tmp_path)]
    )
    assert result.exit_code == 2
    assert "dt: Input should be greater than 0" in result.output
    result = runner.invoke(app, ["simulate", "--out", str(tmp_path)])
    assert result.exit_code == 2
    result = runner.invoke(app, ["simulate", str(tmp_path / "missing.toml")])
    assert result.exit_code == 2
    assert "does not exist" in result.output


def test_check_convergence_reports_every_metric(tmp_path):
    result = runner.invoke(
        app,
        ["simulate", "--scenario", "paper-lugre-62.8-adaptive", "--out", str(tmp_path),
         "--t-end", "1.0", "--dt", "2e-6", "--check-convergence"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    report = (tmp_path / "convergence.txt").read_text()
    for name in ("itae", "iae", "rms_error", "max_abs_error", "final_a_c_hat"):
        assert name in report
    assert "max |theta(dt) - theta(dt/2)|" in report
    assert "convergence check of paper-lugre-62.8-adaptive" in report


def test_simulate_replaces_its_folder_whole_and_refuses_a_foreign_one(tmp_path):
    out = tmp_path / "run"
    args = ["simulate", "--out", str(out), "--t-end", "0.1", "--dt", "1e-5"]
    first = runner.invoke(app, [*args, "-s", "paper-lugre-62.8-adaptive", "--check-convergence"])
    assert first.exit_code == 0, first.output
    assert (out / "convergence.txt").exists()
    second = runner.invoke(app, [*args, "-s", "paper-coulomb-62.8-none"])
    assert second.exit_code == 0, second.output
    # No file of the first run is left beside the second's (the old convergence.txt).
    assert sorted(p.name for p in out.iterdir()) == sorted(
        [".frictionlab-output", "figure.png", "metrics.json", "trace.csv"]
    )
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep")
    result = runner.invoke(
        app, ["simulate", "-s", "paper-coulomb-62.8-none", "--out", str(foreign)]
    )
    assert result.exit_code == 2
    assert "--out: refusing to replace" in result.output and "Traceback" not in result.output
    assert [p.name for p in foreign.iterdir()] == ["notes.txt"]
    result = runner.invoke(app, ["compare", "lugre-62.8", "--out", str(foreign)])
    assert result.exit_code == 2 and "--out: refusing to replace" in result.output


def test_simulate_says_the_trace_rate_it_used(tmp_path):
    args = ["simulate", "-s", "paper-coulomb-62.8-none", "--t-end", "0.01", "--dt", "1e-5"]
    exact = runner.invoke(app, [*args, "--out", str(tmp_path / "a"), "--output-rate", "5e3"])
    assert "trace at 5000 Hz" in exact.output and "rounded" not in exact.output
    # 1 / (3e4 Hz * 1e-5 s) = 3.33 steps per sample: every 3rd step, 33 333 Hz.
    rounded = runner.invoke(app, [*args, "--out", str(tmp_path / "b"), "--output-rate", "3e4"])
    assert "trace at 33333.3 Hz (--output-rate 30000 Hz rounded" in rounded.output
    # Above 1 / dt: every step, 1e5 Hz.
    capped = runner.invoke(app, [*args, "--out", str(tmp_path / "c"), "--output-rate", "2e6"])
    assert "trace at 100000 Hz (--output-rate 2e+06 Hz rounded" in capped.output


def test_out_below_a_file_is_refused_before_simulating(tmp_path, monkeypatch):
    import frictionlab.sim.engine as engine

    (tmp_path / "afile").write_text("x")
    ran = []
    monkeypatch.setattr(engine, "simulate", lambda *a, **k: ran.append(1))
    result = runner.invoke(
        app, ["simulate", "-s", "paper-coulomb-62.8-none", "--out", str(tmp_path / "afile" / "s")]
    )
    assert result.exit_code == 2, result.output
    assert "--out: cannot create" in result.output and "is not a folder" in result.output
    assert not ran  # refused before any simulating


def test_unknown_friction_model_message_is_whole(tmp_path):
    text = (ROOT / "scenarios" / "paper-lugre-62.8-adaptive.toml").read_text()
    path = tmp_path / "bad.toml"
    path.write_text(text.replace('model = "lugre"', 'model = "no-such-model"', 1))
    result = runner.invoke(app, ["simulate", str(path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    # The message lists every registered model and ends with the last in both its quotes.
    from frictionlab.friction import FRICTION_MODELS

    assert "expected tags: 'coulomb', 'stribeck', 'lugre'" in result.output
    assert result.output.rstrip().endswith(f"'{FRICTION_MODELS.names()[-1]}'")


def test_compare_writes_one_figure_for_three_modes(tmp_path):
    result = runner.invoke(
        app, ["compare", "lugre-62.8", "--t-end", "0.3", "--dt", "1e-5", "--out", str(tmp_path)]
    )
    assert result.exit_code == 0, result.output
    metrics = json.loads((tmp_path / "metrics.json").read_text())
    assert list(metrics) == [f"paper-lugre-62.8-{m}" for m in ("none", "fixed", "adaptive")]
    assert (tmp_path / "figure.png").stat().st_size > 10_000
    assert (tmp_path / "figure.svg").read_text().lstrip().startswith("<?xml")
