"""Discrete-time streaming observers: one sample in, one friction estimate out.

* :class:`StreamingMultiParameterObserver` — the multi-parameter adaptive observer,
  ``w_hat' = -phi(w)'theta_hat + K (w - w_hat) + u/J``, ``theta_hat' = -Gamma phi(w) (w - w_hat)``
  with the regressor ``phi`` chosen from :data:`REGRESSOR_TERMS`;
* :class:`StreamingAdaptiveObserver` — the paper's observer (2)+(12), the same observer
  with the single term ``coulomb`` and ``Gamma = L`` (``theta = a_c = Fc/J``);
* :class:`StreamingFriedlandPark` — the original Friedland–Park observer (56)–(59).

All three run at a fixed sample time ``Ts`` with the implicit midpoint (trapezoidal) rule
of :mod:`frictionlab.observers._streaming_kernels`; the choice, its stability and its
limits are derived in ``docs/multi-parameter-observer.md``. They are unit-agnostic: SI
numbers for a rotary axis (kg·m², rad/s, N·m) or a linear one (kg, m/s, N).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from types import MappingProxyType
from typing import Any

import numpy as np

from frictionlab._params import ParameterError
from frictionlab.observers import _streaming_kernels as kern
from frictionlab.observers._streaming_base import (
    GAMMA_TS2_LIMIT,
    K_TS_LIMIT,
    OVERFLOW_REASON,
    FriedlandParkSettings,
    MultiParameterSettings,
    ObserverState,
    ObserverTrace,
    StreamingObserverBase,
    build_settings,
    check_K,
    per_term,
)
from frictionlab.observers.regressor import REGRESSOR_TERMS

__all__ = [
    "REGRESSOR_TERMS",
    "ObserverState",
    "ObserverTrace",
    "StreamingAdaptiveObserver",
    "StreamingFriedlandPark",
    "StreamingMultiParameterObserver",
]


class StreamingMultiParameterObserver(StreamingObserverBase):
    """Multi-parameter adaptive friction observer at sample time ``Ts``.

    ``w_hat' = -phi(w)'theta + K (w - w_hat) + u/J``, ``theta' = -Gamma phi(w) (w - w_hat)``,
    ``F_hat = J phi(w)'theta``, with ``theta`` the friction parameters divided by ``J``.

    Parameters
    ----------
    J : float
        The observer's inertia, kg·m² (rotary) or kg (linear), ``> 0``.
    K : float
        Velocity-observer gain, 1/s, ``0 < K·Ts <= 2``.
    gamma : float or sequence of float
        Adaptation gains, one per term or one for all (diagonal ``Gamma``), ``> 0``, in
        1/s² divided by the square of the term's regressor unit (viscous: 1/(s²·(rad/s)²)).
        The bounded terms' sum (``coulomb`` or the larger per-direction level, plus
        ``offset``) times ``Ts²`` must be ``<= 4``.
    Ts : float
        Sample time, s, ``> 0``.
    terms : sequence of str
        Regressor terms, each once, from :data:`REGRESSOR_TERMS`; ``coulomb`` excludes
        ``coulomb_positive``/``coulomb_negative``, and ``offset`` excludes having both
        of them (not separable).
    theta0 : sequence of float or None
        Initial estimates in force units (one per term); None is zeros.
    w_hat0 : float
        Initial velocity estimate, rad/s or m/s.

    Raises
    ------
    ParameterError
        On a value out of range or a gain beyond the discretisation's limit (the message
        says how small ``Ts`` must be or how large the gains may be).

    References
    ----------
    Paper (2), (3), (7)–(12) for one term; ``docs/multi-parameter-observer.md``.

    Examples
    --------
    >>> obs = StreamingMultiParameterObserver(
    ...     J=95.1089, K=20.0, gamma=(100.0, 100.0 / 0.15**2, 100.0), Ts=1e-3,
    ...     terms=("coulomb", "viscous", "offset"))
    >>> obs.step(0.1, 30.0)  # the first sample returns the initial estimate
    0.0
    >>> trace = obs.run(w, u)  # doctest: +SKIP
    >>> trace.parameters["viscous"][-1]  # doctest: +SKIP
    """

    observer = "multi-parameter"

    def __init__(
        self,
        J: float,
        K: float,
        gamma: float | Sequence[float],
        Ts: float,
        terms: Sequence[str] = ("coulomb", "viscous", "offset"),
        theta0: Sequence[float] | None = None,
        w_hat0: float = 0.0,
    ) -> None:
        owner = type(self).__name__
        terms = (terms,) if isinstance(terms, str) else tuple(terms)
        theta0 = (0.0,) * len(terms) if theta0 is None else theta0
        s = build_settings(
            MultiParameterSettings,
            owner,
            J=J,
            K=K,
            gamma=per_term(gamma, len(terms)),
            Ts=Ts,
            terms=terms,
            theta0=per_term(theta0, len(terms)),
            w_hat0=w_hat0,
        )
        self._setup(owner, s.J, s.K, s.gamma, s.Ts, s.terms, [t / s.J for t in s.theta0], s.w_hat0)

    def _setup(self, owner, J, K, gamma, Ts, terms, theta0_accel, w_hat0, gamma_name="gamma"):
        self._J, self._K, self._Ts, self._terms = float(J), float(K), float(Ts), tuple(terms)
        self._term_gamma = dict(zip(self._terms, map(float, gamma), strict=True))
        # The kernel's five slots in REGRESSOR_TERMS order; absent terms have gain 0.
        self._slots = np.array([REGRESSOR_TERMS.index(t) for t in terms], dtype=np.int64)
        self._gamma = np.zeros(kern.N_SLOTS)
        self._gamma[self._slots] = gamma
        self._inv_J = 1.0 / self._J
        self._gamma_name = gamma_name
        check_K(owner, K, Ts)
        bounded = self._bounded_gamma_sum()
        if bounded * Ts**2 > GAMMA_TS2_LIMIT:
            label = self._bounded_label()
            raise ParameterError(
                f"{owner}.{gamma_name}: {label}·Ts² = {bounded * Ts**2:.6g} exceeds "
                f"{GAMMA_TS2_LIMIT:g}, the limit of the discretisation (discrete error poles "
                f"in the right half of the unit disc); use Ts <= {2 / math.sqrt(bounded):.6g} s "
                f"or {label} <= {GAMMA_TS2_LIMIT / Ts**2:.6g}"
            )
        if "viscous" in terms:
            g_v = self._term_gamma["viscous"]
            self._speed_limit = math.sqrt((GAMMA_TS2_LIMIT / Ts**2 - bounded) / g_v)
        else:
            self._speed_limit = math.inf
        self._state_names = ("w_prev", "u_prev", "started", "w_hat", *self._theta_names())
        self._snapshot_index = np.concatenate([np.arange(kern.S_THETA), kern.S_THETA + self._slots])
        self._initial = np.zeros(kern.N_MULTI_STATE)
        self._initial[kern.S_W_HAT] = w_hat0
        self._initial[kern.S_THETA + self._slots] = theta0_accel
        self.reset()

    def _theta_names(self) -> list[str]:
        return [f"theta_{t}" for t in self._terms]

    def _bounded_gamma_sum(self) -> float:
        g = self._term_gamma
        level = max(
            g.get("coulomb", 0.0), g.get("coulomb_positive", 0.0), g.get("coulomb_negative", 0.0)
        )
        return float(level + g.get("offset", 0.0))

    def _bounded_label(self) -> str:
        if self._gamma_name != "gamma":
            return self._gamma_name
        parts = [f"{self._gamma_name}[{t}]" for t in self._terms if t != "viscous"]
        return "(" + " + ".join(parts) + ")" if len(parts) > 1 else parts[0]

    def _speed_limit_reason(self, speed: float) -> str:
        bounded = self._bounded_gamma_sum()
        g_v = self._term_gamma["viscous"]
        s = bounded + g_v * speed * speed  # inf, not OverflowError, for a speed like 1e308
        if not math.isfinite(s):
            return OVERFLOW_REASON
        return (
            f"phi'Gamma phi·Ts² = {s * self._Ts**2:.6g} > {GAMMA_TS2_LIMIT:g}; at this speed "
            f"use Ts <= {2 / math.sqrt(s):.6g} s or gamma[viscous] <= "
            f"{(GAMMA_TS2_LIMIT / self._Ts**2 - bounded) / speed**2:.6g}"
        )

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The terms this observer estimates."""
        return self._terms

    @property
    def estimates(self) -> dict[str, float]:
        """Current estimates in force units (N·m or N; viscous N·m·s/rad or N·s/m)."""
        theta = self._state[kern.S_THETA + self._slots]
        return {t: float(self._J * v) for t, v in zip(self._terms, theta, strict=True)}

    @property
    def w_hat(self) -> float:
        """Current velocity estimate, rad/s or m/s."""
        return float(self._state[kern.S_W_HAT])

    def kernel_arguments(self) -> dict[str, Any]:
        """The arguments of the step kernel before the first sample, less ``w`` and ``u``.

        ``state`` (9,) is the initial state, ``gamma`` the five slots' gains (0 for a term
        not estimated); :mod:`frictionlab.codegen` bakes them into the generated C.
        """
        return {
            "state": self._initial.copy(), "gamma": tuple(float(g) for g in self._gamma),
            "K": self._K, "J": self._J, "inv_J": self._inv_J, "Ts": self._Ts,
        }  # fmt: skip

    def step(self, w: float, u: float) -> float:
        """Take one sample: velocity ``w`` (rad/s or m/s), input ``u`` (N·m or N).

        Returns
        -------
        float
            ``F_hat = J phi(w)'theta_hat`` at this sample, N·m or N.
        """
        w, u = self._sample(w, u)
        self._check_sample(w, u, "")
        return kern.multi_parameter_step(
            self._state, self._gamma, self._K, self._J, self._inv_J, self._Ts, w, u
        )

    def run(self, w: Any, u: Any) -> ObserverTrace:
        """Run the compiled observer over arrays ``w``, ``u`` of shape (n,), from the current
        state; the object is left in the final state. Same numbers as :meth:`step` per sample.

        A non-finite sample or one beyond :attr:`speed_limit` is a ParameterError naming
        its index, and the state is left unchanged.
        """
        w, u = self._arrays(w, u)
        n, m = w.shape[0], len(self._terms)
        F, w_hat, theta = np.empty(n), np.empty(n), np.empty((m, n))
        state = self._state.copy()
        bad = kern.multi_parameter_run(
            state, self._gamma, self._K, self._J, self._inv_J, self._Ts, self._speed_limit,
            self._slots, w, u, F, w_hat, theta,
        )  # fmt: skip
        if bad >= 0:
            raise self._refused(w, u, bad)
        self._state = state
        return ObserverTrace(F, w_hat, MappingProxyType(dict(zip(self._terms, theta, strict=True))))


