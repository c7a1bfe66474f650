"""The generalised Maxwell-slip (GMS) friction model of Al-Bender, Lampaert and Swevers.

``N`` elementary stick/slip elements in parallel (each a spring that sticks, or slides
along the Stribeck curve) plus viscous friction: pre-sliding hysteresis with
non-local memory, a Stribeck curve, and frictional lag. One state per element, so the
number of states is the instance's ``N`` (1 to :data:`GMS_MAX_ELEMENTS`).

One force function (and one switch function) for every ``N``: its per-element tuple and sum,
``tuple(... for i in range(len(s)))`` and ``sum(...)``, are unrolled by the code
generator for the instance's state count (numba cannot build a tuple whose length comes
only from an argument's type once the function is inlined); the plain-Python twin runs
them as they are.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Annotated, ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, model_validator

from frictionlab._block import BlockKernel, State, block_function, sgn
from frictionlab.friction.models import FRICTION_MODELS, FrictionWithStiction
from frictionlab.plant import Plant

__all__ = ["GMS_MAX_ELEMENTS", "GeneralizedMaxwellSlip"]

GMS_MAX_ELEMENTS = 8
"""Most elements of one model (one compiled loop per count)."""

_Positive = Annotated[float, Field(gt=0)]
_NonNegative = Annotated[float, Field(ge=0)]


class GMSParams(NamedTuple):
    """The numbers of :func:`_gms_force` (the element tables are its arrays)."""

    Fc: float  # N·m
    dF: float  # Fs - Fc, N·m
    inv_ws: float  # s/rad
    delta: float  # 1
    Fv: float  # N·m·s/rad


@block_function
def _stribeck(Fc, dF, inv_ws, delta, w):
    """``|s(w)| = Fc + (Fs - Fc) exp(-|w/ws|^delta)``, N·m."""
    return Fc + dF * math.exp(-(abs(w * inv_ws) ** delta))


@block_function
def _element_rate(a, i, z, w, h):
    """``z_i'`` of element ``i``; ``a = (k, alpha, sigma, C/k)``.

    Slipping while loaded in the direction of motion at (or past) its limit
    ``k_i |z_i| >= alpha_i h``; sticking (``z_i' = w``) otherwise.
    """
    k = a[0][i]
    if z * w > 0.0 and k * abs(z) >= a[1][i] * h:
        # dF_i/dt = sgn(w) C (alpha_i - F_i/s(w)) with F_i = k_i z_i, s(w) = sgn(w) h.
        return sgn(w) * a[3][i] * (a[1][i] - k * abs(z) / h)
    return w


@block_function
def _element_force(a, i, z, dz):
    """``k_i z_i + sigma_i z_i'``, N·m."""
    return a[0][i] * z + a[2][i] * dz


@block_function
def _gms_force(p, a, s, w, u):
    """GMS with ``len(s)`` elements: ``(F, (z_0', ...))``, unrolled per element count."""
    h = _stribeck(p.Fc, p.dF, p.inv_ws, p.delta, w)
    dz = tuple(_element_rate(a, i, s[i], w, h) for i in range(len(s)))
    F = sum(_element_force(a, i, s[i], dz[i]) for i in range(len(s)))
    return F + p.Fv * w, dz


@block_function
def _element_limit(a, i, z, w, h):
    """``k_i z_i sgn(w) - alpha_i h``: element ``i`` slips where it is ``>= 0``.

    Its sign change is the element's stick/slip switch (:func:`_element_rate`): loaded in the
    direction of motion (``z_i w > 0``) at or past its limit ``k_i |z_i| >= alpha_i h``.
    """
    return a[0][i] * z * sgn(w) - a[1][i] * h


@block_function
def _gms_switch(p, a, s, w):
    """The stick/slip switch of each of the ``len(s)`` elements (role ``switch``)."""
    h = _stribeck(p.Fc, p.dF, p.inv_ws, p.delta, w)
    return tuple(_element_limit(a, i, s[i], w, h) for i in range(len(s)))


@FRICTION_MODELS.register("gms")
class GeneralizedMaxwellSlip(FrictionWithStiction):
    """Generalised Maxwell-slip friction with ``N`` elements (Al-Bender et al., 2005).

    ``F = sum_i (k_i z_i + sigma_i z_i') + Fv w``, and for each element ``i``

    * sticking: ``z_i' = w``;
    * slipping: ``z_i' = sgn(w) (C/k_i) (alpha_i - k_i z_i / s(w))``,
      i.e. ``dF_i/dt = sgn(w) C (alpha_i - F_i/s(w))`` for the element force
      ``F_i = k_i z_i``,

    with the Stribeck curve ``s(w) = sgn(w) (Fc + (Fs - Fc) exp(-|w/ws|^delta))`` and
    ``sum_i alpha_i = 1``. An element sticks until its force reaches its share of the
    Stribeck curve, ``k_i |z_i| = alpha_i |s(w)|``, and then slips.

    Parameters
    ----------
    k : tuple of float, shape (N,)
        Element stiffnesses, N·m/rad, each ``> 0``; ``1 <= N <= 8``.
    alpha : tuple of float, shape (N,)
        Each element's share of the Stribeck curve, each ``> 0``, summing to 1.
    sigma : tuple of float, shape (N,), optional
        Element damping, N·m·s/rad, each ``>= 0``; zeros by default.
    Fc : float
        Coulomb torque, N·m, ``Fc > 0``.
    Fs : float
        Stiction torque, N·m, ``Fs >= Fc``.
    ws : float
        Stribeck velocity, rad/s, ``ws > 0``.
    delta : float
        Stribeck shape exponent, ``delta > 0`` (2: Gaussian).
    C : float
        Attraction parameter (rate at which a slipping element's force approaches the
        curve), N·m/s, ``C > 0``.
    Fv : float
        Viscous coefficient (the paper's ``sigma2``), N·m·s/rad, ``Fv >= 0``.
    z0 : tuple of float, shape (N,), optional
        Initial element deflections, rad; zeros by default.

    Notes
    -----
    The published model switches an element from slip back to stick only when the
    velocity reverses: a discrete mode per element. A block has continuous states only,
    so here the mode follows from the state: an element slips while it is loaded in the
    direction of motion at or past its limit (``z_i w > 0``, ``k_i |z_i| >= alpha_i
    |s(w)|``). The two agree in steady sliding (``F_i = alpha_i s(w)``) and in
    pre-sliding; they differ only while ``|s(w)|`` rises during a slip (decelerating
    towards the stiction peak), where here the element re-sticks and follows the curve
    at the rate ``k_i |w|`` instead of ``C``. In steady sliding every element sits on the
    curve and :meth:`force` is ``s(w) + Fv w``.

    References
    ----------
    Al-Bender, F., Lampaert, V. & Swevers, J. (2005), "The generalized Maxwell-slip
    model: a novel model for friction simulation and compensation", IEEE Trans.
    Automatic Control 50(11), 1883–1887. Lampaert, V., Al-Bender, F. & Swevers, J.
    (2003), "A generalized Maxwell-slip friction model appropriate for control purposes",
    Proc. IEEE PhysCon, 1170–1177 (the element damping ``sigma_i``).

    Examples
    --------
    >>> from frictionlab.friction import GeneralizedMaxwellSlip
    >>> m = GeneralizedMaxwellSlip(
    ...     k=(2e4, 1e4), alpha=(0.6, 0.4), Fc=0.285, Fs=0.335, ws=0.01, C=20.0
    ... )
    >>> len(m.block_states()), m.kernel.functions["force"]
    (2, '_gms_force')
    >>> F, dz = m.block_force(w=1e-3, z=(1e-6, 1e-6))  # both stick: z' = w
    >>> round(float(F), 12), dz
    (0.03, (0.001, 0.001))
    """

    model: Literal["gms"] = "gms"
    k: tuple[_Positive, ...] = Field(description="element stiffnesses, N·m/rad (each > 0)")
    alpha: tuple[_Positive, ...] = Field(description="element shares (each > 0, sum 1)")
    sigma: tuple[_NonNegative, ...] | None = Field(
        default=None, description="element damping, N·m·s/rad (each >= 0; zeros if omitted)"
    )
    Fc: float = Field(gt=0, description="Coulomb torque, N·m (> 0)")
    Fs: float = Field(ge=0, description="stiction torque, N·m (>= Fc)")
    ws: float = Field(gt=0, description="Stribeck velocity, rad/s (> 0)")
    delta: float = Field(default=2.0, gt=0, description="Stribeck shape exponent (> 0)")
    C: float = Field(gt=0, description="attraction parameter, N·m/s (> 0)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")
    z0: tuple[float, ...] | None = Field(
        default=None, description="initial element deflections, rad (zeros if omitted)"
    )

    @model_validator(mode="after")
    def _consistent(self) -> GeneralizedMaxwellSlip:
        n = len(self.k)
        if not 1 <= n <= GMS_MAX_ELEMENTS:
            raise ValueError(f"k must have 1 to {GMS_MAX_ELEMENTS} elements, got {n}")
        for name in ("alpha", "sigma", "z0"):
            value = getattr(self, name)
            if value is not None and len(value) != n:
                raise ValueError(f"{name} must have as many elements as k ({n}), got {len(value)}")
        total = math.fsum(self.alpha)
        if abs(total - 1.0) > 1e-9:
            raise ValueError(f"alpha (element shares) must sum to 1, got {total!r}")
        return self

    @property
    def n_elements(self) -> int:
        """Number of elements ``N``."""
        return len(self.k)

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"force": "_gms_force", "switch": "_gms_switch"}
    )
    # Outside the loop the stick/slip switch chatters under a stiff tolerance-driven
    # method: an explicit one, looser tolerances (Notes).
    response_options: ClassVar[Mapping[str, object]] = MappingProxyType(
        {"method": "RK45", "rtol": 1e-5, "atol": 1e-10}
    )

    def presliding_range(self) -> float:
        """``Fc/sum(k)``, rad: where every element has slipped."""
        return self.Fc / math.fsum(self.k)

    @property
    def coulomb_level(self) -> float:
        """Coulomb torque ``Fc``, N·m."""
        return self.Fc

    def stribeck_curve(self, w: ArrayLike) -> NDArray[np.float64]:
        """``|s(w)| = Fc + (Fs - Fc) exp(-|w/ws|^delta)``, N·m."""
        w = np.asarray(w, dtype=float)
        with np.errstate(over="ignore"):  # |w/ws|^delta -> inf gives exp(-inf) = 0
            return self.Fc + (self.Fs - self.Fc) * np.exp(-(np.abs(w / self.ws) ** self.delta))

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        """Steady-sliding torque ``s(w) + Fv w`` at velocity ``w`` (rad/s), N·m."""
        w = np.asarray(w, dtype=float)
        return self.stribeck_curve(w) * np.sign(w) + self.Fv * w

    def block_force(self, w: float, z: tuple[float, ...]) -> tuple[float, tuple[float, ...]]:
        """``(F, (z_0', ...))`` at velocity ``w`` (rad/s) and deflections ``z`` (rad)."""
        return _gms_force(self.block_params(None), self.block_arrays(), tuple(z), w, 0.0)

    def block_states(self) -> tuple[State, ...]:
        """One deflection ``z_i`` per element."""
        return tuple(
            State(f"z_{i}", "rad", f"deflection of Maxwell-slip element {i}")
            for i in range(self.n_elements)
        )

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """``z0``, zeros if omitted."""
        return tuple(self.z0) if self.z0 is not None else (0.0,) * self.n_elements

    def block_params(self, plant: Plant | None) -> GMSParams:
        """``(Fc, Fs - Fc, 1/ws, delta, Fv)``."""
        return GMSParams(self.Fc, self.Fs - self.Fc, 1.0 / self.ws, self.delta, self.Fv)

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """``(k, alpha, sigma, C/k)``, float64, shape (N,) each."""
        k = np.array(self.k, dtype=np.float64)
        sigma = np.zeros(self.n_elements) if self.sigma is None else np.array(self.sigma)
        return (k, np.array(self.alpha, dtype=np.float64), sigma.astype(np.float64), self.C / k)
