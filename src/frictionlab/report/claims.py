"""The claims of the paper's section 4, each checked against a stated, computed criterion.

Every claim carries the paper's words (paraphrased, with where they stand), the
criterion in words, the numbers it was decided on and the verdict, one of
``"supported"``, ``"partly supported"`` or ``"not supported"``. The evidence sentence
is generated from the numbers, so the report cannot say more than the traces do.

Constants (chosen before looking at verdicts, stated in the report):

* :data:`TRANSIENT_SKIP` — the closed loop's transient after a jump is over after
  0.3 s (the ITAE loop at 62.8 rad/s settles in about 0.13 s);
* :data:`STEADY_SKIP` — oscillation measures (chattering, hunting) use the holds from
  1 s after each jump, where no transient of the jump is left;
* :data:`VELOCITY_THRESHOLD` — a velocity reversal or slip counts only beyond the
  Stribeck velocity ``ws = 0.01 rad/s`` of Table 2 (real sliding, not pre-sliding).

Degenerate input is an error, never a verdict: a run without hold windows (too short),
a non-finite or missing measure (NaN ITAE, NaN overshoot), a zero where a ratio needs
a denominator. Each raises :class:`ValueError` naming the claim, the case, the mode and
the measure, so that a broken run cannot read as "supported" (nor as "not supported").

Over 500 lines: eleven claims in one place, so that a reader reviews them together.
Their thresholds are one declarative table (:data:`THRESHOLDS`, which
``evaluate_claims(thresholds=...)`` overrides); each claim's function turns the measures
and its thresholds into the verdict, the criterion sentence and the evidence sentence.
(A fully declarative specification with evidence templates, as issue 11 sketches, is
not done: the evidence sentences branch on the numbers too much for a template.)
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
from scipy.stats import spearmanr

from frictionlab.errors import ParameterError
from frictionlab.report.runs import CASES, Reproduction
from frictionlab.report.traces import HoldStats, hold_stats, reversal_overshoot_percent

__all__ = [
    "INITIAL_OVERSHOOT_MIN",
    "STEADY_SKIP",
    "THRESHOLDS",
    "TRANSIENT_SKIP",
    "VELOCITY_THRESHOLD",
    "Claim",
    "TraceMeasures",
    "evaluate_claims",
    "measure_traces",
]

TRANSIENT_SKIP = 0.3
STEADY_SKIP = 1.0
VELOCITY_THRESHOLD = 0.01

SUPPORTED = "supported"
PARTLY = "partly supported"
NOT_SUPPORTED = "not supported"

#: An initial position overshoot counts when the first step's exceeds this, percent.
INITIAL_OVERSHOOT_MIN = 1.0

#: Every claim's thresholds in one table (chosen before looking at verdicts): the numbers
#: its criterion compares against, named. The criterion sentence of each claim is written
#: from them, and ``evaluate_claims(..., thresholds={claim: {name: value}})`` decides with
#: others (a test moves one across the measured value and sees the verdict flip).
THRESHOLDS: Mapping[str, Mapping[str, float]] = MappingProxyType(
    {
        # max|e| / |e| at the window's start, and |e| at the end / max|e|, every hold; the
        # relative change of the growth at dt/2 above which it is called numerical.
        "coulomb-growing-error": {"rise": 1.2, "kept": 0.95, "dt_dependence": 0.1},
        # ITAE fixed / ITAE none, and velocity reversals per second in the holds.
        "coulomb-fixed-degrades": {"itae_ratio": 2.0, "reversal_rate": 2.0},
        # Mean hold |e| adaptive / none; |final â_c − Fc/J| / (Fc/J); first-step overshoot %.
        "coulomb-adaptive-eliminates": {
            "error_ratio": 0.01,
            "final_relative_error": 1e-3,
            "initial_overshoot_percent": INITIAL_OVERSHOOT_MIN,
        },
        # Spearman rank correlation of theory against simulation, settling and overshoot.
        "design-trends": {"rank_correlation": 0.5},
        # Reversals/s in every hold; fixed/none reversal rates; fixed/adaptive peak-to-peak.
        "lugre-fixed-chatters": {"reversal_rate": 2.0, "rate_ratio": 2.0, "peak_ratio": 10.0},
        # Slips in every hold; error peak-to-peak as a fraction of the reference amplitude.
        "lugre-hunting": {"slips": 2.0, "peak_fraction": 0.1},
        "adaptive-best": {},  # a ranking: the adaptive observer's ITAE is the lowest
        # Hold peak-to-peak at 220 / at 62.8, no compensation.
        "hunting-fades": {"peak_ratio": 0.5},
        "fixed-220-deteriorates": {},  # a comparison: fixed worse than none in each metric
        # Improvement ITAE(none)/ITAE(adaptive) at 220 over that at 62.8.
        "observer-redundant-220": {"improvement_ratio": 0.5},
        "overshoot-220": {},  # a comparison: lower at 220 than at 62.8 in every mode
    }
)


def _times(x: float) -> str:
    """``x`` as a multiple in words: "half of" for 0.5, else "0.3 ×"."""
    return "half of" if x == 0.5 else f"{x:g} ×"


def _thresholds(claim: str, overrides: Mapping[str, float] | None) -> dict[str, float]:
    """``THRESHOLDS[claim]`` with ``overrides``; an unknown name is an error."""
    values = dict(THRESHOLDS[claim])
    unknown = set(overrides or {}) - set(values)
    if unknown:
        raise ParameterError(
            f"claim {claim!r} has no threshold {sorted(unknown)}; it has {sorted(values)}"
        )
    values.update(overrides or {})
    return values


@dataclass(frozen=True)
class Claim:
    """One claim of section 4 and what this reproduction's numbers say about it.

    Attributes
    ----------
    key : str
        Short identifier.
    figure : str
        The figure the claim refers to.
    paper : str
        The paper's statement (paraphrased) and where it stands.
    criterion : str
        The quantitative criterion, in words.
    verdict : str
        ``"supported"``, ``"partly supported"`` or ``"not supported"``.
    evidence : str
        The numbers behind the verdict, in a sentence.
    numbers : dict
        The same numbers, machine-readable (SI units, rad, s, 1/s; ratios plain).
    """

    key: str
    figure: str
    paper: str
    criterion: str
    verdict: str
    evidence: str
    numbers: dict[str, float | list[float] | bool] = field(default_factory=dict)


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


def _undecidable(claim: str, what: str, detail: str) -> ParameterError:
    return ParameterError(f"claim {claim!r} cannot be decided: {what} {detail}")


def _finite(claim: str, what: str, value: float | None, *, positive: bool = False) -> float:
    """``value`` as a float; ValueError (naming ``claim`` and ``what``) if it is unusable."""
    if value is None or not math.isfinite(value):
        raise _undecidable(claim, what, f"is {value!r}")
    if positive and not value > 0:
        raise _undecidable(claim, what, f"is {value!r}, not > 0")
    return float(value)


def _holds(claim: str, table: dict, key: tuple[str, str], which: str) -> HoldStats:
    """The hold measures of run ``key``; ValueError when there are none or one is NaN."""
    what = f"{key[0]} {key[1]} {which}"
    stats = table.get(key)
    if stats is None:
        raise _undecidable(claim, what, "are missing")
    if not stats.windows:
        raise _undecidable(claim, what, "have no hold window (is the run too short?)")
    for name in (
        "abs_error_start",
        "abs_error_max",
        "abs_error_end",
        "mean_abs_error_first_half",
        "mean_abs_error_second_half",
        "error_peak_to_peak",
    ):
        if not all(math.isfinite(v) for v in getattr(stats, name)):
            raise _undecidable(claim, what, f"have a non-finite {name}")
    return stats


def _itae_of(claim: str, rep: Reproduction, case: str, mode: str) -> float:
    itae = rep.results[(case, mode)].metrics.itae
    return _finite(claim, f"{case} {mode} ITAE", itae, positive=True)


def _overshoots(claim: str, m: TraceMeasures, key: tuple[str, str], n: int = 2) -> list[float]:
    """Position overshoots of run ``key`` (at least ``n`` of them, all finite), percent."""
    values = m.overshoot.get(key)
    what = f"{key[0]} {key[1]} position overshoot"
    if values is None or len(values) < n:
        raise _undecidable(claim, what, f"has {len(values or [])} jumps, fewer than {n}")
    return [_finite(claim, f"{what} at jump {i}", v) for i, v in enumerate(values)]


def _mrad(x: float) -> str:
    return f"{x * 1e3:.3g} mrad"


def _span(values: list, fmt=str) -> str:
    """``"lo–hi"`` of ``values`` formatted by ``fmt``; one value where both read the same."""
    lo, hi = fmt(min(values)), fmt(max(values))
    return lo if lo == hi else f"{lo}–{hi}"


def _growing_error(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "coulomb-growing-error"
    t = _thresholds(name, thresholds)
    key = ("coulomb-62.8", "none")
    g = _holds(name, m.growth, key, "hold growth measures")
    rise = [
        hi / lo if lo > 0 else np.inf
        for hi, lo in zip(g.abs_error_max, g.abs_error_start, strict=True)
    ]
    kept = [
        end / hi if hi > 0 else 0.0
        for end, hi in zip(g.abs_error_end, g.abs_error_max, strict=True)
    ]
    grows = all(x >= t["rise"] for x in rise)
    until_reversal = all(x >= t["kept"] for x in kept)
    numbers: dict = {
        "abs_error_start_rad": g.abs_error_start,
        "abs_error_max_rad": g.abs_error_max,
        "time_of_max_s": g.time_of_max,
        "abs_error_end_rad": g.abs_error_end,
        "rise_ratio": rise,
        "end_over_max": kept,
    }
    text = (
        f"Over the holds, |e| goes from {_span(g.abs_error_start, _mrad)} at "
        f"{TRANSIENT_SKIP:g} s after the jump to a maximum of {_span(g.abs_error_max, _mrad)} "
        f"(×{min(rise):.2f}–×{max(rise):.2f}) at {min(g.time_of_max):.2f}–"
        f"{max(g.time_of_max):.2f} s into the hold, and ends the hold at "
        f"{min(kept) * 100:.0f}–{max(kept) * 100:.0f} % of that maximum."
    )
    if key in m.refined_growth:
        refined = _holds(name, m.refined_growth, key, "hold growth measures at dt/2")
        growth = float(np.mean(np.subtract(g.abs_error_max, g.abs_error_start)))
        growth_half = float(np.mean(np.subtract(refined.abs_error_max, refined.abs_error_start)))
        change = growth_half / growth - 1.0 if growth > 0 else 0.0
        numbers["mean_growth_rad"] = growth
        numbers["mean_growth_half_dt_rad"] = growth_half
        text += (
            f" At dt/2 the mean growth is {_mrad(growth_half)} against {_mrad(growth)} "
            f"({change * 100:+.0f} %)"
        )
        if abs(change) > t["dt_dependence"]:
            text += (
                ": the growth depends on the step, so part of it is numerical — the pure "
                "Coulomb plant has sgn(0) = 0 and no stick model, so where it should stick "
                "RK4 dithers around w = 0 and the position creeps by a dt-dependent amount."
            )
        else:
            text += "."
    verdict = SUPPORTED if grows and until_reversal else PARTLY if grows else NOT_SUPPORTED
    return Claim(
        key=name,
        figure="Figure 2",
        paper=(
            "Without friction cancellation an increasing steady-state error occurs until the "
            "direction change (section 4, on Figure 2)."
        ),
        criterion=(
            f"Coulomb plant, no compensation, every hold from {TRANSIENT_SKIP:g} s after the jump: "
            f"the error grows (max |e| ≥ {t['rise']:g} × |e| at the window's start) and keeps "
            f"growing until the direction change (|e| at the end ≥ {t['kept'] * 100:g} % of the "
            "hold's max |e|). "
            "Both: supported; growth only: partly supported."
        ),
        verdict=verdict,
        evidence=text,
        numbers=numbers,
    )


def _coulomb_fixed(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "coulomb-fixed-degrades"
    t = _thresholds(name, thresholds)
    case = "coulomb-62.8"
    none, fixed = _itae_of(name, rep, case, "none"), _itae_of(name, rep, case, "fixed")
    s_fixed = _holds(name, m.steady, (case, "fixed"), "hold measures")
    s_none = _holds(name, m.steady, (case, "none"), "hold measures")
    ok = fixed > t["itae_ratio"] * none and s_fixed.reversal_rate >= t["reversal_rate"]
    return Claim(
        key=name,
        figure="Figure 2",
        paper=(
            "Fixed compensation with a 5 % misidentified F̂c = 0.299 degrades the performance "
            "drastically (section 4, on Figure 2)."
        ),
        criterion=(
            f"ITAE with fixed compensation more than {t['itae_ratio']:g} × the ITAE without "
            f"compensation, and a sustained oscillation in the holds (≥ {t['reversal_rate']:g} "
            "velocity reversals per second beyond ±ws)."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"ITAE {fixed:.4g} rad·s² with fixed compensation against {none:.4g} without "
            f"(×{fixed / none:.2f}); {s_fixed.reversal_rate:.1f} reversals/s and an error "
            f"peak-to-peak of {_mrad(s_fixed.max_peak_to_peak)} in the holds, against "
            f"{s_none.reversal_rate:.1f}/s and {_mrad(s_none.max_peak_to_peak)} without."
        ),
        numbers={
            "itae_fixed": fixed,
            "itae_none": none,
            "reversal_rate_fixed": s_fixed.reversal_rate,
            "reversal_rate_none": s_none.reversal_rate,
        },
    )


def _coulomb_adaptive(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "coulomb-adaptive-eliminates"
    t = _thresholds(name, thresholds)
    key = ("coulomb-62.8", "adaptive")
    s_ad = _holds(name, m.steady, key, "hold measures")
    s_none = _holds(name, m.steady, ("coulomb-62.8", "none"), "hold measures")
    res = rep.results[key]
    target = _finite(name, "Fc/J", res.coulomb_target, positive=True)
    final = _finite(name, "coulomb-62.8 adaptive final â_c", res.metrics.final_a_c_hat)
    rel = abs(final - target) / target
    none_error = _finite(
        name, "coulomb-62.8 none mean hold |e|", s_none.mean_abs_error, positive=True
    )
    ratio = s_ad.mean_abs_error / none_error
    eliminated = ratio < t["error_ratio"] and rel < t["final_relative_error"]
    first, *later = _overshoots(name, m, key)
    initial = first >= t["initial_overshoot_percent"] and first > max(later)
    verdict = SUPPORTED if eliminated and initial else PARTLY if eliminated else NOT_SUPPORTED
    po = res.metrics.a_c_hat_overshoot_percent
    po_text = "not measured" if po is None else f"{_finite(name, 'â_c overshoot', po):.3g} %"
    return Claim(
        key=name,
        figure="Figure 2",
        paper=(
            "The proposed observer with K = 72, L = 1296 eliminates this tracking error; there "
            "is an overshoot initially (section 4, on Figure 2)."
        ),
        criterion=(
            f"Mean |e| in the holds (from {STEADY_SKIP:g} s after each jump) below "
            f"{t['error_ratio'] * 100:g} % of the uncompensated run's, and the final â_c within "
            f"{t['final_relative_error'] * 100:g} % of Fc/J (the error is eliminated); the "
            "initial overshoot is the position overshoot at the first step, "
            f"≥ {t['initial_overshoot_percent']:g} % of the step and larger than at every later "
            "reversal. Both: supported; elimination only: partly supported."
        ),
        verdict=verdict,
        evidence=(
            f"Mean hold |e| {s_ad.mean_abs_error * 1e6:.3g} µrad against "
            f"{none_error * 1e6:.3g} µrad without compensation ({ratio * 100:.2g} %); "
            f"final â_c = {final:.6g} rad/s² against Fc/J = {target:.6g} rad/s² "
            f"({rel * 100:.2g} % off). Position overshoot {first:.3g} % at the first step "
            f"against {_span(later, lambda x: f'{x:.3g}')} % at the later reversals"
            + (" — an initial overshoot" if initial else " — no initial overshoot")
            + f"; the estimate â_c itself overshoots Fc/J by {po_text}."
        ),
        numbers={
            "hold_error_ratio": ratio,
            "final_a_c_hat_relative_error": rel,
            "first_step_overshoot_percent": first,
            "later_overshoot_percent": later,
        },
    )


def _design_trends(rep: Reproduction, thresholds=None) -> Claim:
    name = "design-trends"
    t = _thresholds(name, thresholds)
    criterion = _DESIGN_CRITERION.format(**t)
    ts = [
        _finite(name, f"design {i} theoretical Ts", d.settling_time)
        for i, (d, _) in enumerate(rep.designs)
    ]
    po = [
        _finite(name, f"design {i} theoretical PO", d.overshoot_percent)
        for i, (d, _) in enumerate(rep.designs)
    ]
    ts_sim = [r.metrics.a_c_hat_settling_time for _, r in rep.designs]
    po_sim = [
        _finite(name, f"design {i} simulated PO*", r.metrics.a_c_hat_overshoot_percent)
        for i, (_, r) in enumerate(rep.designs)
    ]
    if len(ts) < 3:
        raise _undecidable(name, "the design sweep", f"has {len(ts)} designs, fewer than 3")
    settled = [i for i, v in enumerate(ts_sim) if v is not None]
    numbers: dict = {"designs_settled": float(len(settled)), "designs": float(len(ts))}
    if len(settled) < len(ts):
        return Claim(
            key=name,
            figure="Figure 3",
            paper=_DESIGN_PAPER,
            criterion=criterion,
            verdict=NOT_SUPPORTED,
            evidence=f"Only {len(settled)} of {len(ts)} designs settle within the horizon.",
            numbers=numbers,
        )
    rho_ts = _finite(name, "Spearman ρ (Ts)", float(spearmanr(ts, ts_sim)[0]))
    rho_po = _finite(name, "Spearman ρ (PO)", float(spearmanr(po, po_sim)[0]))
    ok = rho_ts >= t["rank_correlation"] and rho_po >= t["rank_correlation"]
    ratios = [b / a for a, b in zip(ts, ts_sim, strict=True)]
    numbers.update({"spearman_settling": rho_ts, "spearman_overshoot": rho_po})
    return Claim(
        key=name,
        figure="Figure 3",
        paper=_DESIGN_PAPER,
        criterion=criterion,
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"{len(settled)} of {len(ts)} designs settle; rank correlation {rho_ts:.2f} for "
            f"Ts against Ts*, {rho_po:.2f} for PO against PO*; Ts*/Ts ranges "
            f"{min(ratios):.2f}–{max(ratios):.2f}"
            + (
                ", so the trends agree while the values differ."
                if ok
                else ", so the trends do not agree."
            )
        ),
        numbers=numbers,
    )


_DESIGN_PAPER = (
    "Simulated settling time Ts* and overshoot PO* of â_c differ from (64)–(66), mainly "
    "because of the switching, but theory and simulation show similar trends "
    "(section 4, on Figure 3)."
)
_DESIGN_CRITERION = (
    "Every design settles within the horizon, and the Spearman rank correlation between "
    "theoretical and simulated values is ≥ {rank_correlation:g} for the settling time and for "
    "the overshoot."
)


def _lugre_chattering(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "lugre-fixed-chatters"
    t = _thresholds(name, thresholds)
    case = "lugre-62.8"
    fixed, ad, none = (
        _holds(name, m.steady, (case, k), "hold measures") for k in ("fixed", "adaptive", "none")
    )
    every_hold = min(n / (b - a) for n, (a, b) in zip(fixed.reversals, fixed.windows, strict=True))
    sustained = every_hold >= t["reversal_rate"]
    bigger = fixed.max_peak_to_peak >= t["peak_ratio"] * ad.max_peak_to_peak
    faster = fixed.reversal_rate >= t["rate_ratio"] * none.reversal_rate
    ok = sustained and bigger and faster
    return Claim(
        key=name,
        figure="Figure 4",
        paper=(
            "Fixed compensation with misidentified F̂c = 0.299, F̂s = 0.352 results in "
            "chattering (section 4, on Figure 4)."
        ),
        criterion=(
            f"In every hold (from {STEADY_SKIP:g} s after the jump) the velocity reverses at "
            f"≥ {t['reversal_rate']:g} per second beyond ±ws (a sustained oscillation), at least "
            f"{t['rate_ratio']:g} × as often as without compensation, and the error's "
            f"peak-to-peak is ≥ {t['peak_ratio']:g} × the adaptive run's."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"Fixed: {fixed.reversal_rate:.1f} reversals/s (fewest in a hold: "
            f"{every_hold:.1f}/s), error peak-to-peak {_mrad(fixed.max_peak_to_peak)}; none: "
            f"{none.reversal_rate:.2f}/s; adaptive: peak-to-peak {_mrad(ad.max_peak_to_peak)}. "
            f"Note: the adaptive observer's relay term J â_c sgn(w) also makes the velocity "
            f"reverse, at {ad.reversal_rate:.0f}/s, against the bristle stiffness — a "
            f"high-frequency oscillation of {_mrad(ad.max_peak_to_peak)} peak-to-peak in the "
            "error, which the paper does not mention."
        ),
        numbers={
            "reversal_rate_fixed": fixed.reversal_rate,
            "reversal_rate_none": none.reversal_rate,
            "reversal_rate_adaptive": ad.reversal_rate,
            "peak_to_peak_fixed_rad": fixed.max_peak_to_peak,
            "peak_to_peak_adaptive_rad": ad.max_peak_to_peak,
        },
    )


def _reference(rep: Reproduction, claim: str):
    """The square-wave reference of the paper's runs (amplitude, rad; frequency, Hz)."""
    ref = rep.results[("lugre-62.8", "none")].scenario.reference
    _finite(claim, "the reference amplitude", getattr(ref, "amplitude", None), positive=True)
    return ref


