"""Issue 8, item 7: the loop runs in chunks, and the chunks give the numbers of one call.

Every quantity the loop accumulates (metrics, trace row, stick mode, dwell clock) is
carried from chunk to chunk in one array, so cutting a run into 1024-step chunks changes
no bit of the trace, the metrics or the dwell histogram.
"""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.sim import engine


@pytest.mark.parametrize(
    "name", ["paper-lugre-62.8-adaptive", "paper-coulomb-62.8-friedland-park"]
)
def test_many_small_chunks_equal_one_call(monkeypatch, name):
    scenario = fl.get_scenario(name).with_settings(t_end=0.5, dt=1e-5, output_rate=3000.0)
    monkeypatch.setattr(engine, "FIRST_CHUNK_STEPS", 10**9)  # the whole run in one call
    one = fl.simulate(scenario)
    monkeypatch.setattr(engine, "FIRST_CHUNK_STEPS", 7)
    monkeypatch.setattr(engine, "CHUNK_SECONDS", 1e-12)  # the chunks shrink to 1024 steps
    seen = []
    many = fl.simulate(scenario, progress=lambda done, total: seen.append((done, total)))
    assert len(seen) > 10 and seen[-1] == (50000, 50000)
    for key in one.series:
        np.testing.assert_array_equal(one[key], many[key])
    assert one.metrics == many.metrics
    np.testing.assert_array_equal(one.dwell.counts, many.dwell.counts)
    assert one.dwell.reversals == many.dwell.reversals > 0
