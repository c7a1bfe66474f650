"""Position controllers: PID from gains, the ITAE design of (72), the pre-filter (73)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from frictionlab._params import Params
from frictionlab.control.itae import itae_pid_gains

__all__ = ["PID", "AnyController", "ITAEPID"]


class PID(Params):
    """PID position controller ``u_p = Kp e + Ki ∫e dt + Kd (r_f' - w)``, ``e = r_f - theta``.

    The derivative acts on ``d/dt(r_f - theta) = r_f' - w``: both are states of the
    closed loop, so no numerical differentiation is needed.

    Parameters
    ----------
    Kp : float
        Proportional gain, N·m/rad, ``Kp >= 0``.
    Ki : float
        Integral gain, N·m/(rad·s), ``Ki >= 0``.
    Kd : float
        Derivative gain, N·m·s/rad, ``Kd >= 0``.
    prefilter : bool
        Pass the reference through the pre-filter (73),
        ``H(s) = Ki / (Kd s^2 + Kp s + Ki)``; needs ``Kd > 0`` and ``Ki > 0``.

    References
    ----------
    Paper eqs. (67), (70), (73).
    """

    kind: Literal["pid"] = "pid"
    Kp: float = Field(ge=0, description="proportional gain, N·m/rad (>= 0)")
    Ki: float = Field(ge=0, description="integral gain, N·m/(rad·s) (>= 0)")
    Kd: float = Field(ge=0, description="derivative gain, N·m·s/rad (>= 0)")
    prefilter: bool = True

    @model_validator(mode="after")
    def _prefilter_needs_gains(self) -> PID:
        if self.prefilter and (self.Kd <= 0 or self.Ki <= 0):
            raise ValueError("the pre-filter (73) needs Kd > 0 and Ki > 0; set prefilter=false")
        return self

    @classmethod
    def itae(cls, J: float, wn: float, *, prefilter: bool = True) -> PID:
        """PID tuned by the third-order ITAE prototype, eq. (72).

        Parameters
        ----------
        J : float
            Inertia, kg·m², ``J > 0``.
        wn : float
            Closed-loop natural frequency, rad/s, ``wn > 0``.
        prefilter : bool
            Use the pre-filter (73).
        """
        Kp, Ki, Kd = itae_pid_gains(J, wn)
        return cls(Kp=Kp, Ki=Ki, Kd=Kd, prefilter=prefilter)

    def resolve(self, J: float) -> PID:
        """This controller (gains do not depend on the plant)."""
        return self


class ITAEPID(Params):
    """A PID specified by its ITAE bandwidth; gains follow from the plant's ``J`` by (72).

    Parameters
    ----------
    wn : float
        Closed-loop natural frequency, rad/s, ``wn > 0``.
    prefilter : bool
        Use the pre-filter (73).

    References
    ----------
    Paper eqs. (71)–(73); Graham & Lathrop (1953).
    """

    kind: Literal["itae"] = "itae"
    wn: float = Field(gt=0, description="closed-loop natural frequency, rad/s (> 0)")
    prefilter: bool = True

    def resolve(self, J: float) -> PID:
        """The :class:`PID` with the gains of (72) for inertia ``J`` (kg·m²)."""
        return PID.itae(J, self.wn, prefilter=self.prefilter)


AnyController = Annotated[PID | ITAEPID, Field(discriminator="kind")]
