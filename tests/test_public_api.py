"""The curated public API: what ``import frictionlab`` offers, sorted and documented."""

import ast
import doctest
import importlib
import inspect
import re
from pathlib import Path

import pytest

import frictionlab as fl

SRC = Path(fl.__file__).resolve().parent

NAMESPACES = [
    "analysis", "control", "errors", "estimation", "friction", "io", "observers", "sim", "sweep"
]
SUBPACKAGES = [f"frictionlab.{name}" for name in NAMESPACES] + [
    "frictionlab.report",
    "frictionlab.codegen",
]

# Every class and function of the top level has an example or a reference.
NOT_YET_DOCUMENTED: set[str] = set()


def _isort_key(name: str) -> tuple[int, str]:
    # Constants, then classes, then functions and variables: ruff's RUF022 order.
    if name.isupper() and len(name) > 1:
        return (0, name)
    if name[0].isupper():
        return (1, name)
    return (2, name)


def test_top_level_all_is_sorted_with_the_namespaces_last():
    names = [n for n in fl.__all__ if n not in NAMESPACES]
    assert names == sorted(names, key=_isort_key)
    assert fl.__all__[len(names) :] == sorted(NAMESPACES)
    assert len(set(fl.__all__)) == len(fl.__all__)


@pytest.mark.parametrize("module", ["frictionlab", *SUBPACKAGES])
def test_every_exported_name_exists(module):
    mod = importlib.import_module(module)
    missing = [name for name in mod.__all__ if not hasattr(mod, name)]
    assert missing == []


def test_subpackages_are_namespaces_of_the_top_level():
    for name in NAMESPACES:
        assert inspect.ismodule(getattr(fl, name))
    assert fl.analysis.periodic_decay_rate is fl.periodic_decay_rate


def _documented(obj) -> bool:
    doc = inspect.getdoc(obj) or ""
    return ">>>" in doc or re.search(r"^(Examples|References)\n-{4,}$", doc, re.M) is not None


def test_every_top_level_name_has_an_example_or_a_reference():
    undocumented = []
    for name in fl.__all__:
        obj = getattr(fl, name)
        if name in NOT_YET_DOCUMENTED or not (inspect.isclass(obj) or inspect.isroutine(obj)):
            continue  # constants are documented in their module; modules below
        if not _documented(obj):
            undocumented.append(name)
    assert undocumented == []


@pytest.mark.parametrize("module", SUBPACKAGES)
def test_every_exported_name_of_a_subpackage_has_a_docstring(module):
    mod = importlib.import_module(module)
    assert inspect.getdoc(mod)
    missing = [
        name
        for name in mod.__all__
        if (inspect.isclass(getattr(mod, name)) or inspect.isroutine(getattr(mod, name)))
        and not inspect.getdoc(getattr(mod, name))
    ]
    assert missing == []


def test_report_reproduce_is_the_function_and_its_module_is_reachable():
    # The function no longer hides a submodule of the same name.
    import frictionlab.report as report

    assert inspect.isfunction(report.reproduce)
    module = importlib.import_module("frictionlab.report.reproduction")
    assert module.reproduce is report.reproduce
    with pytest.raises(ModuleNotFoundError):
        importlib.import_module("frictionlab.report.reproduce")


def test_internal_helpers_are_private():
    # Helpers that serve one computation are not part of the API (issue 11).
    assert "lyapunov_matrix" not in fl.analysis.__all__
    assert not hasattr(fl.analysis, "lyapunov_matrix")


@pytest.mark.parametrize(
    "module", ["frictionlab.errors", "frictionlab.analysis.decay.dwell_models"]
)
def test_examples_of_the_error_family_and_the_dwell_protocol_run(module):
    result = doctest.testmod(importlib.import_module(module), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0
    assert result.failed == 0


def test_the_namespaces_the_package_comment_names_exist():
    # Issue 16, item 7: the package's comment promised fl.sim.loop_inputs, which no
    # namespace offered; every fl.<namespace>.<name> it names now resolves.
    source = inspect.getsource(fl)
    named = re.findall(r"\bfl\.(\w+)\.(\w+)", source)
    assert len(named) >= 4
    for namespace, name in named:
        assert name in getattr(fl, namespace).__all__, f"fl.{namespace}.{name}"


PACKAGES = sorted(
    str(p.relative_to(SRC.parent)).removesuffix("/__init__.py").replace("/", ".")
    for p in SRC.rglob("__init__.py")
)


@pytest.mark.parametrize("package", PACKAGES)
def test_all_is_derived_from_one_declaration(package):
    # Issue 16, item 7: no package keeps a hand-written __all__ list beside its imports
    # or its lazy table; __all__ is exactly the names the imports bind plus the table.
    path = SRC.parent / package.replace(".", "/") / "__init__.py"
    tree = ast.parse(path.read_text(encoding="utf-8"))
    assigned = [
        node.value
        for node in tree.body
        if isinstance(node, ast.Assign)
        and any(isinstance(t, ast.Name) and t.id == "__all__" for t in node.targets)
    ]
    if package == "frictionlab.cli" or package.startswith("frictionlab.sim.loops"):
        return  # defines its own objects (app, main) / exports nothing
    assert len(assigned) == 1 and isinstance(assigned[0], ast.Call), (
        f"{package}: __all__ must be derived (frictionlab._lazy), not a literal list"
    )
    declared = set()
    for node in tree.body:
        if isinstance(node, ast.ImportFrom) and node.module != "frictionlab._lazy":
            declared |= {a.asname or a.name for a in node.names if not a.name.startswith("_")}
        if isinstance(node, ast.Assign) and any(
            isinstance(t, ast.Name) and t.id == "_EXPORTS" for t in node.targets
        ):
            table = importlib.import_module(package)._EXPORTS
            declared |= set(table)
    declared -= {"annotations"}
    module = importlib.import_module(package)
    extra = {"__version__"} if package == "frictionlab" else set()
    assert set(module.__all__) == declared | extra
    assert len(module.__all__) == len(set(module.__all__))
