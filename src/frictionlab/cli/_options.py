"""Options that several commands share, declared once so their help cannot drift apart.

* a measured log's reading (``estimate``, ``estimate-map``: one reader,
  :func:`frictionlab.io.logs.read_log`);
* dopri5's tolerances (``simulate``, ``compare``).
"""

from __future__ import annotations

from typing import Annotated

import typer

__all__ = [
    "Atol",
    "CountsPerUnit",
    "DropDuplicates",
    "PositionUnit",
    "Rtol",
    "TimeUnit",
    "VelocityUnit",
]

DropDuplicates = Annotated[
    bool, typer.Option("--drop-duplicates", help="Drop rows that repeat the previous one.")
]
TimeUnit = Annotated[
    str | None, typer.Option("--time-unit", help="s, ms or us (default: units row, s).")
]
VelocityUnit = Annotated[
    str | None,
    typer.Option("--velocity-unit", help="rad/s, rpm, deg/s, m/s or mm/s (to SI)."),
]
PositionUnit = Annotated[
    str | None,
    typer.Option("--position-unit", help="rad, deg, m, mm or counts (to SI)."),
]
CountsPerUnit = Annotated[
    float | None,
    typer.Option("--counts-per-unit", help="Encoder counts per rad (or per m)."),
]

Rtol = Annotated[
    float | None,
    typer.Option(help="dopri5 relative tolerance, 1e-13..1e-2 (default 1e-8)."),
]
Atol = Annotated[
    float | None,
    typer.Option(help="dopri5 absolute tolerance, 1e-18..1 (default 1e-11)."),
]
