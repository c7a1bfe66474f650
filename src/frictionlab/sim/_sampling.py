"""A scenario's sample times, checked: the controller's and the compensator's.

``[controller] sample_time`` makes the loop sampled (``docs/sampled-control.md``); the
compensator's ``sample_time`` defaults to it and must equal it or be a whole multiple of
it; with RK4 the controller's must be a whole number of steps ``dt``. A compensator with
states runs sampled only through its discrete form (its streaming observer, whose
construction checks the discretisation's stability limits); one without states is
evaluated at the sampled velocity. :func:`sample_times` is called by the scenario's
validation, so a scenario file's sample times are refused where it is read.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from frictionlab._params import ParameterError

__all__ = ["SampleTimes", "sample_times"]

_WHOLE = 1e-9
"""Relative tolerance of "a whole number" (of steps, of controller samples)."""


@dataclass(frozen=True)
class SampleTimes:
    """The sample times of a sampled loop.

    Attributes
    ----------
    controller : float
        The controller's sample time ``Ts``, s.
    compensator : float
        The compensator's, s: ``controller`` or a whole multiple of it.
    per_observer : int
        Controller samples per compensator sample (``compensator / controller``).
    """

    controller: float
    compensator: float
    per_observer: int

    def steps(self, dt: float) -> int:
        """RK4 steps ``dt`` per controller sample (a whole number, checked)."""
        return max(1, round(self.controller / dt))


def _whole(ratio: float) -> int | None:
    n = round(ratio)
    return n if n >= 1 and abs(ratio - n) <= _WHOLE * n else None


def sample_times(scenario: Any) -> SampleTimes | None:
    """The checked sample times of ``scenario``; ``None`` for a continuous loop.

    Raises
    ------
    ValueError
        A compensator sample time without a controller one, a controller sample time
        that is not a whole number of RK4 steps ``dt``, a
        compensator sample time that is not the controller's or a whole multiple of it,
        a compensator with states and no discrete form, or gains beyond the limits of
        the discretisation at the compensator's sample time; each names the parameters
        and their allowed values.
    """
    controller = getattr(scenario.controller, "sample_time", None)
    compensator = scenario.compensator
    ts_c = getattr(compensator, "sample_time", None)
    if controller is None:
        if ts_c is not None:
            raise ParameterError(
                f"compensator.sample_time ({ts_c:g} s) needs a sampled controller: set "
                "controller.sample_time too (the compensator's is it or a whole multiple of it)"
            )
        return None
    settings = scenario.settings
    dt = settings.dt
    if settings.integrator == "rk4" and _whole(controller / dt) is None:
        lo = max(1, math.floor(controller / dt)) * dt
        raise ParameterError(
            f"controller.sample_time ({controller:g} s) must be a whole number of RK4 steps "
            f"settings.dt ({dt:g} s), at least one; the nearest are {lo:.10g} s and "
            f"{math.ceil(controller / dt) * dt:.10g} s"
        )
    ts_c = controller if ts_c is None else ts_c
    per_observer = _whole(ts_c / controller)
    if per_observer is None:
        raise ParameterError(
            f"compensator.sample_time ({ts_c:g} s) must equal controller.sample_time "
            f"({controller:g} s) or be a whole multiple of it; the nearest are "
            f"{max(1, math.floor(ts_c / controller)) * controller:.10g} s and "
            f"{math.ceil(ts_c / controller) * controller:.10g} s"
        )
    discrete_observer(scenario, ts_c)
    return SampleTimes(controller, per_observer * controller, per_observer)


def discrete_observer(scenario: Any, Ts: float) -> Any:
    """The compensator's discrete form at ``Ts`` (s): its streaming observer, or ``None``
    for a compensator without states; refused (``ValueError``) for one with states and
    no discrete form, or with gains beyond the discretisation's limits at ``Ts``."""
    compensator = scenario.compensator
    kind = getattr(compensator, "kind", type(compensator).__name__)
    form = getattr(compensator, "discrete_observer", None)
    try:
        observer = form(scenario.plant, Ts) if callable(form) else None
    except ParameterError as exc:
        raise ParameterError(
            f"compensator.sample_time = {Ts:g} s: the discrete {kind} observer refuses its "
            f"gains: {exc}"
        ) from None
    if observer is None and compensator.block_states():
        raise ParameterError(
            f"compensator.{kind}: has no discrete form, so it cannot run in a sampled loop "
            f"(sample time {Ts:g} s); the sampled compensators are adaptive, friedland-park, "
            "multi-parameter and those without states (none, fixed), or leave "
            "controller.sample_time out for a continuous loop"
        )
    return observer
