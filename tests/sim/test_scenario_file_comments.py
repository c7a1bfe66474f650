"""The scenario files' comments list the whole catalogue (issue 20, item 7): every
registered friction model and compensator, not the paper's three models and four
compensators. A newly registered block fails this until the comments name it."""

import re
from pathlib import Path

import pytest

import frictionlab.sim.scenario  # noqa: F401  (registers every block)
from frictionlab.friction import FRICTION_MODELS
from frictionlab.observers import COMPENSATORS

FILES = sorted((Path(__file__).parents[2] / "scenarios").glob("*.toml"))


def _comment_names(text: str, table: str, key: str) -> set[str]:
    """The names in the ``# key: a | b | ...`` comment of ``[table]``."""
    body = text.split(f"\n[{table}]\n", 1)[1].split("\n[", 1)[0]
    comment = " ".join(
        line.lstrip("#").strip() for line in body.splitlines() if line.startswith("#")
    )
    listed = comment.split(f"{key}:", 1)[1].split("—", 1)[0]
    return {name.strip() for name in re.split(r"\|", listed) if name.strip()}


def _package_blocks(registry) -> set[str]:
    """The registered names of the package's own blocks (not a test's toy block, which
    tests/sim/test_toy_block.py registers at import, in the same session)."""
    return {n for n in registry if registry.get(n).__module__.startswith("frictionlab.")}


@pytest.mark.parametrize("path", FILES, ids=[p.name for p in FILES])
def test_the_comments_name_every_registered_block(path):
    text = path.read_text(encoding="utf-8")
    assert _comment_names(text, "friction", "model") == _package_blocks(FRICTION_MODELS)
    assert _comment_names(text, "compensator", "kind") == _package_blocks(COMPENSATORS)


def test_there_are_scenario_files():
    assert len(FILES) >= 2
