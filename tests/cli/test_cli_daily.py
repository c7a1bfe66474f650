"""Day-to-day use of the command line (issue 10): trace formats, JSON, units, help text,
--version, completion, messages."""

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab.cli import app
from frictionlab.io.results import read_trace
from frictionlab.sim.series import SERIES, UNITS

runner = CliRunner()
SHORT = ["-s", "paper-coulomb-62.8-adaptive", "--t-end", "0.2", "--dt", "1e-5"]


@pytest.mark.parametrize("fmt", ["csv", "nc", "mat", "parquet"])
def test_format_writes_the_trace_in_that_format(tmp_path, fmt):
    out = tmp_path / "o"
    result = runner.invoke(app, ["simulate", *SHORT, "--out", str(out), "--format", fmt])
    assert result.exit_code == 0, result.output
    files = sorted(p.name for p in out.iterdir())
    assert files == sorted([".frictionlab-output", "figure.png", "metrics.json", f"trace.{fmt}"])
    stored = read_trace(out / f"trace.{fmt}")
    # The fixed series, then the adaptive observer's states with their declared units
    # (issue 16, item 6), in every format; CSV's from the blocks' declarations.
    observer = {"compensator_w_hat": "rad/s", "compensator_a_c_hat": "rad/s²"}
    assert list(stored.series) == [*SERIES, *observer]
    assert stored.units == {**{n: UNITS[n] for n in SERIES}, **observer}
    np.testing.assert_array_equal(stored.series["compensator_a_c_hat"], stored.series["a_c_hat"])
    assert stored.series["t"][-1] == pytest.approx(0.2)
    assert f"trace.{fmt}" in result.output


