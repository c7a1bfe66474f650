"""Render a report, a list of blocks, as Markdown and as a self-contained HTML page.

The HTML page has no external resources: figures are embedded as base64 PNG, the style
sheet is inline, so the file opens offline in any browser. Inline markup in text is
limited to ``code`` and **bold**, which both renderers understand.
"""

from __future__ import annotations

import base64
import html
import re
from dataclasses import dataclass
from pathlib import Path

from frictionlab.report.tables import Table

__all__ = [
    "Bullets",
    "Figure",
    "Heading",
    "Paragraph",
    "TableBlock",
    "render_html",
    "render_markdown",
]


@dataclass(frozen=True)
class Heading:
    """A section heading, ``level`` 1 to 3."""

    level: int
    text: str


@dataclass(frozen=True)
class Paragraph:
    """A paragraph of text."""

    text: str


@dataclass(frozen=True)
class Bullets:
    """A bulleted list."""

    items: list[str]


@dataclass(frozen=True)
class TableBlock:
    """A table with an optional note under it."""

    table: Table
    note: str = ""


@dataclass(frozen=True)
class Figure:
    """A figure: ``stem`` names ``stem.png`` and ``stem.svg`` in the output folder."""

    stem: str
    caption: str


Block = Heading | Paragraph | Bullets | TableBlock | Figure


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render_markdown(blocks: list[Block]) -> str:
    """The report as Markdown (GitHub flavour: pipe tables, relative image links)."""
    out: list[str] = []
    for block in blocks:
        if isinstance(block, Heading):
            out.append("#" * block.level + " " + block.text)
        elif isinstance(block, Paragraph):
            out.append(block.text)
        elif isinstance(block, Bullets):
            out.append("\n".join(f"- {item}" for item in block.items))
        elif isinstance(block, TableBlock):
            t = block.table
            lines = [f"**{t.title}**", ""] if t.title else []
            lines.append("| " + " | ".join(_md_cell(h) for h in t.header) + " |")
            lines.append("|" + "|".join("---" for _ in t.header) + "|")
            lines += ["| " + " | ".join(_md_cell(c) for c in row) + " |" for row in t.cells()]
            if block.note:
                lines += ["", block.note]
            out.append("\n".join(lines))
        elif isinstance(block, Figure):
            out.append(
                f"![{block.caption}]({block.stem}.png)\n\n*{block.caption}* "
                f"([SVG]({block.stem}.svg))"
            )
        else:  # pragma: no cover - the Block union is closed
            raise TypeError(f"unknown block {block!r}")
    return "\n\n".join(out) + "\n"


def _inline(text: str) -> str:
    escaped = html.escape(text, quote=False)
    escaped = re.sub(r"`([^`]+)`", r"<code>\1</code>", escaped)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", escaped)


_STYLE = """
body { font-family: system-ui, -apple-system, "Segoe UI", sans-serif; max-width: 60rem;
       margin: 2rem auto; padding: 0 1rem; line-height: 1.5; color: #1a1a1a; }
h1, h2, h3 { line-height: 1.25; }
table { border-collapse: collapse; margin: 0.5rem 0 1rem; font-size: 0.85rem; }
th, td { border: 1px solid #bbb; padding: 0.2rem 0.5rem; text-align: right; }
th { background: #f0f0f0; }
td:first-child, td:nth-child(2) { text-align: left; }
caption { caption-side: top; font-weight: 600; text-align: left; padding-bottom: 0.3rem; }
figure { margin: 1rem 0; }
figure img { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.9rem; color: #333; }
code { background: #f4f4f4; padding: 0 0.2rem; }
.note { font-size: 0.85rem; color: #444; }
"""


def render_html(blocks: list[Block], folder: str | Path, *, title: str) -> str:
    """The report as one self-contained HTML page; figures read from ``folder``."""
    folder = Path(folder)
    body: list[str] = []
    for block in blocks:
        if isinstance(block, Heading):
            level = min(max(block.level, 1), 6)
            body.append(f"<h{level}>{_inline(block.text)}</h{level}>")
        elif isinstance(block, Paragraph):
            body.append(f"<p>{_inline(block.text)}</p>")
        elif isinstance(block, Bullets):
            items = "".join(f"<li>{_inline(item)}</li>" for item in block.items)
            body.append(f"<ul>{items}</ul>")
        elif isinstance(block, TableBlock):
            t = block.table
            head = "".join(f"<th>{_inline(h)}</th>" for h in t.header)
            rows = "".join(
                "<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in row) + "</tr>"
                for row in t.cells()
            )
            caption = f"<caption>{_inline(t.title)}</caption>" if t.title else ""
            table = f"<table>{caption}<thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>"
            if block.note:
                table += f'<p class="note">{_inline(block.note)}</p>'
            body.append(table)
        elif isinstance(block, Figure):
            data = base64.b64encode((folder / f"{block.stem}.png").read_bytes()).decode("ascii")
            body.append(
                f'<figure><img alt="{html.escape(block.caption)}" '
                f'src="data:image/png;base64,{data}"><figcaption>{_inline(block.caption)}'
                "</figcaption></figure>"
            )
        else:  # pragma: no cover - the Block union is closed
            raise TypeError(f"unknown block {block!r}")
    return (
        '<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        f"<title>{html.escape(title)}</title>\n<style>{_STYLE}</style>\n</head>\n<body>\n"
        + "\n".join(body)
        + "\n</body>\n</html>\n"
    )
