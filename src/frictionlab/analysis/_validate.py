"""Argument validation shared by the analysis modules (private)."""

from __future__ import annotations

import math

__all__ = ["DesignSpecificationError", "check_range"]


class DesignSpecificationError(ValueError):
    """A request that cannot be met; names the parameter and its allowed range.

    Attributes
    ----------
    parameter : str
        Name of the offending argument (``"zeta"``, ``"overshoot_percent"``, ...).
    allowed : str
        The allowed range, e.g. ``"[0, 100)"``.
    value : object
        The value given.
    """

    def __init__(self, parameter: str, allowed: str, value: object) -> None:
        self.parameter = parameter
        self.allowed = allowed
        self.value = value
        super().__init__(f"{parameter} must be a finite number in {allowed}; got {value!r}")


def check_range(
    parameter: str, value: object, *, lower_closed: bool = False, upper: float = math.inf
) -> float:
    """Return ``value`` as a float if it lies in ``(0, upper)`` (``[0, upper)``).

    Raises
    ------
    DesignSpecificationError
        For NaN, infinities, non-numbers and values out of range.
    """
    upper_text = "inf" if upper == math.inf else f"{upper:g}"
    allowed = f"{'[' if lower_closed else '('}0, {upper_text})"
    try:
        x = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise DesignSpecificationError(parameter, allowed, value) from None
    ok = math.isfinite(x) and (x >= 0.0 if lower_closed else x > 0.0) and x < upper
    if not ok:
        raise DesignSpecificationError(parameter, allowed, x)
    return x
