"""``simulate_many(engine="batch")``: group the runs, pack them, run the batch kernel on
threads, turn its accumulators into the single run's metrics and messages.

Each scenario is validated and turned into the loop's numbers as :func:`~frictionlab.
sim.engine.simulate` does (:func:`~frictionlab.sim.engine.checked_scenario`,
``_inputs_of_checked``). Runs of one loop layout, one set of parameter counts and array
shapes (:func:`~frictionlab.sim._batch.batch_key`) and one step grid (``dt``,
``n_steps``, the trace's decimation) are one group, one kernel; dopri5 runs, sampled
loops and runs of a block that declares a ``jump`` (GMS's element modes) are simulated
one by one.
Every scenario is validated first (a refusal comes before any run); then, block by block
of :data:`BLOCK_RUNS`, their loop inputs are built and packed, and each group's chunks of
:data:`CHUNK_RUNS` runs go to ``jobs`` threads (the kernel releases the GIL) while this
thread builds the next block. After the run, each run's accumulators pass the single run's
checks (:func:`~frictionlab.sim._failures.nonfinite_error`, ``_check_integrals``,
``_check_rk4_limit``) and become its :class:`~frictionlab.sim.result.Metrics` through the
single run's own function, so the two engines cannot disagree on what a metric is.
"""

from __future__ import annotations

import threading
from concurrent.futures import FIRST_EXCEPTION, ThreadPoolExecutor, wait
from typing import TYPE_CHECKING

import numpy as np

from frictionlab.errors import ParameterError, SimulationError
from frictionlab.sim import _batch, kernel
from frictionlab.sim._failures import nonfinite_error
from frictionlab.sim._interrupts import interrupts_held
from frictionlab.sim.engine import (
    _check_integrals,
    _check_rk4_limit,
    _estimate_target,
    _inputs_of_checked,
    _warn_unresolved_trace,
    checked_scenario,
)
from frictionlab.sim.many import (
    METRIC_NAMES,
    BatchRuns,
    batch_runs,
    check_one_grid,
    simulate_single,
)
from frictionlab.sim.result import _metrics
from frictionlab.sim.series import compensator_column

if TYPE_CHECKING:
    from frictionlab.sim.scenario import Scenario

__all__ = ["BLOCK_RUNS", "CHUNK_RUNS", "simulate_batch"]

CHUNK_RUNS = 64
"""Runs per chunk: one thread integrates a chunk over the whole run. 64 runs keep a
chunk's state, accumulators and numbers (about 25 kB for the LuGre adaptive loop) in a
core's L1 data cache, and are 16 iterations of the vectorised loop over runs."""


def _trace_columns(inputs) -> tuple[str, ...]:
    return (
        *kernel.OUT_COLUMNS[1:],
        *(state.name for state in inputs.friction_states),
        *(compensator_column(state.name) for state in inputs.compensator_states),
    )


class _Chunks:
    """Chunks of :data:`CHUNK_RUNS` runs on up to ``jobs`` threads (in this thread for
    ``jobs == 1``), with one stop request for all of them.

    A context manager: leaving it by an exception (Ctrl-C, a failed chunk, a refused
    scenario further on) asks the running chunks to stop after their time chunk and
    drops those not started, then waits for the threads.
    """

    def __init__(self, jobs: int) -> None:
        self.pool = ThreadPoolExecutor(max_workers=jobs) if jobs > 1 else None
        self.stop = threading.Event()
        self.futures: list = []

    def run(self, module, packed: _batch.Packed) -> None:
        """Integrate every run of ``packed``: now (one thread), or on the threads."""
        n = packed.X.shape[1]
        for j0 in range(0, n, CHUNK_RUNS):
            j1 = min(j0 + CHUNK_RUNS, n)
            if self.pool is None:
                _batch.run_chunk(module, packed, j0, j1, self.stop)
            else:
                self.futures.append(
                    self.pool.submit(_batch.run_chunk, module, packed, j0, j1, self.stop)
                )

    def wait(self) -> None:
        """Until every chunk has run; a chunk's exception is raised here (without one,
        ``done`` is every chunk)."""
        done, _ = wait(self.futures, return_when=FIRST_EXCEPTION)
        for future in done:
            future.result()

    def __enter__(self) -> _Chunks:
        return self

    def __exit__(self, kind, value, traceback) -> None:
        if kind is not None:
            self.stop.set()
            for future in self.futures:
                future.cancel()
        if self.pool is not None:
            self.pool.shutdown(wait=True)


def _compile(module, packed: _batch.Packed) -> None:
    """Load (or compile) the kernel's entry functions here, before any thread calls them:
    a call over no runs and no steps. Of the two step entries, the one the runs start
    with (:func:`~frictionlab.sim._batch.run_chunk`): the one that tests each step is
    loaded when a run fails, if one does (a cold compile of each takes about 11 s)."""
    p = packed
    module.batch_begin(p.X, p.Q, p.dt, p.ACC, p.out, p.keep, 0, 0)
    steps = module.batch_steps if module.HAS_STICK else module.batch_steps_lazy
    steps(p.X, p.Q, p.dt, 0, 0, p.n_steps, p.decimation, p.ACC, p.out, p.keep, 0, 0, 0,
          p.decimation)  # fmt: skip
    module.batch_end(p.X, p.Q, p.dt, p.n_steps, p.decimation, p.ACC, p.out, p.keep, 0, 0, 0)


