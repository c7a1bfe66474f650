"""Dahl's solid-friction model: a stress-strain curve in the displacement, rate independent.

One state, the deflection ``z`` (rad) with ``F = sigma0 z``: the published law is in the
force, ``dF/dx = sigma0 |1 - F sgn(w)/Fc|^alpha sgn(1 - F sgn(w)/Fc)``; in time with
``F = sigma0 z`` it is the ``z'`` below. ``z`` rather than ``F`` so that the state is a
displacement like the LuGre and elasto-plastic bristle states.
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field

from frictionlab._block import BlockKernel, State, block_function, sgn
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel
from frictionlab.plant import Plant

__all__ = ["Dahl"]


class DahlParams(NamedTuple):
    """The numbers of :func:`_dahl_force`."""

    sigma0: float  # N·m/rad
    inv_Fc: float  # 1/(N·m)
    alpha: float  # 1
    Fv: float  # N·m·s/rad


@block_function
def _dahl_force(p, a, s, w, u):
    """Dahl's torque and ``z'`` at the deflection ``z``."""
    (z,) = s
    r = 1.0 - p.sigma0 * z * sgn(w) * p.inv_Fc
    dz = w * abs(r) ** p.alpha * sgn(r)
    return p.sigma0 * z + p.Fv * w, (dz,)


@FRICTION_MODELS.register("dahl")
class Dahl(FrictionModel):
    """Dahl's dynamic friction model, in the general form with the exponent ``alpha``.

    ``z' = w |1 - sigma0 z sgn(w)/Fc|^alpha sgn(1 - sigma0 z sgn(w)/Fc)``,
    ``F = sigma0 z + Fv w``.

    ``z`` is the deflection (rad) of the contact; ``F = sigma0 z`` is the friction of
    the published model, ``dF/dx = sigma0 |1 - F sgn(w)/Fc|^alpha sgn(1 - ...)`` (the
    force depends on the path ``x``, not on the speed). In steady sliding ``z`` tends to
    ``Fc sgn(w)/sigma0`` and ``F`` to ``Fc sgn(w) + Fv w`` (:meth:`force`); at small
    displacements the model is a spring ``sigma0`` (pre-sliding hysteresis), and there is
    no stiction peak. With ``alpha = 1`` the model is LuGre with ``h = Fc``, ``sigma1 = 0``.

    Parameters
    ----------
    Fc : float
        Coulomb torque, N·m, ``Fc > 0`` (it divides in ``z'``).
    sigma0 : float
        Rest stiffness (slope of the stress-strain curve at ``F = 0``), N·m/rad,
        ``sigma0 > 0``.
    alpha : float
        Shape exponent, ``alpha > 0``; Dahl: ``alpha >= 1`` for ductile, ``0 < alpha < 1``
        for brittle materials; 1 is the usual choice.
    Fv : float
        Viscous coefficient, N·m·s/rad, ``Fv >= 0`` (not in Dahl's model; 0 by default).
    z0 : float
        Initial deflection, rad.

    Notes
    -----
    The map ``w -> F`` is passive for every ``alpha > 0``, with the storage
    ``sigma0 z²/2`` (J). With ``q = sigma0 z sgn(w)/Fc`` (dimensionless) and
    ``r = 1 - q``, ``sigma0 z w = Fc q |w|`` and ``z' = w |r|^alpha sgn(r)``, so

    ``F w - d/dt(sigma0 z²/2) = sigma0 z w (1 - |r|^alpha sgn(r)) + Fv w²
    = Fc |w| q (1 - |1-q|^alpha sgn(1-q)) + Fv w² >= 0``,

    in W (N·m times rad/s): ``q`` and ``1 - |1-q|^alpha sgn(1-q)`` have the same sign
    (both positive for ``q > 0``, both negative for ``q < 0``).

    References
    ----------
    Dahl, P. R. (1968), "A solid friction model", Technical Report TOR-0158(3107-18)-1,
    The Aerospace Corporation, El Segundo, CA. Dahl, P. R. (1976), "Solid friction
    damping of mechanical vibrations", AIAA Journal 14(12), 1675–1682. The general form
    as written by Olsson, H., Åström, K. J., Canudas de Wit, C., Gäfvert, M. &
    Lischinsky, P. (1998), "Friction models and friction compensation", European J.
    Control 4(3), 176–195.

    Examples
    --------
    >>> from frictionlab.friction import Dahl
    >>> m = Dahl(Fc=0.285, sigma0=3.5e4)
    >>> float(m.force(-1.0))
    -0.285
    >>> F, (dz,) = m.block_force(w=0.01, z=0.0)  # at rest deflection: a spring, z' = w
    >>> F, dz
    (0.0, 0.01)
    """

    model: Literal["dahl"] = "dahl"
    Fc: float = Field(gt=0, description="Coulomb torque, N·m (> 0)")
    sigma0: float = Field(gt=0, description="rest stiffness, N·m/rad (> 0)")
    alpha: float = Field(default=1.0, gt=0, description="shape exponent (> 0; 1 usual)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")
    z0: float = Field(default=0.0, description="initial deflection, rad")

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "_dahl_force"})

    def presliding_range(self) -> float:
        """``Fc/sigma0``, rad: the deflection at the Coulomb level."""
        return self.Fc / self.sigma0

    @property
    def coulomb_level(self) -> float:
        """Coulomb torque ``Fc``, N·m (the limit of ``sigma0 z`` in sliding)."""
        return self.Fc

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        """Steady-sliding torque ``Fc sgn(w) + Fv w`` at velocity ``w`` (rad/s), N·m."""
        w = np.asarray(w, dtype=float)
        return self.Fc * np.sign(w) + self.Fv * w

    def block_force(self, w: float, z: float) -> tuple[float, tuple[float]]:
        """``(F, (z',))`` at velocity ``w`` (rad/s) and deflection ``z`` (rad)."""
        return _dahl_force(self.block_params(None), (), (z,), w, 0.0)

    def block_states(self) -> tuple[State, ...]:
        """The deflection ``z``."""
        return (State("z", "rad", "Dahl deflection (F = sigma0 z)"),)

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """``(z0,)``."""
        return (self.z0,)

    def block_params(self, plant: Plant | None) -> DahlParams:
        """``(sigma0, 1/Fc, alpha, Fv)``."""
        return DahlParams(sigma0=self.sigma0, inv_Fc=1.0 / self.Fc, alpha=self.alpha, Fv=self.Fv)

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """None."""
        return ()
