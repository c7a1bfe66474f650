"""Friction models: Coulomb, the static Stribeck + viscous map, and LuGre.

Each model is an immutable parameter object (SI units) with

* ``kind`` — its registry name, also the ``model`` key of a scenario file;
* :meth:`force` — the friction torque at a velocity in steady state (numpy);
* ``coulomb_level`` — the Coulomb torque ``Fc`` that the paper's observer estimates
  (as ``a_c = Fc / J``);
* its block members (``docs/blocks.md``): ``kernel`` names its compiled ``force``
  function, :meth:`block_states`, :meth:`block_initial`, :meth:`block_params`,
  :meth:`block_arrays` give the engine its states and numbers.

Sign convention: ``sgn(0) = 0`` (:func:`numpy.sign`); a model with stiction decides its
own torque at rest through its dynamics (LuGre) and not through ``sgn``.
"""

from __future__ import annotations

import math
from typing import ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, model_validator

from frictionlab._block import RK4_STABILITY_MARGIN, BlockKernel, State, block_function, sgn
from frictionlab._params import Params
from frictionlab._registry import Registry
from frictionlab.friction.tables import inverse_stribeck, inverse_stribeck_table

__all__ = [
    "FRICTION_MODELS",
    "Coulomb",
    "FrictionModel",
    "LuGre",
    "StaticFriction",
    "StribeckViscous",
]

FRICTION_MODELS: Registry[type[FrictionModel]] = Registry("friction model")
"""Friction model classes by name (the ``model`` key of a scenario file)."""


@block_function
def stribeck_torque(w, Fc, Fs, inv_ws):
    """``h(w) = Fc + (Fs - Fc) exp(-(w/ws)^2)`` of (76), N·m; takes ``1/ws``."""
    if Fs == Fc:
        return Fc
    v = w * inv_ws
    return Fc + (Fs - Fc) * math.exp(-v * v)


class CoulombParams(NamedTuple):
    """The numbers of :func:`coulomb_force`."""

    Fc: float  # N·m
    Fv: float  # N·m·s/rad


class StribeckParams(NamedTuple):
    """The numbers of the static map (77)."""

    Fc: float  # N·m
    Fs: float  # N·m
    inv_ws: float  # s/rad
    Fv: float  # N·m·s/rad


class LuGreParams(NamedTuple):
    """The numbers of :func:`lugre_force`."""

    sigma0: float  # N·m/rad
    sigma1: float  # N·m·s/rad
    Fv: float  # N·m·s/rad
    table_scale: float  # table rows per rad/s
    table_size: float  # rows of the 1/h table
    inv_Fc: float  # 1/(N·m)
    Fc: float  # N·m (the batch form computes 1/h)
    dFs: float  # Fs - Fc, N·m
    inv_ws: float  # s/rad


@block_function
def coulomb_force(p, a, s, w, u):
    """Coulomb + viscous: ``F = Fc sgn(w) + Fv w``."""
    return p.Fc * sgn(w) + p.Fv * w, ()


@block_function
def stribeck_force(p, a, s, w, u):
    """Static map (77): ``F = h(w) sgn(w) + Fv w``."""
    return stribeck_torque(w, p.Fc, p.Fs, p.inv_ws) * sgn(w) + p.Fv * w, ()


@block_function
def lugre_rates(sigma0, sigma1, Fv, z, w, aw, inv_h):
    """(74)-(75) given ``aw = |w|`` and ``inv_h = 1/h(w)``: ``(F, (z',))``.

    ``z'`` waits on ``1/h`` (an ``exp`` and a division), the rest of ``F`` does not: so
    ``F = (sigma0 z + Fv w) + sigma1 z'``, one multiply-add after ``z'`` on the chain of
    each RK4 stage (the batch kernel: 2 % a step; the single loop, whose step is that
    chain, more: ``docs/performance.md``).
    """
    zdot = w - sigma0 * aw * z * inv_h
    return (sigma0 * z + Fv * w) + sigma1 * zdot, (zdot,)


