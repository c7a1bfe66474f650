"""ITAE-optimal prototypes of Graham and Lathrop (1953) and the PID design of (72).

Table 1 of the paper: the normalised closed-loop characteristic polynomials that
minimise ``ITAE = ∫ t|e| dt`` for a step input, orders 1 to 5, coefficients of
``s^n + c_{n-1} wn s^{n-1} + ... + c_1 wn^{n-1} s + wn^n``.
"""

from __future__ import annotations

import functools

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError

__all__ = ["GRAHAM_LATHROP_STEP", "itae_pid_gains", "itae_polynomial"]

# Graham & Lathrop (1953), step input; the paper's Table 1. Each tuple lists the
# normalised coefficients from the s^n term down to the constant term.
GRAHAM_LATHROP_STEP: dict[int, tuple[float, ...]] = {
    1: (1.0, 1.0),
    2: (1.0, 1.4, 1.0),
    3: (1.0, 1.75, 2.15, 1.0),
    4: (1.0, 2.1, 3.4, 2.7, 1.0),
    5: (1.0, 2.8, 5.0, 5.5, 3.4, 1.0),
}
"""ITAE step prototypes, order -> normalised coefficients (s^n term first); Table 1."""


def itae_polynomial(order: int, wn: float) -> NDArray[np.float64]:
    """Coefficients (highest power first) of the ITAE step prototype of ``order``.

    Parameters
    ----------
    order : int
        Polynomial order, 1 to 5 (Table 1).
    wn : float
        Natural frequency, rad/s, ``wn > 0``.

    Returns
    -------
    ndarray, shape (order + 1,)
        ``[1, c_{n-1} wn, ..., wn^n]``.

    References
    ----------
    Graham & Lathrop (1953); the paper's Table 1.
    """
    if order not in GRAHAM_LATHROP_STEP:
        raise ParameterError(f"order must be one of 1..5 (Table 1), got {order!r}")
    if not (np.isfinite(wn) and wn > 0):
        raise ParameterError(f"wn must be a finite number > 0 rad/s, got {wn!r}")
    normalised = np.array(GRAHAM_LATHROP_STEP[order])
    with np.errstate(over="ignore"):
        coefficients = normalised * float(wn) ** np.arange(order + 1)
    if not np.all(np.isfinite(coefficients)):
        raise ParameterError(f"wn = {wn!r} rad/s is too large: wn^{order} overflows")
    return coefficients


def itae_pid_gains(J: float, wn: float) -> tuple[float, float, float]:
    """PID gains ``(Kp, Ki, Kd)`` placing (71)'s poles on the third-order ITAE prototype.

    ``Kd/J = 1.75 wn``, ``Kp/J = 2.15 wn^2``, ``Ki/J = wn^3`` (paper eq. 72).

    Parameters
    ----------
    J : float
        Inertia, kg·m², ``J > 0``.
    wn : float
        Closed-loop natural frequency, rad/s, ``wn > 0``.

    Returns
    -------
    (Kp, Ki, Kd) : tuple of float
        N·m/rad, N·m/(rad·s), N·m·s/rad.

    References
    ----------
    Paper eqs. (71), (72).
    """
    if not (np.isfinite(J) and J > 0):
        raise ParameterError(f"J must be a finite number > 0 kg·m², got {J!r}")
    return _gains(float(J), float(wn)) if np.isfinite(wn) else _gains.__wrapped__(J, wn)


@functools.lru_cache(maxsize=4096)
def _gains(J: float, wn: float) -> tuple[float, float, float]:
    """:func:`itae_pid_gains` past its check of ``J``; cached, as a sweep asks it twice a
    run for the same numbers (validating the scenario, then building the loop)."""
    with np.errstate(over="ignore", invalid="ignore"):  # an overflow is refused just below
        _, c2, c1, c0 = itae_polynomial(3, wn)
        gains = (float(J * c1), float(J * c0), float(J * c2))
    if not all(np.isfinite(gains)):
        raise ParameterError(f"the gains for J = {J!r} kg·m² and wn = {wn!r} rad/s overflow")
    return gains
