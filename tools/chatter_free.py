"""Measure the chatter-free compensation beside the paper's form on the LuGre scenarios.

For ``paper-lugre-62.8-adaptive`` and ``paper-lugre-220-adaptive`` (the paper's K = 72,
L = 1296) and the same loops with ``adaptive-smooth`` (same K, L, epsilon = 0.01 rad/s):
ITAE, the largest peak-to-peak of ``u`` in the holds (``sim.metrics.hold_peak_to_peak``
with ``settle = 2.5`` s, the second half of each half period, and with 1 s for
comparison), velocity reversals per second in the holds (beyond ±ws = ±0.01 rad/s, the
reproduction report's count) and the final ``a_c_hat``, at the scenarios' dt = 1e-6 s over
20 s. These are the numbers of ``docs/chatter-free-compensation.md``.

Run: ``python tools/chatter_free.py [--dt 1e-6] [--t-end 20]`` (about a minute on one
core once compiled).
"""

from __future__ import annotations

import argparse

import numpy as np

import frictionlab as fl
from frictionlab.observers import SmoothAdaptiveObserver
from frictionlab.report.traces import velocity_reversals
from frictionlab.sim.metrics import hold_peak_to_peak

SMOOTH = SmoothAdaptiveObserver(K=72.0, L=1296.0, epsilon=0.01)
HALF_PERIOD = 5.0  # s, the paper's 0.1 Hz square wave
THRESHOLD = 0.01  # rad/s, Table 2's Stribeck velocity (the report's reversal threshold)


def measure(scenario: fl.Scenario, dt: float, t_end: float) -> dict[str, float]:
    """ITAE, hold peak-to-peak of u (settle 2.5 s and 1 s), hold reversals/s, final a_c_hat."""
    result = fl.simulate(scenario, dt=dt, t_end=t_end, output_rate=1e4)
    t, u, r, w = result.t, result["u"], result["r"], result["w"]
    late = hold_peak_to_peak(t, u, r, settle=0.5 * HALF_PERIOD)
    early = hold_peak_to_peak(t, u, r, settle=1.0)
    reversals, duration = 0, 0.0
    for k in range(int(round(t[-1] / HALF_PERIOD))):
        inside = (t >= k * HALF_PERIOD + 1.0) & (t < (k + 1) * HALF_PERIOD)
        reversals += velocity_reversals(w[inside], THRESHOLD)
        duration += HALF_PERIOD - 1.0
    return {
        "itae": result.metrics.itae,
        "pp_u_late": float(np.max(late)),
        "pp_u_early": float(np.max(early)),
        "reversals_per_s": reversals / duration,
        "final_a_c_hat": result.metrics.final_a_c_hat,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dt", type=float, default=1e-6, help="RK4 step, s")
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time, s")
    args = parser.parse_args()
    header = (
        "case           form             ITAE        max pp(u) [2.5 s, 1 s] N·m     "
        "rev/s    a_c_hat end"
    )
    print(header)
    for case in ("lugre-62.8", "lugre-220"):
        paper = fl.get_scenario(f"paper-{case}-adaptive")
        smooth = paper.model_copy(update={"compensator": SMOOTH, "name": f"{case}-smooth"})
        rows = {"paper": measure(paper, args.dt, args.t_end)}
        rows["adaptive-smooth"] = measure(smooth, args.dt, args.t_end)
        for form, m in rows.items():
            print(
                f"{case:14s} {form:16s} {m['itae']:.5g}   {m['pp_u_late']:.3g}, "
                f"{m['pp_u_early']:.3g}   {m['reversals_per_s']:8.1f}   {m['final_a_c_hat']:.1f}"
            )
        p, s = rows["paper"], rows["adaptive-smooth"]
        print(
            f"{case:14s} ratio paper/smooth: pp(u) at 2.5 s {p['pp_u_late'] / s['pp_u_late']:.3g}"
            f" (at 1 s {p['pp_u_early'] / s['pp_u_early']:.3g}); ITAE smooth/paper "
            f"{s['itae'] / p['itae']:.3g}"
        )


if __name__ == "__main__":
    main()
