"""`design` and `stability` commands, registered on a fresh Typer app."""

import json
import math
import os

import numpy as np
import pytest
import typer
from typer.testing import CliRunner

from frictionlab import analysis as an
from frictionlab.analysis import periodic_decay_rate
from frictionlab.cli.analysis import register
from frictionlab.plotting import analysis as plots

runner = CliRunner()

#: `stability` for the paper's observer design K = 72 1/s, L = 1296 1/s² (section 4).
PAPER_STABILITY = ["stability", "--K", "72", "--L", "1296"]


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
    s = _json(app, *PAPER_STABILITY, "--n-tau", "6")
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
        *PAPER_STABILITY,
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
    text = runner.invoke(app, [*PAPER_STABILITY, "--velocity-log", str(log), "--n-tau", "5"])
    assert text.exit_code == 0 and "Prop. 2.2" in text.stdout


def test_stability_json_has_no_nan(app, tmp_path):
    log = tmp_path / "flat.csv"
    log.write_text("t,w\n0,1\n1,1\n2,1\n")  # no switch: statistics undefined -> null
    result = runner.invoke(
        app,
        [
            *PAPER_STABILITY,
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
    result = runner.invoke(app, [*PAPER_STABILITY, "--velocity-log", str(path)])
    assert result.exit_code == 2
    assert name in result.output and message in result.output


def test_stability_bad_gain(app):
    result = runner.invoke(app, ["stability", "--K", "-1", "--L", "1296"])
    assert result.exit_code == 2 and "--K" in result.output


def _sine_log(path, frequency=1.0):
    """w = sin(2π f t + 0.1) on [0, 2] s: sign changes every 1/(2f) s."""
    t = np.linspace(0.0, 2.0, 2001)
    w = np.sin(2 * np.pi * frequency * t + 0.1)
    path.write_text("t,w\n" + "".join(f"{a},{b}\n" for a, b in zip(t, w, strict=True)))
    return path


@pytest.mark.parametrize("kind", ["file", "foreign folder"])
def test_stability_out_is_checked_before_computing(app, tmp_path, monkeypatch, kind):
    out = tmp_path / "target"
    if kind == "file":
        out.write_text("not a folder")
    else:
        out.mkdir()
        (out / "notes.txt").write_text("mine")

    def must_not_run(*args, **kwargs):
        raise AssertionError("the Monte Carlo ran before --out was checked")

    monkeypatch.setattr(an, "decay_rate_curve", must_not_run)
    result = runner.invoke(app, [*PAPER_STABILITY, "--out", str(out)])
    assert result.exit_code == 2, result.output
    assert result.output.startswith("error: --out: ")
    assert "Traceback" not in result.output
    assert (
        (out.read_text() == "not a folder")
        if kind == "file"
        else (sorted(p.name for p in out.iterdir()) == ["notes.txt"])
    )


def test_stability_figures_have_the_umask_mode_and_are_replaced_as_a_set(
    app, tmp_path, monkeypatch
):
    old_mask = os.umask(0o022)  # the mode a plain open() gives is then 0o644
    try:
        out = tmp_path / "figs"
        log = _sine_log(tmp_path / "trace.csv")
        args = [*PAPER_STABILITY, "--n-tau", "4", "--out", str(out)]
        first = runner.invoke(app, [*args, "--velocity-log", str(log)])
        assert first.exit_code == 0, first.output
        names = sorted(p.name for p in out.iterdir())
        assert names == [
            ".frictionlab-output",
            "decay_rate.png",
            "decay_rate.svg",
            "dwell_time.png",
            "dwell_time.svg",
            "exponential_bound.png",
            "exponential_bound.svg",
        ]
        assert all((out / n).stat().st_mode & 0o777 == 0o644 for n in names)
        before = {n: (out / n).read_bytes() for n in names}

        # A second run whose second figure fails leaves the first run's set untouched.
        def broken(*a, **k):
            raise RuntimeError("disk full")

        monkeypatch.setattr(plots, "plot_exponential_bound_tradeoff", broken)
        second = runner.invoke(app, [*args, "--seed", "5"])
        assert isinstance(second.exception, RuntimeError)
        assert {n: (out / n).read_bytes() for n in names} == before
        assert sorted(p.name for p in tmp_path.iterdir()) == ["figs", "trace.csv"]  # no staging
    finally:
        os.umask(old_mask)


def test_stability_prints_and_plots_the_dwell_time_distribution(app, tmp_path):
    # Sign changes every 0.5 s (f = 1 Hz) and every 0.1 s (f = 5 Hz); ln M/δ = 0.1456 s
    # (docs/analysis.md), so the condition holds for the first and fails for the second.
    log = _sine_log(tmp_path / "slow.csv", 1.0)
    out = tmp_path / "figs"
    s = _json(
        app,
        *PAPER_STABILITY,
        "--n-tau",
        "3",
        "--velocity-log",
        str(log),
        "--out",
        str(out),
    )
    dist = s["dwell_time"]["distribution"]
    assert dist["quantiles"]["q0"] == s["dwell_time"]["minimum"]
    assert dist["quantiles"]["q50"] == s["dwell_time"]["median"]
    assert dist["quantiles"]["q100"] == max(s["dwell_time"]["intervals_sorted"])
    assert sum(dist["histogram_counts"]) == len(s["dwell_time"]["intervals_sorted"])
    assert len(dist["histogram_edges"]) == len(dist["histogram_counts"]) + 1
    assert str(out / "dwell_time.png") in s["figures"]
    assert (out / "dwell_time.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"

    fast = _sine_log(tmp_path / "fast.csv", 5.0)
    text = runner.invoke(app, [*PAPER_STABILITY, "--n-tau", "3", "--velocity-log", str(fast)])
    assert text.exit_code == 0
    assert "quantiles" in text.stdout and "histogram" in text.stdout
    assert "only sufficient: stability may still hold" in text.stdout


def test_stability_refuses_gains_too_overdamped_to_analyse(app):
    # K = 1e6, L = 1e-6: ζ = 5e8, α = 1e-12 1/s (was a ZeroDivisionError traceback).
    result = runner.invoke(app, ["stability", "--K", "1e6", "--L", "1e-6"])
    assert result.exit_code == 2
    assert result.output.startswith("error: --K must be a finite number in [")
    assert result.exception is None or isinstance(result.exception, SystemExit)


@pytest.mark.parametrize(
    ("content", "message"),
    [(b"\xff\xfet\x00,\x00w\x00\n\x00", "not a UTF-8 text file"), (None, "is a directory")],
)
def test_stability_log_that_is_no_text_or_a_folder(app, tmp_path, content, message):
    path = tmp_path
    if content is not None:
        path = tmp_path / "log.csv"
        path.write_bytes(content)
    result = runner.invoke(app, [*PAPER_STABILITY, "--velocity-log", str(path)])
    assert result.exit_code == 2
    assert result.output.startswith("error: --velocity-log: ") and message in result.output


def test_stability_warns_when_the_log_is_too_coarse(app, tmp_path):
    # Sign changes every 0.5 s sampled every 1 ms: resolved. A sign change at every 1 ms
    # sample: the log cannot resolve the switching.
    slow = _sine_log(tmp_path / "slow.csv", 1.0)
    d = _json(app, *PAPER_STABILITY, "--n-tau", "3", "--velocity-log", str(slow))["dwell_time"]
    assert d["resolved"] is True and d["sample_interval"] == pytest.approx(1e-3)
    t = np.arange(0.0, 0.2, 1e-3)
    fast = tmp_path / "fast.csv"
    fast.write_text("t,w\n" + "".join(f"{a},{(-1) ** k}\n" for k, a in enumerate(t)))
    args = [*PAPER_STABILITY, "--n-tau", "3", "--velocity-log", str(fast)]
    assert _json(app, *args)["dwell_time"]["resolved"] is False
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    assert "resolution" in result.output and "hide" in result.output  # (rich wraps lines)
