"""Per-sample kernels of the discrete-time streaming observers (numba, floats and arrays only).

Each observer has a pure per-interval update over floats and tuples
(:func:`multi_parameter_update`, :func:`friedland_park_update`), a ``*_step`` that takes
one sample into a state array and returns the friction estimate there, and a ``*_run``
loop over whole arrays that keeps the state in registers and calls the same update. A
sampled closed-loop kernel (issue 8) calls the update or the step directly. See
``docs/multi-parameter-observer.md`` for the scheme.

The scheme is the implicit midpoint rule (equal to the trapezoidal rule for the
observer's equations, which are linear in the observer's state) over each sample
interval ``[t_{k-1}, t_k]``, with the measured velocity and input taken at the interval's
midpoint, ``w_m = (w_{k-1} + w_k)/2``, ``u_m = (u_{k-1} + u_k)/2``, and the regressor
``phi(w_m)`` held over the interval. The linear solve is closed form (rank one).

No ``fastmath``: every operation is rounded as written, so a step called from Python and
the same step inlined in a loop give bit-for-bit the same numbers.

The multi-parameter observer always carries the five regressor slots of
``REGRESSOR_TERMS`` (coulomb, coulomb_positive, coulomb_negative, viscous, offset); a
term that is not estimated has gain 0 and estimate 0, so it contributes exact zeros and
the loop has no branch per term.

State layouts (float64 arrays):

* multi-parameter, shape (9,): ``[w_prev, u_prev, started, w_hat, theta_0..theta_4]``
  with ``theta_i`` the parameters divided by ``J`` (acceleration units), ``started`` 0 or 1;
* Friedland–Park, shape (4,): ``[w_prev, u_prev, started, a_c_hat]``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from frictionlab.observers.regressor import regressor_friction, regressors

__all__ = [
    "N_MULTI_STATE",
    "N_SLOTS",
    "S_A_C_HAT",
    "S_STARTED",
    "S_THETA",
    "S_U_PREV",
    "S_W_HAT",
    "S_W_PREV",
    "friedland_park_run",
    "friedland_park_step",
    "friedland_park_update",
    "multi_parameter_run",
    "multi_parameter_step",
    "multi_parameter_update",
]

S_W_PREV, S_U_PREV, S_STARTED = 0, 1, 2
"""Indices in a state array: the previous sample's w and u, and the started flag."""
S_W_HAT = 3
"""Multi-parameter: index of w_hat."""
S_A_C_HAT = 3
"""Friedland–Park: index of a_c_hat."""
S_THETA = 4
"""Multi-parameter: index of the first of the five parameter slots."""
N_SLOTS = 5
N_MULTI_STATE = S_THETA + N_SLOTS

_OPTIONS = {"cache": True, "error_model": "numpy"}
_INLINE = {**_OPTIONS, "inline": "always"}


# The regressor is defined once, as plain block functions (frictionlab.observers.regressor),
# and compiled here; the closed-loop block hands the same functions to the engine.
_regressors = njit(**_INLINE)(regressors)
_regressor_friction = njit(**_INLINE)(regressor_friction)


@njit(**_INLINE)
def multi_parameter_update(w_hat, th, g, K, inv_J, Ts, w_m, u_m):
    """Advance the multi-parameter observer over one sample interval.

    Implicit midpoint rule for ``w_hat' = -phi'theta + K (w - w_hat) + u/J``,
    ``theta' = -Gamma phi (w - w_hat)`` with ``w = w_m``, ``u = u_m``, ``phi = phi(w_m)``
    held, ``h = Ts/2``. With ``e_m = w_m - (w_hat_old + w_hat_new)/2`` the equations
    reduce to the scalar ``e_m (1 + h K + h² phi'Gamma phi) = w_m - w_hat_old
    - h (u_m/J - phi'theta_old)`` (the rank-one structure of the solve); then
    ``theta_new = theta_old - Ts Gamma phi e_m`` and ``w_hat_new = 2 (w_m - e_m) - w_hat_old``.

    Parameters
    ----------
    w_hat : float
        Velocity estimate at the interval's start, rad/s or m/s.
    th, g : tuple of 5 floats
        Parameter estimates (force / J) and gains, slots in ``REGRESSOR_TERMS`` order.
    K, inv_J, Ts : float
        Observer gain 1/s, 1/J, sample time s.
    w_m, u_m : float
        Velocity and input at the interval's midpoint.

    Returns
    -------
    w_hat, th : float, tuple of 5 floats
        At the interval's end.
    hhs : float
        ``(Ts/2)² phi'Gamma phi``, for the limit ``<= 1`` (``phi'Gamma phi Ts² <= 4``).
    """
    sg, pos, neg = _regressors(w_m)
    h = 0.5 * Ts
    phi_theta = _regressor_friction(th, sg, pos, neg, w_m)
    s = (g[0] * (sg * sg) + g[1] * pos) + (g[2] * (neg * neg) + g[3] * (w_m * w_m)) + g[4]
    hhs = h * h * s
    # The reciprocal depends on the inputs only, so it leaves the loop-carried chain
    # (w_hat, theta) -> e_m -> (w_hat, theta) free of a division; likewise the terms of
    # the numerator that do not hold the state are summed first.
    r = 1.0 / (1.0 + h * K + hhs)
    e_m = ((w_m - h * (u_m * inv_J)) - w_hat + h * phi_theta) * r
    c = Ts * e_m
    th = (
        th[0] - c * (g[0] * sg),
        th[1] - c * (g[1] * pos),
        th[2] - c * (g[2] * neg),
        th[3] - c * (g[3] * w_m),
        th[4] - c * g[4],
    )
    return 2.0 * (w_m - e_m) - w_hat, th, hhs


