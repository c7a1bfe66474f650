"""Static-map outputs: ``map.json`` and ``friction.toml`` (``frictionlab estimate-map``).

Both written atomically (:mod:`frictionlab.io.atomic`). ``map.json`` is the fit's
``to_dict()`` (schema in ``docs/measured-data.md``), non-finite numbers as ``null``;
``friction.toml`` the selected model's ``[friction]`` table, ready for a scenario file.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

from frictionlab.io.atomic import write_text_atomic
from frictionlab.io.estimates import json_safe

if TYPE_CHECKING:
    from frictionlab.estimation.map_result import StaticMapFit

__all__ = ["map_json", "write_map_files"]


def map_json(fit: StaticMapFit) -> str:
    """The text of ``map.json``: indented JSON, ``null`` for a number that is not finite."""
    return (
        json.dumps(json_safe(fit.to_dict()), indent=2, allow_nan=False, ensure_ascii=False) + "\n"
    )


def write_map_files(fit: StaticMapFit, folder: str | Path) -> list[Path]:
    """Write ``map.json`` and ``friction.toml`` into ``folder``; return their paths."""
    folder = Path(folder)
    return [
        write_text_atomic(folder / "map.json", map_json(fit)),
        write_text_atomic(folder / "friction.toml", fit.friction_toml()),
    ]
