"""Per-sample kernels of the discrete-time streaming observers (numba, floats and arrays only).

Each observer is one ``*_step`` function that advances a state array by one sample and
returns the friction estimate at that sample, plus a ``*_run`` loop over whole arrays
that calls the same function. Another kernel (the sampled closed loop of issue 8) can
call ``*_step`` directly. See ``docs/multi-parameter-observer.md`` for the scheme.

The scheme is the implicit midpoint rule (equal to the trapezoidal rule for the
observer's equations, which are linear in the state) over each sample interval
``[t_{k-1}, t_k]``, with the measured velocity and input taken at the interval's
midpoint, ``w_m = (w_{k-1} + w_k)/2``, ``u_m = (u_{k-1} + u_k)/2``, and the regressor
``phi(w_m)`` held over the interval. The linear solve is closed form (rank one).

No ``fastmath``: every operation is rounded as written, so the step called from Python
and the same step inlined in a loop give bit-for-bit the same numbers.

State layouts (float64 arrays):

* multi-parameter, shape (4 + m,): ``[w_prev, u_prev, started, w_hat, theta_1..theta_m]``
  with ``theta_i`` the parameters divided by ``J`` (acceleration units), ``started`` 0 or 1.
* Friedland–Park, shape (4,): ``[w_prev, u_prev, started, a_c_hat]``.
"""

from __future__ import annotations

import numpy as np
from numba import njit

__all__ = [
    "CODE_COULOMB",
    "CODE_COULOMB_NEGATIVE",
    "CODE_COULOMB_POSITIVE",
    "CODE_OFFSET",
    "CODE_VISCOUS",
    "S_STARTED",
    "S_U_PREV",
    "S_W_PREV",
    "S_X",
    "friedland_park_run",
    "friedland_park_step",
    "multi_parameter_run",
    "multi_parameter_step",
    "regressor",
]

CODE_COULOMB = 0
CODE_COULOMB_POSITIVE = 1
CODE_COULOMB_NEGATIVE = 2
CODE_VISCOUS = 3
CODE_OFFSET = 4

S_W_PREV, S_U_PREV, S_STARTED, S_X = 0, 1, 2, 3
"""Indices in a state array: previous sample's w and u, started flag, first observer state."""

_OPTIONS = {"cache": True, "error_model": "numpy"}


@njit(**_OPTIONS)
def regressor(code: int, w: float) -> float:
    """One regressor entry ``phi_i(w)``, dimensionless or in the velocity's unit.

    coulomb ``sgn(w)`` (``sgn(0) = 0``); coulomb_positive ``[w > 0]``; coulomb_negative
    ``-[w < 0]``; viscous ``w``; offset ``1``.
    """
    if code == CODE_COULOMB:
        if w > 0.0:
            return 1.0
        if w < 0.0:
            return -1.0
        return 0.0
    if code == CODE_COULOMB_POSITIVE:
        return 1.0 if w > 0.0 else 0.0
    if code == CODE_COULOMB_NEGATIVE:
        return -1.0 if w < 0.0 else 0.0
    if code == CODE_VISCOUS:
        return w
    return 1.0


@njit(**_OPTIONS)
def multi_parameter_update(state, codes, gamma, K, inv_J, Ts, w_m, u_m):
    """Advance ``w_hat`` and ``theta`` over one interval; returns ``h² phi'Gamma phi``.

    Implicit midpoint rule for ``w_hat' = -phi'theta + K (w - w_hat) + u/J``,
    ``theta' = -Gamma phi (w - w_hat)`` with ``w = w_m``, ``u = u_m``, ``phi = phi(w_m)``
    held; ``h = Ts/2``. With ``e_m = w_m - (w_hat_old + w_hat_new)/2`` the two equations
    reduce to the scalar ``e_m (1 + h K + h² phi'Gamma phi) = w_m - w_hat_old
    - h (u_m/J - phi'theta_old)`` (the rank-one structure of the solve), then
    ``theta_new = theta_old - Ts Gamma phi e_m`` and ``w_hat_new = 2 (w_m - e_m) - w_hat_old``.
    """
    h = 0.5 * Ts
    m = codes.shape[0]
    w_hat = state[S_X]
    phi_theta = 0.0
    s = 0.0
    for i in range(m):
        p = regressor(codes[i], w_m)
        phi_theta += p * state[S_X + 1 + i]
        s += gamma[i] * p * p
    hhs = h * h * s
    e_m = (w_m - w_hat - h * (u_m * inv_J - phi_theta)) / (1.0 + h * K + hhs)
    for i in range(m):
        p = regressor(codes[i], w_m)
        state[S_X + 1 + i] -= Ts * gamma[i] * p * e_m
    state[S_X] = 2.0 * (w_m - e_m) - w_hat
    return hhs


@njit(**_OPTIONS)
def multi_parameter_force(state, codes, J, w):
    """Friction estimate ``F_hat = J phi(w)'theta``, N·m or N."""
    f = 0.0
    for i in range(codes.shape[0]):
        f += regressor(codes[i], w) * state[S_X + 1 + i]
    return J * f


