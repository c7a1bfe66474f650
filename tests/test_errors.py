"""One error family: everything the package raises on purpose is a FrictionLabError."""

import ast
import builtins
import importlib
import inspect
import pkgutil
import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab.cli import app
from frictionlab.cli._errors import EXIT_BAD_INPUT, EXIT_FAILED_RUN, exit_code
from frictionlab.errors import FrictionLabError, FrictionLabWarning

PACKAGE = Path(fl.__file__).parent
BUILTIN_ERRORS = {
    name
    for name, obj in vars(builtins).items()
    if inspect.isclass(obj) and issubclass(obj, Exception)
}
# (module, line content) of builtin errors that stay, each with its reason. Beside them,
# two protocols allow a builtin anywhere: AttributeError inside a __getattr__ (PEP 562
# and the data model: hasattr() and ``from package import submodule`` rely on it; the
# result's moved methods say where they went) and NotImplementedError (a base class's
# method its subclasses override: a programming error, not input).
PROTOCOLS = {"__getattr__": "AttributeError"}
ALLOWED = {
    # A sample the compiled kernel refused that the Python check accepts: an internal
    # invariant of the streaming observers, unreachable from any input.
    ("observers/_streaming_base.py", "AssertionError"): "internal invariant",
    # An unknown block type of the report renderer: a programming error, unreachable
    # from any input (the blocks are built by the package itself).
    ("report/render.py", "TypeError"): "internal invariant",
    ("cli/analysis.py", "AssertionError"): "unreachable line after a raising call",
}
# A refused output folder is in the family too (issue 16, item 7): OutputFolderError and
# its kinds, each also the OSError the os module would give (NotADirectoryError, ...).
VALIDATORS = {"model_validator", "field_validator"}


def _modules():
    for info in pkgutil.walk_packages([str(PACKAGE)], prefix="frictionlab."):
        if not info.name.endswith("__main__"):  # runs the CLI when imported
            yield importlib.import_module(info.name)


def test_every_exception_class_of_the_package_is_in_the_family():
    outside = []
    for module in _modules():
        for name, obj in vars(module).items():
            if (
                inspect.isclass(obj)
                and issubclass(obj, BaseException)
                and obj.__module__ == module.__name__
                and not issubclass(obj, FrictionLabError | FrictionLabWarning)
                # _params._FieldError is raised inside a pydantic validator and turned into
                # a ParameterError by Params.__init__; it never reaches a caller.
                and obj.__qualname__ != "_FieldError"
            ):
                outside.append(f"{module.__name__}.{name}")
    assert outside == []


def _decorator_names(node):
    for d in node.decorator_list:
        target = d.func if isinstance(d, ast.Call) else d
        yield target.attr if isinstance(target, ast.Attribute) else getattr(target, "id", "")


def _builtin_errors_raised(path: Path):
    """(exception name, line) of every builtin exception built outside a validator."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    found = []

    def visit(node, in_validator, function):
        if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
            in_validator = in_validator or bool(VALIDATORS & set(_decorator_names(node)))
            function = node.name
        # ``raise X(...)`` and a bare ``raise X`` alike.
        built = node.func if isinstance(node, ast.Call) else None
        if isinstance(node, ast.Raise) and isinstance(node.exc, ast.Name):
            built = node.exc
        if (
            not in_validator
            and isinstance(built, ast.Name)
            and built.id in BUILTIN_ERRORS
            and built.id != "NotImplementedError"
            and PROTOCOLS.get(function) != built.id
        ):
            found.append((built.id, node.lineno))
        for child in ast.iter_child_nodes(node):
            visit(child, in_validator, function)

    visit(tree, False, None)
    return found


def test_no_bare_builtin_error_outside_validators():
    bare = []
    for path in sorted(PACKAGE.rglob("*.py")):
        rel = path.relative_to(PACKAGE).as_posix()
        for name, line in _builtin_errors_raised(path):
            if (rel, name) not in ALLOWED:
                bare.append(f"{rel}:{line} {name}")
    assert bare == []


def test_the_documented_errors_are_in_the_family():
    for cls in (
        fl.ParameterError,
        fl.DesignSpecificationError,
        fl.VelocityLogError,
        fl.SimulationError,
        fl.BatchError,
        fl.UnknownNameError,
    ):
        assert issubclass(cls, FrictionLabError), cls
    # The second bases keep older `except` clauses working.
    assert issubclass(fl.ParameterError, ValueError)
    assert issubclass(fl.VelocityLogError, ValueError)
    assert issubclass(fl.SimulationError, RuntimeError)
    assert issubclass(fl.BatchError, RuntimeError)
    assert issubclass(fl.UnknownNameError, KeyError)


def test_one_except_clause_catches_bad_input_of_every_kind():
    for bad in (
        lambda: fl.Plant(J=-1.0),  # a parameter
        lambda: fl.analysis.dwell_time_bound(0.5, 1.0),  # (32), once a bare ValueError
        lambda: fl.design_from_damping(-1.0, 10.0),  # a design
        lambda: fl.get_scenario("no-such-scenario"),  # a name
        lambda: fl.analysis.read_velocity_log(Path("/nonexistent/log.csv")),  # a log
        lambda: fl.load_scenario(Path("/nonexistent/s.toml")),  # once a FileNotFoundError
        lambda: fl.load_scenario(Path(__file__).parent),  # a folder: IsADirectoryError
        lambda: fl.sim.settling_time([0.0], [1.0], 1.0),  # a trace too short
    ):
        with pytest.raises(FrictionLabError):
            bad()


def test_unknown_name_reads_as_a_sentence():
    with pytest.raises(fl.UnknownNameError) as info:
        fl.get_scenario("paper-lugre")
    assert str(info.value).startswith("unknown scenario 'paper-lugre'; known: ")


def test_exit_codes_are_decided_in_one_place():
    assert exit_code(fl.SimulationError("x")) == EXIT_FAILED_RUN == 1
    assert exit_code(fl.BatchError("s", "x")) == EXIT_FAILED_RUN
    for exc in (fl.ParameterError("x"), fl.UnknownNameError("x"), fl.VelocityLogError("x")):
        assert exit_code(exc) == EXIT_BAD_INPUT == 2


def test_cli_exits_2_on_bad_input():
    runner = CliRunner()
    result = runner.invoke(app, ["simulate", "--scenario", "no-such-scenario", "--out", "x"])
    assert result.exit_code == 2
    assert "unknown scenario 'no-such-scenario'" in result.output
    result = runner.invoke(app, ["design", "--zeta", "-1", "--wn", "10"])
    assert result.exit_code == 2


@pytest.mark.parametrize("table", ["friction", "compensator", "controller", "reference"])
def test_an_overlong_tag_is_echoed_bounded(table):
    # Issue 20: a 100,000-character `model =`/`kind =` came back whole in the message.
    data = fl.get_scenario("paper-coulomb-62.8-adaptive").model_dump()
    data[table]["model" if table == "friction" else "kind"] = "x" * 100_000
    with pytest.raises(fl.ParameterError) as info:
        fl.Scenario.from_dict(data)
    text = str(info.value)
    assert f"{table}: Input tag 'xxx" in text and "(100000 characters)" in text
    assert len(text) < 1000  # the expected tags are listed, the input is cut


def _family() -> set[type]:
    """Every exception and warning class of the family the package's modules hold."""
    found = set()
    for module in _modules():
        for obj in vars(module).values():
            if inspect.isclass(obj) and issubclass(obj, FrictionLabError | FrictionLabWarning):
                found.add(obj)
    return found


