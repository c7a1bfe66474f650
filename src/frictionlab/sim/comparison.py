"""One base scenario, several compensators: the scenarios of a comparison and its table.

``frictionlab compare BASE --compensators a,b,c`` builds, for each compensator kind, the
base scenario with that compensator (:func:`comparison_scenarios`), runs them and writes
one table of their metrics (:func:`metrics_table`) and one figure.

Where each compensator's parameters come from, first match wins, then overridden by the
values given for that kind (``--set adaptive.K=50``, ``--set
lugre-observer.friction.sigma0=4e4``: a dotted path into a nested table):

1. the base scenario's own compensator, when it is of that kind;
2. the defaults derived from the paper's design or the plant
   (:func:`frictionlab.sim.defaults.default_compensator`, every kind of the catalogue);
3. the class's own defaults. A kind with a required parameter that none of these gives
   is refused with the parameter named and how to give it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from frictionlab.errors import ParameterError, bounded_repr
from frictionlab.observers.compensators import COMPENSATORS
from frictionlab.sim import defaults
from frictionlab.sim.scenario import Scenario

__all__ = [
    "SCENARIO_KEYS",
    "comparison_name",
    "comparison_scenarios",
    "metrics_table",
]

SCENARIO_KEYS = ("plant", "friction", "controller", "reference", "settings")
"""Top-level tables of a scenario a comparison's values may change in the base."""


def comparison_name(base: Scenario) -> str:
    """The base's name without its compensator's suffix (``paper-lugre-62.8``)."""
    suffix = f"-{base.compensator.kind}"
    return base.name.removesuffix(suffix) if base.name.endswith(suffix) else base.name


def comparison_scenarios(
    base: Scenario,
    kinds: Sequence[str],
    values: Mapping[str, Any] | None = None,
) -> list[Scenario]:
    """The base scenario once per compensator kind, each validated whole.

    Parameters
    ----------
    base : Scenario
        Plant, friction, controller, reference and settings of every run.
    kinds : sequence of str
        Registered compensator kinds (``frictionlab models``), each at most once.
    values : mapping of str to object, optional
        Dotted paths and values: ``"adaptive.K"`` (the compensator of that kind, which
        must be one of ``kinds``), ``"fixed.friction.Fc"``, ``"adaptive"`` with a table
        of several, or a path into the base (``"plant.J"``, ``"settings.t_end"``, or a
        whole table: ``"friction"``; first part one of :data:`SCENARIO_KEYS`).

    Returns
    -------
    list of Scenario
        Named ``<base>-<kind>`` (:func:`comparison_name`), in the order of ``kinds``.

    Raises
    ------
    ParameterError
        An unknown or repeated kind, a path that names neither a compared kind nor a
        scenario table, a value out of range, or a required parameter no source gives.

    Examples
    --------
    >>> import frictionlab as fl
    >>> from frictionlab.sim.comparison import comparison_scenarios
    >>> base = fl.get_scenario("paper-lugre-62.8-none")
    >>> runs = comparison_scenarios(base, ["none", "adaptive"], {"adaptive.K": 50.0})
    >>> [s.name for s in runs], runs[1].compensator.K
    (['paper-lugre-62.8-none', 'paper-lugre-62.8-adaptive'], 50.0)
    """
    kinds = list(kinds)
    if not kinds:
        raise ParameterError("compensators: give at least one compensator kind")
    for kind in kinds:
        if kind not in COMPENSATORS:
            COMPENSATORS.get(kind)  # raises UnknownNameError listing the known kinds
    repeated = sorted({k for k in kinds if kinds.count(k) > 1})
    if repeated:
        raise ParameterError(f"compensators: {', '.join(repeated)} given more than once")
    per_kind: dict[str, dict[str, Any]] = {kind: {} for kind in kinds}
    on_base: dict[str, Any] = {}
    for path, value in (values or {}).items():
        head, _, rest = str(path).partition(".")
        if head in per_kind and rest:
            per_kind[head][rest] = value
        elif head in per_kind and isinstance(value, Mapping):  # adaptive = {K = 50, ...}
            per_kind[head].update(value)
        elif head in SCENARIO_KEYS:  # a value in the base, or a whole table of it
            on_base[path] = value
        else:
            raise ParameterError(
                f"set: {bounded_repr(path)} names no compared compensator and no scenario "
                f"table; use KIND.PARAMETER with KIND one of {', '.join(kinds)} "
                f"(adaptive.K), or one of {', '.join(SCENARIO_KEYS)} (plant.J)"
            )
    if on_base:
        base = base.with_values(on_base)
    stem = comparison_name(base)
    return [_with_compensator(base, kind, per_kind[kind], f"{stem}-{kind}") for kind in kinds]


