"""Run many scenarios in parallel over the local cores, results in input order.

Each combination of blocks in the batch whose compiled loop is not in numba's disk cache
yet is compiled once, by a worker (a two-step run that writes the cache,
:func:`frictionlab.sim._precompile.warm_run`), the compiles side by side on the pool's
cores and beside the runs of combinations already compiled; a combination's runs start
when its compile is done, and load the cache. The work keeps the input order otherwise
(a free worker takes the first item that is ready). The combinations already compiled
are loaded in the parent (a two-step run each, which also fails a run that would fail at
once) before the workers fork, so they inherit them. (Every combination was compiled in
the parent, one after the other, before the pool started.)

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
from frictionlab.sim._precompile import is_compiled, layout_key, two_step_scenario, warm_run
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
    kinds = set()
    for scenario in scenarios or [paper_scenario("lugre-62.8", "adaptive")]:
        # loop_inputs validates the whole scenario again (70 ms with a 100,000-sample
        # reference): only once per kind of blocks, which decides the layout.
        kind = _block_kind(scenario)
        if kind in kinds:
            continue
        kinds.add(kind)
        # dopri5's functions compile on their first call, apart from RK4's.
        layout = (loop_inputs(scenario).layout, scenario.settings.integrator)
        if layout not in seen:
            seen.add(layout)
            try:
                simulate(two_step_scenario(scenario), t_end=2 * scenario.settings.dt)
            except SimulationError as exc:  # the run of the batch would fail the same way
                raise BatchError(scenario.name, str(exc)) from exc


def _block_kind(scenario: Scenario) -> tuple:
    """What decides a scenario's loop layout: each block's functions and state count."""
    blocks = (scenario.friction, scenario.controller.resolve(scenario.plant.J),
              scenario.compensator, scenario.reference)  # fmt: skip
    key = []
    for block in blocks:
        kernel = block.kernel
        states = len(block.block_states()) if hasattr(block, "block_states") else 0
        key.append((type(block), kernel.module, tuple(sorted(kernel.functions.items())), states))
    return (*key, scenario.settings.integrator)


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
        if jobs == 1:
            warm_kernel(scenarios)  # a new combination compiles in a child Ctrl-C kills
            for i, scenario in enumerate(scenarios):
                bar.update(task, description=scenario.name)
                try:
                    results[i] = simulate(scenario)
                except Exception as exc:
                    raise BatchError(scenario.name, str(exc)) from exc
                bar.advance(task)
            return results  # type: ignore[return-value]
        # The work in input order (the caller's: reproduce puts the longest runs first),
        # each combination not compiled yet preceded by its compile (a two-step run in a
        # worker, which writes numba's cache). The pool gets at most one item per worker;
        # a free worker takes the first item that is ready: a compile, or a run whose
        # combination is compiled. So the compiles run side by side, and beside runs.
        keys = [layout_key(scenario) for scenario in scenarios]
        first = {key: keys.index(key) for key in dict.fromkeys(keys)}
        cold = {key for key, i in first.items() if not is_compiled(scenarios[i])}
        # The compiled ones load here, a two-step run each, before the workers fork (they
        # inherit them); a run that would fail at once fails here, naming its scenario.
        warm = [scenarios[i] for key, i in first.items() if key not in cold]
        if warm:
            warm_kernel(warm)
        todo: list[tuple[str, int]] = []
        for i, key in enumerate(keys):
            if key in cold and first[key] == i:
                todo.append(("compile", i))
            todo.append(("run", i))
        running: dict[Future, tuple[str, int]] = {}
        pool: ProcessPoolExecutor | None = None

        def submit_ready() -> None:
            while len(running) < jobs:
                item = next((t for t in todo if t[0] == "compile" or keys[t[1]] not in cold), None)
                if item is None:
                    return
                todo.remove(item)
                what, i = item
                function = warm_run if what == "compile" else simulate
                running[pool.submit(function, scenarios[i])] = item

        try:
            # A Ctrl-C held back here arrives as the block ends (while SIGINT is
            # unblocked), so it must be inside the try that stops the pool.
            with _interrupts_held():
                pool = ProcessPoolExecutor(max_workers=jobs, initializer=_ignore_interrupts)
                submit_ready()
            while running:
                done, _ = wait(running, return_when=FIRST_COMPLETED)
                for future in done:
                    what, i = running.pop(future)
                    exc = future.exception()
                    if exc is not None:
                        raise BatchError(scenarios[i].name, str(exc)) from exc
                    if what == "compile":  # its runs now load the cache
                        cold.discard(keys[i])
                    else:
                        results[i] = future.result()
                        bar.update(task, advance=1, description=scenarios[i].name)
                submit_ready()
        except BaseException:
            # A failed run or Ctrl-C: stop now, not after the queued runs.
            if pool is not None:
                _abort(pool)
            raise
        pool.shutdown(wait=True)
    return results  # type: ignore[return-value]