@block_function
def lugre_force_batch(p, a, s, w, u):
    """:func:`lugre_force` with ``1/h(w)`` computed, not read (its batch form).

    Each run of the batch kernel would read its own row of the table (a gather per
    coefficient); :func:`~frictionlab.friction.tables.inverse_stribeck` computes the
    same number to a few units in the last place with arithmetic that vectorises.
    """
    (z,) = s
    aw = abs(w)
    inv_h = inverse_stribeck(aw * p.inv_ws, p.Fc, p.dFs)
    return lugre_rates(p.sigma0, p.sigma1, p.Fv, z, w, aw, inv_h)


@block_function(batch=lugre_force_batch)
def lugre_force(p, a, s, w, u):
    """LuGre (74)-(75) with the bristle deflection ``z``.

    ``1/h(w)`` is read from the table ``a[0]`` (shape (n, 6),
    :mod:`frictionlab.friction.tables`); beyond it ``1/h = 1/Fc``. The batch kernel
    compiles :func:`lugre_force_batch` in its place.
    """
    gtab = a[0]
    (z,) = s
    aw = abs(w)
    x = aw * p.table_scale
    if x < p.table_size:
        i = int(x)
        t = x - i
        t2 = t * t
        inv_h = (gtab[i, 0] + gtab[i, 1] * t) + t2 * (
            (gtab[i, 2] + gtab[i, 3] * t) + t2 * (gtab[i, 4] + gtab[i, 5] * t)
        )
    else:
        inv_h = p.inv_Fc
    return lugre_rates(p.sigma0, p.sigma1, p.Fv, z, w, aw, inv_h)


class FrictionModel(Params):
    """Base of all friction models; see the module docstring for the contract."""

    kernel: ClassVar[BlockKernel]

    def presliding_range(self) -> float | None:
        """The displacement over which the model goes from rest to sliding, rad.

        ``None`` (the default) for a model that declares no pre-sliding regime; a
        bristle or contact model returns ``Fc/sigma0``, generalised Maxwell-slip
        ``Fc/sum(k)``. The pre-sliding figure reads it.
        """
        return None

    def stick_band(self) -> tuple[float, float] | None:
        """``(dv, Fs)`` of a model that balances the applied torque while ``|w| < dv``
        (rad/s) up to ``Fs`` (N·m), Karnopp's band; ``None`` (the default) otherwise.
        The force-velocity figure shades it."""
        return None

    def block_states(self) -> tuple[State, ...]:
        """The model's states (``docs/blocks.md``); none for a static model."""
        return ()

    def block_initial(self, plant) -> tuple[float, ...]:
        """Initial values of :meth:`block_states`."""
        return tuple(0.0 for _ in self.block_states())

    def block_params(self, plant) -> tuple[float, ...]:
        """The numbers the compiled ``force`` reads: a :class:`typing.NamedTuple` whose
        fields the functions read by name (``p.Fc``) and the errors name."""
        raise NotImplementedError

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """Arrays the compiled ``force`` reads (tables); none by default."""
        return ()

    def dynamics(
        self, w: float, state: tuple = (), u: float = 0.0, plant=None
    ) -> tuple[float, tuple]:
        """``(F, state')`` of the block at velocity ``w``, in plain Python (the compiled
        loop's twin): the friction torque, N·m, and its states' derivatives.

        ``u`` is the torque applied apart from friction (it matters for stick bands);
        ``plant`` is passed to :meth:`block_params` (the built-in models need none).
        """
        force = self.kernel.function("force")
        return force(self.block_params(plant), self.block_arrays(), tuple(state), w, u)

    @property
    def coulomb_level(self) -> float:
        """Coulomb torque ``Fc``, N·m."""
        raise NotImplementedError

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        """Steady-state friction torque at angular velocity ``w`` (rad/s), N·m."""
        raise NotImplementedError


