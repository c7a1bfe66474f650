"""simulate_many: the reference engine's arrays equal single runs; failures and refusals."""

import math

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.sim.many import METRIC_NAMES


def _short(case: str, mode: str, t_end: float = 0.05, dt: float = 1e-5) -> fl.Scenario:
    return fl.paper_scenario(case, mode).with_settings(dt=dt, t_end=t_end, output_rate=2000.0)


def _metrics_of(result: fl.SimulationResult) -> list[float]:
    return [math.nan if v is None else v for v in result.metrics.as_dict().values()]


def test_metric_names_are_those_of_metrics_json():
    result = fl.simulate(_short("coulomb-62.8", "none", 0.01))
    assert METRIC_NAMES == tuple(result.metrics.as_dict())


def test_single_engine_equals_simulate_and_keeps_traces():
    base = _short("lugre-62.8", "adaptive")
    scenarios = [base, base.with_values({"compensator.K": 36.0})]
    runs = fl.simulate_many(scenarios, keep="traces", engine="single")
    assert runs.ok.tolist() == [True, True]
    assert runs.reason == ("", "")
    for i, scenario in enumerate(scenarios):
        direct = fl.simulate(scenario)
        got = [runs.metrics[name][i] for name in METRIC_NAMES]
        np.testing.assert_array_equal(got, _metrics_of(direct))  # the same run, bit for bit
        for k, column in enumerate(runs.columns):
            np.testing.assert_array_equal(runs.traces[i, :, k], direct[column])
        np.testing.assert_array_equal(runs.time, direct.t)
    assert runs.metrics["itae"][0] != runs.metrics["itae"][1]
    assert "t" not in runs.columns and "theta" in runs.columns


def test_a_metric_that_does_not_apply_is_nan():
    runs = fl.simulate_many([_short("coulomb-62.8", "none", 0.01)], engine="single")
    assert math.isnan(runs.metrics["final_a_c_hat"][0])  # none has no estimate: null
    assert runs.traces is None and runs.time is None and runs.columns == ()


def test_traces_of_different_structures_are_refused():
    scenarios = [_short("lugre-62.8", "adaptive"), _short("lugre-62.8", "none")]
    with pytest.raises(fl.ParameterError, match="scenario 1 .* keep='traces' needs one loop"):
        fl.simulate_many(scenarios, keep="traces", engine="single")


def test_a_failed_run_is_marked_and_the_others_run():
    # RK4 on the LuGre plant diverges at dt = 1e-4 s (stable up to about 1e-5 s here;
    # tests/sim/test_batch.py uses the same case).
    bad = fl.paper_scenario("lugre-62.8", "none").with_settings(dt=1e-4, t_end=0.5)
    good = _short("coulomb-62.8", "none", 0.02)
    runs = fl.simulate_many([good, bad, good], engine="single")
    assert runs.ok.tolist() == [True, False, True]
    assert runs.reason[0] == runs.reason[2] == ""
    assert "paper-lugre-62.8-none" in runs.reason[1]
    assert all(math.isnan(runs.metrics[name][1]) for name in METRIC_NAMES)
    assert runs.metrics["itae"][0] == fl.simulate(good).metrics.itae


def test_options_are_refused_with_their_name():
    good = _short("coulomb-62.8", "none", 0.01)
    with pytest.raises(fl.ParameterError, match="simulate_many.keep"):
        fl.simulate_many([good], keep="all")
    with pytest.raises(fl.ParameterError, match="simulate_many.engine"):
        fl.simulate_many([good], engine="gpu")
    with pytest.raises(fl.ParameterError, match="simulate_many.jobs"):
        fl.simulate_many([good], jobs=0)
    with pytest.raises(fl.ParameterError, match="scenario 1 is a str"):
        fl.simulate_many([good, "paper-lugre-62.8-adaptive"])
