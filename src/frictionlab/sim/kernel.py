"""The compiled closed loop: its layout constants, and the door to the generated module.

The loop itself is generated per combination of blocks (:mod:`frictionlab.sim._codegen`,
``docs/blocks.md``); this module holds what the engine and the templates of
:mod:`frictionlab.sim.loops` agree on: the trace's fixed columns, the indices of the
accumulator array a chunked run carries (metrics on the step grid and the loop's own
carry), the dwell-time histogram's bins, the status codes, and numba's cache check.

State vector: ``theta``, ``w``, then the friction model's states, the controller's
(``r_f``, ``r_f_dot``, ``pid_integral``), the compensator's.
"""

from __future__ import annotations

import math
import warnings
from types import ModuleType

from frictionlab.errors import FrictionLabWarning

# Output columns of the decimated trace; the friction model's states follow, by name.
OUT_COLUMNS = (
    "t",
    "r",
    "r_f",
    "theta",
    "w",
    "w_hat",
    "a_c_hat",
    "friction",
    "friction_hat",
    "u",
    "e",
)
N_OUT = len(OUT_COLUMNS)

# Fine-grid metrics accumulated by the loop. M_AC_TARGET is an input: the value Fc/J the
# estimate a_c_hat is measured against (NaN: not measured); the loop then writes the
# estimate's percent overshoot past it (M_AC_OVERSHOOT) and the last step index at which
# it lay outside the settling band (M_AC_LAST_OUT; -1: never), both on the step grid.
M_ITAE, M_IAE, M_ISE, M_MAXABS, M_MAXW = 0, 1, 2, 3, 4
M_AC_TARGET, M_AC_OVERSHOOT, M_AC_LAST_OUT = 5, 6, 7
N_METRICS = 8
# The loop's carry from one chunk to the next.
C_E_START, C_ROW, C_COUNTDOWN, C_STUCK = 8, 9, 10, 11
C_LAST_SIGN, C_LAST_SWITCH, C_TOWARD, C_BAND = 12, 13, 14, 15
C_DISTANCE, C_BEYOND, C_REVERSALS = 16, 17, 18
N_ACC = 19

AC_SETTLING_BAND = 0.02
"""Half-width of the settling band of ``a_c_hat``, relative to its initial distance."""
AC_START_TOLERANCE = 1e-12
"""An initial distance within this fraction of the target is rounding: the estimate starts
on its target (the rule of :func:`frictionlab.sim.metrics.initial_distance`;
``tests/sim/test_start_on_target.py`` checks that the two agree)."""

DWELL_PER_OCTAVE = 8
"""Bins of the dwell-time histogram per doubling of the dwell: bin ``b`` holds the dwells
of ``n`` steps with ``b = floor(8 log2 n)``, i.e. ``n`` in ``[2^(b/8), 2^((b+1)/8))``."""
DWELL_BINS = 8 * 40
"""Bins of the dwell-time histogram (the last one also holds anything longer)."""

STICK_BISECTIONS = 52
"""Bisections of the step fraction that locate an exact-stick event (to 2^-52 of dt)."""

STATUS_OK = 0
STATUS_NONFINITE = 1

#: Constants copied into every generated module (numba freezes globals at compile time;
#: the module's name is a hash of its text, so a changed value is a new module).
LOOP_CONSTANTS = tuple(
    (name, value)
    for name, value in sorted(globals().items())
    if name.isupper() and isinstance(value, int | float) and not isinstance(value, bool)
    and name.startswith(("M_", "C_", "N_ACC", "AC_", "DWELL_", "STICK_", "STATUS_"))
)


def trace_rows(n_steps: int, decimation: int) -> int:
    """Rows of the trace: ``t = 0``, every ``decimation``-th step, and always ``t_end``."""
    return n_steps // decimation + 1 + (1 if n_steps % decimation else 0)


def dwell_bin_edges(dt: float) -> list[float]:
    """The edges of the dwell-time histogram's bins, s (``DWELL_BINS + 1`` values)."""
    return [dt * 2.0 ** (b / DWELL_PER_OCTAVE) for b in range(DWELL_BINS)] + [math.inf]


class NumbaCacheWarning(FrictionLabWarning):
    """numba has nowhere to write its cache: the loop is compiled on every run."""


def _probe() -> int:  # pragma: no cover - compiled only to find numba's cache locator
    return 0


def _cache_available() -> bool:
    """Whether numba finds a writable cache folder (``njit(cache=True)`` raises if not)."""
    from numba import njit

    try:
        njit(cache=True)(_probe)
    except RuntimeError as exc:
        if "no locator available" not in str(exc):
            raise
        return False
    return True


_CACHE: bool | None = None
_CACHE_NOTED = False


def cache_available() -> bool:
    """Whether numba can keep compiled loops on disk (checked once per process)."""
    global _CACHE
    if _CACHE is None:
        _CACHE = _cache_available()
    return _CACHE


def note_uncached() -> None:
    """Warn once per process (:class:`NumbaCacheWarning`) when the loop has no disk cache.

    Called by the simulating functions, not at import: commands that need no loop need
    no cache and say nothing.
    """
    global _CACHE_NOTED
    if cache_available() or _CACHE_NOTED:
        return
    _CACHE_NOTED = True
    warnings.warn(
        "numba has no writable cache folder (NUMBA_CACHE_DIR, the package's __pycache__, "
        "~/.cache): the loop is compiled without a cache, about 10 s on every run; set "
        "NUMBA_CACHE_DIR to a writable folder to keep it",
        NumbaCacheWarning,
        stacklevel=3,
    )


_LOOPS: dict[tuple, ModuleType] = {}


def compiled_loop(layout) -> ModuleType:
    """The generated, compiled module of a :class:`~frictionlab.sim._codegen.LoopLayout`.

    Kept per layout for the process: writing the module's source costs about 70 ms
    (every block function's source read and unparsed), which many short runs of one
    combination (an output-error fit: hundreds) would otherwise pay each time. A layout
    names its functions themselves, so a block edited and re-imported is a new layout.
    """
    from frictionlab.sim._codegen import compose

    key = (layout, cache_available())
    if key not in _LOOPS:
        _LOOPS[key] = compose(layout, cache=key[1])
    return _LOOPS[key]
