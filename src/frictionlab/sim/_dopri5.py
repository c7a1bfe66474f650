"""Run the dopri5 loop template of a compiled loop module: buffers, chunks, metrics.

The numerics are ``frictionlab/sim/loops/dopri5.py``, a template the code generator
copies into every generated loop module (``docs/architecture.md``, "The accurate
integrator"). This module is its Python side: it sizes the trace and the counters,
calls the compiled ``run_dopri5`` in chunks of about 0.1 s of wall time (between which a
progress report or a Ctrl-C can act; the result does not depend on them), turns a failed
step into a :class:`SimulationError`, and the integrals into the metrics.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from types import ModuleType

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import FrictionLabWarning, SimulationError
from frictionlab.sim._interrupts import interrupts_held
from frictionlab.sim.scenario import SimulationSettings

__all__ = ["CONVERGENCE_FACTOR", "Dopri5Run", "SlidingModeWarning", "integrate"]

FIRST_CHUNK = 1e-4
"""Simulated seconds of the first call, which also loads (or compiles) the loop and is not
interrupted."""
CHUNK = 0.25
"""Simulated seconds of the second call; later ones aim at :data:`CHUNK_SECONDS`."""
CHUNK_SECONDS = 0.1
"""Wall time a chunk aims at: a Ctrl-C is answered after at most about this long."""
CONVERGENCE_FACTOR = 100.0
"""``check_convergence`` compares dopri5 at ``rtol, atol`` with ``rtol/100, atol/100``.

By tolerance proportionality the tighter run's error is about 1 % of the other's, so
their difference is the looser run's error to about 1 %; a factor of 10 would leave the
tighter run's own error at 10 % of the estimate."""
N_EVENTS = 100_000
"""Switching events kept in :attr:`Dopri5Run.events` (all are counted)."""
STAT_NAMES = (
    "accepted", "rejected", "rhs", "sign", "stick", "slip", "jumps", "free", "forced", "slide",
    "unslide", "switch", "switch_free",
)  # fmt: skip
EVENT_COUNTS = ("sign", "stick", "slip", "free", "slide", "unslide", "switch", "switch_free")


class SlidingModeWarning(FrictionLabWarning):
    """dopri5 could not locate a switch of ``w`` and stepped across it on error control."""


@dataclass(frozen=True)
class Dopri5Run:
    """What one dopri5 run returns besides its trace.

    Attributes
    ----------
    out : ndarray, shape (n, n_columns)
        The trace at :meth:`SimulationSettings.trace_times`.
    itae, iae, ise : float
        ``∫ t|e|``, ``∫ |e|``, ``∫ e²`` over the run (Simpson's rule on each accepted
        step, from its two ends and its dense midpoint), rad·s², rad·s, rad²·s.
    max_abs_error, max_w : float
        ``max |e|`` (rad) and ``max |w|`` (rad/s) over the step ends and midpoints.
    a_c_hat_overshoot_percent, a_c_hat_settling_time : float or None
        As :class:`~frictionlab.sim.result.Metrics` defines them, sampled at the step
        ends and midpoints (settling: the last such time outside the 2 % band, None if
        outside at ``t_end``, 0 if never); None without a target.
    stats : dict of str to int
        Accepted and rejected steps, right-hand sides, and the events: ``sign`` (zeros
        of w crossed), ``stick``, ``slip``, ``jumps``, ``slide`` and ``unslide`` (a
        Filippov sliding phase on ``w = 0`` entered and left), ``free`` (switches left
        to the error control), ``forced`` (steps accepted at the rounding floor there),
        ``switch`` (sign changes of the blocks' declared switching functions located,
        a jump of a block's discrete modes among them: GMS's elements) and
        ``switch_free`` (times one was left to the error control: both its sides push
        onto it).
    events : ndarray, shape (m, 3)
        The first :data:`N_EVENTS` switching events ``(t, kind, branch after)`` (kinds:
        1 sign of w, 2 stick, 3 slip, 5 free branch, 6 slide, 7 end of a slide, 8 a
        declared switch, 9 one freed; branch 2 is sliding; for kinds 8 and 9 the third
        number is the switch's index in the loop, the friction model's first).
    dwell : ndarray, shape (DWELL_BINS,)
        Dwells of ``sgn(w)`` between reversals, binned as RK4's are but measured from
        the located events in units of the scenario's ``dt`` (not rounded to steps).
    reversals : int
        Reversals of ``sgn(w)`` in the run.

    References
    ----------
    ``docs/architecture.md``, "The accurate integrator".
    """

    out: NDArray[np.float64]
    itae: float
    iae: float
    ise: float
    max_abs_error: float
    max_w: float
    a_c_hat_overshoot_percent: float | None
    a_c_hat_settling_time: float | None
    stats: dict[str, int]
    events: NDArray[np.float64]
    dwell: NDArray[np.float64]
    reversals: int


