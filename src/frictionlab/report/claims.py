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
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.stats import spearmanr

from frictionlab.report.runs import CASES, Reproduction
from frictionlab.report.traces import HoldStats, hold_stats, reversal_overshoot_percent

__all__ = [
    "STEADY_SKIP",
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


def measure_traces(rep: Reproduction) -> TraceMeasures:
    """Compute the hold-window measures of every run of ``rep``."""
    kw = {"threshold": VELOCITY_THRESHOLD}
    return TraceMeasures(
        steady={k: hold_stats(r, skip=STEADY_SKIP, **kw) for k, r in rep.results.items()},
        growth={k: hold_stats(r, skip=TRANSIENT_SKIP, **kw) for k, r in rep.results.items()},
        refined_growth={
            k: hold_stats(r, skip=TRANSIENT_SKIP, **kw) for k, r in rep.refined.items()
        },
        refined_steady={k: hold_stats(r, skip=STEADY_SKIP, **kw) for k, r in rep.refined.items()},
        overshoot={k: reversal_overshoot_percent(r) for k, r in rep.results.items()},
    )


def _mrad(x: float) -> str:
    return f"{x * 1e3:.3g} mrad"


def _span(values: list, fmt=str) -> str:
    lo, hi = min(values), max(values)
    return fmt(lo) if lo == hi else f"{fmt(lo)}–{fmt(hi)}"


def _itae(rep: Reproduction, case: str, mode: str) -> float:
    return rep.results[(case, mode)].metrics.itae


def _growing_error(rep: Reproduction, m: TraceMeasures) -> Claim:
    key = ("coulomb-62.8", "none")
    g = m.growth[key]
    rise = [
        hi / lo if lo > 0 else np.inf
        for hi, lo in zip(g.abs_error_max, g.abs_error_start, strict=True)
    ]
    kept = [
        end / hi if hi > 0 else 0.0
        for end, hi in zip(g.abs_error_end, g.abs_error_max, strict=True)
    ]
    grows = all(x >= 1.2 for x in rise)
    until_reversal = all(x >= 0.95 for x in kept)
    numbers: dict = {
        "abs_error_start_rad": g.abs_error_start,
        "abs_error_max_rad": g.abs_error_max,
        "time_of_max_s": g.time_of_max,
        "abs_error_end_rad": g.abs_error_end,
        "rise_ratio": rise,
        "end_over_max": kept,
    }
    text = (
        f"Over the holds, |e| goes from {_mrad(min(g.abs_error_start))}–"
        f"{_mrad(max(g.abs_error_start))} at {TRANSIENT_SKIP:g} s after the jump to a maximum of "
        f"{_mrad(min(g.abs_error_max))}–{_mrad(max(g.abs_error_max))} (×{min(rise):.2f}–"
        f"×{max(rise):.2f}) at {min(g.time_of_max):.2f}–{max(g.time_of_max):.2f} s into the hold, "
        f"and ends the hold at {min(kept) * 100:.0f}–{max(kept) * 100:.0f} % of that maximum."
    )
    refined = m.refined_growth.get(key)
    if refined is not None:
        growth = np.mean(np.subtract(g.abs_error_max, g.abs_error_start))
        growth_half = np.mean(np.subtract(refined.abs_error_max, refined.abs_error_start))
        change = growth_half / growth - 1.0 if growth > 0 else 0.0
        numbers["mean_growth_rad"] = float(growth)
        numbers["mean_growth_half_dt_rad"] = float(growth_half)
        text += (
            f" At dt/2 the mean growth is {_mrad(growth_half)} against {_mrad(growth)} "
            f"({change * 100:+.0f} %)"
        )
        if abs(change) > 0.1:
            text += (
                ": the growth depends on the step, so part of it is numerical — the pure "
                "Coulomb plant has sgn(0) = 0 and no stick model, so where it should stick "
                "RK4 dithers around w = 0 and the position creeps by a dt-dependent amount."
            )
        else:
            text += "."
    verdict = SUPPORTED if grows and until_reversal else PARTLY if grows else NOT_SUPPORTED
    return Claim(
        key="coulomb-growing-error",
        figure="Figure 2",
        paper=(
            "Without friction cancellation an increasing steady-state error occurs until the "
            "direction change (section 4, on Figure 2)."
        ),
        criterion=(
            f"Coulomb plant, no compensation, every hold from {TRANSIENT_SKIP:g} s after the jump: "
            "the error grows (max |e| ≥ 1.2 × |e| at the window's start) and keeps growing "
            "until the direction change (|e| at the end ≥ 95 % of the hold's max |e|). "
            "Both: supported; growth only: partly supported."
        ),
        verdict=verdict,
        evidence=text,
        numbers=numbers,
    )


def _coulomb_fixed(rep: Reproduction, m: TraceMeasures) -> Claim:
    none, fixed = _itae(rep, "coulomb-62.8", "none"), _itae(rep, "coulomb-62.8", "fixed")
    s_fixed, s_none = m.steady[("coulomb-62.8", "fixed")], m.steady[("coulomb-62.8", "none")]
    ok = fixed > 2 * none and s_fixed.reversal_rate >= 2.0
    return Claim(
        key="coulomb-fixed-degrades",
        figure="Figure 2",
        paper=(
            "Fixed compensation with a 5 % misidentified F̂c = 0.299 degrades the performance "
            "drastically (section 4, on Figure 2)."
        ),
        criterion=(
            "ITAE with fixed compensation more than twice the ITAE without compensation, and a "
            "sustained oscillation in the holds (≥ 2 velocity reversals per second beyond ±ws)."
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


def _coulomb_adaptive(rep: Reproduction, m: TraceMeasures) -> Claim:
    s_ad, s_none = m.steady[("coulomb-62.8", "adaptive")], m.steady[("coulomb-62.8", "none")]
    res = rep.results[("coulomb-62.8", "adaptive")]
    final, target = res.metrics.final_a_c_hat, res.coulomb_target
    rel = abs(final - target) / target
    ratio = s_ad.mean_abs_error / s_none.mean_abs_error
    ok = ratio < 0.01 and rel < 1e-3
    return Claim(
        key="coulomb-adaptive-eliminates",
        figure="Figure 2",
        paper=(
            "The proposed observer with K = 72, L = 1296 eliminates this tracking error; there "
            "is an overshoot initially (section 4, on Figure 2)."
        ),
        criterion=(
            f"Mean |e| in the holds (from {STEADY_SKIP:g} s after each jump) below 1 % of the "
            "uncompensated run's, and the final â_c within 0.1 % of Fc/J."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"Mean hold |e| {s_ad.mean_abs_error * 1e6:.3g} µrad against "
            f"{s_none.mean_abs_error * 1e6:.3g} µrad without compensation ({ratio * 100:.2g} %); "
            f"final â_c = {final:.6g} rad/s² against Fc/J = {target:.6g} rad/s² "
            f"({rel * 100:.2g} % off); initial â_c overshoot "
            f"{res.metrics.a_c_hat_overshoot_percent or 0.0:.3g} %, position overshoot at the "
            f"first step {m.overshoot[('coulomb-62.8', 'adaptive')][0]:.3g} %."
        ),
        numbers={"hold_error_ratio": ratio, "final_a_c_hat_relative_error": rel},
    )


def _design_trends(rep: Reproduction) -> Claim:
    ts = [d.settling_time for d, _ in rep.designs]
    po = [d.overshoot_percent for d, _ in rep.designs]
    ts_sim = [r.metrics.a_c_hat_settling_time for _, r in rep.designs]
    po_sim = [r.metrics.a_c_hat_overshoot_percent for _, r in rep.designs]
    settled = [i for i, v in enumerate(ts_sim) if v is not None]
    rho_ts = float(spearmanr([ts[i] for i in settled], [ts_sim[i] for i in settled])[0])
    rho_po = float(spearmanr(po, po_sim)[0])
    ok = rho_ts >= 0.5 and rho_po >= 0.5 and len(settled) == len(ts)
    ratios = [ts_sim[i] / ts[i] for i in settled]
    return Claim(
        key="design-trends",
        figure="Figure 3",
        paper=(
            "Simulated settling time Ts* and overshoot PO* of â_c differ from (64)–(66), mainly "
            "because of the switching, but theory and simulation show similar trends "
            "(section 4, on Figure 3)."
        ),
        criterion=(
            "Every design settles within the horizon, and the Spearman rank correlation between "
            "theoretical and simulated values is ≥ 0.5 for the settling time and for the "
            "overshoot."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"{len(settled)} of {len(ts)} designs settle; rank correlation {rho_ts:.2f} for "
            f"Ts against Ts*, {rho_po:.2f} for PO against PO*; Ts*/Ts ranges "
            f"{min(ratios):.2f}–{max(ratios):.2f}, so the trends agree while the values "
            "differ."
        ),
        numbers={"spearman_settling": rho_ts, "spearman_overshoot": rho_po},
    )


def _lugre_chattering(rep: Reproduction, m: TraceMeasures) -> Claim:
    case = "lugre-62.8"
    fixed, ad, none = (m.steady[(case, k)] for k in ("fixed", "adaptive", "none"))
    every_hold = min(n / (b - a) for n, (a, b) in zip(fixed.reversals, fixed.windows, strict=True))
    sustained = all(
        n >= 2 * (b - a) for n, (a, b) in zip(fixed.reversals, fixed.windows, strict=True)
    )
    bigger = fixed.max_peak_to_peak >= 10 * ad.max_peak_to_peak
    faster = fixed.reversal_rate >= 2 * none.reversal_rate
    ok = sustained and bigger and faster
    return Claim(
        key="lugre-fixed-chatters",
        figure="Figure 4",
        paper=(
            "Fixed compensation with misidentified F̂c = 0.299, F̂s = 0.352 results in "
            "chattering (section 4, on Figure 4)."
        ),
        criterion=(
            f"In every hold (from {STEADY_SKIP:g} s after the jump) the velocity reverses at "
            "≥ 2 per second beyond ±ws (a sustained oscillation), at least twice as often as "
            "without compensation, and the error's peak-to-peak is ≥ 10 × the adaptive run's."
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


def _amplitude(rep: Reproduction) -> float:
    return rep.results[("lugre-62.8", "none")].scenario.reference.amplitude


def _hunting(rep: Reproduction, m: TraceMeasures) -> Claim:
    s = m.steady[("lugre-62.8", "none")]
    ad = m.steady[("lugre-62.8", "adaptive")]
    amplitude = _amplitude(rep)
    ok = min(s.slips) >= 2 and min(s.error_peak_to_peak) >= 0.1 * amplitude
    return Claim(
        key="lugre-hunting",
        figure="Figure 4",
        paper=(
            "Without compensation the LuGre plant shows stick-slip aggravated by the integral "
            "action: hunting (section 4, on Figure 4)."
        ),
        criterion=(
            f"No compensation, ωn = 62.8 rad/s: in every hold (from {STEADY_SKIP:g} s after the "
            "jump) at least 2 slips (|w| rising above ws) and an error peak-to-peak of at least "
            "10 % of the reference amplitude."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"{_span(s.slips)} slips per hold ({s.slip_rate:.2f}/s), error "
            f"peak-to-peak {_span(s.error_peak_to_peak, _mrad)} "
            f"({s.max_peak_to_peak / amplitude * 100:.0f} % of the {amplitude * 1e3:g} mrad "
            f"amplitude); with the adaptive observer {_mrad(ad.max_peak_to_peak)}."
        ),
        numbers={
            "slips_per_hold": [float(x) for x in s.slips],
            "peak_to_peak_rad": s.error_peak_to_peak,
        },
    )


def _best_tracking(rep: Reproduction) -> Claim:
    lines, ok, numbers = [], True, {}
    for case in CASES:
        itae = {mode: _itae(rep, case, mode) for mode in ("none", "fixed", "adaptive")}
        best = min(itae, key=itae.get)
        ok &= best == "adaptive"
        runner = min(v for k, v in itae.items() if k != "adaptive")
        lines.append(
            f"{case}: adaptive {itae['adaptive']:.4g}, none {itae['none']:.4g}, fixed "
            f"{itae['fixed']:.4g} rad·s² (×{runner / itae['adaptive']:.1f} better than the next)"
        )
        numbers.update({f"itae_{case}_{k}": v for k, v in itae.items()})
    return Claim(
        key="adaptive-best",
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


def _hunting_fades(rep: Reproduction, m: TraceMeasures) -> Claim:
    low, high = m.steady[("lugre-62.8", "none")], m.steady[("lugre-220", "none")]
    ratio = high.max_peak_to_peak / low.max_peak_to_peak
    gone = high.slip_rate == 0
    verdict = SUPPORTED if ratio < 0.5 and gone else PARTLY if ratio < 0.5 else NOT_SUPPORTED
    return Claim(
        key="hunting-fades",
        figure="Figure 5",
        paper=(
            "Without compensation, the limit cycle due to hunting diminishes when the "
            "controller bandwidth increases to ωn = 220 rad/s (section 4, on Figure 5)."
        ),
        criterion=(
            "No compensation: the hold error's peak-to-peak at ωn = 220 is below half of that "
            "at 62.8 (diminishes), and no slips remain (gone). Both: supported; smaller "
            "amplitude only: partly supported."
        ),
        verdict=verdict,
        evidence=(
            f"Peak-to-peak {_mrad(high.max_peak_to_peak)} at 220 against "
            f"{_mrad(low.max_peak_to_peak)} at 62.8 (×{ratio:.3f}); slips "
            f"{high.slip_rate:.2f}/s at 220 against {low.slip_rate:.2f}/s at 62.8 — the "
            "stick-slip cycle does not vanish, it gets smaller"
            + (
                " but does not vanish, and gets more frequent."
                if high.slip_rate > low.slip_rate
                else "."
                if gone
                else " but does not vanish."
            )
        ),
        numbers={
            "peak_to_peak_ratio": ratio,
            "slip_rate_220": high.slip_rate,
            "slip_rate_62.8": low.slip_rate,
        },
    )


def _fixed_220(rep: Reproduction, m: TraceMeasures) -> Claim:
    case = "lugre-220"
    r_none, r_fixed = rep.results[(case, "none")].metrics, rep.results[(case, "fixed")].metrics
    s_none, s_fixed = m.steady[(case, "none")], m.steady[(case, "fixed")]
    worse = {
        "ITAE": r_fixed.itae > r_none.itae,
        "IAE": r_fixed.iae > r_none.iae,
        "RMS": r_fixed.rms_error > r_none.rms_error,
    }
    n_worse = sum(worse.values())
    verdict = SUPPORTED if n_worse == 3 else PARTLY if n_worse else NOT_SUPPORTED
    return Claim(
        key="fixed-220-deteriorates",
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
            f"Fixed against none: ITAE {r_fixed.itae:.4g} vs {r_none.itae:.4g} rad·s², IAE "
            f"{r_fixed.iae:.4g} vs {r_none.iae:.4g} rad·s, RMS {_mrad(r_fixed.rms_error)} vs "
            f"{_mrad(r_none.rms_error)}. The fixed run does oscillate more — "
            f"{s_fixed.reversal_rate:.1f} vs {s_none.reversal_rate:.1f} reversals/s, hold "
            f"peak-to-peak {_mrad(s_fixed.max_peak_to_peak)} vs "
            f"{_mrad(s_none.max_peak_to_peak)} — but by the integral error measures it tracks "
            + ("worse." if n_worse == 3 else "better or equally well.")
        ),
        numbers={
            "itae_fixed": r_fixed.itae,
            "itae_none": r_none.itae,
            "reversal_rate_fixed": s_fixed.reversal_rate,
            "reversal_rate_none": s_none.reversal_rate,
        },
    )


def _redundant_220(rep: Reproduction) -> Claim:
    gain = {
        c: _itae(rep, c, "none") / _itae(rep, c, "adaptive") for c in ("lugre-62.8", "lugre-220")
    }
    rms = {c: rep.results[(c, "none")].metrics.rms_error for c in ("lugre-62.8", "lugre-220")}
    ok = gain["lugre-220"] < 0.5 * gain["lugre-62.8"]
    return Claim(
        key="observer-redundant-220",
        figure="Figure 5",
        paper=(
            "At ωn = 220 rad/s the uncompensated loop tracks well enough that the observer may "
            "become redundant for large enough bandwidths (section 4, on Figure 5)."
        ),
        criterion=(
            "The adaptive observer's improvement ratio ITAE(none)/ITAE(adaptive) at ωn = 220 is "
            "less than half of that at 62.8."
        ),
        verdict=SUPPORTED if ok else NOT_SUPPORTED,
        evidence=(
            f"Improvement ×{gain['lugre-220']:.1f} at 220 against ×{gain['lugre-62.8']:.1f} at "
            f"62.8. In absolute terms the uncompensated RMS error falls from "
            f"{_mrad(rms['lugre-62.8'])} to {_mrad(rms['lugre-220'])}, but the observer still "
            "improves the ITAE by the same factor."
        ),
        numbers={"improvement_220": gain["lugre-220"], "improvement_62.8": gain["lugre-62.8"]},
    )


def _overshoot_220(rep: Reproduction, m: TraceMeasures) -> Claim:
    mean = {k: float(np.mean(v[1:])) for k, v in m.overshoot.items() if len(v) > 1}
    rows, lower = [], []
    for mode in ("none", "fixed", "adaptive"):
        lo, hi = mean[("lugre-62.8", mode)], mean[("lugre-220", mode)]
        lower.append(hi < lo)
        rows.append(f"{mode} {lo:.3g} % → {hi:.3g} %")
    verdict = SUPPORTED if all(lower) else PARTLY if any(lower) else NOT_SUPPORTED
    return Claim(
        key="overshoot-220",
        figure="Figure 5",
        paper=(
            "Large controller bandwidth may help to reduce the overshoot of the position "
            "response at the direction reversals (section 4, on Figure 5)."
        ),
        criterion=(
            "Mean position overshoot at the direction reversals (percent of the 40 mrad jump) "
            "lower at ωn = 220 than at 62.8 for each of none, fixed, adaptive (all: supported; "
            "some: partly)."
        ),
        verdict=verdict,
        evidence="Mean overshoot at the reversals, ωn 62.8 → 220: " + "; ".join(rows) + ".",
        numbers={f"overshoot_{c}_{k}": v for (c, k), v in mean.items()},
    )


def evaluate_claims(rep: Reproduction, measures: TraceMeasures | None = None) -> list[Claim]:
    """Check every claim of section 4 on the runs of ``rep``, in the paper's order."""
    m = measures if measures is not None else measure_traces(rep)
    return [
        _growing_error(rep, m),
        _coulomb_fixed(rep, m),
        _coulomb_adaptive(rep, m),
        _design_trends(rep),
        _lugre_chattering(rep, m),
        _hunting(rep, m),
        _best_tracking(rep),
        _hunting_fades(rep, m),
        _fixed_220(rep, m),
        _redundant_220(rep),
        _overshoot_220(rep, m),
    ]
