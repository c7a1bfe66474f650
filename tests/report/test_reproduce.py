"""The ``--quick`` reproduction: the paper's qualitative claims, the files, atomicity.

One quick reproduction (dt = 5e-6 s) runs once for the module; the reference numbers in
the comments are those of the full run at the paper's dt = 1e-6 s (docs/reproduction.md).
"""

import importlib
import json
import math
import os
import re
import stat

import pytest
from typer.testing import CliRunner

from frictionlab.cli import app
from frictionlab.friction.models import FRICTION_MODELS
from frictionlab.io.atomic import OUTPUT_MARKER
from frictionlab.report import reproduce
from frictionlab.report.claims import NOT_SUPPORTED, PARTLY, SUPPORTED
from frictionlab.report.runs import CASES, FIG3_DESIGNS, MODES, STICK_MODEL, chatter_free_kind
from frictionlab.sim.batch import BatchError

# The package re-exports the function ``reproduce``, which hides the module's name.
reproduce_module = importlib.import_module("frictionlab.report.reproduction")


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro") / "out"
    summary = reproduce(out, quick=True, jobs=2, progress=False)
    return summary, json.loads((out / "metrics.json").read_text())


def claim(summary, key):
    (found,) = [c for c in summary.claims if c.key == key]
    return found


def test_quick_pass_uses_its_step_and_says_so(quick):
    summary, data = quick
    assert summary.settings.dt == 5e-6
    assert data["settings"]["dt"] == 5e-6
    assert "dt = 5e-06 s" in (summary.out / "report.md").read_text()


#: The claims beyond the paper that this installation can decide: the drift always, the
#: exact-stick and chatter-free ones where their blocks are registered.
BEYOND = ["lugre-estimate-drift"]
if STICK_MODEL in FRICTION_MODELS:
    BEYOND.insert(0, "coulomb-stick-step")
if chatter_free_kind() is not None:
    BEYOND.append("chatter-free")


def test_every_claim_has_a_verdict_and_numbers(quick):
    summary, _ = quick
    assert len(summary.claims) == 11 + len(BEYOND)
    for c in summary.claims:
        assert c.verdict in (SUPPORTED, PARTLY, NOT_SUPPORTED)
        assert re.search(r"\d", c.evidence), c.key


#: The verdicts measured by the full run at dt = 1e-6 s (docs/reproduction.md) and by
#: the quick run at dt = 5e-6 s: the same eleven, in the paper's order.
MEASURED_VERDICTS = {
    "coulomb-growing-error": PARTLY,
    "coulomb-fixed-degrades": SUPPORTED,
    "coulomb-adaptive-eliminates": SUPPORTED,
    "design-trends": SUPPORTED,
    "lugre-fixed-chatters": SUPPORTED,
    "lugre-hunting": SUPPORTED,
    "adaptive-best": SUPPORTED,
    "hunting-fades": PARTLY,
    "fixed-220-deteriorates": NOT_SUPPORTED,
    "observer-redundant-220": NOT_SUPPORTED,
    "overshoot-220": SUPPORTED,
}


def test_quick_pass_gives_the_measured_verdicts(quick):
    summary, data = quick
    paper = summary.claims[: len(MEASURED_VERDICTS)]
    assert {c.key: c.verdict for c in paper} == MEASURED_VERDICTS
    assert [c.key for c in paper] == list(MEASURED_VERDICTS)
    assert {c["key"]: c["verdict"] for c in data["claims"][:11]} == MEASURED_VERDICTS
    # The paper's claims first, then those beyond it, in figure order.
    assert [c.key for c in summary.claims[len(MEASURED_VERDICTS) :]] == BEYOND


