"""Benchmark: dopri5 against RK4 at 1 us and 10 us on the paper's LuGre adaptive run.

Over the 20 s of ``paper-lugre-62.8-adaptive`` (1 kHz trace), in one process:

* a converged reference: dopri5 at ``rtol = 1e-11, atol = 1e-14``, checked against a
  second, tighter run (``1e-12, 1e-15``): their largest theta difference is printed, and
  must be far below the errors measured against the reference;
* for RK4 at dt = 1 us and 10 us and for dopri5 at several tolerances (its default
  1e-8 / 1e-11 among them): the wall time (best of ``--repeats``, compiled code loaded
  first and timed apart) and the largest ``|theta - theta_ref|`` over the trace;
* the wall-time ratios of each dopri5 run to RK4 at 1 us, measured in the same process,
  and the same in CPU seconds (``time.process_time``, best of the repeats too), which a
  loaded shared machine inflates less.

Run: ``python benchmarks/bench_dopri5.py [--repeats 3] [--json F]``.
Nothing here is a test: the targets (theta within 1e-5 rad of the converged solution
everywhere, in less wall time than RK4 at 1 us) are printed beside the measurements.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

import frictionlab as fl

SCENARIO = "paper-lugre-62.8-adaptive"
TOLERANCES = ((1e-6, 1e-9), (1e-7, 1e-10), (1e-8, 1e-11), (1e-9, 1e-12), (1e-10, 1e-13))
REFERENCE = (1e-11, 1e-14)
CHECK = (1e-12, 1e-15)
TARGET_ERROR = 1e-5


def timed(
    scenario: fl.Scenario, repeats: int, **settings
) -> tuple[float, float, fl.SimulationResult]:
    """Best wall and best CPU seconds of ``repeats`` runs, and the last result."""
    best = best_cpu = np.inf
    result = None
    for _ in range(repeats):
        start, cpu = time.perf_counter(), time.process_time()
        result = fl.simulate(scenario, **settings)
        best = min(best, time.perf_counter() - start)
        best_cpu = min(best_cpu, time.process_time() - cpu)
    return best, best_cpu, result


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--json", help="write the numbers to this file")
    args = parser.parse_args()
    scenario = fl.get_scenario(SCENARIO)

    loads = {}
    for integrator in ("rk4", "dopri5"):
        start = time.perf_counter()
        fl.simulate(scenario, t_end=1e-3, integrator=integrator)
        loads[integrator] = time.perf_counter() - start
    print(f"first call (compile or cache load): rk4 {loads['rk4']:.2f} s, "
          f"dopri5 {loads['dopri5']:.2f} s")  # fmt: skip

    _, _, ref = timed(scenario, 1, integrator="dopri5", rtol=REFERENCE[0], atol=REFERENCE[1])
    _, _, check = timed(scenario, 1, integrator="dopri5", rtol=CHECK[0], atol=CHECK[1])
    theta_ref = ref["theta"]
    ref_check = float(np.max(np.abs(theta_ref - check["theta"])))
    print(f"reference dopri5 rtol {REFERENCE[0]:g}: max |theta - theta(rtol {CHECK[0]:g})| "
          f"= {ref_check:.2e} rad")  # fmt: skip

    rows = []
    for dt in (1e-6, 1e-5):
        wall, cpu, res = timed(scenario, args.repeats, integrator="rk4", dt=dt)
        err = float(np.max(np.abs(res["theta"] - theta_ref)))
        rows.append({"run": f"rk4 dt={dt:g}", "wall_s": wall, "cpu_s": cpu,
                     "max_theta_error": err, "itae": res.metrics.itae})  # fmt: skip
    for rtol, atol in TOLERANCES:
        wall, cpu, res = timed(scenario, args.repeats, integrator="dopri5", rtol=rtol,
                               atol=atol)  # fmt: skip
        err = float(np.max(np.abs(res["theta"] - theta_ref)))
        rows.append({"run": f"dopri5 rtol={rtol:g} atol={atol:g}", "wall_s": wall,
                     "cpu_s": cpu, "max_theta_error": err, "itae": res.metrics.itae})  # fmt: skip
    base, base_cpu = rows[0]["wall_s"], rows[0]["cpu_s"]
    print(f"{'run':34s} {'wall (s)':>9s} {'/ rk4 1us':>9s} {'cpu (s)':>8s} {'/ rk4':>6s} "
          f"{'max|theta err| (rad)':>21s} {'ITAE':>12s}")  # fmt: skip
    for row in rows:
        row["ratio_to_rk4_1us"] = row["wall_s"] / base
        row["cpu_ratio_to_rk4_1us"] = row["cpu_s"] / base_cpu
        print(f"{row['run']:34s} {row['wall_s']:9.3f} {row['ratio_to_rk4_1us']:9.3f} "
              f"{row['cpu_s']:8.3f} {row['cpu_ratio_to_rk4_1us']:6.3f} "
              f"{row['max_theta_error']:21.2e} {row['itae']:12.8g}")  # fmt: skip
    default = next(r for r in rows if r["run"].startswith("dopri5 rtol=1e-08"))
    print(f"target: dopri5 (default tolerances) within {TARGET_ERROR:g} rad "
          f"({default['max_theta_error']:.1e}) in less time than rk4 at 1 us "
          f"(ratio {default['ratio_to_rk4_1us']:.2f})")  # fmt: skip
    if args.json:
        with open(args.json, "w", encoding="utf-8") as handle:
            payload = {"scenario": SCENARIO, "first_call_s": loads,
                       "reference_check_rad": ref_check, "runs": rows}  # fmt: skip
            json.dump(payload, handle, indent=2)


if __name__ == "__main__":
    main()
