"""The batch kernel: many runs of one loop layout in one compiled module, vectorised.

:func:`batch_module` writes, for a :class:`BatchLayout`, the single loop's generated
module (:func:`frictionlab.sim._codegen.loop_source`: the same block functions, each as
its declared batch form where it has one, the same glue, ``rk4_step`` inlined) and
after it the batch glue of this layout (how run ``j``'s
numbers, arrays and state are read from the batch's arrays) and the template
``loops/_batch_rk4.py``. So a block is written once, as a plain Python function, and
both loops are generated from it (``docs/performance.md``, "The batch kernel").

:func:`run_chunk` integrates runs ``j0 .. j1 - 1`` of a packed batch (:class:`Packed`)
over the whole run, in time chunks, releasing the GIL (one thread per chunk of runs).
"""

from __future__ import annotations

import ast
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from frictionlab.sim import _batchcompiler, kernel
from frictionlab.sim._codegen import LoopLayout, loop_source, source_module
from frictionlab.sim._interrupts import interrupts_held

__all__ = [
    "B_FAIL_STEP",
    "B_FINAL_AC",
    "B_MAX_THETA",
    "N_BACC",
    "BatchLayout",
    "Packed",
    "batch_module",
    "batch_source",
    "run_chunk",
]

B_FAIL_STEP = kernel.N_ACC
"""Row of the batch's accumulators: the step whose end was non-finite (-1: none)."""
B_FINAL_AC = kernel.N_ACC + 1
"""Row: ``a_c_hat`` at ``t_end`` (the single run's last trace row)."""
B_MAX_THETA = kernel.N_ACC + 2
"""Row: the largest ``|theta|`` of the trace rows (the message of an overflowed ITAE)."""
N_BACC = kernel.N_ACC + 3

_TEMPLATE = Path(__file__).with_name("loops") / "_batch_rk4.py"
_NUMBERS = (0, 1, 3, 4, 6)
"""Positions of ``P`` (:class:`~frictionlab.sim.engine.LoopInputs`) that hold numbers:
plant, friction, controller, compensator, reference; 2, 5, 7 hold the arrays."""
_ARRAYS = (2, 5, 7)


@dataclass(frozen=True)
class BatchLayout:
    """What one batch kernel is compiled for: the loop layout and how ``P`` is packed.

    Parameters
    ----------
    layout : LoopLayout
        The runs' combination of blocks (one for every run of the batch).
    counts : tuple of int
        The length of each of ``P``'s number tuples (plant, friction, controller,
        compensator, reference).
    shared : tuple of tuple of bool
        For each of ``P``'s array tuples (friction, compensator, reference), per array:
        whether every run has the same one (passed once) or each its own (stacked on a
        first axis of runs).
    """

    layout: LoopLayout
    counts: tuple
    shared: tuple


def _batch_glue(batch: BatchLayout) -> str:
    """``run_params``, ``load_state``, ``store_state``, ``pick`` for ``batch``."""
    nx = batch.layout.n_states
    numbers = dict(zip(_NUMBERS, batch.counts, strict=True))
    arrays = dict(zip(_ARRAYS, batch.shared, strict=True))
    parts = []
    for k in range(8):
        if k in numbers:
            items = [f"Q[{k}][{i}, j]" for i in range(numbers[k])]
        else:
            items = [f"Q[{k}][{i}]" if same else f"Q[{k}][{i}][j]"
                     for i, same in enumerate(arrays[k])]  # fmt: skip
        parts.append("(" + "".join(f"{item}, " for item in items) + ")")
    state = ", ".join(f"X[{i}, j]" for i in range(nx))
    stores = "\n".join(f"    X[{i}, j] = x[{i}]" for i in range(nx))
    picks = ", ".join(f"a[{i}] if ok else b[{i}]" for i in range(nx))
    return f"""

# --- the batch glue: run j's numbers, arrays and state in the batch's arrays ---
B_FAIL_STEP = {B_FAIL_STEP}
B_FINAL_AC = {B_FINAL_AC}
B_MAX_THETA = {B_MAX_THETA}
N_BACC = {N_BACC}


@njit(**_INLINE)
def run_params(Q, j):
    return ({", ".join(parts)})


@njit(**_INLINE)
def load_state(X, j):
    return ({state},)


@njit(**_INLINE)
def store_state(X, j, x):
{stores}


@njit(**_INLINE)
def pick(ok, a, b):
    return ({picks},)
"""


def _template() -> str:
    """``loops/_batch_rk4.py``'s functions, decorated as its ``INLINE``/``ENTRY`` say."""
    tree = ast.parse(_TEMPLATE.read_text(encoding="utf-8"))
    names = {}
    for node in tree.body:
        if isinstance(node, ast.Assign) and isinstance(node.targets[0], ast.Name):
            names[node.targets[0].id] = ast.literal_eval(node.value)
    out = [
        "\n# --- _batch_rk4.py ---",
        "from frictionlab.sim._batchcompiler import BatchCompiler",
        "",
        "# How BatchCompiler compiles (vector bits, stack alignment, interleave): in the text,",
        "# so a change of them is a new module, not numba's cached code of the old one.",
        f"_BATCH_COMPILER = {_batchcompiler.settings()!r}",
        "",
        "_ENTRY = dict(_OPTIONS, nogil=True, _nrt=False, pipeline_class=BatchCompiler)",
    ]
    for node in tree.body:
        if isinstance(node, ast.FunctionDef):
            options = "_INLINE" if node.name in names["INLINE"] else "_ENTRY"
            node.decorator_list = []
            out.append(f"\n\n@njit(**{options})\n{ast.unparse(node)}")
    return "\n".join(out)