def _hunting(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "lugre-hunting"
    t = _thresholds(name, thresholds)
    s = _holds(name, m.steady, ("lugre-62.8", "none"), "hold measures")
    ad = _holds(name, m.steady, ("lugre-62.8", "adaptive"), "hold measures")
    amplitude = _reference(rep, name).amplitude
    ok = min(s.slips) >= t["slips"] and min(s.error_peak_to_peak) >= t["peak_fraction"] * amplitude
    return Claim(
        key=name,
        figure="Figure 4",
        paper=(
            "Without compensation the LuGre plant shows stick-slip aggravated by the integral "
            "action: hunting (section 4, on Figure 4)."
        ),
        criterion=(
            f"No compensation, ωn = 62.8 rad/s: in every hold (from {STEADY_SKIP:g} s after the "
            f"jump) at least {t['slips']:g} slips (|w| rising above ws) and an error peak-to-peak "
            f"of at least {t['peak_fraction'] * 100:g} % of the reference amplitude."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"{_span(s.slips)} slips per hold ({s.slip_rate:.2f}/s), error "
            f"peak-to-peak {_span(s.error_peak_to_peak, _mrad)} "
            f"({_span([x / amplitude * 100 for x in s.error_peak_to_peak], lambda x: f'{x:.0f}')}"
            + f" % of the {amplitude * 1e3:g} mrad amplitude); with the adaptive observer "
            f"{_mrad(ad.max_peak_to_peak)}."
        ),
        numbers={
            "slips_per_hold": [float(x) for x in s.slips],
            "peak_to_peak_rad": s.error_peak_to_peak,
        },
    )


def _best_tracking(rep: Reproduction, thresholds=None) -> Claim:
    name = "adaptive-best"
    _thresholds(name, thresholds)
    lines, ok, numbers = [], True, {}
    for case in CASES:
        itae = {mode: _itae_of(name, rep, case, mode) for mode in ("none", "fixed", "adaptive")}
        best = min(itae, key=itae.get)
        ok &= best == "adaptive"
        runner = min(v for k, v in itae.items() if k != "adaptive")
        lines.append(
            f"{case}: adaptive {itae['adaptive']:.4g}, none {itae['none']:.4g}, fixed "
            f"{itae['fixed']:.4g} rad·s² ("
            + (
                f"×{runner / itae['adaptive']:.1f} better than the next"
                if best == "adaptive"
                else f"{best} is best, ×{itae['adaptive'] / itae[best]:.2f} below adaptive"
            )
            + ")"
        )
        numbers.update({f"itae_{case}_{k}": v for k, v in itae.items()})
    return Claim(
        key=name,
        figure="Figures 2, 4, 5",
        paper=(
            "The best tracking performance is achieved with the proposed adaptive observer "
            "(section 4, on Figure 4; also Figures 2 and 5)."
        ),
        criterion=(
            "In every case, the adaptive observer has the lowest ITAE of the three modes none, "
            "fixed, adaptive."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence="; ".join(lines) + ".",
        numbers=numbers,
    )


def _compare(a: float, b: float, *, more: str, less: str, same: str, tol: float) -> str:
    """``more`` when ``a > b (1 + tol)``, ``less`` when ``a < b / (1 + tol)``, else ``same``."""
    if a > b * (1 + tol):
        return more
    if a * (1 + tol) < b:
        return less
    return same


def _hunting_fades(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "hunting-fades"
    t = _thresholds(name, thresholds)
    low = _holds(name, m.steady, ("lugre-62.8", "none"), "hold measures")
    high = _holds(name, m.steady, ("lugre-220", "none"), "hold measures")
    base = _finite(name, "lugre-62.8 none hold peak-to-peak", low.max_peak_to_peak, positive=True)
    ratio = high.max_peak_to_peak / base
    diminishes = ratio < t["peak_ratio"]
    gone = high.slip_rate == 0
    verdict = SUPPORTED if diminishes and gone else PARTLY if diminishes else NOT_SUPPORTED
    size = (
        "gets smaller"
        if diminishes
        else "gets somewhat smaller"
        if ratio < 1
        else "does not get smaller"
    )
    if gone:
        cycle = "no slips remain: the stick-slip cycle vanishes"
    else:
        cycle = "slips remain: the stick-slip cycle does not vanish" + _compare(
            high.slip_rate,
            low.slip_rate,
            more=", and it slips more often",
            less=", though it slips less often",
            same=", and it slips about as often",
            tol=0.1,
        )
    return Claim(
        key=name,
        figure="Figure 5",
        paper=(
            "Without compensation, the limit cycle due to hunting diminishes when the "
            "controller bandwidth increases to ωn = 220 rad/s (section 4, on Figure 5)."
        ),
        criterion=(
            f"No compensation: the hold error's peak-to-peak at ωn = 220 is below "
            f"{_times(t['peak_ratio'])} that at 62.8 (diminishes), and no slips remain "
            "(gone). Both: supported; smaller amplitude only: partly supported."
        ),
        verdict=verdict,
        evidence=(
            f"Peak-to-peak {_mrad(high.max_peak_to_peak)} at 220 against "
            f"{_mrad(low.max_peak_to_peak)} at 62.8 (×{ratio:.3f}); slips "
            f"{high.slip_rate:.2f}/s at 220 against {low.slip_rate:.2f}/s at 62.8. The limit "
            f"cycle's amplitude {size}; {cycle}."
        ),
        numbers={
            "peak_to_peak_ratio": ratio,
            "slip_rate_220": high.slip_rate,
            "slip_rate_62.8": low.slip_rate,
        },
    )


def _fixed_220(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "fixed-220-deteriorates"
    _thresholds(name, thresholds)
    case = "lugre-220"
    r_none, r_fixed = rep.results[(case, "none")].metrics, rep.results[(case, "fixed")].metrics
    values = {
        label: (
            _finite(name, f"{case} fixed {label}", getattr(r_fixed, attr)),
            _finite(name, f"{case} none {label}", getattr(r_none, attr)),
        )
        for label, attr in (("ITAE", "itae"), ("IAE", "iae"), ("RMS", "rms_error"))
    }
    s_none = _holds(name, m.steady, (case, "none"), "hold measures")
    s_fixed = _holds(name, m.steady, (case, "fixed"), "hold measures")
    worse = [label for label, (f, n) in values.items() if f > n]
    n_worse = len(worse)
    verdict = SUPPORTED if n_worse == 3 else PARTLY if n_worse else NOT_SUPPORTED
    oscillates = _compare(
        s_fixed.reversal_rate,
        s_none.reversal_rate,
        more="oscillates more",
        less="oscillates less",
        same="oscillates about as much",
        tol=0.2,
    )
    tracks = (
        "worse by all three integral error measures"
        if n_worse == 3
        else "better or equally well by all three integral error measures"
        if n_worse == 0
        else f"worse by {' and '.join(worse)} only"
    )
    (itae_f, itae_n), (iae_f, iae_n), (rms_f, rms_n) = values.values()
    return Claim(
        key=name,
        figure="Figure 5",
        paper=(
            "At ωn = 220 rad/s the performance deteriorates when the misidentified fixed "
            "compensation is applied, the aggressive controller being sensitive to mismatch "
            "(section 4, on Figure 5)."
        ),
        criterion=(
            "At ωn = 220, fixed compensation has a higher ITAE, IAE and RMS error than no "
            "compensation (all three: supported; some: partly; none: not supported)."
        ),
        verdict=verdict,
        evidence=(
            f"Fixed against none: ITAE {itae_f:.4g} vs {itae_n:.4g} rad·s², IAE "
            f"{iae_f:.4g} vs {iae_n:.4g} rad·s, RMS {_mrad(rms_f)} vs {_mrad(rms_n)}. The fixed "
            f"run {oscillates} ({s_fixed.reversal_rate:.1f} vs {s_none.reversal_rate:.1f} "
            f"reversals/s, hold peak-to-peak {_mrad(s_fixed.max_peak_to_peak)} vs "
            f"{_mrad(s_none.max_peak_to_peak)}) and tracks {tracks}."
        ),
        numbers={
            "itae_fixed": itae_f,
            "itae_none": itae_n,
            "reversal_rate_fixed": s_fixed.reversal_rate,
            "reversal_rate_none": s_none.reversal_rate,
        },
    )


def _redundant_220(rep: Reproduction, thresholds=None) -> Claim:
    name = "observer-redundant-220"
    t = _thresholds(name, thresholds)
    cases = ("lugre-62.8", "lugre-220")
    gain = {c: _itae_of(name, rep, c, "none") / _itae_of(name, rep, c, "adaptive") for c in cases}
    rms = {
        c: _finite(name, f"{c} none RMS", rep.results[(c, "none")].metrics.rms_error) for c in cases
    }
    ok = gain["lugre-220"] < t["improvement_ratio"] * gain["lugre-62.8"]
    if ok:
        factor = (
            f"so the observer's improvement at 220 is less than {_times(t['improvement_ratio'])} "
            "that at 62.8"
        )
    else:
        factor = "but the observer still improves the ITAE " + _compare(
            gain["lugre-220"],
            gain["lugre-62.8"],
            more="by a larger factor at 220 than at 62.8",
            less="by a factor only somewhat smaller at 220 than at 62.8",
            same="by about the same factor at both bandwidths",
            tol=0.2,
        )
    return Claim(
        key=name,
        figure="Figure 5",
        paper=(
            "At ωn = 220 rad/s the uncompensated loop tracks well enough that the observer may "
            "become redundant for large enough bandwidths (section 4, on Figure 5)."
        ),
        criterion=(
            "The adaptive observer's improvement ratio ITAE(none)/ITAE(adaptive) at ωn = 220 is "
            f"less than {_times(t['improvement_ratio'])} that at 62.8."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"Improvement ×{gain['lugre-220']:.1f} at 220 against ×{gain['lugre-62.8']:.1f} at "
            f"62.8. In absolute terms the uncompensated RMS error goes from "
            f"{_mrad(rms['lugre-62.8'])} to {_mrad(rms['lugre-220'])}, {factor}."
        ),
        numbers={"improvement_220": gain["lugre-220"], "improvement_62.8": gain["lugre-62.8"]},
    )


def _overshoot_220(rep: Reproduction, m: TraceMeasures, thresholds=None) -> Claim:
    name = "overshoot-220"
    _thresholds(name, thresholds)
    jump = 2 * _reference(rep, name).amplitude
    rows, lower, numbers = [], [], {}
    for mode in ("none", "fixed", "adaptive"):
        # The reversals only: the first entry is the step from rest.
        lo, hi = (
            float(np.mean(_overshoots(name, m, (case, mode))[1:]))
            for case in ("lugre-62.8", "lugre-220")
        )
        lower.append(hi < lo)
        rows.append(f"{mode} {lo:.3g} % → {hi:.3g} %")
        numbers[f"overshoot_lugre-62.8_{mode}"] = lo
        numbers[f"overshoot_lugre-220_{mode}"] = hi
    verdict = SUPPORTED if all(lower) else PARTLY if any(lower) else NOT_SUPPORTED
    return Claim(
        key=name,
        figure="Figure 5",
        paper=(
            "Large controller bandwidth may help to reduce the overshoot of the position "
            "response at the direction reversals (section 4, on Figure 5)."
        ),
        criterion=(
            "Mean position overshoot at the direction reversals (percent of the "
            f"{jump * 1e3:g} mrad jump) lower at ωn = 220 than at 62.8 for each of none, fixed, "
            "adaptive (all: supported; some: partly)."
        ),
        verdict=verdict,
        evidence="Mean overshoot at the reversals, ωn 62.8 → 220: " + "; ".join(rows) + ".",
        numbers=numbers,
    )


def evaluate_claims(
    rep: Reproduction,
    measures: TraceMeasures | None = None,
    *,
    thresholds: Mapping[str, Mapping[str, float]] | None = None,
) -> list[Claim]:
    """Check every claim of section 4 on the runs of ``rep``, in the paper's order.

    Parameters
    ----------
    rep : Reproduction
        The runs.
    measures : TraceMeasures, optional
        Their hold-window measures (computed when not given).
    thresholds : mapping, optional
        ``{claim key: {threshold name: value}}`` replacing entries of
        :data:`THRESHOLDS`; an unknown claim or threshold name is a ``ParameterError``.

    Returns
    -------
    list of Claim
        One per entry of :data:`THRESHOLDS`, in that (the paper's) order.

    References
    ----------
    Paper, section 4; ``docs/reproduction.md``.
    """
    m = measures if measures is not None else measure_traces(rep)
    given = dict(thresholds or {})
    unknown = set(given) - set(THRESHOLDS)
    if unknown:
        raise ParameterError(f"no claim {sorted(unknown)}; the claims are {list(THRESHOLDS)}")
    evaluators = {
        "coulomb-growing-error": lambda t: _growing_error(rep, m, t),
        "coulomb-fixed-degrades": lambda t: _coulomb_fixed(rep, m, t),
        "coulomb-adaptive-eliminates": lambda t: _coulomb_adaptive(rep, m, t),
        "design-trends": lambda t: _design_trends(rep, t),
        "lugre-fixed-chatters": lambda t: _lugre_chattering(rep, m, t),
        "lugre-hunting": lambda t: _hunting(rep, m, t),
        "adaptive-best": lambda t: _best_tracking(rep, t),
        "hunting-fades": lambda t: _hunting_fades(rep, m, t),
        "fixed-220-deteriorates": lambda t: _fixed_220(rep, m, t),
        "observer-redundant-220": lambda t: _redundant_220(rep, t),
        "overshoot-220": lambda t: _overshoot_220(rep, m, t),
    }
    return [evaluators[key](given.get(key)) for key in THRESHOLDS]
