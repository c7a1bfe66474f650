"""Compose a scenario's blocks into the compiled loop, run it in chunks, wrap the result."""

from __future__ import annotations

import dataclasses
import math
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from frictionlab._block import RK4_STABILITY_MARGIN, capabilities, loop_parameter_name
from frictionlab._params import ParameterError, bounded_repr
from frictionlab.errors import FrictionLabWarning, SimulationError
from frictionlab.sim import kernel
from frictionlab.sim._codegen import LoopLayout
from frictionlab.sim._failures import nonfinite_error
from frictionlab.sim._interrupts import interrupts_held
from frictionlab.sim._precompile import compile_apart
from frictionlab.sim._switches import switch_counts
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


def checked_scenario(scenario: object, **settings: float | None) -> Scenario:
    """Validate ``scenario`` again, whole, at the door into the loop; return the checked copy.

    Every parameter object validates itself where it is built, but pydantic's
    ``model_copy(update=...)`` (or assigning through ``object.__setattr__``) bypasses that.
    This re-validates the dumped tree (0.6 ms for a paper scenario, 70 ms with a
    100,000-point sampled reference, on the 2-core development machine), so no
    unvalidated number reaches the compiled loop, whoever built the scenario.
    ``settings`` (``dt=…``; ``None`` values ignored) replace the scenario's before that
    one validation, as :meth:`Scenario.with_settings` would, and their errors read as its.

    Raises
    ------
    ParameterError
        ``scenario`` is not a :class:`Scenario`, or a value is out of its range; the
        message names the path (``plant.J``) and the allowed range.
    """
    if not isinstance(scenario, Scenario):
        raise ParameterError(
            f"simulate needs a frictionlab Scenario, not {type(scenario).__name__} "
            f"({bounded_repr(scenario)}); build one with Scenario(...) or Scenario.from_dict"
        )
    name = scenario.__dict__.get("name", "?")
    changes = {k: v for k, v in settings.items() if v is not None}
    source = name if changes else f"scenario {bounded_repr(name)}"
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # pydantic warns while dumping a wrong type
            data = scenario.model_dump(warnings=False)
        if changes:
            data["settings"].update(changes)
        return Scenario.from_dict(data, source=source)
    except ParameterError:
        raise
    except (TypeError, ValueError, AttributeError) as exc:  # a field holds a foreign object
        raise ParameterError(
            f"scenario {bounded_repr(name)}: cannot be validated: {bounded_repr(str(exc), 300)}"
        ) from None


@dataclass(frozen=True)
class LoopInputs:
    """What the compiled loop of one scenario needs (:func:`loop_inputs`).

    Attributes
    ----------
    layout : LoopLayout
        The combination of block functions and state counts (one compiled module each).
    P : tuple
        ``(plant, friction, friction arrays, controller, compensator, compensator arrays,
        reference, reference arrays)``, tuples of floats or of float64 arrays.
    x0 : ndarray
        The initial state: ``theta, w``, then the friction, controller and compensator
        states.
    state_names : tuple of str
        A name per state (``theta``, ``w``, ``friction.z``, ``controller.r_f``, ...).
    friction_states : tuple of State
        The friction model's states, recorded in the trace after the fixed columns.
    compensator_states : tuple of State
        The compensator's states, recorded after the friction model's
        (:func:`frictionlab.sim.series.compensator_column` names their columns).

    References
    ----------
    ``docs/blocks.md``.
    """

    layout: LoopLayout
    P: tuple
    x0: np.ndarray
    state_names: tuple
    friction_states: tuple
    compensator_states: tuple = ()

    @property
    def trace_columns(self) -> int:
        """Columns of the trace array the loop fills."""
        return kernel.N_OUT + len(self.friction_states) + len(self.compensator_states)


def _functions(block: str, kernel_ref, owner: object) -> tuple:
    """``((role, function), ...)`` of a block, sorted by role."""
    try:
        return tuple(sorted((role, kernel_ref.function(role)) for role in kernel_ref.functions))
    except (ImportError, AttributeError) as exc:
        raise ParameterError(
            f"{block} {type(owner).__name__}: its kernel {kernel_ref} cannot be found ({exc})"
        ) from None


def _floats(scenario: Scenario, block: str, owner: object, values: tuple) -> tuple:
    """``values`` as a plain tuple of floats, each finite; a named tuple's fields name
    the one that is not (``1/friction.ws`` for the field ``inv_ws``)."""
    names = getattr(values, "_fields", ())
    numbers = tuple(float(v) for v in values)
    for i, value in enumerate(numbers):
        if not math.isfinite(value):
            if i < len(names):
                name = loop_parameter_name(names[i])
                what = f"1/{block}.{name[2:]}" if name.startswith("1/") else f"{block}.{name}"
            else:
                what = f"number {i} of {block} ({type(owner).__name__})"
            raise ParameterError(
                f"scenario {scenario.name!r}: the loop parameter {what} is {value} (a value "
                "too large or, for a reciprocal, too small to compute with in float64)"
            )
    return numbers


_NO_ARRAY = np.zeros(1)


def _arrays(scenario: Scenario, block: str, owner: object, arrays: tuple) -> tuple:
    # Fresh, writeable, C-contiguous float64 copies: numba types a read-only array
    # differently, and one more array type would mean one more compilation.
    out = tuple(np.array(a, dtype=np.float64, order="C") for a in arrays)
    if not all(np.isfinite(a).all() for a in out):
        raise ParameterError(
            f"scenario {scenario.name!r}: {block} ({type(owner).__name__}) has a table that "
            "is not finite (values too large or too small to compute with in float64)"
        )
    return out if out else (_NO_ARRAY,)


