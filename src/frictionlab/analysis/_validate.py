"""Argument validation shared by the analysis modules (private)."""

from __future__ import annotations

import math

from frictionlab.errors import DesignSpecificationError

__all__ = [
    "WN_RANGE",
    "ZETA_RANGE",
    "DesignSpecificationError",
    "check_closed",
    "check_gains",
    "check_range",
    "format_interval",
]


def format_interval(
    lower: float, upper: float, *, lower_closed: bool = True, upper_closed: bool = True
) -> str:
    """The one way ranges are written in messages: ``[1e-06, 1e+06]``, ``(0, inf)``.

    Bounds are printed with ``%g`` (``inf`` for an infinite one, which is always open).
    """
    lo = "-inf" if lower == -math.inf else f"{lower:g}"
    hi = "inf" if upper == math.inf else f"{upper:g}"
    left = "[" if lower_closed and math.isfinite(lower) else "("
    right = "]" if upper_closed and math.isfinite(upper) else ")"
    return f"{left}{lo}, {hi}{right}"


def check_range(
    parameter: str, value: object, *, lower_closed: bool = False, upper: float = math.inf
) -> float:
    """Return ``value`` as a float if it lies in ``(0, upper)`` (``[0, upper)``).

    Raises
    ------
    DesignSpecificationError
        For NaN, infinities, non-numbers and values out of range.
    """
    allowed = format_interval(0.0, upper, lower_closed=lower_closed, upper_closed=False)
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise DesignSpecificationError(parameter, allowed, value) from None
    ok = math.isfinite(x) and (x >= 0.0 if lower_closed else x > 0.0) and x < upper
    if not ok:
        raise DesignSpecificationError(parameter, allowed, x)
    return x


#: Supported damping ratios, closed interval. Below 1e-6 the step response oscillates
#: more than 10⁶ half periods before it settles and the phase of ``cos(ωd t)`` is no
#: longer known to double precision; above 1e6 the slow pole ``≈ ωn/(2ζ)`` is ``1e-12``
#: of ``ωn`` and the subsystems are too stiff for the bound (30). Both are far outside
#: any observer design.
ZETA_RANGE = (1e-6, 1e6)

#: Supported natural frequencies, rad/s, closed interval: ``L = ωn²``, ``K = 2ζωn`` and
#: the settling times stay finite, normal floating-point numbers for every ζ in
#: ``ZETA_RANGE``.
WN_RANGE = (1e-100, 1e100)


def check_closed(parameter: str, value: object, bounds: tuple[float, float]) -> float:
    """``value`` as a float in the closed interval ``bounds``, else the module's error."""
    lo, hi = bounds
    allowed = format_interval(lo, hi)
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise DesignSpecificationError(parameter, allowed, value) from None
    if not (math.isfinite(x) and lo <= x <= hi):
        raise DesignSpecificationError(parameter, allowed, x)
    return x


def check_gains(K: object, L: object) -> tuple[float, float]:
    """``(K, L)`` as floats with ``ωn = sqrt(L)`` in ``WN_RANGE``, ``ζ = K/(2ωn)`` in
    ``ZETA_RANGE``; the error names ``L`` or ``K`` with its closed range (``K``'s for this
    ``L``), written as every range is (:func:`format_interval`)."""
    L = check_closed("L", L, (WN_RANGE[0] ** 2, WN_RANGE[1] ** 2))
    wn = math.sqrt(L)
    lo, hi = 2.0 * ZETA_RANGE[0] * wn, 2.0 * ZETA_RANGE[1] * wn
    try:
        return check_closed("K", K, (lo, hi)), L
    except DesignSpecificationError as exc:
        why = f" (ζ = K/(2 sqrt(L)) in {format_interval(*ZETA_RANGE)})"
        raise DesignSpecificationError("K", exc.allowed + why, exc.value) from None
