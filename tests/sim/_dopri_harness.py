"""Compose the dopri5 loop template with hand-written definitions, as the codegen does.

The engine's code generator (``frictionlab.sim._codegen``) copies every top-level
function and constant of ``src/frictionlab/sim/loops/*.py`` into the module it writes for
a combination of blocks and decorates each function with ``njit``. Until that engine is
the one way to run dopri5, the tests (and ``benchmarks/bench_dopri5.py``) build such a
module from the template text plus their own ``NX``, ``rhs``, ``as_tuple``,
``next_jump``, ``stick_level``, ``coulomb_estimate`` and ``record`` for small problems
(with ``frictionlab.sim._dopri5_kernel.loop_module``, which composes the template with
today's monolithic kernel for ``simulate`` until the engine does).
"""

from __future__ import annotations

import math

import numpy as np

from frictionlab.sim._dopri5 import EVENT_COUNTS, STAT_NAMES
from frictionlab.sim._dopri5_kernel import KERNEL_ADAPTER, loop_module

__all__ = ["KERNEL_ADAPTER", "compose", "solve"]


def compose(definitions: str):
    """The compiled module ``definitions + template`` (see ``frictionlab.sim._dopri5_kernel``)."""
    return loop_module(definitions)


def solve(
    module,
    x0,
    P,
    t_end: float,
    *,
    rtol: float,
    atol: float,
    t_grid=None,
    n_columns: int = 12,
    h_max: float = math.inf,
    h_init: float = 0.0,
    target: float = math.nan,
    chunk: float | None = None,
    n_events: int = 1000,
) -> dict:
    """Run ``module.run_dopri5`` from ``x0`` at ``t = 0`` to ``t_end`` (in chunks if given)."""
    m = module
    nx = m.NX
    work = np.zeros(nx + m.D5_N_WORK)
    work[:nx] = x0
    t_grid = np.array([0.0, t_end]) if t_grid is None else np.asarray(t_grid, dtype=float)
    out = np.full((t_grid.size, n_columns), np.nan)
    metrics = np.zeros(m.D5_N_METRICS)
    metrics[m.D5_M_AC_TARGET] = target
    stats = np.zeros(m.D5_N_STATS, dtype=np.int64)
    events = np.full((n_events, 3), np.nan)
    t_stop = t_end if chunk is None else min(chunk, t_end)
    while True:
        status = m.run_dopri5(work, P, t_stop, t_end, rtol, atol, h_max, h_init, t_grid, out,
                              metrics, stats, events)  # fmt: skip
        if status != m.D5_STATUS_OK or work[nx + m.D5_W_T] >= t_end:
            break
        t_stop = min(t_stop + chunk, t_end)
    counts = dict(zip(STAT_NAMES, stats.tolist(), strict=True))
    n_logged = min(n_events, sum(counts[k] for k in EVENT_COUNTS))
    return {
        "status": int(status),
        "t": float(work[nx + m.D5_W_T]),
        "x": work[:nx].copy(),
        "out": out,
        "metrics": metrics,
        "stats": counts,
        "events": events[:n_logged].copy(),
    }
