"""The layout of a CSV as recorders, DAQ tools and spreadsheets write it.

:func:`sniff_layout` reads the first :data:`HEAD_LINES` lines and finds, from the top:

* **metadata lines** before the header: blank lines, ``#`` comments (but a comment
  right above the data, as ``numpy.savetxt`` writes ``# t,w,u``, is the header), ``Key:;value``
  lines (a first cell ending in ``:``) and title lines (one non-empty cell where the
  data has several), kept as ``metadata`` (key -> the rest of the line);
* **the header row**: the first other line; its first name may be empty;
* **a units row** right under it: a line none of whose cells is a number (``ms;rpm;%``);
* **the data** from the next line on. Trailing empty fields (``1;2;3;``) and a text
  column of notes are allowed; only mapped columns are read.

The delimiter is the one of ``,`` ``;`` tab ``|`` that splits the most lines into the
same number of fields (ties in that order: ``;``, tab, ``,``, ``|``), else runs of
whitespace. **Decimal commas**: with ``;`` as the delimiter, a number written ``0,5`` is
read as 0.5 (spreadsheets in many locales write so); the file's data lines decide once
for the whole file. With ``,`` as delimiter numbers use ``.``. Fields may be quoted
(``"1,5"``), lines may end in CRLF, and a UTF-8 byte-order mark is skipped, as a
spreadsheet re-saving a file writes them.
"""

from __future__ import annotations

import csv
import re
from dataclasses import dataclass, field
from pathlib import Path

from frictionlab.io._logformats import LogError

__all__ = ["HEAD_LINES", "CsvLayout", "column_positions", "sniff_layout"]

HEAD_LINES = 200
"""Lines read to find the layout (metadata, header, units row, the first data lines)."""

_CANDIDATES = (";", "\t", ",", "|")  # tie order: a ';' file may have decimal commas
_NUMBER = re.compile(
    r"^[+-]?(\d+([.,]\d*)?|[.,]\d+)([eE][+-]?\d+)?$|^[+-]?(nan|inf|infinity)$", re.I
)
_DECIMAL_COMMA = re.compile(r"^[+-]?\d*,\d+([eE][+-]?\d+)?$")


@dataclass(frozen=True)
class CsvLayout:
    """Where a CSV's header, units and data are, and how its fields are written.

    Attributes
    ----------
    delimiter : str or None
        ``None``: runs of whitespace.
    decimal : str
        ``"."`` or ``","``.
    header : tuple of str
        The column names, stripped (the first may be empty).
    header_line : int
        1-based line of the header.
    units : tuple of str or None
        The units row's cells, one per column (``""`` where empty), or ``None``.
    units_line : int or None
    first_data_line : int
        1-based line of the first data row.
    metadata : dict of str to str
        ``Key`` -> value of the ``Key:;value`` lines above the header.
    header_width : int
        Fields of the header line as written (trailing empty ones included).
    """

    delimiter: str | None
    decimal: str
    header: tuple[str, ...]
    header_line: int
    units: tuple[str, ...] | None
    units_line: int | None
    first_data_line: int
    metadata: dict[str, str] = field(default_factory=dict)
    header_width: int = 0


def _read_head(path: Path) -> list[str]:
    lines: list[str] = []
    try:
        with path.open(encoding="utf-8-sig", newline="") as fh:
            for line in fh:
                lines.append(line.rstrip("\r\n"))
                if len(lines) >= HEAD_LINES:
                    break
    except UnicodeDecodeError as exc:
        raise LogError(
            f"{path}: not a UTF-8 text file (byte {exc.start}: {exc.reason}); save the CSV as UTF-8"
        ) from None
    return lines


def _split(line: str, delimiter: str | None) -> list[str]:
    if delimiter is None:
        return line.split()
    return [cell.strip() for cell in next(csv.reader([line], delimiter=delimiter), [])]


def _is_number(cell: str) -> bool:
    return bool(_NUMBER.match(cell))


def _sniff_delimiter(lines: list[str]) -> str | None:
    filled = [line for line in lines if line.strip() and not line.lstrip().startswith("#")]
    best, best_lines, best_fields = None, 0, 0
    for cand in _CANDIDATES:
        counts: dict[int, int] = {}
        for line in filled:
            n = len(_split(line, cand))
            if n > 1:
                counts[n] = counts.get(n, 0) + 1
        if not counts:
            continue
        fields, held = max(counts.items(), key=lambda item: (item[1], item[0]))
        if held > best_lines:
            best, best_lines, best_fields = cand, held, fields
    if best is not None and best_fields > 1:
        return best
    first = filled[0] if filled else ""
    return None if len(first.split()) > 1 else ","


