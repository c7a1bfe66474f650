"""A chatter-free form of the paper's adaptive compensation, as a closed-loop block.

The paper's compensation ``F_hat = J a_c_hat sgn(w)`` switches by ``2 J a_c_hat`` at
every sign change of the measured velocity. On the LuGre plant that relay drives a limit
cycle in every hold (about 1366 reversals/s at ωn = 62.8 rad/s, several bristle lengths
of slip each half cycle). This form switches on the observer's own velocity ``w_hat``
through a boundary layer ``sat(w_hat/eps)`` and freezes the adaptation inside the layer
(a velocity-gated freeze); see :class:`SmoothAdaptiveObserver` and
``docs/chatter-free-compensation.md``.
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

from pydantic import Field

from frictionlab._block import BlockKernel, Capabilities, State, block_function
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
    "smooth_layer_edges",
    "smooth_output",
    "smooth_switch",
]

class SmoothAdaptiveParams(NamedTuple):
    """The numbers of the chatter-free observer."""

    K: float  # 1/s
    L: float  # 1/s²
    inv_J: float  # 1/(kg·m²)
    J: float  # kg·m²
    inv_epsilon: float  # s/rad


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
    w_hat, a_c_hat = s
    sigma, _ = smooth_switch(w_hat, p.inv_epsilon)
    return p.J * a_c_hat * sigma


@block_function
def smooth_derivative(p, a, s, w, u, e):
    """``(w_hat', a_c_hat')`` (role ``derivative``); ``u`` the total control torque."""
    w_hat, a_c_hat = s
    sigma, adapting = smooth_switch(w_hat, p.inv_epsilon)
    ew = w - w_hat
    return (-a_c_hat * sigma + p.K * ew + u * p.inv_J, -p.L * ew * adapting)


@block_function
def smooth_layer_edges(p, a, s, w):
    """``(w_hat/eps - 1, w_hat/eps + 1)`` (role ``switch``): the layer's edges.

    ``a_c_hat'`` jumps there (the adaptation is frozen inside) and ``sat`` has a kink.
    """
    w_hat, a_c_hat = s
    x = w_hat * p.inv_epsilon
    return x - 1.0, x + 1.0


@COMPENSATORS.register("adaptive-smooth")
class SmoothAdaptiveObserver(Compensator):
    """The paper's adaptive observer with a chatter-free switch on the observed velocity.

    ``sigma = sat(w_hat/eps)``,
    ``w_hat' = -a_c_hat sigma + K (w - w_hat) + u/J``,
    ``a_c_hat' = -L (w - w_hat) sgn(w_hat) [|w_hat| > eps]``,
    ``F_hat = J a_c_hat sigma``.

    Outside the layer (``|w_hat| > eps``) this is the paper's (2), (3), (12) with
    ``sgn(w_hat)`` in place of ``sgn(w)``.

    The argument (``docs/chatter-free-compensation.md`` has it in full with the
    measurements):

    1. *Continuity.* ``w_hat`` is a state of the observer, continuous in time, and
       ``sat`` is Lipschitz, so ``F_hat`` is a continuous function of the loop's state:
       the control torque has no jump left for the bristle stiffness to turn into an
       oscillation. ``sgn(w_hat)`` alone would still be a relay (a switching surface
       ``w_hat = 0``); the layer removes it.
    2. *The observer sees the PID's torque.* The same ``sigma`` enters the observer and
       the compensation, so ``-a_c_hat sigma + u/J = u_p/J`` as in the paper's form:
       ``w_hat`` is the PID's torque integrated through the nominal inertia, corrected
       by ``K (w - w_hat)``, whatever ``sigma`` is.
    3. *What is proved.* On the paper's Coulomb plant ``J w' = u - J a_c sgn(w)``
       (``a_c >= 0``), with ``e_w = w - w_hat``, ``a_tilde = a_c - a_c_hat`` and
       ``sigma_a`` the adaptation's sign,
       ``e_w' = -a_tilde sigma - a_c (sgn(w) - sigma) - K e_w``, and
       ``V = e_w²/2 + a_tilde²/(2L)`` has
       ``V' = -K e_w² - a_tilde e_w (sigma - sigma_a) - a_c e_w (sgn(w) - sigma)``.
       Outside the layer ``sigma = sigma_a = sgn(w_hat)``; the last term is 0 where
       ``w`` and ``w_hat`` have the same sign and ``-2 a_c |e_w| <= 0`` where ``w``
       lags after a reversal (``-a_c |e_w|`` at ``w = 0``): ``V' <= -K e_w²``
       everywhere outside the layer. Inside it the adaptation is frozen
       (``a_tilde`` constant) and ``V`` can grow (``a_tilde = 0``,
       ``w_hat = eps/2``, ``0 < w < w_hat``: ``V' = -K e_w² + a_c |e_w|/2 > 0``);
       ``|e_w|`` stays below ``max(|e_w(entry)|, (|a_tilde| + 2 a_c)/K)`` in a visit.
       What is *not* proved: a bound uniform in time. Each visit to the layer can
       raise the bound on ``sqrt(V)`` by ``1 + sqrt(L)/K`` (1.5 with the paper's
       gains), so ultimate boundedness is not shown; on the paper's scenarios it is
       measured (Notes).
    4. *No drift in the holds.* The paper's relay drives a limit cycle faster than the
       observer (``e_w ≈ w``) and (12) then lowers ``a_c_hat`` by about ``L`` per
       radian travelled, whatever the true friction. Here ``w_hat`` stays inside the
       layer in a settled hold and ``a_c_hat`` keeps the value learnt while moving.
       This is a velocity-gated freeze of the adaptation (gated on ``w_hat``), not the
       dead zone of Ioannou & Sun, which gates on the size of the error against a
       disturbance bound and comes with a boundedness proof that this gate lacks.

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
    is 0.13 and 0.23 of the paper's form. This evidence is fragile at 62.8 rad/s: some
    moves end with one stick-slip (the chatter no longer dithers the plant through the
    stiction) whose timing depends on the step, so at dt = 5e-7 s one falls into a
    hold's second half and the ratio is 7.6; measured from 1 s after each jump the
    per-hold ratios are 0.8 to 16. ``a_c_hat`` settles near Fs/J, not Fc/J.

    References
    ----------
    Paper eqs. (2), (3), (11), (12); Slotine, J.-J. E. & Li, W. (1991), *Applied
    Nonlinear Control*, Prentice Hall, section 7.2 (boundary layers against chattering);
    Ioannou, P. A. & Sun, J. (1996), *Robust Adaptive Control*, Prentice Hall, chapter
    8 (the dead zone, which this gate is not); ``docs/chatter-free-compensation.md``.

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

    kernel: ClassVar[BlockKernel] = BlockKernel(
        module=__name__,
        functions={
            "output": "smooth_output",
            "derivative": "smooth_derivative",
            "switch": "smooth_layer_edges",
            "estimate": adaptive_estimate,  # the same states as the paper's observer
            "velocity": adaptive_velocity,
        },
    )
    capabilities: ClassVar[Capabilities] = Capabilities(adapts_coulomb=True)

    def block_states(self) -> tuple[State, ...]:
        """``w_hat`` and ``a_c_hat``."""
        return (
            State("w_hat", "rad/s", "velocity estimate"),
            State("a_c_hat", "rad/s²", "Coulomb-coefficient estimate"),
        )

    def block_initial(self, plant: Plant) -> tuple[float, ...]:
        """``(w_hat0, a_c_hat0)``."""
        return (float(self.w_hat0), float(self.a_c_hat0))

    def block_params(self, plant: Plant) -> SmoothAdaptiveParams:
        """``(K, L, 1/J, J, 1/epsilon)``."""
        J = self.observer_inertia(plant)
        return SmoothAdaptiveParams(
            float(self.K), float(self.L), 1.0 / J, float(J), 1.0 / self.epsilon
        )

    def block_arrays(self) -> tuple:
        """None."""
        return ()
