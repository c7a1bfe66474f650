"""Benchmark: the first ``frictionlab reproduce`` of a fresh install against the warm one.

Each round runs the command twice in a child process, with ``XDG_CACHE_HOME`` and
``NUMBA_CACHE_DIR`` in a fresh temporary folder and ``FRICTIONLAB_KERNEL_DIR`` unset:
*cold* (every combination of blocks generated and compiled) and then *warm* (the same
command again, loading numba's cache). It prints each run's wall time, the CPU time of
the process and its workers (``os.wait4``; the machine's other jobs do not count there),
the 1-minute load average before and after, and cold / warm.

``--rev REV`` measures that git revision too, in each round before this checkout (its
``src`` from ``git archive``, run with ``PYTHONPATH``), so a before/after shares the
machine's load. Run: ``python benchmarks/bench_first_run.py [--rounds 2] [--quick]
[--rev 3f2c5e4]``. Target (issue 16, item 8): cold at most 1.5 x warm.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from bench_blocks import ROOT, extract_tag


def _load() -> float:
    with open("/proc/loadavg", encoding="ascii") as handle:
        return float(handle.read().split()[0])


def timed(env: dict[str, str], out: str, quick: bool) -> tuple[float, float, float, float]:
    """``(wall, cpu, load before, load after)`` of one ``frictionlab reproduce``."""
    command = [sys.executable, "-m", "frictionlab", "reproduce", "--out", out]
    before = _load()
    start = time.perf_counter()
    child = subprocess.Popen(
        command + (["--quick"] if quick else []), env=env,
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )  # fmt: skip
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"{' '.join(command)} failed")
    return wall, usage.ru_utime + usage.ru_stime, before, _load()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=2)
    parser.add_argument("--quick", action="store_true", help="reproduce --quick (dt = 5e-6 s)")
    parser.add_argument("--rev", help="a git revision to measure beside this checkout")
    args = parser.parse_args()
    print(f"{os.cpu_count()} cores; wall s, CPU s (process and workers), load average")
    with tempfile.TemporaryDirectory(prefix="fl-first-run-rev-") as rev_tmp:
        trees: list[tuple[str, Path]] = [("this checkout", ROOT / "src")]
        if args.rev:
            old = extract_tag(args.rev, Path(rev_tmp))
            if old is None:
                raise SystemExit(f"no revision {args.rev} in this clone")
            trees.insert(0, (args.rev, old))
        for round_ in range(1, args.rounds + 1):
            for label, src in trees:
                measure(round_, label, src, args.quick)


def measure(round_: int, label: str, src: Path, quick: bool) -> None:
    """One cold and one warm run of the package in ``src``, printed."""
    with tempfile.TemporaryDirectory(prefix="fl-first-run-") as tmp:
        env = {k: v for k, v in os.environ.items() if k != "FRICTIONLAB_KERNEL_DIR"}
        env.update(XDG_CACHE_HOME=f"{tmp}/xdg", NUMBA_CACHE_DIR=f"{tmp}/numba",
                   PYTHONPATH=str(src))  # fmt: skip
        cold = timed(env, f"{tmp}/cold", quick)
        warm = timed(env, f"{tmp}/warm", quick)
    for name, (wall, cpu, before, after) in (("cold", cold), ("warm", warm)):
        print(f"round {round_} {label} {name}: {wall:6.1f} s wall, {cpu:6.1f} s CPU, "
              f"load {before:.2f} -> {after:.2f}")  # fmt: skip
    print(f"round {round_} {label} cold / warm: {cold[0] / warm[0]:.2f} wall, "
          f"{cold[1] / warm[1]:.2f} CPU  (target <= 1.5)", flush=True)  # fmt: skip


if __name__ == "__main__":
    main()
