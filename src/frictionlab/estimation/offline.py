"""The streaming observers run offline over a log, with gains derived from the log.

Default gains (each can be overridden):

* a settling time ``T`` = the shorter of 5 % of the log's duration and the mean time
  between velocity reversals, ``ζ = 1`` and ``ωn = 6/T`` by (66), then ``K = 2ζωn``
  (63) and ``L = ωn²`` (62) for the paper's observer;
* the multi-parameter observer gets the same ``K``, and per term
  ``Γ_j = L / mean(φ_j(w)²)`` over the log: the error system of term ``j`` alone,
  ``e'' + K e' + Γ_j φ_j² e = 0``, then has on average the paper's characteristic
  polynomial ``s² + K s + L`` (for ``sgn`` and the offset ``φ² = 1`` and ``Γ = L``; the
  viscous gain is scaled by the mean square speed);
* Friedland–Park with ``μ = 1`` (its error ``e' = −k e`` (59) then decays at a rate
  independent of the speed and has no speed limit) and ``k = 4/T`` (2 % in ``T``).

Why: on EMPS (24.8 s, 7 reversals, 3.1 s apart) 5 % is the shortest settling time at
which the multi-parameter estimates are steady over the last 20 % of the log; shorter
ones follow the force ripple, longer ones have not separated Coulomb from viscous
friction by then. On a long log 5 % alone would be far slower than the motion, and the
direction in which ``sgn(w)`` and ``w`` are alike (the Coulomb/viscous split) then
converges too slowly to finish within the log (a 1000 s log with reversals every 3.8 s:
Fc 30 % off at ``T = 50 s``, 0.2 % at ``T = 3.8 s``): the settling time is capped at
the time between reversals (``docs/measured-data.md``).

Each observer's estimate is summarised over the last ``tail_fraction`` (20 %) of the
log: ``value`` the mean, ``std`` the standard deviation.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from frictionlab._params import ParameterError
from frictionlab.estimation.least_squares import friction_model, friction_regressor, relative_rms

__all__ = [
    "OBSERVER_KEYS",
    "count_reversals",
    "OBSERVERS",
    "ObserverGains",
    "ObserverRun",
    "default_gains",
    "run_observer",
]

OBSERVERS = ("adaptive", "multi-parameter", "friedland-park")
"""Observer names as the command line takes them."""
OBSERVER_KEYS = {
    "adaptive": "adaptive",
    "multi-parameter": "multi_parameter",
    "friedland-park": "friedland_park",
}
"""Observer name -> key in ``estimates.json``."""
SETTLING_FRACTION = 0.05
"""Default settling time of the observers as a fraction of the log's duration (at most)."""
REVERSAL_HYSTERESIS = 0.05
"""A reversal is a change of sign between speeds above this fraction of the largest."""


def count_reversals(velocity: NDArray[np.float64]) -> int:
    """Sign changes of ``velocity`` between samples faster than 5 % of its peak speed
    (noise around standstill is not counted)."""
    v = np.asarray(velocity, dtype=np.float64)
    peak = float(np.max(np.abs(v), initial=0.0))
    if peak == 0.0:
        return 0
    signs = np.sign(v[np.abs(v) > REVERSAL_HYSTERESIS * peak])
    return int(np.count_nonzero(signs[1:] != signs[:-1]))


@dataclass(frozen=True)
class ObserverGains:
    """Gains of the three observers (see the module docs for the defaults).

    Attributes
    ----------
    settling_time : float
        s; the design target of (62)–(63), (66).
    rule : str
        How the settling time was chosen, in words.
    K : float
        1/s.
    L : float
        1/s².
    gamma : dict
        Term -> adaptation gain of the multi-parameter observer (1/s² over the square of
        the regressor's unit).
    fp_k : float
        Friedland–Park gain ``k``.
    fp_mu : float
        Friedland–Park exponent ``μ``.
    """

    settling_time: float
    rule: str
    K: float
    L: float
    gamma: dict[str, float]
    fp_k: float
    fp_mu: float

    def as_dict(self) -> dict:
        """Plain dict for the outputs."""
        return {
            "settling_time_s": self.settling_time,
            "settling_time_rule": self.rule,
            "K_per_s": self.K,
            "L_per_s2": self.L,
            "gamma": dict(self.gamma),
            "friedland_park_k": self.fp_k,
            "friedland_park_mu": self.fp_mu,
        }


