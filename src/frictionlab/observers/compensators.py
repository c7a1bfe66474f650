"""Friction compensators: the torque ``F_hat`` added to the PID output, ``u = F_hat + u_p``.

* :class:`NoCompensation` — ``F_hat = 0``;
* :class:`FixedCompensation` — a static friction model with its own, possibly wrong,
  parameters, evaluated at the measured velocity;
* :class:`AdaptiveObserver` — the paper's velocity observer (2) with the adaptive law
  (12), ``F_hat = J a_c_hat sgn(w)`` (3);
* :class:`FriedlandPark` — the Friedland–Park observer (56)–(57), ``g(w) = k|w|^mu``.

Each compensator uses its own model of the inertia, ``J`` (default: the plant's).
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from frictionlab._params import Params
from frictionlab._registry import Registry
from frictionlab.friction.models import Coulomb, StribeckViscous

__all__ = [
    "COMPENSATORS",
    "AdaptiveObserver",
    "AnyCompensator",
    "FixedCompensation",
    "FriedlandPark",
    "NoCompensation",
]

COMPENSATORS: Registry[type[Params]] = Registry("compensator")
"""Compensator classes by name (the ``kind`` key of a scenario's ``[compensator]``)."""

CODE_NONE = 0
CODE_FIXED = 1
CODE_ADAPTIVE = 2
CODE_FRIEDLAND_PARK = 3


@COMPENSATORS.register("none")
class NoCompensation(Params):
    """No friction compensation, ``F_hat = 0``.

    References
    ----------
    Paper section 4 (the uncompensated comparison).
    """

    kind: Literal["none"] = "none"

    def kernel_code(self) -> int:
        return CODE_NONE

    def kernel_params(self, J_plant: float) -> tuple[float, float, float, float, float]:
        return (0.0, 0.0, 0.0, 0.0, J_plant)

    def initial_state(self) -> tuple[float, float]:
        return (0.0, 0.0)


@COMPENSATORS.register("fixed")
class FixedCompensation(Params):
    """Fixed model-based compensation ``F_hat = F_model(w)`` at the measured velocity.

    Parameters
    ----------
    friction : Coulomb or StribeckViscous
        The static model and its (possibly misidentified) parameters. The paper's
        "5 % misidentified" cases are ``Coulomb(Fc=0.299)`` on the Coulomb plant and
        ``StribeckViscous(Fc=0.299, Fs=0.352, ws=0.01, Fv=0.018)`` on the LuGre plant.

    References
    ----------
    Paper section 4 (the fixed-model comparison, misidentified parameters of Table 2).
    """

    kind: Literal["fixed"] = "fixed"
    friction: Annotated[Coulomb | StribeckViscous, Field(discriminator="model")]

    def kernel_code(self) -> int:
        return CODE_FIXED

    def kernel_params(self, J_plant: float) -> tuple[float, float, float, float, float]:
        Fc, Fs, ws, Fv, _, _ = self.friction.kernel_params()
        return (Fc, Fs, ws, Fv, J_plant)

    def initial_state(self) -> tuple[float, float]:
        return (0.0, 0.0)


@COMPENSATORS.register("adaptive")
class AdaptiveObserver(Params):
    """The paper's adaptive Coulomb friction observer, eqs. (2), (3), (12).

    ``w_hat' = -a_c_hat sgn(w) + K (w - w_hat) + u / J``,
    ``a_c_hat' = -L (w - w_hat) sgn(w)``, ``F_hat = J a_c_hat sgn(w)``.

    Parameters
    ----------
    K : float
        Velocity-observer gain, 1/s, ``K > 0``. Paper: 72.
    L : float
        Adaptation gain, 1/s², ``L > 0``. Paper: 1296. By (62)–(63),
        ``L = wn^2`` and ``K = 2 zeta wn``.
    w_hat0 : float
        Initial velocity estimate, rad/s.
    a_c_hat0 : float
        Initial Coulomb-coefficient estimate, rad/s².
    J : float or None
        The observer's inertia, kg·m², ``J > 0``; None uses the plant's.

    References
    ----------
    Paper eqs. (2), (3), (12).
    """

    kind: Literal["adaptive"] = "adaptive"
    K: float = Field(gt=0, description="velocity-observer gain, 1/s (> 0)")
    L: float = Field(gt=0, description="adaptation gain, 1/s² (> 0)")
    w_hat0: float = Field(default=0.0, description="initial velocity estimate, rad/s")
    a_c_hat0: float = Field(default=0.0, description="initial a_c estimate, rad/s²")
    J: float | None = Field(default=None, gt=0, description="observer inertia, kg·m² (> 0)")

    def kernel_code(self) -> int:
        return CODE_ADAPTIVE

    def kernel_params(self, J_plant: float) -> tuple[float, float, float, float, float]:
        return (self.K, self.L, 0.0, 0.0, self.J if self.J is not None else J_plant)

    def initial_state(self) -> tuple[float, float]:
        return (self.w_hat0, self.a_c_hat0)


@COMPENSATORS.register("friedland-park")
class FriedlandPark(Params):
    """Friedland–Park Coulomb observer (Friedland & Park, 1992), paper (56)–(57).

    ``a_c_hat = z - g(w)``, ``z' = g'(w) (u/J - a_c_hat sgn(w))``, ``g(w) = k |w|^mu``,
    so that ``e_a' = -k mu |w|^(mu-1) e_a`` on the Coulomb plant (59).

    The paper's (56) prints ``z' = g'(w) u / J`` without the ``- a_c_hat sgn(w)`` term;
    without it the error dynamics (59) do not follow, so the original observer is used.

    Parameters
    ----------
    k : float
        Gain, ``k > 0`` (units make ``k |w|^mu`` an acceleration, rad/s²).
    mu : float
        Exponent, ``mu >= 1`` (``g'`` is unbounded at ``w = 0`` for ``mu < 1``).
    a_c_hat0 : float
        Initial estimate, rad/s².
    J : float or None
        The observer's inertia, kg·m², ``J > 0``; None uses the plant's.

    References
    ----------
    Friedland, B. & Park, Y.-J. (1992), "On adaptive friction compensation", IEEE Trans.
    Automatic Control 37(10); paper eqs. (56)–(59).
    """

    kind: Literal["friedland-park"] = "friedland-park"
    k: float = Field(gt=0, description="gain of g(w) = k|w|^mu (> 0)")
    mu: float = Field(ge=1, description="exponent of g(w) = k|w|^mu (>= 1)")
    a_c_hat0: float = Field(default=0.0, description="initial a_c estimate, rad/s²")
    J: float | None = Field(default=None, gt=0, description="observer inertia, kg·m² (> 0)")

    def kernel_code(self) -> int:
        return CODE_FRIEDLAND_PARK

    def kernel_params(self, J_plant: float) -> tuple[float, float, float, float, float]:
        return (self.k, self.mu, 0.0, 0.0, self.J if self.J is not None else J_plant)

    def initial_state(self) -> tuple[float, float]:
        # z(0) = a_c_hat0 + g(w0); the engine adds g(w0) for the plant's w0.
        return (self.a_c_hat0, 0.0)


AnyCompensator = Annotated[
    NoCompensation | FixedCompensation | AdaptiveObserver | FriedlandPark,
    Field(discriminator="kind"),
]