def batch_source(batch: BatchLayout, *, cache: bool = True) -> str:
    """The whole text of the batch module of ``batch`` (``cache``: numba's disk cache)."""
    return (
        loop_source(batch.layout, cache=cache, step="_INLINE", batch=True)
        + _batch_glue(batch)
        + _template()
        + "\n"
    )


_MODULES: dict[tuple, object] = {}
_LOCK = threading.Lock()


def batch_module(batch: BatchLayout):
    """The generated, imported batch module of ``batch`` (kept for the process)."""
    key = (batch, kernel.cache_available())
    with _LOCK:
        if key not in _MODULES:
            _MODULES[key] = source_module(batch_source(batch, cache=key[1]))
        return _MODULES[key]


@dataclass
class Packed:
    """One batch's arrays, what :func:`run_chunk` hands the kernel.

    Attributes
    ----------
    batch : BatchLayout
    Q : tuple
        ``P`` of every run: each number tuple as a float64 array of shape
        ``(count, n_runs)``, each array tuple as its arrays, shared or stacked.
    X : ndarray, shape (NX, n_runs)
        The state; at the end, each run's final state (a failed run's at the start of
        the step that failed).
    ACC : ndarray, shape (N_BACC, n_runs)
        The accumulators (``kernel.M_*``, ``kernel.C_*``, ``B_*``); ``M_AC_TARGET`` set.
    out : ndarray, shape (n_runs, rows, columns)
        The traces, or a (1, 1, 1) placeholder when none is kept.
    keep : bool
        Whether the traces are recorded.
    dt : float
    n_steps, decimation : int
    """

    batch: BatchLayout
    Q: tuple
    X: np.ndarray
    ACC: np.ndarray
    out: np.ndarray
    keep: bool
    dt: float
    n_steps: int
    decimation: int


CHUNK_STEPS = 1 << 13
"""Steps per call of the kernel: a stop request (Ctrl-C) is answered after a chunk,
some milliseconds for a chunk of runs."""


ALIGN = 64
"""Bytes: a chunk's arrays start on a cache line (an AVX-512 register's width)."""


def _aligned(a: np.ndarray) -> np.ndarray:
    """A C-contiguous copy of ``a`` whose data start on an :data:`ALIGN`-byte boundary."""
    buf = np.empty(a.nbytes + ALIGN, dtype=np.uint8)
    start = -buf.ctypes.data % ALIGN
    out = buf[start : start + a.nbytes].view(a.dtype).reshape(a.shape)
    out[...] = a
    return out


def _chunk(p: Packed, j0: int, j1: int) -> Packed:
    """Runs ``j0 .. j1 - 1`` of ``p`` as a batch of their own, in arrays of their own.

    Two threads storing the state and accumulators of neighbouring columns of one array
    share the cache lines at the border, which then travel between the cores at every
    step (jobs=2 ran 1.3 to 1.5 times faster than jobs=1 with shared arrays, 1.9 with
    these); and a chunk aligned on a cache line loads every register in one line.
    """
    Q = []
    for k, q in enumerate(p.Q):
        if k in _NUMBERS:
            Q.append(_aligned(q[:, j0:j1]))
        else:
            shared = p.batch.shared[_ARRAYS.index(k)]
            Q.append(tuple(a if same else a[j0:j1] for a, same in zip(q, shared, strict=True)))
    out = p.out[j0:j1] if p.keep else p.out
    return Packed(p.batch, tuple(Q), _aligned(p.X[:, j0:j1]), _aligned(p.ACC[:, j0:j1]), out,
                  p.keep, p.dt, p.n_steps, p.decimation)  # fmt: skip


