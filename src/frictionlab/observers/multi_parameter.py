"""The multi-parameter adaptive observer in the closed loop (continuous time), as a block.

``w_hat' = -phi(w)'theta_hat + K (w - w_hat) + u/J``,
``theta_hat' = -Gamma phi(w) (w - w_hat)``, ``F_hat = J phi(w)'theta_hat``, with the
regressor ``phi`` of :mod:`frictionlab.observers.regressor` (the same functions the
discrete-time :class:`~frictionlab.observers.StreamingMultiParameterObserver` compiles)
and ``theta_hat`` the friction parameters divided by ``J``. With the single term
``coulomb`` it is the paper's observer (2), (3), (12) with ``Gamma = L``.

The block always carries the five parameter slots of
:data:`~frictionlab.observers.regressor.REGRESSOR_TERMS` (six states with ``w_hat``); a
term that is not estimated has gain 0 and estimate 0, so its state stays exactly 0 and
one compiled loop serves every choice of terms.
"""

from __future__ import annotations

from typing import ClassVar, Literal, NamedTuple

from pydantic import Field, model_validator

from frictionlab._block import BlockKernel, Capabilities, State, block_function
from frictionlab.observers.compensators import COMPENSATORS, Compensator
from frictionlab.observers.regressor import (
    REGRESSOR_TERMS,
    regressor_friction,
    regressors,
    terms_problem,
)
from frictionlab.plant import Plant

__all__ = [
    "MultiParameterObserver",
    "multi_parameter_derivative",
    "multi_parameter_estimate",
    "multi_parameter_output",
    "multi_parameter_velocity",
]

class MultiParameterParams(NamedTuple):
    """The observer's numbers; the gains in :data:`REGRESSOR_TERMS` order (0: not estimated)."""

    K: float  # 1/s
    inv_J: float  # 1/(kg·m²)
    J: float  # kg·m²
    gamma_coulomb: float
    gamma_coulomb_positive: float
    gamma_coulomb_negative: float
    gamma_viscous: float
    gamma_offset: float


@block_function
def multi_parameter_output(p, a, s, w):
    """``F_hat = J phi(w)'theta_hat``, N·m (role ``output``)."""
    (w_hat, theta_coulomb, theta_coulomb_positive, theta_coulomb_negative, theta_viscous,
     theta_offset) = s  # fmt: skip
    sg, pos, neg = regressors(w)
    th = (theta_coulomb, theta_coulomb_positive, theta_coulomb_negative, theta_viscous,
          theta_offset)  # fmt: skip
    return p.J * regressor_friction(th, sg, pos, neg, w)


@block_function
def multi_parameter_derivative(p, a, s, w, u, e):
    """``(w_hat', theta_hat')`` (role ``derivative``); ``u`` the total control torque."""
    (w_hat, theta_coulomb, theta_coulomb_positive, theta_coulomb_negative, theta_viscous,
     theta_offset) = s  # fmt: skip
    sg, pos, neg = regressors(w)
    ew = w - w_hat
    th = (theta_coulomb, theta_coulomb_positive, theta_coulomb_negative, theta_viscous,
          theta_offset)  # fmt: skip
    phi_theta = regressor_friction(th, sg, pos, neg, w)
    return (
        -phi_theta + p.K * ew + u * p.inv_J,
        -p.gamma_coulomb * sg * ew,
        -p.gamma_coulomb_positive * pos * ew,
        -p.gamma_coulomb_negative * neg * ew,
        -p.gamma_viscous * w * ew,
        -p.gamma_offset * ew,
    )


@block_function
def multi_parameter_estimate(p, a, s, w):
    """The symmetric Coulomb estimate, rad/s² (role ``estimate``).

    ``theta_coulomb + (theta_coulomb_positive + theta_coulomb_negative)/2``: the
    ``coulomb`` term itself, or the mean of the two per-direction levels (the slots of
    terms not estimated hold 0, so one formula serves every choice).
    """
    (w_hat, theta_coulomb, theta_coulomb_positive, theta_coulomb_negative, theta_viscous,
     theta_offset) = s  # fmt: skip
    return theta_coulomb + 0.5 * (theta_coulomb_positive + theta_coulomb_negative)


@block_function
def multi_parameter_velocity(p, a, s):
    """``w_hat``, rad/s (role ``velocity``)."""
    (w_hat, theta_coulomb, theta_coulomb_positive, theta_coulomb_negative, theta_viscous,
     theta_offset) = s  # fmt: skip
    return w_hat


