"""Benchmark: ``frictionlab estimate`` on a 10⁷-row CSV, wall time and peak memory.

Writes a CSV of ``--rows`` samples at 1 kHz (default 10⁷, i.e. 2.8 h of log) of a linear
axis moving both ways over a range of speeds (two sines), position quantised to a 1 µm
encoder, input ``u = M q'' + Fc sgn(q') + Fv q' + offset`` plus seeded noise, and one
extra unmapped column (a log has more columns than the estimator reads), into a
temporary folder. Then it runs, each as its own process so that its peak resident memory
is its own (``os.wait4``: the kernel's high-water mark of that child's resident set):

1. the baseline: ``pandas.read_csv`` of the three mapped columns into float64 — the
   floor of any reader of this file;
2. ``frictionlab.io.read_log`` alone (the same columns, with every check of the log);
3. ``frictionlab estimate LOG --columns ... --out DIR`` with all three observers.

It prints the wall time, the CPU time (user + system: on a shared machine the wall time
grows with the load, the CPU time much less) and the peak RSS of each, their ratios, and
the data's own size (three float64 columns). Targets (issue 7): ``estimate`` ≤ 30 s and ≤ 2 GB.

Run: ``python benchmarks/bench_estimate.py [--rows N] [--keep DIR] [--log PATH]``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

M, FC, FV, OFFSET = 95.0, 20.0, 200.0, -3.0  # kg, N, N·s/m, N (EMPS-like)
COUNT = 1e-6  # m per encoder count


def write_log(path: Path, rows: int, chunk: int = 1_000_000) -> None:
    """Write the synthetic log in chunks (the generator itself stays small)."""
    import pandas as pd

    rng = np.random.default_rng(12345)
    with path.open("w", encoding="utf-8", newline="") as fh:
        fh.write("t,qm,force,temperature\n")
        for start in range(0, rows, chunk):
            k = np.arange(start, min(rows, start + chunk))
            t = k * 1e-3
            w1, w2 = 2 * np.pi * 0.05, 2 * np.pi * 0.13
            q = 0.1 * np.sin(w1 * t) + 0.05 * np.sin(w2 * t)
            v = 0.1 * w1 * np.cos(w1 * t) + 0.05 * w2 * np.cos(w2 * t)
            a = -0.1 * w1**2 * np.sin(w1 * t) - 0.05 * w2**2 * np.sin(w2 * t)
            u = M * a + FC * np.sign(v) + FV * v + OFFSET + 0.5 * rng.standard_normal(k.size)
            frame = pd.DataFrame(
                {"t": t, "qm": np.round(q / COUNT) * COUNT, "force": u, "temperature": 25.0}
            )
            frame.to_csv(fh, header=False, index=False, float_format="%.9g")


def run_child(args: list[str]) -> tuple[float, float, float, str]:
    """Wall time (s), CPU time (user + system, s) and peak RSS (MiB) of one child process
    (``os.wait4``: that child's own resource usage), and its stdout."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.perf_counter()
        proc = subprocess.Popen(args, stdout=out, stderr=err, text=True)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - start
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        err.seek(0)
        if proc.returncode != 0:
            raise SystemExit(f"{args[:4]} failed ({proc.returncode}):\n{err.read()}")
        cpu = usage.ru_utime + usage.ru_stime
        return wall, cpu, usage.ru_maxrss / 1024.0, out.read()  # ru_maxrss: KiB on Linux


BASELINE = (
    "import sys, numpy as np, pandas as pd;"
    "f = pd.read_csv(sys.argv[1], usecols=['t', 'qm', 'force'], dtype=np.float64);"
    "print(len(f))"
)


READER = (
    "import sys; from frictionlab.io.logs import read_log;"
    "log = read_log(sys.argv[1], 'time=t,position=qm,input=force', axis='linear');"
    "print(log.n_samples)"
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rows", type=int, default=10_000_000)
    parser.add_argument("--keep", type=Path, default=None, help="folder for the log and output")
    parser.add_argument(
        "--log", type=Path, default=None, help="reuse a log an earlier run wrote (--keep)"
    )
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        folder = args.keep or Path(tmp)
        folder.mkdir(parents=True, exist_ok=True)
        log = args.log or folder / "big.csv"
        if args.log is None:
            start = time.perf_counter()
            write_log(log, args.rows)
            took = f"in {time.perf_counter() - start:.1f} s"
        else:
            args.rows = sum(1 for _ in log.open("rb")) - 1
            took = "(reused)"
        print(f"log: {args.rows} rows, {log.stat().st_size / 2**20:.0f} MiB {took}")
        # Warm: imports and the observers' compile cache, on a small log of the same kind.
        small = folder / "small.csv"
        write_log(small, 20_000)
        cli = [sys.executable, "-m", "frictionlab", "estimate"]
        cols = ["--columns", "time=t,position=qm,input=force", "--axis", "linear"]
        run_child([*cli, str(small), *cols, "--out", str(folder / "warm")])

        base_wall, base_cpu, base_rss, _ = run_child([sys.executable, "-c", BASELINE, str(log)])
        read_wall, read_cpu, read_rss, _ = run_child([sys.executable, "-c", READER, str(log)])
        wall, cpu, rss, _ = run_child([*cli, str(log), *cols, "--out", str(folder / "out")])
        data = json.loads((folder / "out" / "estimates.json").read_text(encoding="utf-8"))
        floor = 3 * args.rows * 8 / 2**20
        print(f"three float64 columns                         {floor:8.0f} MiB")
        print("                                         wall s   CPU s   peak RSS")
        print(f"baseline pandas.read_csv (3 columns)   {base_wall:7.1f} {base_cpu:7.1f}  "
              f"{base_rss:6.0f} MiB")  # fmt: skip
        print(f"frictionlab.io.read_log (checked)      {read_wall:7.1f} {read_cpu:7.1f}  "
              f"{read_rss:6.0f} MiB")  # fmt: skip
        print(f"frictionlab estimate (3 observers)     {wall:7.1f} {cpu:7.1f}  {rss:6.0f} MiB"
              "   (targets <= 30 s, <= 2048 MiB)")  # fmt: skip
        print(f"ratio estimate / read_csv: wall {wall / base_wall:.2f}, CPU {cpu / base_cpu:.2f},"
              f" memory {rss / base_rss:.2f}")  # fmt: skip
        ls = data["least_squares"]
        print(
            "least squares: "
            + ", ".join(f"{k} {v['value']:.5g} {v['unit']}" for k, v in ls.items())
            + f" (true: inertia {M}, coulomb {FC}, viscous {FV}, offset {OFFSET})"
        )
        print(f"cores: {os.cpu_count()}, load average {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
