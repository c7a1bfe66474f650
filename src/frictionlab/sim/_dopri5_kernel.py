"""Interim: the dopri5 template composed with today's monolithic kernel.

The blocks engine's code generator (``frictionlab.sim._codegen``) copies the loop
templates of ``frictionlab/sim/loops/`` into the module it generates per combination of
blocks. Until :func:`frictionlab.simulate` runs on it, this module builds the same kind
of module by hand: the names a template uses (``NX``, ``rhs``, ``as_tuple``,
``next_jump``, ``stick_level``, ``coulomb_estimate``, ``record``) as thin wrappers of
:func:`frictionlab.sim.kernel.evaluate` and friends, then the template's functions,
each ``njit``-compiled and cached on disk beside a file named by the hash of its text.
Delete it when the engine composes the loop.
"""

from __future__ import annotations

import ast
import hashlib
import importlib.util
import os
import sys
import tempfile
import types
from pathlib import Path

from frictionlab.errors import SimulationError
from frictionlab.sim import kernel

__all__ = ["KERNEL_ADAPTER", "loop_module"]

TEMPLATE = Path(__file__).with_name("loops") / "dopri5.py"

HEADER = """
import math

import numpy as np
from numba import njit

_OPTIONS = {{"cache": {cache}, "error_model": "numpy", "fastmath": {{"contract", "arcp"}}}}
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
        jump = (math.floor(t / half) + 1.0) * half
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
"""The generated names for the 8-state kernel; ``P`` is ``(p, fcode, ccode, rcode,
prefilter, ts, rs, gtab)`` as :func:`frictionlab.sim.engine.kernel_inputs` gives them."""


def template_functions(path: Path = TEMPLATE) -> str:
    """A loop template's top-level functions, each ``@njit(**_OPTIONS)``, and constants."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    parts = [f"\n# --- {path.name} ---"]
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            node.decorator_list = []
            parts.append(f"\n\n@njit(**_OPTIONS)\n{ast.unparse(node)}")
        elif isinstance(node, ast.Assign):
            parts.append(ast.unparse(node))
    return "\n".join(parts)


def _folder() -> Path:
    candidates = []
    if os.environ.get("NUMBA_CACHE_DIR"):
        candidates.append(Path(os.environ["NUMBA_CACHE_DIR"]) / "frictionlab-loops")
    candidates.append(
        Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "frictionlab"
    )
    candidates.append(Path(tempfile.gettempdir()) / f"frictionlab-{os.getuid()}")
    for folder in candidates:
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            continue
        if os.access(folder, os.W_OK):
            return folder
    raise SimulationError(
        "no writable folder for the compiled dopri5 loop (tried "
        + ", ".join(map(str, candidates))
        + "); set NUMBA_CACHE_DIR to one"
    )


_MODULES: dict[str, types.ModuleType] = {}


def loop_module(definitions: str = KERNEL_ADAPTER) -> types.ModuleType:
    """Import the module ``definitions + template`` (written once, compiled once, cached).

    Parameters
    ----------
    definitions : str
        Python source defining the names the template uses, ``njit``-decorated with
        ``_INLINE`` (the header defines ``math``, ``np``, ``njit``, ``_OPTIONS``,
        ``_INLINE``).

    Returns
    -------
    module
        With ``run_dopri5`` and the template's ``D5_*`` constants.

    References
    ----------
    ``docs/generated.md`` of the engine; ``frictionlab/sim/loops/dopri5.py``.
    """
    source = HEADER.format(cache=kernel._CACHE) + definitions + "\n" + template_functions()
    digest = hashlib.sha256(source.encode()).hexdigest()[:20]
    if digest in _MODULES:
        return _MODULES[digest]
    folder = _folder()
    path = folder / f"fl_dopri5_{digest}.py"
    if not path.is_file() or path.read_text(encoding="utf-8") != source:
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".fl_dopri5_", suffix=".py")
        with os.fdopen(fd, "w", encoding="utf-8") as handle:
            handle.write(source)
        os.utime(tmp, (0, 0))  # numba's cache index keys on the mtime: keep it fixed
        os.replace(tmp, path)
    name = f"frictionlab_dopri5_{digest}"
    spec = importlib.util.spec_from_file_location(name, path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    _MODULES[digest] = module
    return module
