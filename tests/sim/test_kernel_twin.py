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
from frictionlab.sim.engine import kernel_inputs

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


def _params(scenario):
    return kernel_inputs(scenario)


@pytest.mark.parametrize("scenario", list(_scenarios()), ids=lambda s: s.name + s.reference.kind)
def test_evaluate_and_rk4_step_match_py_func(scenario):
    inputs = _params(scenario)
    rng = np.random.default_rng(7)
    args = tuple(
        inputs[k] for k in ("p", "fcode", "ccode", "rcode", "prefilter", "ts", "rs", "gtab")
    )
    for _ in range(20):
        x = tuple(rng.normal(0, 1, kernel.N_STATES) * [0.01, 0.5, 1e-6, 0.01, 0.1, 1e-3, 0.5, 500])
        t = float(rng.uniform(0, 1e-3))
        compiled = kernel.evaluate(x, t, t, *args)
        pure = kernel.evaluate.py_func(x, t, t, *args)
        np.testing.assert_allclose(np.array(compiled[0]), np.array(pure[0]), rtol=1e-12, atol=1e-12)
        np.testing.assert_allclose(
            np.array(compiled[1:]), np.array(pure[1:]), rtol=1e-12, atol=1e-15
        )
        step_c = kernel.rk4_step(x, t, 1e-6, *args)
        step_p = kernel.rk4_step.py_func(x, t, 1e-6, *args)
        np.testing.assert_allclose(np.array(step_c), np.array(step_p), rtol=1e-12, atol=1e-15)


def test_leaf_functions_match_py_func():
    rng = np.random.default_rng(11)
    for w in rng.normal(0, 0.05, 50).tolist() + [0.0, -0.0]:
        assert kernel.sgn(w) == kernel.sgn.py_func(w)
        assert kernel.stribeck_torque(w, 0.285, 0.335, 100.0) == pytest.approx(
            kernel.stribeck_torque.py_func(w, 0.285, 0.335, 100.0), rel=1e-15
        )
        for a in (0.0, 1.0, 2.0, 1.5):
            assert kernel._power(abs(w), a) == pytest.approx(kernel._power.py_func(abs(w), a))
    assert kernel.sgn(0.0) == 0.0


def test_one_compiled_signature_serves_every_combination():
    # A second signature (e.g. a read-only table for LuGre only) would compile the kernel
    # again, in every worker of a batch: about 10 s each.
    for scenario in _scenarios():
        fl.simulate(scenario)
    assert len(kernel.simulate_kernel.signatures) == 1
