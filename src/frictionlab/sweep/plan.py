"""A sweep expanded: every run's scenario, validated, and the layout of its results.

:func:`expand` builds each run's scenario through :meth:`Scenario.with_values`, the
validation of a scenario file, before anything runs; a value refused is a
:class:`~frictionlab.errors.SweepError` naming the axis or draw (its path), the value
and the range.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Any

import numpy as np

from frictionlab.errors import ParameterError, SweepError, bounded_repr
from frictionlab.sim.scenario import Scenario
from frictionlab.sweep.spec import Sweep, _strip

__all__ = ["SweepPlan", "describe_path", "expand"]


@dataclass(frozen=True, eq=False)
class SweepPlan:
    """A sweep expanded: every run's scenario, validated, and the result's layout.

    Attributes
    ----------
    sweep : Sweep
    base : Scenario
        The base scenario with the sweep's settings.
    dims : tuple of str
        The result's dimensions: the axes' paths (``cross`` without draws) or ``("run",)``.
    shape : tuple of int
        Their lengths; ``prod(shape) == len(scenarios)`` (C order).
    coords : dict of str to (tuple of str, ndarray, dict)
        Each swept or drawn path -> (its dimensions, its values, its attributes:
        :func:`describe_path`).
    scenarios : tuple of Scenario
        The runs, in C order of ``shape``.
    digest : str
        :meth:`Sweep.digest`.
    """

    sweep: Sweep
    base: Scenario
    dims: tuple[str, ...]
    shape: tuple[int, ...]
    coords: dict[str, tuple[tuple[str, ...], np.ndarray, dict]]
    scenarios: tuple[Scenario, ...]
    digest: str

    @property
    def n_runs(self) -> int:
        """Number of runs."""
        return len(self.scenarios)


def _check_path(base: Scenario, what: str, path: str, value: Any) -> None:
    """Refuse a path that is not a parameter of the base scenario."""
    try:
        base.with_values({path: value})
    except ParameterError as exc:
        text = _strip(exc)
        if "unknown parameter" in text or "is a value, not a table" in text or "dotted" in text:
            raise SweepError(f"{what} {path}: unknown path: {text}") from None


def _refused(base: Scenario, sweep: Sweep, i: int, values: dict, exc: ParameterError) -> SweepError:
    """The error of run ``i``: the one axis or draw whose value alone is refused, else the
    combination (a cross-check such as LuGre's ``Fs >= Fc`` between two of them)."""
    drawn = {d.path for d in sweep.draw}
    for path, value in values.items():
        try:
            base.with_values({path: value})
        except ParameterError as alone:
            what = "draw" if path in drawn else "axis"
            return SweepError(
                f"{what} {path}: value {bounded_repr(value)} (run {i}) is refused: {_strip(alone)}"
            )
    shown = ", ".join(f"{p} = {bounded_repr(v)}" for p, v in values.items())
    return SweepError(f"run {i} ({shown}) is refused: {_strip(exc)}")


def describe_path(base: Scenario, path: str) -> dict[str, Any]:
    """What a path is, from its field's description (``"what, unit (range)"``) and the
    base scenario: ``{"long_name": ..., "units": ..., "base_value": ...}`` (the parts
    found; nothing for a path inside a table the field does not describe)."""
    from frictionlab.sim.catalogue import _split_description

    *tables, key = path.split(".")
    node: Any = base
    for part in tables:
        node = getattr(node, part, None)
    fields = getattr(type(node), "model_fields", {})
    if key not in fields:
        return {}
    what, unit, _ = _split_description(fields[key].description or "")
    info: dict[str, Any] = {"long_name": what, "units": unit}
    value = getattr(node, key, None)
    if isinstance(value, int | float | str) and not isinstance(value, bool):
        info["base_value"] = value
    return {k: v for k, v in info.items() if v != ""}


def expand(sweep: Sweep) -> SweepPlan:
    """Build every run's scenario, validated; the first value refused is an error.

    Raises
    ------
    SweepError
        An unknown path, or a value the scenario refuses: the message names the axis or
        draw (its path), the value, its run and the allowed range; a combination of
        values refused together (a cross-check) names them all.
    """
    base = sweep.base_scenario()
    options = sweep.sweep
    axes = [(a.path, a.points()) for a in sweep.axis]
    if options.mode == "cross":
        grid = list(itertools.product(*(values for _, values in axes)))
    else:
        grid = list(zip(*(values for _, values in axes), strict=True)) if axes else [()]
    draws = max(1, options.draws)
    n = len(grid) * draws
    drawn = {
        d.path: d.sample(np.random.default_rng([options.seed, k]), n)
        for k, d in enumerate(sweep.draw)
    }
    for path, values in axes:
        _check_path(base, "axis", path, values[0])
    for path, values in drawn.items():
        _check_path(base, "draw", path, float(values[0]))
    scenarios = []
    for i in range(n):
        values = dict(zip((p for p, _ in axes), grid[i // draws], strict=True))
        values.update({path: float(v[i]) for path, v in drawn.items()})
        try:
            scenarios.append(base.with_values(values))
        except ParameterError as exc:
            raise _refused(base, sweep, i, values, exc) from None
    about = {p: describe_path(base, p) for p in [p for p, _ in axes] + list(drawn)}
    if options.mode == "cross" and not sweep.draw:
        dims = tuple(p for p, _ in axes)
        shape = tuple(len(v) for _, v in axes)
        coords = {p: ((p,), np.asarray(v), about[p]) for p, v in axes}
    else:
        dims, shape = ("run",), (n,)
        coords = {
            p: (("run",), np.asarray([pt[k] for pt in grid for _ in range(draws)]), about[p])
            for k, (p, _) in enumerate(axes)
        }
        coords.update({p: (("run",), v, about[p]) for p, v in drawn.items()})
    return SweepPlan(sweep, base, dims, shape, coords, tuple(scenarios), sweep.digest(base))
