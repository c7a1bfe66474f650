"""The compiled closed loop: right-hand side and fixed-step RK4, numba, no Python objects.

State vector, shape (8,)::

    0 theta   position, rad                    4 rfd     pre-filter output rate r_f', rad/s
    1 w       velocity, rad/s                  5 xi      PID integral of e, rad·s
    2 z       LuGre bristle deflection, rad    6 obs0    w_hat (adaptive) or z (Friedland–Park)
    3 rf      pre-filtered reference, rad      7 obs1    a_c_hat (adaptive)

Parameter tuple ``p``, 27 floats (see ``P_*`` below). The integer codes select the
friction model, the compensator and the reference; ``prefilter`` is 0 or 1. Unused
states keep a zero derivative, so one kernel serves every combination.

Every function here has a pure-Python twin (``function.py_func``) that the tests compare
against the compiled version.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numba import njit

from frictionlab.errors import FrictionLabWarning

# Parameter layout.
P_J = 0
P_FC, P_FS, P_WS, P_FV, P_S0, P_S1 = 1, 2, 3, 4, 5, 6
P_KP, P_KI, P_KD = 7, 8, 9
P_C0, P_C1, P_C2, P_C3, P_CJ = 10, 11, 12, 13, 14
P_RA, P_RF, P_RO, P_RP = 15, 16, 17, 18
# Reciprocals, so that the stage's critical path holds one data-dependent division (z/h).
P_INV_J, P_INV_WS, P_INV_KD, P_INV_CJ, P_INV_CWS = 19, 20, 21, 22, 23
# LuGre's 1/h(w) table (frictionlab.friction.tables): intervals per unit |w|, count, 1/Fc.
P_TAB_SCALE, P_TAB_N, P_INV_FC = 24, 25, 26
N_PARAMS = 27
N_STATES = 8

STATE_NAMES = ("theta", "w", "z", "r_f", "r_f_dot", "pid_integral", "observer_0", "observer_1")

# Output columns of the decimated trace.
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
    "z",
)
N_OUT = len(OUT_COLUMNS)

# Fine-grid metrics accumulated by the kernel. M_AC_TARGET is an input: the value Fc/J the
# estimate a_c_hat is measured against (NaN: not measured); the kernel then writes the
# estimate's percent overshoot past it (M_AC_OVERSHOOT) and the last step index at which
# it lay outside the settling band (M_AC_LAST_OUT; -1: never), both on the step grid.
M_ITAE, M_IAE, M_ISE, M_MAXABS, M_MAXW = 0, 1, 2, 3, 4
M_AC_TARGET, M_AC_OVERSHOOT, M_AC_LAST_OUT = 5, 6, 7
N_METRICS = 8
AC_SETTLING_BAND = 0.02
"""Half-width of the settling band of ``a_c_hat``, relative to its initial distance."""
AC_START_TOLERANCE = 1e-12
"""An initial distance within this fraction of the target is rounding: the estimate starts
on its target (the rule of :func:`frictionlab.sim.metrics.initial_distance`). A literal,
not an import: numba freezes globals into the cached kernel, and its cache is invalidated
by this file only (``tests/sim/test_start_on_target.py`` checks that the two agree)."""

STATUS_OK = 0
STATUS_NONFINITE = 1


class NumbaCacheWarning(FrictionLabWarning):
    """numba has nowhere to write its cache: the kernel is compiled on every run."""


def _probe() -> int:  # pragma: no cover - compiled only to find numba's cache locator
    return 0


def _cache_available() -> bool:
    """Whether numba finds a writable cache folder for this module.

    numba looks in ``NUMBA_CACHE_DIR``, the package's ``__pycache__`` and the user's cache
    folder; with none writable, ``njit(cache=True)`` raises at decoration time ("no
    locator available"), which would make the whole package unimportable.
    """
    try:
        njit(cache=True)(_probe)
    except RuntimeError as exc:
        if "no locator available" not in str(exc):
            raise
        return False
    return True


_CACHE = _cache_available()
_CACHE_NOTED = False


def note_uncached() -> None:
    """Warn once per process (:class:`NumbaCacheWarning`) when the kernel has no disk cache.

    Called by the simulating functions, not at import: commands that need no kernel
    need no cache and say nothing.
    """
    global _CACHE_NOTED
    if _CACHE or _CACHE_NOTED:
        return
    _CACHE_NOTED = True
    warnings.warn(
        "numba has no writable cache folder (NUMBA_CACHE_DIR, the package's __pycache__, "
        "~/.cache): the kernel is compiled without a cache, about 10 s on every run; set "
        "NUMBA_CACHE_DIR to a writable folder to keep it",
        NumbaCacheWarning,
        stacklevel=3,
    )


# Fused multiply-add and reciprocal arithmetic only: no assumption about NaN or infinity,
# so the finiteness check of every step stays valid.
_FASTMATH = {"contract", "arcp"}


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def sgn(x: float) -> float:
    """Signum with ``sgn(0) = 0``."""
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return 0.0


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def _power(x: float, a: float) -> float:
    """``x ** a`` for ``x >= 0``, without a call to ``pow`` for the usual ``a`` = 0, 1, 2."""
    if a == 0.0:
        return 1.0
    if a == 1.0:
        return x
    if a == 2.0:
        return x * x
    return x**a


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def stribeck_torque(w: float, Fc: float, Fs: float, inv_ws: float) -> float:
    """``h(w) = Fc + (Fs - Fc) exp(-(w/ws)^2)`` of (76), N·m; takes ``1/ws``."""
    if Fs == Fc:
        return Fc
    v = w * inv_ws
    return Fc + (Fs - Fc) * math.exp(-v * v)


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def friction_torque(code: int, p: tuple, w: float, z: float, gtab) -> tuple[float, float]:
    """Plant friction ``(F, z')`` for model ``code`` at velocity ``w``, bristle state ``z``.

    LuGre reads ``1/h(w)`` from the table ``gtab`` (shape (n, 6), see
    :mod:`frictionlab.friction.tables`); beyond the table ``1/h = 1/Fc``.
    """
    Fc = p[P_FC]
    Fv = p[P_FV]
    if code == 0:  # Coulomb + viscous
        return Fc * sgn(w) + Fv * w, 0.0
    if code == 1:  # static map (77)
        h = stribeck_torque(w, Fc, p[P_FS], p[P_INV_WS])
        return h * sgn(w) + Fv * w, 0.0
    # LuGre (74)-(75)
    aw = abs(w)
    x = aw * p[P_TAB_SCALE]
    if x < p[P_TAB_N]:
        i = int(x)
        s = x - i
        s2 = s * s
        inv_h = (gtab[i, 0] + gtab[i, 1] * s) + s2 * (
            (gtab[i, 2] + gtab[i, 3] * s) + s2 * (gtab[i, 4] + gtab[i, 5] * s)
        )
    else:
        inv_h = p[P_INV_FC]
    s0 = p[P_S0]
    zdot = w - s0 * aw * z * inv_h
    return s0 * z + p[P_S1] * zdot + Fv * w, zdot


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def compensator_torque(code: int, p: tuple, w: float, obs0: float, obs1: float) -> float:
    """Compensation torque ``F_hat`` (N·m) at measured velocity ``w``."""
    if code == 0:
        return 0.0
    if code == 1:  # fixed static model
        h = stribeck_torque(w, p[P_C0], p[P_C1], p[P_INV_CWS])
        return h * sgn(w) + p[P_C3] * w
    if code == 2:  # adaptive observer, (3)
        return p[P_CJ] * obs1 * sgn(w)
    # Friedland-Park: a_c_hat = z - k|w|^mu, F_hat = J a_c_hat sgn(w)
    return p[P_CJ] * (obs0 - p[P_C0] * _power(abs(w), p[P_C1])) * sgn(w)


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH)
def coulomb_estimate(code: int, p: tuple, w: float, obs0: float, obs1: float) -> float:
    """The compensator's Coulomb coefficient ``a_c_hat``, rad/s² (fixed: ``Fc_hat/J``)."""
    if code == 0:
        return 0.0
    if code == 1:
        return p[P_C0] * p[P_INV_CJ]
    if code == 2:
        return obs1
    return obs0 - p[P_C0] * _power(abs(w), p[P_C1])


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def reference(code: int, p: tuple, t: float, t_mid: float, ts, rs) -> tuple[float, float]:
    """Reference ``(r, r')`` at stage time ``t``; jumps use the step midpoint ``t_mid``."""
    A = p[P_RA]
    if code == 0:  # square wave, high on the first half period
        phase = p[P_RF] * t_mid
        phase -= math.floor(phase)
        if phase < 0.5:
            return p[P_RO] + A, 0.0
        return p[P_RO] - A, 0.0
    if code == 1:  # step
        if t_mid >= p[P_RP]:
            return p[P_RO] + A, 0.0
        return p[P_RO], 0.0
    if code == 2:  # sine
        om = 2.0 * math.pi * p[P_RF]
        arg = om * t + p[P_RP]
        return p[P_RO] + A * math.sin(arg), A * om * math.cos(arg)
    # sampled, linear interpolation, held outside the span
    n = ts.shape[0]
    if t <= ts[0]:
        return rs[0], 0.0
    if t >= ts[n - 1]:
        return rs[n - 1], 0.0
    i = np.searchsorted(ts, t, side="right") - 1
    slope = (rs[i + 1] - rs[i]) / (ts[i + 1] - ts[i])
    return rs[i] + slope * (t - ts[i]), slope


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def evaluate(x, t, t_mid, p, fcode, ccode, rcode, prefilter, ts, rs, gtab):
    """Closed-loop derivatives and signals at state ``x`` and time ``t``.

    Returns
    -------
    tuple
        ``(dx, r, rf, F, F_hat, u)`` with ``dx`` the 8 derivatives.
    """
    theta, w, z, rf, rfd, xi, obs0, obs1 = x
    r, r_dot = reference(rcode, p, t, t_mid, ts, rs)
    Kp, Ki, Kd = p[P_KP], p[P_KI], p[P_KD]
    if prefilter == 1:
        # (73): Kd rf'' + Kp rf' + Ki rf = Ki r
        drf = rfd
        drfd = (Ki * (r - rf) - Kp * rfd) * p[P_INV_KD]
    else:
        rf = r
        rfd = r_dot
        drf = 0.0
        drfd = 0.0
    e = rf - theta
    F, dz = friction_torque(fcode, p, w, z, gtab)
    F_hat = compensator_torque(ccode, p, w, obs0, obs1)
    u = Kp * e + Ki * xi + Kd * (rfd - w) + F_hat
    dobs0 = 0.0
    dobs1 = 0.0
    if ccode == 2:
        # (2) and (12), with the observer's own inertia
        s = sgn(w)
        ew = w - obs0
        dobs0 = -obs1 * s + p[P_C0] * ew + u * p[P_INV_CJ]
        dobs1 = -p[P_C1] * ew * s
    elif ccode == 3:
        # Friedland-Park: z' = g'(w) (u/J - a_c_hat sgn(w)), g = k|w|^mu
        s = sgn(w)
        k = p[P_C0]
        mu = p[P_C1]
        aw = abs(w)
        a_hat = obs0 - k * _power(aw, mu)
        dobs0 = k * mu * _power(aw, mu - 1.0) * s * (u * p[P_INV_CJ] - a_hat * s)
    dx = (w, (u - F) * p[P_INV_J], dz, drf, drfd, e, dobs0, dobs1)
    return dx, r, rf, F, F_hat, u


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH, inline="always")
def _axpy(x, k, h):
    return (
        x[0] + h * k[0],
        x[1] + h * k[1],
        x[2] + h * k[2],
        x[3] + h * k[3],
        x[4] + h * k[4],
        x[5] + h * k[5],
        x[6] + h * k[6],
        x[7] + h * k[7],
    )


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH)
def rk4_step(x, t, dt, p, fcode, ccode, rcode, prefilter, ts, rs, gtab):
    """One classical RK4 step of the closed loop from ``t`` to ``t + dt``."""
    tm = t + 0.5 * dt
    k1 = evaluate(x, t, tm, p, fcode, ccode, rcode, prefilter, ts, rs, gtab)[0]
    x2 = _axpy(x, k1, 0.5 * dt)
    k2 = evaluate(x2, tm, tm, p, fcode, ccode, rcode, prefilter, ts, rs, gtab)[0]
    x3 = _axpy(x, k2, 0.5 * dt)
    k3 = evaluate(x3, tm, tm, p, fcode, ccode, rcode, prefilter, ts, rs, gtab)[0]
    x4 = _axpy(x, k3, dt)
    k4 = evaluate(x4, t + dt, tm, p, fcode, ccode, rcode, prefilter, ts, rs, gtab)[0]
    h6 = dt / 6.0
    return (
        x[0] + h6 * (k1[0] + 2.0 * (k2[0] + k3[0]) + k4[0]),
        x[1] + h6 * (k1[1] + 2.0 * (k2[1] + k3[1]) + k4[1]),
        x[2] + h6 * (k1[2] + 2.0 * (k2[2] + k3[2]) + k4[2]),
        x[3] + h6 * (k1[3] + 2.0 * (k2[3] + k3[3]) + k4[3]),
        x[4] + h6 * (k1[4] + 2.0 * (k2[4] + k3[4]) + k4[4]),
        x[5] + h6 * (k1[5] + 2.0 * (k2[5] + k3[5]) + k4[5]),
        x[6] + h6 * (k1[6] + 2.0 * (k2[6] + k3[6]) + k4[6]),
        x[7] + h6 * (k1[7] + 2.0 * (k2[7] + k3[7]) + k4[7]),
    )


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH)
def _record(out, row, x, t, t_mid, p, fcode, ccode, rcode, prefilter, ts, rs, gtab):
    """Write the signals at time ``t`` into ``out[row]``; jumps use the step midpoint ``t_mid``."""
    _, r, rf, F, F_hat, u = evaluate(x, t, t_mid, p, fcode, ccode, rcode, prefilter, ts, rs, gtab)
    out[row, 0] = t
    out[row, 1] = r
    out[row, 2] = rf
    out[row, 3] = x[0]
    out[row, 4] = x[1]
    out[row, 5] = x[6] if ccode == 2 else np.nan
    out[row, 6] = coulomb_estimate(ccode, p, x[1], x[6], x[7])
    out[row, 7] = F
    out[row, 8] = F_hat
    out[row, 9] = u
    out[row, 10] = rf - x[0]
    out[row, 11] = x[2]


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH)
def _tracking_error(x, t, t_mid, p, rcode, prefilter, ts, rs):
    """``e = r_f - theta`` at ``t``; without pre-filter, ``r`` held over the step at ``t_mid``."""
    if prefilter == 1:
        return x[3] - x[0]
    return reference(rcode, p, t, t_mid, ts, rs)[0] - x[0]


