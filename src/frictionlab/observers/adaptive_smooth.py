"""A chatter-free form of the paper's adaptive compensation, as a closed-loop block.

The paper's compensation ``F_hat = J a_c_hat sgn(w)`` switches by ``2 J a_c_hat`` at
every sign change of the measured velocity. On the LuGre plant the velocity in a hold
is a pre-sliding motion around zero, and that relay drives an oscillation against the
bristle stiffness (about 1366 reversals/s at ωn = 62.8 rad/s). This form switches on the
observer's own velocity ``w_hat`` through a boundary layer ``sat(w_hat/eps)`` and
freezes the adaptation inside the layer; see :class:`SmoothAdaptiveObserver` and
``docs/chatter-free-compensation.md``.
"""

from __future__ import annotations

from typing import ClassVar, Literal

from pydantic import Field

from frictionlab._block import BlockKernel, State, block_function
from frictionlab.observers.compensators import (
    COMPENSATORS,
    Compensator,
    adaptive_estimate,
    adaptive_velocity,
)
from frictionlab.plant import Plant

__all__ = [
    "SmoothAdaptiveObserver",
    "smooth_derivative",
    "smooth_output",
    "smooth_switch",
]

# Parameter tuple p: (K, L, 1/J, J, 1/eps). States s: (w_hat, a_c_hat).


@block_function
def smooth_switch(w_hat, inv_eps):
    """``(sat(w_hat/eps), adapting)``: the boundary-layer switch and the adaptation's sign.

    ``adapting`` is ``sgn(w_hat)`` outside the layer ``|w_hat| > eps`` and 0 inside it.
    """
    x = w_hat * inv_eps
    if x > 1.0:
        return 1.0, 1.0
    if x < -1.0:
        return -1.0, -1.0
    return x, 0.0


@block_function
def smooth_output(p, a, s, w):
    """``F_hat = J a_c_hat sat(w_hat/eps)``, N·m (role ``output``)."""
    sigma, _ = smooth_switch(s[0], p[4])
    return p[3] * s[1] * sigma


@block_function
def smooth_derivative(p, a, s, w, u, e):
    """``(w_hat', a_c_hat')`` (role ``derivative``); ``u`` the total control torque."""
    sigma, adapting = smooth_switch(s[0], p[4])
    ew = w - s[0]
    return (-s[1] * sigma + p[0] * ew + u * p[2], -p[1] * ew * adapting)


