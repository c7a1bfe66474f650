"""``frictionlab compare BASE --compensators a,b,c``: one table and one figure."""

import csv
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab.cli import app
from frictionlab.sim.comparison import comparison_scenarios, metrics_table
from frictionlab.sim.defaults import default_compensator

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()
SHORT = ["--t-end", "0.05", "--dt", "1e-5", "--jobs", "1"]


def test_builtin_base_with_chosen_compensators_and_a_set_value(tmp_path):
    out = tmp_path / "cmp"
    result = runner.invoke(
        app,
        ["compare", "paper-coulomb-62.8-adaptive", "--compensators", "adaptive,friedland-park,none",
         "--set", "adaptive.K=50", *SHORT, "--out", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    rows = list(csv.DictReader((out / "metrics.csv").open()))
    assert [r["compensator"] for r in rows] == ["adaptive", "friedland-park", "none"]
    assert "itae [rad·s²]" in rows[0]  # the unit in the header (series.METRIC_UNITS)
    assert rows[2]["final_a_c_hat [rad/s²]"] == ""  # no estimate without a compensator
    md = (out / "metrics.md").read_text().splitlines()
    assert len(md) == 2 + 3 and md[4].startswith("| none |") and "n/a" in md[4]
    assert (out / "figure.png").stat().st_size > 10_000
    assert (out / "figure.svg").read_text().lstrip().startswith("<?xml")
    # Independent references, each the API's run of the scenario the rules describe:
    # the base's own adaptive observer with K changed; the paper's Friedland-Park.
    base = fl.get_scenario("paper-coulomb-62.8-adaptive").with_settings(t_end=0.05, dt=1e-5)
    adaptive = fl.simulate(base.with_values({"compensator.K": 50.0}))
    assert float(rows[0]["itae [rad·s²]"]) == adaptive.metrics.itae
    fp = fl.simulate(fl.paper_scenario("coulomb-62.8", "friedland-park"), t_end=0.05, dt=1e-5)
    assert float(rows[1]["itae [rad·s²]"]) == fp.metrics.itae
    names = list(json.loads((out / "metrics.json").read_text()))
    assert names == [f"paper-coulomb-62.8-{k}" for k in ("adaptive", "friedland-park", "none")]


def test_file_base_and_json(tmp_path):
    path = ROOT / "scenarios" / "paper-lugre-62.8-adaptive.toml"
    result = runner.invoke(
        app,
        ["compare", str(path), "--compensators", "none,adaptive", *SHORT,
         "--out", str(tmp_path / "o"), "--json"],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    payload = json.loads(result.output)
    assert payload["compensators"] == ["none", "adaptive"]
    assert len(payload["runs"]) == 2 and payload["metric_units"]["itae"] == "rad·s²"
    assert str(tmp_path / "o" / "metrics.csv") in payload["files"]


def test_fixed_compensation_defaults():
    # The paper's plants get its 5 % misidentified maps (section 4, Table 2).
    lugre = fl.get_scenario("paper-lugre-62.8-none")
    (fixed,) = comparison_scenarios(lugre, ["fixed"])
    assert fixed.compensator == fl.get_scenario("paper-lugre-62.8-fixed").compensator
    # Any other LuGre plant: its own static map (eq. (77) with the plant's values).
    other = lugre.with_values({"friction.Fc": 0.2, "friction.Fs": 0.25})
    (fixed,) = comparison_scenarios(other, ["fixed"], {"fixed.friction.Fv": 0.0})
    assert fixed.compensator.friction == fl.StribeckViscous(Fc=0.2, Fs=0.25, ws=0.01, Fv=0.0)
    assert default_compensator("none", other) == {"kind": "none"}
    # Another model (exact-stick Coulomb): Coulomb compensation at its level in motion.
    stick = lugre.with_values({"friction": {"model": "coulomb-stick", "Fc": 0.285, "Fv": 0.01}})
    (fixed,) = comparison_scenarios(stick, ["fixed"])
    assert fixed.compensator.friction == fl.Coulomb(Fc=0.285, Fv=0.01)


def test_a_required_parameter_no_source_gives_says_how_to_give_it(monkeypatch):
    import frictionlab.sim.defaults as defaults

    monkeypatch.setattr(defaults, "default_compensator", lambda kind, base, given: {"kind": kind})
    base = fl.get_scenario("paper-lugre-62.8-none")
    with pytest.raises(fl.ParameterError, match=r"compensator\.adaptive\.K.*--set adaptive\."):
        comparison_scenarios(base, ["adaptive"])
    # Given, it is used.
    (run,) = comparison_scenarios(base, ["adaptive"], {"adaptive.K": 10.0, "adaptive.L": 25.0})
    assert (run.compensator.K, run.compensator.L) == (10.0, 25.0)


def test_values_on_the_base_and_their_errors():
    base = fl.get_scenario("paper-lugre-62.8-none")
    runs = comparison_scenarios(base, ["none", "adaptive"], {"plant.J": 5e-4})
    assert [s.plant.J for s in runs] == [5e-4, 5e-4]
    # Whole tables: the base's friction model replaced, a compensator's values at once.
    dahl = {"model": "dahl", "Fc": 0.285, "sigma0": 3.5e4}
    runs = comparison_scenarios(
        base, ["fixed", "adaptive"], {"friction": dahl, "adaptive": {"K": 50.0, "L": 625.0}}
    )
    assert runs[0].friction.model == "dahl"
    assert (runs[1].compensator.K, runs[1].compensator.L) == (50.0, 625.0)
    # Fixed compensation of a Dahl plant: Coulomb at its level Fc (its Fv, default 0).
    assert runs[0].compensator.friction == fl.Coulomb(Fc=0.285, Fv=0.0)
    with pytest.raises(fl.ParameterError, match="names no compared compensator"):
        comparison_scenarios(base, ["none"], {"adaptive.K": 1.0})
    with pytest.raises(fl.ParameterError, match="given more than once"):
        comparison_scenarios(base, ["none", "none"])
    with pytest.raises(fl.UnknownNameError, match="unknown compensator 'nope'; known: .*adaptive"):
        comparison_scenarios(base, ["nope"])
    with pytest.raises(fl.ParameterError, match=r"adaptive\.K.*greater than 0"):
        comparison_scenarios(base, ["adaptive"], {"adaptive.K": -1.0})


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["nope"], "unknown base scenario 'nope'"),
        (["missing.toml"], "scenario file missing.toml does not exist"),
        (["lugre-62.8", "--compensators", "none,bogus"], "unknown compensator 'bogus'"),
        (["lugre-62.8", "--set", "adaptive.K"], "is not PATH=VALUE"),
        (["lugre-62.8", "--set", "plant.J=-1"], "plant.J"),
    ],
)
def test_bad_input_is_one_line_exit_2(tmp_path, args, message):
    result = runner.invoke(app, ["compare", *args, "--out", str(tmp_path / "o")])
    assert result.exit_code == 2, result.output
    assert message in result.output and "Traceback" not in result.output
    assert not (tmp_path / "o").exists()


