"""The layers of docs/architecture.md, enforced with import-linter (``lint-imports``).

The contracts are in pyproject.toml (``[tool.importlinter]``); this test runs the tool,
so the README's test command (and CI) fails on an upward import or a cycle.
"""

import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def _run(config: Path) -> subprocess.CompletedProcess:
    if not LINT_IMPORTS.exists():
        pytest.fail(f"{LINT_IMPORTS} is missing: install the test extras (.[test])")
    return subprocess.run(
        [str(LINT_IMPORTS), "--config", str(config), "--no-cache"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_the_import_contracts_are_kept():
    proc = _run(ROOT / "pyproject.toml")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "0 broken" in proc.stdout


def test_the_layers_contract_catches_an_upward_import(tmp_path):
    # Without its ignored lines the contract finds the deliberate upward import sim/result ->
    # plotting, io/results: the check is live, not vacuous.
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    contracts = config["tool"]["importlinter"]["contracts"]
    layers = next(c for c in contracts if c["type"] == "layers")
    layers.pop("ignore_imports")
    lines = ["[tool.importlinter]", 'root_package = "frictionlab"', ""]
    lines += ["[[tool.importlinter.contracts]]"]
    for key, value in layers.items():
        lines.append(f"{key} = {_toml(value)}")
    path = tmp_path / "contracts.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    proc = _run(path)
    assert proc.returncode != 0
    assert "frictionlab.sim.result -> frictionlab.plotting" in proc.stdout


def _toml(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return '"' + str(value).replace('"', '\\"') + '"'
