"""Compose a scenario's blocks into the compiled loop, run it in chunks, wrap the result."""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from collections.abc import Callable

import numpy as np

from frictionlab._block import RK4_STABILITY_MARGIN, capabilities
from frictionlab.errors import FrictionLabWarning, SimulationError
from frictionlab.sim import kernel
from frictionlab.sim._failures import nonfinite_error
from frictionlab.sim._inputs import LoopInputs, _inputs_of_checked, checked_scenario, loop_inputs
from frictionlab.sim._interrupts import interrupts_held
from frictionlab.sim._precompile import compile_apart
from frictionlab.sim._sampled import (
    H_NEXT,
    H_STATUS,
    H_W,
    STATUS_OBSERVE,
    STATUS_SAMPLE_LIMIT,
    attach_observer,
    observe_outside,
    observer_limit_error,
)
from frictionlab.sim.result import DwellHistogram, SimulationResult
from frictionlab.sim.scenario import Scenario

__all__ = [
    "LoopInputs",
    "ReferenceResolutionWarning",
    "SimulationError",
    "checked_scenario",
    "loop_inputs",
    "simulate",
]


class ReferenceResolutionWarning(FrictionLabWarning):
    """The trace is recorded too slowly to show the reference (the metrics are unaffected)."""


CHUNK_SECONDS = 0.1
"""Wall time a chunk of the compiled loop aims at: a Ctrl-C is answered after at most
about this long, and progress is reported this often."""
FIRST_CHUNK_STEPS = 256
"""Steps of the first chunk, which also loads (or compiles) the loop and is not
interrupted (:func:`~frictionlab.sim._interrupts.interrupts_held`)."""

ProgressCallback = Callable[[int, int], None]
"""``progress(steps_done, n_steps)``, called after every chunk of a run."""


def _run_chunks(module, inputs: LoopInputs, settings, out, acc, dwell, x, progress,
                observer=None):  # fmt: skip
    """Run the loop in chunks of about :data:`CHUNK_SECONDS`; ``(status, step)``.

    ``x`` holds the state between chunks (the loop reads it at a chunk's start and
    writes it at its end); ``acc`` carries everything else (a sampled loop's held values
    and observer state are in ``inputs.P``), so the chunks give the numbers of one call
    to the bit (``tests/sim/test_chunks.py``).
    """
    n_steps = settings.n_steps
    n = 0
    chunk = FIRST_CHUNK_STEPS
    if inputs.sampled is None:
        run, extra = module.run_rk4, ()
    else:
        times = inputs.sampled.times
        run, extra = module.run_sampled, (times.steps(settings.dt), times.per_observer)
    while n < n_steps:
        n_end = min(n + chunk, n_steps)
        args = (x, inputs.P, settings.dt, n, n_end, n_steps, *extra, settings.decimation, out,
                acc, dwell, x)  # fmt: skip
        start = time.perf_counter()
        if n == 0:
            with interrupts_held():  # numba's loading or compiling is not cut in half
                status, n_done = run(*args)
        else:
            status, n_done = run(*args)
        elapsed = time.perf_counter() - start
        if status == STATUS_OBSERVE:  # the observer outside the loop takes this instant
            observe_outside(inputs.sampled, observer)
            n = n_done
            continue
        if status != kernel.STATUS_OK:
            return status, n_done
        if n == 0:
            chunk = 1 << 14
        else:
            chunk = int(chunk * min(8.0, max(0.125, CHUNK_SECONDS / max(elapsed, 1e-6))))
            chunk = max(1024, chunk)
        n = n_end
        if progress is not None:
            progress(n, n_steps)
    return kernel.STATUS_OK, n_steps


