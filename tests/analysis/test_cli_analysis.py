"""`design` and `stability` commands, registered on a fresh Typer app."""

import json
import math

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from frictionlab.analysis import periodic_decay_rate
from frictionlab.cli.analysis import register

runner = CliRunner()


@pytest.fixture(scope="module")
def app():
    app = typer.Typer()
    register(app)
    return app


def _json(app, *args):
    result = runner.invoke(app, [*args, "--json"])
    assert result.exit_code == 0, result.output
    return json.loads(result.stdout)  # the whole of stdout is one JSON object


def test_design_from_specs_json(app):
    d = _json(app, "design", "--settling-time", "0.17", "--overshoot", "0")
    assert {"K", "L", "zeta", "wn", "settling_time", "overshoot_percent"} <= d.keys()
    assert d["zeta"] == 1.0 and d["settling_time"] == pytest.approx(0.17)  # (66)
    assert d["K"] == pytest.approx(12 / 0.17)  # K = 2ωn, ωn = 6/Ts


def test_design_damping_and_inverse_agree(app):
    a = _json(app, "design", "--zeta", "1", "--wn", "36")
    b = _json(app, "design", "--K", "72", "--L", "1296")
    assert a["K"] == 72.0 and a["L"] == 1296.0  # (62)–(63)
    assert b["zeta"] == 1.0 and b["wn"] == 36.0
    assert b["settling_time"] == pytest.approx(6 / 36)


def test_design_table_output(app):
    result = runner.invoke(app, ["design", "--K", "72", "--L", "1296"])
    assert result.exit_code == 0
    assert "1296" in result.stdout and "0.166667" in result.stdout


@pytest.mark.parametrize(
    ("args", "name"),
    [
        (["--settling-time", "1", "--overshoot", "120"], "--overshoot"),
        (["--zeta", "-1", "--wn", "36"], "--zeta"),
        (["--K", "72", "--L", "nan"], "--L"),
        (["--zeta", "1"], "--wn"),
        (["--zeta", "1", "--wn", "3", "--K", "2", "--L", "1"], "--K"),
        ([], "--zeta"),
    ],
)
def test_design_bad_input(app, args, name):
    result = runner.invoke(app, ["design", *args])
    assert result.exit_code == 2
    assert name in result.output
    assert "Traceback" not in result.output


def test_stability_json(app, tmp_path):
    s = _json(app, "stability", "--K", "72", "--L", "1296", "--n-tau", "6")
    for key in (
        "eigenvalues",
        "common_lyapunov_residual",
        "observable",
        "M",
        "delta",
        "dwell_time_bound",
        "decay_rate",
    ):
        assert key in s
    assert s["eigenvalues"] == [[-36.0, 0.0], [-36.0, 0.0]]
    assert s["observable"] is True
    assert s["dwell_time_bound"] == pytest.approx(math.log(s["M"]) / s["delta"])
    tau, rate = np.array(s["decay_rate"]).T
    np.testing.assert_allclose(rate, periodic_decay_rate(72, 1296, tau))
    assert s["figures"] == []


def test_stability_with_velocity_log_and_figures(app, tmp_path):
    t = np.linspace(0.0, 2.0, 2001)
    w = np.sin(2 * np.pi * 1.0 * t + 0.1)  # sign changes every 0.5 s
    log = tmp_path / "trace.csv"
    log.write_text("t,w,u\n" + "".join(f"{a},{b},0\n" for a, b in zip(t, w, strict=True)))
    out = tmp_path / "figs"
    s = _json(
        app,
        "stability",
        "--K",
        "72",
        "--L",
        "1296",
        "--velocity-log",
        str(log),
        "--out",
        str(out),
        "--n-tau",
        "5",
    )
    dwell = s["dwell_time"]
    assert dwell["minimum"] == pytest.approx(0.5, abs=1e-4)
    assert dwell["satisfies_dwell_condition"] is True  # 0.5 s > ln M/δ ≈ 0.146 s
    assert (out / "decay_rate.png").is_file() and (out / "decay_rate.svg").is_file()
    text = runner.invoke(
        app, ["stability", "--K", "72", "--L", "1296", "--velocity-log", str(log), "--n-tau", "5"]
    )
    assert text.exit_code == 0 and "Prop. 2.2" in text.stdout


def test_stability_json_has_no_nan(app, tmp_path):
    log = tmp_path / "flat.csv"
    log.write_text("t,w\n0,1\n1,1\n2,1\n")  # no switch: statistics undefined -> null
    result = runner.invoke(
        app,
        [
            "stability",
            "--K",
            "72",
            "--L",
            "1296",
            "--n-tau",
            "3",
            "--velocity-log",
            str(log),
            "--json",
        ],
    )
    assert result.exit_code == 0
    assert "NaN" not in result.stdout
    assert json.loads(result.stdout)["dwell_time"]["minimum"] is None


@pytest.mark.parametrize(
    ("content", "name", "message"),
    [(None, "--velocity-log", "no such file"), ("time,speed\n0,1\n", "--velocity-log", "w")],
)
def test_stability_bad_log(app, tmp_path, content, name, message):
    path = tmp_path / "log.csv"
    if content is not None:
        path.write_text(content)
    result = runner.invoke(
        app, ["stability", "--K", "72", "--L", "1296", "--velocity-log", str(path)]
    )
    assert result.exit_code == 2
    assert name in result.output and message in result.output


def test_stability_bad_gain(app):
    result = runner.invoke(app, ["stability", "--K", "-1", "--L", "1296"])
    assert result.exit_code == 2 and "--K" in result.output
