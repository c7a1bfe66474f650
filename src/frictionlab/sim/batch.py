"""Run many scenarios in parallel over the local cores, results in input order.

Each combination of blocks in the batch whose compiled loop is not in numba's disk cache
yet is compiled once, by a worker (a two-step run that writes the cache,
:func:`frictionlab.sim._precompile.warm_run`), the compiles side by side on the pool's
cores; a combination's runs are queued when its compile is done, and load the cache. (It
was compiled in the parent, one combination after the other, before the pool started:
the first ``reproduce`` took twice the warm one.)

Workers return :class:`~frictionlab.sim.result.SimulationResult` objects, which pickle
through their ``__reduce__`` (read-only arrays and mapping rebuilt on arrival).
"""

from __future__ import annotations

import os
import signal
import sys
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait

from frictionlab.errors import BatchError, ParameterError, SimulationError
from frictionlab.sim._interrupts import interrupts_held as _interrupts_held
from frictionlab.sim._precompile import is_compiled, layout_key, warm_run
from frictionlab.sim.engine import simulate
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import Scenario

__all__ = ["BatchError", "run_batch", "warm_kernel"]


def warm_kernel(scenarios: Sequence[Scenario] = ()) -> None:
    """Compile (or load from numba's disk cache) the loop of each combination of blocks.

    One two-step run per distinct combination in ``scenarios`` (default: the paper's
    LuGre adaptive loop).

    Raises
    ------
    BatchError
        A warm-up run failed (a step beyond RK4's stability limit for a LuGre plant,
        say): the scenario is named, the :class:`SimulationError` chained.
    """
    from frictionlab.sim.engine import loop_inputs
    from frictionlab.sim.paper import paper_scenario

    seen = set()
    for scenario in scenarios or [paper_scenario("lugre-62.8", "adaptive")]:
        # dopri5's functions compile on their first call, apart from RK4's.
        layout = (loop_inputs(scenario).layout, scenario.settings.integrator)
        if layout not in seen:
            seen.add(layout)
            try:
                simulate(scenario, t_end=2 * scenario.settings.dt)
            except SimulationError as exc:  # the run of the batch would fail the same way
                raise BatchError(scenario.name, str(exc)) from exc


def _ignore_interrupts() -> None:
    """Workers leave Ctrl-C to the parent, which then stops them (see :func:`_abort`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


_ABORT_TIMEOUT = 5.0
"""Seconds to wait for a killed worker, and for the pool's manager thread, to end."""


def _abort(pool: ProcessPoolExecutor) -> None:
    """Cancel the queued runs and end the running ones at once.

    The workers are killed (they ignore SIGINT and run compiled code that no signal
    handler interrupts), then the pool's manager thread is let finish, so that nothing
    of the pool is left running when the interpreter exits: that would make the exit
    wait, or write to a pipe the manager already closed ("Bad file descriptor").
    """
    processes = list((getattr(pool, "_processes", None) or {}).values())
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.kill()
    for process in processes:
        process.join(timeout=_ABORT_TIMEOUT)
    manager = getattr(pool, "_executor_manager_thread", None)
    if manager is not None:
        # It may not end: a worker killed while it wrote its result leaves the manager
        # reading the rest of that message for ever (the command line then ends the
        # process itself, see frictionlab.cli.main).
        manager.join(timeout=_ABORT_TIMEOUT)


def _progress_bar(enabled: bool):
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

    console = Console(file=sys.stderr)
    return Progress(
        TextColumn("[bold]simulating"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TextColumn("{task.description}"),
        console=console,
        disable=not (enabled and console.is_terminal),
        transient=False,
    )


def run_batch(
    scenarios: Sequence[Scenario],
    *,
    jobs: int | None = None,
    progress: bool = True,
) -> list[SimulationResult]:
    """Simulate every scenario (each with its own settings), in parallel.

    Parameters
    ----------
    scenarios : sequence of Scenario
        The runs; each uses its ``settings`` (``dt``, ``t_end``, ``output_rate``).
    jobs : int, optional
        Worker processes; default ``os.cpu_count()``. ``1`` runs everything in this
        process, one after the other (no pool).
    progress : bool
        Show a progress bar on stderr (only when stderr is a terminal).

    Returns
    -------
    list of SimulationResult
        In the order of ``scenarios``.

    Raises
    ------
    BatchError
        A run failed (e.g. :class:`~frictionlab.sim.engine.SimulationError`); the
        message names the scenario, the cause is chained. Runs not yet started are
        cancelled.
    ValueError
        ``jobs`` is below 1.

    References
    ----------
    ``docs/architecture.md`` (data flow: many scenarios -> run_batch).
    """
    scenarios = list(scenarios)
    if jobs is None:
        jobs = os.cpu_count() or 1
    if jobs < 1:
        raise ParameterError(f"jobs must be >= 1, got {jobs!r}")
    if not scenarios:
        return []
    jobs = min(jobs, len(scenarios))
    results: list[SimulationResult | None] = [None] * len(scenarios)
    with _progress_bar(progress) as bar:
        task = bar.add_task("", total=len(scenarios))
        if jobs == 1:  # simulate compiles each new combination (in a child Ctrl-C kills)
            for i, scenario in enumerate(scenarios):
                bar.update(task, description=scenario.name)
                try:
                    results[i] = simulate(scenario)
                except Exception as exc:
                    raise BatchError(scenario.name, str(exc)) from exc
                bar.advance(task)
            return results  # type: ignore[return-value]
        # The runs of each combination, in input order; those not compiled yet wait for
        # their combination's compile (the first run of each compiles it, in a worker).
        groups: dict[tuple, list[int]] = {}
        for i, scenario in enumerate(scenarios):
            groups.setdefault(layout_key(scenario), []).append(i)
        cold = {key: runs for key, runs in groups.items() if not is_compiled(scenarios[runs[0]])}
        pool: ProcessPoolExecutor | None = None
        try:
            # A Ctrl-C held back here arrives as the block ends (while SIGINT is
            # unblocked), so it must be inside the try that stops the pool.
            with _interrupts_held():
                pool = ProcessPoolExecutor(max_workers=jobs, initializer=_ignore_interrupts)
                compiles: dict[Future, list[int]] = {
                    pool.submit(warm_run, scenarios[runs[0]]): runs for runs in cold.values()
                }
                futures: dict[Future, int] = {
                    pool.submit(simulate, scenarios[i]): i
                    for key, runs in groups.items()
                    if key not in cold
                    for i in runs
                }
            pending = set(futures) | set(compiles)
            while pending:
                done, pending = wait(pending, return_when=FIRST_COMPLETED)
                for future in done:
                    runs = compiles.pop(future, None)
                    i = runs[0] if runs is not None else futures[future]
                    exc = future.exception()
                    if exc is not None:
                        raise BatchError(scenarios[i].name, str(exc)) from exc
                    if runs is not None:  # compiled: its runs now load the cache
                        started = {pool.submit(simulate, scenarios[j]): j for j in runs}
                        futures.update(started)
                        pending |= set(started)
                        continue
                    results[i] = future.result()
                    bar.update(task, advance=1, description=scenarios[i].name)
        except BaseException:
            # A failed run or Ctrl-C: stop now, not after the queued runs.
            if pool is not None:
                _abort(pool)
            raise
        pool.shutdown(wait=True)
    return results  # type: ignore[return-value]
