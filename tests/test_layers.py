"""The layers of docs/architecture.md, enforced with import-linter (``lint-imports``).

The contracts are in pyproject.toml (``[tool.importlinter]``); this test runs the tool,
so the README's test command (and CI) fails on an upward import or a cycle.
"""

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT_IMPORTS = Path(sys.executable).with_name("lint-imports")


def _run(config: Path, pythonpath: Path | None = None) -> subprocess.CompletedProcess:
    if not LINT_IMPORTS.exists():
        pytest.fail(f"{LINT_IMPORTS} is missing: install the test extras (.[test])")
    env = None if pythonpath is None else {**os.environ, "PYTHONPATH": str(pythonpath)}
    return subprocess.run(
        [str(LINT_IMPORTS), "--config", str(config), "--no-cache"],
        cwd=ROOT if pythonpath is None else pythonpath.parent,
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )


def test_the_import_contracts_are_kept():
    proc = _run(ROOT / "pyproject.toml")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "0 broken" in proc.stdout


def test_the_layers_contract_catches_an_upward_import(tmp_path):
    # Without its ignored lines the layers contract finds the deliberate upward import
    # plotting/report -> report/traces: the check is live, not vacuous.
    config = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    contracts = config["tool"]["importlinter"]["contracts"]
    layers = next(c for c in contracts if c["type"] == "layers")
    layers.pop("ignore_imports")
    path = _config(tmp_path, [layers])
    proc = _run(path)
    assert proc.returncode != 0
    assert "frictionlab.plotting.report -> frictionlab.report.traces" in proc.stdout


# Each back-edge issue 16 (item 7) removed, put back lazily inside a function as they
# were, in a copy of the package: the contracts as they are in pyproject.toml break.
BACK_EDGES = {
    "sim/result.py": "frictionlab.plotting.simulation",
    "sim/scenario.py": "frictionlab.io.columns",
    "io/results.py": "frictionlab.plotting.simulation",
    "analysis/curves.py": "frictionlab.plotting.analysis",
}


@pytest.mark.parametrize("module", sorted(BACK_EDGES))
def test_a_back_edge_to_io_or_plotting_breaks_a_contract(tmp_path, module):
    shutil.copytree(ROOT / "src" / "frictionlab", tmp_path / "src" / "frictionlab")
    target = BACK_EDGES[module]
    with (tmp_path / "src" / "frictionlab" / module).open("a", encoding="utf-8") as fh:
        fh.write(f"\n\ndef _back_edge():\n    import {target}\n\n    return {target}\n")
    proc = _run(ROOT / "pyproject.toml", pythonpath=tmp_path / "src")
    assert proc.returncode != 0, proc.stdout
    source = "frictionlab." + module.removesuffix(".py").replace("/", ".")
    assert f"{source} -> {target}" in proc.stdout
    # Not merely the layers contract, whose ignore list could let it through: a forbidden
    # contract without ignores breaks too.
    assert re.search(r"(Results are data|sim imports nothing of io).* BROKEN", proc.stdout, re.S)


def _config(tmp_path: Path, contracts: list[dict]) -> Path:
    lines = ["[tool.importlinter]", 'root_package = "frictionlab"', ""]
    for contract in contracts:
        lines += ["[[tool.importlinter.contracts]]"]
        for key, value in contract.items():
            lines.append(f"{key} = {_toml(value)}")
    path = tmp_path / "contracts.toml"
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def _toml(value) -> str:
    if isinstance(value, list):
        return "[" + ", ".join(_toml(v) for v in value) + "]"
    return '"' + str(value).replace('"', '\\"') + '"'
