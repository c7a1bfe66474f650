"""Assemble a scenario into the compiled kernel's numbers, run it, wrap the result."""

from __future__ import annotations

import math

import numpy as np

from frictionlab.errors import SimulationError
from frictionlab.friction.models import LuGre
from frictionlab.friction.tables import inverse_stribeck_table
from frictionlab.observers.compensators import AdaptiveObserver, FriedlandPark
from frictionlab.sim import kernel
from frictionlab.sim.result import SimulationResult
from frictionlab.sim.scenario import Scenario

__all__ = ["SimulationError", "kernel_inputs", "simulate"]


def kernel_inputs(scenario: Scenario) -> dict:
    """The kernel's arguments for ``scenario``: initial state, parameter tuple, codes.

    Returns
    -------
    dict
        Keys ``x0`` (ndarray, shape (8,)), ``p`` (tuple of ``kernel.N_PARAMS`` floats),
        ``fcode``, ``ccode``, ``rcode``, ``prefilter`` (int), ``ts``, ``rs``, ``gtab``
        (ndarray).
    """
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
    assert len(p) == kernel.N_PARAMS
    p = tuple(float(v) for v in p)
    obs0, obs1 = comp.initial_state()
    if isinstance(comp, FriedlandPark):
        # z(0) = a_c_hat(0) + g(w(0)), so that a_c_hat(0) is the requested value.
        obs0 += comp.k * abs(plant.w0) ** comp.mu
    z0 = getattr(scenario.friction, "z0", 0.0)
    # The pre-filter starts at rest at the plant's initial position, as a transfer
    # function block with zero initial state does for theta0 = 0.
    x0 = np.array([plant.theta0, plant.w0, z0, plant.theta0, 0.0, 0.0, obs0, obs1], dtype=float)
    ts, rs = scenario.reference.samples()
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
        "gtab": np.array(_lugre_table(scenario.friction)[0], dtype=np.float64, order="C"),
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
) -> SimulationResult:
    """Simulate one closed loop with fixed-step RK4.

    Parameters
    ----------
    scenario : Scenario
        The closed loop and its settings.
    dt, t_end, output_rate : float, optional
        Override the scenario's settings (s, s, Hz).

    Returns
    -------
    SimulationResult
        The decimated trace and the metrics (accumulated on the full step grid).

    Raises
    ------
    SimulationError
        The state became non-finite; the message names the time and the state.

    References
    ----------
    Paper eqs. (1)–(3), (12), (67)–(77); ``docs/architecture.md``.
    """
    scenario = scenario.with_settings(dt=dt, t_end=t_end, output_rate=output_rate)
    settings = scenario.settings
    inputs = kernel_inputs(scenario)
    n_steps = settings.n_steps
    decimation = settings.decimation
    out = np.empty((kernel.trace_rows(n_steps, decimation), kernel.N_OUT))
    metrics = np.zeros(kernel.N_METRICS)
    metrics[kernel.M_AC_TARGET] = _estimate_target(scenario)
    last_state = np.zeros(kernel.N_STATES)
    status, n_done = kernel.simulate_kernel(
        inputs["x0"], inputs["p"], inputs["fcode"], inputs["ccode"], inputs["rcode"],
        inputs["prefilter"], inputs["ts"], inputs["rs"], inputs["gtab"], settings.dt, n_steps,
        decimation,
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
