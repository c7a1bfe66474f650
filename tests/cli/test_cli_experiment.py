"""The ``experiment`` command: files, the simulated axis, and bad input."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from frictionlab.cli import app
from frictionlab.io.logs import read_log

runner = CliRunner()

# The paper's plant and Coulomb level (Table 2), kg·m² and N·m.
AXIS = ["--J", "3.8623e-4", "--Fc", "0.285"]


def test_constant_velocity_writes_the_reference_the_log_and_the_design(tmp_path):
    out = tmp_path / "cv"
    result = runner.invoke(
        app,
        ["experiment", "constant-velocity", *AXIS, "--range", "0.5,2", "--levels", "2",
         "--hold", "0.2", "--set", "friction.Fv=0.018", "--resolution", "1e-5",
         "--input-noise", "1e-3", "--seed", "3", "--out", str(out), "--json"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert payload == json.loads((out / "experiment.json").read_text(encoding="utf-8"))
    names = {p.name for p in out.iterdir()}
    assert {"reference.csv", "reference.mat", "data.csv", "data.mat", "experiment.json",
            "experiment.png", "experiment.svg"} <= names  # fmt: skip
    design = payload["design"]
    assert design["kind"] == "constant-velocity"
    assert [s["velocity"] for s in design["segments"]] == [0.5, -0.5, 2.0, -2.0]
    assert payload["simulated_axis"]["friction"] == {"model": "coulomb", "Fc": 0.285,
                                                     "Fv": 0.018}  # fmt: skip
    assert payload["simulated_axis"]["noise"]["seed"] == 3
    assert read_log(out / "data.mat", payload["columns_position"]).position is not None
    log = read_log(out / "data.csv", payload["columns"])
    assert log.n_samples == design["samples"]
    # 2 s plateau, measured window: the velocity column there is the plateau's speed.
    last = design["segments"][2]
    window = (log.t >= last["settled"]) & (log.t <= last["end"])
    assert np.mean(log.velocity[window]) == pytest.approx(2.0, rel=0.01)
    assert (out / "experiment.png").stat().st_size > 20_000


def test_reference_only_writes_no_log(tmp_path):
    out = tmp_path / "ps"
    result = runner.invoke(app, ["experiment", "pre-sliding", *AXIS, "--reference-only",
                                 "--out", str(out)])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert not (out / "data.csv").exists()
    assert "simulated_axis" not in json.loads((out / "experiment.json").read_text())
    assert "pre-sliding experiment (position drive): 1 segment(s)" in result.stdout


@pytest.mark.parametrize(
    ("args", "words"),
    [
        (["constant-velocity", *AXIS, "--range", "10,1"], "0 < V_MIN < V_MAX"),
        (["constant-velocity", *AXIS, "--range", "0.01"], "--range: '0.01' is not V_MIN,V_MAX"),
        (["constant-velocity", *AXIS, "--range", "1e-9,1"], "at most 6"),
        (["breakaway", *AXIS, "--range", "1,2"], "--range applies to the constant-velocity"),
        (["pre-sliding", *AXIS, "--rate", "1"], "--rate applies to the breakaway"),
        (["constant-velocity", "--J", "1e-3"], "--Fc: required"),
        (["spin", *AXIS], "unknown experiment 'spin'"),
        (["constant-velocity", *AXIS, "--model", "stribeck"], "friction.stribeck.Fs"),
        (["constant-velocity", *AXIS, "--model", "nope"], "nope"),
        (["constant-velocity", *AXIS, "--resolution", "-1"], "resolution must be"),
        (["constant-velocity", *AXIS, "--drive", "torque"], "needs the position loop"),
        (
            ["pre-sliding", *AXIS, "--drive", "torque", "--amplitude", "1e-3"],
            "amplitude applies to the position drive",
        ),
        (["breakaway", *AXIS, "--drive", "sideways"], "drive must be one of position, torque"),
        (
            ["pre-sliding", *AXIS, "--travel", "1"],
            "--travel applies to the constant-velocity and breakaway experiments",
        ),
        (["constant-velocity", *AXIS, "--travel", "0.1"], "travel: the plateaus need"),
        (
            ["breakaway", *AXIS, "--drive", "torque", "--torque-peak", "0.5"],
            "torque_peak must be in (1, 10]",
        ),
    ],
)
def test_bad_input_is_one_error_line_and_exit_2(tmp_path, args, words):
    out = tmp_path / "never"
    result = runner.invoke(app, ["experiment", *args, "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert words in result.stderr
    assert result.stderr.startswith("error: ")
    assert not out.exists()


def test_a_scenario_file_is_the_simulated_axis(tmp_path):
    scenario = tmp_path / "axis.toml"
    scenario.write_text(
        '[plant]\nJ = 2e-3\n[friction]\nmodel = "coulomb"\nFc = 0.5\nFv = 0.01\n'
        '[controller]\nkind = "itae"\nwn = 100.0\n',
        encoding="utf-8",
    )
    out = tmp_path / "br"
    result = runner.invoke(app, ["experiment", "breakaway", "--scenario", str(scenario),
                                 "--repeats", "1", "--ramp-time", "0.5", "--out", str(out),
                                 "--json"])  # fmt: skip
    assert result.exit_code == 0, result.output
    payload = json.loads(result.stdout)
    assert payload["design"]["parameters"]["J"] == 2e-3  # J and Fc from the file
    assert payload["design"]["parameters"]["Fc"] == 0.5
    assert payload["simulated_axis"]["controller"]["wn"] == 100.0
