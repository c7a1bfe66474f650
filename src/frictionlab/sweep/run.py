"""Running a sweep: chunks of runs, locally or on a Dask cluster, each stored as it lands.

A sweep's runs are cut into chunks of :func:`chunk_size` runs (about a second of work
each, so the ~1 ms a Dask task costs is noise); each chunk is one
:func:`frictionlab.simulate_many` call on one core (:func:`run_chunk`). Locally the
chunks run on ``jobs`` threads side by side (the batch kernel releases the GIL). With a
Dask client (an existing
cluster, ``scheduler=ADDRESS``, or a :class:`distributed.LocalCluster` of worker
processes, ``cluster="local"``) each chunk is one task on a worker; the results are
gathered as they finish. With an output folder every finished chunk is written to
``DIR/chunks/`` at once (:mod:`frictionlab.sweep.store`), and ``resume=True`` computes
only the chunks that are missing. The chunks depend on the sweep only, never on where
they run, so every path gives the same Dataset to the bit.
"""

from __future__ import annotations

import logging
import math
import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import xarray as xr

from frictionlab.errors import BatchError, FrictionLabError, SweepError, bounded_repr
from frictionlab.io.atomic import output_lock
from frictionlab.sim._batchrun import CHUNK_RUNS
from frictionlab.sim.many import BatchRuns, simulate_many
from frictionlab.sim.scenario import Scenario
from frictionlab.sweep.dataset import save_dataset, to_dataset
from frictionlab.sweep.plan import SweepPlan, expand
from frictionlab.sweep.spec import Sweep, load_sweep
from frictionlab.sweep.store import SweepStore, join_runs

__all__ = [
    "BATCH_RUNS",
    "CHUNK_SECONDS",
    "LANE_RUNS",
    "MIN_CHUNKS",
    "NS_PER_RUN_STEP",
    "chunk_size",
    "run_chunk",
    "run_sweep",
]

CHUNK_SECONDS = 1.0
"""Estimated work of one chunk, s: a thousand times a Dask task's ~1 ms overhead."""

NS_PER_RUN_STEP = 40.0
"""Wall time of one RK4 step of one run used to size chunks, ns: the batch kernel's
CPU time per run-step on the 99 runs of ``examples/observer-gain-sweep.toml`` (in chunks
of 64) on the loaded development machine, 38 ns 4 doubles wide and 28 ns 8 wide (its
target is about 12 ns, ``docs/performance.md``), rounded up: on a quiet machine a chunk
is shorter than a second. dopri5's runs, one by one, cost more: their chunks longer."""

MIN_CHUNKS = 16
"""A sweep is cut into at least this many chunks where that leaves at least
:data:`BATCH_RUNS` runs a chunk, so that a cluster's workers share it and an
interruption loses little."""

BATCH_RUNS = CHUNK_RUNS
"""Runs the batch kernel integrates together on one thread (64): a chunk of fewer runs
wastes its vectorised loop (7 runs a call cost 2.4 times the CPU time per run of 99 in
one call), so a chunk has this many runs unless that is more than a second of work."""

LANE_RUNS = 8
"""Fewest runs of a chunk (unless the sweep has fewer): one AVX-512 vector of doubles,
the batch kernel's vector over runs, however long each run is."""

Progress = Callable[[int, int], None]
"""``progress(runs_done, n_runs)``, called once at the start and after each chunk."""


def _run_cost(scenario: Scenario) -> float:
    """Estimated seconds of one run (dopri5: as RK4 at ``dt``, its cost follows the loop)."""
    return scenario.settings.n_steps * NS_PER_RUN_STEP * 1e-9


def chunk_size(plan: SweepPlan) -> int:
    """Runs per chunk: ``[sweep] chunk``, else about :data:`CHUNK_SECONDS` of work, as
    many as ``ceil(n_runs / MIN_CHUNKS)`` and at least :data:`BATCH_RUNS` within that
    second, and at least :data:`LANE_RUNS` (never more than the sweep's runs).

    It depends on the sweep alone (not on the workers or ``jobs``), so a resumed or
    clustered sweep cuts the runs as the first one did, and each chunk is computed the
    same way (the batch kernel's arithmetic may depend on a run's place in its chunk, to
    rounding: the same cuts give the same bits).
    """
    n = plan.n_runs
    if plan.sweep.sweep.chunk is not None:
        return min(plan.sweep.sweep.chunk, n)
    longest = max(_run_cost(s) for s in plan.scenarios)
    by_time = max(1, math.floor(CHUNK_SECONDS / longest))
    chunk = min(by_time, max(math.ceil(n / MIN_CHUNKS), BATCH_RUNS))
    return min(max(chunk, LANE_RUNS), n)


