"""What the written files hold, not only that they exist: CSV columns and ranges, figures'
axes labels and lines, the metrics file's keys (README, "The command line")."""

import csv
import json

import matplotlib
import numpy as np
import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab.cli import app
from frictionlab.plotting import plot_result

matplotlib.use("Agg")

COLUMNS = ["t", "r", "r_f", "theta", "w", "w_hat", "a_c_hat", "friction", "friction_hat", "u", "e",
           # then the compensator's states by name (README; issue 16 item 6)
           "compensator_w_hat", "compensator_a_c_hat"]  # fmt: skip
METRICS = [
    "itae",
    "iae",
    "rms_error",
    "max_abs_error",
    "final_a_c_hat",
    "a_c_hat_settling_time",
    "a_c_hat_overshoot_percent",
]


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    out = tmp_path_factory.mktemp("sim") / "out"
    args = ["simulate", "--scenario", "paper-coulomb-62.8-adaptive", "--t-end", "0.2"]
    result = CliRunner().invoke(app, [*args, "--dt", "1e-5", "--out", str(out)])
    assert result.exit_code == 0, result.output
    return out


def test_trace_csv_has_the_documented_columns_and_consistent_values(simulated):
    with open(simulated / "trace.csv", newline="") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == COLUMNS  # the Coulomb plant: no z column (README)
    data = np.array(rows[1:], dtype=float)
    col = {name: data[:, i] for i, name in enumerate(COLUMNS)}
    # 1 kHz trace over [0, 0.2] s: 201 rows, t increasing from 0 to t_end.
    assert data.shape == (201, len(COLUMNS))
    assert col["t"][0] == 0.0 and col["t"][-1] == pytest.approx(0.2)
    assert np.all(np.diff(col["t"]) > 0)
    assert np.all(np.isfinite(data))
    # The CSV holds 10 significant digits: for |x| < 0.1 the 10th is at 1e-11 or below, so
    # each of e, r_f, theta is off by at most 5e-12, and e = r_f - theta to 1.5e-11.
    np.testing.assert_allclose(col["e"], col["r_f"] - col["theta"], rtol=0, atol=1.5e-11)
    # The paper's reference: a 0.02 rad square wave, high first; r_f follows it from 0
    # through the pre-filter (73), Kd s² + Kp s + Ki with the gains of (72): a second-order
    # step response of ζ = (2.15/1.75)/(2/√1.75) = 0.8127, overshoot exp(−ζπ/√(1−ζ²)).
    assert set(np.round(col["r"], 12)) <= {0.02, -0.02}
    zeta = (2.15 / 1.75) / (2 / np.sqrt(1.75))
    overshoot = np.exp(-zeta * np.pi / np.sqrt(1 - zeta**2))
    assert np.all(np.abs(col["r_f"]) <= 0.02 * (1 + overshoot) * (1 + 1e-6))
    # a_c_hat starts at 0 and stays within ±2 Fc/J (ζ = 1: no large overshoot; it dips
    # slightly below 0 at first, where e_w and sgn(w) still have opposite signs).
    target = 0.285 / 3.8623e-4
    assert col["a_c_hat"][0] == 0.0
    assert np.all(np.abs(col["a_c_hat"]) <= 2 * target)
    assert col["a_c_hat"][-1] > 0.5 * target  # and is well on its way by 0.2 s
    # the adaptive observer's states are what its estimate and velocity roles return
    np.testing.assert_array_equal(col["compensator_a_c_hat"], col["a_c_hat"])
    np.testing.assert_array_equal(col["compensator_w_hat"], col["w_hat"])


def test_metrics_json_has_the_documented_keys_and_finite_values(simulated):
    metrics = json.loads((simulated / "metrics.json").read_text())
    assert list(metrics) == METRICS
    for key in ("itae", "iae", "rms_error", "max_abs_error", "final_a_c_hat"):
        assert np.isfinite(metrics[key]) and metrics[key] > 0, key
    # ITAE <= t_end * IAE (the t weight is at most t_end).
    assert metrics["itae"] <= 0.2 * metrics["iae"]


def test_result_figure_has_labelled_axes_and_a_line_over_the_whole_run():
    result = fl.simulate(fl.get_scenario("paper-coulomb-62.8-adaptive"), t_end=0.2, dt=1e-5)
    fig = plot_result(result)
    axes = [ax for ax in fig.axes if ax.get_lines()]
    assert len(axes) >= 2
    for ax in axes:
        assert ax.get_ylabel().strip(), "every panel names its quantity"
        # The data lines (not reference lines of two points) span the whole run.
        data = [line.get_xdata() for line in ax.get_lines() if len(line.get_xdata()) > 2]
        assert data, "every panel draws a series"
        assert max(float(np.max(x)) for x in data) == pytest.approx(0.2)
    assert any("s" in ax.get_xlabel() for ax in axes)  # time axis with its unit
