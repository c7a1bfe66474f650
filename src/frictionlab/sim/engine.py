"""Assemble a scenario into the compiled kernel's numbers, run it, wrap the result."""

from __future__ import annotations

import dataclasses
import math
import warnings

import numpy as np

from frictionlab._params import ParameterError, bounded_repr
from frictionlab.errors import FrictionLabWarning, SimulationError
from frictionlab.friction.models import LuGre
from frictionlab.friction.tables import inverse_stribeck_table
from frictionlab.observers.compensators import AdaptiveObserver, FriedlandPark
from frictionlab.sim import kernel
from frictionlab.sim._interrupts import interrupts_held
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import Scenario

__all__ = [
    "ReferenceResolutionWarning",
    "SimulationError",
    "checked_scenario",
    "kernel_inputs",
    "simulate",
]


class ReferenceResolutionWarning(FrictionLabWarning):
    """The trace is recorded too slowly to show the reference (the metrics are unaffected)."""


# What each entry of the kernel's parameter tuple is (kernel.P_*), for error messages.
_P_NAMES = (
    "plant.J", "friction.Fc", "friction.Fs", "friction.ws", "friction.Fv", "friction.sigma0",
    "friction.sigma1", "controller.Kp", "controller.Ki", "controller.Kd",
    "compensator (1st)", "compensator (2nd)", "compensator (3rd)", "compensator (4th)",
    "compensator.J", "reference.amplitude", "reference.frequency", "reference.offset",
    "reference (4th)", "1/plant.J", "1/friction.ws", "1/controller.Kd", "1/compensator.J",
    "1/compensator.friction.ws", "LuGre table scale", "LuGre table size", "1/friction.Fc",
)  # fmt: skip