def run_chunk(scenarios: list[Scenario], keep: str) -> BatchRuns:
    """One chunk: :func:`~frictionlab.sim.many.simulate_many` on one core (a Dask task)."""
    return simulate_many(scenarios, keep=keep, jobs=1)


def _check_where(scheduler: str | None, cluster: str | None) -> None:
    if scheduler is not None and cluster is not None:
        raise SweepError("give --scheduler ADDRESS or --cluster local, not both")
    if cluster is not None and cluster != "local":
        raise SweepError(
            f"cluster: only 'local' (a LocalCluster on this machine) is built in, not "
            f"{bounded_repr(cluster)}; for SLURM or Kubernetes start the cluster and give "
            "its scheduler's address (docs/sweeps.md)"
        )


@contextmanager
def _client(scheduler: str | None, cluster: str | None, jobs: int | None) -> Iterator:
    """A Dask client of the cluster at ``scheduler``, or of a new LocalCluster, or None."""
    if scheduler is None and cluster is None:
        yield None
        return
    from distributed import Client, LocalCluster

    if cluster == "local":
        workers = jobs or os.cpu_count() or 1
        local = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=True,
            dashboard_address=":0",
            silence_logs=logging.ERROR,
        )
        try:
            with Client(local) as client:
                yield client
        finally:
            local.close()
        return
    try:
        client = Client(scheduler, timeout=10)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SweepError(f"--scheduler: cannot reach {bounded_repr(scheduler)}: {exc}") from None
    try:
        yield client
    finally:
        client.close()


def _compute_here(plan: SweepPlan, bounds, todo: list[int], jobs: int | None, on_chunk) -> None:
    """The local path: the chunks on ``jobs`` threads, each one ``run_chunk`` (one core:
    the batch kernel releases the GIL), as a Dask worker computes them. The first runs
    alone (it loads or compiles the kernel); ``on_chunk`` is called here, in order of
    completion."""
    keep = plan.sweep.sweep.keep

    def compute(index: int) -> BatchRuns:
        start, stop = bounds(index)
        return run_chunk(list(plan.scenarios[start:stop]), keep)

    threads = min(jobs or os.cpu_count() or 1, len(todo))
    first, rest = todo[:1], todo[1:]
    for index in first if threads > 1 else todo:
        on_chunk(index, compute(index))
    if threads == 1 or not rest:
        return
    from concurrent.futures import ThreadPoolExecutor, as_completed

    pool = ThreadPoolExecutor(max_workers=threads, thread_name_prefix="frictionlab-sweep")
    futures = {pool.submit(compute, index): index for index in rest}
    try:
        for future in as_completed(futures):
            on_chunk(futures[future], future.result())
    finally:
        # A Ctrl-C or a failure: the queued chunks are dropped, the running ones end with
        # their chunk (compiled code, no signal reaches it).
        pool.shutdown(wait=False, cancel_futures=True)


def _compute(plan: SweepPlan, store_bounds, todo: list[int], client, jobs, on_chunk) -> None:
    """Compute the chunks ``todo``; ``on_chunk(index, runs)`` as each finishes."""
    keep = plan.sweep.sweep.keep
    if client is None:
        _compute_here(plan, store_bounds, todo, jobs, on_chunk)
        return
    from distributed import as_completed

    futures = {}
    for index in todo:
        start, stop = store_bounds(index)
        future = client.submit(
            run_chunk,
            list(plan.scenarios[start:stop]),
            keep,
            key=f"frictionlab-sweep-{plan.digest[:12]}-{index}",
            pure=False,
        )
        futures[future] = index
    try:
        finished = as_completed(futures)
        for future in finished:
            index = futures[future]
            try:
                runs = future.result()
            except FrictionLabError:
                raise
            except Exception as exc:  # a worker lost for good (KilledWorker), a broken task
                if future.status in ("pending", "lost"):
                    # Computed, then lost with its worker before this client fetched it:
                    # the scheduler computes it again (distributed may raise anything from
                    # the failed fetch, seen: a RuntimeError from its event loop). Wait for it.
                    finished.add(future)
                    continue
                raise BatchError(
                    f"{plan.base.name} chunk {index}", f"{type(exc).__name__}: {exc}"
                ) from exc
            on_chunk(index, runs)
    finally:
        for future in futures:
            future.cancel()