def loop_inputs(scenario: Scenario) -> LoopInputs:
    """The compiled loop's inputs for ``scenario``: layout, parameters, initial state.

    ``scenario`` is validated again first (:func:`checked_scenario`), and every number
    handed to the loop is checked to be finite (a reciprocal of a subnormal value
    overflows).

    Raises
    ------
    ParameterError
        A value out of range, or one whose derived loop parameter is not finite.

    References
    ----------
    ``docs/blocks.md``.
    """
    return _inputs_of_checked(checked_scenario(scenario))


def _inputs_of_checked(scenario: Scenario) -> LoopInputs:
    """:func:`loop_inputs` of a scenario :func:`checked_scenario` returned."""
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # overflow: refused in _floats
        return _loop_inputs(scenario)


_STATEFUL = ("friction", "controller", "compensator")


class _PlantParams(NamedTuple):
    J: float
    inv_J: float


def _loop_inputs(scenario: Scenario) -> LoopInputs:
    plant = scenario.plant
    blocks = {
        "friction": scenario.friction,
        "controller": scenario.controller.resolve(plant.J),
        "compensator": scenario.compensator,
        "reference": scenario.reference,
    }
    functions = {name: _functions(name, block.kernel, block) for name, block in blocks.items()}
    states = {name: tuple(blocks[name].block_states()) for name in _STATEFUL}
    raw = {
        name: block.block_params() if name == "reference" else block.block_params(plant)
        for name, block in blocks.items()
    }
    initial = {}
    for name in _STATEFUL:
        initial[name] = _floats(scenario, name, blocks[name], blocks[name].block_initial(plant))
        if len(initial[name]) != len(states[name]):
            raise ParameterError(
                f"{name} {type(blocks[name]).__name__}: block_initial gives "
                f"{len(initial[name])} values for {len(states[name])} states"
            )
    params = {
        name: _floats(scenario, name, block, raw[name])
        or (0.0,)  # numba needs a typed tuple; an unused 0 stands for "no numbers"
        for name, block in blocks.items()
    }
    arrays = {
        name: _arrays(scenario, name, blocks[name], blocks[name].block_arrays())
        for name in ("friction", "compensator", "reference")
    }
    layout = LoopLayout(
        friction=functions["friction"],
        controller=functions["controller"],
        compensator=functions["compensator"],
        reference=functions["reference"],
        n_friction=len(states["friction"]),
        n_controller=len(states["controller"]),
        n_compensator=len(states["compensator"]),
        constants=kernel.LOOP_CONSTANTS,
        names=tuple(
            (name, getattr(raw[name], "_fields", None),
             tuple(s.name for s in states.get(name, ())))
            for name in blocks
        ),
        **switch_counts(blocks, functions, raw, params, arrays, initial, plant.w0),
    )  # fmt: skip
    P = (
        _floats(scenario, "plant", plant, _PlantParams(plant.J, 1.0 / plant.J)),
        params["friction"],
        arrays["friction"],
        params["controller"],
        params["compensator"],
        arrays["compensator"],
        params["reference"],
        arrays["reference"],
    )
    x0 = np.array(
        [plant.theta0, plant.w0, *(v for name in _STATEFUL for v in initial[name])], dtype=float
    )
    names = ("theta", "w") + tuple(
        f"{block}.{state.name}" for block in _STATEFUL for state in states[block]
    )
    return LoopInputs(layout, P, x0, names, states["friction"], states["compensator"])


CHUNK_SECONDS = 0.1
"""Wall time a chunk of the compiled loop aims at: a Ctrl-C is answered after at most
about this long, and progress is reported this often."""
FIRST_CHUNK_STEPS = 256
"""Steps of the first chunk, which also loads (or compiles) the loop and is not
interrupted (:func:`~frictionlab.sim._interrupts.interrupts_held`)."""

ProgressCallback = Callable[[int, int], None]
"""``progress(steps_done, n_steps)``, called after every chunk of a run."""


def _run_chunks(module, inputs: LoopInputs, settings, out, acc, dwell, x, progress):
    """Run the loop in chunks of about :data:`CHUNK_SECONDS`; ``(status, step)``.

    ``x`` holds the state between chunks (the loop reads it at a chunk's start and
    writes it at its end); ``acc`` carries everything else, so the chunks give the numbers
    of one call to the bit (``tests/sim/test_chunks.py``).
    """
    n_steps = settings.n_steps
    n = 0
    chunk = FIRST_CHUNK_STEPS
    while n < n_steps:
        n_end = min(n + chunk, n_steps)
        args = (x, inputs.P, settings.dt, n, n_end, n_steps, settings.decimation, out, acc,
                dwell, x)  # fmt: skip
        start = time.perf_counter()
        if n == 0:
            with interrupts_held():  # numba's loading or compiling is not cut in half
                status, n_done = module.run_rk4(*args)
        else:
            status, n_done = module.run_rk4(*args)
        elapsed = time.perf_counter() - start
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
    status, n_done = _run_chunks(module, inputs, settings, out, acc, dwell, x, progress)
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
    run = _dopri5.integrate(
        module, inputs.x0, inputs.P, settings,
        n_columns=inputs.trace_columns,
        target=_estimate_target(scenario), name=scenario.name,
        state_names=inputs.state_names, on_chunk=report,
    )  # fmt: skip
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
