"""Benchmark: what the tuning page's coarse RK4 step costs against the paper's 1 µs.

For the paper's three cases with the adaptive observer (K = 72, L = 1296, 20 s), runs
``fl.simulate`` at each step of the page's step menu (``frictionlab.app.STEP_CHOICES``)
and prints the wall time (the speed ratio to 1 µs, in the same process) and the
relative change of ITAE, max |e| and the final estimate against the 1 µs run. A step at
which the run fails (the LuGre bristle mode beyond RK4's stability limit) says so.

Run: ``python benchmarks/bench_app_step.py``. Nothing here is a test.
"""

from __future__ import annotations

import time

import frictionlab as fl
from frictionlab.app.form import PAPER_DT, STEP_CHOICES

CASES = ("lugre-62.8", "coulomb-62.8", "lugre-220")


def main() -> None:
    fl.simulate(fl.paper_scenario("lugre-62.8", "adaptive"), t_end=1e-3, dt=1e-5)  # compile
    print(f"{'case':13s} {'dt':>7s} {'wall':>7s} {'speed-up':>8s} {'ITAE':>15s} "
          f"{'ITAE vs 1us':>12s} {'max|e| vs':>10s} {'a_c_hat vs':>11s}")  # fmt: skip
    for case in CASES:
        scenario = fl.paper_scenario(case, "adaptive")
        runs = {}
        for dt in sorted(STEP_CHOICES):
            start = time.perf_counter()
            try:
                result = fl.simulate(scenario, dt=dt)
            except fl.SimulationError as exc:
                print(f"{case:13s} {dt:7.0e} fails: {str(exc)[:90]}...")
                continue
            runs[dt] = (result.metrics, time.perf_counter() - start)
        ref, ref_wall = runs[PAPER_DT]
        for dt, (m, wall) in runs.items():
            print(
                f"{case:13s} {dt:7.0e} {wall:6.2f}s {ref_wall / wall:7.1f}x {m.itae:15.8e} "
                f"{m.itae / ref.itae - 1:+12.2e} {m.max_abs_error / ref.max_abs_error - 1:+10.2e} "
                f"{m.final_a_c_hat / ref.final_a_c_hat - 1:+11.2e}"
            )


if __name__ == "__main__":
    main()
