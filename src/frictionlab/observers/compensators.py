"""Friction compensators: the torque ``F_hat`` added to the PID output, ``u = F_hat + u_p``.

* :class:`NoCompensation` — ``F_hat = 0``;
* :class:`FixedCompensation` — a static friction model with its own, possibly wrong,
  parameters, evaluated at the measured velocity;
* :class:`AdaptiveObserver` — the paper's velocity observer (2) with the adaptive law
  (12), ``F_hat = J a_c_hat sgn(w)`` (3);
* :class:`FriedlandPark` — the Friedland–Park observer (56)–(57), ``g(w) = k|w|^mu``.

Each compensator uses its own model of the inertia, ``J`` (default: the plant's).
"""

from __future__ import annotations

from typing import Annotated, ClassVar, Literal, NamedTuple

from pydantic import Field

from frictionlab._block import BlockKernel, Capabilities, State, block_function, sgn
from frictionlab._params import Params
from frictionlab._registry import Registry
from frictionlab.friction.models import Coulomb, StribeckViscous, stribeck_torque

__all__ = [
    "COMPENSATORS",
    "AdaptiveObserver",
    "Compensator",
    "FixedCompensation",
    "FriedlandPark",
    "NoCompensation",
]

COMPENSATORS: Registry[type[Params]] = Registry("compensator")
"""Compensator classes by name (the ``kind`` key of a scenario's ``[compensator]``)."""

class Compensator(Params):
    """Base of the compensators: the block members of ``docs/blocks.md``.

    A compensator's ``kernel`` names its compiled functions: ``output`` (the torque
    ``F_hat``), ``derivative`` (of its states; absent without states), and, where it has
    them, ``estimate`` (its Coulomb coefficient ``a_c_hat``) and ``velocity`` (its
    ``w_hat``). A role it lacks is absent: its series is NaN and its metrics ``None``.
    ``capabilities`` declares the rest (:class:`~frictionlab._block.Capabilities`).
    """

    kernel: ClassVar[BlockKernel]
    capabilities: ClassVar[Capabilities] = Capabilities()
    sample_time: float | None = Field(
        default=None,
        gt=0,
        allow_inf_nan=False,
        description="sample time, s (> 0; default: the controller's)",
    )

    def discrete_observer(self, plant, Ts: float):
        """The compensator's discrete form at sample time ``Ts`` (s), for a sampled loop.

        A streaming observer (:mod:`frictionlab.observers.streaming`) with this
        compensator's gains and initial state, built, so its gains have passed the
        discretisation's stability limits (a :class:`ParameterError` naming the limit
        if not); ``None`` for a compensator without one. A compensator without states
        needs none: the sampled loop evaluates its ``output`` at the sampled velocity.
        """
        return None

    def block_states(self) -> tuple[State, ...]:
        """The compensator's states; none by default."""
        return ()

    def block_initial(self, plant) -> tuple[float, ...]:
        """Initial values of :meth:`block_states`."""
        return ()

    def block_params(self, plant) -> tuple[float, ...]:
        """The numbers its compiled functions read, by position."""
        return ()

    def block_arrays(self) -> tuple:
        """Arrays its compiled functions read; none by default."""
        return ()

    def observer_inertia(self, plant) -> float:
        """The inertia the compensator assumes, kg·m² (its own ``J``, else the plant's)."""
        J = getattr(self, "J", None)
        return plant.J if J is None else J


@block_function
def no_output(p, a, s, w):
    """No compensation: ``F_hat = 0``."""
    return 0.0


class FixedParams(NamedTuple):
    """The numbers of :func:`fixed_output`: the static map (77) and its ``Fc/J``."""

    Fc: float  # N·m
    Fs: float  # N·m
    inv_ws: float  # s/rad
    Fv: float  # N·m·s/rad
    Fc_over_J: float  # rad/s²


class AdaptiveParams(NamedTuple):
    """The numbers of the paper's observer (2), (3), (12)."""

    K: float  # 1/s
    L: float  # 1/s²
    J: float  # kg·m²
    inv_J: float  # 1/(kg·m²)


class FriedlandParkParams(NamedTuple):
    """The numbers of the Friedland–Park observer (56)–(57)."""

    k: float
    mu: float
    J: float  # kg·m²
    inv_J: float  # 1/(kg·m²)


@block_function
def fixed_output(p, a, s, w):
    """Static model (77) at the measured ``w``."""
    return stribeck_torque(w, p.Fc, p.Fs, p.inv_ws) * sgn(w) + p.Fv * w


@block_function
def fixed_estimate(p, a, s, w):
    """The fixed model's ``Fc / J``."""
    return p.Fc_over_J