@njit(**_INLINE)
def multi_parameter_force(th, J, w):
    """Friction estimate ``F_hat = J phi(w)'theta``, N·m or N."""
    sg, pos, neg = _regressors(w)
    return J * _regressor_friction(th, sg, pos, neg, w)


@njit(**_INLINE)
def _multi_sample(started, w_prev, u_prev, w_hat, th, g, K, inv_J, Ts, w, u):
    """One sample: the first only records ``(w, u)`` (the observer state is its initial
    value at that sample's time); later ones advance over the interval from the last."""
    if started:
        w_hat, th, _ = multi_parameter_update(
            w_hat, th, g, K, inv_J, Ts, 0.5 * (w_prev + w), 0.5 * (u_prev + u)
        )
    return w_hat, th


@njit(**_OPTIONS)
def multi_parameter_step(state, gamma, K, J, inv_J, Ts, w, u):
    """Take one sample ``(w, u)`` into ``state`` (9,); returns ``F_hat`` at it, N·m or N.

    ``gamma`` (5,) holds the gains in slot order (0 for a term not estimated).
    """
    th = (state[4], state[5], state[6], state[7], state[8])
    g = (gamma[0], gamma[1], gamma[2], gamma[3], gamma[4])
    w_hat, th = _multi_sample(
        state[S_STARTED] != 0.0, state[S_W_PREV], state[S_U_PREV], state[S_W_HAT], th, g,
        K, inv_J, Ts, w, u,
    )  # fmt: skip
    state[S_W_PREV] = w
    state[S_U_PREV] = u
    state[S_STARTED] = 1.0
    state[S_W_HAT] = w_hat
    for i in range(N_SLOTS):
        state[S_THETA + i] = th[i]
    return multi_parameter_force(th, J, w)


@njit(**_INLINE)
def _sample_ok(w, u, speed_limit):
    # NaN fails every comparison, so this also refuses NaN.
    aw = abs(w)
    return aw <= speed_limit and aw < np.inf and abs(u) < np.inf


@njit(**_OPTIONS)
def multi_parameter_run(state, gamma, K, J, inv_J, Ts, speed_limit, slots, w, u, F, w_hat, theta):
    """Run :func:`multi_parameter_step`'s arithmetic over ``w, u`` (n,).

    Fills ``F``, ``w_hat`` (n,) and ``theta`` (len(slots), n) with ``J theta[slot]`` (force
    units). Returns -1, or the index of the first sample that is not finite or whose
    ``|w|`` exceeds ``speed_limit`` (stopping there, ``state`` then undefined).
    """
    started = state[S_STARTED] != 0.0
    w_prev, u_prev, wh = state[S_W_PREV], state[S_U_PREV], state[S_W_HAT]
    th = (state[4], state[5], state[6], state[7], state[8])
    g = (gamma[0], gamma[1], gamma[2], gamma[3], gamma[4])
    m = slots.shape[0]
    for k in range(w.shape[0]):
        wk, uk = w[k], u[k]
        if not _sample_ok(wk, uk, speed_limit):
            return k
        wh, th = _multi_sample(started, w_prev, u_prev, wh, th, g, K, inv_J, Ts, wk, uk)
        started = True
        w_prev, u_prev = wk, uk
        F[k] = multi_parameter_force(th, J, wk)
        w_hat[k] = wh
        for i in range(m):
            theta[i, k] = J * th[slots[i]]
    if w.shape[0] > 0:
        state[S_W_PREV], state[S_U_PREV], state[S_STARTED], state[S_W_HAT] = w_prev, u_prev, 1.0, wh
        for i in range(N_SLOTS):
            state[S_THETA + i] = th[i]
    return -1