def test_every_error_is_defined_in_errors_and_exported_at_the_top_level():
    # Issue 16, item 7: one errors module; the other modules import from it, and each
    # error is fl.NAME like the others (BlockCompositionError was missing).
    errors = [cls for cls in _family() if issubclass(cls, FrictionLabError)]
    assert len(errors) >= 16
    elsewhere = sorted(
        f"{c.__module__}.{c.__name__}" for c in errors if c.__module__ != "frictionlab.errors"
    )
    assert elsewhere == []
    for cls in errors:
        assert cls.__name__ in fl.errors.__all__ and cls.__name__ in fl.__all__, cls
        assert getattr(fl, cls.__name__) is cls


def _tree() -> dict[str, tuple[str, tuple[str, ...]]]:
    """Class name -> (its parent in the docstring's tree, the "also a X" bases)."""
    doc = fl.errors.__doc__
    parents: dict[str, tuple[str, tuple[str, ...]]] = {}
    stack: list[str] = []
    for line in doc.splitlines():
        continued = re.match(r"^    [│ ]*\(also an? (\w+)\)", line)
        if continued and stack:  # a second base on the line below the name
            parent, also = parents[stack[-1]]
            parents[stack[-1]] = (parent, (*also, continued.group(1)))
            continue
        match = re.match(r"^    ((?:[│ ]   )*)(?:[├└]── )?([A-Z]\w+(?:Error|Warning))\b(.*)", line)
        if not match:
            continue
        depth = len(match.group(1)) // 4 + (1 if "── " in line else 0)
        name = match.group(2)
        also = tuple(re.findall(r"also an? (\w+)", match.group(3)))
        if depth == 0:
            stack = [name]
            parents[name] = ("", also)
            continue
        stack = stack[:depth] + [name]
        parents[name] = (stack[depth - 1], also)
    return parents


def test_the_errors_tree_in_the_docstring_is_the_class_tree():
    # The one tree (errors.py's docstring, shown on the API page) names every class of the
    # family under its real parent, with its builtin second base, so it cannot go stale.
    tree = _tree()
    family = {cls.__name__: cls for cls in _family()}
    family.update(FrictionLabError=FrictionLabError, FrictionLabWarning=FrictionLabWarning)
    assert set(tree) == set(family)
    for name, (parent, also) in tree.items():
        cls = family[name]
        if parent:
            assert cls.__bases__[0] is family[parent], (name, parent)
        for base in also:
            assert issubclass(cls, getattr(builtins, base)), (name, base)
    # a "(also a ...)" continuation line counts: OutputNotOursError's FileExistsError
    assert tree["OutputNotOursError"] == ("OutputFolderError", ("FileExistsError",))


def test_a_refused_output_folder_is_in_the_family_and_still_an_os_error(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "mine.txt").write_text("x")
    with pytest.raises(fl.OutputNotOursError) as info:
        with fl.io.atomic_directory(out):
            pass
    assert isinstance(info.value, FileExistsError | FrictionLabError)
    assert exit_code(info.value) == EXIT_BAD_INPUT
