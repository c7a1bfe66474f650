"""Benchmark: the cost of one ``step`` of the generated C observer (``frictionlab codegen``).

For each observer (the paper's adaptive observer K = 72, L = 1296; the multi-parameter
observer with coulomb + viscous + offset; Friedland–Park with mu = 1 and with mu = 2,
which calls ``pow``) and each precision (double, float), the generated C is built with
gcc ``-std=c99 -O2`` (the host's default target, no ``-march``) beside a small driver
(``bench_main.c``, written here) that steps it over a record of a 2 Hz velocity sine
with noise, at 1 kHz, held in arrays:

* **instructions per step**: ``valgrind --tool=callgrind --toggle-collect=
  frictionlab_observer_step`` over ``--callgrind-steps`` steps counts the instructions
  executed inside ``step`` and what it calls (``pow``), divided by the steps; the same
  for a *floor* function in its own file (stores the sample into the state and returns
  it: the cost of a call that does no arithmetic), in the same run;
* **time and cycles per step on this machine**: ``--steps`` steps (default 10⁷) in a
  loop, best of ``--repeats``, CPU time of the process (``clock_gettime(
  CLOCK_PROCESS_CPUTIME_ID)``; the machine is shared), floor alike; cycles are that
  time times the time-stamp counter's rate (x86-64 ``__rdtsc`` over 50 ms of the wall clock:
  reference cycles at the nominal clock), and the raw TSC ticks of the loop are shown
  too (wall clock: other jobs' time slices inflate them);
* the Python observer's compiled ``run()`` per sample in this process, for the ratio.

valgrind: when missing, the benchmark installs it with ``apt-get install -y valgrind``
where it runs as root with apt-get (as on the development machines and CI); elsewhere it
says so and reports the timings alone. Run: ``python benchmarks/bench_codegen_step.py
[--steps 10000000] [--callgrind-steps 100000] [--repeats 3] [--json F]``. Nothing here
is a test; the issue's expectation (a few tens of instructions per step) is printed
beside the counts, not asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

from frictionlab.codegen import generate_observer_c, observer_from_gains
from frictionlab.io.atomic import write_text_atomic

J, TS = 3.8623e-4, 1e-3  # the paper's plant inertia (Table 2), 1 kHz
OBSERVERS = {
    "adaptive": ("adaptive", {"K": 72.0, "L": 1296.0}),
    "multi-parameter (3 terms)": (
        "multi-parameter",
        {"K": 72.0, "gamma": {"coulomb": 1296.0, "viscous": 5184.0, "offset": 100.0}},
    ),
    "friedland-park mu=1": ("friedland-park", {"k": 100.0, "mu": 1.0}),
    "friedland-park mu=2": ("friedland-park", {"k": 50.0, "mu": 2.0}),
}
CFLAGS = ["-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-pedantic"]

FLOOR_C = """#include "frictionlab_observer.h"
/* The floor: a call that stores the sample and returns, no observer arithmetic. */
frictionlab_real floor_step(frictionlab_observer_state *state, frictionlab_real w,
                            frictionlab_real u)
{
    state->w_prev = w;
    state->u_prev = u;
    return u;
}
"""

MAIN_C = r"""#define _POSIX_C_SOURCE 199309L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#if defined(__x86_64__)
#include <x86intrin.h>
#endif
#include "frictionlab_observer.h"

frictionlab_real floor_step(frictionlab_observer_state *state, frictionlab_real w,
                            frictionlab_real u);

#define RECORD 4096 /* samples in the record, stepped over cyclically */