def checked_scenario(scenario: object, **settings: float | None) -> Scenario:
    """Validate ``scenario`` again, whole, at the door into the kernel; return the checked copy.

    Every parameter object validates itself where it is built, but pydantic's
    ``model_copy(update=...)`` (or assigning through ``object.__setattr__``) bypasses that.
    This re-validates the dumped tree (0.6 ms for a paper scenario, 70 ms with a
    100,000-point sampled reference, on the 2-core development machine), so no
    unvalidated number reaches the compiled kernel, whoever built the scenario.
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


def kernel_inputs(scenario: Scenario) -> dict:
    """The kernel's arguments for ``scenario``: initial state, parameter tuple, codes.

    ``scenario`` is validated again first (:func:`checked_scenario`), and every number
    handed to the kernel is checked to be finite (a reciprocal of a subnormal value
    overflows).

    Raises
    ------
    ParameterError
        A value out of range, or one whose derived kernel parameter is not finite.

    Returns
    -------
    dict
        Keys ``x0`` (ndarray, shape (8,)), ``p`` (tuple of ``kernel.N_PARAMS`` floats),
        ``fcode``, ``ccode``, ``rcode``, ``prefilter`` (int), ``ts``, ``rs``, ``gtab``
        (ndarray).
    """
    return _inputs_of_checked(checked_scenario(scenario))


def _inputs_of_checked(scenario: Scenario) -> dict:
    """:func:`kernel_inputs` of a scenario :func:`checked_scenario` returned."""
    with np.errstate(all="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # overflow: refused just below
        return _kernel_inputs(scenario)


def _kernel_inputs(scenario: Scenario) -> dict:
    plant = scenario.plant
    J = plant.J
    pid = scenario.controller.resolve(J)
    comp = scenario.compensator
    Fc, Fs, ws, Fv, s0, s1 = scenario.friction.kernel_params()
    c0, c1, c2, c3, cJ = comp.kernel_params(J)
    rA, rF, rO, rP = scenario.reference.kernel_params()
    p = (
        J, Fc, Fs, ws, Fv, s0, s1,
        pid.Kp, pid.Ki, pid.Kd,
        c0, c1, c2, c3, cJ,
        rA, rF, rO, rP,
        1.0 / J, 1.0 / ws, 1.0 / pid.Kd if pid.Kd > 0 else 0.0, 1.0 / cJ,
        1.0 / c2 if c2 > 0 else 0.0,
        *_lugre_table_params(scenario.friction),
    )  # fmt: skip
    assert len(p) == kernel.N_PARAMS == len(_P_NAMES)
    p = tuple(float(v) for v in p)
    for name, value in zip(_P_NAMES, p, strict=True):
        if not math.isfinite(value):
            raise ParameterError(
                f"scenario {scenario.name!r}: the kernel parameter {name} is {value} (a value "
                "too large or, for a reciprocal, too small to compute with in float64)"
            )
    obs0, obs1 = comp.initial_state()
    if isinstance(comp, FriedlandPark):
        # z(0) = a_c_hat(0) + g(w(0)), so that a_c_hat(0) is the requested value.
        obs0 += comp.k * abs(plant.w0) ** comp.mu
    z0 = getattr(scenario.friction, "z0", 0.0)
    # The pre-filter starts at rest at the plant's initial position, as a transfer
    # function block with zero initial state does for theta0 = 0.
    x0 = np.array([plant.theta0, plant.w0, z0, plant.theta0, 0.0, 0.0, obs0, obs1], dtype=float)
    ts, rs = scenario.reference.samples()
    gtab = _lugre_table(scenario.friction)[0]
    if not (np.isfinite(x0).all() and np.isfinite(gtab).all()):
        raise ParameterError(
            f"scenario {scenario.name!r}: the initial state or LuGre's 1/h(w) table is not "
            "finite (values too large or too small to compute with in float64)"
        )
    return {
        "x0": x0,
        "p": p,
        "fcode": scenario.friction.kernel_code(),
        "ccode": comp.kernel_code(),
        "rcode": scenario.reference.kernel_code(),
        "prefilter": int(pid.prefilter),
        # Fresh, writeable, C-contiguous float64 copies: numba types a read-only array
        # differently, and one more array type would mean one more compilation of the
        # kernel (in every worker of a batch).
        "ts": np.array(ts, dtype=np.float64, order="C"),
        "rs": np.array(rs, dtype=np.float64, order="C"),
        "gtab": np.array(gtab, dtype=np.float64, order="C"),
    }


_NO_TABLE = (np.zeros((1, 6)), 0.0, 0)


def _lugre_table(friction) -> tuple[np.ndarray, float, int]:
    if isinstance(friction, LuGre):
        return inverse_stribeck_table(friction.Fc, friction.Fs)
    return _NO_TABLE


def _lugre_table_params(friction) -> tuple[float, float, float]:
    """``(P_TAB_SCALE, P_TAB_N, P_INV_FC)``: table units per rad/s, intervals, 1/Fc."""
    if not isinstance(friction, LuGre):
        return (0.0, 0.0, 0.0)
    _, per_unit_v, n = _lugre_table(friction)
    return (per_unit_v / friction.ws, float(n), 1.0 / friction.Fc)


def simulate(
    scenario: Scenario,
    *,
    dt: float | None = None,
    t_end: float | None = None,
    output_rate: float | None = None,
    integrator: str | None = None,
    rtol: float | None = None,
    atol: float | None = None,
) -> SimulationResult:
    """Simulate one closed loop with fixed-step RK4 or with dopri5.

    Parameters
    ----------
    scenario : Scenario
        The closed loop and its settings.
    dt, t_end, output_rate : float, optional
        Override the scenario's settings (s, s, Hz).
    integrator : {"rk4", "dopri5"}, optional
        Override ``settings.integrator``: the paper's fixed-step RK4, or Dormand–Prince
        5(4) with step control and located switching events (``docs/architecture.md``).
    rtol, atol : float, optional
        Override dopri5's tolerances.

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
    if settings.integrator == "dopri5":
        return _simulate_dopri5(scenario, inputs)
    n_steps = settings.n_steps
    decimation = settings.decimation
    out = np.empty((kernel.trace_rows(n_steps, decimation), kernel.N_OUT))
    metrics = np.zeros(kernel.N_METRICS)
    metrics[kernel.M_AC_TARGET] = _estimate_target(scenario)
    last_state = np.zeros(kernel.N_STATES)
    # numba's loading or compiling must not be cut in half; a compiled run cannot be
    # interrupted anyway (a Ctrl-C is raised as it returns).
    with interrupts_held():
        status, n_done = kernel.simulate_kernel(
            inputs["x0"], inputs["p"], inputs["fcode"], inputs["ccode"], inputs["rcode"],
            inputs["prefilter"], inputs["ts"], inputs["rs"], inputs["gtab"], settings.dt,
            n_steps, decimation,
            out, metrics, last_state,
        )  # fmt: skip
    if status != kernel.STATUS_OK:
        state = ", ".join(
            f"{n}={v:.6g}" for n, v in zip(kernel.STATE_NAMES, last_state, strict=True)
        )
        raise SimulationError(
            f"scenario {scenario.name!r}: the state became non-finite in the RK4 step from "
            f"t = {n_done * settings.dt:.9g} s (step {n_done} of {n_steps}, "
            f"dt = {settings.dt:g} s); state at the start of that step: {state}."
            + _step_hint(scenario)
        )
    bad = [name for name, v in zip(("ITAE", "IAE", "ISE"), metrics[:3], strict=True)
           if not np.isfinite(v)]  # fmt: skip
    if bad:
        raise SimulationError(
            f"scenario {scenario.name!r}: {', '.join(bad)} overflowed (the loop is unstable: "
            f"max |theta| reached {abs(out[:, 3]).max():.3g} rad by t = {settings.t_end:g} s)."
        )
    _check_bristle_stiffness(scenario, float(metrics[kernel.M_MAXW]))
    return SimulationResult.from_kernel(scenario, out, metrics)


