"""The figures of an estimate: labels with units, one line per method, both point styles."""

from pathlib import Path

import numpy as np
import pytest

from frictionlab.estimation import estimate_friction
from frictionlab.io.logs import AXES, MeasuredLog
from frictionlab.plotting import estimates as figures
from frictionlab.plotting._style import ENVELOPE_BINS, envelope


@pytest.fixture(scope="module")
def result(synthetic_axis_log):
    d = synthetic_axis_log
    log = MeasuredLog(Path("synthetic.csv"), d["t"], 1e-3, d["position"], None, d["input"],
                      {}, 1.0, AXES["rotary"])  # fmt: skip
    return estimate_friction(log)


def test_estimates_over_time_has_a_panel_per_term_and_a_line_per_method(result):
    fig = figures.plot_estimates_over_time(result, reference={"coulomb": 0.5})
    by_label = {ax.get_ylabel(): ax for ax in fig.axes}
    # One unit notation in every figure, "quantity (unit)" (plotting._style.axis_label).
    assert set(by_label) == {"Coulomb level (N·m)", "viscous coefficient (N·m·s/rad)",
                             "offset (N·m)"}  # fmt: skip
    gids = {line.get_gid() for line in by_label["Coulomb level (N·m)"].get_lines()}
    assert gids == {"estimate-adaptive-coulomb", "estimate-multi_parameter-coulomb",
                    "estimate-friedland_park-coulomb", "estimate-least_squares-coulomb",
                    "reference-coulomb"}  # fmt: skip
    assert fig.axes[-1].get_xlabel() == "time t (s)"
    # The estimates are drawn as their min/max envelope (the figures' convention, issue 10
    # item 6): 20 001 samples become at most 2 * ENVELOPE_BINS + 2 points, each one a sample
    # of the series, with its extremes kept.
    (mp,) = [ln for ln in fig.axes[1].get_lines() if ln.get_gid().startswith("estimate-multi")]
    series = result.observers["multi-parameter"].series["viscous"]
    t = result.log.t[:: result.stride]
    np.testing.assert_array_equal(mp.get_ydata(), envelope(t, series)[1])
    assert series.size == 20_001 and mp.get_ydata().size <= 2 * ENVELOPE_BINS + 2
    assert mp.get_ydata().max() == series.max() and mp.get_ydata().min() == series.min()


def test_friction_map_points_and_models(result):
    fig = figures.plot_friction_map(result)
    (ax,) = fig.axes
    assert ax.get_xlabel() == "velocity q' (rad/s)" and ax.get_ylabel() == "friction torque (N·m)"
    models = sorted(
        ln.get_gid() for ln in ax.get_lines() if (ln.get_gid() or "").startswith("model")
    )
    assert models == ["model-adaptive", "model-friedland_park", "model-least_squares",
                      "model-multi_parameter"]  # fmt: skip
    points = [ln for ln in ax.get_lines() if ln.get_linestyle() == "None"]
    window = result.window
    assert len(points) == 1 and points[0].get_xdata().size == window.stop - window.start


def test_big_logs_get_a_histogram(result, monkeypatch):
    monkeypatch.setattr(figures, "SCATTER_LIMIT", 1000)
    fig = figures.plot_friction_map(result)
    ax = fig.axes[0]
    assert len(ax.collections) == 1  # the 2-D histogram (QuadMesh), and its colour bar:
    assert fig.axes[1].get_ylabel() == "samples per bin"
    assert not any(ln.get_linestyle() == "None" and ln.get_xdata().size > 0
                   for ln in ax.get_lines())  # fmt: skip


def test_observer_models_are_labelled_as_the_tail_mean(result):
    # Issue 20: the legend said "(final)" for the mean over the last 20 % of the log.
    fig = figures.plot_friction_map(result)
    gids = {"model-adaptive", "model-multi_parameter", "model-friedland_park"}
    labels = [ln.get_label() for ln in fig.axes[0].get_lines() if ln.get_gid() in gids]
    assert len(labels) == 3
    assert all(", mean of the last 20 %: " in text and "final" not in text for text in labels)
