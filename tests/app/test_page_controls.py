"""The tuning page's controls and plots as Python objects, without a browser: the lists
come from the registries, and position and error share one unit (issue 20, items 6, 7).
Setting a control here would run a simulation (and compile its loop), so which controls
each choice shows is tested on :func:`frictionlab.app.form.shown_controls`."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("panel")

from frictionlab.app.page import TuningPage  # noqa: E402
from frictionlab.friction import FRICTION_MODELS  # noqa: E402
from frictionlab.observers import COMPENSATORS  # noqa: E402


@pytest.fixture(scope="module")
def page():
    return TuningPage()  # runs the starting set-up (the paper's LuGre case) once


def test_the_lists_are_the_registries(page):
    assert page.widgets["friction_model"].options == list(FRICTION_MODELS)
    assert page.widgets["compensator"].options == list(COMPENSATORS)


def test_position_and_error_share_one_unit(page):
    pos, err, _ = page.figures
    # The paper's ±20 mrad square wave: both in mrad (plotting._style.angle_unit).
    assert pos.yaxis.axis_label == "position θ (mrad)"
    assert err.yaxis.axis_label == "tracking error e (mrad)"
    s = page.result.series
    np.testing.assert_array_equal(page.source.data["theta"], 1e3 * np.asarray(s["theta"]))
    np.testing.assert_array_equal(page.source.data["e"], 1e3 * np.asarray(s["e"]))
    np.testing.assert_array_equal(page.source.data["r_f"], 1e3 * np.asarray(s["r_f"]))
    assert page.figures[0].legend.items[0].label.value == "r_f (73)"


def test_without_the_prefilter_the_page_names_r(page):
    # The trace's r_f is r itself without (73): the legend and the error's title say so.
    page._label_angles("rad", prefiltered=False)
    pos, err, _ = page.figures
    assert pos.legend.items[0].label.value == "r (no pre-filter)"
    assert err.title.text == "Tracking error e = r − θ"
    assert pos.yaxis.axis_label == "position θ (rad)"
    page._label_angles("mrad", prefiltered=True)
    assert err.title.text == "Tracking error e = r_f − θ"
