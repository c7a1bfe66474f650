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

from typing import ClassVar, Literal

from pydantic import Field, model_validator

from frictionlab._block import BlockKernel, State, block_function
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

# Layouts read by the block functions below. Parameters p: (K, 1/J, J, gamma_0..gamma_4),
# the gains in REGRESSOR_TERMS order. States s: (w_hat, theta_0..theta_4), theta = force/J.


@block_function
def multi_parameter_output(p, a, s, w):
    """``F_hat = J phi(w)'theta_hat``, N·m (role ``output``)."""
    sg, pos, neg = regressors(w)
    return p[2] * regressor_friction((s[1], s[2], s[3], s[4], s[5]), sg, pos, neg, w)


@block_function
def multi_parameter_derivative(p, a, s, w, u, e):
    """``(w_hat', theta_hat')`` (role ``derivative``); ``u`` the total control torque."""
    sg, pos, neg = regressors(w)
    ew = w - s[0]
    phi_theta = regressor_friction((s[1], s[2], s[3], s[4], s[5]), sg, pos, neg, w)
    return (
        -phi_theta + p[0] * ew + u * p[1],
        -p[3] * sg * ew,
        -p[4] * pos * ew,
        -p[5] * neg * ew,
        -p[6] * w * ew,
        -p[7] * ew,
    )


@block_function
def multi_parameter_estimate(p, a, s, w):
    """The symmetric Coulomb estimate, rad/s² (role ``estimate``).

    ``theta_coulomb + (theta_coulomb_positive + theta_coulomb_negative)/2``: the
    ``coulomb`` term itself, or the mean of the two per-direction levels (the slots of
    terms not estimated hold 0, so one formula serves every choice).
    """
    return s[1] + 0.5 * (s[2] + s[3])


@block_function
def multi_parameter_velocity(p, a, s):
    """``w_hat``, rad/s (role ``velocity``)."""
    return s[0]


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

    block_param_names: ClassVar[tuple[str, ...]] = (
        "K", "1/J", "J", *(f"gamma[{term}]" for term in REGRESSOR_TERMS)
    )

    kernel: ClassVar[BlockKernel] = BlockKernel(
        module=__name__,
        functions={
            "output": "multi_parameter_output",
            "derivative": "multi_parameter_derivative",
            "estimate": "multi_parameter_estimate",
            "velocity": "multi_parameter_velocity",
        },
    )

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

    def block_params(self, plant: Plant) -> tuple[float, ...]:
        """``(K, 1/J, J, gamma in slot order)``; a term not estimated has gain 0."""
        J = self.observer_inertia(plant)
        return (float(self.K), 1.0 / J, float(J), *self._slots(self.gamma))

    def block_arrays(self) -> tuple:
        """None."""
        return ()