def _with_compensator(base: Scenario, kind: str, values: dict[str, Any], name: str) -> Scenario:
    if base.compensator.kind == kind:
        table = base.compensator.model_dump()
    else:
        table = defaults.default_compensator(kind, base, values)
    data = base.model_dump()
    data["compensator"] = table
    data["name"] = name
    for path, value in values.items():
        _set(data["compensator"], path.split("."), value, kind)
    try:
        return Scenario.from_dict(data, source=f"compensator {kind}")
    except ParameterError as exc:
        text = str(exc)
        if "Field required" in text:
            text += f" (give it with --set {kind}.PARAMETER=VALUE; frictionlab models lists them)"
        raise ParameterError(text) from None


def _set(table: dict, parts: list[str], value: Any, kind: str) -> None:
    """Set ``value`` at the dotted path ``parts`` of a compensator's (nested) table."""
    for depth, part in enumerate(parts[:-1]):
        if not isinstance(table.get(part), dict):
            where = ".".join([kind, *parts[: depth + 1]])
            raise ParameterError(
                f"set: {where} is not a table of compensator {kind!r}; give the whole "
                f'table first (--set {where}="{{...}}"), then its values'
            )
        table = table[part]
    table[parts[-1]] = value


def metrics_table(
    names: Sequence[str],
    metrics: Sequence[Mapping[str, float | None]],
    units: Mapping[str, str],
    *,
    row_header: str = "compensator",
) -> tuple[str, str]:
    """The metrics of a comparison as ``(csv_text, markdown_text)``, one row per run.

    Parameters
    ----------
    names : sequence of str
        Row labels (the compensator kinds).
    metrics : sequence of mapping
        Each run's metrics (:meth:`Metrics.as_dict`), the same keys in each.
    units : mapping of str to str
        Unit of each metric (:data:`frictionlab.sim.series.METRIC_UNITS`), put in the
        column headers.
    row_header : str
        The header of the column of row labels.

    Returns
    -------
    tuple of str
        CSV (empty cell where a metric does not apply, full precision) and a Markdown
        table (``n/a``, 5 significant digits).

    Examples
    --------
    >>> csv, md = metrics_table(["none"], [{"itae": 0.5, "final_a_c_hat": None}],
    ...                         {"itae": "rad·s²", "final_a_c_hat": "rad/s²"})
    >>> csv.splitlines()
    ['compensator,itae [rad·s²],final_a_c_hat [rad/s²]', 'none,0.5,']
    """
    if len(names) != len(metrics):
        raise ParameterError(f"{len(names)} names for {len(metrics)} sets of metrics")
    if not metrics:
        raise ParameterError("metrics_table: no runs")
    keys = list(metrics[0])
    headers = [row_header, *(f"{k} [{units[k]}]" if units.get(k) else k for k in keys)]
    csv_rows = [",".join(headers)]
    md_rows = ["| " + " | ".join(headers) + " |", "|" + "---|" * len(headers)]
    for name, row in zip(names, metrics, strict=True):
        if list(row) != keys:
            raise ParameterError(f"metrics of {name!r} have other keys than the first run's")
        values = [row[k] for k in keys]
        csv_rows.append(",".join([name, *(_csv(v) for v in values)]))
        md_rows.append("| " + " | ".join([name, *(_md(v) for v in values)]) + " |")
    return "\n".join(csv_rows) + "\n", "\n".join(md_rows) + "\n"


def _csv(value: float | None) -> str:
    return "" if value is None or not math.isfinite(value) else repr(float(value))


def _md(value: float | None) -> str:
    return "n/a" if value is None or not math.isfinite(value) else f"{value:.5g}"
