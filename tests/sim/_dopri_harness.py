"""Compose the dopri5 loop template with hand-written definitions, as the codegen does.

The engine's code generator (``frictionlab.sim._codegen``) copies every top-level
function and constant of ``src/frictionlab/sim/loops/*.py`` into the module it writes for
a combination of blocks and decorates each function with ``njit``. Until that engine is
the one way to run dopri5, the tests (and ``benchmarks/bench_dopri5.py``) build such a
module here from the template text plus their own ``NX``, ``rhs``, ``as_tuple``,
``next_jump``, ``stick_level``, ``coulomb_estimate`` and ``record`` for small problems,
and one adapter (:data:`KERNEL_ADAPTER`) that wraps today's monolithic kernel
(``frictionlab.sim.kernel.evaluate``) so the paper's closed loop can be integrated too.
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
import math
import os
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
TEMPLATE = ROOT / "src" / "frictionlab" / "sim" / "loops" / "dopri5.py"

HEADER = """
import math

import numpy as np
from numba import njit

_OPTIONS = {"cache": True, "error_model": "numpy", "fastmath": {"contract", "arcp"}}
_INLINE = dict(_OPTIONS, inline="always")
"""

KERNEL_ADAPTER = """
from frictionlab.sim.kernel import coulomb_estimate as _kernel_estimate
from frictionlab.sim.kernel import evaluate as _evaluate

NX = 8


@njit(**_INLINE)
def rhs(x, t, t_mid, P, stuck):
    p, fcode, ccode, rcode, prefilter, ts, rs, gtab = P
    dx, r, rf, F, F_hat, u = _evaluate(x, t, t_mid, p, fcode, ccode, rcode, prefilter, ts,
                                       rs, gtab)
    return dx, r, rf, F, F_hat, u, rf - x[0]


@njit(**_INLINE)
def as_tuple(a):
    return (a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7])


@njit(**_INLINE)
def next_jump(P, t):
    p = P[0]
    if P[3] == 0:  # square wave of frequency p[16]: a jump every half period
        half = 0.5 / p[16]
        k = math.floor(t / half) + 1.0
        jump = k * half
        if jump <= t:
            jump += half
        return jump
    if P[3] == 1 and t < p[18]:  # step at p[18]
        return p[18]
    return math.inf


@njit(**_INLINE)
def stick_level(P):
    return math.inf


@njit(**_INLINE)
def coulomb_estimate(x, P):
    return _kernel_estimate(P[2], P[0], x[1], x[6], x[7])


@njit(**_INLINE)
def record(out, row, x, t, t_mid, P, stuck):
    dx, r, rf, F, F_hat, u, e = rhs(x, t, t_mid, P, stuck)
    out[row, 0] = t
    out[row, 1] = r
    out[row, 2] = rf
    out[row, 3] = x[0]
    out[row, 4] = x[1]
    out[row, 5] = x[6] if P[2] == 2 else np.nan
    out[row, 6] = coulomb_estimate(x, P)
    out[row, 7] = F
    out[row, 8] = F_hat
    out[row, 9] = u
    out[row, 10] = e
    out[row, 11] = x[2]
"""


def template_functions(path: Path = TEMPLATE) -> str:
    """The template's top-level functions, each ``@njit(**_OPTIONS)``, and its constants.

    The same transformation as ``frictionlab.sim._codegen._template_functions``.
    """
    tree = ast.parse(path.read_text(encoding="utf-8"))
    out = [f"\n# --- {path.name} ---"]
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            node.decorator_list = []
            out.append(f"\n\n@njit(**_OPTIONS)\n{ast.unparse(node)}")
        elif isinstance(node, ast.Assign):
            out.append(ast.unparse(node))
    return "\n".join(out)


_MODULES: dict[str, object] = {}


def compose(definitions: str):
    """Import the module ``HEADER + definitions + template`` (cached on disk by its hash)."""
    source = HEADER + definitions + "\n" + template_functions() + "\n"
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
    n_columns: int = 11,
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
    n_logged = min(
        n_events,
        int(stats[m.D5_S_SIGN] + stats[m.D5_S_STICK] + stats[m.D5_S_SLIP] + stats[m.D5_S_FREE]),
    )
    return {
        "status": int(status),
        "t": float(work[nx + m.D5_W_T]),
        "x": work[:nx].copy(),
        "out": out,
        "metrics": metrics,
        "stats": dict(
            zip(
                ("accepted", "rejected", "rhs", "sign", "stick", "slip", "jumps", "free", "forced"),
                stats.tolist(),
                strict=True,
            )
        ),  # fmt: skip
        "events": events[:n_logged].copy(),
    }
