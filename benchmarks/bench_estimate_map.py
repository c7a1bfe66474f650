"""Benchmark: ``frictionlab estimate-map`` on 50 constant-velocity runs of 500 samples.

Writes 50 runs (25 log-spaced speeds from 0.002 to 2 rad/s, both directions) of 500
samples at 1 kHz, each a start-up transient and a plateau of the paper's Stribeck map
(Table 2) with seeded noise on velocity and torque, into a temporary folder. Then, in
this process, after one warm-up on 4 runs (imports, first calls), it measures the CPU
time (``time.process_time``: user + system of this process, little affected by the load
of a shared machine) of:

1. reading the 50 logs (``read_log``, every check): the floor any fit stands on;
2. ``estimate_map`` (read, find the plateaus, fit every static map with its
   leave-one-out refits, select);
3. the outputs: ``map.json``, ``friction.toml`` and the figure (PNG and SVG);
4. the whole command, ``estimate-map RUN... --out DIR`` through the CLI (in process);
5. the same command as a fresh process (``python -m frictionlab``), its CPU time from
   the kernel (``os.wait4``: user + system of the child), imports included.

It prints each and the command's ratio to the reading floor. Target (issue 17): the
command ≤ 2 s of CPU.

Run: ``python benchmarks/bench_estimate_map.py [--runs 50] [--samples 500]``.
"""

from __future__ import annotations

import argparse
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

FC, FS, WS, FV = 0.285, 0.335, 0.01, 0.018  # N·m, N·m, rad/s, N·m·s/rad (Table 2)
COLUMNS = "time=t,velocity=w,input=u"


def write_runs(folder: Path, runs: int, samples: int) -> list[Path]:
    rng = np.random.default_rng(2026)
    speeds = np.geomspace(0.002, 2.0, runs // 2)
    speeds = np.concatenate([-speeds[::-1], speeds])
    t = np.arange(samples) * 1e-3
    paths = []
    for i, s in enumerate(speeds):
        v = s * (1.0 - np.exp(-t / 0.02)) + rng.normal(0.0, 1e-3 * abs(s) + 1e-5, t.size)
        F = (FC + (FS - FC) * np.exp(-((s / WS) ** 2))) * np.sign(s) + FV * s
        u = F + rng.normal(0.0, 3e-3, t.size)
        path = folder / f"run{i:02d}.csv"
        np.savetxt(path, np.column_stack([t, v, u]), delimiter=",", header="t,w,u",
                   comments="", fmt="%.9g")  # fmt: skip
        paths.append(path)
    return paths


def cpu(function) -> tuple[float, object]:
    start = time.process_time()
    value = function()
    return time.process_time() - start, value


def fresh_process(command: list[str]) -> float:
    """CPU seconds (user + system) of ``python -m frictionlab COMMAND`` as a child."""
    env = dict(os.environ, PYTHONPATH=str(Path(__file__).resolve().parents[1] / "src"))
    child = subprocess.Popen([sys.executable, "-m", "frictionlab", *command], env=env,
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)  # fmt: skip
    _, status, usage = os.wait4(child.pid, 0)
    if os.waitstatus_to_exitcode(status) != 0:
        raise RuntimeError(child.stderr.read().decode())
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=50)
    parser.add_argument("--samples", type=int, default=500)
    args = parser.parse_args()

    from typer.testing import CliRunner

    from frictionlab.cli import app
    from frictionlab.estimation import estimate_map
    from frictionlab.io.logs import read_log
    from frictionlab.io.maps import write_map_files
    from frictionlab.plotting.static_map import save_static_map_figure

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        paths = write_runs(folder, args.runs, args.samples)
        warm = estimate_map(paths[:2] + paths[-2:], COLUMNS)  # imports and first calls
        save_static_map_figure(warm, folder)
        t_read, _ = cpu(lambda: [read_log(p, COLUMNS, uniform=False) for p in paths])
        t_fit, fit = cpu(lambda: estimate_map(paths, COLUMNS))
        out = folder / "out"
        out.mkdir()
        t_out, _ = cpu(lambda: (write_map_files(fit, out), save_static_map_figure(fit, out)))
        runner = CliRunner()
        command = ["estimate-map", *map(str, paths), "--columns", COLUMNS, "--out",
                   str(folder / "cli")]  # fmt: skip
        t_cli, result = cpu(lambda: runner.invoke(app, command))
        assert result.exit_code == 0, result.output
        command[-1] = str(folder / "fresh")
        t_fresh = fresh_process(command)
    print(f"estimate-map on {args.runs} runs of {args.samples} samples "
          f"({len(fit.points)} plateaus, selected {fit.selected}); CPU seconds:")  # fmt: skip
    print(f"  read_log x {args.runs}:            {t_read:7.3f} s")
    print(f"  estimate_map (read+fit):     {t_fit:7.3f} s")
    print(f"  outputs (json, toml, figure): {t_out:6.3f} s")
    print(f"  the command (CLI, in process): {t_cli:5.3f} s  ({t_cli / t_read:.1f}x reading)")
    print(f"  the command, a fresh process: {t_fresh:6.3f} s  (imports included)")
    print(f"  target: <= 2 s -> {'met' if t_cli <= 2.0 else 'NOT met'} (in process)")


if __name__ == "__main__":
    main()