static double cpu_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static double wall_seconds(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static unsigned long long ticks(void)
{
#if defined(__x86_64__)
    return __rdtsc();
#else
    return 0ULL;
#endif
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 10000000L;
    int repeats = argc > 2 ? atoi(argv[2]) : 3;
    int which, r;
    long k;
    unsigned long seed = 19UL;
    frictionlab_real *w = malloc(RECORD * sizeof *w), *u = malloc(RECORD * sizeof *u);
    if (w == NULL || u == NULL) {
        return 1;
    }
    for (k = 0; k < RECORD; k++) { /* 2 Hz sine of 0.5 rad/s at 1 kHz, LCG noise */
        double noise;
        seed = seed * 1103515245UL + 12345UL;
        noise = ((double)((seed >> 16) & 0x7fff) / 32767.0 - 0.5) * 0.02;
        w[k] = (frictionlab_real)(0.5 * sin(6.283185307179586 * 2.0 * 1e-3 * (double)k) + noise);
        u[k] = (frictionlab_real)(0.0218 * (w[k] > 0 ? 1.0 : -1.0) + noise);
    }
    { /* the time-stamp counter's rate: ticks over 50 ms of the wall clock (the TSC
         * runs at a constant rate, busy or not) */
        double t0 = wall_seconds(), t1;
        unsigned long long c0 = ticks();
        do {
            t1 = wall_seconds();
        } while (t1 - t0 < 0.05);
        printf("tsc_ghz %.6g 0\n", 1e-9 * (double)(ticks() - c0) / (t1 - t0));
    }
    for (which = 0; which < 2; which++) { /* 0: the observer, 1: the floor */
        double best = 1e300;
        unsigned long long best_ticks = 0ULL;
        volatile double sink = 0.0;
        for (r = 0; r < repeats; r++) {
            frictionlab_observer_state state;
            double t0, t1, acc = 0.0;
            unsigned long long c0, c1;
            frictionlab_observer_init(&state);
            t0 = cpu_seconds();
            c0 = ticks();
            for (k = 0; k < n; k++) {
                long i = k & (RECORD - 1);
                acc += (double)(which == 0 ? frictionlab_observer_step(&state, w[i], u[i])
                                           : floor_step(&state, w[i], u[i]));
            }
            c1 = ticks();
            t1 = cpu_seconds();
            sink += acc;
            if (t1 - t0 < best) {
                best = t1 - t0;
            }
            if (r == 0 || c1 - c0 < best_ticks) { /* each its own best: a time slice */
                best_ticks = c1 - c0;             /* of another job inflates the ticks */
            }
        }
        printf("%s %.6g %.6g %.17g\n", which == 0 ? "step" : "floor", 1e9 * best / (double)n,
               (double)best_ticks / (double)n, (double)sink);
    }
    free(w);
    free(u);
    return 0;
}
"""


def ensure_valgrind() -> str | None:
    """valgrind's path, installing it with apt-get where that is possible (root)."""
    found = shutil.which("valgrind")
    if found:
        return found
    if shutil.which("apt-get") and hasattr(os, "geteuid") and os.geteuid() == 0:
        print("+ apt-get update && apt-get install -y valgrind")
        subprocess.run(["apt-get", "update", "-q"], check=False)
        env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
        subprocess.run(["apt-get", "install", "-y", "-q", "valgrind"], check=False, env=env)
        return shutil.which("valgrind")
    print("valgrind is missing and cannot be installed here: `apt-get install valgrind` (root)")
    return None


def build(cc: str, folder: Path, generated) -> Path:
    generated.write_into(folder)
    (folder / "bench_main.c").write_text(MAIN_C, encoding="utf-8")
    (folder / "floor.c").write_text(FLOOR_C, encoding="utf-8")
    exe = folder / "bench"
    sources = ["bench_main.c", "frictionlab_observer.c", "floor.c"]
    subprocess.run([cc, *CFLAGS, "-o", str(exe), *sources, "-lm"], cwd=folder, check=True)
    return exe


def callgrind_per_step(valgrind: str, exe: Path, function: str, steps: int) -> float:
    """Instructions executed inside ``function`` (and its callees) per call."""
    out = exe.parent / f"callgrind.{function}.out"
    subprocess.run(
        [valgrind, "--tool=callgrind", f"--toggle-collect={function}",
         f"--callgrind-out-file={out}", str(exe), str(steps), "1"],
        check=True, capture_output=True,
    )  # fmt: skip
    totals = re.search(r"^(?:totals|summary):\s+(\d+)", out.read_text(), flags=re.M)
    # The driver runs the loop twice (observer, then floor) with `steps` calls each; only
    # the named function's calls are collected.
    return int(totals.group(1)) / steps


def python_run_ns(kind: str, gains: dict, n: int = 1_000_000) -> float:
    obs = observer_from_gains(kind, J=J, Ts=TS, **gains)
    t = TS * np.arange(n)
    w = 0.5 * np.sin(2 * np.pi * 2.0 * t)
    u = 0.0218 * np.sign(w)
    obs.run(w[:10], u[:10])  # compile or load from the cache
    obs.reset()
    best = np.inf
    for _ in range(3):
        obs.reset()
        t0 = time.process_time()
        obs.run(w, u)
        best = min(best, time.process_time() - t0)
    return 1e9 * best / n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=10_000_000)
    parser.add_argument("--callgrind-steps", type=int, default=100_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    cc = shutil.which("gcc") or shutil.which("cc")
    if cc is None:
        raise SystemExit("no C compiler: apt-get install gcc")
    valgrind = ensure_valgrind()
    version = subprocess.run([cc, "--version"], capture_output=True, text=True).stdout
    print(f"{version.splitlines()[0]}; flags {' '.join(CFLAGS)}; {args.steps:.0e} steps")
    head = ("instr/step", "floor", "ns/step", "floor", "cycles", "floor", "TSC/step", "numba ns")
    widths = (12, 8, 10, 8, 9, 8, 10, 11)
    cells = "".join(f"{h:>{n}s}" for h, n in zip(head, widths, strict=True))
    print(f"{'observer':28s}{'precision':>10s}{cells}")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for label, (kind, gains) in OBSERVERS.items():
            numba_ns = python_run_ns(kind, gains)
            for precision in ("double", "float"):
                folder = Path(tmp) / f"{kind}-{gains.get('mu', '')}-{precision}"
                folder.mkdir()
                generated = generate_observer_c(
                    observer_from_gains(kind, J=J, Ts=TS, **gains), precision
                )
                exe = build(cc, folder, generated)
                run = subprocess.run(
                    [str(exe), str(args.steps), str(args.repeats)],
                    capture_output=True, text=True, check=True,
                )  # fmt: skip
                timing = {
                    line.split()[0]: [float(v) for v in line.split()[1:3]]
                    for line in run.stdout.splitlines()
                }
                ghz = timing["tsc_ghz"][0]
                instr = floor = None
                if valgrind:
                    instr = callgrind_per_step(
                        valgrind, exe, "frictionlab_observer_step", args.callgrind_steps
                    )
                    floor = callgrind_per_step(valgrind, exe, "floor_step", args.callgrind_steps)
                row = {
                    "observer": label, "precision": precision,
                    "instructions_per_step": instr, "floor_instructions": floor,
                    "ns_per_step": timing["step"][0], "floor_ns": timing["floor"][0],
                    "tsc_per_step": timing["step"][1], "floor_tsc": timing["floor"][1],
                    "numba_run_ns_per_sample": numba_ns, "tsc_ghz": ghz,
                    "cycles_per_step": ghz * timing["step"][0],
                    "floor_cycles": ghz * timing["floor"][0],
                }  # fmt: skip
                rows.append(row)
                count = "n/a" if instr is None else f"{instr:.1f}"
                fl = "n/a" if floor is None else f"{floor:.1f}"
                print(
                    f"{label:28s}{precision:>10s}{count:>12s}{fl:>8s}"
                    f"{row['ns_per_step']:>10.2f}{row['floor_ns']:>8.2f}"
                    f"{row['cycles_per_step']:>9.1f}{row['floor_cycles']:>8.1f}"
                    f"{row['tsc_per_step']:>10.1f}{numba_ns:>11.2f}"
                )
    print(
        "cycles = CPU ns x the time-stamp counter's rate (its nominal clock); TSC/step: "
        "ticks of the wall clock, inflated when other jobs share the core"
    )
    print("expected (issue 19): a few tens of instructions per step")
    if args.json:
        write_text_atomic(args.json, json.dumps(rows, indent=2) + "\n")


if __name__ == "__main__":
    main()