def _simulate_dopri5(scenario: Scenario, inputs: dict) -> SimulationResult:
    """:func:`simulate` with dopri5 (``frictionlab/sim/loops/dopri5.py``)."""
    from frictionlab.sim import _dopri5, _dopri5_kernel

    settings = scenario.settings
    target = _estimate_target(scenario)
    with interrupts_held():
        loop = _dopri5_kernel.loop_module()
        P = tuple(inputs[k] for k in ("p", "fcode", "ccode", "rcode", "prefilter", "ts", "rs",
                                      "gtab"))  # fmt: skip
        run = _dopri5.integrate(
            loop, inputs["x0"], P, settings, n_columns=kernel.N_OUT, target=target,
            name=scenario.name, state_names=kernel.STATE_NAMES,
        )  # fmt: skip
    bad = [n for n, v in (("ITAE", run.itae), ("IAE", run.iae), ("ISE", run.ise))
           if not math.isfinite(v)]  # fmt: skip
    if bad:
        raise SimulationError(
            f"scenario {scenario.name!r}: {', '.join(bad)} overflowed (the loop is unstable: "
            f"max |theta| reached {np.nanmax(np.abs(run.out[:, 3])):.3g} rad by "
            f"t = {settings.t_end:g} s)."
        )
    fine = np.zeros(kernel.N_METRICS)
    fine[kernel.M_AC_TARGET] = math.nan  # the a_c_hat metrics are dopri5's, set below
    result = SimulationResult.from_kernel(scenario, run.out, fine)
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
    """Fc/J, the value the estimating compensators' a_c_hat approaches; NaN for others."""
    target = scenario.coulomb_target
    if isinstance(scenario.compensator, AdaptiveObserver | FriedlandPark) and target > 0:
        return target
    return math.nan


# RK4's stability interval on the negative real axis is (-2.785, 0); stay inside it with
# a margin. Below it RK4's amplification of a decaying mode is positive, so the bristle
# state cannot overshoot its bound Fs/sigma0.
BRISTLE_STIFFNESS_LIMIT = 2.5


def _step_hint(scenario: Scenario) -> str:
    """What to try after a blow-up."""
    if isinstance(scenario.friction, LuGre):
        return (
            " LuGre's bristle mode, of rate sigma0|w|/h(w), limits explicit RK4 to dt below "
            "about 2.5 h(w)/(sigma0 |w|) at the run's peak speed; the paper's LuGre cases "
            "need dt <= 1e-5 s at wn = 62.8 rad/s and 5e-6 s at 220. Otherwise the loop "
            "itself may be unstable."
        )
    return " The loop may be unstable, or dt too large for its fastest mode."


def _check_bristle_stiffness(scenario: Scenario, max_speed: float) -> None:
    """Refuse a LuGre run whose bristle mode ``sigma0 |w| / h(w)`` outran RK4's stability."""
    friction = scenario.friction
    if not isinstance(friction, LuGre):
        return
    dt = scenario.settings.dt
    rate = friction.sigma0 * max_speed / float(friction.stribeck_curve(max_speed))
    if rate * dt > BRISTLE_STIFFNESS_LIMIT:
        dt_max = BRISTLE_STIFFNESS_LIMIT / rate
        raise SimulationError(
            f"scenario {scenario.name!r}: at the peak speed |w| = {max_speed:.4g} rad/s the "
            f"LuGre bristle mode sigma0|w|/h(w) = {rate:.4g} 1/s times dt = {dt:g} s is "
            f"{rate * dt:.3g}, beyond RK4's stability limit ({BRISTLE_STIFFNESS_LIMIT}); the "
            f"result would be wrong. Use dt <= {dt_max:.3g} s."
        )