def trace_rows(n_steps: int, decimation: int) -> int:
    """Rows of the trace: ``t = 0``, every ``decimation``-th step, and always ``t_end``."""
    return n_steps // decimation + 1 + (1 if n_steps % decimation else 0)


@njit(cache=_CACHE, error_model="numpy", fastmath=_FASTMATH)
def simulate_kernel(
    x0,
    p,
    fcode,
    ccode,
    rcode,
    prefilter,
    ts,
    rs,
    gtab,
    dt,
    n_steps,
    decimation,
    out,
    metrics,
    last_state,
):
    """Integrate ``n_steps`` RK4 steps from ``t = 0``; record every ``decimation``-th state.

    Internal: :func:`frictionlab.sim.engine.simulate` sizes ``out`` and checks the inputs;
    this function trusts them.

    Parameters
    ----------
    x0 : ndarray, shape (8,)
        Initial state.
    p : tuple of N_PARAMS float
        Parameters (layout ``P_*``).
    fcode, ccode, rcode, prefilter : int
        Friction-model, compensator and reference codes; pre-filter flag.
    ts, rs : ndarray, shape (m,)
        Samples of a sampled reference (unused otherwise).
    gtab : ndarray, shape (n, 6)
        LuGre's ``1/h`` table (:mod:`frictionlab.friction.tables`; unused otherwise).
    dt : float
        Step, s.
    n_steps : int
        Number of steps.
    decimation : int
        Steps between recorded samples; ``out`` has ``trace_rows(n_steps, decimation)``
        rows: ``t = 0``, every ``decimation``-th step, and the final state at ``t_end``.
    out : ndarray, shape (n_out, 12)
        Trace, written in place (columns ``OUT_COLUMNS``).
    metrics : ndarray, shape (N_METRICS,)
        ITAE, IAE, ISE (trapezoid on the step grid, each step with the reference held
        over it), max |e| and max |w|, written in place; on entry ``metrics[M_AC_TARGET]``
        is the target of ``a_c_hat`` (NaN: none), and the kernel writes its overshoot and
        last step outside the band (``M_AC_*``).
    last_state : ndarray, shape (8,)
        The last finite state, written in place.

    Returns
    -------
    (status, step) : tuple of int
        ``STATUS_OK`` and ``n_steps``, or ``STATUS_NONFINITE`` and the step whose result
        was not finite (``last_state`` then holds the state at its start).
    """
    x = (x0[0], x0[1], x0[2], x0[3], x0[4], x0[5], x0[6], x0[7])
    itae = 0.0
    iae = 0.0
    ise = 0.0
    half = 0.5 * dt
    e_start = _tracking_error(x, 0.0, half, p, rcode, prefilter, ts, rs)
    maxabs = abs(e_start)
    maxw = abs(x[1])
    # The estimate's step response towards the target, on the step grid.
    target = metrics[M_AC_TARGET]
    track = target == target  # not NaN
    a0 = coulomb_estimate(ccode, p, x[1], x[6], x[7])
    distance = target - a0
    if abs(distance) <= AC_START_TOLERANCE * abs(target):
        distance = 0.0  # starts on the target up to rounding (metrics.initial_distance)
    toward = 1.0 if distance > 0 else -1.0 if distance < 0 else 0.0
    band = AC_SETTLING_BAND * (abs(distance) if distance != 0 else abs(target))
    beyond = 0.0
    last_out = 0 if track and abs(a0 - target) > band else -1
    row = 0
    _record(out, row, x, 0.0, half, p, fcode, ccode, rcode, prefilter, ts, rs, gtab)
    status = STATUS_OK
    n_done = n_steps
    countdown = decimation
    for n in range(n_steps):
        t = n * dt
        x_new = rk4_step(x, t, dt, p, fcode, ccode, rcode, prefilter, ts, rs, gtab)
        total = x_new[0] + x_new[1] + x_new[2] + x_new[3] + x_new[4] + x_new[5] + x_new[6]
        total += x_new[7]
        if not math.isfinite(total):
            status = STATUS_NONFINITE
            n_done = n
            break
        x = x_new
        t_next = (n + 1) * dt
        # Trapezoid over this step with the reference it held (left limit at t_next).
        e_end = _tracking_error(x, t_next, t + half, p, rcode, prefilter, ts, rs)
        a0 = abs(e_start)
        a1 = abs(e_end)
        iae += half * (a0 + a1)
        itae += half * (t * a0 + t_next * a1)
        ise += half * (e_start * e_start + e_end * e_end)
        if a1 > maxabs:
            maxabs = a1
        if abs(x[1]) > maxw:
            maxw = abs(x[1])
        if track:
            a = coulomb_estimate(ccode, p, x[1], x[6], x[7])
            if (a - target) * toward > beyond:
                beyond = (a - target) * toward
            if abs(a - target) > band:
                last_out = n + 1
        # The next step starts with the reference it will hold; after the last step
        # there is none, and the samples at t_end keep the last step's reference.
        t_mid_next = t_next + half if n + 1 < n_steps else t_next - half
        e_start = _tracking_error(x, t_next, t_mid_next, p, rcode, prefilter, ts, rs)
        if abs(e_start) > maxabs:
            maxabs = abs(e_start)
        countdown -= 1
        if countdown == 0:
            countdown = decimation
            row += 1
            _record(out, row, x, t_next, t_mid_next, p, fcode, ccode, rcode, prefilter,
                    ts, rs, gtab)  # fmt: skip
    if status == STATUS_OK and n_steps % decimation != 0:
        # The final state, with the reference of the last step (no step follows it).
        row += 1
        t_end = n_steps * dt
        _record(out, row, x, t_end, t_end - half, p, fcode, ccode, rcode, prefilter, ts, rs,
                gtab)  # fmt: skip
    for i in range(N_STATES):
        last_state[i] = x[i]
    metrics[M_ITAE] = itae
    metrics[M_IAE] = iae
    metrics[M_ISE] = ise
    metrics[M_MAXABS] = maxabs
    metrics[M_MAXW] = maxw
    if track:
        metrics[M_AC_OVERSHOOT] = beyond / abs(distance) * 100.0 if distance != 0 else 0.0
        metrics[M_AC_LAST_OUT] = last_out
    return status, n_done