def run_sweep(
    sweep: Sweep | SweepPlan | str | Path,
    out: str | Path | None = None,
    *,
    jobs: int | None = None,
    scheduler: str | None = None,
    cluster: str | None = None,
    resume: bool = False,
    fmt: str = "netcdf",
    progress: Progress | None = None,
    on_client: Callable[[object], None] | None = None,
    source: str | None = None,
) -> xr.Dataset:
    """Run a sweep; its results as one Dataset (:mod:`frictionlab.sweep.dataset`).

    Parameters
    ----------
    sweep : Sweep, SweepPlan, str or Path
        The sweep, expanded or not, or its TOML file.
    out : str or Path, optional
        Its folder: every finished chunk under ``out/chunks/`` as it lands, then
        ``results.nc`` (or ``results.zarr``). None: nothing is written.
    jobs : int, optional
        Cores of the local path (threads, each computing one chunk), or the workers of
        ``cluster="local"``; default: every core.
    scheduler : str, optional
        The address of a running Dask scheduler (``tcp://host:8786``).
    cluster : {"local"}, optional
        Start a :class:`distributed.LocalCluster` of ``jobs`` worker processes.
    resume : bool
        Take up the sweep stored in ``out``: only its missing chunks are computed. The
        stored digest must be this sweep's.
    fmt : {"netcdf", "zarr"}
        The file format of the Dataset in ``out``.
    progress : callable, optional
        ``progress(runs_done, n_runs)``, at the start and after each chunk.
    on_client : callable, optional
        Called with the Dask client once it is connected (the command line prints its
        dashboard's address).
    source : str, optional
        The sweep file's text for the Dataset's ``sweep`` attribute (read from the file
        when ``sweep`` is a path).

    Returns
    -------
    xarray.Dataset

    Raises
    ------
    SweepError
        A bad sweep (before anything runs), or ``resume`` with another sweep's folder.
    BatchError
        A chunk was lost (its workers killed again and again).

    Examples
    --------
    >>> import frictionlab as fl
    >>> sweep = fl.Sweep.from_dict({"base": "paper-coulomb-62.8-adaptive",
    ...     "settings": {"t_end": 0.01, "dt": 1e-4},
    ...     "axis": [{"path": "compensator.K", "values": [36.0, 72.0]}]})
    >>> ds = fl.run_sweep(sweep)
    >>> ds["itae"].dims, ds["status"].values.tolist()
    (('compensator.K',), ['ok', 'ok'])
    """
    _check_where(scheduler, cluster)
    if isinstance(sweep, str | Path):
        source = Path(sweep).read_text(encoding="utf-8") if source is None else source
        sweep = load_sweep(sweep)
    plan = sweep if isinstance(sweep, SweepPlan) else expand(sweep)
    if fmt not in ("netcdf", "zarr"):
        raise SweepError(f"format must be netcdf or zarr, not {bounded_repr(fmt)}")
    chunk = chunk_size(plan)
    if out is None:
        if resume:
            raise SweepError("resume needs the folder of the interrupted sweep (out)")
        parts: dict[int, BatchRuns] = {}
        n_chunks = -(-plan.n_runs // chunk)
        bounds = lambda i: (i * chunk, min((i + 1) * chunk, plan.n_runs))  # noqa: E731
        _run_parts(plan, bounds, list(range(n_chunks)), parts, None, jobs, scheduler, cluster,
                   progress, on_client)  # fmt: skip
        return to_dataset(plan, join_runs([parts[i] for i in range(n_chunks)]), source=source)
    out = Path(out)
    out.resolve().parent.mkdir(parents=True, exist_ok=True)
    with output_lock(out.resolve()):
        store = SweepStore.open(out, plan.digest, plan.n_runs, chunk, resume=resume)
        todo = store.missing() if resume else list(range(store.n_chunks))
        _run_parts(plan, store.bounds, todo, None, store, jobs, scheduler, cluster, progress,
                   on_client)  # fmt: skip
        dataset = to_dataset(plan, store.read_all(), source=source)
        save_dataset(dataset, store.folder, fmt)
    return dataset


def _run_parts(plan, bounds, todo, parts, store, jobs, scheduler, cluster, progress, on_client):
    """Compute ``todo``, each chunk into ``parts`` (in memory) or ``store`` (on disk)."""
    done = plan.n_runs - sum(bounds(i)[1] - bounds(i)[0] for i in todo)
    if progress is not None:
        progress(done, plan.n_runs)

    def on_chunk(index: int, runs: BatchRuns) -> None:
        nonlocal done
        if store is not None:
            store.write(index, runs)
        else:
            parts[index] = runs
        done += len(runs)
        if progress is not None:
            progress(done, plan.n_runs)

    if not todo:
        return
    with _client(scheduler, cluster, jobs) as client:
        if client is not None and on_client is not None:
            on_client(client)
        _compute(plan, bounds, todo, client, jobs, on_chunk)
