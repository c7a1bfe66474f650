"""Benchmark: wall time of the paper's reproduction, and its parallel speed-up.

Runs ``frictionlab.report.reproduce`` into temporary folders: the full pass at the paper's
dt = 1 us on all cores, the ``--quick`` pass, and (with ``--serial``) the full pass on one
worker as the baseline of the speed-up, all in this one command.

Run: ``python benchmarks/bench_reproduce.py [--serial]``. Target (issue 3): the full
pass in <= 120 s wall on the 2-core development machine.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time

from frictionlab.report import reproduce


def timed(**kwargs) -> float:
    with tempfile.TemporaryDirectory() as tmp:
        start = time.perf_counter()
        reproduce(os.path.join(tmp, "out"), progress=False, **kwargs)
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--serial", action="store_true", help="also time jobs=1 (baseline)")
    args = parser.parse_args()
    cores = os.cpu_count() or 1
    timed(quick=True)  # warm the compile cache and the imports
    full = timed()
    quick = timed(quick=True)
    print(f"reproduce, dt = 1e-6 s, {cores} workers   {full:7.1f} s   (target <= 120 s)")
    print(f"reproduce --quick (dt = 5e-6 s)        {quick:7.1f} s")
    if args.serial:
        serial = timed(jobs=1)
        print(f"reproduce, dt = 1e-6 s, 1 worker      {serial:7.1f} s")
        print(f"parallel speed-up                      {serial / full:7.2f} x on {cores} cores")


if __name__ == "__main__":
    main()