def test_metrics_table_formats():
    # Hand-written metrics: full precision in CSV, 5 digits and n/a in Markdown.
    csv_text, md = metrics_table(
        ["a", "b"], [{"itae": 1 / 3, "iae": None}, {"itae": 2.0, "iae": 1e-9}],
        {"itae": "rad·s²", "iae": "rad·s"},
    )  # fmt: skip
    assert csv_text.splitlines() == [
        "compensator,itae [rad·s²],iae [rad·s]",
        "a,0.3333333333333333,",
        "b,2.0,1e-09",
    ]
    assert md.splitlines()[2:] == ["| a | 0.33333 | n/a |", "| b | 2 | 1e-09 |"]


LUGRE_TABLE = "{Fc = 0.285, Fs = 0.335, ws = 0.01, Fv = 0.018, sigma0 = 3.5e4, sigma1 = 0.1}"


@pytest.mark.parametrize("case", ["coulomb-62.8", "lugre-62.8"])
def test_every_compensator_of_the_catalogue_runs_on_the_paper_plants(tmp_path, case):
    kinds = list(fl.observers.compensators.COMPENSATORS)
    # The LuGre observer copies the LuGre plant's parameters; on the Coulomb plant it
    # has none to copy and is given Table 2's LuGre model.
    given = ["--set", f"lugre-observer.friction={LUGRE_TABLE}"] if case.startswith("c") else []
    out = tmp_path / "all"
    result = runner.invoke(
        app,
        ["compare", case, "--compensators", ",".join(kinds), *given, *SHORT, "--out", str(out)],
    )
    assert result.exit_code == 0, result.output
    rows = {r["compensator"]: r for r in csv.DictReader((out / "metrics.csv").open())}
    assert list(rows) == kinds
    for kind, row in rows.items():
        assert float(row["itae [rad·s²]"]) > 0.0, kind
    # No Coulomb estimate: an empty cell, not an error after the runs.
    for kind in ("none", "dob", "lugre-observer"):
        assert rows[kind]["final_a_c_hat [rad/s²]"] == ""
    # The multi-parameter observer with the Coulomb term alone (what these plants get,
    # Gamma = L) is the paper's observer: the same loop, the same ITAE to rounding.
    multi, paper = (float(rows[k]["itae [rad·s²]"]) for k in ("multi-parameter", "adaptive"))
    assert multi == pytest.approx(paper, rel=1e-9)


