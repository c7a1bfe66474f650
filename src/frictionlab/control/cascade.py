"""A drive's cascade position loop: P position controller, P or PI velocity controller.

The loop many servo drives close around an axis, and the one the EMPS record was logged
inside (Janot, Gautier & Brunot 2019): the position error sets a velocity demand, the
velocity error (against the **measured** velocity, not the derivative of the error)
sets the torque,

    v_d = kp (r − θ),    u = kv (v_d − θ') + ki ∫ (v_d − θ') dt,

with ``ki = 0`` (the default) the P–P cascade ``u = kv (kp (r − θ) − θ')`` of EMPS.
Output-error identification in closed loop (DIDIM,
:func:`frictionlab.estimation.fit_output_error` with
:class:`~frictionlab.estimation.ClosedLoop`) simulates the axis inside this loop with
the log's own reference as a :class:`~frictionlab.sim.reference.Sampled` reference.
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

from pydantic import Field

from frictionlab._block import BlockKernel, State, block_function
from frictionlab._params import Params
from frictionlab.control._sampling import sample_time_field

__all__ = ["Cascade"]


class CascadeParams(NamedTuple):
    """The numbers of :func:`cascade_control`."""

    kp: float  # 1/s
    kv: float  # N·m·s/rad
    ki: float  # N·m/rad
    offset: float  # N·m


@block_function
def cascade_control(p, s, r, r_dot, theta, w):
    """``s = (∫ (v_d − w) dt,)``; ``u_p = u − offset``."""
    (cascade_integral,) = s
    e = r - theta
    ev = p.kp * e - w
    return p.kv * ev + p.ki * cascade_integral - p.offset, e, r, (ev,)


@block_function
def cascade_error(p, s, r, theta):
    """The position error ``e = r − θ``."""
    return r - theta


class Cascade(Params):
    """Cascade position loop: ``u = kv (kp (r − θ) − θ') + ki ∫ (kp (r − θ) − θ') dt``.

    The plant receives ``u − offset`` (the constant torque the axis feels beside
    friction, as in :class:`~frictionlab.control.OpenLoop`); the recorded control torque
    ``u`` of the run is that, so the drive's own output is ``u + offset``.

    Parameters
    ----------
    kp : float
        Position gain, 1/s (velocity demand per position error), ``kp > 0``.
    kv : float
        Velocity gain, N·m·s/rad (N·s/m on a linear axis), ``kv > 0``.
    ki : float
        Integral gain of the velocity controller, N·m/rad (N/m), ``ki >= 0``; 0 (the
        default) is a P velocity controller.
    offset : float
        Constant load torque, N·m (N), any sign.
    sample_time : float or None
        Sample time, s, ``> 0``, of a sampled controller; None: continuous.

    Examples
    --------
    >>> from frictionlab.control import Cascade
    >>> Cascade(kp=160.18, kv=35.15 * 243.45).block_params(None)
    CascadeParams(kp=160.18, kv=8557.2675, ki=0.0, offset=0.0)

    References
    ----------
    ``docs/blocks.md`` (the controller's roles); ``docs/measured-data.md`` (output
    error in closed loop); Janot, Gautier & Brunot (2019), the EMPS benchmark.
    """

    kind: Literal["cascade"] = "cascade"
    kp: float = Field(gt=0, allow_inf_nan=False, description="position gain, 1/s (> 0)")
    kv: float = Field(gt=0, allow_inf_nan=False, description="velocity gain, N·m·s/rad (> 0)")
    ki: float = Field(default=0.0, ge=0, allow_inf_nan=False,
                      description="velocity integral gain, N·m/rad (>= 0)")  # fmt: skip
    offset: float = Field(default=0.0, allow_inf_nan=False,
                          description="constant load torque, N·m (any sign)")  # fmt: skip
    sample_time: float | None = sample_time_field()

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"control": "cascade_control", "error": "cascade_error"}
    )

    def resolve(self, J: float) -> Cascade:
        """This block (the gains do not depend on the plant)."""
        return self

    def block_states(self) -> tuple[State, ...]:
        """The integral of the velocity error (unused, but kept, when ``ki = 0``)."""
        return (State("cascade_integral", "rad", "integral of kp (r - theta) - w"),)

    def block_initial(self, plant) -> tuple[float, ...]:
        return (0.0,)

    def block_params(self, plant) -> CascadeParams:
        return CascadeParams(self.kp, self.kv, self.ki, self.offset)
