"""The paper's LuGre case with a sampled controller and observer: 10 kHz and 1 kHz.

Runs ``paper-lugre-62.8-adaptive`` (LuGre plant, ITAE PID at wn = 62.8 rad/s, the
adaptive observer K = 72, L = 1296) three times: continuous, as the paper simulates it,
and sampled at 10 kHz and 1 kHz (``controller.sample_time``; the observer at the same
rate, its discrete form the streaming observer's implicit midpoint step; zero-order hold
on the torque; ``docs/sampled-control.md``). Writes into ``--out``:

* ``sampled.png`` / ``.svg``: position, tracking error and the estimate ``a_c_hat`` of
  the three runs;
* ``sampled.md`` / ``.csv``: ITAE, the final estimate (and its distance to Fc/J), the
  settling time of the estimate (2 % band; n/a where it leaves the band again) and the
  first time it is within the band, one row a run.

Run: ``python examples/sampled_control.py [--out DIR] [--t-end 20] [--dt 1e-6]`` (the
paper's 20 s at its 1 µs step by default; ``--dt 1e-5`` is ten times quicker, the
coarsest step the LuGre bristles allow).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import frictionlab as fl
from frictionlab.io import atomic_directory
from frictionlab.io.atomic import write_text_atomic
from frictionlab.plotting._style import save_formats
from frictionlab.plotting.simulation import plot_comparison
from frictionlab.sim.comparison import metrics_table
from frictionlab.sim.series import METRIC_UNITS

CASE = "paper-lugre-62.8-adaptive"
SAMPLE_TIMES = (None, 1e-4, 1e-3)
"""Continuous, 10 kHz, 1 kHz (s)."""
UNITS = {**{n: METRIC_UNITS[n] for n in ("itae", "final_a_c_hat", "a_c_hat_settling_time")},
         "final_error_percent": "%", "first_in_band": "s"}  # fmt: skip
BAND = 0.02
"""The settling band of the estimate, relative to Fc/J (the engine's, kernel.AC_SETTLING_BAND)."""


def label(sample_time: float | None) -> str:
    """``continuous`` or the sample rate (``10 kHz``)."""
    return "continuous" if sample_time is None else f"{1e-3 / sample_time:g} kHz sampled"


def first_in_band(result) -> float | None:
    """The first trace time at which ``a_c_hat`` is within 2 % of Fc/J (s; None if never).

    The estimate drifts away again in the holds (``docs/reproduction.md``), so the
    settling time proper (the last time outside the band) does not exist on this case;
    this says how soon it first gets there, at the trace's resolution.
    """
    target = result.coulomb_target
    inside = abs(result["a_c_hat"] - target) <= BAND * target
    return float(result.t[inside.argmax()]) if inside.any() else None


def run(t_end: float = 20.0, dt: float = 1e-6) -> tuple[list, list[str], list[dict]]:
    """The three runs, their labels and the table's rows (metrics by name)."""
    base = fl.get_scenario(CASE).with_values({"settings.t_end": t_end, "settings.dt": dt})
    results, labels, rows = [], [], []
    for ts in SAMPLE_TIMES:
        scenario = base if ts is None else base.with_values({"controller.sample_time": ts})
        result = fl.simulate(scenario)
        m = result.metrics
        target = result.coulomb_target
        rows.append({
            "itae": m.itae,
            "final_a_c_hat": m.final_a_c_hat,
            "final_error_percent": 100.0 * (m.final_a_c_hat / target - 1.0),
            "a_c_hat_settling_time": m.a_c_hat_settling_time,
            "first_in_band": first_in_band(result),
        })  # fmt: skip
        results.append(result)
        labels.append(label(ts))
    return results, labels, rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=Path("frictionlab-sampled"))
    parser.add_argument("--t-end", type=float, default=20.0, help="simulated time, s")
    parser.add_argument("--dt", type=float, default=1e-6, help="RK4 step, s")
    args = parser.parse_args()
    results, labels, rows = run(args.t_end, args.dt)
    csv, md = metrics_table(labels, rows, UNITS, row_header="loop")
    print(md, end="")
    title = f"{CASE}: continuous and sampled (controller and observer, ZOH)"
    with atomic_directory(args.out) as staging:
        fig = plot_comparison(results, labels, title=title, show_estimate=True)
        save_formats(fig, staging / "sampled")
        write_text_atomic(staging / "sampled.csv", csv)
        write_text_atomic(staging / "sampled.md", md)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
