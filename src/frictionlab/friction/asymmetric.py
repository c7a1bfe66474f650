"""Asymmetric Coulomb + viscous friction with a constant offset.

Static (no state). Its parameters are, one for one, what the multi-parameter observer
estimates with the regressor terms ``coulomb_positive``, ``coulomb_negative``,
``viscous`` and ``offset`` (``docs/multi-parameter-observer.md``, ``REGRESSOR_TERMS``).
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field

from frictionlab._block import BlockKernel, State, block_function
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel
from frictionlab.plant import Plant

__all__ = ["AsymmetricCoulomb"]


class AsymmetricParams(NamedTuple):
    """The numbers of :func:`_asymmetric_force`."""

    Fc_pos: float  # N·m
    Fc_neg: float  # N·m
    Fv: float  # N·m·s/rad
    F0: float  # N·m


@block_function
def _asymmetric_force(p, a, s, w, u):
    """Direction-dependent Coulomb levels, viscous term and offset; no state."""
    F = p.Fv * w + p.F0
    if w > 0.0:
        F += p.Fc_pos
    elif w < 0.0:
        F -= p.Fc_neg
    return F, ()


@FRICTION_MODELS.register("asymmetric")
class AsymmetricCoulomb(FrictionModel):
    """Coulomb friction with a level per direction, viscous friction and an offset.

    ``F(w) = Fc_pos [w > 0] - Fc_neg [w < 0] + Fv w + F0``; ``F(0) = F0``.

    This is ``J phi(w)' theta`` of the multi-parameter observer with the regressor
    ``phi = ([w > 0], -[w < 0], w, 1)`` (terms ``coulomb_positive``,
    ``coulomb_negative``, ``viscous``, ``offset``), so the observer's estimates are
    this model's ``(Fc_pos, Fc_neg, Fv, F0)`` in the same signs. One viscous coefficient
    for both directions, as the observer has one ``viscous`` term: a coefficient per
    direction would be a parameter no estimate maps to.

    Parameters
    ----------
    Fc_pos : float
        Coulomb level for ``w > 0``, N·m, ``Fc_pos >= 0`` (friction ``+Fc_pos``).
    Fc_neg : float
        Coulomb level for ``w < 0``, N·m, ``Fc_neg >= 0`` (friction ``-Fc_neg``).
    Fv : float
        Viscous coefficient, N·m·s/rad, ``Fv >= 0``.
    F0 : float
        Constant offset (a load torque such as gravity on a tilted axis), N·m, any sign.

    Notes
    -----
    While the axis moves, ``[w > 0] + [w < 0] = 1``: the model equals
    ``(Fc_pos + F0) [w > 0] - (Fc_neg - F0) [w < 0] + Fv w``, so moving data show only
    ``Fc_pos + F0`` and ``Fc_neg - F0`` (the observer refuses ``offset`` with both
    per-direction terms for that reason). ``F0`` is separable only through samples at
    rest. :attr:`coulomb_level` is the mean level ``(Fc_pos + Fc_neg)/2``: what the
    paper's single-term observer (``sgn(w)``) tends to under symmetric motion.

    References
    ----------
    ``docs/multi-parameter-observer.md``, section 1 (the regressor); Armstrong-Hélouvry,
    B., Dupont, P. & Canudas de Wit, C. (1994), "A survey of models, analysis tools and
    compensation methods for the control of machines with friction", Automatica 30(7),
    1083–1138 (asymmetric friction).

    Examples
    --------
    >>> from frictionlab.friction import AsymmetricCoulomb
    >>> m = AsymmetricCoulomb(Fc_pos=0.3, Fc_neg=0.2, Fv=0.01, F0=0.05)
    >>> # -0.2 - 0.01 + 0.05, the offset 0.05 at rest, 0.3 + 0.01 + 0.05:
    >>> [round(float(f), 12) for f in m.force([-1.0, 0.0, 1.0])]
    [-0.16, 0.05, 0.36]
    """

    model: Literal["asymmetric"] = "asymmetric"
    Fc_pos: float = Field(ge=0, description="Coulomb level for w > 0, N·m (>= 0)")
    Fc_neg: float = Field(ge=0, description="Coulomb level for w < 0, N·m (>= 0)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")
    F0: float = Field(default=0.0, description="constant offset, N·m (any sign)")

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "_asymmetric_force"})

    @property
    def coulomb_level(self) -> float:
        """Mean Coulomb level ``(Fc_pos + Fc_neg)/2``, N·m."""
        return 0.5 * (self.Fc_pos + self.Fc_neg)

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        """Friction torque at velocity ``w`` (rad/s), N·m."""
        w = np.asarray(w, dtype=float)
        coulomb = np.where(w > 0, self.Fc_pos, 0.0) - np.where(w < 0, self.Fc_neg, 0.0)
        return coulomb + self.Fv * w + self.F0

    def block_force(self, w: float, u: float = 0.0) -> tuple[float, tuple[()]]:
        """``(F, ())`` of the block function at velocity ``w`` (rad/s), applied torque ``u``."""
        return _asymmetric_force(self.block_params(None), (), (), w, u)

    def block_states(self) -> tuple[State, ...]:
        """None: the model is static."""
        return ()

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """None: the model is static."""
        return ()

    def block_params(self, plant: Plant | None) -> AsymmetricParams:
        """``(Fc_pos, Fc_neg, Fv, F0)``."""
        return AsymmetricParams(self.Fc_pos, self.Fc_neg, self.Fv, self.F0)

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """None."""
        return ()
