"""The claims of the paper's section 4, each a declaration checked against its criterion.

Every claim (:class:`~frictionlab.report.framework.ClaimSpec`) carries the paper's words
(paraphrased, with where they stand), its thresholds, the criterion written from them,
and a ``decide`` function that measures the quantities on the
:class:`~frictionlab.report.context.ClaimContext` and returns the claim's table
(quantity, value, criterion) and one sentence of conclusion drawn from it; the verdict is
one of ``"supported"``, ``"partly supported"`` or ``"not supported"``. Everything the
report says about a claim is generated from its numbers.

The conventions of the measures (:data:`~frictionlab.report.context.TRANSIENT_SKIP`,
:data:`~frictionlab.report.context.STEADY_SKIP`,
:data:`~frictionlab.report.context.VELOCITY_THRESHOLD`) are those of
:mod:`frictionlab.report.context`.

Degenerate input is an error, never a verdict: a run without hold windows (too short),
a non-finite or missing measure (NaN ITAE, NaN overshoot), a zero where a ratio needs
a denominator. Each raises :class:`ValueError` naming the claim, the case, the mode and
the measure, so that a broken run cannot read as "supported" (nor as "not supported").

Over 500 lines: eleven claims in one place, so that a reader reviews them together.
Their thresholds are one declarative table (:data:`THRESHOLDS`, which
``evaluate_claims(thresholds=...)`` overrides).
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np
from scipy.stats import spearmanr

from frictionlab.report.context import (
    STEADY_SKIP,
    TRANSIENT_SKIP,
    ClaimContext,
    TraceMeasures,
    measure_traces,
)
from frictionlab.report.framework import (
    NOT_SUPPORTED,
    PARTLY,
    SUPPORTED,
    Claim,
    ClaimSpec,
    Decision,
    Row,
    evaluate_specs,
    finite,
    mrad,
    span,
    times,
    undecidable,
    verdict_both,
)
from frictionlab.report.runs import CASES, Reproduction

__all__ = [
    "CLAIMS",
    "INITIAL_OVERSHOOT_MIN",
    "THRESHOLDS",
    "evaluate_claims",
]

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

_ITAE = "rad·s²"


def _x(value: float, digits: int = 3) -> str:
    """A ratio as "×2.35"."""
    return f"×{value:.{digits}g}"


def _ratio_span(values: list[float]) -> str:
    return span(values, lambda v: f"×{v:.3g}")


# --- Figure 2: the Coulomb plant --------------------------------------------------------


def _growing_error(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "coulomb-growing-error"
    key = ("coulomb-62.8", "none")
    g = ctx.holds(name, key, growth=True)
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
    rows = [
        Row(f"|e| at {TRANSIENT_SKIP:g} s after the jump", span(g.abs_error_start, mrad)),
        Row("max |e| / |e| at the window's start, every hold", _ratio_span(rise),
            f"≥ {t['rise']:g}", grows),
        Row("time of max |e| into the hold", span(g.time_of_max, lambda x: f"{x:.2f} s")),
        Row("|e| at the hold's end / max |e|, every hold",
            span(kept, lambda x: f"{x * 100:.0f} %"), f"≥ {t['kept'] * 100:g} %", until_reversal),
    ]  # fmt: skip
    numerical = ""
    refined = ctx.refined_holds(name, key)
    if refined is not None:
        growth = float(np.mean(np.subtract(g.abs_error_max, g.abs_error_start)))
        growth_half = float(np.mean(np.subtract(refined.abs_error_max, refined.abs_error_start)))
        change = growth_half / growth - 1.0 if growth > 0 else 0.0
        numbers["mean_growth_rad"] = growth
        numbers["mean_growth_half_dt_rad"] = growth_half
        rows.append(
            Row("mean growth of |e| at dt → dt/2",
                f"{mrad(growth)} → {mrad(growth_half)} ({change * 100:+.0f} %)",
                f"|change| ≤ {t['dt_dependence'] * 100:g} % to be physical (reported)")
        )  # fmt: skip
        if abs(change) > t["dt_dependence"]:
            numerical = (
                ", and part of the growth is numerical: it depends on the step, because the "
                "pure Coulomb plant has sgn(0) = 0 and no stick model, so where it should "
                "stick RK4 dithers around w = 0 and the position creeps"
            )
    verdict = verdict_both(grows, until_reversal)
    shape = (
        "grows in every hold and keeps growing until the direction change"
        if grows and until_reversal
        else "grows in every hold but does not keep growing until the direction change"
        if grows
        else "does not grow in every hold"
    )
    return Decision(rows, verdict, f"The uncompensated error {shape}{numerical}.", numbers)


def _growing_error_criterion(t, ctx) -> str:
    return (
        f"Coulomb plant, no compensation, every hold from {TRANSIENT_SKIP:g} s after the jump: "
        f"the error grows (max |e| ≥ {t['rise']:g} × |e| at the window's start) and keeps "
        f"growing until the direction change (|e| at the end ≥ {t['kept'] * 100:g} % of the "
        "hold's max |e|). Both: supported; growth only: partly supported."
    )


def _coulomb_fixed(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "coulomb-fixed-degrades"
    case = "coulomb-62.8"
    none, fixed = ctx.itae(name, case, "none"), ctx.itae(name, case, "fixed")
    s_fixed = ctx.holds(name, (case, "fixed"))
    s_none = ctx.holds(name, (case, "none"))
    worse = fixed > t["itae_ratio"] * none
    oscillates = s_fixed.reversal_rate >= t["reversal_rate"]
    rows = [
        Row("ITAE, fixed and none", f"{fixed:.4g} and {none:.4g} {_ITAE}"),
        Row("ITAE, fixed / none", _x(fixed / none), f"> {t['itae_ratio']:g}", worse),
        Row("hold velocity reversals, fixed", f"{s_fixed.reversal_rate:.1f} /s",
            f"≥ {t['reversal_rate']:g} /s", oscillates),
        Row("hold velocity reversals, none", f"{s_none.reversal_rate:.1f} /s"),
        Row("hold error peak-to-peak, fixed and none",
            f"{mrad(s_fixed.max_peak_to_peak)} and {mrad(s_none.max_peak_to_peak)}"),
    ]  # fmt: skip
    ok = worse and oscillates
    return Decision(
        rows,
        SUPPORTED if ok else NOT_SUPPORTED,
        (
            f"The misidentified fixed compensation multiplies the ITAE by {fixed / none:.2f}"
            + (
                " and sustains an oscillation in the holds."
                if oscillates
                else " without a sustained oscillation in the holds."
            )
        ),
        {
            "itae_fixed": fixed,
            "itae_none": none,
            "reversal_rate_fixed": s_fixed.reversal_rate,
            "reversal_rate_none": s_none.reversal_rate,
        },
    )


def _coulomb_fixed_criterion(t, ctx) -> str:
    return (
        f"ITAE with fixed compensation more than {t['itae_ratio']:g} × the ITAE without "
        f"compensation, and a sustained oscillation in the holds (≥ {t['reversal_rate']:g} "
        "velocity reversals per second beyond ±ws)."
    )


def _coulomb_adaptive(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "coulomb-adaptive-eliminates"
    key = ("coulomb-62.8", "adaptive")
    s_ad = ctx.holds(name, key)
    s_none = ctx.holds(name, ("coulomb-62.8", "none"))
    res = ctx.rep.results[key]
    target = finite(name, "Fc/J", res.coulomb_target, positive=True)
    final = finite(name, "coulomb-62.8 adaptive final â_c", res.metrics.final_a_c_hat)
    rel = abs(final - target) / target
    none_error = finite(
        name, "coulomb-62.8 none mean hold |e|", s_none.mean_abs_error, positive=True
    )
    ratio = s_ad.mean_abs_error / none_error
    first, *later = ctx.overshoots(name, key)
    initial = first >= t["initial_overshoot_percent"] and first > max(later)
    eliminated = ratio < t["error_ratio"] and rel < t["final_relative_error"]
    verdict = verdict_both(eliminated, initial)
    po = res.metrics.a_c_hat_overshoot_percent
    po_text = "not measured" if po is None else f"{finite(name, 'â_c overshoot', po):.3g} %"
    later_text = span(later, lambda x: f"{x:.3g}")
    rows = [
        Row("mean hold |e|, adaptive and none",
            f"{s_ad.mean_abs_error * 1e6:.3g} and {none_error * 1e6:.3g} µrad"),
        Row("mean hold |e|, adaptive / none", f"{ratio * 100:.2g} %",
            f"< {t['error_ratio'] * 100:g} %", ratio < t["error_ratio"]),
        Row("final â_c against Fc/J", f"{final:.6g} against {target:.6g} rad/s² "
            f"({rel * 100:.2g} % off)", f"< {t['final_relative_error'] * 100:g} % off",
            rel < t["final_relative_error"]),
        Row("position overshoot, first step", f"{first:.3g} %",
            f"≥ {t['initial_overshoot_percent']:g} % and above every later one", initial),
        Row("position overshoot, later reversals", f"{later_text} %"),
        Row("overshoot of â_c over Fc/J", po_text),
    ]  # fmt: skip
    tracking = "eliminates the hold error" if eliminated else "does not eliminate the hold error"
    over = "an initial overshoot" if initial else "no initial overshoot"
    return Decision(
        rows,
        verdict,
        f"The observer {tracking}, with {over} ({first:.3g} % at the first step against "
        f"{later_text} % at the later reversals).",
        {
            "hold_error_ratio": ratio,
            "final_a_c_hat_relative_error": rel,
            "first_step_overshoot_percent": first,
            "later_overshoot_percent": later,
        },
    )


def _coulomb_adaptive_criterion(t, ctx) -> str:
    return (
        f"Mean |e| in the holds (from {STEADY_SKIP:g} s after each jump) below "
        f"{t['error_ratio'] * 100:g} % of the uncompensated run's, and the final â_c within "
        f"{t['final_relative_error'] * 100:g} % of Fc/J (the error is eliminated); the "
        "initial overshoot is the position overshoot at the first step, "
        f"≥ {t['initial_overshoot_percent']:g} % of the step and larger than at every later "
        "reversal. Both: supported; elimination only: partly supported."
    )


# --- Figure 3: the observer designs ------------------------------------------------------


def _design_trends(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "design-trends"
    designs = ctx.rep.designs
    ts = [finite(name, f"design {i} theoretical Ts", d.settling_time)
          for i, (d, _) in enumerate(designs)]  # fmt: skip
    po = [finite(name, f"design {i} theoretical PO", d.overshoot_percent)
          for i, (d, _) in enumerate(designs)]  # fmt: skip
    ts_sim = [r.metrics.a_c_hat_settling_time for _, r in designs]
    po_sim = [
        finite(name, f"design {i} simulated PO*", r.metrics.a_c_hat_overshoot_percent)
        for i, (_, r) in enumerate(designs)
    ]
    if len(ts) < 3:
        raise undecidable(name, "the design sweep", f"has {len(ts)} designs, fewer than 3")
    settled = [i for i, v in enumerate(ts_sim) if v is not None]
    numbers: dict = {"designs_settled": float(len(settled)), "designs": float(len(ts))}
    rows = [Row("designs settled within the horizon", f"{len(settled)} of {len(ts)}", "all",
                len(settled) == len(ts))]  # fmt: skip
    if len(settled) < len(ts):
        return Decision(
            rows,
            NOT_SUPPORTED,
            f"Only {len(settled)} of {len(ts)} designs settle within the horizon, so the "
            "trends cannot be compared.",
            numbers,
        )
    rho_ts = finite(name, "Spearman ρ (Ts)", float(spearmanr(ts, ts_sim)[0]))
    rho_po = finite(name, "Spearman ρ (PO)", float(spearmanr(po, po_sim)[0]))
    ok = rho_ts >= t["rank_correlation"] and rho_po >= t["rank_correlation"]
    ratios = [b / a for a, b in zip(ts, ts_sim, strict=True)]
    numbers.update({"spearman_settling": rho_ts, "spearman_overshoot": rho_po})
    level = f"≥ {t['rank_correlation']:g}"
    rows += [
        Row("rank correlation, Ts against Ts*", f"{rho_ts:.2f}", level,
            rho_ts >= t["rank_correlation"]),
        Row("rank correlation, PO against PO*", f"{rho_po:.2f}", level,
            rho_po >= t["rank_correlation"]),
        Row("Ts* / Ts", f"{min(ratios):.2f}–{max(ratios):.2f}"),
    ]  # fmt: skip
    return Decision(
        rows,
        SUPPORTED if ok else NOT_SUPPORTED,
        "The simulated values differ from (64)–(66) "
        + ("while the trends agree." if ok else "and so do the trends."),
        numbers,
    )


_DESIGN_PAPER = (
    "Simulated settling time Ts* and overshoot PO* of â_c differ from (64)–(66), mainly "
    "because of the switching, but theory and simulation show similar trends "
    "(section 4, on Figure 3)."
)


def _design_criterion(t, ctx) -> str:
    return (
        "Every design settles within the horizon, and the Spearman rank correlation between "
        f"theoretical and simulated values is ≥ {t['rank_correlation']:g} for the settling "
        "time and for the overshoot."
    )


# --- Figure 4: the LuGre plant at 62.8 rad/s ---------------------------------------------


def _lugre_chattering(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "lugre-fixed-chatters"
    case = "lugre-62.8"
    fixed, ad, none = (ctx.holds(name, (case, k)) for k in ("fixed", "adaptive", "none"))
    every_hold = min(n / (b - a) for n, (a, b) in zip(fixed.reversals, fixed.windows, strict=True))
    sustained = every_hold >= t["reversal_rate"]
    bigger = fixed.max_peak_to_peak >= t["peak_ratio"] * ad.max_peak_to_peak
    faster = fixed.reversal_rate >= t["rate_ratio"] * none.reversal_rate
    ok = sustained and bigger and faster
    rows = [
        Row("hold velocity reversals, fixed (fewest in a hold)",
            f"{fixed.reversal_rate:.1f} /s ({every_hold:.1f} /s)",
            f"≥ {t['reversal_rate']:g} /s in every hold", sustained),
        Row("reversals, fixed / none", _x(fixed.reversal_rate / none.reversal_rate)
            if none.reversal_rate > 0 else "none has none", f"≥ {t['rate_ratio']:g}", faster),
        Row("hold error peak-to-peak, fixed / adaptive",
            f"{mrad(fixed.max_peak_to_peak)} / {mrad(ad.max_peak_to_peak)}",
            f"ratio ≥ {t['peak_ratio']:g}", bigger),
        Row("hold velocity reversals, adaptive", f"{ad.reversal_rate:.0f} /s"),
    ]  # fmt: skip
    return Decision(
        rows,
        SUPPORTED if ok else NOT_SUPPORTED,
        (
            "The fixed compensation "
            + ("chatters" if ok else "does not chatter by the criterion")
            + f"; the adaptive observer's relay J â_c sgn(w) also makes the velocity reverse, "
            f"at {ad.reversal_rate:.0f}/s, a high-frequency oscillation of "
            f"{mrad(ad.max_peak_to_peak)} peak-to-peak in the error that the paper does not "
            "mention."
        ),
        {
            "reversal_rate_fixed": fixed.reversal_rate,
            "reversal_rate_none": none.reversal_rate,
            "reversal_rate_adaptive": ad.reversal_rate,
            "peak_to_peak_fixed_rad": fixed.max_peak_to_peak,
            "peak_to_peak_adaptive_rad": ad.max_peak_to_peak,
        },
    )


def _chattering_criterion(t, ctx) -> str:
    return (
        f"In every hold (from {STEADY_SKIP:g} s after the jump) the velocity reverses at "
        f"≥ {t['reversal_rate']:g} per second beyond ±ws (a sustained oscillation), at least "
        f"{t['rate_ratio']:g} × as often as without compensation, and the error's "
        f"peak-to-peak is ≥ {t['peak_ratio']:g} × the adaptive run's."
    )


def _hunting(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "lugre-hunting"
    s = ctx.holds(name, ("lugre-62.8", "none"))
    ad = ctx.holds(name, ("lugre-62.8", "adaptive"))
    amplitude = ctx.reference(name).amplitude
    slips = min(s.slips) >= t["slips"]
    large = min(s.error_peak_to_peak) >= t["peak_fraction"] * amplitude
    ok = slips and large
    percent = span([x / amplitude * 100 for x in s.error_peak_to_peak], lambda x: f"{x:.0f}")
    rows = [
        Row("slips per hold", f"{span(s.slips)} ({s.slip_rate:.2f} /s)", f"≥ {t['slips']:g}",
            slips),
        Row("hold error peak-to-peak", f"{span(s.error_peak_to_peak, mrad)} ({percent} % of "
            f"the {amplitude * 1e3:g} mrad amplitude)", f"≥ {t['peak_fraction'] * 100:g} %",
            large),
        Row("hold error peak-to-peak, adaptive", mrad(ad.max_peak_to_peak)),
    ]  # fmt: skip
    return Decision(
        rows,
        SUPPORTED if ok else NOT_SUPPORTED,
        "Without compensation the plant "
        + (
            "hunts: it slips repeatedly in every hold with a large error"
            if ok
            else "does not hunt by the criterion"
        )  # fmt: skip
        + f", which the adaptive observer reduces to {mrad(ad.max_peak_to_peak)}.",
        {"slips_per_hold": [float(x) for x in s.slips], "peak_to_peak_rad": s.error_peak_to_peak},
    )


def _hunting_criterion(t, ctx) -> str:
    return (
        f"No compensation, ωn = 62.8 rad/s: in every hold (from {STEADY_SKIP:g} s after the "
        f"jump) at least {t['slips']:g} slips (|w| rising above ws) and an error peak-to-peak "
        f"of at least {t['peak_fraction'] * 100:g} % of the reference amplitude."
    )


def _best_tracking(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "adaptive-best"
    rows, ok, numbers, losers = [], True, {}, []
    for case in CASES:
        itae = {mode: ctx.itae(name, case, mode) for mode in ("none", "fixed", "adaptive")}
        best = min(itae, key=itae.get)
        ok &= best == "adaptive"
        runner = min(v for k, v in itae.items() if k != "adaptive")
        margin = (
            f"×{runner / itae['adaptive']:.1f} better than the next"
            if best == "adaptive"
            else f"{best} is best, ×{itae['adaptive'] / itae[best]:.2f} below adaptive"
        )
        if best != "adaptive":
            losers.append(case)
        rows.append(
            Row(f"ITAE {case}: adaptive, none, fixed",
                f"{itae['adaptive']:.4g}, {itae['none']:.4g}, {itae['fixed']:.4g} {_ITAE} "
                f"({margin})", "adaptive lowest", best == "adaptive")
        )  # fmt: skip
        numbers.update({f"itae_{case}_{k}": v for k, v in itae.items()})
    conclusion = (
        "The adaptive observer has the lowest ITAE in every case."
        if ok
        else f"The adaptive observer is not the best in {', '.join(losers)}."
    )
    return Decision(rows, SUPPORTED if ok else NOT_SUPPORTED, conclusion, numbers)


# --- Figure 5: the LuGre plant at 220 rad/s ----------------------------------------------


def _compare(a: float, b: float, *, more: str, less: str, same: str, tol: float) -> str:
    """``more`` when ``a > b (1 + tol)``, ``less`` when ``a < b / (1 + tol)``, else ``same``."""
    if a > b * (1 + tol):
        return more
    if a * (1 + tol) < b:
        return less
    return same


def _hunting_fades(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "hunting-fades"
    low = ctx.holds(name, ("lugre-62.8", "none"))
    high = ctx.holds(name, ("lugre-220", "none"))
    base = finite(name, "lugre-62.8 none hold peak-to-peak", low.max_peak_to_peak, positive=True)
    ratio = high.max_peak_to_peak / base
    diminishes = ratio < t["peak_ratio"]
    gone = high.slip_rate == 0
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
    rows = [
        Row("hold error peak-to-peak, 220 and 62.8",
            f"{mrad(high.max_peak_to_peak)} and {mrad(low.max_peak_to_peak)}"),
        Row("peak-to-peak, 220 / 62.8", f"×{ratio:.3f}", f"< {t['peak_ratio']:g}", diminishes),
        Row("slips at 220 (at 62.8)", f"{high.slip_rate:.2f} /s ({low.slip_rate:.2f} /s)",
            "0", gone),
    ]  # fmt: skip
    return Decision(
        rows,
        verdict_both(diminishes, gone),
        f"The limit cycle's amplitude {size}; {cycle}.",
        {
            "peak_to_peak_ratio": ratio,
            "slip_rate_220": high.slip_rate,
            "slip_rate_62.8": low.slip_rate,
        },
    )


def _hunting_fades_criterion(t, ctx) -> str:
    return (
        f"No compensation: the hold error's peak-to-peak at ωn = 220 is below "
        f"{times(t['peak_ratio'])} that at 62.8 (diminishes), and no slips remain "
        "(gone). Both: supported; smaller amplitude only: partly supported."
    )


def _fixed_220(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "fixed-220-deteriorates"
    case = "lugre-220"
    r_none = ctx.rep.results[(case, "none")].metrics
    r_fixed = ctx.rep.results[(case, "fixed")].metrics
    units = {"ITAE": _ITAE, "IAE": "rad·s", "RMS": "mrad"}
    values = {
        label: (
            finite(name, f"{case} fixed {label}", getattr(r_fixed, attr)),
            finite(name, f"{case} none {label}", getattr(r_none, attr)),
        )
        for label, attr in (("ITAE", "itae"), ("IAE", "iae"), ("RMS", "rms_error"))
    }
    s_none = ctx.holds(name, (case, "none"))
    s_fixed = ctx.holds(name, (case, "fixed"))
    worse = [label for label, (f, n) in values.items() if f > n]
    n_worse = len(worse)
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
    rows = []
    for label, (f, n) in values.items():
        scale = 1e3 if label == "RMS" else 1.0
        rows.append(Row(f"{label}, fixed and none", f"{f * scale:.4g} and {n * scale:.4g} "
                        f"{units[label]}", "fixed higher", f > n))  # fmt: skip
    rows.append(
        Row("hold reversals, fixed and none",
            f"{s_fixed.reversal_rate:.1f} and {s_none.reversal_rate:.1f} /s")
    )  # fmt: skip
    rows.append(
        Row("hold error peak-to-peak, fixed and none",
            f"{mrad(s_fixed.max_peak_to_peak)} and {mrad(s_none.max_peak_to_peak)}")
    )  # fmt: skip
    (itae_f, itae_n), _, _ = values.values()
    return Decision(
        rows,
        SUPPORTED if n_worse == 3 else PARTLY if n_worse else NOT_SUPPORTED,
        f"The fixed run {oscillates} and tracks {tracks}.",
        {
            "itae_fixed": itae_f,
            "itae_none": itae_n,
            "reversal_rate_fixed": s_fixed.reversal_rate,
            "reversal_rate_none": s_none.reversal_rate,
        },
    )


def _redundant_220(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "observer-redundant-220"
    cases = ("lugre-62.8", "lugre-220")
    gain = {c: ctx.itae(name, c, "none") / ctx.itae(name, c, "adaptive") for c in cases}
    rms = {
        c: finite(name, f"{c} none RMS", ctx.rep.results[(c, "none")].metrics.rms_error)
        for c in cases
    }
    ok = gain["lugre-220"] < t["improvement_ratio"] * gain["lugre-62.8"]
    if ok:
        factor = (
            f"the observer's improvement at 220 is less than {times(t['improvement_ratio'])} "
            "that at 62.8"
        )
    else:
        factor = "the observer still improves the ITAE " + _compare(
            gain["lugre-220"],
            gain["lugre-62.8"],
            more="by a larger factor at 220 than at 62.8",
            less="by a factor only somewhat smaller at 220 than at 62.8",
            same="by about the same factor at both bandwidths",
            tol=0.2,
        )
    rows = [
        Row("improvement ITAE(none)/ITAE(adaptive), 220 and 62.8",
            f"×{gain['lugre-220']:.1f} and ×{gain['lugre-62.8']:.1f}",
            f"220 < {t['improvement_ratio']:g} × 62.8", ok),
        Row("RMS error without compensation, 62.8 → 220",
            f"{mrad(rms['lugre-62.8'])} → {mrad(rms['lugre-220'])}"),
    ]  # fmt: skip
    return Decision(
        rows,
        SUPPORTED if ok else NOT_SUPPORTED,
        "The uncompensated loop tracks better at 220"
        + (", and " if ok else ", but ")
        + factor
        + ".",
        {"improvement_220": gain["lugre-220"], "improvement_62.8": gain["lugre-62.8"]},
    )


def _overshoot_220(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "overshoot-220"
    rows, lower, numbers = [], [], {}
    for mode in ("none", "fixed", "adaptive"):
        # The reversals only: the first entry is the step from rest.
        lo, hi = (
            float(np.mean(ctx.overshoots(name, (case, mode))[1:]))
            for case in ("lugre-62.8", "lugre-220")
        )
        lower.append(hi < lo)
        rows.append(Row(f"mean overshoot at the reversals, {mode}, ωn 62.8 → 220",
                        f"{lo:.3g} % → {hi:.3g} %", "lower at 220", hi < lo))  # fmt: skip
        numbers[f"overshoot_lugre-62.8_{mode}"] = lo
        numbers[f"overshoot_lugre-220_{mode}"] = hi
    verdict = SUPPORTED if all(lower) else PARTLY if any(lower) else NOT_SUPPORTED
    n = sum(lower)
    return Decision(
        rows,
        verdict,
        f"The larger bandwidth lowers the overshoot at the reversals in {n} of the 3 modes.",
        numbers,
    )


def _overshoot_criterion(t, ctx) -> str:
    jump = 2 * ctx.reference("overshoot-220").amplitude
    return (
        "Mean position overshoot at the direction reversals (percent of the "
        f"{jump * 1e3:g} mrad jump) lower at ωn = 220 than at 62.8 for each of none, fixed, "
        "adaptive (all: supported; some: partly)."
    )


def _fixed(text: str):
    return lambda t, ctx: text


def _spec(key, figure, statement, criterion, decide) -> ClaimSpec:
    return ClaimSpec(key, figure, statement, THRESHOLDS[key], criterion, decide)


#: The paper's claims, in its order (the keys of :data:`THRESHOLDS`).
CLAIMS: tuple[ClaimSpec, ...] = (
    _spec("coulomb-growing-error", "Figure 2",
          "Without friction cancellation an increasing steady-state error occurs until the "
          "direction change (section 4, on Figure 2).", _growing_error_criterion,
          _growing_error),
    _spec("coulomb-fixed-degrades", "Figure 2",
          "Fixed compensation with a 5 % misidentified F̂c = 0.299 degrades the performance "
          "drastically (section 4, on Figure 2).", _coulomb_fixed_criterion, _coulomb_fixed),
    _spec("coulomb-adaptive-eliminates", "Figure 2",
          "The proposed observer with K = 72, L = 1296 eliminates this tracking error; there "
          "is an overshoot initially (section 4, on Figure 2).", _coulomb_adaptive_criterion,
          _coulomb_adaptive),
    _spec("design-trends", "Figure 3", _DESIGN_PAPER, _design_criterion, _design_trends),
    _spec("lugre-fixed-chatters", "Figure 4",
          "Fixed compensation with misidentified F̂c = 0.299, F̂s = 0.352 results in "
          "chattering (section 4, on Figure 4).", _chattering_criterion, _lugre_chattering),
    _spec("lugre-hunting", "Figure 4",
          "Without compensation the LuGre plant shows stick-slip aggravated by the integral "
          "action: hunting (section 4, on Figure 4).", _hunting_criterion, _hunting),
    _spec("adaptive-best", "Figures 2, 4, 5",
          "The best tracking performance is achieved with the proposed adaptive observer "
          "(section 4, on Figure 4; also Figures 2 and 5).",
          _fixed("In every case, the adaptive observer has the lowest ITAE of the three modes "
                 "none, fixed, adaptive."), _best_tracking),
    _spec("hunting-fades", "Figure 5",
          "Without compensation, the limit cycle due to hunting diminishes when the "
          "controller bandwidth increases to ωn = 220 rad/s (section 4, on Figure 5).",
          _hunting_fades_criterion, _hunting_fades),
    _spec("fixed-220-deteriorates", "Figure 5",
          "At ωn = 220 rad/s the performance deteriorates when the misidentified fixed "
          "compensation is applied, the aggressive controller being sensitive to mismatch "
          "(section 4, on Figure 5).",
          _fixed("At ωn = 220, fixed compensation has a higher ITAE, IAE and RMS error than no "
                 "compensation (all three: supported; some: partly; none: not supported)."),
          _fixed_220),
    _spec("observer-redundant-220", "Figure 5",
          "At ωn = 220 rad/s the uncompensated loop tracks well enough that the observer may "
          "become redundant for large enough bandwidths (section 4, on Figure 5).",
          lambda t, ctx: "The adaptive observer's improvement ratio ITAE(none)/ITAE(adaptive) "
          f"at ωn = 220 rad/s is less than {times(t['improvement_ratio'])} that at 62.8.",
          _redundant_220),
    _spec("overshoot-220", "Figure 5",
          "Large controller bandwidth may help to reduce the overshoot of the position "
          "response at the direction reversals (section 4, on Figure 5).",
          _overshoot_criterion, _overshoot_220),
)  # fmt: skip


def evaluate_claims(
    rep: Reproduction | ClaimContext,
    measures: TraceMeasures | None = None,
    *,
    thresholds: Mapping[str, Mapping[str, float]] | None = None,
) -> list[Claim]:
    """Check every claim of section 4 on the runs of ``rep``, in the paper's order.

    Parameters
    ----------
    rep : Reproduction or ClaimContext
        The runs, or their context with the measures already taken.
    measures : TraceMeasures, optional
        With a Reproduction: its hold-window measures (computed when not given).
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
    if isinstance(rep, ClaimContext):
        ctx = rep
    else:
        ctx = ClaimContext(rep, measures if measures is not None else measure_traces(rep))
    return evaluate_specs(CLAIMS, ctx, thresholds)
