"""Benchmark: start-up cost of the package and the command line, and where
``frictionlab simulate`` spends its time outside the kernel.

Measures, each in fresh processes (best and median of ``--repeats``):

* ``python -c pass`` — the interpreter alone, the baseline of every ratio below;
* each with its wall time and its CPU time (user + system), which a machine shared with
  other jobs inflates much less than the wall time;
* ``python -c "import frictionlab"``;
* ``frictionlab --help`` and ``frictionlab scenarios``;
* the phases of ``simulate --scenario paper-lugre-62.8-adaptive`` (the CLI's own steps,
  timed one after the other in one fresh process): imports of the CLI, parse/validate of
  the scenario, the kernel (``engine._run_chunks`` alone, compile cache warm; numba
  and the kernel module's import, ``kernel_import``, counted with it), the wrapping into
  a result with its metrics, the files (``metrics.json``, the trace) and the figure.

Run: ``python benchmarks/bench_startup.py [--repeats 5] [--t-end 20] [--output-rate 1e3 1e5]
[--json F]``; ``--output-rate`` lists the trace rates of the ``simulate`` phases (the trace
is written in the format the CLI would choose: CSV, netCDF above 4e6 values).
Targets (issue 10): ``--help`` <= 0.3 s, ``import frictionlab`` <= 0.3 s, everything
outside the kernel in that ``simulate`` <= 1 s. Nothing here is a test: targets are
printed beside the measurements, not asserted. ``python -X importtime -c "import
frictionlab"`` says which module costs what.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time

SCENARIO = "paper-lugre-62.8-adaptive"

# One fresh process runs the steps of ``frictionlab simulate`` one after another and
# prints the time of each (s) as JSON. Only public functions that every version of the
# CLI used, so the same script measures before and after a change.
_PHASES = r"""
import json, sys, tempfile, time
from pathlib import Path
# Wall time, or this process's CPU time (user + system), which a loaded machine
# inflates much less: the two together tell what is slow from what waited for a core.
clock = time.process_time if sys.argv[4] == "cpu" else time.perf_counter
t0 = clock()
import frictionlab.cli  # what the ``frictionlab`` script imports before parsing
t_import = clock()
from frictionlab.sim.paper import get_scenario
scenario = get_scenario(sys.argv[1]).with_settings(
    t_end=float(sys.argv[2]), output_rate=float(sys.argv[3])
)
t_parse = clock()
from frictionlab.sim import engine, kernel
t_kimport = clock()
inner = engine._run_chunks  # the compiled loop's chunks (since issue 8's blocks)
spent = []
def timed(*args):
    start = clock()
    try:
        return inner(*args)
    finally:
        spent.append(clock() - start)
engine._run_chunks = timed
result = engine.simulate(scenario)
t_sim = clock()
from frictionlab.io.results import save_result, write_metrics_json
out = Path(tempfile.mkdtemp())
write_metrics_json(result.metrics.as_dict(), out / "metrics.json")
try:  # the CLI's default: CSV, netCDF for a large trace (since issue 10)
    from frictionlab.io.results import default_format
    fmt = default_format(result.t.size, len(result.series))
except ImportError:  # before issue 10: always CSV
    fmt = "csv"
save_result(result, out / f"trace.{fmt}")
t_files = clock()
try:  # a function over the result since issue 16 (the result is data)
    from frictionlab.plotting.simulation import plot_result
except ImportError:  # before: the method
    def plot_result(result, path):
        return result.plot(path=path)
plot_result(result, path=out / "figure.png")
t_fig = clock()
print(json.dumps({
    "format": fmt,
    "import": t_import - t0,
    "parse_validate": t_parse - t_import,
    "kernel_import": t_kimport - t_parse,
    "kernel": spent[0],
    "wrap_metrics": (t_sim - t_kimport) - spent[0],
    "files": t_files - t_sim,
    "figure": t_fig - t_files,
}))
"""


def _wall(cmd: list[str], repeats: int) -> tuple[float, float, float]:
    """Best and median wall time, and best CPU time (user + system) of ``cmd``, s."""
    times, cpu = [], []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return min(times), statistics.median(times), min(cpu)


def _script() -> str:
    """The ``frictionlab`` entry point beside this interpreter."""
    return os.path.join(os.path.dirname(sys.executable), "frictionlab")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time, s")
    parser.add_argument(
        "--output-rate", type=float, nargs="+", default=[1000.0], help="trace rates, Hz"
    )
    parser.add_argument("--json", help="also write the numbers to this file")
    args = parser.parse_args()
    py = sys.executable
    # Warm the compile cache and the file cache (not counted).
    warm = [py, "-c", _PHASES, SCENARIO, "0.01", "1000", "wall"]
    subprocess.run(warm, check=True, capture_output=True)
    rows = {
        "python -c pass": _wall([py, "-c", "pass"], args.repeats),
        "import frictionlab": _wall([py, "-c", "import frictionlab"], args.repeats),
        "frictionlab --help": _wall([_script(), "--help"], args.repeats),
        "frictionlab scenarios": _wall([_script(), "scenarios"], args.repeats),
    }
    base = rows["python -c pass"][0]
    targets = {"import frictionlab": 0.3, "frictionlab --help": 0.3}
    print(f"{'command':24s} {'best':>7s} {'median':>7s} {'best CPU':>8s} {'- python':>8s}  target")
    for name, (best, med, cpu) in rows.items():
        target = f"<= {targets[name]} s" if name in targets else ""
        print(f"{name:24s} {best:6.3f}s {med:6.3f}s {cpu:7.3f}s {best - base:7.3f}s  {target}")

    report: dict = {"commands": rows}
    for rate in args.output_rate:
        best: dict[str, dict[str, float]] = {}
        for clock in ("wall", "cpu"):
            runs = []
            for _ in range(max(1, args.repeats // 2)):
                cmd = [py, "-c", _PHASES, SCENARIO, str(args.t_end), str(rate), clock]
                out = subprocess.run(cmd, check=True, capture_output=True, text=True)
                runs.append(json.loads(out.stdout))
            fmt = runs[0]["format"]
            best[clock] = {k: min(r[k] for r in runs) for k in runs[0] if k != "format"}
            best[clock]["outside kernel"] = sum(
                v for k, v in best[clock].items() if k not in ("kernel_import", "kernel")
            )
        print(
            f"\nsimulate --scenario {SCENARIO}, t_end = {args.t_end:g} s, --output-rate "
            f"{rate:g} Hz, trace.{fmt} (best of {max(1, args.repeats // 2)}; wall, CPU)"
        )
        for key in best["wall"]:
            target = "   target <= 1 s" if key == "outside kernel" else ""
            print(f"  {key:16s} {best['wall'][key]:6.3f} s {best['cpu'][key]:6.3f} s{target}")
        report[f"phases at {rate:g} Hz"] = {**best, "format": fmt}
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(report, fh, indent=2)


if __name__ == "__main__":
    main()