def run_chunk(module, packed: Packed, j0: int, j1: int, stop: threading.Event,
              lazy: bool = True) -> bool:  # fmt: skip
    """Integrate runs ``j0 .. j1 - 1`` of ``packed`` to the end; False if stopped.

    The runs are integrated in arrays of their own (:func:`_chunk`), copied back into
    ``packed`` at the end (a stopped chunk leaves ``packed`` as it was). The kernel's
    entry functions release the GIL, so threads running chunks of runs run on separate
    cores.

    With ``lazy`` (and no exact stick in the loop), the time chunks run without the test
    for a non-finite step (``batch_steps_lazy``, a twentieth faster), and
    :func:`_replay_failures` finds the runs that failed in each from its state at the end.
    A run's numbers then do not depend on whether another run of the chunk failed
    (``tests/sim/test_many.py``).
    """
    p = _chunk(packed, j0, j1)
    first, j0, j1 = j0, 0, j1 - j0
    args = (p.X, p.Q)
    module.batch_begin(*args, p.dt, p.ACC, p.out, p.keep, j0, j1)
    row, countdown = 0, p.decimation
    n = 0
    lazy = lazy and not module.HAS_STICK
    steps = module.batch_steps_lazy if lazy else module.batch_steps
    failed: dict[int, tuple] = {}
    while n < p.n_steps:
        if stop.is_set():
            return False
        n_end = min(n + CHUNK_STEPS, p.n_steps)
        start = (p.X.copy(), p.ACC.copy()) if lazy else None
        after = steps(*args, p.dt, n, n_end, p.n_steps, p.decimation, p.ACC, p.out, p.keep,
                      j0, j1, row, countdown)  # fmt: skip
        if lazy and not _replay_failures(module, p, start, failed, n, n_end, (row, countdown),
                                         stop):  # fmt: skip
            return False
        row, countdown = after
        n = n_end
    module.batch_end(*args, p.dt, p.n_steps, p.decimation, p.ACC, p.out, p.keep, j0, j1, row)
    packed.X[:, first : first + j1] = p.X
    packed.ACC[:, first : first + j1] = p.ACC
    return True


def _replay_failures(module, p: Packed, start: tuple, failed: dict, n: int, n_end: int,
                     rows: tuple, stop: threading.Event) -> bool:  # fmt: skip
    """After a time chunk without the failure test: find the runs that failed in it.

    A component of the state that is inf or NaN stays so through every later RK4 step
    (``x + h k``), so a run failed in the time chunk if its state ends it with one. Such a
    run is integrated again, alone, from the time chunk's start (``start``: the state and
    accumulators then; ``rows``: the trace's row and countdown) by ``batch_steps``, which
    tests each step: that gives its failing step and the state at that step's start
    (loaded or compiled on the first failure: a batch in which no run fails compiles one
    entry). The other runs keep their numbers; a run that failed before (``failed``:
    column -> state and accumulators) is put back where it failed. False if stopped.
    """
    for j, (x, acc) in failed.items():
        p.X[:, j] = x
        p.ACC[:, j] = acc
    for j in np.flatnonzero(~np.isfinite(p.X).all(axis=0)):
        if stop.is_set():
            return False
        alone = _chunk(Packed(p.batch, p.Q, start[0], start[1], p.out, p.keep, p.dt,
                              p.n_steps, p.decimation), j, j + 1)  # fmt: skip
        with interrupts_held():  # numba's loading or compiling is not cut in half
            module.batch_steps(alone.X, alone.Q, p.dt, n, n_end, p.n_steps, p.decimation,
                               alone.ACC, alone.out, p.keep, 0, 1, *rows)  # fmt: skip
        p.X[:, j] = alone.X[:, 0]
        p.ACC[:, j] = alone.ACC[:, 0]
        if alone.ACC[B_FAIL_STEP, 0] >= 0:
            failed[j] = (alone.X[:, 0].copy(), alone.ACC[:, 0].copy())
    return True


def batch_layout(inputs: list) -> BatchLayout:
    """The :class:`BatchLayout` of runs of one key (:func:`batch_key`)."""
    first = inputs[0]
    counts = tuple(len(first.P[k]) for k in _NUMBERS)
    shared = tuple(
        tuple(
            all(np.array_equal(run.P[k][i], first.P[k][i]) for run in inputs[1:])
            for i in range(len(first.P[k]))
        )
        for k in _ARRAYS
    )
    return BatchLayout(first.layout, counts, shared)


def batch_key(inputs) -> tuple:
    """What runs must share to be one batch: the layout, the number and array shapes."""
    P = inputs.P
    return (
        inputs.layout,
        tuple(len(P[k]) for k in _NUMBERS),
        tuple(tuple(a.shape for a in P[k]) for k in _ARRAYS),
    )


def pack(inputs: list, targets: list, settings, keep: bool) -> Packed:
    """The arrays of a batch of runs of one :func:`batch_key` and one step grid."""
    batch = batch_layout(inputs)
    n = len(inputs)
    Q = []
    for k in range(8):
        if k in _NUMBERS:
            Q.append(np.ascontiguousarray(np.array([run.P[k] for run in inputs]).T))
        else:
            shared = batch.shared[_ARRAYS.index(k)]
            Q.append(tuple(
                inputs[0].P[k][i] if same else np.stack([run.P[k][i] for run in inputs])
                for i, same in enumerate(shared)
            ))  # fmt: skip
    X = np.ascontiguousarray(np.array([run.x0 for run in inputs]).T)
    ACC = np.zeros((N_BACC, n))
    ACC[kernel.M_AC_TARGET] = targets
    rows = kernel.trace_rows(settings.n_steps, settings.decimation)
    out = np.full((n, rows, inputs[0].trace_columns), np.nan) if keep else np.zeros((1, 1, 1))
    return Packed(batch, tuple(Q), X, ACC, out, keep, settings.dt, settings.n_steps,
                  settings.decimation)  # fmt: skip
