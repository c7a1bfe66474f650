"""Benchmark: the sampled loop at 1 kHz control against the continuous loop, one process.

The paper's LuGre wn = 62.8 adaptive case (``paper-lugre-62.8-adaptive``), 20 s at its
1 µs RK4 step, run continuous and with ``controller.sample_time = 1e-3`` (the observer at
1 kHz too), alternately, ``--repeats`` times each after one warm-up run of each (the
compile, or the cache load, is not timed). Reports the CPU seconds of each
(``time.process_time``; the best of the repeats, the machine being shared), the ns per
RK4 step and the ratio sampled / continuous (issue 19: at most 1), and the load.

The two runs do not follow the same trajectory, and LuGre's force costs more per step
below the end of its ``1/h`` table (``|w| < v_max ws``, ``friction.tables``) than beyond
it: the share of the trace rows on the table is printed for each. ``--controlled`` adds
the same pair with the table path held fixed for both runs (``ws = 100`` rad/s: on the
table at every speed; ``ws = 1e-5`` rad/s: beyond it at nearly every speed), so the
ratio there is the loops' own cost (``docs/performance.md``).

Run: ``python benchmarks/bench_sampled.py [--repeats 5] [--t-end 20] [--controlled]
[--json FILE]``.
Nothing here is a test: the target is printed beside the measurement, not asserted.
"""

from __future__ import annotations

import argparse
import json
import os
import time

import numpy as np

import frictionlab as fl
from frictionlab.friction.tables import saturation_velocity

SCENARIO = "paper-lugre-62.8-adaptive"
SAMPLE_TIME = 1e-3
CONTROLLED = {"table path always (ws = 100)": 100.0, "table path ~never (ws = 1e-5)": 1e-5}
"""LuGre's Stribeck velocity ``ws`` (rad/s) of the ``--controlled`` pairs."""


def cpu_seconds(scenario: fl.Scenario) -> float:
    start = time.process_time()
    fl.simulate(scenario)
    return time.process_time() - start


def table_share(scenario: fl.Scenario) -> float:
    """The share of the trace rows with LuGre's ``|w|`` on its ``1/h`` table."""
    f = scenario.friction
    w = np.abs(np.asarray(fl.simulate(scenario).series["w"]))
    return float(np.mean(w < saturation_velocity(f.Fc, f.Fs) * f.ws))


def measure(pairs: dict, repeats: int) -> dict:
    """Best CPU seconds of each ``(continuous, sampled)`` pair, all run alternately."""
    for pair in pairs.values():  # compile or load the loops, untimed
        for scenario in pair:
            fl.simulate(scenario, t_end=0.01)
    times: dict = {name: {"continuous": [], "sampled": []} for name in pairs}
    for _ in range(repeats):
        for name, (continuous, sampled) in pairs.items():
            times[name]["continuous"].append(cpu_seconds(continuous))
            times[name]["sampled"].append(cpu_seconds(sampled))
    return times


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time, s")
    parser.add_argument("--controlled", action="store_true",
                        help="also the pairs with LuGre's table path held fixed")  # fmt: skip
    parser.add_argument("--json", default=None, help="write the figures to this file")
    args = parser.parse_args()
    continuous = fl.get_scenario(SCENARIO).with_values({"settings.t_end": args.t_end})
    pairs = {SCENARIO: continuous}
    if args.controlled:
        pairs.update({name: continuous.with_values({"friction.ws": ws})
                      for name, ws in CONTROLLED.items()})  # fmt: skip
    pairs = {name: (c, c.with_values({"controller.sample_time": SAMPLE_TIME}))
             for name, c in pairs.items()}  # fmt: skip
    all_times = measure(pairs, args.repeats)
    steps = continuous.settings.n_steps
    load = os.getloadavg()
    print(f"{args.t_end:g} s at dt = {continuous.settings.dt:g} s ({steps} steps), "
          f"best of {args.repeats}, CPU seconds (load {load[0]:.2f})")  # fmt: skip
    figures = {"t_end_s": args.t_end, "steps": steps, "sample_time_s": SAMPLE_TIME,
               "load_average": load, "runs": {}}  # fmt: skip
    for pair_name, pair in pairs.items():
        times = all_times[pair_name]
        best = {name: min(values) for name, values in times.items()}
        names = ("continuous", "sampled")
        share = {name: table_share(s) for name, s in zip(names, pair, strict=True)}
        ratio = best["sampled"] / best["continuous"]
        figures["runs"][pair_name] = {
            "cpu_s": times,
            "best_cpu_s": best,
            "ns_per_step": {name: 1e9 * value / steps for name, value in best.items()},
            "table_share": share,
            "ratio_sampled_over_continuous": ratio,
        }
        print(pair_name)
        for name in names:
            print(f"  {name:10s} {best[name]:8.3f} s  {1e9 * best[name] / steps:6.1f} ns/step  "
                  f"on the table {share[name]:5.1%}  "
                  f"(all: {', '.join(f'{v:.3f}' for v in times[name])})")  # fmt: skip
        print(f"  sampled at {1 / SAMPLE_TIME:g} Hz / continuous: {ratio:.3f} (target <= 1)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump(figures, handle, indent=2)


if __name__ == "__main__":
    main()