@COMPENSATORS.register("adaptive-smooth")
class SmoothAdaptiveObserver(Compensator):
    """The paper's adaptive observer with a chatter-free switch on the observed velocity.

    ``sigma = sat(w_hat/eps)``,
    ``w_hat' = -a_c_hat sigma + K (w - w_hat) + u/J``,
    ``a_c_hat' = -L (w - w_hat) sgn(w_hat) [|w_hat| > eps]``,
    ``F_hat = J a_c_hat sigma``.

    Outside the layer (``|w_hat| > eps``) this is the paper's (2), (3), (12) with
    ``sgn(w_hat)`` in place of ``sgn(w)``.

    The argument, in three steps (``docs/chatter-free-compensation.md`` has it in full
    with the measurements):

    1. *Continuity.* ``w_hat`` is a state of the observer, continuous in time, and
       ``sat`` is Lipschitz, so ``F_hat`` is a continuous function of the loop's state:
       the control torque has no jump left for the bristle stiffness to turn into an
       oscillation. ``sgn(w_hat)`` alone would still be a relay (a switching surface
       ``w_hat = 0``); the layer removes it.
    2. *The observer stays exact where it can be.* The same ``sigma`` enters the
       observer and the compensation, so ``-a_c_hat sigma + u/J = u_p/J`` as in the
       paper's form: ``w_hat`` is the PID's torque integrated through the nominal
       inertia, corrected by ``K (w - w_hat)``, whatever ``sigma`` is. On the Coulomb
       plant the velocity error obeys
       ``e_w' = -a_tilde sigma - a_c (sgn(w) - sigma) - K e_w``, and with
       ``V = e_w²/2 + a_tilde²/(2L)``,
       ``V' = -K e_w² - a_tilde e_w (sigma - sigma_a) - a_c e_w (sgn(w) - sigma)``,
       ``sigma_a`` the adaptation's sign. Outside the layer, and where ``w`` and
       ``w_hat`` have the same sign, both extra terms vanish and ``V' = -K e_w²``, the
       paper's (11); elsewhere they are bounded (``|sigma - sigma_a| <= 1``,
       ``|sgn(w) - sigma| <= 2``): a bounded perturbation, ultimately bounded errors.
    3. *No drift in the holds.* Inside the layer the plant is (nearly) at rest and the
       friction there is pre-sliding, not Coulomb; adapting on it is what takes the
       paper's estimate from Fc/J down to about 340 rad/s² in the LuGre holds. Freezing
       ``a_c_hat`` inside the layer keeps the value learnt while moving.

    Parameters
    ----------
    K : float
        Velocity-observer gain, 1/s, ``K > 0``. Paper: 72.
    L : float
        Adaptation gain, 1/s², ``L > 0``. Paper: 1296.
    epsilon : float
        Width of the boundary layer on ``w_hat``, rad/s, ``> 0``. The measured choice
        for the paper's scenarios is 0.01 (Table 2's Stribeck velocity).
    w_hat0 : float
        Initial velocity estimate, rad/s.
    a_c_hat0 : float
        Initial Coulomb-coefficient estimate, rad/s².
    J : float or None
        The observer's inertia, kg·m², ``J > 0``; None uses the plant's.

    Notes
    -----
    Measured with ``K = 72``, ``L = 1296``, ``epsilon = 0.01`` on the paper's LuGre
    scenarios (RK4, dt = 1e-6 s, 20 s; ``tools/chatter_free.py``): the largest
    peak-to-peak of ``u`` in the holds (second half of each half period,
    :func:`frictionlab.sim.metrics.hold_peak_to_peak`) is 43 times smaller at
    ωn = 62.8 rad/s (0.00969 against 0.419 N·m) and 9.5e5 times at 220 rad/s, and ITAE
    is 0.13 and 0.23 of the paper's form. At 62.8 rad/s some moves end with one
    stick-slip (the chatter no longer dithers the plant through the stiction); its timing
    depends on the step, and at dt = 5e-7 s one falls into a hold's second half (ratio
    7.6 there). ``a_c_hat`` settles near Fs/J, not Fc/J.

    References
    ----------
    Paper eqs. (2), (3), (11), (12); Slotine, J.-J. E. & Li, W. (1991), *Applied
    Nonlinear Control*, Prentice Hall, section 7.2 (boundary layers against chattering);
    Ioannou, P. A. & Sun, J. (1996), *Robust Adaptive Control*, Prentice Hall, chapter
    8 (dead zones against parameter drift); ``docs/chatter-free-compensation.md``.

    Examples
    --------
    >>> obs = SmoothAdaptiveObserver(K=72.0, L=1296.0, epsilon=0.01)
    >>> obs.kind
    'adaptive-smooth'
    """

    kind: Literal["adaptive-smooth"] = "adaptive-smooth"
    K: float = Field(gt=0, description="velocity-observer gain, 1/s (> 0)")
    L: float = Field(gt=0, description="adaptation gain, 1/s² (> 0)")
    epsilon: float = Field(gt=0, description="boundary-layer width on w_hat, rad/s (> 0)")
    w_hat0: float = Field(default=0.0, description="initial velocity estimate, rad/s")
    a_c_hat0: float = Field(default=0.0, description="initial a_c estimate, rad/s²")
    J: float | None = Field(default=None, gt=0, description="observer inertia, kg·m² (> 0)")

    block_param_names: ClassVar[tuple[str, ...]] = ("K", "L", "1/J", "J", "1/epsilon")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        module=__name__,
        functions={
            "output": "smooth_output",
            "derivative": "smooth_derivative",
            "estimate": adaptive_estimate,  # the same states as the paper's observer
            "velocity": adaptive_velocity,
        },
    )

    def block_states(self) -> tuple[State, ...]:
        """``w_hat`` and ``a_c_hat``."""
        return (
            State("w_hat", "rad/s", "velocity estimate"),
            State("a_c_hat", "rad/s²", "Coulomb-coefficient estimate"),
        )

    def block_initial(self, plant: Plant) -> tuple[float, ...]:
        """``(w_hat0, a_c_hat0)``."""
        return (float(self.w_hat0), float(self.a_c_hat0))

    def block_params(self, plant: Plant) -> tuple[float, ...]:
        """``(K, L, 1/J, J, 1/epsilon)``."""
        J = self.observer_inertia(plant)
        return (float(self.K), float(self.L), 1.0 / J, float(J), 1.0 / self.epsilon)

    def block_arrays(self) -> tuple:
        """None."""
        return ()
