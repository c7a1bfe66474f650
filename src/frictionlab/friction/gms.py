"""The generalised Maxwell-slip (GMS) friction model of Al-Bender, Lampaert and Swevers.

``N`` elementary stick/slip elements in parallel (each a spring that sticks, or slides
along the Stribeck curve) plus viscous friction: pre-sliding hysteresis with
non-local memory, a Stribeck curve, and frictional lag. Two states per element, its
deflection and its mode (stick, or slip one way): ``2 N`` states for the instance's ``N``
(1 to :data:`GMS_MAX_ELEMENTS`).

The mode is the published model's discrete state: it changes only at the located sign
change of the element's switching function (roles ``switch`` and ``jump``,
``docs/blocks.md``). One force, switch and jump function for every ``N``: their
per-element tuples and sums, ``tuple(... for i in range(len(s) // 2))`` and
``sum(...)``, are unrolled by the code generator for the instance's state count (numba
cannot build a tuple whose length comes only from an argument's type once the function
is inlined); the plain-Python twin runs them as they are.
"""

from __future__ import annotations

import math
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
def _element_rate(a, i, z, m, w, h):
    """``z_i'`` of element ``i`` in mode ``m``; ``a = (k, alpha, sigma, C/k)``.

    Sticking (``m = 0``): ``z_i' = w``. Slipping the way ``m = ±1`` (``sgn(w)`` all the
    while it slips): ``dF_i/dt = sgn(w) C (alpha_i - F_i/s(w))`` with ``F_i = k_i z_i``
    and ``s(w) = sgn(w) h``, i.e. ``z_i' = (C/k_i) (m alpha_i - k_i z_i / h)``.
    """
    if m != 0.0:
        return a[3][i] * (m * a[1][i] - a[0][i] * z / h)
    return w


@block_function
def _element_force(a, i, z, dz):
    """``k_i z_i + sigma_i z_i'``, N·m."""
    return a[0][i] * z + a[2][i] * dz


