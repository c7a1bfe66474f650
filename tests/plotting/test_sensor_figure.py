"""The sensor-effects figure (plotting/sensors.py), built from stand-in results."""

from __future__ import annotations

import numpy as np
import pytest

from frictionlab.errors import ParameterError
from frictionlab.plotting.sensors import plot_sensor_effects


class _Run:
    """What the figure reads of a SimulationResult: t, a_c_hat, e, coulomb_target."""

    coulomb_target = 737.9

    def __init__(self, amplitude: float) -> None:
        self.t = np.linspace(0.0, 2.0, 2001)
        self._series = {
            "a_c_hat": 737.9 * (1 - np.exp(-10 * self.t)),
            "e": amplitude * np.sin(20 * self.t),
        }

    def __getitem__(self, name: str) -> np.ndarray:
        return self._series[name]


def test_one_column_per_effect_with_a_legend_entry_per_run_and_diverged_runs_named(tmp_path):
    groups = [
        ("encoder", [("ideal", _Run(1e-4)), ("2^16", _Run(0.08))]),
        ("delay", [("ideal", _Run(1e-4)), ("10 ms: diverged", None)]),
    ]
    fig = plot_sensor_effects(groups, tmp_path / "fig.png", title="t")
    assert (tmp_path / "fig.png").stat().st_size > 0 and (tmp_path / "fig.svg").exists()
    top, bottom = fig.axes[0], fig.axes[2]
    assert [a.get_title() for a in fig.axes[:2]] == ["encoder", "delay"]
    labels = [t.get_text() for t in fig.axes[3].get_legend().get_texts()]
    assert labels == ["plant Fc/J", "ideal", "10 ms: diverged"]
    drawn = [line for line in fig.axes[1].lines if len(line.get_xdata()) > 0]
    assert len(drawn) == 2  # Fc/J and the ideal run; the diverged one has no data
    assert bottom.get_yscale() == "symlog"
    # 80 mrad of limit cycle and 0.1 mrad of hold error on one axis, in mrad.
    assert bottom.get_ylabel() == "tracking error e, symmetric log (mrad)"
    assert set(bottom.get_yticks()) >= {-10.0, -1.0, 0.0, 1.0, 10.0}
    assert top.get_ylabel() == "estimate â_c (rad/s²)"


@pytest.mark.parametrize("groups", [[], [("encoder", [])]])
def test_an_empty_group_is_refused(groups):
    with pytest.raises(ParameterError, match="every group needs at least one run"):
        plot_sensor_effects(groups)
