"""Markdown and HTML rendering of report blocks."""

import re

import pytest

from frictionlab.report.render import (
    Bullets,
    Figure,
    Heading,
    Paragraph,
    TableBlock,
    render_html,
    render_markdown,
)
from frictionlab.report.tables import Table, pid_table

# A 1×1 transparent PNG.
PNG = bytes.fromhex(
    "89504e470d0a1a0a0000000d49484452000000010000000108060000001f15c4890000000d49444154789c"
    "6360000002000154a24f5d0000000049454e44ae426082"
)


def blocks():
    table = Table(title="T", header=["a", "b|c"], rows=[[1.23456789, None], ["x<y", 3]])
    return [
        Heading(1, "Title"),
        Paragraph("Some `code` and **bold** and <script>."),
        Bullets(["one", "two"]),
        TableBlock(table, note="note"),
        Figure("fig", "A caption"),
    ]


def test_markdown_has_tables_images_and_escaped_pipes():
    md = render_markdown(blocks())
    assert md.startswith("# Title\n")
    assert "| a | b\\|c |" in md
    assert "| 1.235 | — |" in md
    assert "![A caption](fig.png)" in md
    assert "- one\n- two" in md


def test_html_is_self_contained_and_escapes_text(tmp_path):
    (tmp_path / "fig.png").write_bytes(PNG)
    page = render_html(blocks(), tmp_path, title="t")
    assert "<script>" not in page
    assert "&lt;script&gt;" in page
    assert "<code>code</code>" in page and "<strong>bold</strong>" in page
    assert "data:image/png;base64," in page
    assert not re.search(r'(src|href)="https?:', page)
    assert page.count("<table>") == 1


def test_pid_table_compares_derived_and_printed_gains():
    table = pid_table()
    rows = {(row[0], row[1]): row for row in table.rows}
    # (72) with J = 3.8623e-4: Ki = J wn^3 = 95.66 at 62.8 rad/s, the printed (78).
    assert rows[(62.8, "Ki")][2] == pytest.approx(95.66, abs=0.01)
    # DESIGN.md: at 220 rad/s, (72) gives Kp ≈ 40.19 against the printed 40.16.
    assert rows[(220.0, "Kp")][2] == pytest.approx(40.19, abs=0.01)
    assert rows[(220.0, "Kp")][3] == 40.16
    # Printed Kd = 0.04 against the derived 0.04245 at 62.8 rad/s: 5.8 % below.
    assert rows[(62.8, "Kd")][4] == pytest.approx(-5.8, abs=0.1)


def test_a_claim_renders_as_its_table_and_one_sentence(tmp_path):
    from frictionlab.report.document import _claim_blocks, _verdict, claim_table
    from frictionlab.report.framework import SUPPORTED, Claim, Row

    claim = Claim(
        key="k",
        figure="Figure 4",
        paper="A statement.",
        criterion="x ≥ 10.",
        verdict=SUPPORTED,
        rows=[Row("x, a ratio", "×43", "≥ 10", True), Row("y", "3 N·m")],
        conclusion="It holds, but it is fragile.",
        caveat="fragile: ×7.6 at dt/2",
    )
    table = claim_table(claim)
    assert table.header == ["quantity", "value", "criterion", "met"]
    assert table.rows == [["x, a ratio", "×43", "≥ 10", "✔"], ["y", "3 N·m", "—", "—"]]
    # The verdict itself says what is fragile.
    assert _verdict(claim) == "✔ supported (fragile: ×7.6 at dt/2)"
    md = render_markdown(_claim_blocks([claim], "Figure 4"))
    assert "| quantity | value | criterion | met |\n|---|---|---|---|\n| x, a ratio | ×43 |" in md
    assert "**Verdict: ✔ supported (fragile: ×7.6 at dt/2).** It holds, but it is fragile." in md
    assert "****" not in md  # a table without a title has no empty bold title
    page = render_html(_claim_blocks([claim], "Figure 4"), tmp_path, title="t")
    assert "<table><thead>" in page and "<caption>" not in page
    assert claim.evidence == "x, a ratio: ×43; y: 3 N·m. It holds, but it is fragile."
