"""Issue 19, item 4: the sampled loop with the generated C observer in it.

``frictionlab.codegen`` writes the observer's C (the same step kernel, translated), gcc
builds it into a shared library with the issue's flags, and ctypes calls its
``frictionlab_observer_step`` at every observer instant of the sampled loop
(``simulate(..., observer=...)``), on the loop's own state array (the C state struct is
that array, field for field). The plant, the controller and the metrics stay the
compiled loop's, so the run with the C observer must give the Python sampled loop's
metrics and trace: in double precision to 1e-12 relative, the issue's bound. Measured
on x86-64 (gcc -O2 -std=c99, which contracts no multiply-add), 0.3 s: metrics and traces
equal to the bit for the three observers (the C is translated from the numba step, and
neither fuses operations). Skipped without a C compiler, failed
under ``CI=true`` (CI installs gcc).
"""

from __future__ import annotations

import ctypes
import os
import shutil
import subprocess

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.codegen import generate_observer_c

FLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic", "-shared", "-fPIC"]


@pytest.fixture(scope="module")
def cc() -> str:
    found = shutil.which("gcc") or shutil.which("cc")
    if found is None:
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("CI=true but no C compiler (gcc) is installed")
        pytest.skip("no C compiler (gcc or cc) on PATH: the generated C cannot be built")
    return found


def _c_observer(cc, scenario, folder):
    """``observer(z, w, u)`` calling the generated C step on the loop's state array."""
    times = scenario.sampling
    streaming = scenario.compensator.discrete_observer(scenario.plant, times.compensator)
    generated = generate_observer_c(streaming, "double")
    generated.write_into(folder)
    library_path = folder / "libobserver.so"
    run = subprocess.run(
        [cc, *FLAGS, "-o", str(library_path), str(folder / "frictionlab_observer.c"), "-lm"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert run.returncode == 0 and run.stderr == "", run.stderr
    library = ctypes.CDLL(str(library_path))

    class State(ctypes.Structure):
        _fields_ = [(name, ctypes.c_double) for name in generated.state_fields]

    library.frictionlab_observer_step.restype = ctypes.c_double
    library.frictionlab_observer_step.argtypes = [ctypes.POINTER(State), ctypes.c_double,
                                                  ctypes.c_double]  # fmt: skip
    calls = []

    def observer(z, w, u):
        assert z.dtype == np.float64 and z.flags.c_contiguous
        assert z.size == len(generated.state_fields)
        calls.append(w)
        return library.frictionlab_observer_step(z.ctypes.data_as(ctypes.POINTER(State)), w, u)

    return observer, calls


def _multi_parameter_case():
    from frictionlab.sim.defaults import default_compensator

    terms = ["coulomb", "viscous", "offset"]
    base = fl.get_scenario("paper-coulomb-62.8-adaptive").with_values({
        "settings.t_end": 0.3, "settings.dt": 1e-5, "friction.Fv": 0.018,
        "controller.sample_time": 5e-4,
    })  # fmt: skip
    table = {**default_compensator("multi-parameter", base, {"terms": terms}), "terms": terms}
    return base.with_values({"compensator": table})


CASES = {
    "adaptive": lambda: fl.get_scenario("paper-lugre-62.8-adaptive").with_values({
        "settings.t_end": 0.3, "settings.dt": 1e-5, "controller.sample_time": 1e-3,
    }),  # fmt: skip
    "friedland-park": lambda: fl.get_scenario("paper-lugre-62.8-friedland-park").with_values({
        "settings.t_end": 0.3, "settings.dt": 1e-5, "controller.sample_time": 5e-4,
        "compensator.sample_time": 1e-3,
    }),  # fmt: skip
    "multi-parameter": _multi_parameter_case,
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_the_loop_with_the_c_observer_gives_the_python_loops_metrics(cc, tmp_path, case):
    scenario = CASES[case]()
    python = fl.simulate(scenario)
    observer, calls = _c_observer(cc, scenario, tmp_path)
    c = fl.simulate(scenario, observer=observer)
    times = scenario.sampling
    assert len(calls) == round(scenario.settings.t_end / times.compensator)  # every instant
    for name, value in python.metrics.as_dict().items():
        if value is None:
            assert c.metrics.as_dict()[name] is None, name
        else:
            assert c.metrics.as_dict()[name] == pytest.approx(value, rel=1e-12, abs=0.0), name
    for key in ("theta", "w", "u", "friction_hat", "a_c_hat"):
        scale = np.max(np.abs(python[key]))
        np.testing.assert_allclose(c[key], python[key], rtol=0, atol=1e-12 * scale)
    assert np.max(np.abs(python["friction_hat"])) > 0.0  # the observer compensates


def test_an_outside_observer_needs_a_sampled_loop_with_a_discrete_observer():
    continuous = fl.get_scenario("paper-lugre-62.8-adaptive").with_values({"settings.t_end": 0.01})
    with pytest.raises(fl.ParameterError, match="has no discrete observer to stand in for"):
        fl.simulate(continuous, observer=lambda z, w, u: 0.0)
    sampled = continuous.with_values({"controller.sample_time": 1e-3})
    with pytest.raises(fl.ParameterError, match=r"observer: must be a callable"):
        fl.simulate(sampled, observer=3.0)