def integrate(
    loop: ModuleType,
    x0: NDArray[np.float64],
    P: tuple,
    settings: SimulationSettings,
    *,
    n_columns: int,
    target: float = math.nan,
    name: str = "?",
    state_names: tuple[str, ...] = (),
    on_chunk: Callable[[float], None] | None = None,
    run: str = "run_dopri5",
) -> Dopri5Run:
    """Integrate the loop of ``loop`` (a generated module) with dopri5 from ``t = 0``.

    Parameters
    ----------
    loop : module
        A compiled loop module holding the dopri5 template's functions.
    x0 : ndarray, shape (loop.NX,)
        Initial state.
    P : tuple
        The loop's parameter tuple.
    settings : SimulationSettings
        ``t_end``, ``rtol``, ``atol``, ``output_rate``.
    n_columns : int
        Columns of the trace ``record`` writes.
    target : float
        ``Fc / J`` for the ``a_c_hat`` metrics, rad/s²; NaN: none.
    name, state_names : str, tuple of str
        For error messages.
    on_chunk : callable, optional
        Called with the simulated time reached after each chunk (progress; a
        ``KeyboardInterrupt`` raised there stops the run).
    run : str
        The module's function to call (``run_dopri5_sampled`` for a sampled loop).

    Raises
    ------
    SimulationError
        The step fell below rounding (a non-finite state or a stiff blow-up); the
        message names the time and the state.

    Warns
    -----
    SlidingModeWarning
        The loop slid on ``w = 0`` (e.g. a pure ``sgn`` Coulomb plant below breakaway).

    References
    ----------
    Hairer, Nørsett & Wanner, *Solving ODEs I* (1993), II.4–II.6.
    """
    nx = loop.NX
    work = np.zeros(nx + loop.D5_N_WORK + loop.N_SWITCH)
    work[:nx] = x0
    t_grid = settings.trace_times()
    out = np.full((t_grid.size, n_columns), np.nan)
    metrics = np.zeros(loop.D5_N_METRICS)
    metrics[loop.D5_M_AC_TARGET] = target
    stats = np.zeros(loop.D5_N_STATS, dtype=np.int64)
    events = np.full((N_EVENTS, 3), np.nan)
    dwell = np.zeros(loop.DWELL_BINS)
    t_end = settings.t_end
    span = FIRST_CHUNK
    t_stop = min(span, t_end)
    first = True
    while True:
        args = (work, P, t_stop, t_end, settings.rtol, settings.atol, t_end, 0.0, t_grid, out,
                metrics, stats, events, dwell, settings.dt)  # fmt: skip
        start = time.perf_counter()
        if first:
            with interrupts_held():  # numba's loading or compiling is not cut in half
                status = getattr(loop, run)(*args)
        else:
            status = getattr(loop, run)(*args)
        elapsed = time.perf_counter() - start
        t = float(work[nx + loop.D5_W_T])
        if status != loop.D5_STATUS_OK:
            state = ", ".join(
                f"{n}={v:.6g}" for n, v in zip(state_names or range(nx), work[:nx], strict=True)
            )
            raise SimulationError(
                f"scenario {name!r}: dopri5's step fell below rounding at t = {t:.9g} s "
                f"(rtol = {settings.rtol:g}, atol = {settings.atol:g}): the state is not "
                f"finite or the loop blew up; state there: {state}."
            )
        if on_chunk is not None:
            on_chunk(t)
        if t >= t_end:
            break
        if first:
            span = CHUNK
        else:  # aim at CHUNK_SECONDS of wall time a chunk
            span *= min(8.0, max(0.125, CHUNK_SECONDS / max(elapsed, 1e-6)))
        first = False
        t_stop = min(t + span, t_end)
    counts = dict(zip(STAT_NAMES, (int(v) for v in stats), strict=True))
    if counts["free"]:
        warnings.warn(
            f"scenario {name!r}: {counts['free']} time(s) dopri5 found a zero of w it could "
            "not step to (w held at 0 by no sliding condition it could detect); from there "
            "until w kept one sign over a whole step it stepped across the switches under "
            "its error control alone, which is first-order there.",
            SlidingModeWarning,
            stacklevel=3,
        )
    n_logged = min(N_EVENTS, sum(counts[k] for k in EVENT_COUNTS))
    overshoot = settling = None
    if math.isfinite(target):
        distance = float(metrics[loop.D5_M_AC_DISTANCE])
        raw = float(metrics[loop.D5_M_AC_OVERSHOOT])
        overshoot = raw / abs(distance) * 100.0 if distance != 0 else 0.0
        last_out = float(metrics[loop.D5_M_AC_LAST_OUT])
        settling = None if last_out >= t_end else 0.0 if last_out < 0 else last_out
    return Dopri5Run(
        out=out,
        itae=float(metrics[loop.D5_M_ITAE]),
        iae=float(metrics[loop.D5_M_IAE]),
        ise=float(metrics[loop.D5_M_ISE]),
        max_abs_error=float(metrics[loop.D5_M_MAXABS]),
        max_w=float(metrics[loop.D5_M_MAXW]),
        a_c_hat_overshoot_percent=overshoot,
        a_c_hat_settling_time=settling,
        stats=counts,
        events=events[:n_logged].copy(),
        dwell=dwell,
        reversals=int(work[nx + loop.D5_W_REVERSALS]),
    )
