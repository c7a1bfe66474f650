"""Many runs at once: :func:`simulate_many`, its result :class:`BatchRuns`.

A sweep (issue 18) is thousands of runs that differ in parameter values only. They are
returned as arrays, one value per run, instead of a :class:`SimulationResult` each: the
metrics by their ``metrics.json`` names, whether each run succeeded and why not, and,
on request, the decimated traces side by side.

Two engines give the same numbers: ``"single"``, one :func:`~frictionlab.sim.engine.
simulate` per scenario (the reference), and ``"batch"``, one compiled kernel over arrays
of parameters (``docs/performance.md``, "The batch kernel").
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from frictionlab.errors import ParameterError, SimulationError, bounded_repr
from frictionlab.sim.result import Metrics, SimulationResult
from frictionlab.sim.scenario import Scenario

__all__ = [
    "METRIC_NAMES",
    "BatchRuns",
    "batch_runs",
    "check_one_grid",
    "simulate_many",
    "simulate_single",
]

METRIC_NAMES: tuple[str, ...] = tuple(Metrics.__dataclass_fields__)
"""The metrics of a run, named as in ``metrics.json`` (:meth:`Metrics.as_dict`)."""


@dataclass(frozen=True, eq=False)
class BatchRuns:
    """The outcome of :func:`simulate_many`: one entry per scenario, in input order.

    Attributes
    ----------
    metrics : dict of str to ndarray
        Metric name exactly as in ``metrics.json`` (:data:`METRIC_NAMES`) -> float64
        array, shape (n,), in the metric's unit (:class:`~frictionlab.sim.result.
        Metrics`); NaN where the metric is null (does not apply) or the run failed.
    ok : ndarray of bool, shape (n,)
        Whether each run succeeded.
    reason : tuple of str
        ``""`` for a run that succeeded, else the message of its
        :class:`~frictionlab.errors.SimulationError`.
    traces : ndarray, shape (n, rows, columns), or None
        The decimated trace of each run at its ``output_rate`` (SI units, the columns of
        ``columns``); NaN rows for a failed run. None unless ``keep="traces"``.
    columns : tuple of str
        The trace's columns, named as the single run's series
        (:attr:`SimulationResult.series`) without ``t``; empty without traces.
    time : ndarray, shape (rows,), or None
        The trace's sample times, s; None without traces.

    References
    ----------
    Issue 18 (sweeps); ``docs/architecture.md`` (many runs).
    """

    metrics: dict[str, np.ndarray]
    ok: np.ndarray
    reason: tuple[str, ...]
    traces: np.ndarray | None = None
    columns: tuple[str, ...] = ()
    time: np.ndarray | None = None

    def __len__(self) -> int:
        return int(self.ok.size)


_KEEP = ("metrics", "traces")
_ENGINES = ("batch", "single")


def _check_options(keep: object, jobs: object, engine: object) -> int:
    """The validated ``jobs`` (default: the cores); refuse an unknown keep or engine."""
    if keep not in _KEEP:
        raise ParameterError(
            f"simulate_many.keep: must be one of {', '.join(_KEEP)}, not {bounded_repr(keep)}"
        )
    if engine not in _ENGINES:
        raise ParameterError(
            f"simulate_many.engine: must be one of {', '.join(_ENGINES)}, "
            f"not {bounded_repr(engine)}"
        )
    if jobs is None:
        return os.cpu_count() or 1
    if isinstance(jobs, bool) or not isinstance(jobs, int) or jobs < 1:
        raise ParameterError(
            f"simulate_many.jobs: must be an integer >= 1, not {bounded_repr(jobs)}"
        )
    return jobs


def _metric_values(metrics: Metrics) -> list[float]:
    return [math.nan if v is None else float(v) for v in metrics.as_dict().values()]


def _trace_shape(result: SimulationResult) -> tuple[tuple[str, ...], int]:
    columns = tuple(name for name in result.series if name != "t")
    return columns, int(result.t.size)


_SAME_GRID = ("dt", "t_end", "output_rate")


def check_one_grid(checked: list, keep: str) -> None:
    """With traces, refuse scenarios whose settings give different time grids (naming
    the first scenario and field that differ)."""
    if keep != "traces":
        return
    first = checked[0].settings
    for i, scenario in enumerate(checked[1:], start=1):
        for field in _SAME_GRID:
            a, b = getattr(first, field), getattr(scenario.settings, field)
            if a != b:
                raise ParameterError(
                    f"simulate_many: scenario {i} ({scenario.name!r}) has settings.{field} "
                    f"= {b!r}, scenario 0 {a!r}; keep='traces' needs one dt, t_end and "
                    "output_rate for every run"
                )


def simulate_single(scenarios: Sequence[Scenario], keep: str) -> BatchRuns:
    """The reference engine: one :func:`~frictionlab.sim.engine.simulate` per scenario,
    in this process, a :class:`SimulationError` caught into ``ok``/``reason``.

    With ``keep="traces"`` every successful run must give the same trace columns and
    rows (one loop structure and one ``t_end``/``output_rate``); a
    :class:`ParameterError` names the first scenario that differs.
    """
    from frictionlab.sim.engine import checked_scenario, simulate

    if keep == "traces" and scenarios:
        check_one_grid([checked_scenario(s) for s in scenarios], keep)
    n = len(scenarios)
    values = np.full((len(METRIC_NAMES), n), np.nan)
    ok = np.zeros(n, dtype=bool)
    reason = [""] * n
    traces: np.ndarray | None = None
    columns: tuple[str, ...] = ()
    time: np.ndarray | None = None
    for i, scenario in enumerate(scenarios):
        try:
            result = simulate(scenario)
        except SimulationError as exc:
            reason[i] = str(exc)
            continue
        ok[i] = True
        values[:, i] = _metric_values(result.metrics)
        if keep != "traces":
            continue
        shape = _trace_shape(result)
        if traces is None:
            columns, rows = shape
            traces = np.full((n, rows, len(columns)), np.nan)
            time = np.array(result.t)
        elif shape != (columns, traces.shape[1]):
            raise ParameterError(
                f"simulate_many: scenario {i} ({scenario.name!r}) gives a trace of "
                f"{shape[1]} rows with columns {', '.join(shape[0])}, the earlier runs "
                f"{traces.shape[1]} rows with {', '.join(columns)}; keep='traces' needs "
                "one loop structure and one t_end and output_rate"
            )
        traces[i] = np.column_stack([result.series[c] for c in columns])
    return batch_runs(values, ok, reason, traces, columns, time)


def batch_runs(values: np.ndarray, ok: np.ndarray, reason: list[str], traces, columns: tuple,
               time) -> BatchRuns:  # fmt: skip
    """The :class:`BatchRuns` of both engines: ``values`` has a row per metric of
    :data:`METRIC_NAMES`, a column per run."""
    return BatchRuns(
        metrics={name: values[k] for k, name in enumerate(METRIC_NAMES)},
        ok=ok,
        reason=tuple(reason),
        traces=traces,
        columns=columns,
        time=time,
    )


def simulate_many(
    scenarios: Sequence[Scenario],
    *,
    keep: Literal["metrics", "traces"] = "metrics",
    jobs: int | None = None,
    engine: Literal["batch", "single"] = "batch",
) -> BatchRuns:
    """Simulate many scenarios; metrics (and traces) as arrays, a failed run marked.

    A run whose state becomes non-finite, whose integrals overflow or which outruns a
    block's RK4 limit is marked failed with the :class:`~frictionlab.errors.
    SimulationError`'s message as its reason; the others are unaffected.

    Parameters
    ----------
    scenarios : sequence of Scenario
        The runs, each with its own settings.
    keep : {"metrics", "traces"}
        Return the metrics only, or also the decimated traces (at ``output_rate``).
    jobs : int, optional
        Most cores to use; default ``os.cpu_count()``.
    engine : {"batch", "single"}
        ``"single"``: one :func:`~frictionlab.sim.engine.simulate` per scenario, one
        after the other in this process (``jobs`` unused), the reference. ``"batch"``:
        the compiled batch kernel (:mod:`frictionlab.sim._batch`): the runs grouped by
        loop layout and step grid, each group one kernel over arrays of parameters,
        vectorised across runs, chunks of runs on ``jobs`` threads. Its metrics equal
        the single runs' to within 1e-12 relative (``docs/performance.md``). dopri5
        runs (adaptive steps do not batch) are run as with ``"single"``.

    Returns
    -------
    BatchRuns
        One entry per scenario, in input order.

    Raises
    ------
    ParameterError
        A scenario is not valid (the message names it and the value), or an option is
        out of range; with ``keep="traces"``, scenarios of different ``settings.dt``,
        ``t_end`` or ``output_rate`` (named) or of different loop structures (trace
        columns).

    Examples
    --------
    >>> import frictionlab as fl
    >>> base = fl.get_scenario("paper-coulomb-62.8-adaptive").with_settings(t_end=0.01, dt=1e-4)
    >>> runs = fl.simulate_many([base, base], engine="single")
    >>> runs.ok.tolist(), runs.metrics["itae"].shape
    ([True, True], (2,))

    References
    ----------
    Issue 18 (sweeps and Monte-Carlo); ``docs/architecture.md``.
    """
    jobs = _check_options(keep, jobs, engine)
    scenarios = list(scenarios)
    for i, scenario in enumerate(scenarios):
        if not isinstance(scenario, Scenario):
            raise ParameterError(
                f"simulate_many: scenario {i} is a {type(scenario).__name__} "
                f"({bounded_repr(scenario)}), not a frictionlab Scenario"
            )
    if engine == "single":
        return simulate_single(scenarios, keep)
    from frictionlab.sim._batchrun import simulate_batch

    return simulate_batch(scenarios, keep, jobs)
