"""Benchmark: dopri5 across the declared switching surfaces, in one command.

For each loop of ``tests/sim/test_switch_surfaces.py`` (the paper's LuGre adaptive
scenario over ``--t-end`` seconds with the friction or compensator swapped: Karnopp's
stick band, the GMS model of two elements, the chatter-free ``adaptive-smooth``
observer): dopri5 at the default tolerances (rtol 1e-8, atol 1e-11) and at rtol 1e-11,
atol 1e-14, and prints the accepted and rejected steps, the located switches, those
left to the error control (``switch_free``), the CPU seconds of each run (compiled code
loaded first, apart) and ``max |theta_default - theta_tight|`` over the trace.

The "before" counts the test compares with were measured before the switches were
declared: Karnopp's and adaptive-smooth's on b02852a (by the change that declared them),
GMS's on 2684d57 (its state-only stick/slip rule, no declared switch) with the calls of
:func:`run` (``n_columns`` there: ``kernel.N_OUT`` plus the friction states).

Run: ``python benchmarks/bench_switches.py [--t-end 2] [--loops gms,karnopp] [--json F]``.
Nothing here is a test: the issue's targets (within 1e-6 rad of rtol 1e-11, fewer
rejected steps than before the switches) are printed beside the measurements.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import frictionlab as fl
from frictionlab.sim import _dopri5, engine, kernel

SCENARIO = "paper-lugre-62.8-adaptive"
LOOPS = {
    "karnopp": {"friction": {"model": "karnopp", "Fc": 0.285, "Fs": 0.335, "Fv": 0.018,
                             "dv": 1e-3}},
    "gms": {"friction": {"model": "gms", "k": [2e4, 1e4], "alpha": [0.6, 0.4],
                         "sigma": [1e-3, 1e-3], "Fc": 0.285, "Fs": 0.335, "ws": 0.01,
                         "C": 20.0, "Fv": 0.018}},
    "adaptive-smooth": {"compensator": {"kind": "adaptive-smooth", "K": 72.0, "L": 1296.0,
                                        "epsilon": 0.01}},
}  # fmt: skip
REJECTED_BEFORE = {"karnopp": 1036, "gms": 2084700, "adaptive-smooth": 3672}
"""Rejected steps at the default tolerances over 2 s before the declared switches."""
TOLERANCES = ((1e-8, 1e-11), (1e-11, 1e-14))


def run(scenario: fl.Scenario, rtol: float, atol: float) -> tuple[float, _dopri5.Dopri5Run]:
    """CPU seconds and the run of dopri5 at ``rtol``, ``atol`` (compiled code loaded first)."""
    s = scenario.with_settings(integrator="dopri5", rtol=rtol, atol=atol)
    inputs = engine.loop_inputs(s)
    module = kernel.compiled_loop(inputs.layout)
    short = s.with_settings(t_end=1e-3)
    _dopri5.integrate(module, inputs.x0, inputs.P, short.settings,
                      n_columns=inputs.trace_columns)  # fmt: skip
    start = time.process_time()
    result = _dopri5.integrate(module, inputs.x0, inputs.P, s.settings,
                               n_columns=inputs.trace_columns)  # fmt: skip
    return time.process_time() - start, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=2.0)
    parser.add_argument("--loops", default=",".join(LOOPS))
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()
    rows = []
    print(f"{'loop':16s} {'rtol':>6s} {'accepted':>9s} {'rejected':>9s} {'switch':>7s} "
          f"{'free':>6s} {'cpu (s)':>8s} {'max|dtheta| (rad)':>18s}")  # fmt: skip
    for name in args.loops.split(","):
        data = fl.get_scenario(SCENARIO).model_dump(mode="json")
        data.update(LOOPS[name])
        data["settings"]["t_end"] = args.t_end
        scenario = fl.Scenario.from_dict(data)
        runs = {rtol: run(scenario, rtol, atol) for rtol, atol in TOLERANCES}
        (cpu, default), (cpu_tight, tight) = runs[1e-8], runs[1e-11]
        error = float(np.max(np.abs(default.out[:, 3] - tight.out[:, 3])))
        for rtol, (seconds, r) in runs.items():
            shown = f"{error:18.2e}" if rtol == 1e-8 else ""
            print(f"{name:16s} {rtol:6g} {r.stats['accepted']:9d} {r.stats['rejected']:9d} "
                  f"{r.stats['switch']:7d} {r.stats['switch_free']:6d} {seconds:8.2f} {shown}")
        rows.append({"loop": name, "t_end": args.t_end, "max_theta_difference": error,
                     "default": {"cpu_s": cpu, **default.stats},
                     "tight": {"cpu_s": cpu_tight, **tight.stats}})  # fmt: skip
        if args.t_end == 2.0:
            print(f"{'':16s} target: within 1e-6 rad ({error:.1e}), rejected below "
                  f"{REJECTED_BEFORE[name]} ({default.stats['rejected']})")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            json.dump({"scenario": SCENARIO, "loops": rows}, handle, indent=2)


if __name__ == "__main__":
    main()