@block_function
def adaptive_output(p, a, s, w):
    """(3): ``F_hat = J a_c_hat sgn(w)``."""
    w_hat, a_c_hat = s
    return p.J * a_c_hat * sgn(w)


@block_function
def adaptive_derivative(p, a, s, w, u, e):
    """(2) and (12), with the observer's own inertia."""
    w_hat, a_c_hat = s
    sw = sgn(w)
    ew = w - w_hat
    return (-a_c_hat * sw + p.K * ew + u * p.inv_J, -p.L * ew * sw)


@block_function
def adaptive_estimate(p, a, s, w):
    """``a_c_hat``, the state."""
    w_hat, a_c_hat = s
    return a_c_hat


@block_function
def adaptive_velocity(p, a, s):
    """``w_hat``, the state."""
    w_hat, a_c_hat = s
    return w_hat


@block_function
def _power(x, a):
    """``x ** a`` for ``x >= 0``, without a call to ``pow`` for the usual ``a`` = 0, 1, 2."""
    if a == 0.0:
        return 1.0
    if a == 1.0:
        return x
    if a == 2.0:
        return x * x
    return x**a


@block_function
def friedland_park_output(p, a, s, w):
    """``F_hat = J (z - k|w|^mu) sgn(w)``."""
    (z_fp,) = s
    return p.J * (z_fp - p.k * _power(abs(w), p.mu)) * sgn(w)


@block_function
def friedland_park_derivative(p, a, s, w, u, e):
    """``z' = g'(w) (u/J - a_c_hat sgn(w))``, ``g = k|w|^mu``."""
    (z_fp,) = s
    sw = sgn(w)
    k = p.k
    mu = p.mu
    aw = abs(w)
    a_hat = z_fp - k * _power(aw, mu)
    return (k * mu * _power(aw, mu - 1.0) * sw * (u * p.inv_J - a_hat * sw),)


@block_function
def friedland_park_estimate(p, a, s, w):
    """``a_c_hat = z - k|w|^mu``."""
    (z_fp,) = s
    return z_fp - p.k * _power(abs(w), p.mu)


@COMPENSATORS.register("none")
class NoCompensation(Compensator):
    """No friction compensation, ``F_hat = 0``.

    References
    ----------
    Paper section 4 (the uncompensated comparison).
    """

    kind: Literal["none"] = "none"

    kernel: ClassVar[BlockKernel] = BlockKernel(__name__, {"output": "no_output"})


@COMPENSATORS.register("fixed")
class FixedCompensation(Compensator):
    """Fixed model-based compensation ``F_hat = F_model(w)`` at the measured velocity.

    Parameters
    ----------
    friction : Coulomb or StribeckViscous
        The static model and its (possibly misidentified) parameters. The paper's
        "5 % misidentified" cases are ``Coulomb(Fc=0.299)`` on the Coulomb plant and
        ``StribeckViscous(Fc=0.299, Fs=0.352, ws=0.01, Fv=0.018)`` on the LuGre plant.

    References
    ----------
    Paper section 4 (the fixed-model comparison, misidentified parameters of Table 2).
    """

    kind: Literal["fixed"] = "fixed"
    friction: Annotated[Coulomb | StribeckViscous, Field(discriminator="model")]

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"output": "fixed_output", "estimate": "fixed_estimate"}
    )

    def block_params(self, plant) -> FixedParams:
        return FixedParams(*self.friction.static_params(), self.friction.Fc * (1.0 / plant.J))


