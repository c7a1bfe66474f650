"""Benchmark: the batch kernel against the single-run engine, in one process (issue 18).

Measures, for a sweep of the paper's LuGre wn = 62.8 adaptive loop (``--runs`` runs,
default 1,000: a grid of the observer gains K and L around the paper's design, so every
run has its own numbers; ``--t-end`` s, default 2, at dt = 1e-5 s):

* aggregate RK4 run-steps per second of ``simulate_many(engine="batch", jobs=1)`` and of
  the single-run engine (``simulate`` per scenario, on ``--single-runs`` of the runs:
  its time per step does not depend on how many), both in CPU seconds of this process
  (``time.process_time``), alternately (batch, single, batch, single, ...) for
  ``--rounds`` rounds, best of each; the per-core ratio (issue 18's target: >= 6);
* the second core: the batch with ``jobs=2`` against ``jobs=1`` in wall-clock seconds
  (target >= 1.8; only meaningful on a quiet machine: the load average is printed);
* the kernel alone, without ``simulate_many``'s validation, packing, checks and metrics
  (the same runs, one chunk after the other, CPU seconds);
* the metrics of the batch runs against their single runs (largest relative difference);
* with ``--cold``: the first call of a new batch layout in a child process with a fresh
  numba cache and generated-module folder (compile), then the same again (cache load).

``simulate_many``'s time includes everything it does: validating each scenario, packing
the arrays, the kernel, the checks and the metrics of each run. Nothing here is a test:
the targets are printed beside the measurements, not asserted.

Run: ``python benchmarks/bench_sweep.py [--runs 1000] [--t-end 2] [--single-runs 50]
[--rounds 2] [--cold] [--json F]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SCENARIO = "paper-lugre-62.8-adaptive"


def _sweep(runs: int, t_end: float) -> list:
    """``runs`` scenarios: K x L around the paper's design (K = 72, L = 1296), damping
    zeta = K / (2 sqrt(L)) from 0.53 to 2.8 (below about 0.45 the LuGre loop diverges at
    dt = 1e-5 s: a failed run would stop the single engine early)."""
    import numpy as np

    import frictionlab as fl

    base = fl.get_scenario(SCENARIO).with_settings(t_end=t_end, dt=1e-5)
    side = math.ceil(math.sqrt(runs))
    Ks = np.geomspace(54.0, 144.0, side)
    Ls = np.geomspace(648.0, 2592.0, side)
    grid = [(K, L) for K in Ks for L in Ls][:runs]
    return [base.with_values({"compensator.K": K, "compensator.L": L}) for K, L in grid]


def _load() -> str:
    one, five, fifteen = os.getloadavg()
    return f"load average {one:.2f} {five:.2f} {fifteen:.2f} on {os.cpu_count()} cores"


_COLD = r"""
import sys, time
t0 = time.perf_counter()
import frictionlab as fl
base = fl.get_scenario(sys.argv[1]).with_settings(t_end=1e-3, dt=1e-5)
fl.simulate_many([base, base.with_values({"compensator.K": 80.0})], jobs=1)
print(time.perf_counter() - t0)
"""


def _cold(folder: Path) -> float:
    env = dict(os.environ, NUMBA_CACHE_DIR=str(folder / "numba"),
               FRICTIONLAB_KERNEL_DIR=str(folder / "loops"),
               PYTHONPATH=str(ROOT / "src"))  # fmt: skip
    out = subprocess.run([sys.executable, "-c", _COLD, SCENARIO], env=env, check=True,
                         capture_output=True, text=True).stdout  # fmt: skip
    return float(out.strip().splitlines()[-1])


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    parser.add_argument("--t-end", type=float, default=2.0)
    parser.add_argument("--single-runs", type=int, default=50)
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--cold", action="store_true")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)

    import numpy as np

    import frictionlab as fl

    print(_load())
    scenarios = _sweep(args.runs, args.t_end)
    singles = scenarios[:: max(1, len(scenarios) // args.single_runs)][: args.single_runs]
    n_steps = scenarios[0].settings.n_steps
    # Load (or compile) both engines first, outside the timings.
    fl.simulate_many(scenarios[:2], jobs=1)
    fl.simulate(singles[0].with_settings(t_end=1e-3))

    # The kernel alone (no validation, packing, checks or metrics): the same runs.
    import threading

    from frictionlab.sim import _batch, _batchrun
    from frictionlab.sim.engine import _estimate_target, loop_inputs

    inputs = [loop_inputs(s) for s in scenarios]
    targets = [_estimate_target(s) for s in scenarios]
    settings = scenarios[0].settings

    def kernel_alone() -> float:
        packed = _batch.pack(inputs, targets, settings, False)
        module = _batch.batch_module(packed.batch)
        n, chunk = len(inputs), _batchrun.CHUNK_RUNS
        cpu = time.process_time()
        for j0 in range(0, n, chunk):
            _batch.run_chunk(module, packed, j0, min(j0 + chunk, n), threading.Event())
        return time.process_time() - cpu

    best = {"batch": math.inf, "single": math.inf, "batch_jobs1_wall": math.inf,
            "batch_jobs2_wall": math.inf}  # fmt: skip
    batch = single = None
    for _ in range(args.rounds):
        cpu, wall = time.process_time(), time.perf_counter()
        batch = fl.simulate_many(scenarios, jobs=1)
        best["batch"] = min(best["batch"], time.process_time() - cpu)
        best["batch_jobs1_wall"] = min(best["batch_jobs1_wall"], time.perf_counter() - wall)
        cpu = time.process_time()
        single = [fl.simulate(s).metrics for s in singles]
        best["single"] = min(best["single"], time.process_time() - cpu)
        best["kernel"] = min(best.get("kernel", math.inf), kernel_alone())
        wall = time.perf_counter()
        two = fl.simulate_many(scenarios, jobs=2)
        best["batch_jobs2_wall"] = min(best["batch_jobs2_wall"], time.perf_counter() - wall)
    assert two.ok.tolist() == batch.ok.tolist()

    index = [scenarios.index(s) for s in singles]
    worst = 0.0
    for name in ("itae", "iae", "rms_error", "max_abs_error", "final_a_c_hat"):
        a = batch.metrics[name][index]
        b = np.array([getattr(m, name) for m in single])
        worst = max(worst, float(np.max(np.abs(a - b) / np.abs(b))))

    batch_rate = len(scenarios) * n_steps / best["batch"]
    single_rate = len(singles) * n_steps / best["single"]
    figures = {
        "runs": len(scenarios),
        "steps_per_run": n_steps,
        "failed": int((~batch.ok).sum()),
        "batch_ns_per_run_step_cpu": 1e9 / batch_rate,
        "single_ns_per_step_cpu": 1e9 / single_rate,
        "kernel_alone_ns_per_run_step_cpu": best["kernel"] / (len(scenarios) * n_steps) * 1e9,
        "batch_run_steps_per_s_cpu": batch_rate,
        "single_steps_per_s_cpu": single_rate,
        "per_core_ratio": batch_rate / single_rate,
        "jobs2_over_jobs1_wall": best["batch_jobs1_wall"] / best["batch_jobs2_wall"],
        "batch_jobs1_wall_s": best["batch_jobs1_wall"],
        "batch_jobs2_wall_s": best["batch_jobs2_wall"],
        "worst_relative_metric_difference": worst,
        "load": _load(),
    }
    print(f"{len(scenarios)} runs x {n_steps} steps of {SCENARIO}, dt = 1e-5 s")
    print(
        f"batch (jobs=1)  {figures['batch_ns_per_run_step_cpu']:7.2f} ns per run-step (CPU), "
        f"{batch_rate:.3g} run-steps/s"
    )
    print(
        f"single          {figures['single_ns_per_step_cpu']:7.2f} ns per step (CPU), "
        f"{single_rate:.3g} steps/s ({len(singles)} runs)"
    )
    print(f"per-core ratio  {figures['per_core_ratio']:.2f} (target >= 6)")
    print(
        f"kernel alone    {figures['kernel_alone_ns_per_run_step_cpu']:7.2f} ns per run-step "
        "(CPU; without validating, packing, checks and metrics)"
    )
    print(
        f"jobs=2 / jobs=1 {figures['jobs2_over_jobs1_wall']:.2f} wall-clock "
        f"({best['batch_jobs1_wall']:.2f} s / {best['batch_jobs2_wall']:.2f} s; "
        "target >= 1.8 on a quiet machine)"
    )
    print(f"largest relative metric difference batch vs single: {worst:.2g}")
    if args.cold:
        with tempfile.TemporaryDirectory() as tmp:
            figures["cold_first_call_s"] = _cold(Path(tmp))
            figures["cached_first_call_s"] = _cold(Path(tmp))
        print(
            f"a new batch layout: first call {figures['cold_first_call_s']:.1f} s cold, "
            f"{figures['cached_first_call_s']:.1f} s from the cache (wall, child process)"
        )
    print(_load())
    if args.json:
        args.json.write_text(json.dumps(figures, indent=2) + "\n", encoding="utf-8")
    return figures


if __name__ == "__main__":
    main()