def test_drift_of_the_estimate_is_explained_by_the_computations(quick):
    summary, data = quick
    drift = claim(summary, "lugre-estimate-drift")
    # The full run at dt = 1e-6 s: supported; long hold ends at 0.68 rad/s² (0.09 % of
    # Fc/J), L·TV(θ) within 1.1 % (62.8) and 2.5 % (220) of each hold's fall, (13) decays
    # at 0.031 1/s (62.8) and 0.002 1/s (220) against drift rates 0.16 and 0.21 1/s.
    assert drift.verdict == SUPPORTED
    n = drift.numbers
    assert n["long_hold_fraction_of_target"] < 0.01
    assert n["prediction_error_lugre-62.8"] < 0.05 and n["prediction_error_lugre-220"] < 0.05
    assert 0.1 < n["drift_rate_lugre-62.8"] < 0.3  # "roughly 0.16 /s" (issue 8)
    assert n["dwell_decay_rate_lugre-62.8"] < 0.5 * n["drift_rate_lugre-62.8"]
    assert len(data["drift"]["lugre-62.8"]["a_c_hat_end"]) == 4  # four holds in 20 s
    # Issue 20: the plant slides in the holds. The quick run: 55 % of each half cycle at
    # 62.8 (11 % at 220) with z·sgn(w) ≥ 0.9 z_ss, friction of the sign of w 86 % (76 %)
    # of the time, 5.7 (2.8) bristle lengths per half cycle, and the least-squares Coulomb
    # level 0.985 (0.94) × the mean â_c of the hold.
    assert n["bristle_fraction_lugre-62.8"] > 0.4
    for case in ("lugre-62.8", "lugre-220"):
        assert n[f"friction_sign_fraction_{case}"] > 0.7, case
        hold = data["drift"][case]
        pairs = zip(hold["travel_per_half_cycle_rad"], hold["bristle_length_rad"], strict=True)
        lengths = [a / b for a, b in pairs]
        assert min(lengths) > 2, case
        levels = zip(hold["coulomb_level_least_squares"], hold["a_c_hat_mean"], strict=True)
        assert all(0.9 < c / a < 1.0 for c, a in levels), case
    for wrong in ("at rest on its bristles", "consistent with a plant at rest"):
        assert wrong not in drift.evidence


def test_adaptive_observer_tracks_best_by_a_wide_margin(quick):
    _, data = quick
    for case in CASES:
        itae = {m: data["cases"][case][m]["itae"] for m in ("none", "fixed", "adaptive")}
        # Full run: the adaptive ITAE is 12-27x below the next best mode in every case.
        assert itae["adaptive"] * 5 < min(itae["none"], itae["fixed"]), case


def test_misidentified_fixed_compensation_chatters(quick):
    summary, data = quick
    lugre = data["cases"]["lugre-62.8"]
    # Full run: 24 velocity reversals per second beyond ±ws with fixed compensation,
    # 0.75/s without; error peak-to-peak 16 mrad against 0.15 mrad adaptive.
    assert lugre["fixed"]["hold_reversals_per_s"] > 10
    assert lugre["none"]["hold_reversals_per_s"] < 3
    assert (
        lugre["fixed"]["hold_error_peak_to_peak"]
        > 30 * lugre["adaptive"]["hold_error_peak_to_peak"]
    )
    # Coulomb plant, full run: ITAE 0.90 fixed against 0.24 none.
    coulomb = data["cases"]["coulomb-62.8"]
    assert coulomb["fixed"]["itae"] > 1.5 * coulomb["none"]["itae"]
    assert claim(summary, "lugre-fixed-chatters").verdict == SUPPORTED


def test_hunting_at_62_8_shrinks_at_220(quick):
    summary, data = quick
    low = data["cases"]["lugre-62.8"]["none"]["hold_error_peak_to_peak"]
    high = data["cases"]["lugre-220"]["none"]["hold_error_peak_to_peak"]
    # Full run: 16.5 mrad at 62.8 rad/s (82 % of the 20 mrad amplitude), 1.37 mrad at 220.
    assert low > 0.5 * 0.02
    assert high < 0.2 * low
    assert claim(summary, "lugre-hunting").verdict == SUPPORTED
    # Slips remain at 220 rad/s (full run: 4.2/s), so the limit cycle is smaller, not gone.
    assert data["cases"]["lugre-220"]["none"]["hold_slips_per_s"] > 1
    assert claim(summary, "hunting-fades").verdict == PARTLY


