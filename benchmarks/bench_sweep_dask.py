"""Benchmark: the Dask path's overhead per task against the local path of a sweep.

One sweep of the paper's LuGre adaptive loop (K over ``--runs`` values, ``t_end`` =
0.2 s, dt = 1e-5 s) run, in one process, by

* the local path (``run_sweep(sweep, jobs=1)``: the chunks one after the other, here);
* the Dask path on a LocalCluster of one worker process with one thread (the same core
  count), its loop loaded by a warm-up task first;

at two chunk sizes: one run a chunk (a task per run: the overhead at its worst) and the
default chunking (:func:`frictionlab.sweep.chunk_size`: 64 runs a chunk here). Printed:
wall time (best of ``--repeats``), CPU seconds of this process and of the worker, the
overhead per task ``(dask - local) / tasks``, and a fit of the extra over the two
chunkings (per task, and fixed per sweep); also the round trip of an empty task
(``client.submit(int)``), Dask's own cost. Both paths' Datasets are checked identical.

Run: ``python benchmarks/bench_sweep_dask.py [--runs 256] [--repeats 3] [--json F]``.
On a loaded machine the wall times are inflated; the CPU seconds and the same-process
ratios are the figures to compare (``uptime`` is printed).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import time

import frictionlab as fl
from frictionlab.sweep import chunk_size, expand


def _sweep(runs: int, chunk: int | None) -> fl.Sweep:
    return fl.Sweep.from_dict({
        "base": "paper-lugre-62.8-adaptive",
        "settings": {"t_end": 0.2, "dt": 1e-5},
        "axis": [{"path": "compensator.K", "linspace": [36.0, 144.0, runs]}],
        "sweep": {"chunk": chunk} if chunk else {},
    })  # fmt: skip


def _best(fn, repeats: int) -> tuple[float, float, object]:
    """Best wall time, the CPU seconds of this process in that run, the last result."""
    best, cpu, result = float("inf"), 0.0, None
    for _ in range(repeats):
        wall0, cpu0 = time.perf_counter(), time.process_time()
        result = fn()
        wall = time.perf_counter() - wall0
        if wall < best:
            best, cpu = wall, time.process_time() - cpu0
    return best, cpu, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=256)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()
    from distributed import Client, LocalCluster

    print(f"load: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} {os.getloadavg()[2]:.2f}")
    fl.run_sweep(_sweep(2, None))  # this process's loop loaded
    numbers: dict = {"runs": args.runs}
    with (
        LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                     dashboard_address=":0", silence_logs=logging.ERROR) as cluster,
        Client(cluster) as client,
    ):  # fmt: skip
        address = cluster.scheduler_address
        fl.run_sweep(_sweep(2, None), scheduler=address)  # the worker's loop loaded
        start = time.perf_counter()
        for _ in range(200):
            client.submit(int, pure=False).result()
        empty = (time.perf_counter() - start) / 200
        numbers["empty_task_round_trip_ms"] = 1e3 * empty
        print(f"empty task round trip: {1e3 * empty:.3f} ms")
        for label, chunk in (("one run a task", 1), ("default chunks", None)):
            sweep = _sweep(args.runs, chunk)
            tasks = -(-args.runs // chunk_size(expand(sweep)))
            local, local_cpu, ds_local = _best(
                lambda s=sweep: fl.run_sweep(s, jobs=1), args.repeats
            )
            worker0 = sum(client.run(time.process_time).values())
            dask, dask_cpu, ds_dask = _best(
                lambda s=sweep: fl.run_sweep(s, scheduler=address), args.repeats
            )
            worker_cpu = (sum(client.run(time.process_time).values()) - worker0) / args.repeats
            assert ds_dask.identical(ds_local), "the Dask path's Dataset differs"
            per_task = (dask - local) / tasks
            row = {
                "tasks": tasks,
                "local_wall_s": local,
                "local_cpu_s": local_cpu,
                "dask_wall_s": dask,
                "dask_client_cpu_s": dask_cpu,
                "dask_worker_cpu_s_per_sweep": worker_cpu,
                "overhead_per_task_ms": 1e3 * per_task,
                "dask_over_local": dask / local,
            }
            numbers[label] = row
            print(
                f"{label:15s} {tasks:4d} tasks: local {local:.3f} s (cpu {local_cpu:.3f}), "
                f"dask {dask:.3f} s (client cpu {dask_cpu:.3f}, worker cpu {worker_cpu:.3f}), "
                f"ratio {dask / local:.3f}, overhead {1e3 * per_task:.2f} ms a task"
            )
    # Dask's extra = fixed (a client's connection, the gathering) + tasks x per task: the
    # two chunkings give both.
    one, many = numbers["one run a task"], numbers["default chunks"]
    extra = [r["dask_wall_s"] - r["local_wall_s"] for r in (one, many)]
    cpu = [r["dask_client_cpu_s"] + r["dask_worker_cpu_s_per_sweep"] - r["local_cpu_s"]
           for r in (one, many)]  # fmt: skip
    per_task = (extra[0] - extra[1]) / (one["tasks"] - many["tasks"])
    per_task_cpu = (cpu[0] - cpu[1]) / (one["tasks"] - many["tasks"])
    fixed = extra[1] - per_task * many["tasks"]
    numbers.update(per_task_ms=1e3 * per_task, per_task_cpu_ms=1e3 * per_task_cpu,
                   fixed_s=fixed)  # fmt: skip
    print(
        f"fit: {1e3 * per_task:.2f} ms wall ({1e3 * per_task_cpu:.2f} ms CPU, client and "
        f"worker) a task, {fixed:.3f} s fixed a sweep (the client's connection)"
    )
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(numbers, handle, indent=2)


if __name__ == "__main__":
    main()