@FRICTION_MODELS.register("coulomb")
class Coulomb(FrictionModel):
    """Coulomb friction with an optional viscous term, ``F = Fc·sgn(w) + Fv·w``.

    Parameters
    ----------
    Fc : float
        Coulomb torque, N·m, ``Fc >= 0``. Table 2: 0.285.
    Fv : float
        Viscous coefficient, N·m·s/rad, ``Fv >= 0``; 0 in the paper's Coulomb case.

    References
    ----------
    Paper section 2.1: ``F(w) = J a_c sgn(w)`` with ``a_c = Fc / J``.
    """

    model: Literal["coulomb"] = "coulomb"
    Fc: float = Field(ge=0, description="Coulomb torque, N·m (>= 0)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")

    @property
    def coulomb_level(self) -> float:
        return self.Fc

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        w = np.asarray(w, dtype=float)
        return self.Fc * np.sign(w) + self.Fv * w

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "coulomb_force"})

    def block_params(self, plant) -> CoulombParams:
        return CoulombParams(Fc=self.Fc, Fv=self.Fv)

    def static_params(self) -> StribeckParams:
        """The static map (77) this model is (``Fs = Fc``)."""
        return StribeckParams(Fc=self.Fc, Fs=self.Fc, inv_ws=1.0, Fv=self.Fv)


class FrictionWithStiction(FrictionModel):
    """Base of the models with a Coulomb level ``Fc`` and a stiction level ``Fs >= Fc``."""

    @model_validator(mode="after")
    def _stiction_above_coulomb(self) -> FrictionWithStiction:
        if self.Fs < self.Fc:
            raise ValueError(f"Fs (stiction, {self.Fs} N·m) must be >= Fc (Coulomb, {self.Fc} N·m)")
        return self


class _StribeckParams(FrictionWithStiction):
    """Shared fields and checks of the Stribeck curve (76)."""

    Fc: float = Field(ge=0, description="Coulomb torque, N·m (>= 0)")
    Fs: float = Field(ge=0, description="stiction (break-away) torque, N·m (>= Fc)")
    ws: float = Field(gt=0, description="Stribeck velocity, rad/s (> 0)")
    Fv: float = Field(default=0.0, ge=0, description="viscous coefficient, N·m·s/rad (>= 0)")

    @property
    def coulomb_level(self) -> float:
        return self.Fc

    def stribeck_curve(self, w: ArrayLike) -> NDArray[np.float64]:
        """``h(w) = Fc + (Fs - Fc) exp(-(w/ws)^2)``, N·m (paper eq. 76)."""
        w = np.asarray(w, dtype=float)
        with np.errstate(over="ignore"):  # (w/ws)^2 -> inf gives exp(-inf) = 0, correctly
            return self.Fc + (self.Fs - self.Fc) * np.exp(-((w / self.ws) ** 2))

    def force(self, w: ArrayLike) -> NDArray[np.float64]:
        """Static map (77): ``h(w)·sgn(w) + Fv·w``, N·m."""
        w = np.asarray(w, dtype=float)
        return self.stribeck_curve(w) * np.sign(w) + self.Fv * w


@FRICTION_MODELS.register("stribeck")
class StribeckViscous(_StribeckParams):
    """Static Stribeck + viscous friction, paper eq. (77).

    ``F(w) = [Fc + (Fs - Fc) exp(-(w/ws)^2)] sgn(w) + Fv w``

    Parameters
    ----------
    Fc : float
        Coulomb torque, N·m, ``Fc >= 0``.
    Fs : float
        Stiction torque, N·m, ``Fs >= Fc``.
    ws : float
        Stribeck velocity, rad/s, ``ws > 0``.
    Fv : float
        Viscous coefficient, N·m·s/rad, ``Fv >= 0``.

    References
    ----------
    Paper eqs. (76), (77).
    """

    model: Literal["stribeck"] = "stribeck"

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "stribeck_force"})

    def block_params(self, plant) -> StribeckParams:
        return self.static_params()

    def static_params(self) -> StribeckParams:
        """The numbers of the static map (77)."""
        return StribeckParams(Fc=self.Fc, Fs=self.Fs, inv_ws=1.0 / self.ws, Fv=self.Fv)


