"""docs/analysis.md names only functions that exist."""

import re
from pathlib import Path

import frictionlab.analysis as an
from frictionlab import plotting

DOC = Path(__file__).resolve().parents[2] / "docs" / "analysis.md"


def test_every_tool_in_the_theory_table_exists():
    # The "Tool" column of the "Theory to tool" table; it once named `percent_overshoot`,
    # which never existed (the function is `second_order_overshoot`).
    rows = [line for line in DOC.read_text(encoding="utf-8").splitlines() if line.startswith("|")]
    tools = [row.split("|")[2] for row in rows[2:]]
    names = {m for cell in tools for m in re.findall(r"`([A-Za-z_][\w.]*)", cell)}
    assert "second_order_overshoot" in names
    missing = []
    for name in sorted(names):
        module, _, attr = name.rpartition(".")
        owner = plotting if module == "plotting" else an
        if module not in ("", "plotting") or not hasattr(owner, attr):
            missing.append(name)
    assert missing == []