def test_fixed_compensation_at_220_is_not_worse_by_itae(quick):
    summary, data = quick
    case = data["cases"]["lugre-220"]
    # Full run: ITAE 0.108 fixed against 0.128 none; the paper says it deteriorates.
    assert case["fixed"]["itae"] < case["none"]["itae"]
    assert claim(summary, "fixed-220-deteriorates").verdict == NOT_SUPPORTED


def test_coulomb_adaptive_estimate_converges_to_fc_over_j(quick):
    _, data = quick
    run = data["cases"]["coulomb-62.8"]["adaptive"]
    # Table 2: Fc / J = 0.285 / 3.8623e-4 = 737.9 rad/s².
    assert run["coulomb_target"] == pytest.approx(737.902, rel=1e-5)
    assert run["final_a_c_hat"] == pytest.approx(run["coulomb_target"], rel=1e-4)


def test_design_table_has_every_design_and_paper_design_settles_late(quick):
    summary, _ = quick
    lines = (summary.out / "design_table.csv").read_text().splitlines()
    assert lines[0].startswith("ζ,ωn (rad/s),K (1/s),L (1/s²)")
    assert len(lines) == 1 + len(FIG3_DESIGNS)
    rows = [line.split(",") for line in lines[1:]]
    paper = [r for r in rows if float(r[2]) == 72.0 and float(r[3]) == 1296.0]
    assert len(paper) == 1
    ts_theory, ts_sim = float(paper[0][4]), float(paper[0][7])
    # (66): Ts = 6/36 = 0.167 s; simulated Ts* = 0.34 s in the full run (switching).
    assert ts_theory == pytest.approx(6 / 36)
    assert 1.2 * ts_theory < ts_sim < 4 * ts_theory
    assert claim(summary, "design-trends").verdict == SUPPORTED


def test_metrics_json_covers_every_case_and_mode(quick):
    _, data = quick
    assert set(data["cases"]) == set(CASES)
    for case in CASES:
        assert set(data["cases"][case]) == set(MODES)
        for values in data["cases"][case].values():
            assert math.isfinite(values["itae"]) and values["itae"] > 0
    assert len(data["claims"]) == 11 + len(BEYOND)
    assert "long-hold" in data["extra"]


def test_report_renders_self_contained_with_figures_and_tables(quick):
    summary, _ = quick
    out = summary.out
    for stem in ("fig2", "fig3", "fig4", "fig5", "fig_friedland_park", "fig_drift"):
        assert (out / f"{stem}.png").stat().st_size > 10_000
        assert (out / f"{stem}.svg").read_text().lstrip().startswith("<?xml")
    page = (out / "report.html").read_text()
    assert not re.search(r'(src|href)\s*=\s*["\']?https?:', page)
    assert page.count("data:image/png;base64,") == 6
    assert page.count("<table>") >= 6
    md = (out / "report.md").read_text()
    for word in ("Figure 2", "Figure 3", "Figure 4", "Figure 5", "Friedland–Park", "226.19"):
        assert word in md
    assert "not supported" in md
    # Each claim is a table (quantity, value, criterion, met) and a verdict sentence.
    assert md.count("| quantity | value | criterion | met |") == len(summary.claims)
    assert md.count("**Verdict: ") == len(summary.claims)
    if chatter_free_kind() is not None:
        # The quick run's chatter-free ratio from 1 s after the jump is ×0.77–×4e4:
        # fragile, and the verdict says so (in the summary table too).
        assert claim(summary, "chatter-free").caveat.startswith("fragile: ")
        assert "✔ supported (fragile: " in md
    # The printed gains (78)-(81) against (72), computed (docs/paper-notes.md): Kp at 62.8
    # is 0.15 % off, the "220" gains are (72) at 70π to 0.003 %.
    assert "printed Kp = 3.28 is +0.15 % off (72)" in md
    assert "ωn = 70π ≈ 219.91 rad/s" in md and "at most 0.003 % there" in md
    # The files get the usual modes, not the 0600 of their temporary names.
    umask = os.umask(0)
    os.umask(umask)
    assert stat.S_IMODE((out / "report.html").stat().st_mode) == 0o666 & ~umask
    assert stat.S_IMODE(out.stat().st_mode) == 0o777 & ~umask