def default_gains(
    duration: float,
    velocity: NDArray[np.float64],
    terms: tuple[str, ...],
    *,
    settling_time: float | None = None,
    K: float | None = None,
    L: float | None = None,
    gamma: dict[str, float] | None = None,
    fp_k: float | None = None,
    fp_mu: float = 1.0,
) -> ObserverGains:
    """Observer gains for a log; every argument given overrides its default.

    Parameters
    ----------
    duration : float
        Length of the log, s.
    velocity : ndarray, shape (n,)
        The velocity the observers will see (for the mean squares of the regressors).
    terms : tuple of str
        The multi-parameter observer's terms.
    settling_time : float, optional
        s, > 0; default the shorter of 5 % of ``duration`` and the mean time between
        velocity reversals (:func:`count_reversals`).
    K, L, gamma, fp_k, fp_mu : optional
        Overrides (K 1/s, L 1/s², gamma per term, Friedland–Park k and μ).

    Raises
    ------
    ParameterError
        A non-finite or non-positive settling time, or a gamma for a term not in ``terms``.
    """
    if settling_time is None:
        reversals = count_reversals(velocity)
        fraction = SETTLING_FRACTION * duration
        between = duration / (reversals + 1)
        settling_time = min(fraction, between)
        rule = (
            f"min(5 % of the log = {fraction:.6g} s, mean time between its {reversals} "
            f"velocity reversals = {between:.6g} s)"
        )
    else:
        rule = "given (--settling-time)"
    if not (math.isfinite(settling_time) and settling_time > 0):
        raise ParameterError(
            f"--settling-time must be a finite number > 0 s; got {settling_time!r}"
        )
    wn = 6.0 / settling_time  # (66) with zeta = 1
    K = 2.0 * wn if K is None else float(K)
    L = wn**2 if L is None else float(L)
    chosen = {}
    for term in terms:
        mean_square = float(np.mean(friction_regressor(velocity, term) ** 2))
        chosen[term] = L / mean_square if mean_square > 0 else L
    for term, value in (gamma or {}).items():
        if term not in terms:
            raise ParameterError(
                f"--gamma: {term!r} is not a term of the model ({', '.join(terms)})"
            )
        chosen[term] = float(value)
    fp_k = 4.0 / settling_time if fp_k is None else float(fp_k)
    return ObserverGains(settling_time, rule, K, L, chosen, fp_k, float(fp_mu))


@dataclass(frozen=True, eq=False)
class ObserverRun:
    """What is kept of one observer's run over a log.

    Attributes
    ----------
    name : str
        ``"adaptive"``, ``"multi-parameter"`` or ``"friedland-park"``.
    values, spread : dict
        Term -> mean and standard deviation of the estimate over the tail, force units.
    final : dict
        Term -> the estimate at the last sample.
    series : dict
        Term -> estimate every ``stride``-th sample, shape (ceil(n/stride),); and
        ``"F_hat"``, the friction estimate.
    online_error : float
        Relative RMS of ``u − (J q'' + F_hat)`` over the samples used, the estimate as it
        evolved.
    settings : dict
    """

    name: str
    values: dict[str, float]
    spread: dict[str, float]
    final: dict[str, float]
    series: dict[str, NDArray[np.float64]]
    online_error: float
    settings: dict = field(default_factory=dict)

    def friction(self, velocity: NDArray[np.float64]) -> NDArray[np.float64]:
        """Friction of the observer's final model (the tail means) at ``velocity``."""
        return friction_model(self.values, velocity)


def run_observer(
    name: str,
    velocity: NDArray[np.float64],
    u: NDArray[np.float64],
    sample_time: float,
    inertia: float,
    gains: ObserverGains,
    *,
    terms: tuple[str, ...],
    window: slice,
    stride: int,
    measured_friction: NDArray[np.float64],
    tail_fraction: float = 0.2,
) -> ObserverRun:
    """Run one streaming observer over the whole log and summarise it.

    Parameters
    ----------
    name : str
        One of :data:`OBSERVERS`.
    velocity, u : ndarray, shape (n,)
    sample_time : float
        s.
    inertia : float
        The observers' ``J``.
    gains : ObserverGains
    terms : tuple of str
        The multi-parameter observer's terms.
    window : slice
        The samples free of filter transients (for the tail and the errors).
    stride : int
        Keep every ``stride``-th sample of the estimates.
    measured_friction : ndarray, shape (len(u[window]),)
        ``u − J q''`` over ``window`` (the friction the log shows).
    tail_fraction : float
        Fraction of the log, at its end, over which the estimates are summarised.

    Raises
    ------
    ParameterError
        Unknown observer, or gains the discretisation refuses (from the observer).
    """
    from frictionlab.observers import (
        StreamingAdaptiveObserver,
        StreamingFriedlandPark,
        StreamingMultiParameterObserver,
    )

    if name == "adaptive":
        observer = StreamingAdaptiveObserver(J=inertia, K=gains.K, L=gains.L, Ts=sample_time)
        settings = {"J": inertia, "K": gains.K, "L": gains.L}
    elif name == "multi-parameter":
        gamma = [gains.gamma[t] for t in terms]
        observer = StreamingMultiParameterObserver(
            J=inertia, K=gains.K, gamma=gamma, Ts=sample_time, terms=terms
        )
        settings = {"J": inertia, "K": gains.K, "gamma": dict(gains.gamma), "terms": list(terms)}
    elif name == "friedland-park":
        observer = StreamingFriedlandPark(J=inertia, k=gains.fp_k, mu=gains.fp_mu, Ts=sample_time)
        settings = {"J": inertia, "k": gains.fp_k, "mu": gains.fp_mu}
    else:
        raise ParameterError(
            f"--observers: unknown observer {name!r}; allowed: {', '.join(OBSERVERS)}"
        )
    trace = observer.run(velocity, u)
    n = len(u)
    tail = slice(max(window.start, int(round((1.0 - tail_fraction) * n))), window.stop)
    values, spread, final, series = {}, {}, {}, {}
    for term, estimate in trace.parameters.items():
        values[term] = float(np.mean(estimate[tail]))
        spread[term] = float(np.std(estimate[tail]))
        final[term] = float(estimate[-1])
        series[term] = estimate[::stride].copy()
    series["F_hat"] = trace.F_hat[::stride].copy()
    residual = measured_friction - trace.F_hat[window]
    online = relative_rms(residual, u[window])
    del trace, residual
    settings["tail_fraction"] = tail_fraction
    return ObserverRun(name, values, spread, final, series, online, settings)
