"""Benchmark: a LuGre output-error fit on a 50,000-sample log; wall and CPU time, simulations.

The log: the paper's LuGre axis (Table 2) driven open loop by 0.33 N·m at 2.5 Hz plus
0.03 N·m at 11 Hz (the test log of ``tests/estimation/test_output_error.py``, longer),
simulated at dt = 1 µs, recorded at 5 kHz for 10 s (50,001 samples) with 1e-7 rad of
seeded position noise. Then, in this process:

1. the baseline: one simulation of the whole log at the fit's step (the unit a fit
   pays per simulation, with the same blocks: sampled input, open loop, LuGre);
2. :func:`frictionlab.estimation.fit_output_error` with ``model="lugre"`` and the
   inertia given, the Jacobians as batches over ``--jobs`` processes.

It prints the wall time, the CPU time of this process and of its finished children
(the batch workers), the number of simulations and their ratio to the baseline, the
fitted parameters against the true ones, and the load average before and after (the
development machine is shared). Target (issue 17): the fit ≤ 60 s on 2 cores.

Run: ``python benchmarks/bench_output_error.py [--seconds 10] [--jobs N]``.
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

FS = 5000.0  # Hz


def write_log(path: Path, seconds: float) -> None:
    from frictionlab.control import OpenLoop
    from frictionlab.sim import Sampled, Scenario, SimulationSettings
    from frictionlab.sim.engine import simulate
    from frictionlab.sim.paper import PAPER_LUGRE, PAPER_PLANT

    t = np.arange(round(seconds * FS) + 1) / FS
    u = 0.33 * np.sin(2 * np.pi * 2.5 * t) + 0.03 * np.sin(2 * np.pi * 11.0 * t)
    scenario = Scenario(
        plant=PAPER_PLANT, friction=PAPER_LUGRE, controller=OpenLoop(),
        reference=Sampled.from_arrays(t, u),
        settings=SimulationSettings(t_end=seconds, dt=1e-6, output_rate=FS),
    )  # fmt: skip
    theta = simulate(scenario)["theta"] + 1e-7 * np.random.default_rng(17).standard_normal(t.size)
    np.savetxt(path, np.column_stack([t, theta, u]), delimiter=",", header="t,theta,u",
               comments="")  # fmt: skip


def cpu_seconds() -> tuple[float, float]:
    me = resource.getrusage(resource.RUSAGE_SELF)
    children = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime, children.ru_utime + children.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--seconds", type=float, default=10.0, help="log length, s (10: 50,001 samples)"
    )
    parser.add_argument("--jobs", type=int, default=None, help="batch workers (default: the cores)")
    args = parser.parse_args()

    from frictionlab.estimation import fit_output_error
    from frictionlab.estimation.oe_parameters import parameter_space
    from frictionlab.io.logs import read_log
    from frictionlab.sim.paper import PAPER_LUGRE, PAPER_PLANT

    load_before = os.getloadavg()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "lugre.csv"
        write_log(path, args.seconds)
        log = read_log(path, "time=t,position=theta,input=u")
    print(f"log: {log.n_samples} samples at {1 / log.sample_time:g} Hz; "
          f"load average before {load_before[0]:.2f} on {os.cpu_count()} cores")  # fmt: skip

    # The fit's loop is compiled (or loaded from numba's cache) by run_batch's warm-up,
    # inside the timed part: after the tests have run it is a cache load (about 0.5 s).
    own0, kids0 = cpu_seconds()
    start = time.perf_counter()
    fit = fit_output_error(log, "lugre", inertia=PAPER_PLANT.J, jobs=args.jobs)
    wall = time.perf_counter() - start
    own1, kids1 = cpu_seconds()
    load_after = os.getloadavg()

    # The baseline: one simulation of the whole log at the fit's step, in this process.
    from frictionlab.estimation._oe_runs import OutputErrorRuns, Window

    space = parameter_space("lugre", inertia=PAPER_PLANT.J, coulomb=0.285, viscous=0.018,
                            offset=0.0, max_speed=3.0, fit_inertia=False)  # fmt: skip
    window = Window(0, log.n_samples - 1)
    problem = OutputErrorRuns(log, fit_velocity_of(fit, log), space, PAPER_PLANT.J,
                       fit.settings["dt"], [window], 1, "baseline")  # fmt: skip
    problem.simulate([space.x0])
    t0 = time.perf_counter()
    problem.simulate([space.x0])
    one = time.perf_counter() - t0
    steps = round(log.sample_time / fit.settings["dt"]) * (log.n_samples - 1)

    print(f"fit: wall {wall:.1f} s, CPU {own1 - own0:.1f} s here + {kids1 - kids0:.1f} s in "
          f"the batch workers; {fit.simulations} simulations "
          f"({fit.settings['optimizer']['evaluations']} residuals, "
          f"{fit.settings['optimizer']['jacobians']} Jacobians of "
          f"{len(fit.parameters) - 1} columns)")  # fmt: skip
    print(f"baseline: one simulation of the whole log {one:.2f} s ({steps} RK4 steps of "
          f"dt = {fit.settings['dt']:.3g} s, {1e9 * one / steps:.0f} ns per step); the fit "
          f"took {wall / one:.1f} baseline simulations of wall time")  # fmt: skip
    print(f"errors: fit {fit.fit_percent:.4f} %, validation {fit.validation_percent:.4f} %")
    for name, estimate in fit.parameters.items():
        true = getattr(PAPER_LUGRE, name, None)
        rel = f" ({100 * (estimate.value / true - 1):+.2f} %)" if true else ""
        print(f"  {name:8s} {estimate.value:.6g}{rel}")
    print(f"load average after {load_after[0]:.2f} (1 min), {load_after[1]:.2f} (5 min)")


def fit_velocity_of(fit, log):
    """The fit's differentiator, again (the baseline compares like with like)."""
    from frictionlab.estimation.derivatives import differentiate

    return differentiate(log.position, log.sample_time)


if __name__ == "__main__":
    main()
