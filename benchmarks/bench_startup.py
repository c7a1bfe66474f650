"""Benchmark: start-up cost of the package and the command line, and where
``frictionlab simulate`` spends its time outside the kernel.

Measures, each in fresh processes (best and median of ``--repeats``):

* ``python -c pass`` — the interpreter alone, the baseline of every ratio below;
* ``python -c "import frictionlab"``;
* ``frictionlab --help`` and ``frictionlab scenarios``;
* the phases of ``simulate --scenario paper-lugre-62.8-adaptive`` (the CLI's own steps,
  timed one after the other in one fresh process): imports of the CLI, parse/validate of
  the scenario, the kernel (``kernel.simulate_kernel`` alone, compile cache warm; numba
  and the kernel module's import, ``kernel_import``, counted with it), the wrapping into
  a result with its metrics, the files (``metrics.json``, the trace) and the figure.

Run: ``python benchmarks/bench_startup.py [--repeats 5] [--t-end 20] [--json F]``.
Targets (issue 10): ``--help`` <= 0.3 s, ``import frictionlab`` <= 0.3 s, everything
outside the kernel in that ``simulate`` <= 1 s. Nothing here is a test: targets are
printed beside the measurements, not asserted. ``python -X importtime -c "import
frictionlab"`` says which module costs what.
"""

from __future__ import annotations

import argparse
import json
import os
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
t0 = time.perf_counter()
import frictionlab.cli  # what the ``frictionlab`` script imports before parsing
t_import = time.perf_counter()
from frictionlab.sim.paper import get_scenario
scenario = get_scenario(sys.argv[1]).with_settings(t_end=float(sys.argv[2]))
t_parse = time.perf_counter()
from frictionlab.sim import engine, kernel
t_kimport = time.perf_counter()
inner = kernel.simulate_kernel
spent = []
def timed(*args):
    start = time.perf_counter()
    try:
        return inner(*args)
    finally:
        spent.append(time.perf_counter() - start)
kernel.simulate_kernel = timed
result = engine.simulate(scenario)
t_sim = time.perf_counter()
from frictionlab.io.results import save_result, write_metrics_json
out = Path(tempfile.mkdtemp())
write_metrics_json(result.metrics.as_dict(), out / "metrics.json")
save_result(result, out / "trace.csv")
t_files = time.perf_counter()
result.plot(path=out / "figure.png")
t_fig = time.perf_counter()
print(json.dumps({
    "import": t_import - t0,
    "parse_validate": t_parse - t_import,
    "kernel_import": t_kimport - t_parse,
    "kernel": spent[0],
    "wrap_metrics": (t_sim - t_kimport) - spent[0],
    "files": t_files - t_sim,
    "figure": t_fig - t_files,
}))
"""


def _wall(cmd: list[str], repeats: int) -> tuple[float, float]:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        subprocess.run(cmd, check=True, capture_output=True)
        times.append(time.perf_counter() - start)
    return min(times), statistics.median(times)


def _script() -> str:
    """The ``frictionlab`` entry point beside this interpreter."""
    return os.path.join(os.path.dirname(sys.executable), "frictionlab")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time, s")
    parser.add_argument("--json", help="also write the numbers to this file")
    args = parser.parse_args()
    py = sys.executable
    # Warm the compile cache and the file cache (not counted).
    subprocess.run([py, "-c", _PHASES, SCENARIO, "0.01"], check=True, capture_output=True)
    rows = {
        "python -c pass": _wall([py, "-c", "pass"], args.repeats),
        "import frictionlab": _wall([py, "-c", "import frictionlab"], args.repeats),
        "frictionlab --help": _wall([_script(), "--help"], args.repeats),
        "frictionlab scenarios": _wall([_script(), "scenarios"], args.repeats),
    }
    base = rows["python -c pass"][0]
    targets = {"import frictionlab": 0.3, "frictionlab --help": 0.3}
    print(f"{'command':28s} {'best':>7s} {'median':>7s}  {'best - python':>13s}  target")
    for name, (best, med) in rows.items():
        target = f"<= {targets[name]} s" if name in targets else ""
        print(f"{name:28s} {best:6.3f}s {med:6.3f}s  {best - base:12.3f}s  {target}")

    phases = []
    for _ in range(max(1, args.repeats // 2)):
        out = subprocess.run(
            [py, "-c", _PHASES, SCENARIO, str(args.t_end)],
            check=True,
            capture_output=True,
            text=True,
        )
        phases.append(json.loads(out.stdout))
    best = {key: min(p[key] for p in phases) for key in phases[0]}
    kernel_side = ("kernel_import", "kernel")
    outside = sum(v for k, v in best.items() if k not in kernel_side)
    print(f"\nsimulate --scenario {SCENARIO}, t_end = {args.t_end:g} s (best of {len(phases)})")
    for key, value in best.items():
        print(f"  {key:16s} {value:6.3f} s")
    print(f"  {'outside kernel':16s} {outside:6.3f} s   target <= 1 s (+ {base:.3f} s python)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump({"commands": rows, "phases": best, "outside_kernel": outside}, fh, indent=2)


if __name__ == "__main__":
    main()
