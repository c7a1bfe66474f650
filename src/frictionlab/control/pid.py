"""Position controllers: PID from gains, the ITAE design of (72), the pre-filter (73)."""

from __future__ import annotations

from typing import Annotated, Literal, NamedTuple

from pydantic import Field, model_validator

from frictionlab._block import BlockKernel, State, block_function
from frictionlab._params import Params
from frictionlab.control._sampling import sample_time_field
from frictionlab.control.cascade import Cascade
from frictionlab.control.itae import itae_pid_gains
from frictionlab.control.open_loop import OpenLoop

__all__ = ["PID", "AnyController", "ITAEPID"]


class PIDParams(NamedTuple):
    """The numbers of the PID block functions."""

    Kp: float  # N·m/rad
    Ki: float  # N·m/(rad·s)
    Kd: float  # N·m·s/rad
    inv_Kd: float  # rad/(N·m·s); 0 without a derivative gain


@block_function
def pid_prefiltered(p, s, r, r_dot, theta, w):
    """PID (70) behind the pre-filter (73).

    ``Kd r_f'' + Kp r_f' + Ki r_f = Ki r``; ``u_p = Kp e + Ki xi + Kd (r_f' - w)``.
    """
    r_f, r_f_dot, pid_integral = s
    drfd = (p.Ki * (r - r_f) - p.Kp * r_f_dot) * p.inv_Kd
    e = r_f - theta
    u_p = p.Kp * e + p.Ki * pid_integral + p.Kd * (r_f_dot - w)
    return u_p, e, r_f, (r_f_dot, drfd, e)


@block_function
def pid_prefiltered_error(p, s, r, theta):
    """``e = r_f - theta``."""
    r_f, r_f_dot, pid_integral = s
    return r_f - theta


@block_function
def pid_direct(p, s, r, r_dot, theta, w):
    """PID (70) on the reference itself: ``r_f = r``; the pre-filter states stay at rest."""
    r_f, r_f_dot, pid_integral = s
    e = r - theta
    u_p = p.Kp * e + p.Ki * pid_integral + p.Kd * (r_dot - w)
    return u_p, e, r, (0.0, 0.0, e)


@block_function
def pid_direct_error(p, s, r, theta):
    """``e = r - theta``."""
    return r - theta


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
        ``H(s) = Ki / (Kd s² + Kp s + Ki)``; needs ``Kd > 0`` and ``Ki > 0``.
    sample_time : float or None
        Sample time, s, ``> 0``, of a sampled controller (zero-order hold on ``u``,
        ``docs/sampled-control.md``); None (the default): continuous.

    References
    ----------
    Paper eqs. (67), (70), (73).
    """

    kind: Literal["pid"] = "pid"
    Kp: float = Field(ge=0, description="proportional gain, N·m/rad (>= 0)")
    Ki: float = Field(ge=0, description="integral gain, N·m/(rad·s) (>= 0)")
    Kd: float = Field(ge=0, description="derivative gain, N·m·s/rad (>= 0)")
    prefilter: bool = True
    sample_time: float | None = sample_time_field()

    @model_validator(mode="after")
    def _prefilter_needs_gains(self) -> PID:
        if self.prefilter and (self.Kd <= 0 or self.Ki <= 0):
            raise ValueError("the pre-filter (73) needs Kd > 0 and Ki > 0; set prefilter=false")
        return self

    @classmethod
    def itae(
        cls, J: float, wn: float, *, prefilter: bool = True, sample_time: float | None = None
    ) -> PID:
        """PID tuned by the third-order ITAE prototype, eq. (72).

        Parameters
        ----------
        J : float
            Inertia, kg·m², ``J > 0``.
        wn : float
            Closed-loop natural frequency, rad/s, ``wn > 0``.
        prefilter : bool
            Use the pre-filter (73).
        sample_time : float or None
            Sample time, s, of a sampled controller (``docs/sampled-control.md``).
        """
        Kp, Ki, Kd = itae_pid_gains(J, wn)
        return cls(Kp=Kp, Ki=Ki, Kd=Kd, prefilter=prefilter, sample_time=sample_time)

    def resolve(self, J: float) -> PID:
        """This controller (gains do not depend on the plant)."""
        return self

    @property
    def kernel(self) -> BlockKernel:
        """The compiled functions (``docs/blocks.md``): with or without the pre-filter."""
        if self.prefilter:
            return _PREFILTERED
        return _DIRECT

    def block_states(self) -> tuple[State, ...]:
        """``r_f``, ``r_f'`` (the pre-filter (73)) and the integral of ``e``."""
        return (
            State("r_f", "rad", "pre-filtered reference (73)"),
            State("r_f_dot", "rad/s", "its rate"),
            State("pid_integral", "rad·s", "integral of e"),
        )

    def block_initial(self, plant) -> tuple[float, ...]:
        # The pre-filter starts at rest at the plant's initial position, as a transfer
        # function block with zero initial state does for theta0 = 0.
        return (plant.theta0, 0.0, 0.0)

    def block_params(self, plant) -> PIDParams:
        return PIDParams(self.Kp, self.Ki, self.Kd, 1.0 / self.Kd if self.Kd > 0 else 0.0)


_PREFILTERED = BlockKernel(
    __name__, {"control": "pid_prefiltered", "error": "pid_prefiltered_error"}
)
_DIRECT = BlockKernel(__name__, {"control": "pid_direct", "error": "pid_direct_error"})


class ITAEPID(Params):
    """A PID specified by its ITAE bandwidth; gains follow from the plant's ``J`` by (72).

    Parameters
    ----------
    wn : float
        Closed-loop natural frequency, rad/s, ``wn > 0``.
    prefilter : bool
        Use the pre-filter (73).
    sample_time : float or None
        Sample time, s, ``> 0``, of a sampled controller; None: continuous.

    References
    ----------
    Paper eqs. (71)–(73); Graham & Lathrop (1953).
    """

    kind: Literal["itae"] = "itae"
    wn: float = Field(gt=0, description="closed-loop natural frequency, rad/s (> 0)")
    prefilter: bool = True
    sample_time: float | None = sample_time_field()

    def resolve(self, J: float) -> PID:
        """The :class:`PID` with the gains of (72) for inertia ``J`` (kg·m²)."""
        return PID.itae(J, self.wn, prefilter=self.prefilter, sample_time=self.sample_time)


AnyController = Annotated[PID | ITAEPID | OpenLoop | Cascade, Field(discriminator="kind")]
"""The controllers a scenario holds, by ``kind``: ``pid``, ``itae``, ``open-loop``, ``cascade``."""
