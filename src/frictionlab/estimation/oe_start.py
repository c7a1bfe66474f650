"""Where an output-error fit starts: given values, or a static map's parameters.

:func:`~frictionlab.estimation.output_error.fit_output_error` starts from the
least-squares estimates and typical contact values
(:mod:`frictionlab.estimation.oe_parameters`); ``start=`` replaces some of them. A
static map (``frictionlab estimate-map``: a :class:`StaticMapFit`, one of its
:class:`MapFit` entries, or its ``map.json`` read by :func:`read_map_start`) gives the
fitted model its entry of the same name, or its steady-state twin's
(:data:`~frictionlab.estimation.static_map.STEADY_STATE_OF`: LuGre's steady sliding is
the Stribeck map, so a LuGre fit starts from the Stribeck ``Fc, Fs, ws, Fv``, offset);
a parameter of the same name carries over, and the map's parameters the model does not
fit are left out (an ``offset`` with no offset term, say).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from frictionlab.errors import ParameterError
from frictionlab.estimation.map_result import MapFit, StaticMapFit
from frictionlab.estimation.static_map import STEADY_STATE_OF

__all__ = ["MapStart", "read_map_start", "resolve_start"]


@dataclass(frozen=True)
class MapStart:
    """A static map's parameters by model, as a start of output-error fits.

    Attributes
    ----------
    models : dict of str to dict of str to float
        Catalogue name -> the map's parameter values (SI units); non-finite ones left out.
    source : str
        Where the map came from (a file, or ``"static map"``).
    """

    models: Mapping[str, Mapping[str, float]] = field(default_factory=dict)
    source: str = "static map"

    @classmethod
    def of(cls, fit: StaticMapFit, source: str = "static map") -> MapStart:
        """The start of every model in ``fit``."""
        return cls({name: _finite({k: e.value for k, e in m.parameters.items()})
                    for name, m in fit.models.items()}, source)  # fmt: skip

    def entry(self, model: str) -> tuple[str, Mapping[str, float]] | None:
        """``(map model, values)`` for ``model``: its own entry, or its steady-state twin's."""
        for name in (model, STEADY_STATE_OF.get(model)):
            if name is not None and name in self.models:
                return name, self.models[name]
        return None


def _finite(values: Mapping[str, Any]) -> dict[str, float]:
    return {k: float(v) for k, v in values.items()
            if isinstance(v, int | float) and math.isfinite(v)}  # fmt: skip


def read_map_start(path: str | Path) -> MapStart:
    """Read ``map.json`` (written by ``frictionlab estimate-map``) as a :class:`MapStart`.

    Raises
    ------
    ParameterError
        A file that cannot be read, is not JSON, or has no ``models`` of
        ``{"parameters": {NAME: {"value": ...}}}`` (the schema of docs/measured-data.md).
    """
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ParameterError(f"--oe-start: cannot read {path} as map.json: {exc}") from None
    models = data.get("models") if isinstance(data, dict) else None
    if not isinstance(models, dict) or not models:
        raise ParameterError(f"--oe-start: {path} has no \"models\" (not a map.json of "
                             "frictionlab estimate-map)")  # fmt: skip
    out: dict[str, dict[str, float]] = {}
    for name, entry in models.items():
        params = entry.get("parameters") if isinstance(entry, dict) else None
        if not isinstance(params, dict):
            raise ParameterError(f"--oe-start: {path}: models.{name} has no \"parameters\"")
        out[name] = _finite({k: p.get("value") if isinstance(p, dict) else None
                             for k, p in params.items()})  # fmt: skip
    return MapStart(out, str(path))


def resolve_start(
    start: Mapping[str, float] | MapFit | StaticMapFit | MapStart | None,
    model: str,
    fitted: tuple[str, ...],
) -> tuple[dict[str, float], str]:
    """The start values of fitting ``model`` and a line saying where they came from.

    Parameters
    ----------
    start : mapping, MapFit, StaticMapFit, MapStart or None
        A mapping is taken as it is (a name ``model`` does not fit is refused later, by
        :func:`~frictionlab.estimation.oe_parameters.start_at`); a map gives its entry
        of ``model`` or of its steady-state twin, only the names in ``fitted``.
    model : str
    fitted : tuple of str
        The quantities the fit has (the model's fields, ``offset``, ``inertia``).
    """
    base = "least squares and typical contact values"
    if start is None:
        return {}, base
    if isinstance(start, StaticMapFit):
        start = MapStart.of(start)
    if isinstance(start, MapFit):
        name, values, source = start.name, _finite({k: e.value for k, e in
                                                    start.parameters.items()}), "static map"
    elif isinstance(start, MapStart):
        found = start.entry(model)
        if found is None:
            return {}, f"{base} ({start.source} has no {model!r} map nor its twin's)"
        (name, values), source = found, start.source
    elif isinstance(start, Mapping):
        values = dict(start)
        return values, f"given values of {', '.join(values)}; the rest {base}"
    else:
        raise ParameterError(
            "start must be a mapping of parameter -> value, a MapFit, a StaticMapFit or "
            f"a MapStart; got {type(start).__name__}"
        )
    used = {k: v for k, v in values.items() if k in fitted}
    if not used:
        return {}, f"{base} ({source}: the {name!r} map has none of its parameters)"
    label = f"{name!r} map"
    if name == model and model in STEADY_STATE_OF:
        label += f" (its steady sliding, the {STEADY_STATE_OF[model]!r} fit)"
    rest = [k for k in fitted if k not in used]
    tail = f"; {', '.join(rest)} from {base}" if rest else ""
    return used, f"the {label} of {source} ({', '.join(used)}){tail}"