def previous_output(folder):
    """A folder that looks like an earlier reproduction's (which may be replaced)."""
    folder.mkdir()
    (folder / OUTPUT_MARKER).write_text("")
    return folder


def test_failed_reproduction_leaves_the_previous_results(quick, tmp_path):
    out = previous_output(tmp_path / "results")
    (out / "report.md").write_text("previous complete results\n")
    # RK4 on the LuGre plant diverges at dt = 1e-4 s: the batch fails part-way.
    with pytest.raises(BatchError, match="lugre"):
        reproduce(out, dt=1e-4, jobs=1, progress=False)
    assert (out / "report.md").read_text() == "previous complete results\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results"]


def test_failure_while_writing_leaves_the_previous_results(quick, tmp_path, monkeypatch):
    out = previous_output(tmp_path / "results")
    (out / "marker").write_text("old")
    summary, _ = quick

    def half_written(rep, folder, *, started=None):
        (folder / "report.md").write_text("half")
        raise RuntimeError("disk full")

    monkeypatch.setattr(reproduce_module, "write_outputs", half_written)
    monkeypatch.setattr(reproduce_module, "run_reproduction", lambda settings, progress: None)
    with pytest.raises(RuntimeError, match="disk full"):
        reproduce(out, quick=True, progress=False)
    assert sorted(p.name for p in out.iterdir()) == sorted([OUTPUT_MARKER, "marker"])
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results"]


def test_cli_reports_a_failed_run_and_keeps_the_folder(tmp_path):
    out = previous_output(tmp_path / "r")
    (out / "keep").write_text("x")
    result = CliRunner().invoke(
        app, ["reproduce", "--out", str(out), "--dt", "1e-4", "--jobs", "1"]
    )
    assert result.exit_code == 1
    assert "lugre" in result.output and "left unchanged" in result.output
    # The scenario's name once, not again at the head of the engine's message.
    assert re.search(r"scenario '([^']+)' failed: (?!scenario )", result.output)
    assert (out / "keep").exists()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--dt", "inf"], "--dt must be a finite number"),
        (["--dt", "nan"], "--dt must be a finite number"),
        (["--dt", "0"], "--dt must be a finite number"),
        (["--dt", "-1e-6"], "--dt must be a finite number"),
        (["--jobs", "0"], "--jobs"),
    ],
)
def test_cli_refuses_bad_options_without_a_traceback(tmp_path, args, message):
    out = tmp_path / "never"
    result = CliRunner().invoke(app, ["reproduce", "--out", str(out), *args])
    assert result.exit_code == 2, result.output
    assert isinstance(result.exception, SystemExit)  # not an uncaught error
    assert message in result.output
    assert "Traceback" not in result.output
    assert not out.exists()


def test_cli_refuses_an_output_path_that_is_a_file(tmp_path):
    out = tmp_path / "a-file"
    out.write_text("not a folder\n")
    result = CliRunner().invoke(app, ["reproduce", "--out", str(out), "--quick"])
    assert result.exit_code == 2, result.output
    assert isinstance(result.exception, SystemExit)
    assert result.output.startswith("error: ") and str(out) in result.output
    assert out.read_text() == "not a folder\n"