def simulate(
    scenario: Scenario,
    *,
    dt: float | None = None,
    t_end: float | None = None,
    output_rate: float | None = None,
    integrator: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
    progress: ProgressCallback | None = None,
    observer: Callable | None = None,
) -> SimulationResult:
    """Simulate one closed loop with fixed-step RK4 or with dopri5.

    The scenario's blocks are composed into one compiled loop (:mod:`frictionlab.sim.
    _codegen`: one generated module per combination of block types, cached on disk),
    which runs in chunks of about 0.1 s: a Ctrl-C stops the run after the chunk it
    interrupts (as :class:`KeyboardInterrupt`), and ``progress`` hears of each chunk.

    Parameters
    ----------
    scenario : Scenario
        The closed loop and its settings.
    dt, t_end, output_rate : float, optional
        Override the scenario's settings (s, s, Hz).
    integrator : {"rk4", "dopri5"}, optional
        Override ``settings.integrator``: the paper's fixed-step RK4, or Dormand–Prince
        5(4) with step control and every switch located (``docs/architecture.md``, "The
        accurate integrator").
    rtol, atol : float, optional
        Override dopri5's tolerances.
    progress : callable, optional
        ``progress(steps_done, n_steps)``, called after each chunk (dopri5: simulated
        microseconds done of the run's).
    observer : callable, optional
        A sampled loop's discrete observer taken outside the loop:
        ``observer(z, w, u) -> F_hat`` steps the streaming observer's state array ``z``
        (float64, the layout of :mod:`frictionlab.observers._streaming_kernels`, its
        previous input already set to ``u``) in place at each observer instant, fed the
        measured velocity ``w`` and the held torque ``u``, and returns the compensation
        torque (N·m): the generated C observer through ctypes, for one
        (``docs/sampled-control.md``). Called from Python once per instant.

    Returns
    -------
    SimulationResult
        The decimated trace and the metrics (accumulated on the full step grid).

    Raises
    ------
    ParameterError
        A value out of range, however the scenario was built (:func:`checked_scenario`).
    SimulationError
        The state became non-finite; the message names the time and the state.

    Warns
    -----
    ReferenceResolutionWarning
        The trace rate is below two samples per period of a periodic reference, so the
        recorded ``r`` aliases (the metrics, taken on every step, are right).

    References
    ----------
    Paper eqs. (1)–(3), (12), (67)–(77); ``docs/architecture.md``.
    """
    # One validation of the whole scenario, with the overrides in it.
    scenario = checked_scenario(
        scenario, dt=dt, t_end=t_end, output_rate=output_rate, integrator=integrator,
        rtol=rtol, atol=atol,
    )  # fmt: skip
    settings = scenario.settings
    inputs = _inputs_of_checked(scenario)
    if observer is not None:
        attach_observer(scenario, inputs.sampled, observer)
    _warn_unresolved_trace(scenario)
    kernel.note_uncached()
    compile_apart(scenario)  # a new combination compiles in a child that Ctrl-C kills
    with interrupts_held():  # generating and importing the module is not cut in half
        module = kernel.compiled_loop(inputs.layout)
    if settings.integrator == "dopri5":
        return _simulate_dopri5(scenario, inputs, module, progress)
    n_steps = settings.n_steps
    columns = inputs.trace_columns
    out = np.empty((kernel.trace_rows(n_steps, settings.decimation), columns))
    acc = np.zeros(kernel.N_ACC)
    acc[kernel.M_AC_TARGET] = _estimate_target(scenario)
    dwell = np.zeros(kernel.DWELL_BINS)
    x = inputs.x0.copy()
    status, n_done = _run_chunks(module, inputs, settings, out, acc, dwell, x, progress,
                                 observer)  # fmt: skip
    if inputs.sampled is not None and status == STATUS_SAMPLE_LIMIT:
        w = inputs.sampled.P[0][H_W]  # the measured velocity refused
        raise observer_limit_error(scenario, inputs.sampled, n_done, w, settings.dt)
    if status != kernel.STATUS_OK:
        raise nonfinite_error(scenario, inputs.state_names, x, n_done)
    _check_integrals(scenario, acc[:3], out[:, 3])
    _check_rk4_limit(scenario, float(acc[kernel.M_MAXW]))
    dwell_times = DwellHistogram(counts=dwell.copy(), dt=settings.dt,
                                 reversals=int(acc[kernel.C_REVERSALS]),
                                 switch_crossings=int(acc[kernel.C_SWITCHES]))  # fmt: skip
    return SimulationResult.from_kernel(
        scenario, out, acc[: kernel.N_METRICS], inputs.friction_states, dwell_times,
        inputs.compensator_states,
    )  # fmt: skip