@COMPENSATORS.register("adaptive")
class AdaptiveObserver(Compensator):
    """The paper's adaptive Coulomb friction observer, eqs. (2), (3), (12).

    ``w_hat' = -a_c_hat sgn(w) + K (w - w_hat) + u / J``,
    ``a_c_hat' = -L (w - w_hat) sgn(w)``, ``F_hat = J a_c_hat sgn(w)``.

    Parameters
    ----------
    K : float
        Velocity-observer gain, 1/s, ``K > 0``. Paper: 72.
    L : float
        Adaptation gain, 1/s², ``L > 0``. Paper: 1296. By (62)–(63),
        ``L = wn^2`` and ``K = 2 zeta wn``.
    w_hat0 : float
        Initial velocity estimate, rad/s.
    a_c_hat0 : float
        Initial Coulomb-coefficient estimate, rad/s².
    J : float or None
        The observer's inertia, kg·m², ``J > 0``; None uses the plant's.

    References
    ----------
    Paper eqs. (2), (3), (12).
    """

    kind: Literal["adaptive"] = "adaptive"
    K: float = Field(gt=0, description="velocity-observer gain, 1/s (> 0)")
    L: float = Field(gt=0, description="adaptation gain, 1/s² (> 0)")
    w_hat0: float = Field(default=0.0, description="initial velocity estimate, rad/s")
    a_c_hat0: float = Field(default=0.0, description="initial a_c estimate, rad/s²")
    J: float | None = Field(default=None, gt=0, description="observer inertia, kg·m² (> 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__,
        {
            "output": "adaptive_output",
            "derivative": "adaptive_derivative",
            "estimate": "adaptive_estimate",
            "velocity": "adaptive_velocity",
        },
    )
    capabilities: ClassVar[Capabilities] = Capabilities(adapts_coulomb=True, lyapunov=True)

    def block_states(self) -> tuple[State, ...]:
        return (
            State("w_hat", "rad/s", "observer velocity estimate (2)"),
            State("a_c_hat", "rad/s²", "Coulomb coefficient estimate (12)"),
        )

    def block_initial(self, plant) -> tuple[float, ...]:
        return (self.w_hat0, self.a_c_hat0)

    def discrete_observer(self, plant, Ts: float):
        """:class:`~frictionlab.observers.StreamingAdaptiveObserver` with these gains."""
        from frictionlab.observers.streaming import StreamingAdaptiveObserver

        J = self.observer_inertia(plant)
        return StreamingAdaptiveObserver(J, self.K, self.L, Ts, self.a_c_hat0, self.w_hat0)

    def block_params(self, plant) -> AdaptiveParams:
        J = self.observer_inertia(plant)
        return AdaptiveParams(K=self.K, L=self.L, J=J, inv_J=1.0 / J)


@COMPENSATORS.register("friedland-park")
class FriedlandPark(Compensator):
    """Friedland–Park Coulomb observer (Friedland & Park, 1992), paper (56)–(57).

    ``a_c_hat = z - g(w)``, ``z' = g'(w) (u/J - a_c_hat sgn(w))``, ``g(w) = k |w|^mu``,
    so that ``e_a' = -k mu |w|^(mu-1) e_a`` on the Coulomb plant (59).

    The paper's (56) prints ``z' = g'(w) u / J`` without the ``- a_c_hat sgn(w)`` term;
    without it the error dynamics (59) do not follow, so the original observer is used.

    Parameters
    ----------
    k : float
        Gain, ``k > 0`` (units make ``k |w|^mu`` an acceleration, rad/s²).
    mu : float
        Exponent, ``mu >= 1`` (``g'`` is unbounded at ``w = 0`` for ``mu < 1``).
    a_c_hat0 : float
        Initial estimate, rad/s².
    J : float or None
        The observer's inertia, kg·m², ``J > 0``; None uses the plant's.

    References
    ----------
    Friedland, B. & Park, Y.-J. (1992), "On adaptive friction compensation", IEEE Trans.
    Automatic Control 37(10); paper eqs. (56)–(59).
    """

    kind: Literal["friedland-park"] = "friedland-park"
    k: float = Field(gt=0, description="gain of g(w) = k|w|^mu (> 0)")
    mu: float = Field(ge=1, description="exponent of g(w) = k|w|^mu (>= 1)")
    a_c_hat0: float = Field(default=0.0, description="initial a_c estimate, rad/s²")
    J: float | None = Field(default=None, gt=0, description="observer inertia, kg·m² (> 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__,
        {
            "output": "friedland_park_output",
            "derivative": "friedland_park_derivative",
            "estimate": "friedland_park_estimate",
        },
    )
    capabilities: ClassVar[Capabilities] = Capabilities(adapts_coulomb=True)

    def block_states(self) -> tuple[State, ...]:
        return (State("z_fp", "rad/s²", "Friedland-Park state z = a_c_hat + g(w)"),)

    def block_initial(self, plant) -> tuple[float, ...]:
        # z(0) = a_c_hat(0) + g(w(0)), so that a_c_hat(0) is the requested value.
        return (self.a_c_hat0 + self.k * abs(plant.w0) ** self.mu,)

    def discrete_observer(self, plant, Ts: float):
        """:class:`~frictionlab.observers.StreamingFriedlandPark` with these gains."""
        from frictionlab.observers.streaming import StreamingFriedlandPark

        return StreamingFriedlandPark(self.observer_inertia(plant), self.k, self.mu, Ts,
                                      self.a_c_hat0)  # fmt: skip

    def block_params(self, plant) -> FriedlandParkParams:
        J = self.observer_inertia(plant)
        return FriedlandParkParams(k=self.k, mu=self.mu, J=J, inv_J=1.0 / J)