def _outcome(scenario, inputs, packed: _batch.Packed, j: int) -> tuple[list[float], str]:
    """Run ``j``'s metrics (NaN: null) and its failure's message ("" if none)."""
    acc = packed.ACC[:, j]
    fail_step = acc[_batch.B_FAIL_STEP]
    try:
        if fail_step >= 0:
            raise nonfinite_error(scenario, inputs.state_names, packed.X[:, j], int(fail_step))
        _check_integrals(scenario, acc[:3], np.array([acc[_batch.B_MAX_THETA]]))
        _check_rk4_limit(scenario, float(acc[kernel.M_MAXW]))
    except SimulationError as exc:
        return [np.nan] * len(METRIC_NAMES), str(exc)
    settings = scenario.settings
    # The single run reads final_a_c_hat from its trace's last row: the estimate at the
    # final state, which the kernel computed there (B_FINAL_AC).
    last = {"a_c_hat": np.array([acc[_batch.B_FINAL_AC]])}
    metrics = _metrics(scenario, last, acc[: kernel.N_METRICS], settings.n_steps * settings.dt)
    return [np.nan if v is None else float(v) for v in metrics.as_dict().values()], ""


BLOCK_RUNS = 256
"""Runs whose loop inputs are built and packed before their chunks start: with ``jobs >
1`` the threads integrate one block while this thread builds the next, so that Python's
part (0.1 ms a run) runs beside the kernel instead of before it."""


def simulate_batch(scenarios: list, keep: str, jobs: int) -> BatchRuns:
    """:func:`~frictionlab.sim.many.simulate_many` with ``engine="batch"``."""
    n = len(scenarios)
    checked = [checked_scenario(s) for s in scenarios]  # every refusal before any run
    if n:
        check_one_grid(checked, keep)
    kernel.note_uncached()
    values = np.full((len(METRIC_NAMES), n), np.nan)
    ok = np.zeros(n, dtype=bool)
    reason = [""] * n
    alone = [_one_by_one(scenario) for scenario in checked]
    one_by_one = [i for i in range(n) if alone[i]]
    batched = [i for i in range(n) if not alone[i]]
    # Traces are merged per group into one array: one block, as many groups as layouts.
    block = len(batched) if keep == "traces" else BLOCK_RUNS
    inputs: dict[int, object] = {}
    groups = []  # (members, packed)
    with _Chunks(jobs) as chunks:
        for b0 in range(0, len(batched), max(block, 1)):
            members_of: dict[tuple, list[int]] = {}
            for i in batched[b0 : b0 + block]:
                settings = checked[i].settings
                inputs[i] = _inputs_of_checked(checked[i])
                key = (_batch.batch_key(inputs[i]), settings.dt, settings.n_steps,
                       settings.decimation)  # fmt: skip
                members_of.setdefault(key, []).append(i)
            for members in members_of.values():
                first = checked[members[0]]
                _warn_unresolved_trace(first)
                packed = _batch.pack([inputs[i] for i in members],
                                     [_estimate_target(checked[i]) for i in members],
                                     first.settings, keep == "traces")  # fmt: skip
                with interrupts_held():  # numba's loading or compiling is not cut in half
                    module = _batch.batch_module(packed.batch)
                    _compile(module, packed)
                chunks.run(module, packed)
                groups.append((members, packed))
        single = simulate_single([checked[i] for i in one_by_one], keep) if one_by_one else None
        chunks.wait()
    traces = time = None
    columns: tuple[str, ...] = ()
    if single is not None:
        for k, name in enumerate(METRIC_NAMES):
            values[k, one_by_one] = single.metrics[name]
        ok[one_by_one] = single.ok
        for i, why in zip(one_by_one, single.reason, strict=True):
            reason[i] = why
        if keep == "traces" and single.traces is not None:
            traces, columns, time = _merge(traces, columns, time, n, one_by_one, single.traces,
                                           single.columns, single.time, checked)  # fmt: skip
    for members, packed in groups:
        for j, i in enumerate(members):
            row, reason[i] = _outcome(checked[i], inputs[i], packed, j)
            values[:, i] = row
            ok[i] = not reason[i]
        if keep == "traces":
            traces, columns, time = _merge(traces, columns, time, n, members,
                                           packed.out[:, :, 1:],
                                           _trace_columns(inputs[members[0]]),
                                           packed.out[0, :, 0], checked)  # fmt: skip
    if traces is not None:
        traces[~ok] = np.nan
    return batch_runs(values, ok, reason, traces, columns, None if time is None else np.array(time))


def _one_by_one(scenario) -> bool:
    """Runs the batch loop does not hold (dopri5, jumps, sample instants): simulated one
    by one, as single runs."""
    return (
        scenario.settings.integrator != "rk4" or _jumps(scenario) or scenario.sampling is not None
    )


def _merge(traces, columns, time, n, members, group_traces, group_columns, group_time,
           checked):  # fmt: skip
    """Put a group's traces into the batch's ``(n, rows, columns)`` array."""
    if traces is None:
        traces = np.full((n, group_traces.shape[1], len(group_columns)), np.nan)
        columns, time = tuple(group_columns), group_time
    elif tuple(group_columns) != columns:
        i = members[0]
        raise ParameterError(
            f"simulate_many: scenario {i} ({checked[i].name!r}) gives a trace with columns "
            f"{', '.join(group_columns)}, others {', '.join(columns)}; keep='traces' needs "
            "one loop structure"
        )
    traces[members] = group_traces
    return traces, columns, time


def _jumps(scenario: Scenario) -> bool:
    """Whether a block of ``scenario`` declares a ``jump`` (GMS's element modes).

    The batch loop has no jumps (a mode change would be a branch per run and switch) and
    no sample instants: such runs, and sampled loops, are simulated one by one, as
    dopri5's are.
    """
    return any(
        "jump" in block.kernel.functions for block in (scenario.friction, scenario.compensator)
    )
