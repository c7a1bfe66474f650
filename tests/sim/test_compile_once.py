"""Every function of a generated loop compiles once (issue 16, item 8: the first run).

numba compiles a function again for every new type of its arguments, and a literal
integer (``rk4_step(..., 1)``, ``record(out, 0, ...)``) is a type of its own. The loop's
right-hand side ``rhs`` is compiled apart and inlined by LLVM
(``sim._codegen.RHS_INLINE``), so a second signature of it, of ``record`` or of a step
would compile that function again for every combination, in every worker of a batch
(``record`` was compiled twice: about 12 % of a combination's compile).
"""

import pytest
from numba.core.registry import CPUDispatcher

import frictionlab as fl
from frictionlab.report.runs import ReproductionSettings, extra_scenarios
from frictionlab.sim import kernel
from frictionlab.sim._codegen import loop_source, source_module
from frictionlab.sim.engine import loop_inputs

# The functions of sim/loops/rk4.py and the glue that a run of each layout compiles.
COMPILED_APART = {
    "coulomb": {"rhs", "rk4_step", "record", "run_rk4"},
    "coulomb-stick": {"rhs", "rk4_step", "rk4_step_crossing", "record", "stick_step",
                      "leave_rest", "run_rk4"},  # fmt: skip
}


def _scenario(model: str):
    if model == "coulomb-stick":  # reproduce's own run (report.runs.extra_scenarios)
        scenario = extra_scenarios(ReproductionSettings())["stick"]
    else:
        scenario = fl.get_scenario("paper-coulomb-62.8-none")
    return scenario.with_settings(t_end=2e-4, dt=1e-6, output_rate=1e5)


@pytest.mark.parametrize("model", sorted(COMPILED_APART))
def test_each_function_of_a_loop_compiles_once(model, monkeypatch):
    scenario = _scenario(model)
    layout = loop_inputs(scenario).layout
    # A module of this test's own (its text differs by a comment, so numba compiles it
    # here from nothing and no other test's calls from Python add signatures to it).
    module = source_module(loop_source(layout, cache=False) + f"\n# {__name__}: {model}\n")
    monkeypatch.setattr(kernel, "compiled_loop", lambda _layout: module)
    fl.simulate(scenario)
    compiled = {
        name: [str(sig) for sig in value.signatures]
        for name, value in vars(module).items()
        if isinstance(value, CPUDispatcher) and value.signatures
    }
    assert set(compiled) == COMPILED_APART[model]
    twice = {name: sigs for name, sigs in compiled.items() if len(sigs) > 1}
    assert not twice, twice