def test_netcdf_is_the_default_above_the_size_and_says_so(tmp_path, monkeypatch):
    import frictionlab.io.results as results

    # 0.2 s at 1 kHz: 201 samples x 13 series (11, and the observer's w_hat and a_c_hat
    # states since issue 16) = 2613 values, above a limit of 1000.
    monkeypatch.setattr(results, "CSV_MAX_VALUES", 1000)
    out = tmp_path / "o"
    result = runner.invoke(app, ["simulate", *SHORT, "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "trace.nc").exists() and not (out / "trace.csv").exists()
    assert "trace.nc: netCDF, the default for a trace of 2.61e+03 values" in result.output
    assert "--format csv" in result.output
    forced = runner.invoke(app, ["simulate", *SHORT, "--out", str(out), "--format", "csv"])
    assert forced.exit_code == 0 and (out / "trace.csv").exists()


def test_help_states_the_size_netcdf_is_the_default_above():
    from frictionlab.io.results import CSV_MAX_VALUES

    text = runner.invoke(app, ["simulate", "--help"], terminal_width=200).output
    assert f"more than {CSV_MAX_VALUES:.0e}".replace("e+0", "e") in text  # "more than 4e6"


def test_unknown_format_is_refused_before_simulating(tmp_path, monkeypatch):
    import frictionlab.sim.engine as engine

    ran = []
    monkeypatch.setattr(engine, "simulate", lambda *a, **k: ran.append(1))
    result = runner.invoke(
        app, ["simulate", *SHORT, "--out", str(tmp_path / "o"), "--format", "xls"]
    )
    assert result.exit_code == 2
    assert "error: --format must be one of csv, nc, mat, parquet; got 'xls'" in result.output
    assert not ran and not (tmp_path / "o").exists()


def test_printed_metrics_carry_units(tmp_path):
    result = runner.invoke(app, ["simulate", *SHORT, "--out", str(tmp_path / "o")])
    assert result.exit_code == 0
    lines = {line.split()[0]: line for line in result.output.splitlines() if line.startswith("  ")}
    assert lines["itae"].endswith(" rad·s²")
    assert lines["iae"].endswith(" rad·s")
    assert lines["max_abs_error"].endswith(" rad")
    assert lines["final_a_c_hat"].endswith(" rad/s²")
    assert lines["a_c_hat_overshoot_percent"].endswith(" %")


def test_simulate_json_is_one_object_with_the_metrics(tmp_path):
    out = tmp_path / "o"
    result = runner.invoke(app, ["simulate", *SHORT, "--out", str(out), "--json"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output)  # the whole output is one JSON object
    assert payload["metrics"] == json.loads((out / "metrics.json").read_text())
    assert payload["metric_units"]["itae"] == "rad·s²"
    assert payload["scenario"] == "paper-coulomb-62.8-adaptive"
    assert payload["settings"]["dt"] == 1e-5 and payload["trace_format"] == "csv"
    assert payload["files"] == [str(out / n) for n in ("metrics.json", "trace.csv", "figure.png")]
    # The same numbers as the API.
    api = fl.simulate(fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=0.2, dt=1e-5)
    assert payload["metrics"]["itae"] == api.metrics.itae


def test_compare_json_is_one_object_with_every_run(tmp_path):
    args = ["compare", "coulomb-62.8", "--t-end", "0.1", "--dt", "1e-5", "--jobs", "1"]
    result = runner.invoke(app, [*args, "--out", str(tmp_path / "o"), "--json"])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output)
    assert list(payload["runs"]) == [
        f"paper-coulomb-62.8-{m}" for m in ("none", "fixed", "adaptive")
    ]
    assert payload["runs"]["paper-coulomb-62.8-none"]["final_a_c_hat"] is None
    assert payload["metric_units"]["iae"] == "rad·s"
    text = runner.invoke(app, [*args, "--out", str(tmp_path / "p")])
    assert "rad·s²" in text.output and "rad·s " in text.output


COMMANDS = [
    "scenarios",
    "compare",
    "models",
    "simulate",
    "design",
    "stability",
    "reproduce",
    "sweep",
]


@pytest.mark.parametrize("command", [[], *([c] for c in COMMANDS)])
def test_help_has_no_stray_types_and_fills_its_lines(command):
    result = runner.invoke(app, [*command, "--help"], terminal_width=80)
    assert result.exit_code == 0
    assert "<bool>" not in result.output
    # Description paragraphs (between "Usage:" and the first section) are re-wrapped to
    # the width: no line ends early while the next word would have fitted.
    body = result.output.split("\n\n")
    for paragraph in body[1:]:
        if paragraph.lstrip().endswith(":") or re.match(r"\s*\w+:\n", paragraph):
            break  # "Options:", "Arguments:", "Commands:"
        lines = paragraph.splitlines()
        for line, following in zip(lines, lines[1:], strict=False):
            next_word = following.split()[0]
            assert len(line) + 1 + len(next_word) > 78, (line, following)


def test_version():
    result = runner.invoke(app, ["--version"])
    assert result.exit_code == 0
    assert result.output == f"frictionlab {fl.__version__}\n"


def test_shell_completion_is_offered():
    result = runner.invoke(app, ["--help"])
    assert "--install-completion" in result.output and "--show-completion" in result.output
    script = subprocess.run(
        [sys.executable, "-m", "frictionlab", "--show-completion", "bash"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert script.returncode == 0, script.stderr[-2000:]
    # A bash completion function bound to the command's name.
    assert "complete -o default -F _frictionlab_completion frictionlab" in script.stdout


def test_a_folder_given_as_scenario_file_says_so(tmp_path):
    (tmp_path / "a.toml").write_text("")
    result = runner.invoke(app, ["simulate", str(tmp_path), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert result.output == (
        f"error: scenario file {tmp_path} is a folder, not a TOML file; its TOML files: a.toml\n"
    )


def test_gain_ranges_are_written_one_way():
    # L = 1296: wn = 36 rad/s, so K = 2 zeta wn lies in [2e-6 * 36, 2e6 * 36] for the
    # supported zeta in [1e-6, 1e6] (analysis._validate.ZETA_RANGE).
    k = runner.invoke(app, ["design", "--K", "-1", "--L", "1296"])
    assert k.exit_code == 2
    assert k.output.startswith("error: --K must be a finite number in [7.2e-05, 7.2e+07] ")
    # L's range is the square of WN_RANGE = [1e-100, 1e100], written the same way.
    lo = runner.invoke(app, ["design", "--K", "72", "--L", "-5"])
    assert lo.output == "error: --L must be a finite number in [1e-200, 1e+200]; got -5.0\n"
    st = runner.invoke(app, ["stability", "--K", "0", "--L", "1296"])
    assert st.output.startswith("error: --K must be a finite number in [7.2e-05, 7.2e+07] ")


def test_json_with_the_convergence_check(tmp_path):
    args = ["simulate", "-s", "paper-coulomb-62.8-adaptive", "--t-end", "0.1", "--dt", "2e-5"]
    result = runner.invoke(app, [*args, "--check-convergence", "--json", "--out", str(tmp_path)])
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output)
    conv = payload["convergence"]
    assert set(conv["relative_change"]) == set(payload["metrics"])
    assert isinstance(conv["metrics_converged"], bool)
    assert str(tmp_path / "convergence.txt") in payload["files"]
