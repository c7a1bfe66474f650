"""Benchmark: the discrete-time streaming observers, compiled run() and Python step().

For each observer (the multi-parameter observer with coulomb + viscous + offset, the
paper's adaptive observer (2)+(12), Friedland–Park with mu = 1), in one process:

* the first call (compile, or load from numba's disk cache), apart from run time;
* ``run()`` over ``--samples`` samples (default 10⁷, a 1 kHz log that moves both ways),
  best of ``--repeats``: end to end, including the allocation of the trace's arrays
  (their first touch is part of what a user pays), and the kernel alone writing into
  buffers allocated and touched beforehand;
* a floor in the same process: a compiled loop that reads the same inputs and writes
  the same number of output arrays with no observer arithmetic;
* ``step()`` called from Python, calls per second over ``--step-samples`` samples;
* the ratio compiled / Python per sample.

Times are CPU time of this process (``time.process_time``, user + system), the best of
the repeats: the development machine is shared, and wall time there counts the time
slices of other jobs.

Run: ``python benchmarks/bench_streaming_observers.py [--samples 10000000] [--repeats 3]
[--json F]``. Nothing here is a test: targets (issue 7: run() >= 2·10⁷ samples/s on one
core, step() >= 10⁵ calls/s) are printed beside the measurements, not asserted.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np
from numba import njit

import frictionlab as fl
from frictionlab.io.atomic import write_text_atomic
from frictionlab.observers import _streaming_kernels as kern

TS = 1e-3
RUN_TARGET = 2e7
STEP_TARGET = 1e5


def log_signals(n: int) -> tuple[np.ndarray, np.ndarray]:
    """A velocity that moves both ways at a range of speeds (m/s) and a noisy input (N)."""
    t = np.arange(n) * TS
    w = 0.2 * np.sin(2 * np.pi * 0.5 * t) + 0.05 * np.sin(2 * np.pi * 1.7 * t)
    noise = np.random.default_rng(0).normal(0.0, 2.0, n)
    return w, 20.4 * np.sign(w) + 203.5 * w - 3.2 + noise


def observers() -> dict[str, object]:
    # EMPS-like magnitudes; gains by the docs' guidance (zeta = 1, wn = 36 rad/s).
    wn, w_typ = 36.0, 0.15
    return {
        "multi-parameter (coulomb, viscous, offset)": fl.StreamingMultiParameterObserver(
            J=95.1089,
            K=2 * wn,
            gamma=(wn**2, wn**2 / w_typ**2, wn**2),
            Ts=TS,
            terms=("coulomb", "viscous", "offset"),
        ),
        "adaptive (2)+(12)": fl.StreamingAdaptiveObserver(J=95.1089, K=72.0, L=1296.0, Ts=TS),
        "friedland-park (mu = 1)": fl.StreamingFriedlandPark(J=95.1089, k=36.0, mu=1.0, Ts=TS),
    }


@njit(cache=True)
def _floor(w, u, outs):
    """Read every input sample and write one value into each output row: the memory
    traffic of ``run()`` without the observer's arithmetic."""
    for k in range(w.shape[0]):
        v = w[k] + u[k]
        for i in range(outs.shape[0]):
            outs[i, k] = v
    return 0


def _kernel_call(obs, w, u, buffers):
    """The compiled loop of ``obs.run`` into preallocated buffers (state copied)."""
    state = obs._state.copy()
    if isinstance(obs, fl.StreamingFriedlandPark):
        F, coulomb = buffers
        args = (obs._k, obs._mu, obs._J, obs._inv_J, obs._Ts, obs.speed_limit)
        return kern.friedland_park_run(state, *args, w, u, F, coulomb)
    F, w_hat, theta = buffers
    args = (obs._gamma, obs._K, obs._J, obs._inv_J, obs._Ts, obs.speed_limit, obs._slots)
    return kern.multi_parameter_run(state, *args, w, u, F, w_hat, theta)


