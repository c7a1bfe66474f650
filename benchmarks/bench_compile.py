"""Benchmark: the CPU seconds of compiling every combination of blocks ``reproduce`` needs.

One child process with a fresh ``NUMBA_CACHE_DIR`` and ``FRICTIONLAB_KERNEL_DIR``
compiles, one after the other, the loop of each distinct combination (layout and
integrator) of ``frictionlab reproduce``'s runs (``report.runs.plan_runs``) by the same
two-step run ``run_batch``'s workers do (``sim._precompile.warm_run``), and prints the
CPU seconds (``os.times``, with the forked child that compiles) of each and their sum;
then, in a second fresh child, the cold compile of one combination reproduce does not
use (Dahl friction with the Friedland–Park observer; issue 16: no slower than 3.8 s).
CPU time, not wall time: the machine is shared, and a compile is one core's work.

Run: ``python benchmarks/bench_compile.py [--quick] [--rhs-inline]`` (``--rhs-inline``:
the former scheme, for a before/after on the same machine). Nothing is asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

# CPU of this process and its waited-for children: ``simulate`` compiles a new
# combination in a forked child (``sim._precompile.compile_apart``).
_CPU = (
    "def cpu():\n    t = os.times()\n"
    "    return t.user + t.system + t.children_user + t.children_system\n"
)

# ``--rhs-inline``: the former scheme, numba inlining ``rhs`` at every call site.
_SCHEME = "import sys\nimport frictionlab.sim._codegen as cg\ncg.RHS_INLINE = sys.argv[-1] == '1'\n"

_ALL = _SCHEME + r"""
import json, os, sys, time
""" + _CPU + r"""
from frictionlab.report.runs import ReproductionSettings, plan_runs
from frictionlab.sim._precompile import layout_key, warm_run
quick = sys.argv[1] == "1"
settings = ReproductionSettings(dt=5e-6 if quick else 1e-6)
_, scenarios = plan_runs(settings)
seen, rows = set(), []
for scenario in scenarios:
    key = layout_key(scenario)
    if key in seen:
        continue
    seen.add(key)
    start = cpu()
    warm_run(scenario)
    rows.append((scenario.name, cpu() - start))
print(json.dumps(rows))
"""

_ONE = _SCHEME + r"""
import json, os, time
""" + _CPU + r"""
import frictionlab as fl
from frictionlab.sim._precompile import warm_run
base = fl.get_scenario("paper-coulomb-62.8-friedland-park")
scenario = base.with_values({"friction": {"model": "dahl", "Fc": 0.1, "sigma0": 1e3}})
start = cpu()
warm_run(scenario)
print(json.dumps(cpu() - start))
"""


def child(code: str, *args: str) -> object:
    with tempfile.TemporaryDirectory(prefix="fl-compile-") as tmp:
        # This checkout's src, whatever frictionlab the environment has installed.
        env = dict(os.environ, NUMBA_CACHE_DIR=f"{tmp}/numba", FRICTIONLAB_KERNEL_DIR=f"{tmp}/k",
                   PYTHONPATH=str(ROOT / "src"))  # fmt: skip
        done = subprocess.run(
            [sys.executable, "-c", code, *args], env=env, capture_output=True, text=True
        )
        if done.returncode != 0:
            raise SystemExit(done.stderr)
        return json.loads(done.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="reproduce --quick's settings")
    parser.add_argument(
        "--rhs-inline", action="store_true",
        help="the former scheme: numba inlines rhs at every call (sim._codegen.RHS_INLINE)",
    )  # fmt: skip
    args = parser.parse_args()
    with open("/proc/loadavg", encoding="ascii") as handle:
        print("load average", handle.read().split()[0])
    scheme = "1" if args.rhs_inline else "0"
    rows = child(_ALL, "1" if args.quick else "0", scheme)
    for name, seconds in rows:
        print(f"{seconds:6.2f} s CPU  {name}")
    print(f"{sum(s for _, s in rows):6.2f} s CPU  all {len(rows)} combinations of reproduce")
    print(f"{child(_ONE, scheme):6.2f} s CPU  one new combination (dahl + friedland-park), cold")


if __name__ == "__main__":
    main()