def test_compare_with_dopri5_and_its_tolerances(tmp_path):
    out = tmp_path / "d5"
    args = ["compare", "coulomb-62.8", "--compensators", "none", "--integrator", "dopri5",
            "--rtol", "1e-6", "--t-end", "0.02", "--jobs", "1", "--out", str(out),
            "--json"]  # fmt: skip
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    settings = json.loads(result.output)["settings"]
    assert (settings["integrator"], settings["rtol"]) == ("dopri5", 1e-6)
    # The same run through the API.
    api = fl.simulate(fl.paper_scenario("coulomb-62.8", "none"), t_end=0.02,
                      integrator="dopri5", rtol=1e-6)  # fmt: skip
    assert json.loads(result.output)["runs"]["paper-coulomb-62.8-none"]["itae"] == api.metrics.itae
    # --dt with dopri5 and --rtol with rk4 would be ignored: refused.
    for bad in (["--integrator", "dopri5", "--dt", "1e-5"], ["--atol", "1e-9"]):
        args = ["compare", "coulomb-62.8", *bad, "--out", str(tmp_path / "x")]
        refused = runner.invoke(app, args)
        assert refused.exit_code == 2 and "would" in refused.output, refused.output


def test_a_compensator_that_estimates_no_coulomb_level_has_no_final_estimate(tmp_path):
    """The LuGre observer's estimate role is NaN (it estimates the bristle state, not
    a_c): its final_a_c_hat is null, and metrics.json is written (it was refused as
    'Out of range float values are not JSON compliant: nan', exit 2)."""
    out = tmp_path / "cmp"
    lugre = (
        '{model = "lugre", Fc = 0.285, Fs = 0.335, ws = 0.01, Fv = 0.018, '
        "sigma0 = 3.5e4, sigma1 = 0.1}"
    )
    result = runner.invoke(
        app,
        ["compare", "lugre-62.8", "--compensators", "none,lugre-observer",
         "--set", f"lugre-observer.friction={lugre}", "--set", "lugre-observer.k=10",
         *SHORT, "--out", str(out)],
    )  # fmt: skip
    assert result.exit_code == 0, result.output
    metrics = json.loads((out / "metrics.json").read_text(encoding="utf-8"))
    assert [m["final_a_c_hat"] for m in metrics.values()] == [None, None]
    assert all(m["itae"] > 0 for m in metrics.values())
