"""An estimate that starts on its target up to rounding has settled at once, with no
overshoot: a 2 % band of a 1e-16 distance is no band (issue 11's review found
settling None and a 2000 % overshoot for Friedland–Park started at a_c_hat0 = Fc/J)."""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.sim.metrics import START_TOLERANCE, percent_overshoot, settling_time


def _started_near_target(offset_rel: float) -> fl.SimulationResult:
    base = fl.get_scenario("paper-coulomb-62.8-adaptive").with_settings(t_end=0.2, dt=1e-5)
    target = base.friction.Fc / base.plant.J
    # Fc/J computed another way: differs from the engine's target by rounding, here
    # scaled to offset_rel of the target.
    a0 = base.friction.Fc * (1.0 / base.plant.J) * (1.0 + offset_rel)
    fp = fl.FriedlandPark(k=36.0, mu=1.0, a_c_hat0=a0)
    return fl.simulate(base.with_values({"compensator": fp.model_dump()})), target


def test_rounding_distance_means_started_on_target():
    result, target = _started_near_target(1e-15)
    m = result.metrics
    # 1e-12 relative: the tolerance both sides document.
    assert abs(result["a_c_hat"][0] - target) <= 1e-12 * target
    # On the Coulomb plant the FP error obeys (59): it stays at its start, so the estimate
    # never leaves a band of 2 % of |target| and has nothing to overshoot.
    assert m.a_c_hat_settling_time == 0.0
    assert m.a_c_hat_overshoot_percent == pytest.approx(0.0, abs=1e-6)


def test_kernel_and_trace_metrics_share_one_tolerance():
    from frictionlab.sim import kernel

    assert kernel.AC_START_TOLERANCE == START_TOLERANCE == 1e-12


def test_trace_metrics_apply_the_same_tolerance():
    target = 737.9
    y = np.array([target * (1 + 3e-16), target * (1 - 5e-16), target])
    assert settling_time([0.0, 1.0, 2.0], y, target) == 0.0
    assert percent_overshoot(y, target) == 0.0
    y_far = np.array([0.0, 1.1 * target, target])
    assert percent_overshoot(y_far, target) == pytest.approx(10.0)
