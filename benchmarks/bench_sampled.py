"""Benchmark: the sampled loop at 1 kHz control against the continuous loop, one process.

The paper's LuGre wn = 62.8 adaptive case (``paper-lugre-62.8-adaptive``), 20 s at its
1 µs RK4 step, run continuous and with ``controller.sample_time = 1e-3`` (the observer at
1 kHz too), alternately, ``--repeats`` times each after one warm-up run of each (the
compile, or the cache load, is not timed). Reports the CPU seconds of each
(``time.process_time``; the best of the repeats, the machine being shared), the ns per
RK4 step and the ratio sampled / continuous (issue 19: at most 1), and the load.

Run: ``python benchmarks/bench_sampled.py [--repeats 5] [--t-end 20] [--json FILE]``.
Nothing here is a test: the target is printed beside the measurement, not asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import frictionlab as fl

SCENARIO = "paper-lugre-62.8-adaptive"
SAMPLE_TIME = 1e-3


def cpu_seconds(scenario: fl.Scenario) -> float:
    start = time.process_time()
    fl.simulate(scenario)
    return time.process_time() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time, s")
    parser.add_argument("--json", default=None, help="write the figures to this file")
    args = parser.parse_args()
    continuous = fl.get_scenario(SCENARIO).with_values({"settings.t_end": args.t_end})
    sampled = continuous.with_values({"controller.sample_time": SAMPLE_TIME})
    for scenario in (continuous, sampled):  # compile or load the two loops, untimed
        fl.simulate(scenario, t_end=0.01)
    times: dict[str, list[float]] = {"continuous": [], "sampled": []}
    for _ in range(args.repeats):
        times["continuous"].append(cpu_seconds(continuous))
        times["sampled"].append(cpu_seconds(sampled))
    steps = continuous.settings.n_steps
    best = {name: min(values) for name, values in times.items()}
    figures = {
        "scenario": SCENARIO,
        "t_end_s": args.t_end,
        "steps": steps,
        "sample_time_s": SAMPLE_TIME,
        "cpu_s": times,
        "best_cpu_s": best,
        "ns_per_step": {name: 1e9 * value / steps for name, value in best.items()},
        "ratio_sampled_over_continuous": best["sampled"] / best["continuous"],
        "load_average": os.getloadavg(),
    }
    load = figures["load_average"][0]
    print(f"{SCENARIO}, {args.t_end:g} s at dt = {continuous.settings.dt:g} s ({steps} steps), "
          f"best of {args.repeats}, CPU seconds (load {load:.2f})")  # fmt: skip
    for name in ("continuous", "sampled"):
        print(f"  {name:10s} {best[name]:8.3f} s  {figures['ns_per_step'][name]:6.1f} ns/step  "
              f"(all: {', '.join(f'{v:.3f}' for v in times[name])})")  # fmt: skip
    ratio = figures["ratio_sampled_over_continuous"]
    print(f"  sampled at {1 / SAMPLE_TIME:g} Hz / continuous: {ratio:.3f} (target <= 1)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(figures, handle, indent=2)


if __name__ == "__main__":
    main()
