"""Karnopp friction: a stick band around zero velocity, Coulomb + viscous outside it.

A static model (no state). Inside the band ``|w| < dv`` the friction balances the torque
the rest of the loop applies, up to the stiction level; outside it is Coulomb + viscous.
The block's ``force`` function reads that applied torque ``u`` (``docs/blocks.md``).
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field

from frictionlab._block import BlockKernel, State, block_function, sgn
from frictionlab.friction.models import FRICTION_MODELS, FrictionWithStiction
from frictionlab.plant import Plant

__all__ = ["Karnopp"]


class KarnoppParams(NamedTuple):
    """The numbers of :func:`_karnopp_force`."""

    Fc: float  # N·m
    Fs: float  # N·m
    Fv: float  # N·m·s/rad
    dv: float  # rad/s


@block_function
def _karnopp_force(p, a, s, w, u):
    """Karnopp's friction torque; no state."""
    if abs(w) < p.dv:
        # Stick band: the friction takes up the applied torque, at most Fs either way.
        F = u
        if u > p.Fs:
            F = p.Fs
        elif u < -p.Fs:
            F = -p.Fs
        return F, ()
    return p.Fc * sgn(w) + p.Fv * w, ()


@block_function
def _karnopp_switch(p, a, s, w):
    """The band edges ``(w - dv, w + dv)``: ``force`` jumps where either changes sign."""
    return w - p.dv, w + p.dv


@FRICTION_MODELS.register("karnopp")
class Karnopp(FrictionWithStiction):
    """Karnopp's stick-band friction model.

    ``F(w, u) = clip(u, -Fs, Fs)``            for ``|w| < dv`` (stick band),
    ``F(w, u) = Fc sgn(w) + Fv w``             for ``|w| >= dv``.

    ``u`` is the torque applied to the axis apart from friction. In the band the
    acceleration is zero while ``|u| <= Fs`` (the axis keeps the small velocity it
    entered with: Karnopp's model does not set it to zero), and the net torque is
    ``u - Fs sgn(u)`` beyond; outside the band the friction does not depend on ``u``.

    Parameters
    ----------
    Fc : float
        Coulomb torque, N·m, ``Fc >= 0``.
    Fs : float
        Stiction (break-away) torque, N·m, ``Fs >= Fc``.
    Fv : float
        Viscous coefficient, N·m·s/rad, ``Fv >= 0``.
    dv : float
        Half-width of the stick band, rad/s, ``dv > 0``.

    Notes
    -----
    :meth:`force` is the map at a given applied torque (``u = 0`` by default, so zero
    inside the band). The model has no state; a closed loop reads ``u`` at each stage.

    References
    ----------
    Karnopp, D. (1985), "Computer simulation of stick-slip friction in mechanical
    dynamic systems", ASME J. Dynamic Systems, Measurement, and Control 107(1), 100–103.

    Examples
    --------
    >>> from frictionlab.friction import Karnopp
    >>> m = Karnopp(Fc=0.285, Fs=0.335, Fv=0.018, dv=1e-3)
    >>> round(float(m.force(2.0)), 12)  # outside the band: 0.285 + 0.018 * 2
    0.321
    >>> float(m.force(0.0, u=0.2)), float(m.force(0.0, u=0.5))  # inside: balances u, up to Fs
    (0.2, 0.335)
    """

    model: Literal["karnopp"] = "karnopp"
    Fc: float = Field(ge=0, description="Coulomb torque, N·m (>= 0)")
    Fs: float = Field(ge=0, description="stiction (break-away) torque, N·m (>= Fc)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")
    dv: float = Field(gt=0, description="half-width of the stick band, rad/s (> 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"force": "_karnopp_force", "switch": "_karnopp_switch"}
    )

    @property
    def coulomb_level(self) -> float:
        """Coulomb torque ``Fc``, N·m."""
        return self.Fc

    def stick_band(self) -> tuple[float, float]:
        """``(dv, Fs)``: within ``|w| < dv`` the model balances ``u`` up to ``Fs``."""
        return (self.dv, self.Fs)

    def force(self, w: ArrayLike, u: ArrayLike = 0.0) -> NDArray[np.float64]:
        """Friction torque at velocity ``w`` (rad/s) and applied torque ``u`` (N·m), N·m."""
        w = np.asarray(w, dtype=float)
        u = np.asarray(u, dtype=float)
        slip = self.Fc * np.sign(w) + self.Fv * w
        return np.where(np.abs(w) < self.dv, np.clip(u, -self.Fs, self.Fs), slip)

    def block_force(self, w: float, u: float = 0.0) -> tuple[float, tuple[()]]:
        """``(F, ())`` of the block function at velocity ``w`` (rad/s), applied torque ``u``."""
        return _karnopp_force(self.block_params(None), (), (), w, u)

    def block_states(self) -> tuple[State, ...]:
        """None: the model is static."""
        return ()

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """None: the model is static."""
        return ()

    def block_params(self, plant: Plant | None) -> KarnoppParams:
        """``(Fc, Fs, Fv, dv)``."""
        return KarnoppParams(self.Fc, self.Fs, self.Fv, self.dv)

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """None."""
        return ()