@FRICTION_MODELS.register("lugre")
class LuGre(_StribeckParams):
    """LuGre dynamic friction, paper eqs. (74)–(76) (Canudas de Wit et al., 1995).

    ``z' = w - sigma0 |w| z / h(w)``, ``F = sigma0 z + sigma1 z' + Fv w``,
    ``h(w) = Fc + (Fs - Fc) exp(-(w/ws)^2)``.

    Parameters
    ----------
    Fc : float
        Coulomb torque, N·m, ``Fc > 0`` (``h(w)`` of (76) divides in (74)).
    Fs, ws, Fv : float
        As in :class:`StribeckViscous`.
    sigma0 : float
        Bristle stiffness, N·m/rad, ``sigma0 > 0``. Table 2: 3.5e4.
    sigma1 : float
        Bristle damping, N·m·s/rad, ``sigma1 >= 0``. Table 2: 0.1.
    z0 : float
        Initial bristle deflection, rad.

    Notes
    -----
    In steady sliding (``z' = 0``) the model reduces to the static map (77), which
    :meth:`force` returns. The bristle stiffness makes the closed loop stiff: explicit
    RK4 needs a step below about ``2.5 h(w)/(sigma0 |w|)``: 1e-5 s for the paper's ωn = 62.8 rad/s
    case and 5e-6 s at 220 rad/s (the bristle mode stiffens with speed).

    References
    ----------
    Canudas de Wit, C., Olsson, H., Åström, K. J. & Lischinsky, P. (1995), "A new model
    for control of systems with friction", IEEE Trans. Automatic Control 40(3); paper
    eqs. (74)–(76).
    """

    model: Literal["lugre"] = "lugre"
    Fc: float = Field(gt=0, description="Coulomb torque, N·m (> 0: h(w) of (76) must not vanish)")
    sigma0: float = Field(gt=0, description="bristle stiffness, N·m/rad (> 0)")
    sigma1: float = Field(ge=0, description="bristle damping, N·m·s/rad (>= 0)")
    z0: float = Field(default=0.0, description="initial bristle deflection, rad")

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"force": "lugre_force"})

    def presliding_range(self) -> float:
        """``Fc/sigma0``, rad: the bristle deflection at the Coulomb level."""
        return self.Fc / self.sigma0

    def block_states(self) -> tuple[State, ...]:
        return (State("z", "rad", "LuGre bristle deflection"),)

    def block_initial(self, plant) -> tuple[float, ...]:
        return (self.z0,)

    def block_params(self, plant) -> LuGreParams:
        _, per_unit_v, n = inverse_stribeck_table(self.Fc, self.Fs)
        return LuGreParams(
            sigma0=self.sigma0, sigma1=self.sigma1, Fv=self.Fv,
            table_scale=per_unit_v / self.ws, table_size=float(n), inv_Fc=1.0 / self.Fc,
            Fc=self.Fc, dFs=self.Fs - self.Fc, inv_ws=1.0 / self.ws,
        )  # fmt: skip

    def rk4_step_limit(self, max_speed: float) -> tuple[float, str]:
        """The largest stable RK4 step at the peak speed ``max_speed`` (rad/s), s, and
        what limits it: the bristle mode of rate ``sigma0 |w| / h(w)`` (a declared check
        the engine runs after a run, ``docs/blocks.md``)."""
        rate = self.sigma0 * max_speed / float(self.stribeck_curve(max_speed))
        what = f"the LuGre bristle mode sigma0|w|/h(w) = {rate:.4g} 1/s"
        return (RK4_STABILITY_MARGIN / rate if rate > 0 else math.inf), what

    def rk4_hint(self) -> str:
        """What limits explicit RK4 on this model (said after a blow-up)."""
        return (
            "LuGre's bristle mode, of rate sigma0|w|/h(w), limits explicit RK4 to dt below "
            "about 2.5 h(w)/(sigma0 |w|) at the run's peak speed; the paper's LuGre cases "
            "need dt <= 1e-5 s at wn = 62.8 rad/s and 5e-6 s at 220."
        )

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        return (np.ascontiguousarray(inverse_stribeck_table(self.Fc, self.Fs)[0], dtype=float),)

    def bristle_rate(self, w: float, z: float) -> float:
        """``z'`` of eq. (74), rad/s."""
        h = float(self.stribeck_curve(w))
        return w - self.sigma0 * abs(w) * z / h

    def dynamic_force(self, w: float, z: float) -> float:
        """Friction torque of eq. (75) at velocity ``w`` and bristle state ``z``, N·m."""
        return self.sigma0 * z + self.sigma1 * self.bristle_rate(w, z) + self.Fv * w


StaticFriction = Coulomb | StribeckViscous
"""The friction models without internal state (usable as a fixed compensation)."""