def _simulate_dopri5(
    scenario: Scenario, inputs: LoopInputs, module, progress: ProgressCallback | None
) -> SimulationResult:
    """:func:`simulate` with dopri5 (the template ``frictionlab/sim/loops/dopri5.py``)."""
    from frictionlab.sim import _dopri5

    settings = scenario.settings
    total = max(1, round(settings.t_end * 1e6))
    report = None
    if progress is not None:
        report = lambda t: progress(min(total, round(t * 1e6)), total)  # noqa: E731
    sampled = inputs.sampled
    try:
        run = _dopri5.integrate(
            module, inputs.x0, inputs.P, settings,
            n_columns=inputs.trace_columns,
            target=_estimate_target(scenario), name=scenario.name,
            state_names=inputs.state_names, on_chunk=report,
            run="run_dopri5" if sampled is None else "run_dopri5_sampled",
        )  # fmt: skip
    except SimulationError:
        if sampled is not None and sampled.P[0][H_STATUS] == STATUS_SAMPLE_LIMIT:
            t = sampled.P[0][H_NEXT] * sampled.times.controller
            raise observer_limit_error(scenario, sampled, round(t * 1e9), sampled.P[0][H_W],
                                       1e-9) from None  # fmt: skip
        raise
    _check_integrals(scenario, (run.itae, run.iae, run.ise), run.out[:, 3])
    fine = np.zeros(kernel.N_METRICS)
    fine[kernel.M_AC_TARGET] = math.nan  # the a_c_hat metrics are dopri5's, set below
    dwell = DwellHistogram(counts=run.dwell, dt=settings.dt, reversals=run.reversals,
                           switch_crossings=run.stats["switch"])  # fmt: skip
    result = SimulationResult.from_kernel(scenario, run.out, fine, inputs.friction_states,
                                          dwell, inputs.compensator_states)  # fmt: skip
    metrics = dataclasses.replace(
        result.metrics,
        itae=run.itae,
        iae=run.iae,
        rms_error=math.sqrt(run.ise / settings.t_end),
        max_abs_error=run.max_abs_error,
        a_c_hat_settling_time=run.a_c_hat_settling_time,
        a_c_hat_overshoot_percent=run.a_c_hat_overshoot_percent,
    )
    return dataclasses.replace(result, metrics=metrics)


def _check_integrals(scenario: Scenario, integrals, theta: np.ndarray) -> None:
    """Refuse a run whose ITAE, IAE or ISE overflowed (either integrator), naming them."""
    if bad := [name for name, v in zip(("ITAE", "IAE", "ISE"), integrals, strict=True)
               if not math.isfinite(v)]:  # fmt: skip
        raise SimulationError(
            f"scenario {scenario.name!r}: {', '.join(bad)} overflowed (the loop is unstable: "
            f"max |theta| reached {np.nanmax(np.abs(theta)):.3g} rad by "
            f"t = {scenario.settings.t_end:g} s)."
        )


def _warn_unresolved_trace(scenario: Scenario) -> None:
    frequency = getattr(scenario.reference, "frequency", None)
    rate = scenario.settings.trace_rate
    if frequency is not None and rate < 2.0 * frequency:
        warnings.warn(
            f"scenario {scenario.name!r}: the trace at {rate:.6g} Hz has fewer than two samples "
            f"per period of the {frequency:g} Hz reference, so the recorded r aliases (the "
            f"metrics use every step); raise output_rate above {2.0 * frequency:.6g} Hz to see it",
            ReferenceResolutionWarning,
            stacklevel=3,
        )


def _estimate_target(scenario: Scenario) -> float:
    """Fc/J, the value an adapting compensator's a_c_hat approaches; NaN for others:
    decided before the run from its declaration (``Capabilities.adapts_coulomb``)."""
    target = scenario.coulomb_target
    compensator = scenario.compensator
    adapts = capabilities(compensator).adapts_coulomb and compensator.kernel.has("estimate")
    if adapts and target > 0:
        return target
    return math.nan


def _check_rk4_limit(scenario: Scenario, max_speed: float) -> None:
    """Refuse a run beyond the friction block's declared ``rk4_step_limit(max_speed)``:
    ``(dt_max, what)``, the largest stable RK4 step at the peak ``|w|`` and what limits it."""
    limit = getattr(scenario.friction, "rk4_step_limit", None)
    if not callable(limit):
        return
    dt = scenario.settings.dt
    dt_max, what = limit(max_speed)
    if dt > dt_max:
        raise SimulationError(
            f"scenario {scenario.name!r}: at the peak speed |w| = {max_speed:.4g} rad/s "
            f"{what} times dt = {dt:g} s is {dt / dt_max * RK4_STABILITY_MARGIN:.3g}, "
            f"beyond RK4's stability limit ({RK4_STABILITY_MARGIN}); the result would be "
            f"wrong. Use dt <= {dt_max:.3g} s."
        )
