"""Per-sample sensor kernels (numba, floats and arrays only): what the sampled loop reads.

:func:`sensor_step` takes the plant's true ``(theta, w)`` at sample ``k`` and returns the
measured ``(theta_m, w_m)`` of :mod:`frictionlab.sim.sensors` (encoder, velocity source,
noise, delay, predictor), keeping everything it remembers in one float64 state array
(no globals, no allocation): the streaming observers' style
(:mod:`frictionlab.observers._streaming_kernels`), so a sampled closed-loop kernel calls
it at each sample and :func:`sensor_run` loops it over whole arrays for tests and logs.

``p`` is the tuple of :class:`frictionlab.sim.sensors.SensorParams` (11 floats, read by
the ``P_*`` indices). State layout, length :func:`state_size` ``= 4 + 3 (d + 1)``::

    [theta_q of the last sample, theta_e, w_e (tracking loop), samples taken,
     then d + 1 slots of (theta_q, w after noise, a = (u - F_hat)/J of the interval
     that began at that sample)]

Sample ``k`` is stored in slot ``k mod (d + 1)``; the delayed one, ``max(k - d, 0)``, is
read back; the slots of samples ``k - d .. k - 1`` hold the accelerations of the
intervals since it, which the predictor sums.

Noise: ``gaussian(seed, k)`` hashes the sample index with the seed (murmur3's 32-bit
finaliser, twice, over a Weyl sequence of the index, in int64 arithmetic that cannot
overflow) into two 32-bit uniforms and
takes the Box–Muller cosine: a pure function of ``(seed, k)``, the same in every process
whatever numba's cache holds, and the same however a run is cut into chunks. Its
uniforms are ``(h + 1/2) / 2**32``, so ``|n| <= 6.7`` (``sqrt(-2 ln 2**-33)``).

No ``fastmath``: a step called from Python and the same step inside a loop give the same
numbers.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "S_COUNT",
    "S_PREV",
    "S_RING",
    "S_THETA_E",
    "S_W_E",
    "encoder_position",
    "N_PARAMS",
    "compile_apart",
    "fmix32",
    "gaussian",
    "memory",
    "sensor_reset",
    "sensor_run",
    "sensor_sample",
    "sensor_step",
    "state_size",
    "tracking_update",
]

S_PREV, S_THETA_E, S_W_E, S_COUNT = 0, 1, 2, 3
"""Indices in the state array: the last quantised position, the tracking loop's position
and velocity, the number of samples taken."""
S_RING = 4
"""Index of the first delay-line slot (3 floats a slot)."""
P_Q, P_MODE, P_TS, P_INV_TS, P_K1, P_K2, P_SIGMA, P_SEED, P_DELAY, P_PREDICT, P_INV_J = range(11)
"""Indices of :class:`~frictionlab.sim.sensors.SensorParams` in ``p``. Written out, not
imported: numba's cache of this file knows only this file (a test checks they agree)."""
N_PARAMS = 11
MODE_DIFFERENCE, MODE_TRACKING = 1.0, 2.0

M32 = 0xFFFFFFFF
STREAM_RADIUS = 0x68E31DA4
STREAM_ANGLE = 0xB5297A4D
"""Keys of the two uniforms of one Gaussian sample (Squirrel noise's constants)."""
INV_2_32 = 2.0**-32
WEYL = 0x9E3779B9
"""The golden ratio times 2**32: the Weyl increment of the hashed index."""

_OPTIONS = {"cache": True, "error_model": "numpy"}
_INLINE = {**_OPTIONS, "inline": "always"}


def state_size(delay_samples: int) -> int:
    """Length of the state array for a delay of ``delay_samples`` samples."""
    return S_RING + 3 * (int(delay_samples) + 1)


