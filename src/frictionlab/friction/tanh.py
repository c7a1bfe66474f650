"""Smooth Stribeck friction as Simscape's Rotational Friction block defines it.

Static (no state) and smooth everywhere: ``tanh`` replaces ``sgn`` and a Gaussian-shaped
hump gives the breakaway peak, so an integrator meets no switch at ``w = 0``.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, model_validator

from frictionlab._block import BlockKernel, State, block_function
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel
from frictionlab.plant import Plant

__all__ = ["SmoothStribeck"]

_SQRT_2E = math.sqrt(2.0 * math.e)


class TanhParams(NamedTuple):
    """The numbers of :func:`_tanh_force`."""

    peak: float  # sqrt(2e)(Fbrk - Fc), N·m
    inv_w_St: float  # s/rad
    Fc: float  # N·m
    inv_w_Coul: float  # s/rad
    Fv: float  # N·m·s/rad


@block_function
def _tanh_force(p, a, s, w, u):
    """The smooth breakaway curve; no state."""
    x = w * p.inv_w_St
    return p.peak * math.exp(-(x * x)) * x + p.Fc * math.tanh(w * p.inv_w_Coul) + p.Fv * w, ()


@FRICTION_MODELS.register("tanh")
class SmoothStribeck(FrictionModel):
    """Smooth Stribeck + Coulomb + viscous friction (Simscape Rotational Friction).

    ``F = sqrt(2e) (Fbrk - Fc) exp(-(w/w_St)^2) (w/w_St) + Fc tanh(w/w_Coul) + Fv w``

    with the Stribeck velocity threshold ``w_St = w_brk sqrt(2)`` and the Coulomb
    velocity threshold ``w_Coul = w_brk / 10``. The Stribeck term peaks at ``w = w_brk``
    with the value ``Fbrk - Fc``, where ``tanh(10) = 1 - 4e-9``: the torque there is
    ``Fbrk + Fv w_brk`` to 4e-9 relative.

    Parameters
    ----------
    Fc : float
        Coulomb torque (Simscape's ``T_C``), N·m, ``Fc >= 0``.
    Fbrk : float
        Breakaway torque (``T_brk``, Coulomb + Stribeck), N·m, ``Fbrk >= Fc``.
    w_brk : float
        Breakaway velocity (``ω_brk``), rad/s, ``w_brk > 0``.
    Fv : float
        Viscous coefficient (``f``), N·m·s/rad, ``Fv >= 0``.

    References
    ----------
    MathWorks, Simscape Foundation Library, "Rotational Friction" block reference
    (https://www.mathworks.com/help/simscape/ref/rotationalfriction.html), after
    Armstrong, B. & Canudas de Wit, C. (1996), "Friction modeling and compensation",
    The Control Handbook, CRC Press.

    Examples
    --------
    >>> from frictionlab.friction import SmoothStribeck
    >>> m = SmoothStribeck(Fc=0.285, Fbrk=0.335, w_brk=0.01, Fv=0.018)
    >>> float(m.force(0.0))
    0.0
    >>> round(float(m.force(0.01)), 6)  # Fbrk + Fv w_brk at the peak
    0.33518
    """

    model: Literal["tanh"] = "tanh"
    Fc: float = Field(ge=0, description="Coulomb torque, N·m (>= 0)")
    Fbrk: float = Field(ge=0, description="breakaway torque, N·m (>= Fc)")
    w_brk: float = Field(gt=0, description="breakaway velocity, rad/s (> 0)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "_tanh_force"})

    @model_validator(mode="after")
    def _breakaway_above_coulomb(self) -> SmoothStribeck:
        if self.Fbrk < self.Fc:
            raise ValueError(
                f"Fbrk (breakaway, {self.Fbrk} N·m) must be >= Fc (Coulomb, {self.Fc} N·m)"
            )
        return self

    @property
    def coulomb_level(self) -> float:
        """Coulomb torque ``Fc``, N·m."""
        return self.Fc

    @property
    def w_St(self) -> float:
        """Stribeck velocity threshold ``w_brk sqrt(2)``, rad/s."""
        return self.w_brk * math.sqrt(2.0)

    @property
    def w_Coul(self) -> float:
        """Coulomb velocity threshold ``w_brk / 10``, rad/s."""
        return self.w_brk / 10.0

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        """Friction torque at velocity ``w`` (rad/s), N·m."""
        w = np.asarray(w, dtype=float)
        x = w / self.w_St
        stribeck = _SQRT_2E * (self.Fbrk - self.Fc) * np.exp(-(x**2)) * x
        return stribeck + self.Fc * np.tanh(w / self.w_Coul) + self.Fv * w

    def block_force(self, w: float, u: float = 0.0) -> tuple[float, tuple[()]]:
        """``(F, ())`` of the block function at velocity ``w`` (rad/s), applied torque ``u``."""
        return _tanh_force(self.block_params(None), (), (), w, u)

    def block_states(self) -> tuple[State, ...]:
        """None: the model is static."""
        return ()

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """None: the model is static."""
        return ()

    def block_params(self, plant: Plant | None) -> TanhParams:
        """``(sqrt(2e)(Fbrk - Fc), 1/w_St, Fc, 1/w_Coul, Fv)``."""
        return TanhParams(
            _SQRT_2E * (self.Fbrk - self.Fc),
            1.0 / self.w_St,
            self.Fc,
            1.0 / self.w_Coul,
            self.Fv,
        )

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """None."""
        return ()