@block_function
def _gms_force(p, a, s, w, u):
    """GMS with ``len(s) // 2`` elements: ``(F, (z_0', ..., 0, ...))``; ``s`` is the
    deflections then the modes (whose derivatives are 0: they change only at jumps)."""
    h = _stribeck(p.Fc, p.dF, p.inv_ws, p.delta, w)
    dz = tuple(
        _element_rate(a, i, s[i], s[i + len(s) // 2], w, h) for i in range(len(s) // 2)
    )
    F = sum(_element_force(a, i, s[i], dz[i]) for i in range(len(s) // 2))
    return F + p.Fv * w, dz + tuple(0.0 for i in range(len(s) // 2))


@block_function
def _element_switch(a, i, z, m, w, h):
    """Element ``i``'s switching function in mode ``m``: positive while the mode holds.

    Sticking: ``alpha_i h - k_i |z_i|`` (it slips when its force reaches its share of the
    Stribeck curve); slipping the way ``m``: ``m w`` (it sticks when the velocity reverses).
    """
    if m != 0.0:
        return m * w
    return a[1][i] * h - a[0][i] * abs(z)


@block_function
def _gms_switch(p, a, s, w):
    """The stick/slip switch of each element (role ``switch``), ``len(s) // 2`` of them."""
    h = _stribeck(p.Fc, p.dF, p.inv_ws, p.delta, w)
    return tuple(
        _element_switch(a, i, s[i], s[i + len(s) // 2], w, h) for i in range(len(s) // 2)
    )


@block_function
def _element_jumped(s, j, n, k, w):
    """State ``j`` after element ``k``'s switch (``n`` elements): a deflection is kept;
    element ``k``'s mode goes from slip to stick, or from stick to slip the way ``w`` goes
    (``sgn(z_k)``, the way it is loaded, at ``w = 0``)."""
    if j < n or j - n != k:
        return s[j]
    if s[j] != 0.0:
        return 0.0
    if w != 0.0:
        return sgn(w)
    return sgn(s[k])


@block_function
def _gms_jump(p, a, s, w, k):
    """The state after element ``k``'s switch changed sign (role ``jump``)."""
    return tuple(_element_jumped(s, j, len(s) // 2, k, w) for j in range(len(s)))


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
    Stribeck curve, ``k_i |z_i| = alpha_i |s(w)|``, and then slips until the velocity
    reverses (Al-Bender et al. 2005): a discrete mode per element, the state ``mode_i``
    (0 sticks, +1 / -1 slips forward / backward), changed only where the element's
    switching function changes sign (``alpha_i |s(w)| - k_i |z_i|`` in stick, ``mode_i w``
    in slip), which dopri5 locates and RK4 finds at the step where it happens.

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
        Initial element deflections, rad, each below its element's share of the stiction
        torque, ``k_i |z0_i| < alpha_i Fs``; zeros by default. An element starts slipping
        (the way ``w0`` goes) where ``w0 != 0`` and ``k_i |z0_i| >= alpha_i |s(w0)|``,
        sticking otherwise.

    Notes
    -----
    The mode is the published model's (a slipping element keeps slipping while
    ``|s(w)|`` rises, decelerating towards the stiction peak, and sticks only when the
    velocity reverses), so no element's switch is a sliding surface: in stick the
    switching function falls at ``k_i |w|`` through zero, in slip ``w`` crosses zero. In
    steady sliding every element sits on the curve and :meth:`force` is
    ``s(w) + Fv w``.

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
    >>> [state.name for state in m.block_states()], m.kernel.functions["force"]
    (['z_0', 'z_1', 'mode_0', 'mode_1'], '_gms_force')
    >>> F, ds = m.block_force(w=1e-3, z=(1e-6, 1e-6))  # both stick: z' = w
    >>> round(float(F), 12), ds
    (0.03, (0.001, 0.001, 0.0, 0.0))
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
        for i, z in enumerate(self.z0 or ()):
            if not self.k[i] * abs(z) < self.alpha[i] * self.Fs:
                raise ValueError(
                    f"z0[{i}] = {z!r} rad loads element {i} to k|z0| = {self.k[i] * abs(z)!r} "
                    f"N·m; it must stay below its share of the stiction torque, alpha Fs = "
                    f"{self.alpha[i] * self.Fs!r} N·m (|z0[{i}]| < alpha Fs / k)"
                )
        return self

    @property
    def n_elements(self) -> int:
        """Number of elements ``N``."""
        return len(self.k)

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"force": "_gms_force", "switch": "_gms_switch", "jump": "_gms_jump"}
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

    def block_force(
        self, w: float, z: tuple[float, ...], mode: tuple[float, ...] | None = None
    ) -> tuple[float, tuple[float, ...]]:
        """``(F, (z_0', ..., 0, ...))`` at velocity ``w`` (rad/s), deflections ``z`` (rad)
        and modes ``mode`` (0 sticks, ±1 slips that way; all sticking if omitted)."""
        modes = (0.0,) * self.n_elements if mode is None else tuple(map(float, mode))
        s = (*z, *modes)
        return _gms_force(self.block_params(None), self.block_arrays(), s, w, 0.0)

    def block_states(self) -> tuple[State, ...]:
        """One deflection ``z_i`` per element, then one mode ``mode_i`` per element."""
        deflections = tuple(
            State(f"z_{i}", "rad", f"deflection of Maxwell-slip element {i}")
            for i in range(self.n_elements)
        )
        modes = tuple(
            State(f"mode_{i}", "1", f"mode of element {i}: 0 sticks, +1 / -1 slips forward / back")
            for i in range(self.n_elements)
        )
        return deflections + modes

    def block_initial(self, plant: Plant | None) -> tuple[float, ...]:
        """``z0`` (zeros if omitted), then each element's mode at ``plant.w0``: slipping
        the way ``w0`` goes where ``k_i |z0_i| >= alpha_i |s(w0)|``, else sticking."""
        z = tuple(self.z0) if self.z0 is not None else (0.0,) * self.n_elements
        w0 = 0.0 if plant is None else float(plant.w0)
        h = float(self.stribeck_curve(w0))
        modes = tuple(
            float(np.sign(w0)) if w0 != 0.0 and self.k[i] * abs(z[i]) >= self.alpha[i] * h
            else 0.0
            for i in range(self.n_elements)
        )  # fmt: skip
        return z + modes

    def block_params(self, plant: Plant | None) -> GMSParams:
        """``(Fc, Fs - Fc, 1/ws, delta, Fv)``."""
        return GMSParams(self.Fc, self.Fs - self.Fc, 1.0 / self.ws, self.delta, self.Fv)

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """``(k, alpha, sigma, C/k)``, float64, shape (N,) each."""
        k = np.array(self.k, dtype=np.float64)
        sigma = np.zeros(self.n_elements) if self.sigma is None else np.array(self.sigma)
        return (k, np.array(self.alpha, dtype=np.float64), sigma.astype(np.float64), self.C / k)
