"""Issue 8, item 1: the block engine gives the paper's scenarios the metrics of v0.1.0.

The reference numbers are v0.1.0's own (the monolithic 8-state kernel, tag ``v0.1.0``),
recorded in ``data/v0.1.0_paper_metrics_6s.json`` with the command that made them; 6 s
covers the first move, its hold and the jump at 5 s. Required: 1e-9 relative. Measured
on the full 20 s runs (closing note of issue 8): at most 2.8e-10 (Friedland–Park at
220 rad/s, final a_c_hat), most below 1e-13 — the blocks reorder no arithmetic, but
numba fuses multiply-adds where the inlined code differs.
"""

import json
from pathlib import Path

import pytest

import frictionlab as fl

_DATA = json.loads(
    (Path(__file__).parent / "data" / "v0.1.0_paper_metrics_6s.json").read_text(encoding="utf-8")
)


@pytest.mark.parametrize("name", sorted(_DATA["metrics"]))
def test_paper_scenario_metrics_equal_v010(name):
    got = fl.simulate(fl.get_scenario(name), t_end=_DATA["t_end"]).metrics.as_dict()
    for metric, expected in _DATA["metrics"][name].items():
        if expected is None:
            assert got[metric] is None, metric
        else:
            assert got[metric] == pytest.approx(expected, rel=1e-9, abs=0.0), metric