@njit(**_INLINE)
def _fp_g(k, mu, a):
    """``g = k a^mu`` and ``G = k mu a^(mu-1)`` for ``a = |w| >= 0`` (``mu >= 1``)."""
    if mu == 1.0:
        return k * a, k
    return k * a**mu, k * mu * a ** (mu - 1.0)


@njit(**_INLINE)
def friedland_park_update(a_c_hat, k, mu, inv_J, Ts, w_prev, w, u_m):
    """Advance Friedland–Park's ``a_c_hat`` from sample ``w_prev`` to sample ``w``.

    ``a_c_hat = z - g(w)``, ``z' = g'(w) (u/J - a_c_hat sgn(w)) = -G(w) z
    + g'(w) (u/J + g(w) sgn(w))`` with ``g = k|w|^mu``, ``g' = G sgn(w)``,
    ``G = k mu |w|^(mu-1)`` (0 at ``w = 0``). Implicit midpoint in ``z`` with
    ``w_m = (w_prev + w)/2`` and ``u_m`` held, ``h = Ts/2``; ``z`` is rebuilt from
    ``a_c_hat`` and ``w_prev``, and ``a_c_hat = z - g(w)`` taken at the new sample.

    Returns
    -------
    a_c_hat : float
        At sample ``w``, rad/s² or m/s².
    hG : float
        ``(Ts/2) G(w_m)``, for the limit ``<= 1`` (``G Ts <= 2``).
    """
    h = 0.5 * Ts
    w_m = 0.5 * (w_prev + w)
    g_prev, _ = _fp_g(k, mu, abs(w_prev))
    g_m, G_m = _fp_g(k, mu, abs(w_m))
    if w_m > 0.0:
        sg = 1.0
    elif w_m < 0.0:
        sg = -1.0
    else:
        sg = 0.0
        G_m = 0.0
    hG = h * G_m
    z = a_c_hat + g_prev
    z = (z * (1.0 - hG) + Ts * G_m * sg * (u_m * inv_J + g_m * sg)) * (1.0 / (1.0 + hG))
    g_new, _ = _fp_g(k, mu, abs(w))
    return z - g_new, hG


@njit(**_INLINE)
def _fp_force(a_c_hat, J, w):
    if w > 0.0:
        return J * a_c_hat
    if w < 0.0:
        return -(J * a_c_hat)
    return 0.0


@njit(**_OPTIONS)
def friedland_park_step(state, k, mu, J, inv_J, Ts, w, u):
    """Take one sample ``(w, u)`` into ``state`` (4,); returns ``F_hat = J a_c_hat sgn(w)``."""
    a = state[S_A_C_HAT]
    if state[S_STARTED] != 0.0:
        a, _ = friedland_park_update(
            a, k, mu, inv_J, Ts, state[S_W_PREV], w, 0.5 * (state[S_U_PREV] + u)
        )
    state[S_W_PREV], state[S_U_PREV], state[S_STARTED], state[S_A_C_HAT] = w, u, 1.0, a
    return _fp_force(a, J, w)


@njit(**_OPTIONS)
def friedland_park_run(state, k, mu, J, inv_J, Ts, speed_limit, w, u, F, coulomb):
    """Run :func:`friedland_park_step`'s arithmetic over ``w, u`` (n,); fill ``F`` and
    ``coulomb`` (``J a_c_hat``), (n,). Returns -1 or the index of the first refused sample."""
    started = state[S_STARTED] != 0.0
    w_prev, u_prev, a = state[S_W_PREV], state[S_U_PREV], state[S_A_C_HAT]
    for i in range(w.shape[0]):
        wi, ui = w[i], u[i]
        if not _sample_ok(wi, ui, speed_limit):
            return i
        if started:
            a, _ = friedland_park_update(a, k, mu, inv_J, Ts, w_prev, wi, 0.5 * (u_prev + ui))
        started = True
        w_prev, u_prev = wi, ui
        F[i] = _fp_force(a, J, wi)
        coulomb[i] = J * a
    if w.shape[0] > 0:
        state[S_W_PREV], state[S_U_PREV], state[S_STARTED], state[S_A_C_HAT] = (
            w_prev,
            u_prev,
            1.0,
            a,
        )
    return -1
