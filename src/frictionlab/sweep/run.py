"""Running a sweep: chunks of runs, locally or on a Dask cluster, each stored as it lands.

A sweep's runs are cut into chunks of :func:`chunk_size` runs (about a second of work
each, so the ~1 ms a Dask task costs is noise); each chunk is one
:func:`frictionlab.simulate_many` call. Locally the chunks run one after the other, each
over ``jobs`` cores (``simulate_many``'s own ``jobs``). With a Dask client (an existing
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
from frictionlab.sim.many import BatchRuns, simulate_many
from frictionlab.sim.scenario import Scenario
from frictionlab.sweep.dataset import save_dataset, to_dataset
from frictionlab.sweep.plan import SweepPlan, expand
from frictionlab.sweep.spec import Sweep, load_sweep
from frictionlab.sweep.store import SweepStore, join_runs

__all__ = [
    "CHUNK_SECONDS",
    "MIN_CHUNKS",
    "NS_PER_RUN_STEP",
    "chunk_size",
    "run_chunk",
    "run_sweep",
]

CHUNK_SECONDS = 1.0
"""Estimated work of one chunk, s: a thousand times a Dask task's ~1 ms overhead."""

NS_PER_RUN_STEP = 100.0
"""Wall time of one RK4 step of one run used to size chunks, ns: the single-run engine's
75-80 ns on the LuGre adaptive loop (``docs/performance.md``), rounded up. The batch
kernel is faster, which only makes a chunk shorter than a second."""

MIN_CHUNKS = 16
"""A sweep of at least this many runs is cut into at least this many chunks, so that a
cluster's workers share it and an interruption loses little."""

Progress = Callable[[int, int], None]
"""``progress(runs_done, n_runs)``, called once at the start and after each chunk."""


def _run_cost(scenario: Scenario) -> float:
    """Estimated seconds of one run (dopri5: as RK4 at ``dt``, its cost follows the loop)."""
    return scenario.settings.n_steps * NS_PER_RUN_STEP * 1e-9


def chunk_size(plan: SweepPlan) -> int:
    """Runs per chunk: ``[sweep] chunk``, else about :data:`CHUNK_SECONDS` of work, at
    most ``ceil(n_runs / MIN_CHUNKS)``.

    It depends on the sweep alone (not on the workers), so a resumed or clustered sweep
    cuts the runs as the first one did.
    """
    if plan.sweep.sweep.chunk is not None:
        return min(plan.sweep.sweep.chunk, plan.n_runs)
    longest = max(_run_cost(s) for s in plan.scenarios)
    by_time = max(1, math.floor(CHUNK_SECONDS / longest))
    return max(1, min(by_time, math.ceil(plan.n_runs / MIN_CHUNKS)))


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


def _compute(plan: SweepPlan, store_bounds, todo: list[int], client, jobs, on_chunk) -> None:
    """Compute the chunks ``todo``; ``on_chunk(index, runs)`` as each finishes."""
    keep = plan.sweep.sweep.keep
    if client is None:
        for index in todo:
            start, stop = store_bounds(index)
            on_chunk(index, simulate_many(list(plan.scenarios[start:stop]), keep=keep, jobs=jobs))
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
        for future in as_completed(futures):
            index = futures[future]
            try:
                runs = future.result()
            except FrictionLabError:
                raise
            except Exception as exc:  # a worker lost for good (KilledWorker), a broken task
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
        Cores of the local path (``simulate_many``'s ``jobs``), or the workers of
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
