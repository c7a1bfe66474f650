"""Compose the dopri5 loop template with hand-written definitions, as the codegen does.

The engine's code generator (``frictionlab.sim._codegen``) copies every top-level
function and constant of ``src/frictionlab/sim/loops/*.py`` into the module it writes for
a combination of blocks and decorates each function with ``njit``. The tests build such a
module for small problems from the dopri5 template, with the codegen's own
transformation (``_template_functions``), and their own ``NX``, ``rhs``, ``as_tuple``,
``next_jump``, ``stick_level``, ``coulomb_estimate`` and ``record`` (``N_SWITCH``,
``switches_into``, ``switch_jumps`` and ``jump_into``: none, unless a problem declares
switching functions or jumps); :func:`solve` runs
``run_dopri5`` of such a module, or of a module the engine generated.
"""

from __future__ import annotations

import hashlib
import importlib.util
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

from frictionlab.sim._codegen import _template_functions
from frictionlab.sim._dopri5 import EVENT_COUNTS, STAT_NAMES

__all__ = ["compose", "solve"]

TEMPLATE = Path(__file__).resolve().parents[2] / "src/frictionlab/sim/loops/dopri5.py"

HEADER = """
import math

import numpy as np
from numba import njit

_OPTIONS = {"cache": True, "error_model": "numpy", "fastmath": {"contract", "arcp"}}
_INLINE = dict(_OPTIONS, inline="always")
DWELL_PER_OCTAVE = 8
DWELL_BINS = 320
AC_SETTLING_BAND = 0.02
AC_START_TOLERANCE = 1e-12
N_SWITCH = 0


HAS_JUMP = False


@njit(**_INLINE)
def switches_into(x, P, g):
    return None


@njit(**_INLINE)
def switch_jumps(k):
    return False


@njit(**_INLINE)
def jump_into(x, P, k):
    return None
"""

_MODULES: dict[str, object] = {}


def compose(definitions: str):
    """Import the module ``HEADER + definitions + template`` (cached on disk by its hash)."""
    source = HEADER + definitions + "\n" + _template_functions(TEMPLATE) + "\n"
    digest = hashlib.sha256(source.encode()).hexdigest()[:16]
    if digest in _MODULES:
        return _MODULES[digest]
    folder = Path(tempfile.gettempdir()) / f"frictionlab-dopri-tests-{os.getuid()}"
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / f"d5_{digest}.py"
    if not path.is_file() or path.read_text(encoding="utf-8") != source:
        fd, tmp = tempfile.mkstemp(dir=folder, suffix=".py")
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(source)
        os.utime(tmp, (0, 0))  # numba's cache keys on the mtime: keep it fixed
        os.replace(tmp, path)
    name = f"frictionlab_d5_{digest}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    _MODULES[digest] = module
    return module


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
    work = np.zeros(nx + m.D5_N_WORK + m.N_SWITCH)
    work[:nx] = x0
    t_grid = np.array([0.0, t_end]) if t_grid is None else np.asarray(t_grid, dtype=float)
    out = np.full((t_grid.size, n_columns), np.nan)
    metrics = np.zeros(m.D5_N_METRICS)
    metrics[m.D5_M_AC_TARGET] = target
    stats = np.zeros(m.D5_N_STATS, dtype=np.int64)
    events = np.full((n_events, 3), np.nan)
    dwell = np.zeros(m.DWELL_BINS)
    t_stop = t_end if chunk is None else min(chunk, t_end)
    while True:
        status = m.run_dopri5(work, P, t_stop, t_end, rtol, atol, h_max, h_init, t_grid, out,
                              metrics, stats, events, dwell, 1e-6)  # fmt: skip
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
        "dwell": dwell,
        "reversals": int(work[nx + m.D5_W_REVERSALS]),
    }
