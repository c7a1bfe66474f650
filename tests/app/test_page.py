"""The tuning page in a real headless Chromium: it loads, K changes the plot, a bad value
shows its error, the exported TOML runs with ``frictionlab simulate``.

The plots' data are read from the browser's Bokeh document and compared with
:func:`frictionlab.simulate` run here, in the test's own process, on the scenario the
page should have built: equal arrays mean the page drew that simulation. Timings (first
plot, update after a change) are printed in the summary, never asserted.
"""

from __future__ import annotations

import json
import subprocess
import sys
import time

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.app.form import DEFAULTS, check_form

pytestmark = pytest.mark.browser

TRACE = "Bokeh.documents[0].get_model_by_name('trace')"
HAS_DATA = (
    f"() => window.Bokeh && Bokeh.documents.length > 0 && {TRACE} && {TRACE}.data.t.length > 0"
)
TIMEOUT_MS = 30_000


def _column(page, name: str) -> np.ndarray:
    values = page.evaluate(f"() => Array.from({TRACE}.data['{name}'])")
    return np.array([np.nan if v is None else v for v in values], dtype=float)


def _runs(page) -> int:
    return int(page.locator(".fl-status-text").first.get_attribute("data-runs"))


def _wait_for_run(page, n: int) -> None:
    """Until the status line reports run ``n`` and the plots' source holds its data (the
    two arrive as separate messages; the page tags the source with the run it holds)."""
    page.wait_for_selector(f".fl-status-text[data-runs='{n}']", timeout=TIMEOUT_MS)
    page.wait_for_function(
        f"() => {TRACE}.data.a_c_hat[0] !== undefined && {TRACE}.tags.includes('run-{n}')",
        timeout=TIMEOUT_MS,
    )


def _expected(**changes: object) -> fl.SimulationResult:
    """The simulation the page must show for ``DEFAULTS`` with ``changes``, run here."""
    values = dict(DEFAULTS)
    values.update(changes)
    check = check_form(values)
    assert check.scenario is not None, check.errors
    return fl.simulate(check.scenario)


def _load(page, url: str) -> float:
    start = time.perf_counter()
    page.goto(url)
    page.wait_for_function(HAS_DATA, timeout=TIMEOUT_MS)
    page.wait_for_selector(".fl-status-text[data-runs='1']", timeout=TIMEOUT_MS)
    return time.perf_counter() - start


def _set_number(page, control: str, text: str) -> None:
    box = page.locator(f".fl-{control} input").first
    box.fill(text)
    box.press("Enter")


def test_page_loads_with_the_papers_case(browser_page, app_url, timings):
    page = browser_page
    first = _load(page, app_url)
    page.reload()
    page.wait_for_function(HAS_DATA, timeout=TIMEOUT_MS)
    start = time.perf_counter()
    page.goto(app_url)
    page.wait_for_function(HAS_DATA, timeout=TIMEOUT_MS)
    again = time.perf_counter() - start
    timings["first plot after load, s (kernel warm; first / later session)"] = (first, again)

    for name in ("position", "error", "estimate"):
        assert page.evaluate(f"() => Bokeh.documents[0].get_model_by_name('{name}') !== null")
    status = page.locator(".fl-status-text").first.inner_text()
    assert "RK4 step dt = 1e-05 s" in status  # the page says which step it used
    # 20 s at 200 Hz (MAX_PLOT_SAMPLES = 4000 over t_end = 20 s) and the final sample.
    t = _column(page, "t")
    assert len(t) == 4_001
    expected = _expected()
    np.testing.assert_array_equal(_column(page, "a_c_hat"), expected["a_c_hat"])
    # Position and error in one unit, mrad for the paper's ±20 mrad (plotting._style).
    np.testing.assert_array_equal(_column(page, "e"), 1e3 * np.asarray(expected["e"]))
    np.testing.assert_array_equal(_column(page, "theta"), 1e3 * np.asarray(expected["theta"]))


def test_a_change_of_K_updates_the_plot(browser_page, app_url, timings):
    page = browser_page
    _load(page, app_url)
    before = _column(page, "a_c_hat")

    start = time.perf_counter()
    _set_number(page, "K", "50")
    _wait_for_run(page, 2)
    typed = time.perf_counter() - start
    after = _column(page, "a_c_hat")
    assert not np.array_equal(after, before)
    np.testing.assert_array_equal(after, _expected(K=50.0)["a_c_hat"])

    # The slider itself: one arrow-key step (1 1/s) on its handle.
    handle = page.locator(".fl-K .noUi-handle").first
    handle.focus()
    start = time.perf_counter()
    handle.press("ArrowRight")
    _wait_for_run(page, 3)
    slid = time.perf_counter() - start
    np.testing.assert_array_equal(_column(page, "a_c_hat"), _expected(K=51.0)["a_c_hat"])
    timings["update after a change of K, s (typed / slider step)"] = (typed, slid)


