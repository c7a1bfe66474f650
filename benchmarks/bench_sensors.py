"""Benchmark: what the sensors cost the sampled loop, one process.

The paper's LuGre wn = 62.8 adaptive case (``paper-lugre-62.8-adaptive``) sampled at
1 kHz, its 1 µs RK4 step, run alternately without a ``[sensor]`` table and with every
effect on (2^20 counts/rev, the tracking loop at 300 rad/s, 1e-3 rad/s noise, a 2 ms
delay with the predictor), ``--repeats`` times each after one untimed warm-up run of
each. Reports the best CPU seconds of each (``time.process_time``, the machine being
shared), the ns per RK4 step, the ratio with / without, and the load. The sensors act once
per sample (1000 RK4 steps), so the ratio should be 1 within the noise.

Run: ``python benchmarks/bench_sensors.py [--repeats 5] [--t-end 5]``. Nothing here is a
test: the figures are printed, not asserted.
"""

from __future__ import annotations

import argparse
import os
import time

import frictionlab as fl

SCENARIO = "paper-lugre-62.8-adaptive"
SENSOR = {
    "counts_per_rev": 2**20,
    "velocity": "tracking",
    "velocity_bandwidth": 300.0,
    "velocity_noise": 1e-3,
    "seed": 1,
    "delay": 2e-3,
    "predictor": True,
}


def cpu_seconds(scenario: fl.Scenario) -> float:
    start = time.process_time()
    fl.simulate(scenario)
    return time.process_time() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--t-end", type=float, default=5.0, help="simulated time, s")
    args = parser.parse_args()
    plain = fl.get_scenario(SCENARIO).with_values(
        {"settings.t_end": args.t_end, "controller.sample_time": 1e-3}
    )
    sensed = plain.with_values({"sensor": SENSOR})
    for scenario in (plain, sensed):  # compile or load the loop, untimed
        fl.simulate(scenario, t_end=0.01)
    times: dict[str, list[float]] = {"no sensor": [], "every effect": []}
    for _ in range(args.repeats):
        times["no sensor"].append(cpu_seconds(plain))
        times["every effect"].append(cpu_seconds(sensed))
    steps = plain.settings.n_steps
    best = {name: min(values) for name, values in times.items()}
    print(f"{SCENARIO} at 1 kHz, {args.t_end:g} s at dt = {plain.settings.dt:g} s ({steps} "
          f"steps), best of {args.repeats}, CPU s (load {os.getloadavg()[0]:.2f})")  # fmt: skip
    for name, value in best.items():
        print(f"  {name:13s} {value:7.3f} s  {1e9 * value / steps:6.1f} ns/step  "
              f"(all: {', '.join(f'{v:.3f}' for v in times[name])})")  # fmt: skip
    print(f"  every effect / no sensor: {best['every effect'] / best['no sensor']:.3f}")


if __name__ == "__main__":
    main()
