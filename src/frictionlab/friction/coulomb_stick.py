"""Coulomb friction with an exact stick phase: the velocity is held at zero, not chattered.

The paper's Coulomb model ``F = Fc sgn(w)`` has no rest: at ``w = 0`` a fixed-step
integrator makes the velocity chatter around zero at the step rate, and the hold error
then depends on the step (its RMS changes 22 % between 1 and 0.5 µs). This model is the
same in motion and sticks exactly: while the axis is at rest and the torque the rest of
the loop applies stays at or below the breakaway level, ``|u| <= Fs``, the friction
balances it (``F = u``) and ``w`` is held at exactly 0; breakaway (``|u|`` exceeding
``Fs``) and stopping (``w`` reaching 0 with ``|u| <= Fs``) are located inside the step
as events and the step is restarted there (``frictionlab.sim.loops``).
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, model_validator

from frictionlab._block import BlockKernel, block_function
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel, coulomb_force

__all__ = ["CoulombStick"]


class CoulombStickParams(NamedTuple):
    """The numbers of :func:`~frictionlab.friction.models.coulomb_force` and the breakaway."""

    Fc: float  # N·m
    Fv: float  # N·m·s/rad
    Fs: float  # breakaway, N·m


@block_function
def coulomb_stick_breakaway(p):
    """The breakaway torque ``Fs``, N·m."""
    return p.Fs


@FRICTION_MODELS.register("coulomb-stick")
class CoulombStick(FrictionModel):
    """Coulomb + viscous friction with an exact stick phase.

    In motion ``F = Fc sgn(w) + Fv w``. At rest (``w = 0``) the axis stays at rest, with
    ``F = u``, while ``|u| <= Fs``; it breaks away when ``|u|`` exceeds ``Fs``. Stopping
    is the event ``w = 0``: if there ``|u| <= Fs``, the axis sticks.

    Parameters
    ----------
    Fc : float
        Coulomb torque in motion, N·m, ``Fc >= 0``. Table 2: 0.285.
    Fs : float or None
        Breakaway (static) torque, N·m, ``Fs >= Fc``; None: ``Fs = Fc``, the paper's
        Coulomb level at rest too.
    Fv : float
        Viscous coefficient, N·m·s/rad, ``Fv >= 0``.

    References
    ----------
    Karnopp, D. (1985), "Computer simulation of stick-slip friction in mechanical dynamic
    systems", ASME J. Dyn. Syst. Meas. Control 107(1) (the stick condition); Olsson, H.,
    Åström, K. J., Canudas de Wit, C., Gäfvert, M. & Lischinsky, P. (1998), "Friction
    models and friction compensation", Eur. J. Control 4(3), section 3 (Coulomb friction
    with stiction as a set-valued map at rest).

    Examples
    --------
    >>> import frictionlab as fl
    >>> fl.friction.CoulombStick(Fc=0.285).breakaway
    0.285
    """

    model: Literal["coulomb-stick"] = "coulomb-stick"
    Fc: float = Field(ge=0, description="Coulomb torque in motion, N·m (>= 0)")
    Fs: float | None = Field(default=None, ge=0, description="breakaway torque, N·m (>= Fc)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"force": coulomb_force, "stick": "coulomb_stick_breakaway"}
    )

    @model_validator(mode="after")
    def _breakaway_above_coulomb(self) -> CoulombStick:
        if self.Fs is not None and self.Fs < self.Fc:
            raise ValueError(f"Fs (breakaway, {self.Fs} N·m) must be >= Fc ({self.Fc} N·m)")
        return self

    @property
    def breakaway(self) -> float:
        """The breakaway torque, N·m (``Fs``, or ``Fc`` when ``Fs`` is not given)."""
        return self.Fc if self.Fs is None else self.Fs

    @property
    def coulomb_level(self) -> float:
        return self.Fc

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        """Friction in motion, ``Fc sgn(w) + Fv w``, N·m (0 at rest: the set-valued map's
        value with no applied torque)."""
        w = np.asarray(w, dtype=float)
        return self.Fc * np.sign(w) + self.Fv * w

    def block_params(self, plant) -> CoulombStickParams:
        return CoulombStickParams(self.Fc, self.Fv, self.breakaway)
