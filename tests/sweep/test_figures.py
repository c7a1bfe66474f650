"""The sweep's figures: one per layout, failed runs drawn, nothing for three axes."""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.plotting import save_figure
from frictionlab.plotting.sweep import plot_sweep
from frictionlab.sim.many import METRIC_NAMES, BatchRuns
from frictionlab.sweep import expand, to_dataset

BASE = {"base": "paper-lugre-62.8-adaptive", "settings": {"t_end": 0.05, "dt": 1e-4}}


def _dataset(parts: dict, failed=()):
    """A Dataset of made-up metrics (figures only: no simulation), ``failed`` runs NaN."""
    plan = expand(fl.Sweep.from_dict({**BASE, **parts}))
    n = plan.n_runs
    rng = np.random.default_rng(0)
    ok = np.ones(n, dtype=bool)
    ok[list(failed)] = False
    metrics = {name: np.where(ok, rng.uniform(1e-4, 1e-2, n), np.nan) for name in METRIC_NAMES}
    reason = tuple("" if o else "blew up" for o in ok)
    return to_dataset(plan, BatchRuns(metrics=metrics, ok=ok, reason=reason))


GAINS = {"axis": [{"path": "compensator.K", "logspace": [1.0, 2.5, 4]},
                  {"path": "compensator.L", "logspace": [2.0, 4.0, 5]}]}  # fmt: skip
DRAWS = {"draw": [{"path": "friction.Fc", "distribution": "uniform", "low": 0.2, "high": 0.3}],
         "sweep": {"draws": 40, "seed": 1}}  # fmt: skip


@pytest.mark.parametrize(
    ("parts", "failed", "axes"),
    [
        ({"axis": [{"path": "compensator.K", "logspace": [1.0, 3.0, 7]}]}, (0, 1), 2),
        (GAINS, (0, 5, 19), 2),  # the heat map and its colour bar
        (GAINS, range(20), 1),  # every run failed: grey cells, no colour bar
        (DRAWS, (3, 9), 2),  # histogram and scatter
        ({**GAINS, "sweep": {"mode": "zip"}, "axis": [
            {"path": "compensator.K", "values": [36.0, 72.0]},
            {"path": "compensator.L", "values": [100.0, 1296.0]}]}, (), 2),
    ],
)  # fmt: skip
def test_each_layout_has_its_figure(tmp_path, parts, failed, axes):
    ds = _dataset(parts, failed)
    fig = plot_sweep(ds)
    assert fig is not None and len(fig.axes) == axes
    path = save_figure(fig, tmp_path / "figure.png")
    assert path.stat().st_size > 20_000  # a drawn figure, not an empty canvas


def test_the_heat_map_draws_the_critically_damped_curve():
    fig = plot_sweep(_dataset(GAINS))
    ax = fig.axes[0]
    assert ax.get_xlabel() == "compensator.L (1/s²)" and ax.get_ylabel() == "compensator.K (1/s)"
    curve = [line for line in ax.lines if "ζ = 1" in str(line.get_label())]
    assert len(curve) == 1
    L, K = curve[0].get_data()
    np.testing.assert_allclose(K, 2.0 * np.sqrt(L), rtol=1e-12)  # (62)-(63) at zeta = 1
    base = [line for line in ax.lines if str(line.get_label()).startswith("base")]
    assert base and base[0].get_data()[0][0] == 1296.0  # the paper's L (section 4)


def test_three_crossed_axes_have_no_figure():
    three = {"axis": [*GAINS["axis"], {"path": "plant.J", "values": [3.8e-4, 4e-4]}]}
    assert plot_sweep(_dataset(three)) is None