def _buffers(obs, n):
    if isinstance(obs, fl.StreamingFriedlandPark):
        return (np.full(n, 0.0), np.full(n, 0.0))  # np.full touches every page
    return (np.full(n, 0.0), np.full(n, 0.0), np.full((len(obs.parameter_names), n), 0.0))


def _best(fn, repeats):
    """Best of ``repeats``: (CPU seconds of this process, user + system with page faults,
    wall seconds). On a shared machine wall time also counts other jobs' time slices."""
    cpu = wall = np.inf
    for _ in range(repeats):
        start, start_wall = time.process_time(), time.perf_counter()
        fn()
        cpu = min(cpu, time.process_time() - start)
        wall = min(wall, time.perf_counter() - start_wall)
    return cpu, wall


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=10_000_000)
    parser.add_argument("--step-samples", type=int, default=200_000)
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="also write the numbers to this file")
    args = parser.parse_args()
    n = args.samples
    w, u = log_signals(n)
    w_step, u_step = w[: args.step_samples].tolist(), u[: args.step_samples].tolist()
    numbers: dict[str, dict[str, float]] = {}
    print(f"{n:.3g} samples at Ts = {TS} s; best of {args.repeats}; one core")
    for name, obs in observers().items():
        start = time.perf_counter()
        obs.run(w[:10], u[:10])
        obs.step(w[0], u[0])
        first = time.perf_counter() - start  # wall: includes reading the disk cache
        obs.reset()
        end_to_end, end_to_end_wall = _best(
            lambda obs=obs: (obs.reset(), obs.run(w, u)), args.repeats
        )
        buffers = _buffers(obs, n)
        kernel, _ = _best(lambda obs=obs, b=buffers: _kernel_call(obs, w, u, b), args.repeats)
        outs = np.full((sum(b.size for b in buffers) // n, n), 0.0)  # as many output rows
        _floor(w[:10], u[:10], outs[:, :10])
        floor, _ = _best(lambda outs=outs: _floor(w, u, outs), args.repeats)
        del buffers, outs

        def steps(obs=obs):
            obs.reset()
            step = obs.step
            for a, b in zip(w_step, u_step, strict=True):
                step(a, b)

        step_time, step_wall = _best(steps, args.repeats)
        row = {
            "first_call_s": first,
            "run_samples_per_s": n / end_to_end,
            "run_samples_per_wall_s": n / end_to_end_wall,
            "kernel_samples_per_s": n / kernel,
            "memory_floor_samples_per_s": n / floor,
            "step_calls_per_s": len(w_step) / step_time,
            "step_calls_per_wall_s": len(w_step) / step_wall,
        }
        row["compiled_over_python"] = row["run_samples_per_s"] / row["step_calls_per_s"]
        numbers[name] = row
        print(f"\n{name}")
        print(f"  first call (compile or cache load)   {first:8.3f} s")
        print(
            f"  run(), end to end                    {row['run_samples_per_s']:.3g} samples/s"
            f"   (target >= {RUN_TARGET:.0e})"
        )
        print(
            f"  run(), end to end, wall clock        {row['run_samples_per_wall_s']:.3g} samples/s"
        )
        print(f"  compiled loop, buffers preallocated  {row['kernel_samples_per_s']:.3g} samples/s")
        print(
            f"  memory floor (same outputs, no math) {row['memory_floor_samples_per_s']:.3g} "
            "samples/s"
        )
        print(
            f"  step() from Python                   {row['step_calls_per_s']:.3g} calls/s"
            f"   (target >= {STEP_TARGET:.0e})"
        )
        print(f"  step() from Python, wall clock       {row['step_calls_per_wall_s']:.3g} calls/s")
        print(f"  run() / step() per sample            {row['compiled_over_python']:.0f}x")
    if args.json:
        write_text_atomic(args.json, json.dumps(numbers, indent=2))


if __name__ == "__main__":
    main()