class StreamingAdaptiveObserver(StreamingMultiParameterObserver):
    """The paper's adaptive Coulomb observer (2)+(12) at sample time ``Ts``.

    The multi-parameter observer with the single term ``coulomb`` and ``Gamma = L``:
    ``w_hat' = -a_c_hat sgn(w) + K (w - w_hat) + u/J``, ``a_c_hat' = -L (w - w_hat) sgn(w)``,
    ``F_hat = J a_c_hat sgn(w)`` (3).

    Parameters
    ----------
    J : float
        The observer's inertia, kg·m² or kg, ``> 0``.
    K : float
        Velocity-observer gain, 1/s, ``0 < K·Ts <= 2``. Paper: 72.
    L : float
        Adaptation gain, 1/s², ``0 < L·Ts² <= 4``. Paper: 1296 (ζ = 1, ωn = 36 rad/s, (62)–(63)).
    Ts : float
        Sample time, s.
    a_c_hat0 : float
        Initial estimate of ``a_c = Fc/J``, rad/s² or m/s².
    w_hat0 : float
        Initial velocity estimate, rad/s or m/s.

    References
    ----------
    Paper (2), (3), (12), (62)–(66).
    """

    observer = "adaptive"

    def __init__(
        self, J: float, K: float, L: float, Ts: float, a_c_hat0: float = 0.0, w_hat0: float = 0.0
    ) -> None:
        owner = type(self).__name__
        s = build_settings(
            MultiParameterSettings,
            owner,
            {"gamma": "L", "theta0": "a_c_hat0"},
            J=J,
            K=K,
            gamma=(L,),
            Ts=Ts,
            terms=("coulomb",),
            theta0=(a_c_hat0,),
            w_hat0=w_hat0,
        )
        # theta0 holds a_c_hat0 itself (acceleration units): no J·a/J round trip.
        self._setup(owner, s.J, s.K, s.gamma, s.Ts, s.terms, s.theta0, s.w_hat0, gamma_name="L")

    def _theta_names(self) -> list[str]:
        return ["a_c_hat"]

    @property
    def a_c_hat(self) -> float:
        """Current estimate of the Coulomb coefficient ``a_c = Fc/J``, rad/s² or m/s²."""
        return float(self._state[kern.S_THETA])  # slot 0: coulomb


