"""Benchmark: the paper's LuGre wn = 62.8 adaptive case, 20 s at dt = 1 us.

Measures, in one process (ratios against baselines run in the same command):

* compile (or compile-cache load) time of the kernel, apart from run time;
* ns per RK4 step of the whole closed loop on one core (best of ``--repeats``);
* scipy's ``solve_ivp`` (LSODA, rtol 1e-8, atol 1e-10) on the same closed loop — the
  same compiled right-hand side, called through Python — over a shorter horizon
  (``--lsoda-horizon``, default 5 s: one whole hold of the square wave, transient and
  hunting), scaled per simulated second; the speed ratio; and the agreement of ITAE
  over that horizon;
* peak resident memory of a fresh process that runs the 20 s case with 1 kHz output,
  beside one that only imports the package and loads the kernel;
* wall time of ``frictionlab simulate --scenario paper-lugre-62.8-adaptive`` with the
  compile cache warm.

Run: ``python benchmarks/bench_closed_loop.py [--repeats 3] [--lsoda-horizon 5] [--json F]``.
Nothing here is a test: targets are printed beside the measurements, not asserted.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import time

import numpy as np
from scipy.integrate import solve_ivp

import frictionlab as fl
from frictionlab.sim import kernel
from frictionlab.sim.engine import loop_inputs

SCENARIO = "paper-lugre-62.8-adaptive"

# VmHWM is the peak resident set of this process image; ru_maxrss would also count the
# parent's peak at fork time, which Linux carries across exec.
MEMORY_CHILD = """
import sys
import frictionlab as fl
s = fl.get_scenario("paper-lugre-62.8-adaptive")
fl.simulate(s, t_end=1e-3)  # load the compiled kernel
if sys.argv[1] == "run":
    fl.simulate(s)  # 20 s at 1 us, 1 kHz output
with open("/proc/self/status") as status:
    print(next(line.split()[1] for line in status if line.startswith("VmHWM:")))
"""


def time_rk4(scenario: fl.Scenario, repeats: int) -> tuple[float, float, fl.SimulationResult]:
    start = time.perf_counter()
    fl.simulate(scenario, t_end=1e-3)
    first_call = time.perf_counter() - start
    best = np.inf
    result = None
    for _ in range(repeats):
        start = time.perf_counter()
        result = fl.simulate(scenario)
        best = min(best, time.perf_counter() - start)
    return first_call, best, result


def lsoda(scenario: fl.Scenario, horizon: float) -> tuple[float, float, int]:
    """Wall time, ITAE over ``horizon`` and RHS evaluations of LSODA on the same loop."""
    inputs = loop_inputs(scenario)
    loop = kernel.compiled_loop(inputs.layout)
    P = inputs.P
    i_rf = inputs.state_names.index("controller.r_f")

    def rhs(t: float, x: np.ndarray) -> tuple:
        # t doubles as the step midpoint: the square wave's first jump is at 5 s, so over
        # [0, horizon <= 5 s] the reference is the same constant in both integrators.
        return loop.rhs(loop.as_tuple(x), t, t, P, 0)[0]

    rhs(0.0, inputs.x0)
    t_eval = np.linspace(0.0, horizon, round(horizon * 1e5) + 1)
    start = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, horizon), inputs.x0, method="LSODA", rtol=1e-8, atol=1e-10,
                    t_eval=t_eval)  # fmt: skip
    elapsed = time.perf_counter() - start
    if sol.status != 0:
        raise RuntimeError(f"LSODA failed: {sol.message}")
    e = sol.y[i_rf] - sol.y[0]  # r_f - theta
    return elapsed, float(np.trapezoid(sol.t * np.abs(e), sol.t)), int(sol.nfev)


def child_peak_rss(mode: str) -> float:
    out = subprocess.run(
        [sys.executable, "-c", MEMORY_CHILD, mode], check=True, capture_output=True, text=True
    )
    return int(out.stdout.split()[-1]) / 1024  # VmHWM is in KiB


def cli_wall() -> float:
    with tempfile.TemporaryDirectory() as out:
        command = [sys.executable, "-m", "frictionlab", "simulate", "--scenario", SCENARIO,
                   "--out", out]  # fmt: skip
        subprocess.run(command, check=True, capture_output=True)  # warm the cache
        start = time.perf_counter()
        subprocess.run(command, check=True, capture_output=True)
        return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--lsoda-horizon", type=float, default=5.0)
    parser.add_argument("--json", help="also write the numbers to this file")
    args = parser.parse_args()
    if not 0 < args.lsoda_horizon <= 5.0:
        parser.error("--lsoda-horizon must be in (0, 5] s (before the first jump)")

    scenario = fl.get_scenario(SCENARIO)
    n_steps = scenario.settings.n_steps
    first_call, rk4_s, result = time_rk4(scenario, args.repeats)
    ns_per_step = rk4_s / n_steps * 1e9

    horizon = args.lsoda_horizon
    lsoda_s, lsoda_itae, nfev = lsoda(scenario, horizon)
    rk4_short = fl.simulate(scenario, t_end=horizon)
    rk4_per_sim_s = rk4_s / scenario.settings.t_end
    lsoda_per_sim_s = lsoda_s / horizon
    ratio = lsoda_per_sim_s / rk4_per_sim_s
    itae_agreement = abs(rk4_short.metrics.itae / lsoda_itae - 1)

    rss_import = child_peak_rss("import")
    rss_run = child_peak_rss("run")
    cli_s = cli_wall()

    numbers = {
        "scenario": SCENARIO,
        "steps": n_steps,
        "first_call_s": first_call,
        "rk4_20s_run_s": rk4_s,
        "ns_per_rk4_step": ns_per_step,
        "lsoda_horizon_s": horizon,
        "lsoda_wall_s": lsoda_s,
        "lsoda_rhs_evaluations": nfev,
        "speed_ratio_lsoda_over_rk4": ratio,
        "itae_rk4": rk4_short.metrics.itae,
        "itae_lsoda": lsoda_itae,
        "itae_relative_difference": itae_agreement,
        "peak_rss_import_mb": rss_import,
        "peak_rss_20s_run_mb": rss_run,
        "cli_simulate_wall_s": cli_s,
        "final_a_c_hat": result.metrics.final_a_c_hat,
    }
    print(f"{SCENARIO}: 20 s at dt = 1 us ({n_steps:.3g} RK4 steps)")
    print(f"  first call (compile or cache load) {first_call:8.2f} s")
    print(f"  20 s run, best of {args.repeats}            {rk4_s:8.2f} s   (target <= 2 s)")
    print(f"  per RK4 step                       {ns_per_step:8.1f} ns  (target <= 100 ns)")
    print(f"  LSODA over {horizon:g} s                  {lsoda_s:8.2f} s   ({nfev} RHS calls)")
    print(f"  speed ratio LSODA / RK4 per sim. s {ratio:8.1f} x   (target >= 50 x)")
    print(f"  ITAE over {horizon:g} s: RK4 {rk4_short.metrics.itae:.8e}, LSODA {lsoda_itae:.8e}, "
          f"relative difference {itae_agreement:.1e}")  # fmt: skip
    print(f"  peak RSS: import + kernel {rss_import:6.0f} MB, 20 s run {rss_run:6.0f} MB "
          "(target <= 300 MB)")  # fmt: skip
    print(f"  frictionlab simulate (cache warm)  {cli_s:8.2f} s   (target <= 10 s)")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as fh:
            json.dump(numbers, fh, indent=2)


if __name__ == "__main__":
    main()
