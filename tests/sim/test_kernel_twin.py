"""Every compiled kernel agrees with its pure-Python version.

The leaf functions are compared with ``function.py_func`` directly. The whole closed loop
is compared by running the same short simulations in a subprocess with
``NUMBA_DISABLE_JIT=1`` (there every nested call is plain Python too).
"""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.sim import kernel
from frictionlab.sim.engine import loop_inputs

CASES = [
    ("paper-coulomb-62.8-adaptive", None),
    ("paper-lugre-62.8-fixed", None),
    ("paper-lugre-220-friedland-park", None),
    ("paper-lugre-62.8-none", fl.Sine(amplitude=0.01, frequency=3.0)),
    ("paper-coulomb-62.8-fixed", fl.Sampled(t=(0.0, 1e-4, 1e-3), r=(0.0, 0.01, -0.02))),
    ("paper-lugre-62.8-adaptive", fl.Step(amplitude=0.01, time=1e-4)),
]


def _scenarios():
    for name, reference in CASES:
        scenario = fl.get_scenario(name)
        if reference is not None:
            scenario = scenario.model_copy(update={"reference": reference})
        yield scenario.with_settings(t_end=4e-4, dt=1e-6, output_rate=1e5)


def _run_all() -> dict:
    runs = {}
    for scenario in _scenarios():
        result = fl.simulate(scenario)
        runs[scenario.name + scenario.reference.kind] = {
            "trace": np.column_stack(list(result.series.values())).tolist(),
            "metrics": result.metrics.as_dict(),
        }
    return runs


def test_closed_loop_kernel_matches_pure_python():
    code = (
        "import json, sys; sys.path.insert(0, 'tests/sim');"
        "from test_kernel_twin import _run_all;"
        "print(json.dumps(_run_all()))"
    )
    env = {**os.environ, "NUMBA_DISABLE_JIT": "1"}
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    proc = subprocess.run(
        [sys.executable, "-c", code],
        env=env,
        cwd=root,
        capture_output=True,
        text=True,
        check=True,
        timeout=300,
    )
    python_runs = json.loads(proc.stdout)
    compiled_runs = _run_all()
    assert python_runs.keys() == compiled_runs.keys()
    for key, compiled in compiled_runs.items():
        pure = python_runs[key]
        # Not bit-identical: the compiled kernel fuses multiply-adds (fastmath "contract").
        np.testing.assert_allclose(
            np.array(compiled["trace"], dtype=float),
            np.array(pure["trace"], dtype=float),
            rtol=1e-9,
            atol=1e-13,
            err_msg=key,
        )
        for name, value in compiled["metrics"].items():
            if value is None:
                assert pure["metrics"][name] is None
            else:
                assert value == pytest.approx(pure["metrics"][name], rel=1e-9, abs=1e-15), name


def _loop(scenario):
    inputs = loop_inputs(scenario)
    return inputs, kernel.compiled_loop(inputs.layout)


@pytest.mark.parametrize("scenario", list(_scenarios()), ids=lambda s: s.name + s.reference.kind)
def test_rhs_and_rk4_step_match_py_func(scenario):
    inputs, loop = _loop(scenario)
    rng = np.random.default_rng(7)
    scale = {"theta": 0.01, "w": 0.5, "friction.z": 1e-6, "controller.r_f": 0.01,
             "controller.r_f_dot": 0.1, "controller.pid_integral": 1e-3,
             "compensator.w_hat": 0.5, "compensator.a_c_hat": 500,
             "compensator.z_fp": 500}  # fmt: skip
    scales = np.array([scale[name] for name in inputs.state_names])
    for _ in range(20):
        x = tuple(rng.normal(0, 1, loop.NX) * scales)
        t = float(rng.uniform(0, 1e-3))
        compiled = loop.rhs(x, t, t, inputs.P, 0)
        pure = loop.rhs.py_func(x, t, t, inputs.P, 0)
        np.testing.assert_allclose(np.array(compiled[0]), np.array(pure[0]), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(
            np.array(compiled[1:]), np.array(pure[1:]), rtol=1e-12, atol=1e-15
        )
        step_c = loop.rk4_step(x, t, 1e-6, inputs.P, 0)
        step_p = loop.rk4_step.py_func(x, t, 1e-6, inputs.P, 0)
        np.testing.assert_allclose(np.array(step_c), np.array(step_p), rtol=1e-12, atol=1e-15)


def test_block_functions_match_their_compiled_copies():
    from frictionlab._block import sgn
    from frictionlab.friction.models import stribeck_torque
    _, loop = _loop(list(_scenarios())[1])  # the fixed compensation copies both
    rng = np.random.default_rng(11)
    compiled_sgn = loop._b__block__sgn
    compiled_h = loop._b_friction_models__stribeck_torque
    for w in rng.normal(0, 0.05, 50).tolist() + [0.0, -0.0]:
        assert compiled_sgn(w) == sgn(w)
        assert compiled_h(w, 0.285, 0.335, 100.0) == pytest.approx(
            stribeck_torque(w, 0.285, 0.335, 100.0), rel=1e-15
        )
    assert compiled_sgn(0.0) == 0.0


def test_one_compiled_signature_per_combination():
    # A second signature (e.g. a read-only table, or a parameter tuple typed differently
    # for other values) would compile the loop again, in every worker of a batch.
    loops = set()
    for scenario in _scenarios():
        fl.simulate(scenario)
        fl.simulate(scenario.with_values({"plant.J": 1e-3}))  # other numbers, same types
        loops.add(_loop(scenario)[1])
    for loop in loops:
        assert len(loop.run_rk4.signatures) == 1, loop.__name__
