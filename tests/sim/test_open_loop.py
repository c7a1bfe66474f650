"""The open-loop controller and the sampled input: a measured torque drives the plant."""

import numpy as np
import pytest

from frictionlab.control import OpenLoop
from frictionlab.control.open_loop import OpenLoopParams, open_loop_control, open_loop_error
from frictionlab.friction import Coulomb
from frictionlab.plant import Plant
from frictionlab.sim import Sampled, Scenario, SimulationSettings
from frictionlab.sim.engine import simulate
from frictionlab.sim.reference import (
    guess_is_near,
    near_uniform_interval,
    sampled_value,
    sampled_value_near_uniform,
)


def test_open_loop_passes_the_reference_as_torque_less_the_offset():
    # Plain-Python twin of the compiled block: u_p = r - offset, e = 0, no states.
    p = OpenLoopParams(offset=0.25)  # the block's named parameters (issue 16)
    assert open_loop_control(p, (), 1.5, 9.0, 3.0, -2.0) == (1.25, 0.0, 1.5, ())
    assert open_loop_error(p, (), 1.5, 3.0) == 0.0
    assert OpenLoop(offset=0.25).block_params(None) == (0.25,)


def _samples(spacing):
    rng = np.random.default_rng(3)
    if spacing == "uniform":
        return np.arange(101) * 1e-3
    if spacing == "jittered":  # a logger's 1 % timing jitter
        return np.arange(101) * 1e-3 + rng.uniform(-1e-5, 1e-5, 101)
    return np.cumsum(rng.exponential(1.0, 101) ** 3)  # far from uniform


@pytest.mark.parametrize("spacing", ["uniform", "jittered"])
def test_the_branch_free_interval_is_searchsorted_on_near_uniform_samples(spacing):
    ts = _samples(spacing)
    assert guess_is_near(ts)
    rng = np.random.default_rng(5)
    queries = np.concatenate([rng.uniform(ts[0], ts[-1], 2000), ts[:-1]])  # samples too
    for t in queries:
        assert near_uniform_interval(ts, t) == np.searchsorted(ts, t, side="right") - 1


@pytest.mark.parametrize("spacing", ["uniform", "jittered"])
def test_the_branch_free_value_is_the_general_one_to_the_bit(spacing):
    ts = _samples(spacing)
    rs = np.sin(7.0 * ts)
    rng = np.random.default_rng(6)
    span = ts[-1] - ts[0]
    queries = np.concatenate([rng.uniform(ts[0] - 0.1 * span, ts[-1] + 0.1 * span, 2000), ts])
    for t in queries:
        assert sampled_value_near_uniform((0.0,), (ts, rs), t, t) == sampled_value(
            (0.0,), (ts, rs), t, t
        )


def test_the_sampled_block_picks_its_function_by_the_spacing():
    near = Sampled.from_arrays(_samples("jittered"), np.zeros(101))
    uneven = Sampled.from_arrays(_samples("uneven"), np.zeros(101))
    assert not guess_is_near(_samples("uneven"))
    assert near.kernel.functions["value"] == "sampled_value_near_uniform"
    assert uneven.kernel.functions["value"] == "sampled_value"


def test_sampled_value_interpolates_linearly_between_samples():
    ts, rs = np.array([0.0, 1.0, 3.0]), np.array([0.0, 2.0, 0.0])
    assert sampled_value((0.0,), (ts, rs), 0.5, 0.5) == (1.0, 2.0)
    assert sampled_value((0.0,), (ts, rs), 2.0, 2.0) == (1.0, -1.0)
    assert sampled_value((0.0,), (ts, rs), 5.0, 5.0) == (0.0, 0.0)  # held after the span


def test_a_sampled_torque_drives_the_plant_open_loop():
    # A constant 0.5 N·m less a 0.1 N·m offset against Coulomb 0.1 N·m, moving from the
    # start (w0 > 0, so sgn(w) = 1 throughout): the axis accelerates at
    # (0.5 - 0.1 - 0.1) / J, and RK4 integrates a constant exactly:
    # w(t) = w0 + a t, theta(t) = w0 t + a t^2 / 2.
    J, w0 = 0.01, 1e-3
    t = np.linspace(0.0, 0.5, 51)
    scenario = Scenario(
        plant=Plant(J=J, w0=w0), friction=Coulomb(Fc=0.1), controller=OpenLoop(offset=0.1),
        reference=Sampled.from_arrays(t, np.full(t.size, 0.5)),
        settings=SimulationSettings(t_end=0.5, dt=1e-3, output_rate=100.0),
    )  # fmt: skip
    result = simulate(scenario)
    a = (0.5 - 0.1 - 0.1) / J
    t = result.t
    np.testing.assert_allclose(result["w"], w0 + a * t, rtol=1e-9)
    np.testing.assert_allclose(result["theta"], w0 * t + 0.5 * a * t**2, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(result["u"], 0.4, rtol=1e-12)
    assert result.metrics.itae == 0.0  # an open loop tracks nothing