def memory(p: tuple, theta0: float) -> np.ndarray:
    """One float64 array holding ``p`` and, after it, the state reset at ``theta0``.

    What a compiled loop carries for :func:`sensor_sample` (the numbers and the memory in
    one argument of a fixed type, whatever the delay).
    """
    mem = np.zeros(N_PARAMS + state_size(int(p[P_DELAY])))
    mem[:N_PARAMS] = p
    sensor_reset(mem[N_PARAMS:], tuple(float(v) for v in p), float(theta0))
    return mem


@njit(**_INLINE)
def _mul32(a, b):
    """``(a b) mod 2**32`` for ``0 <= a, b < 2**32``, in int64 without overflow.

    ``a = a_hi 2**16 + a_lo``: ``(a_hi b mod 2**16) 2**16 + a_lo b`` (each product below
    2**48), reduced mod 2**32.
    """
    return (((((a >> 16) * b) & 0xFFFF) << 16) + (a & 0xFFFF) * b) & M32


@njit(**_INLINE)
def fmix32(h):
    """murmur3's 32-bit finaliser (a bijection of ``[0, 2**32)`` with full avalanche)."""
    h = h ^ (h >> 16)
    h = _mul32(h, 0x85EBCA6B)
    h = h ^ (h >> 13)
    h = _mul32(h, 0xC2B2AE35)
    return h ^ (h >> 16)


@njit(**_INLINE)
def _hash32(seed, k, stream):
    """A 32-bit hash of the sample index ``k`` keyed by ``seed`` and ``stream``.

    The index's low word on a Weyl sequence (``k 0x9E3779B9 + key mod 2**32``, so that
    consecutive indices differ in every bit), finalised twice, the high word mixed in.
    """
    key = fmix32(seed ^ stream)
    x = (_mul32(k & M32, WEYL) + key) & M32
    return fmix32(fmix32(x) ^ fmix32(((k >> 32) & M32) ^ key))


@njit(**_INLINE)
def gaussian(seed, k):
    """The standard normal sample number ``k >= 0`` of the stream ``seed`` (ints).

    Box–Muller: ``sqrt(-2 ln u1) cos(2 pi u2)`` with ``u1, u2`` two hashes of
    ``(seed, k)`` mapped to ``(0, 1)``.
    """
    u1 = (_hash32(seed, k, STREAM_RADIUS) + 0.5) * INV_2_32
    u2 = (_hash32(seed, k, STREAM_ANGLE) + 0.5) * INV_2_32
    return math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)


@njit(**_INLINE)
def encoder_position(theta, q):
    """``q floor(theta / q)``, the position of the last edge passed; ``theta`` if ``q = 0``.

    Parameters
    ----------
    theta : float
        True position, rad or m.
    q : float
        Encoder step, rad or m, ``>= 0``.
    """
    if q > 0.0:
        return q * np.floor(theta / q)
    return theta


@njit(**_INLINE)
def tracking_update(theta_e, w_e, theta_m, k1, k2, Ts):
    """One forward-Euler step of the tracking loop on the measured position ``theta_m``.

    ``theta_e' = w_e + k1 (theta_m - theta_e)``, ``w_e' = k2 (theta_m - theta_e)``;
    returns the new ``(theta_e, w_e)`` (rad, rad/s).
    """
    e = theta_m - theta_e
    return theta_e + Ts * (w_e + k1 * e), w_e + Ts * (k2 * e)


@njit(**_OPTIONS)
def sensor_reset(state, p, theta0):
    """Start ``state`` for a run from rest at ``theta0``: no sample taken yet.

    The difference and the tracking loop start at the quantised ``theta0`` with velocity
    0 (what a drive knows at power-on), so the first sample's velocity is 0 at rest.
    """
    theta_q = encoder_position(theta0, p[P_Q])
    for i in range(state.shape[0]):
        state[i] = 0.0
    state[S_PREV] = theta_q
    state[S_THETA_E] = theta_q