def test_a_bad_value_shows_the_scenario_files_error(browser_page, app_url, tmp_path):
    page = browser_page
    _load(page, app_url)
    before = _column(page, "a_c_hat")

    _set_number(page, "K", "-72")
    message = page.locator(".fl-error-K .fl-message").first
    message.wait_for(timeout=TIMEOUT_MS)
    # The same scenario as a file: its error reads "FILE: <the page's message>".
    bad = tmp_path / "bad.toml"
    bad.write_text(_toml_with(K=-72.0), encoding="utf-8")
    with pytest.raises(fl.ParameterError) as from_file:
        fl.load_scenario(bad)
    assert str(from_file.value) == f"{bad}: {message.inner_text()}"
    assert "not simulated" in page.locator(".fl-status-text").first.inner_text()
    assert _runs(page) == 1
    np.testing.assert_array_equal(_column(page, "a_c_hat"), before)  # the last good plot stays

    # A second bad value in another control, then both corrected: the page lives on.
    _set_number(page, "J", "0")
    j_error = page.locator(".fl-error-J .fl-message").first
    j_error.wait_for(timeout=TIMEOUT_MS)
    assert j_error.inner_text().startswith("plant.J: Input should be greater than 0")
    _set_number(page, "J", str(DEFAULTS["J"]))
    _set_number(page, "K", "72")
    _wait_for_run(page, 2)
    page.locator(".fl-error-K .fl-message").wait_for(state="detached", timeout=TIMEOUT_MS)
    np.testing.assert_array_equal(_column(page, "a_c_hat"), before)


def test_a_failed_run_is_reported_and_a_finer_step_cures_it(browser_page, app_url):
    page = browser_page
    _load(page, app_url)
    # K = 30 1/s (ζ = 0.42) makes the LuGre plant fast enough at the reversals that the
    # bristle mode leaves RK4's stability region at dt = 1e-5 s (the engine's check).
    _set_number(page, "K", "30")
    status = page.locator(".fl-status-text", has_text="simulation failed").first
    status.wait_for(timeout=TIMEOUT_MS)
    assert "beyond RK4's stability limit" in status.inner_text()
    assert _runs(page) == 1
    page.locator(".fl-dt select").first.select_option(label="5e-06 s")
    _wait_for_run(page, 2)
    expected = _expected(K=30.0, dt=5e-6)
    np.testing.assert_array_equal(_column(page, "a_c_hat"), expected["a_c_hat"])
    assert "RK4 step dt = 5e-06 s" in page.locator(".fl-status-text").first.inner_text()


def _toml_with(**changes: object) -> str:
    from frictionlab.app.form import scenario_table, scenario_toml

    values = dict(DEFAULTS)
    values.update(changes)
    return scenario_toml(scenario_table(values))


def test_exported_files_run_with_frictionlab_simulate(browser_page, app_url, tmp_path):
    page = browser_page
    _load(page, app_url)
    _set_number(page, "K", "50")
    _wait_for_run(page, 2)
    itae_on_page = float(page.locator(".fl-itae").first.inner_text())

    with page.expect_download(timeout=TIMEOUT_MS) as download:
        page.locator(".fl-toml button").first.click()
    toml = tmp_path / "exported.toml"
    download.value.save_as(toml)
    with page.expect_download(timeout=TIMEOUT_MS) as download:
        page.locator(".fl-csv button").first.click()
    csv = tmp_path / "exported.csv"
    download.value.save_as(csv)

    out = tmp_path / "out"
    run = subprocess.run(
        [sys.executable, "-m", "frictionlab", "simulate", str(toml), "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert run.returncode == 0, run.stderr
    metrics = json.loads((out / "metrics.json").read_text())
    # The page prints ITAE with 10 significant digits; the run is the same computation.
    assert metrics["itae"] == pytest.approx(itae_on_page, rel=1e-9)
    assert fl.load_scenario(toml).compensator == fl.AdaptiveObserver(K=50.0, L=1296.0)
    # The CSV export is the trace.csv that simulate writes for the exported scenario.
    assert csv.read_bytes() == (out / "trace.csv").read_bytes()