def sniff_layout(path: Path) -> CsvLayout:
    """Find the metadata, header, units row and first data line of the CSV ``path``.

    Raises
    ------
    LogError
        An empty file, a file that is not UTF-8, or metadata lines followed by numbers
        where the header row (the names of the columns) should be.
    """
    lines = _read_head(path)
    if not any(line.strip() for line in lines):
        raise LogError(f"{path}: the file is empty")
    sep = _sniff_delimiter(lines)
    metadata: dict[str, str] = {}
    preamble = 0
    header_at = None
    several = any(len([c for c in _split(line, sep) if c]) > 1 for line in lines)
    comment_at = None
    for i, line in enumerate(lines):
        cells = _split(line, sep)
        filled = [c for c in cells if c]
        if not filled:
            continue
        if line.lstrip().startswith("#"):
            comment_at = i
            continue
        if cells[0].endswith(":") or (len(filled) == 1 and several and cells[0]):
            key = cells[0].rstrip(":").strip()
            metadata[key] = " ".join(filled[1:])
            preamble += 1
            continue
        header_at = i
        break
    if header_at is None:
        raise LogError(
            f"{path}: {preamble} metadata line(s) and no header row (the names of the columns)"
        )
    header = _split(lines[header_at], sep)
    if comment_at is not None and all(_is_number(c) for c in header if c):
        # numpy.savetxt's "# t,w,u": the comment just above the data names the columns
        named = _split(lines[comment_at].lstrip()[1:], sep)
        if len(named) == len(header) and comment_at == header_at - 1:
            return _finish(path, lines, sep, named, comment_at, metadata, preamble)
    return _finish(path, lines, sep, header, header_at, metadata, preamble)


def _finish(path, lines, sep, header, header_at, metadata, preamble) -> CsvLayout:
    """The units row, the first data line and the decimal mark under the header."""
    width = len(header)
    while len(header) > 1 and not header[-1]:
        header.pop()  # trailing empty fields
    if preamble and all(_is_number(c) for c in header if c):
        raise LogError(
            f"{path}:{header_at + 1}: {preamble} metadata line(s) (Key:;value) are followed "
            "by numbers, not by a header row naming the columns; add one (e.g. "
            "time;velocity;input)"
        )
    units = None
    units_line = None
    data_at = header_at + 1
    if data_at < len(lines):
        cells = _split(lines[data_at], sep)
        if any(cells) and not any(_is_number(c) for c in cells if c):
            units = tuple((cells + [""] * len(header))[: len(header)])
            units_line = data_at + 1
            data_at += 1
    decimal = "."
    if sep == ";":
        body = (c for line in lines[data_at:] for c in _split(line, sep))
        if any(_DECIMAL_COMMA.match(c) for c in body):
            decimal = ","
    return CsvLayout(
        sep, decimal, tuple(header), header_at + 1, units, units_line, data_at + 1, metadata,
        width,
    )  # fmt: skip


def column_positions(path: Path, layout: CsvLayout, specs: list[str]) -> dict[str, int]:
    """Spec (a header name, or a 0-based index written as digits) -> column position.

    Raises
    ------
    LogError
        Names missing from the header (the header is listed), an index past the last
        column, or digits that are both a column's name and another column's index.
    """
    header = list(layout.header)
    out: dict[str, int] = {}
    missing = []
    shown = ", ".join(f"{j}: {h or '(empty)'}" for j, h in enumerate(header))
    for spec in specs:
        if spec.isdigit():
            k = int(spec)
            if spec in header and header.index(spec) != k:
                raise LogError(
                    f"{path}:{layout.header_line}: column {spec!r} is both the name of column "
                    f"{header.index(spec)} and the index of column {k}; rename it in the header"
                )
            if k >= len(header):
                raise LogError(
                    f"{path}:{layout.header_line}: no column with index {k}: the header has "
                    f"{len(header)} column(s), 0 to {len(header) - 1} ({shown})"
                )
            out[spec] = k
        elif spec in header:
            out[spec] = header.index(spec)
        else:
            missing.append(spec)
    if missing:
        found = "none" if not any(header) else ", ".join(header)
        raise LogError(
            f"{path}: missing column(s) {', '.join(missing)} in the header (found: {found})"
        )
    return out