@COMPENSATORS.register("multi-parameter")
class MultiParameterObserver(Compensator):
    """Multi-parameter adaptive friction observer in the loop (continuous time).

    ``w_hat' = -phi(w)'theta_hat + K (w - w_hat) + u/J``,
    ``theta_hat' = -Gamma phi(w) (w - w_hat)``, ``F_hat = J phi(w)'theta_hat``, with
    ``phi`` chosen from ``coulomb`` (``sgn(w)``), ``coulomb_positive`` (``[w > 0]``),
    ``coulomb_negative`` (``-[w < 0]``), ``viscous`` (``w``) and ``offset`` (``1``) and
    ``Gamma = diag(gamma)``. Along the error system
    ``V = (w - w_hat)²/2 + theta_tilde' Gamma^-1 theta_tilde / 2`` has
    ``V' = -K (w - w_hat)²`` on a plant of this model (docs, section 2).

    Parameters
    ----------
    terms : tuple of str
        Regressor terms, each once (default coulomb, viscous, offset); ``coulomb``
        excludes the per-direction levels, and ``offset`` excludes having both of them
        (not separable).
    K : float
        Velocity-observer gain, 1/s, ``K > 0``.
    gamma : tuple of float
        Adaptation gain of each term, ``> 0``, one per term: 1/s² for the coulomb levels
        and the offset, 1/(s²·(rad/s)²) for viscous. Guidance: ``Gamma_i = wn² /
        mean(phi_i²)`` (``docs/multi-parameter-observer.md`` section 4).
    theta0 : tuple of float or None
        Initial estimates in force units, one per term (N·m; viscous N·m·s/rad); None is
        zeros.
    w_hat0 : float
        Initial velocity estimate, rad/s.
    J : float or None
        The observer's inertia, kg·m², ``J > 0``; None uses the plant's.

    Notes
    -----
    The compiled ``estimate`` (the trace's ``a_c_hat``) is the symmetric Coulomb level
    in rad/s²: ``theta_coulomb``, or with per-direction terms their mean
    ``(Fc⁺/J + Fc⁻/J)/2``.

    References
    ----------
    Paper (2), (3), (7)–(12) for one term; ``docs/multi-parameter-observer.md``
    sections 1–4.

    Examples
    --------
    >>> obs = MultiParameterObserver(terms=("coulomb", "viscous"), K=72.0,
    ...                              gamma=(1296.0, 1296.0 / 0.5**2))
    >>> [s.name for s in obs.block_states()][:3]
    ['w_hat', 'theta_coulomb', 'theta_coulomb_positive']
    """

    kind: Literal["multi-parameter"] = "multi-parameter"
    terms: tuple[str, ...] = Field(
        default=("coulomb", "viscous", "offset"),
        description="regressor terms, each once, from " + ", ".join(REGRESSOR_TERMS),
    )
    K: float = Field(gt=0, description="velocity-observer gain, 1/s (> 0)")
    gamma: tuple[float, ...] = Field(description="adaptation gains, one per term (> 0)")
    theta0: tuple[float, ...] | None = Field(
        default=None, description="initial estimates, force units, one per term"
    )
    w_hat0: float = Field(default=0.0, description="initial velocity estimate, rad/s")
    J: float | None = Field(default=None, gt=0, description="observer inertia, kg·m² (> 0)")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        module=__name__,
        functions={
            "output": "multi_parameter_output",
            "derivative": "multi_parameter_derivative",
            "estimate": "multi_parameter_estimate",
            "velocity": "multi_parameter_velocity",
        },
    )
    capabilities: ClassVar[Capabilities] = Capabilities(adapts_coulomb=True)

    @model_validator(mode="after")
    def _check_terms(self) -> MultiParameterObserver:
        problem = terms_problem(self.terms)
        if problem:
            raise ValueError(problem)
        n = len(self.terms)
        for name, values in (("gamma", self.gamma), ("theta0", self.theta0)):
            if values is not None and len(values) != n:
                raise ValueError(
                    f"{name}: needs one value per term {self.terms!r} (got {values!r})"
                )
        if any(g <= 0 for g in self.gamma):
            raise ValueError(f"gamma: every gain must be > 0 (got {self.gamma!r})")
        return self

    def _slots(self, values: tuple[float, ...]) -> tuple[float, ...]:
        slots = [0.0] * len(REGRESSOR_TERMS)
        for term, value in zip(self.terms, values, strict=True):
            slots[REGRESSOR_TERMS.index(term)] = float(value)
        return tuple(slots)

    def block_states(self) -> tuple[State, ...]:
        """``w_hat`` and the five parameter slots (parameters divided by ``J``)."""
        units = ("rad/s²", "rad/s²", "rad/s²", "1/s", "rad/s²")
        return (State("w_hat", "rad/s", "velocity estimate"),) + tuple(
            State(f"theta_{term}", unit, f"{term} estimate divided by J")
            for term, unit in zip(REGRESSOR_TERMS, units, strict=True)
        )

    def block_initial(self, plant: Plant) -> tuple[float, ...]:
        """``(w_hat0, theta0 / J)`` in slot order (0 for terms not estimated)."""
        theta0 = self.theta0 if self.theta0 is not None else (0.0,) * len(self.terms)
        J = self.observer_inertia(plant)
        return (float(self.w_hat0), *(v / J for v in self._slots(theta0)))

    def block_params(self, plant: Plant) -> MultiParameterParams:
        """``(K, 1/J, J, gamma in slot order)``; a term not estimated has gain 0."""
        J = self.observer_inertia(plant)
        return MultiParameterParams(float(self.K), 1.0 / J, float(J), *self._slots(self.gamma))

    def block_arrays(self) -> tuple:
        """None."""
        return ()

    def discrete_observer(self, plant: Plant, Ts: float):
        """:class:`~frictionlab.observers.StreamingMultiParameterObserver` with these gains."""
        from frictionlab.observers.streaming import StreamingMultiParameterObserver

        return StreamingMultiParameterObserver(
            self.observer_inertia(plant), self.K, self.gamma, Ts, self.terms, self.theta0,
            self.w_hat0,
        )  # fmt: skip
