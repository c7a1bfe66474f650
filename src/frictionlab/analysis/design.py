"""Observer gain design from second-order specifications, (62)–(66), and its inverse.

The error matrices ``A_1``, ``A_2`` of (14) share the characteristic polynomial
``s² + K s + L``; matching it with ``s² + 2ζωn s + ωn²`` gives ``L = ωn²`` (62) and
``K = 2ζωn`` (63). Units: ``K`` in 1/s, ``L`` in 1/s², ``ωn`` in rad/s, times in s.

"Settling time" in this module means the paper's rule unless a name says
``exact``:

* ``ζ < 1``: (64), ``Ts = −2 ln(0.02 sqrt(1 − ζ²)) / K``, the time at which the
  envelope ``e^{−ζωn t}/sqrt(1 − ζ²)`` of the step error falls to 2 %;
* ``ζ = 1`` (within ``CRITICAL_DAMPING_RTOL``): (66), ``Ts = 6/ωn``, because (64) is
  infinite there (``ln 0``);
* ``ζ > 1``: the paper gives no rule; we use the exact 2 % settling time of the
  over-damped step response, computed numerically (``exact_settling_time``).

``exact_settling_time`` gives the last time the linear second-order unit step
response ``ωn²/(s² + 2ζωn s + ωn²)`` is 2 % away from 1, for every ``ζ > 0``; at
``ζ = 1`` it is ``5.834/ωn`` against the paper's ``6/ωn``.

References
----------
Paper, section 2.3, eqs. (62)–(66); Golnaraghi and Kuo (2017) for (64)–(65).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from scipy.optimize import brentq

from frictionlab.analysis._validate import (
    WN_RANGE,
    ZETA_RANGE,
    DesignSpecificationError,
    check_closed,
    check_gains,
    check_range,
)

__all__ = [
    "CRITICAL_DAMPING_RTOL",
    "WN_RANGE",
    "ZETA_RANGE",
    "DesignSpecificationError",
    "ObserverDesign",
    "damping_from_overshoot",
    "design_from_damping",
    "design_from_gains",
    "design_from_specs",
    "exact_settling_time",
    "paper_settling_time",
    "second_order_overshoot",
]

#: ``|ζ − 1| <= CRITICAL_DAMPING_RTOL`` counts as critically damped, rule (66).
CRITICAL_DAMPING_RTOL = 1e-9

# Settling band of (64) and (66): 2 % of the final value.
_BAND = 0.02


@dataclass(frozen=True)
class ObserverDesign:
    """Gains of the adaptive observer (2), (12) and what (62)–(66) promise for them.

    Attributes
    ----------
    K : float
        Velocity-error gain, 1/s (63).
    L : float
        Adaptation gain, 1/s² (62).
    zeta : float
        Damping ratio of ``s² + K s + L``, dimensionless.
    wn : float
        Natural frequency, rad/s (``ωn = sqrt(L)``; in Hz divide by 2π).
    settling_time : float
        2 % settling time by the paper's rule (see the module docstring), s.
    overshoot_percent : float
        Percent overshoot (65), ``0`` for ``ζ >= 1``.
    settling_time_rule : str
        ``"(64)"``, ``"(66)"`` or ``"exact"`` (ζ > 1).
    exact_settling_time : float
        Exact 2 % settling time of the linear second-order step response, s.

    References
    ----------
    Paper eqs. (62)–(66).
    """

    K: float
    L: float
    zeta: float
    wn: float
    settling_time: float
    overshoot_percent: float
    settling_time_rule: str
    exact_settling_time: float


def second_order_overshoot(zeta: float) -> float:
    """Percent overshoot of the second-order step response, (65).

    Parameters
    ----------
    zeta : float
        Damping ratio, ``ζ > 0``.

    Returns
    -------
    float
        ``100 exp(−ζπ/sqrt(1 − ζ²))`` for ``ζ < 1`` (equal to (65),
        ``100 exp(−Kπ/sqrt(4L − K²))``), ``0`` for ``ζ >= 1``.

    References
    ----------
    Paper eq. (65).
    """
    zeta = check_range("zeta", zeta)
    if zeta >= 1.0:
        return 0.0
    return 100.0 * math.exp(-zeta * math.pi / math.sqrt(1.0 - zeta * zeta))


def damping_from_overshoot(overshoot_percent: float) -> float:
    """Damping ratio that gives ``overshoot_percent`` by (65); ``1`` for ``0``.

    Parameters
    ----------
    overshoot_percent : float
        Percent overshoot, in ``[0, 100)``.

    Returns
    -------
    float
        ``ζ = ℓ/sqrt(π² + ℓ²)`` with ``ℓ = ln(100/PO)``; ``ζ = 1`` for ``PO = 0``.

    References
    ----------
    Paper eq. (65) solved for ζ.
    """
    po = check_range("overshoot_percent", overshoot_percent, lower_closed=True, upper=100.0)
    if po == 0.0:
        return 1.0
    ell = math.log(100.0 / po)
    return ell / math.hypot(math.pi, ell)


def exact_settling_time(zeta: float, wn: float, tolerance: float = _BAND) -> float:
    """Exact settling time of the unit step response of ``ωn²/(s² + 2ζωn s + ωn²)``.

    The last time ``t`` with ``|y(t) − 1| >= tolerance``.

    Parameters
    ----------
    zeta : float
        Damping ratio, ``ζ > 0``.
    wn : float
        Natural frequency, rad/s, ``ωn > 0``.
    tolerance : float, optional
        Settling band as a fraction of the final value, in ``(0, 1)``; 0.02 (2 %).

    Returns
    -------
    float
        Settling time, s.

    Notes
    -----
    Under-damped: the extrema of ``y`` are at ``t_k = kπ/ωd`` with
    ``|y(t_k) − 1| = e^{−ζωn t_k}``; the last one above the band is followed by a
    monotone descent to the next zero of ``y − 1``, bracketed for Brent's method.
    Critically and over-damped: ``1 − y`` decreases monotonically; solved by Brent's
    method, in the cancellation-free form ``e^{−ζx}(cosh(sx) + ζ sinh(sx)/s)``,
    ``x = ωn t``, ``s = sqrt(ζ² − 1)``.

    References
    ----------
    Paper eqs. (64), (66) give the approximations of this quantity.
    """
    zeta = check_closed("zeta", zeta, ZETA_RANGE)
    wn = check_closed("wn", wn, WN_RANGE)
    tol = check_closed("tolerance", tolerance, (1e-12, 0.5))
    if zeta < 1.0:
        r = math.sqrt(1.0 - zeta * zeta)
        sigma_over_wd = zeta / r

        def err(x: float) -> float:  # y − 1 at x = ωd t
            return -math.exp(-sigma_over_wd * x) * (math.cos(x) + sigma_over_wd * math.sin(x))

        k = math.ceil(math.log(1.0 / tol) / (sigma_over_wd * math.pi)) - 1
        x_peak = k * math.pi
        beta = math.atan(sigma_over_wd)
        x_zero = beta + 0.5 * math.pi + k * math.pi
        x = brentq(lambda x: abs(err(x)) - tol, x_peak, x_zero, xtol=1e-14, rtol=1e-15)
        return x / (wn * r)
    s = math.sqrt((zeta - 1.0) * (zeta + 1.0))
    slow = 1.0 / (zeta + s)  # ζ − s, the slow pole over ωn, without cancellation

    def one_minus_y(x: float) -> float:
        if s == 0.0:
            return math.exp(-x) * (1.0 + x)
        if s * x < 20.0:
            return math.exp(-zeta * x) * (math.cosh(s * x) + zeta * math.sinh(s * x) / s)
        # 1 − ζ/s = −1/(s(ζ + s)), again without cancellation.
        return 0.5 * (
            (1.0 + zeta / s) * math.exp(-slow * x) - math.exp(-(zeta + s) * x) / (s * (zeta + s))
        )

    hi = 1.0
    for _ in range(2100):  # 2**2100 > any finite x: the loop cannot run forever
        if one_minus_y(hi) < tol:
            break
        hi *= 2.0
    x = brentq(lambda x: one_minus_y(x) - tol, 0.0, hi, xtol=1e-14, rtol=1e-15)
    return x / wn


def paper_settling_time(zeta: float, wn: float) -> tuple[float, str]:
    """2 % settling time by the paper's rule and the rule used.

    Parameters
    ----------
    zeta : float
        Damping ratio, ``ζ > 0``.
    wn : float
        Natural frequency, rad/s.

    Returns
    -------
    settling_time : float
        s. (64) for ``ζ < 1``, (66) ``6/ωn`` for ``ζ = 1`` (within
        ``CRITICAL_DAMPING_RTOL``), the exact over-damped value for ``ζ > 1``.
    rule : str
        ``"(64)"``, ``"(66)"`` or ``"exact"``.

    References
    ----------
    Paper eqs. (64), (66).
    """
    zeta = check_closed("zeta", zeta, ZETA_RANGE)
    wn = check_closed("wn", wn, WN_RANGE)
    if abs(zeta - 1.0) <= CRITICAL_DAMPING_RTOL:
        return 6.0 / wn, "(66)"
    if zeta < 1.0:
        K = 2.0 * zeta * wn
        return -2.0 * math.log(_BAND * math.sqrt(1.0 - zeta * zeta)) / K, "(64)"
    return exact_settling_time(zeta, wn), "exact"


def _build(K: float, L: float, zeta: float, wn: float) -> ObserverDesign:
    ts, rule = paper_settling_time(zeta, wn)
    return ObserverDesign(
        K=K,
        L=L,
        zeta=zeta,
        wn=wn,
        settling_time=ts,
        overshoot_percent=second_order_overshoot(zeta),
        settling_time_rule=rule,
        exact_settling_time=exact_settling_time(zeta, wn),
    )


def design_from_damping(zeta: float, wn: float) -> ObserverDesign:
    """Observer gains from damping ratio and natural frequency, (62)–(63).

    Parameters
    ----------
    zeta : float
        Damping ratio, in ``ZETA_RANGE`` = ``[1e-6, 1e6]``.
    wn : float
        Natural frequency, rad/s, in ``WN_RANGE`` = ``[1e-100, 1e100]``.

    Returns
    -------
    ObserverDesign
        ``L = ωn²``, ``K = 2ζωn`` and the promised settling time and overshoot.

    Raises
    ------
    DesignSpecificationError
        If ``zeta`` or ``wn`` is not a finite number in its range.

    References
    ----------
    Paper eqs. (62)–(66).

    Examples
    --------
    >>> d = design_from_damping(1.0, 36.0)
    >>> d.K, d.L, round(d.settling_time, 4)
    (72.0, 1296.0, 0.1667)
    """
    zeta = check_closed("zeta", zeta, ZETA_RANGE)
    wn = check_closed("wn", wn, WN_RANGE)
    return _build(2.0 * zeta * wn, wn * wn, zeta, wn)


def design_from_specs(settling_time: float, overshoot_percent: float) -> ObserverDesign:
    """Observer gains from a 2 % settling time and a percent overshoot.

    ``PO > 0`` fixes ζ by (65), then ``K`` by (64) and ``ωn = K/(2ζ)``;
    ``PO = 0`` means ``ζ = 1`` and ``ωn = 6/Ts`` by (66).

    Parameters
    ----------
    settling_time : float
        Desired 2 % settling time (paper's rule), s, ``> 0``, such that ``ωn`` lies in
        ``WN_RANGE``.
    overshoot_percent : float
        Desired percent overshoot, in ``[0, 100)``, with ``ζ`` of (65) in ``ZETA_RANGE``
        (``PO <= 99.99969``).

    Returns
    -------
    ObserverDesign

    Raises
    ------
    DesignSpecificationError
        If a value is NaN, infinite or out of range.

    References
    ----------
    Paper eqs. (62)–(66).

    Examples
    --------
    >>> d = design_from_specs(6.0 / 36.0, 0.0)
    >>> round(d.K, 9), round(d.L, 6)
    (72.0, 1296.0)
    """
    ts = check_range("settling_time", settling_time)
    po = check_range("overshoot_percent", overshoot_percent, lower_closed=True, upper=100.0)
    if po == 0.0:
        zeta, wn_ts = 1.0, 6.0  # (66): ωn Ts = 6
    else:
        ell = math.log(100.0) - math.log(po)  # ln(100/PO); no overflow for subnormal PO
        zeta = ell / math.hypot(math.pi, ell)
        if zeta < ZETA_RANGE[0]:
            po_max = second_order_overshoot(ZETA_RANGE[0])
            raise DesignSpecificationError("overshoot_percent", f"[0, {po_max!r}]", po)
        # sqrt(1 − ζ²) = π/sqrt(π² + ℓ²), without the cancellation of 1 − ζ² near ζ = 1.
        root = math.pi / math.hypot(math.pi, ell)
        wn_ts = -math.log(_BAND * root) / zeta  # (64) with K = 2ζωn: ωn Ts = −ln(…)/ζ
    lo, hi = wn_ts / WN_RANGE[1], wn_ts / WN_RANGE[0]
    if not lo <= ts <= hi:
        raise DesignSpecificationError(
            "settling_time", f"[{lo:.6g}, {hi:.6g}] s for this overshoot", ts
        )
    wn = wn_ts / ts
    return _build(2.0 * zeta * wn, wn * wn, zeta, wn)


def design_from_gains(K: float, L: float) -> ObserverDesign:
    """The inverse: damping, natural frequency, settling time and overshoot of ``K, L``.

    Parameters
    ----------
    K : float
        Velocity-error gain, 1/s, with ``ζ = K/(2 sqrt(L))`` in ``ZETA_RANGE``.
    L : float
        Adaptation gain, 1/s², in ``[1e-200, 1e200]`` (``ωn`` in ``WN_RANGE``).

    Returns
    -------
    ObserverDesign
        ``ζ = K/(2 sqrt(L))``, ``ωn = sqrt(L)``.

    References
    ----------
    Paper eqs. (62)–(66). The paper's Remark after Fig. 2 gives ``K = 72``,
    ``L = 1296`` as ``ζ = 1``, ``ωn = 226.19 rad/s``; by (62) ``ωn = 36 rad/s``
    (226.19 = 36·2π), and ``Ts = 6/36 = 0.167 s`` agrees with 36 rad/s.

    Examples
    --------
    >>> d = design_from_gains(72.0, 1296.0)
    >>> d.zeta, d.wn, d.settling_time_rule
    (1.0, 36.0, '(66)')
    """
    K, L = check_gains(K, L)
    wn = math.sqrt(L)
    return _build(K, L, K / (2.0 * wn), wn)
