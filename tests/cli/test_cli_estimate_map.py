"""The ``estimate-map`` command on recorder exports, and ``estimate`` with unit options."""

import json
import math
import tomllib
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from frictionlab.cli import app
from frictionlab.sim import Scenario

runner = CliRunner()
ROOT = Path(__file__).resolve().parents[2]
# Table 2's Stribeck map (N·m, rad/s, N·m·s/rad); the runs are written in rpm.
FC, FS, WS, FV = 0.285, 0.335, 0.01, 0.018
RPM = 60.0 / (2.0 * math.pi)
SPEEDS = np.geomspace(0.003, 1.0, 7)  # rad/s


def friction(v):
    return (FC + (FS - FC) * np.exp(-((v / WS) ** 2))) * np.sign(v) + FV * v


def write_run(path, speed, seed):
    """One constant-velocity run as a drive exports it: preamble, units row, ';', commas."""
    rng = np.random.default_rng(seed)
    t = np.arange(400) * 1e-3
    v = speed * (1 - np.exp(-t / 0.01)) + rng.normal(0, 1e-3 * abs(speed), t.size)
    u = friction(speed) + rng.normal(0, 2e-3, t.size)
    rows = [
        f"{1e3 * a:.0f};{b * RPM:.6f};{c:.6f};".replace(".", ",")
        for a, b, c in zip(t, v, u, strict=True)
    ]
    header = ["Axis:;1", "Trace:;constant velocity", "time;speed;torque;", "ms;rpm;Nm;"]
    path.write_text("\n".join(header + rows) + "\n", encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("runs")
    speeds = np.concatenate([-SPEEDS[::-1], SPEEDS])
    return [write_run(folder / f"run{i:02d}.csv", s, i) for i, s in enumerate(speeds)]


@pytest.fixture(scope="module")
def mapped(runs, tmp_path_factory):
    out = tmp_path_factory.mktemp("map") / "out"
    args = ["estimate-map", *map(str, runs), "--columns", "time=time,velocity=speed,input=torque",
            "--out", str(out), "--json"]  # fmt: skip
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    return out, result


def test_json_on_stdout_is_map_json_with_the_stribeck_map_selected(mapped):
    out, result = mapped
    data = json.loads(result.stdout)
    assert data == json.loads((out / "map.json").read_text(encoding="utf-8"))
    assert data["selected"] == "stribeck" and len(data["points"]) == 14
    p = data["models"]["stribeck"]["parameters"]
    # 14 plateaus of 320 samples with 2e-3 N·m noise: well within 5 % (the std is ~0.1 %)
    for name, true in (("Fc", FC), ("Fs", FS), ("ws", WS), ("Fv", FV)):
        assert p[name]["value"] == pytest.approx(true, rel=0.05), name
    assert p["ws"]["unit"] == "rad/s"
    assert data["sources"][0]["units"] == {"time": "ms", "velocity": "rpm", "input": "Nm"}
    assert data["sources"][0]["metadata"] == {"Axis": "1", "Trace": "constant velocity"}
    # velocities are in SI (rad/s), not in the file's rpm
    assert max(abs(pt["velocity"]) for pt in data["points"]) == pytest.approx(1.0, rel=0.01)


def test_the_outputs_and_the_table_load_in_a_scenario(mapped):
    out, _ = mapped
    assert {p.name for p in out.iterdir()} >= {"map.json", "friction.toml", "map.png", "map.svg"}
    table = tomllib.loads((out / "friction.toml").read_text(encoding="utf-8"))
    data = tomllib.loads((ROOT / "scenarios" / "my-axis-stribeck-fixed.toml").read_text())
    data["friction"] = table["friction"]
    assert Scenario.from_dict(data).friction.model == "stribeck"
    svg = (out / "map.svg").read_text(encoding="utf-8")
    for name in ("coulomb", "stribeck", "tanh", "asymmetric"):
        assert f'id="map-{name}' in svg


def test_the_summary_names_the_units_the_selection_and_the_rule(runs, tmp_path):
    args = ["estimate-map", *map(str, runs), "--columns",
            "time=0,velocity=1,input=2", "--models", "coulomb,stribeck", "--out",
            str(tmp_path / "o")]  # fmt: skip
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "units read: time ms, velocity rpm, input Nm" in result.stdout
    assert "transient cut: the first 20 % of each plateau (the default" in result.stdout
    assert "selected: stribeck by BIC" in result.stdout
    assert "Kass & Raftery 1995" in result.stdout


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--models", "coulomb,viscous-only"], "unknown model 'viscous-only'"),
        (["--settle", "-1"], "--settle must be a finite time >= 0 s"),
        (["--settle", "10"], "a static map needs at least 2 plateaus; found 0"),
    ],
)
def test_bad_input_is_one_error_line_exit_2(runs, tmp_path, extra, message):
    args = ["estimate-map", *map(str, runs[:3]), "--columns", "time=0,velocity=1,input=2",
            "--out", str(tmp_path / "o"), *extra]  # fmt: skip
    result = runner.invoke(app, args)
    assert result.exit_code == 2, result.output
    assert message in result.stderr
    assert not (tmp_path / "o").exists()


def test_a_log_without_an_input_column_is_refused(runs, tmp_path):
    result = runner.invoke(app, ["estimate-map", str(runs[0]), "--columns",
                                 "time=0,velocity=1", "--out", str(tmp_path / "o")])  # fmt: skip
    assert result.exit_code == 2
    assert "needs the velocity and the input" in result.stderr


def test_estimate_reads_the_units_too(tmp_path):
    # A sine velocity in deg/s with its time in ms: estimate converts both to SI.
    t = np.arange(4000) * 1e-3
    w = 0.5 * np.sin(2 * math.pi * t)
    u = 3.8623e-4 * np.gradient(w, t) + 0.285 * np.sign(w) + 0.018 * w
    path = tmp_path / "sine.csv"
    lines = ["t;w;u", "ms;deg/s;Nm"] + [
        f"{1e3 * a:.0f};{math.degrees(b):.9f};{c:.9f}" for a, b, c in zip(t, w, u, strict=True)
    ]
    path.write_text("\n".join(lines) + "\n")
    out = tmp_path / "est"
    result = runner.invoke(app, ["estimate", str(path), "--columns", "time=t,velocity=w,input=u",
                                 "--observers", "none", "--inertia", "3.8623e-4", "--out", str(out),
                                 "--json"])  # fmt: skip
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["log"]["units_read"] == {"time": "ms", "velocity": "deg/s", "input": "Nm"}
    coulomb = data["least_squares"]["coulomb"]["value"]
    assert coulomb == pytest.approx(0.285, rel=0.05)  # the log's own Fc, in N·m
