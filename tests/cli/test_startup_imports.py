"""Start-up stays cheap: what ``import frictionlab`` and the CLI's light commands load.

Each case runs in a fresh interpreter (the test process itself has imported everything)
and lists which heavy modules ended up in ``sys.modules``. Issue 10 measured
scipy.optimize (0.26–0.40 s), matplotlib with pyplot (0.8–1.1 s for the figure) and
numba among the costs of ``--help``; none of them is needed there. Times are measured by
``benchmarks/bench_startup.py``, not asserted here.
"""

import json
import subprocess
import sys

import pytest

#: Modules that cost tenths of a second each to import and that neither ``--help`` nor
#: the listing of scenarios needs.
HEAVY = ("scipy", "scipy.optimize", "matplotlib", "numba", "xarray", "pandas", "rich")

_PROBE = r"""
import json, sys
argv = sys.argv[1:]
if argv[0] == "import":
    __import__(argv[1])
    for name in argv[2:]:
        getattr(sys.modules[argv[1]], name)
else:
    from frictionlab.cli import app
    try:
        app(argv, prog_name="frictionlab")
    except SystemExit:
        pass
print(json.dumps(sorted(sys.modules)))
"""


def _loaded(*args: str) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", _PROBE, *args], capture_output=True, text=True, check=True
    )
    return set(json.loads(out.stdout.splitlines()[-1]))


@pytest.mark.parametrize("args", [["--help"], ["--version"]])
def test_help_and_version_load_no_numerics(args):
    loaded = _loaded(*args)
    # Not even numpy and pydantic: the commands' modules import the package lazily.
    assert not loaded & {*HEAVY, "numpy", "pydantic"}, sorted(loaded & {*HEAVY, "numpy"})


@pytest.mark.parametrize("args", [["scenarios"], ["simulate", "--help"], ["stability", "--help"]])
def test_light_commands_load_no_kernel_plots_or_optimizer(args):
    loaded = _loaded(*args)
    assert not loaded & set(HEAVY), sorted(loaded & set(HEAVY))


def test_import_frictionlab_loads_nothing_heavy():
    loaded = _loaded("import", "frictionlab")
    assert not loaded & {*HEAVY, "numpy", "pydantic"}


def test_public_names_load_only_what_they_need():
    # A parameter object needs pydantic and numpy, not the kernel, scipy or plots.
    loaded = _loaded("import", "frictionlab", "Plant", "Scenario", "get_scenario")
    assert "pydantic" in loaded
    assert not loaded & {*HEAVY, "frictionlab.sim.kernel"}
    # The simulation's module needs the loop's constants, not yet numba (the generated loop
    # imports it when a run composes it), still no optimizer, plots or containers.
    loaded = _loaded("import", "frictionlab", "simulate")
    assert "frictionlab.sim.kernel" in loaded
    assert not loaded & {"scipy.optimize", "matplotlib", "xarray", "pandas"}


@pytest.mark.parametrize(
    ("module", "not_loaded"),
    [
        # Issue 11 (item 5): no cycle result <-> files <-> figures; each reads the schema.
        ("frictionlab.io.results", {"frictionlab.sim.result", "frictionlab.plotting"}),
        ("frictionlab.sim.result", {"frictionlab.io.results", "frictionlab.plotting"}),
        # Figures write through io.atomic (one way), never import the result.
        ("frictionlab.plotting", {"frictionlab.sim.result", "matplotlib"}),
    ],
)
def test_result_files_and_figures_do_not_import_each_other(module, not_loaded):
    loaded = _loaded("import", module)
    assert not loaded & not_loaded, sorted(loaded & not_loaded)
    if module != "frictionlab.plotting":  # the figures read the series by name only
        assert "frictionlab.sim.series" in loaded


def test_lazy_names_are_the_documented_ones():
    import frictionlab as fl

    for name in fl.__all__:
        assert getattr(fl, name) is not None
    assert set(fl.__all__) <= set(dir(fl))
    with pytest.raises(AttributeError, match="has no attribute 'no_such_name'"):
        fl.no_such_name  # noqa: B018
    assert fl.simulate.__module__ == "frictionlab.sim.engine"