@njit(**_OPTIONS)
def multi_parameter_step(state, codes, gamma, K, J, inv_J, Ts, w, u):
    """One sample ``(w, u)`` of the multi-parameter observer; returns ``F_hat`` at it.

    The first sample only records ``(w, u)``: the observer state is its initial value
    at the first sample's time. Later samples advance the state over the interval from
    the previous sample (:func:`multi_parameter_update`).
    """
    if state[S_STARTED] != 0.0:
        w_m = 0.5 * (state[S_W_PREV] + w)
        u_m = 0.5 * (state[S_U_PREV] + u)
        multi_parameter_update(state, codes, gamma, K, inv_J, Ts, w_m, u_m)
    else:
        state[S_STARTED] = 1.0
    state[S_W_PREV] = w
    state[S_U_PREV] = u
    return multi_parameter_force(state, codes, J, w)


@njit(**_OPTIONS)
def _sample_ok(w, u, speed_limit):
    # NaN fails every comparison, so this also refuses NaN.
    aw = abs(w)
    return aw <= speed_limit and aw < np.inf and abs(u) < np.inf


@njit(**_OPTIONS)
def multi_parameter_run(state, codes, gamma, K, J, inv_J, Ts, speed_limit, w, u, F, w_hat, theta):
    """Run :func:`multi_parameter_step` over ``w, u`` (n,); fill ``F``, ``w_hat`` (n,) and
    ``theta`` (m, n, force units ``J theta_i``). Returns -1, or the index of the first
    sample that is not finite or whose ``|w|`` exceeds ``speed_limit`` (stopping there).
    """
    m = codes.shape[0]
    for k in range(w.shape[0]):
        if not _sample_ok(w[k], u[k], speed_limit):
            return k
        F[k] = multi_parameter_step(state, codes, gamma, K, J, inv_J, Ts, w[k], u[k])
        w_hat[k] = state[S_X]
        for i in range(m):
            theta[i, k] = J * state[S_X + 1 + i]
    return -1


@njit(**_OPTIONS)
def _fp_g(k, mu, a):
    """``g = k a^mu`` and ``G = k mu a^(mu-1)`` for ``a = |w| >= 0`` (``mu >= 1``)."""
    if mu == 1.0:
        return k * a, k
    return k * a**mu, k * mu * a ** (mu - 1.0)


@njit(**_OPTIONS)
def friedland_park_update(state, k, mu, inv_J, Ts, w_prev, w, u_m):
    """Advance ``a_c_hat`` of Friedland–Park over one interval; returns ``h G(w_m)``.

    ``a_c_hat = z - g(w)``, ``z' = g'(w) (u/J - a_c_hat sgn(w)) = -G(w) z
    + g'(w) (u/J + g(w) sgn(w))`` with ``g = k|w|^mu``, ``g' = G sgn(w)``,
    ``G = k mu |w|^(mu-1)`` (0 at ``w = 0``). Implicit midpoint in ``z`` with ``w_m``,
    ``u_m`` held, ``h = Ts/2``; ``z`` is rebuilt from ``a_c_hat`` and ``w_prev`` and
    ``a_c_hat = z - g(w)`` taken at the new sample.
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
    z = state[S_X] + g_prev
    z = (z * (1.0 - hG) + Ts * G_m * sg * (u_m * inv_J + g_m * sg)) / (1.0 + hG)
    g_new, _ = _fp_g(k, mu, abs(w))
    state[S_X] = z - g_new
    return hG


@njit(**_OPTIONS)
def friedland_park_step(state, k, mu, J, inv_J, Ts, w, u):
    """One sample ``(w, u)`` of Friedland–Park; returns ``F_hat = J a_c_hat sgn(w)``."""
    if state[S_STARTED] != 0.0:
        u_m = 0.5 * (state[S_U_PREV] + u)
        friedland_park_update(state, k, mu, inv_J, Ts, state[S_W_PREV], w, u_m)
    else:
        state[S_STARTED] = 1.0
    state[S_W_PREV] = w
    state[S_U_PREV] = u
    if w > 0.0:
        return J * state[S_X]
    if w < 0.0:
        return -(J * state[S_X])
    return 0.0


@njit(**_OPTIONS)
def friedland_park_run(state, k, mu, J, inv_J, Ts, speed_limit, w, u, F, coulomb):
    """Run :func:`friedland_park_step` over ``w, u`` (n,); fill ``F`` and ``coulomb``
    (``J a_c_hat``), (n,). Returns -1 or the index of the first refused sample."""
    for i in range(w.shape[0]):
        if not _sample_ok(w[i], u[i], speed_limit):
            return i
        F[i] = friedland_park_step(state, k, mu, J, inv_J, Ts, w[i], u[i])
        coulomb[i] = J * state[S_X]
    return -1
