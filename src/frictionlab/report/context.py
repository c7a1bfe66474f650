"""What every claim is decided on, computed once: the runs and their hold measures.

:class:`ClaimContext` holds the reproduction's runs, the hold-window measures of each
(:class:`TraceMeasures`) and the drift of â_c in the LuGre holds
(:func:`frictionlab.report.drift.hold_drift`); ``ClaimContext.of(rep)`` computes them,
and the claims, the tables, the figures and the report read them from it, so a measure
is taken once and a convention (how long after a jump a hold starts, which velocity is
sliding) has one name.

Conventions (chosen before looking at verdicts, stated in the report):

* :data:`TRANSIENT_SKIP` — the closed loop's transient after a jump is over after
  0.3 s (the ITAE loop at 62.8 rad/s settles in about 0.13 s);
* :data:`STEADY_SKIP` — oscillation measures (chattering, hunting, the drift) use the
  holds from 1 s after each jump, where no transient of the jump is left;
* :data:`VELOCITY_THRESHOLD` — a velocity reversal or slip counts only beyond the
  Stribeck velocity ``ws = 0.01 rad/s`` of Table 2 (real sliding, not pre-sliding);
* :data:`CHATTER_SETTLE` — the chatter-free claim's hold peak-to-peak of ``u`` is taken
  from 2.5 s after each jump, the second half of the paper's 5 s holds, where every
  compensator's move and the slips after it are over (the paper form's chatter is
  stationary from about 0.5 s on);
* :data:`CHATTER_DWELL_MAX` — the longest dwell time of the hold oscillation: a whole
  run's step-grid dwell record also holds the dwells of the moves between holds (80 ms
  and longer on the paper's LuGre runs, against at most 12 ms in a hold).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from frictionlab.errors import ParameterError
from frictionlab.report.drift import HoldDrift, hold_drift
from frictionlab.report.framework import finite, undecidable
from frictionlab.report.runs import Reproduction
from frictionlab.report.traces import HoldStats, hold_stats, reversal_overshoot_percent

__all__ = [
    "CHATTER_DWELL_MAX",
    "CHATTER_SETTLE",
    "DRIFT_CASES",
    "STEADY_SKIP",
    "TRANSIENT_SKIP",
    "VELOCITY_THRESHOLD",
    "ClaimContext",
    "TraceMeasures",
    "drift_measures",
    "measure_traces",
]

TRANSIENT_SKIP = 0.3
STEADY_SKIP = 1.0
VELOCITY_THRESHOLD = 0.01
CHATTER_SETTLE = 2.5
CHATTER_DWELL_MAX = 0.05

#: The LuGre cases whose adaptive runs the drift claim measures.
DRIFT_CASES = ("lugre-62.8", "lugre-220")


@dataclass(frozen=True)
class TraceMeasures:
    """Hold-window measures of every run of a reproduction.

    Attributes
    ----------
    steady : dict
        ``(case, mode) -> HoldStats`` from :data:`STEADY_SKIP` after each jump.
    growth : dict
        ``(case, mode) -> HoldStats`` from :data:`TRANSIENT_SKIP` after each jump.
    refined_growth : dict
        The same at ``dt / 2`` for the refined runs.
    refined_steady : dict
        ``STEADY_SKIP`` measures at ``dt / 2`` for the refined runs.
    overshoot : dict
        ``(case, mode) -> list`` of position overshoots at the jumps, percent.
    """

    steady: dict[tuple[str, str], HoldStats]
    growth: dict[tuple[str, str], HoldStats]
    refined_growth: dict[tuple[str, str], HoldStats]
    refined_steady: dict[tuple[str, str], HoldStats]
    overshoot: dict[tuple[str, str], list[float]]


def _named(key: tuple[str, str], what: str, compute):
    """``compute()``, with a ValueError from it re-raised naming the run and the measure."""
    try:
        return compute()
    except ValueError as exc:
        raise ParameterError(f"{key[0]} {key[1]}, {what}: {exc}") from exc


def measure_traces(rep: Reproduction) -> TraceMeasures:
    """Compute the hold-window measures of every run of ``rep``."""

    def stats(runs: dict, skip: float, what: str) -> dict:
        return {
            k: _named(k, what, lambda r=r: hold_stats(r, skip=skip, threshold=VELOCITY_THRESHOLD))
            for k, r in runs.items()
        }

    return TraceMeasures(
        steady=stats(rep.results, STEADY_SKIP, "hold measures"),
        growth=stats(rep.results, TRANSIENT_SKIP, "hold growth measures"),
        refined_growth=stats(rep.refined, TRANSIENT_SKIP, "hold growth measures at dt/2"),
        refined_steady=stats(rep.refined, STEADY_SKIP, "hold measures at dt/2"),
        overshoot={k: reversal_overshoot_percent(r) for k, r in rep.results.items()},
    )


def drift_measures(rep: Reproduction) -> dict[str, HoldDrift]:
    """:func:`frictionlab.report.drift.hold_drift` of the adaptive run of each :data:`DRIFT_CASES`.

    References
    ----------
    Paper eqs. (12)–(14); :mod:`frictionlab.report.drift`.
    """
    return {c: hold_drift(rep.results[(c, "adaptive")], skip=STEADY_SKIP) for c in DRIFT_CASES}


#: The hold measures every claim's accessor checks for finiteness.
_HOLD_FIELDS = (
    "abs_error_start",
    "abs_error_max",
    "abs_error_end",
    "mean_abs_error_first_half",
    "mean_abs_error_second_half",
    "error_peak_to_peak",
)


@dataclass(frozen=True)
class ClaimContext:
    """The runs of a reproduction and their measures, handed to every claim once.

    Attributes
    ----------
    rep : Reproduction
        The runs.
    measures : TraceMeasures or None
        Their hold-window measures (None where no claim that needs them is decided).
    drifts : dict
        ``case -> HoldDrift`` of :data:`DRIFT_CASES` (empty where not measured).
    """

    rep: Reproduction
    measures: TraceMeasures | None = None
    drifts: dict[str, HoldDrift] = field(default_factory=dict)

    @classmethod
    def of(cls, rep: Reproduction) -> ClaimContext:
        """The context of ``rep`` with every measure computed."""
        return cls(rep=rep, measures=measure_traces(rep), drifts=drift_measures(rep))

    def holds(self, claim: str, key: tuple[str, str], *, growth: bool = False) -> HoldStats:
        """The hold measures of run ``key`` (from :data:`TRANSIENT_SKIP` with ``growth``,
        else :data:`STEADY_SKIP`); ParameterError when there are none or one is NaN."""
        which = "hold growth measures" if growth else "hold measures"
        what = f"{key[0]} {key[1]} {which}"
        table = {} if self.measures is None else (
            self.measures.growth if growth else self.measures.steady
        )  # fmt: skip
        return _checked_holds(claim, what, table.get(key))

    def refined_holds(self, claim: str, key: tuple[str, str]) -> HoldStats | None:
        """The growth measures of ``key`` at ``dt / 2``, None where it was not refined."""
        table = {} if self.measures is None else self.measures.refined_growth
        if key not in table:
            return None
        return _checked_holds(claim, f"{key[0]} {key[1]} hold growth measures at dt/2", table[key])

    def itae(self, claim: str, case: str, mode: str) -> float:
        """The ITAE of run ``(case, mode)``, rad·s², finite and > 0."""
        itae = self.rep.results[(case, mode)].metrics.itae
        return finite(claim, f"{case} {mode} ITAE", itae, positive=True)

    def overshoots(self, claim: str, key: tuple[str, str], n: int = 2) -> list[float]:
        """Position overshoots of run ``key`` (at least ``n``, all finite), percent."""
        values = None if self.measures is None else self.measures.overshoot.get(key)
        what = f"{key[0]} {key[1]} position overshoot"
        if values is None or len(values) < n:
            raise undecidable(claim, what, f"has {len(values or [])} jumps, fewer than {n}")
        return [finite(claim, f"{what} at jump {i}", v) for i, v in enumerate(values)]

    def reference(self, claim: str):
        """The square-wave reference of the paper's runs (amplitude, rad; frequency, Hz)."""
        ref = self.rep.results[("lugre-62.8", "none")].scenario.reference
        finite(claim, "the reference amplitude", getattr(ref, "amplitude", None), positive=True)
        return ref


def _checked_holds(claim: str, what: str, stats: HoldStats | None) -> HoldStats:
    if stats is None:
        raise undecidable(claim, what, "are missing")
    if not stats.windows:
        raise undecidable(claim, what, "have no hold window (is the run too short?)")
    for name in _HOLD_FIELDS:
        if not all(math.isfinite(v) for v in getattr(stats, name)):
            raise undecidable(claim, what, f"have a non-finite {name}")
    return stats
