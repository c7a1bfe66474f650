"""A disturbance observer (DOB) with a low-pass Q-filter, as a closed-loop block.

On the plant ``J w' = u - F`` the lumped disturbance is ``d = u - J w'`` (friction and
anything else the nominal model ``J`` does not explain). The observer returns its
low-pass filtered value, ``d_hat = Q(s) [u - J s w]``, and compensates it,
``F_hat = d_hat``. ``J s Q(s)`` is proper, so the filter is realised with states and no
derivative of ``w`` is ever taken:

* order 1, ``Q = wq/(s + wq)``: ``q1' = -wq q1 + wq u + J wq² w``,
  ``d_hat = q1 - J wq w``;
* order 2, ``Q = wq²/(s² + 2 zeta wq s + wq²)`` (observer canonical form):
  ``q1' = -2 zeta wq q1 + q2 - J wq² w``, ``q2' = -wq² q1 + wq² u``, ``d_hat = q1``.

Both are one form, ``q1' = -a1 q1 + q2 + cu u + cw w``, ``q2' = -a0 q1 + b0 u``,
``d_hat = q1 + D w``, with coefficients (below) that make ``q2`` stay exactly 0 for
order 1; so both orders share one compiled loop.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal, NamedTuple

from pydantic import Field

from frictionlab._block import BlockKernel, State, block_function
from frictionlab.observers.compensators import COMPENSATORS, Compensator
from frictionlab.plant import Plant

__all__ = [
    "DisturbanceObserver",
    "dob_derivative",
    "dob_output",
]


class DobParams(NamedTuple):
    """The coefficients of the shared form (module docstring)."""

    a1: float  # 1/s
    a0: float  # 1/s²
    cu: float  # 1/s
    cw: float  # N·m·s/rad per s (J wq²)
    b0: float  # 1/s²
    D: float  # N·m·s/rad (J wq)


@block_function
def dob_output(p, a, s, w):
    """``F_hat = d_hat = q1 + D w``, N·m (role ``output``)."""
    q1, q2 = s
    return q1 + p.D * w


@block_function
def dob_derivative(p, a, s, w, u, e):
    """``(q1', q2')`` (role ``derivative``); ``u`` the total control torque."""
    q1, q2 = s
    return (
        -p.a1 * q1 + q2 + p.cu * u + p.cw * w,
        -p.a0 * q1 + p.b0 * u,
    )


@COMPENSATORS.register("dob")
class DisturbanceObserver(Compensator):
    """Disturbance observer ``F_hat = Q(s) [u - J s w]`` with a low-pass Q-filter.

    With the nominal inertia equal to the plant's, ``u - J w' = F`` exactly, so
    ``F_hat = Q(s) F``: the friction torque filtered by ``Q``. A constant disturbance is
    recovered exactly in steady state (``Q(0) = 1``); a slowly varying one with the
    filter's lag, ``F - F_hat ≈ tau F'`` with ``tau = 1/wq`` (order 1) or
    ``2 zeta / wq`` (order 2).

    Parameters
    ----------
    bandwidth : float
        ``wq``, the Q-filter's corner (order 1) or natural (order 2) frequency, rad/s,
        ``> 0``.
    order : int
        1 or 2.
    zeta : float
        Damping ratio of the order-2 filter, ``> 0`` (default ``1/sqrt(2)``,
        Butterworth); not used by order 1.
    J : float or None
        The nominal inertia, kg·m², ``J > 0``; None uses the plant's.

    Notes
    -----
    The trace carries two states for either order; for order 1 ``q2`` is 0 throughout.
    Fixed-step RK4 needs ``wq dt`` well below its stability limit (2.8 for a real
    pole); at the paper's ``dt = 1e-6`` s any ``wq`` up to 1e5 rad/s is far inside.

    References
    ----------
    Ohnishi, K., Shibata, M. & Murakami, T. (1996), "Motion control for advanced
    mechatronics", IEEE/ASME Trans. Mechatronics 1(1), 56–67; Lee, H. S. & Tomizuka, M.
    (1996), "Robust motion controller design for high-accuracy positioning systems",
    IEEE Trans. Industrial Electronics 43(1), 48–55 (the Q-filter DOB with friction,
    cited in the paper's introduction).

    Examples
    --------
    >>> from frictionlab.plant import Plant
    >>> dob = DisturbanceObserver(bandwidth=200.0, order=1)
    >>> tuple(dob.block_params(Plant(J=1e-3)))
    (200.0, 0.0, 200.0, 40.0, 0.0, -0.2)
    """

    kind: Literal["dob"] = "dob"
    bandwidth: float = Field(gt=0, description="Q-filter bandwidth wq, rad/s (> 0)")
    order: Literal[1, 2] = Field(default=2, description="Q-filter order (1 or 2)")
    zeta: float = Field(
        default=1.0 / math.sqrt(2.0), gt=0, description="order-2 damping ratio (> 0)"
    )
    J: float | None = Field(default=None, gt=0, description="nominal inertia, kg·m² (> 0)")


    kernel: ClassVar[BlockKernel] = BlockKernel(
        module=__name__,
        functions={
            "output": "dob_output",
            "derivative": "dob_derivative",
        },
    )

    def block_states(self) -> tuple[State, ...]:
        """The two filter states (N·m and N·m/s)."""
        return (
            State("q1", "N·m", "Q-filter state (order 2: d_hat itself)"),
            State("q2", "N·m/s", "Q-filter state (order 1: always 0)"),
        )

    def block_initial(self, plant: Plant) -> tuple[float, ...]:
        """States with ``d_hat = 0`` (and ``d_hat' = 0`` at ``u = 0``) at the plant's ``w0``."""
        J, wq = self.observer_inertia(plant), self.bandwidth
        if self.order == 1:
            return (J * wq * plant.w0, 0.0)
        return (0.0, J * wq * wq * plant.w0)

    def block_params(self, plant: Plant) -> DobParams:
        """``(a1, a0, cu, cw, b0, D)`` of the shared form (module docstring)."""
        J, wq = self.observer_inertia(plant), self.bandwidth
        if self.order == 1:
            return DobParams(wq, 0.0, wq, J * wq * wq, 0.0, -J * wq)
        return DobParams(2.0 * self.zeta * wq, wq * wq, 0.0, -J * wq * wq, wq * wq, 0.0)

    def block_arrays(self) -> tuple:
        """None."""
        return ()
