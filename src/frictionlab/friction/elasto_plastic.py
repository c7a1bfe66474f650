"""The elasto-plastic friction model of Dupont, Hayward, Armstrong and Altpeter (2002).

LuGre's bristle law with a breakaway function ``alpha(z, w)`` in front of its
nonlinear term: below the breakaway deflection ``z_ba`` the contact is purely elastic
(no drift under small oscillating loads, which LuGre shows), and between ``z_ba`` and
the steady deflection ``z_ss(w) = h(w)/sigma0`` it turns plastic along a sine.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal, NamedTuple

import numpy as np
from pydantic import Field, model_validator

from frictionlab._block import BlockKernel, State, block_function, sgn
from frictionlab.friction.models import FRICTION_MODELS, _StribeckParams
from frictionlab.plant import Plant

__all__ = ["ElastoPlastic"]


@block_function
def _breakaway(z, w, z_ba, z_max):
    """Dupont et al.'s ``alpha(z, w)``: 0 elastic, 1 plastic, a sine between."""
    if sgn(w) != sgn(z):
        return 0.0  # unloading (or at rest): elastic
    m = abs(z)
    if m <= z_ba:
        return 0.0
    if m >= z_max:
        return 1.0
    return 0.5 * math.sin(math.pi * (m - 0.5 * (z_max + z_ba)) / (z_max - z_ba)) + 0.5


class ElastoPlasticParams(NamedTuple):
    """The numbers of :func:`_elasto_plastic_force`."""

    Fc: float  # N·m
    dF: float  # Fs - Fc, N·m
    inv_ws: float  # s/rad
    Fv: float  # N·m·s/rad
    sigma0: float  # N·m/rad
    sigma1: float  # N·m·s/rad
    z_ba: float  # rad
    inv_sigma0: float  # rad/(N·m)


@block_function
def _elasto_plastic_force(p, a, s, w, u):
    """Torque and ``z'`` at the bristle deflection ``z``."""
    (z,) = s
    x = w * p.inv_ws
    h = p.Fc + p.dF * math.exp(-(x * x))
    alpha = _breakaway(z, w, p.z_ba, h * p.inv_sigma0)
    dz = w - alpha * p.sigma0 * abs(w) * z / h
    return p.sigma0 * z + p.sigma1 * dz + p.Fv * w, (dz,)


@FRICTION_MODELS.register("elasto-plastic")
class ElastoPlastic(_StribeckParams):
    """Elasto-plastic friction (Dupont et al., 2002): LuGre with a breakaway deflection.

    ``z' = w (1 - alpha(z, w) z / z_ss(w))``, ``z_ss(w) = h(w) sgn(w) / sigma0``,
    ``F = sigma0 z + sigma1 z' + Fv w``, ``h(w) = Fc + (Fs - Fc) exp(-(w/ws)^2)``;

    with ``z_max(w) = |z_ss(w)| = h(w)/sigma0`` and, where ``sgn(z) = sgn(w)``,
    ``alpha = 0`` for ``|z| <= z_ba``, ``alpha = 1`` for ``|z| >= z_max``, and between

    ``alpha = ½ sin(pi (|z| - (z_max + z_ba)/2) / (z_max - z_ba)) + ½``;

    ``alpha = 0`` where ``sgn(z) != sgn(w)`` (unloading is elastic). So
    ``z' = w - alpha sigma0 |w| z / h(w)``: LuGre's (74) for ``alpha = 1``.

    Parameters
    ----------
    Fc : float
        Coulomb torque, N·m, ``Fc > 0``.
    Fs : float
        Stiction torque, N·m, ``Fs >= Fc``.
    ws : float
        Stribeck velocity, rad/s, ``ws > 0``.
    Fv : float
        Viscous coefficient (the paper's ``sigma2``), N·m·s/rad, ``Fv >= 0``.
    sigma0 : float
        Contact stiffness, N·m/rad, ``sigma0 > 0``.
    sigma1 : float
        Contact damping, N·m·s/rad, ``sigma1 >= 0``.
    z_ba : float
        Breakaway deflection, rad, ``0 < z_ba < Fc/sigma0`` (below the smallest
        ``z_max``, as the paper requires).
    z0 : float
        Initial deflection, rad.

    Notes
    -----
    In steady sliding ``z = z_ss(w)`` and :meth:`force` is the static map (77). As for
    LuGre, ``F w >= d/dt(sigma0 z²/2)`` (passive) while ``sigma1 |w| <= 4 h(w)``.

    References
    ----------
    Dupont, P., Hayward, V., Armstrong, B. & Altpeter, F. (2002), "Single state
    elastoplastic friction models", IEEE Trans. Automatic Control 47(5), 787–792.

    Examples
    --------
    >>> from frictionlab.friction import ElastoPlastic
    >>> m = ElastoPlastic(Fc=0.285, Fs=0.335, ws=0.01, sigma0=3.5e4, sigma1=0.1, z_ba=4e-6)
    >>> F, (dz,) = m.block_force(w=0.01, z=2e-6)  # elastic: z' = w
    >>> round(F, 12), dz
    (0.071, 0.01)
    """

    model: Literal["elasto-plastic"] = "elasto-plastic"
    Fc: float = Field(gt=0, description="Coulomb torque, N·m (> 0)")
    sigma0: float = Field(gt=0, description="contact stiffness, N·m/rad (> 0)")
    sigma1: float = Field(ge=0, description="contact damping, N·m·s/rad (>= 0)")
    z_ba: float = Field(gt=0, description="breakaway deflection, rad (> 0, < Fc/sigma0)")
    z0: float = Field(default=0.0, description="initial deflection, rad")

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "_elasto_plastic_force"})

    def presliding_range(self) -> float:
        """``Fc/sigma0``, rad: the contact deflection at the Coulomb level."""
        return self.Fc / self.sigma0

    @model_validator(mode="after")
    def _breakaway_below_the_elastic_limit(self) -> ElastoPlastic:
        limit = self.Fc / self.sigma0
        if self.z_ba >= limit:
            raise ValueError(
                f"z_ba (breakaway deflection, {self.z_ba} rad) must be < Fc/sigma0 "
                f"= {limit} rad (the smallest steady deflection)"
            )
        return self

    def block_force(self, w: float, z: float) -> tuple[float, tuple[float]]:
        """``(F, (z',))`` at velocity ``w`` (rad/s) and deflection ``z`` (rad)."""
        return _elasto_plastic_force(self.block_params(None), (), (z,), w, 0.0)

    def block_states(self) -> tuple[State, ...]:
        """The deflection ``z``."""
        return (State("z", "rad", "elasto-plastic contact deflection"),)

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """``(z0,)``."""
        return (self.z0,)

    def block_params(self, plant: Plant | None) -> ElastoPlasticParams:
        """``(Fc, Fs - Fc, 1/ws, Fv, sigma0, sigma1, z_ba, 1/sigma0)``."""
        return ElastoPlasticParams(
            self.Fc,
            self.Fs - self.Fc,
            1.0 / self.ws,
            self.Fv,
            self.sigma0,
            self.sigma1,
            self.z_ba,
            1.0 / self.sigma0,
        )

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """None."""
        return ()