class StreamingFriedlandPark(StreamingObserverBase):
    """The Friedland–Park Coulomb observer (original form) at sample time ``Ts``.

    ``a_c_hat = z - g(w)``, ``z' = g'(w) (u/J - a_c_hat sgn(w))``, ``g(w) = k |w|^mu``, so
    that ``e_a' = -k mu |w|^(mu-1) e_a`` on the Coulomb plant (59); ``F_hat = J a_c_hat sgn(w)``.
    See :class:`frictionlab.observers.FriedlandPark` for why the original form.

    Parameters
    ----------
    J : float
        The observer's inertia, kg·m² or kg, ``> 0``.
    k : float
        Gain, ``> 0``; ``k μ |w|^(μ-1)·Ts <= 2`` (for ``μ = 1``: ``k·Ts <= 2``).
    mu : float
        Exponent, ``>= 1``.
    Ts : float
        Sample time, s.
    a_c_hat0 : float
        Initial estimate of ``a_c = Fc/J``, rad/s² or m/s².

    References
    ----------
    Paper (56)–(61); Friedland & Park (1992).
    """

    observer = "friedland-park"

    def __init__(self, J: float, k: float, mu: float, Ts: float, a_c_hat0: float = 0.0) -> None:
        owner = type(self).__name__
        s = build_settings(FriedlandParkSettings, owner, J=J, k=k, mu=mu, Ts=Ts, a_c_hat0=a_c_hat0)
        self._J, self._k, self._mu, self._Ts = s.J, s.k, s.mu, s.Ts
        self._inv_J = 1.0 / s.J
        if s.mu == 1.0:
            if s.k * s.Ts > K_TS_LIMIT:
                raise ParameterError(
                    f"{owner}.k: k·Ts = {s.k * s.Ts:.6g} exceeds {K_TS_LIMIT:g}, the limit of the "
                    f"discretisation (the error pole of (59) turns negative real); use "
                    f"Ts <= {K_TS_LIMIT / s.k:.6g} s or k <= {K_TS_LIMIT / s.Ts:.6g}"
                )
            self._speed_limit = math.inf
        else:
            self._speed_limit = (K_TS_LIMIT / (s.k * s.mu * s.Ts)) ** (1.0 / (s.mu - 1.0))
        self._state_names = ("w_prev", "u_prev", "started", "a_c_hat")
        self._snapshot_index = np.arange(4)
        self._initial = np.array([0.0, 0.0, 0.0, s.a_c_hat0], dtype=np.float64)
        self.reset()

    def _speed_limit_reason(self, speed: float) -> str:
        try:
            G = self._k * self._mu * speed ** (self._mu - 1.0)
        except OverflowError:
            G = math.inf
        if not math.isfinite(G):
            return OVERFLOW_REASON
        return (
            f"k·mu·|w|^(mu-1)·Ts = {G * self._Ts:.6g} > {K_TS_LIMIT:g}; at this speed use "
            f"Ts <= {K_TS_LIMIT / G:.6g} s or k <= {K_TS_LIMIT * self._k / (G * self._Ts):.6g}"
        )

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """The terms this observer estimates: ``("coulomb",)``."""
        return ("coulomb",)

    @property
    def estimates(self) -> dict[str, float]:
        """Current estimate ``{"coulomb": J a_c_hat}``, N·m or N."""
        return {"coulomb": float(self._J * self._state[kern.S_A_C_HAT])}

    @property
    def a_c_hat(self) -> float:
        """Current estimate of ``a_c = Fc/J``, rad/s² or m/s²."""
        return float(self._state[kern.S_A_C_HAT])

    def kernel_arguments(self) -> dict[str, Any]:
        """The arguments of the step kernel before the first sample, less ``w`` and ``u``
        (``state`` (4,) the initial state); :mod:`frictionlab.codegen` bakes them in."""
        return {
            "state": self._initial.copy(), "k": self._k, "mu": self._mu, "J": self._J,
            "inv_J": self._inv_J, "Ts": self._Ts,
        }  # fmt: skip

    def step(self, w: float, u: float) -> float:
        """Take one sample ``w`` (rad/s or m/s), ``u`` (N·m or N); returns ``F_hat``, N·m or N."""
        w, u = self._sample(w, u)
        self._check_sample(w, u, "")
        return kern.friedland_park_step(
            self._state, self._k, self._mu, self._J, self._inv_J, self._Ts, w, u
        )

    def run(self, w: Any, u: Any) -> ObserverTrace:
        """Compiled run over arrays (n,), as :meth:`StreamingMultiParameterObserver.run`."""
        w, u = self._arrays(w, u)
        F, coulomb = np.empty(w.shape[0]), np.empty(w.shape[0])
        state = self._state.copy()
        bad = kern.friedland_park_run(
            state, self._k, self._mu, self._J, self._inv_J, self._Ts, self._speed_limit,
            w, u, F, coulomb,
        )  # fmt: skip
        if bad >= 0:
            raise self._refused(w, u, bad)
        self._state = state
        return ObserverTrace(F, None, MappingProxyType({"coulomb": coulomb}))