@njit(**_OPTIONS)
def sensor_step(state, p, theta, w, u_prev, f_hat_prev):
    """Take sample ``k`` (``state``'s count) of the true ``(theta, w)``; the measured pair.

    Parameters
    ----------
    state : ndarray, shape (state_size(d),)
        The sensor's memory, from :func:`sensor_reset`; updated.
    p : tuple of 11 float
        :class:`~frictionlab.sim.sensors.SensorParams`.
    theta, w : float
        The plant's position (rad) and velocity (rad/s) at the sample.
    u_prev, f_hat_prev : float
        The input held since the previous sample and the friction estimate it held
        (N·m); read by the predictor, ignored at the first sample.

    Returns
    -------
    theta_m, w_m : float
        What the controller and the observer read: rad, rad/s.
    """
    k = int(state[S_COUNT])
    d = int(p[P_DELAY])
    n = d + 1
    theta_q = encoder_position(theta, p[P_Q])
    mode = p[P_MODE]
    if mode == MODE_DIFFERENCE:
        v = (theta_q - state[S_PREV]) * p[P_INV_TS]
        state[S_PREV] = theta_q
    elif mode == MODE_TRACKING:
        te, we = tracking_update(state[S_THETA_E], state[S_W_E], theta_q, p[P_K1], p[P_K2], p[P_TS])
        state[S_THETA_E] = te
        state[S_W_E] = we
        v = we
    else:
        v = w
    if p[P_SIGMA] > 0.0:
        v += p[P_SIGMA] * gaussian(int(p[P_SEED]), k)
    if k == 0:
        # The delay line starts full of the first sample.
        for j in range(n):
            state[S_RING + 3 * j] = theta_q
            state[S_RING + 3 * j + 1] = v
            state[S_RING + 3 * j + 2] = 0.0
    else:
        slot = S_RING + 3 * (k % n)
        state[slot] = theta_q
        state[slot + 1] = v
        state[S_RING + 3 * ((k - 1) % n) + 2] = (u_prev - f_hat_prev) * p[P_INV_J]
    first = k - d if k > d else 0
    base = S_RING + 3 * (first % n)
    theta_m = state[base]
    w_m = state[base + 1]
    if p[P_PREDICT] != 0.0:
        Ts = p[P_TS]
        half_ts2 = 0.5 * Ts * Ts
        for j in range(first, k):
            a = state[S_RING + 3 * (j % n) + 2]
            theta_m += Ts * w_m + half_ts2 * a
            w_m += Ts * a
    state[S_COUNT] = k + 1.0
    return theta_m, w_m


@njit(**_INLINE)
def sensor_sample(mem, theta, w, u_prev, f_hat_prev):
    """:func:`sensor_step` on a :func:`memory` array (``p`` then the state); the loop's
    hook at each sample instant: ``(theta_m, w_m)``."""
    return sensor_step(mem[N_PARAMS:], mem[:N_PARAMS], theta, w, u_prev, f_hat_prev)


def compile_apart() -> None:
    """Compile (or load) :func:`sensor_step` with its own options, from Python.

    A numba function first compiled as the callee of another takes the caller's options
    and is cached so (``sim/_sampled.py``, the observer's step): the loop's ``fastmath``
    contraction would then be in the sensors' arithmetic for every later caller, and a
    run's rounding would depend on which caller compiled first. The sampled loop calls
    this before it compiles, and links the version it leaves.
    """
    mem = memory((0.0,) * N_PARAMS, 0.0)
    sensor_sample(mem, 0.0, 0.0, 0.0, 0.0)


@njit(**_OPTIONS)
def sensor_run(state, p, theta, w, u, f_hat, theta_m, w_m):
    """:func:`sensor_step` over the samples ``theta, w`` (n,).

    ``u[k]`` and ``f_hat[k]`` (n,) are the input and friction estimate held from sample
    ``k`` to ``k + 1``; fills ``theta_m`` and ``w_m`` (n,).
    """
    for k in range(theta.shape[0]):
        if k > 0:
            tm, wm = sensor_step(state, p, theta[k], w[k], u[k - 1], f_hat[k - 1])
        else:
            tm, wm = sensor_step(state, p, theta[k], w[k], 0.0, 0.0)
        theta_m[k] = tm
        w_m[k] = wm
