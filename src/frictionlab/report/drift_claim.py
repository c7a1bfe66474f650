"""The claim ``lugre-estimate-drift``: why â_c falls in every LuGre hold, and at that rate.

Decided by four computations (:mod:`frictionlab.report.drift`): where the fall ends
(the long hold), how much it is (``L·TV(θ)`` per hold), that the error system's own
decay at the hold's dwell times is too slow to be the cause, and how its rate scales
with the gains (∝ L, independent of K). Beside them, from the trace
(:mod:`frictionlab.report.sliding`): how far the plant slides each half cycle against
the bristle length, how long its bristle state is near the sliding deflection and its
friction of the sign of ``w``, and the least-squares Coulomb level of the friction
beside â_c. Declared in :data:`frictionlab.report.beyond.BEYOND_CLAIMS`.

References
----------
Paper eqs. (2), (3), (12)–(14); issue 8, item 6; issue 20, item 1.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
from scipy.optimize import brentq

from frictionlab.analysis.decay.periodic import periodic_decay_rate
from frictionlab.errors import ParameterError
from frictionlab.report.context import (
    CHATTER_DWELL_MAX,
    STEADY_SKIP,
    ClaimContext,
    drift_measures,
)
from frictionlab.report.drift import HoldDrift, dwell_decay_rate, histogram_decay_rate
from frictionlab.report.framework import (
    Decision,
    Row,
    finite,
    span,
    times,
    verdict_all_or_one_short,
)
from frictionlab.report.runs import GAIN_RUNS, Reproduction
from frictionlab.report.sliding import BRISTLE_NEAR
from frictionlab.sim.result import SimulationResult

__all__ = ["decide_drift", "drift_available", "drift_criterion"]


def drift_available(ctx: ClaimContext) -> bool:
    """Whether the runs of the claim (the long hold, the gain runs) are in ``ctx``."""
    return "long-hold" in ctx.rep.extra and all(k in ctx.rep.extra for k in GAIN_RUNS)


def _drift_window(ctx: ClaimContext) -> tuple[float, float]:
    """The window of the gain-scaling comparison: from STEADY_SKIP to the gain runs' end."""
    return (STEADY_SKIP, min(ctx.rep.extra[k].scenario.settings.t_end for k in GAIN_RUNS))


def decide_drift(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    """The claim's table, verdict and conclusion on ``ctx`` with the thresholds ``t``.

    Raises
    ------
    ParameterError
        A measure is missing or not finite (no hold, no reversal, a rise of â_c).
    """
    name = "lugre-estimate-drift"
    rep = ctx.rep
    drifts = ctx.drifts if ctx.drifts else drift_measures(rep)
    long = rep.extra["long-hold"]
    window = _drift_window(ctx)
    paper_fall = _fall_rate(name, rep.results[("lugre-62.8", "adaptive")], window)
    ratio_k, ratio_l = (_fall_rate(name, rep.extra[k], window) / paper_fall for k in GAIN_RUNS)
    target = finite(name, "Fc/J of the long hold", long.coulomb_target, positive=True)
    final = finite(name, "â_c at the end of the long hold", float(long["a_c_hat"][-1]))
    fraction = abs(final) / target
    errors, theory, on_grid, measured = {}, {}, {}, {}
    ends_near_0 = fraction <= t["target_fraction"]
    rows = [Row(f"|â_c| after one {long.scenario.settings.t_end:g} s hold / (Fc/J)",
                f"{fraction * 100:.2g} % ({final:.3g} of {target:.4g} rad/s²)",
                f"≤ {t['target_fraction'] * 100:g} %", ends_near_0)]  # fmt: skip
    slides, predicted, too_slow = [], [], []
    for case, d in drifts.items():
        if not d.windows:
            raise ParameterError(f"claim {name!r} cannot be decided: {case} has no hold")
        errors[case] = finite(name, f"{case} drift prediction error", d.worst_prediction_error)
        rates = [finite(name, f"{case} drift rate", r, positive=True) for r in d.rate_measured]
        measured[case] = float(np.mean(rates))
        if d.dwells.size == 0:
            raise ParameterError(f"claim {name!r} cannot be decided: {case} has no reversals")
        theory[case] = dwell_decay_rate(d.dwells, d.K, d.L)
        record = getattr(rep.results.get((case, "adaptive")), "dwell", None)
        if record is not None:
            on_grid[case] = histogram_decay_rate(
                record.edges, record.counts, d.K, d.L, max_dwell=CHATTER_DWELL_MAX
            )
        p10, p50, p90 = (float(x) * 1e3 for x in np.percentile(d.dwells, [10, 50, 90]))
        slowest = max(theory[case], on_grid.get(case, 0.0))
        predicted.append(errors[case] <= t["prediction_error"])
        too_slow.append(slowest <= t["theory_fraction"] * measured[case])
        rows += [
            Row(f"{case}: â_c per hold, start → end",
                f"{span(d.a_start, _acc)} → {span(d.a_end, _acc)} rad/s² (rate "
                f"{span(rates, _rate)} 1/s)"),
            Row(f"{case}: fall L·TV(θ) against measured, worst",
                f"{errors[case] * 100:.2g} % off", f"≤ {t['prediction_error'] * 100:g} %",
                predicted[-1]),
            Row(f"{case}: decay rate of (13) at the {d.dwells.size} dwell times of sgn(w) "
                f"(median {p50:.3g} ms, 10–90 % {p10:.3g}–{p90:.3g} ms)",
                f"{theory[case]:.3g}" + (f" (step grid {on_grid[case]:.3g})" if case in on_grid
                                         else "")
                + f" against the drift's {measured[case]:.3g} 1/s"
                + _crossing_text(d, measured[case]),
                f"≤ {times(t['theory_fraction'])} the drift's", too_slow[-1]),
        ]  # fmt: skip
        slide = _slide_rows(case, d)
        rows += slide[0]
        slides.append(slide[1])
    scales = (
        abs(ratio_k - 1.0) <= t["scaling_tolerance"]
        and abs(ratio_l / 0.5 - 1.0) <= t["scaling_tolerance"]
    )
    rows.append(
        Row(f"fall rate of â_c over [{window[0]:g}, {window[1]:g}] s, 2K and L/2 / the paper's",
            f"×{ratio_k:.3g} and ×{ratio_l:.3g} (paper {paper_fall:.4g} rad/s³)",
            f"×1 and ×0.5, ±{t['scaling_tolerance'] * 100:g} %", scales)
    )  # fmt: skip
    fp = _friedland_park_row(rep)
    if fp is not None:
        rows.append(fp)
    # The four checks: where it ends, mechanism and theory (every case), scaling.
    passed = [ends_near_0, all(predicted), all(too_slow), scales]
    verdict = verdict_all_or_one_short(passed)
    numbers = {
        "long_hold_final_a_c_hat": final,
        "long_hold_fraction_of_target": fraction,
        **{f"prediction_error_{c}": v for c, v in errors.items()},
        **{f"drift_rate_{c}": v for c, v in measured.items()},
        **{f"dwell_decay_rate_{c}": v for c, v in theory.items()},
        **{f"dwell_decay_rate_step_grid_{c}": v for c, v in on_grid.items()},
        **{f"bristle_fraction_{c}": _mean(d.bristle_fraction) for c, d in drifts.items()},
        **{
            f"friction_sign_fraction_{c}": _mean(d.friction_sign_fraction)
            for c, d in drifts.items()
        },  # fmt: skip
        **{f"coulomb_level_{c}": d.coulomb_level for c, d in drifts.items()},
        **{f"a_c_hat_mean_{c}": d.a_mean for c, d in drifts.items()},
        "fall_rate_paper": paper_fall,
        "fall_rate_ratio_2K": ratio_k,
        "fall_rate_ratio_half_L": ratio_l,
    }
    ends = "; ".join(f"{span(d.a_end, _acc)} rad/s² at {c}" for c, d in drifts.items())
    return Decision(rows, verdict, _drift_conclusion(passed, slides, ends), numbers)


def _acc(x: float) -> str:
    return f"{x:.4g}"


def _rate(x: float) -> str:
    return f"{x:.3g}"


def _mean(values: list[float]) -> float:
    return float(np.mean(values)) if values else math.nan


def _slide_rows(case: str, d: HoldDrift) -> tuple[list[Row], str]:
    """The rows that say whether the plant slides in the holds, and a clause for the
    conclusion ("" where the trace has no bristle state or friction)."""
    rows, clause = [], ""
    if d.travel_per_half_cycle and d.bristle_length:
        lengths = [a / b for a, b in zip(d.travel_per_half_cycle, d.bristle_length, strict=True)]
        travel = span(lengths, lambda x: f"{x:.2g}")
        signed = span(d.friction_sign_fraction, _percent)
        rows.append(
            Row(f"{case}: per half cycle of w, travel / bristle length h(w)/σ0; time with "
                f"z·sgn(w) ≥ {BRISTLE_NEAR:g} z_ss(w); time with F of the sign of w",
                f"{span(d.travel_per_half_cycle, lambda x: f'{x * 1e6:.3g}')} / "
                f"{span(d.bristle_length, lambda x: f'{x * 1e6:.3g}')} µrad = {travel}; "
                f"{span(d.bristle_fraction, _percent)} (median half cycle "
                f"{span(d.bristle_fraction_median, _percent)}); {signed}")
        )  # fmt: skip
        clause = (
            f"{travel} bristle lengths each half cycle at {case}, with friction of the sign "
            f"of w {signed} of the time"
        )
    if d.coulomb_level:
        rows.append(
            Row(f"{case}: least-squares Coulomb level ⟨F sgn w⟩/J against mean â_c, per hold",
                f"{span(d.coulomb_level, _acc)} against {span(d.a_mean, _acc)} rad/s²")
        )  # fmt: skip
    return rows, clause


def _percent(x: float) -> str:
    return f"{x * 100:.0f} %"


def _drift_conclusion(passed: list[bool], slides: list[str], ends: str) -> str:
    if not all(passed[1:]):
        return (
            "The computations do not explain the drift: "
            + ", ".join(
                what
                for ok, what in zip(
                    passed[1:],
                    (
                        "L·TV(θ) does not predict the fall",
                        "(13)'s decay is fast enough to be the cause",
                        "the rate does not scale with L alone",
                    ),
                    strict=True,
                )  # fmt: skip
                if not ok
            )
            + "."
        )
    slide = "; ".join(s for s in slides if s)
    return (
        "The fall of â_c is a bias of (12) under a limit cycle faster than the observer, not "
        "a convergence: the plant slides"
        + (f" ({slide})" if slide else "")
        + " in an oscillation that the relay J â_c sgn(w) drives and (2) cannot follow, so "
        "e_w ≈ w and (12) lowers â_c by L per radian travelled, whatever the true friction; "
        f"the 'about 340 rad/s²' of figure 4 is only where a 5 s hold ends ({ends}), and "
        "the next move raises â_c again."
    )


def _fall_rate(claim: str, run: SimulationResult, window: tuple[float, float]) -> float:
    """``(â_c(t0) − â_c(t1)) / (t1 − t0)`` at the samples nearest the window's ends, rad/s³."""
    t = np.asarray(run.t)
    a = np.asarray(run["a_c_hat"])
    i0, i1 = (int(np.argmin(np.abs(t - x))) for x in window)
    if not t[i1] > t[i0]:
        raise ParameterError(
            f"claim {claim!r} cannot be decided: {run.scenario.name!r} is too short"
        )
    return finite(
        claim, f"the rate of fall of {run.scenario.name!r}", (a[i0] - a[i1]) / (t[i1] - t[i0]),
        positive=True,
    )  # fmt: skip


def _crossing_text(d: HoldDrift, rate: float) -> str:
    """Where the periodic decay-rate curve of (13) reaches ``rate``, and how many of the
    dwell times are that long: "; the curve reaches 0.16 1/s only at τ = 4.6 ms, longer
    than 99.9 % of them"."""
    if not 0 < rate < d.K / 2:  # the curve rises from 0 to K/2 (ζ <= 1) or α
        return ""

    def gap(log_tau: float) -> float:
        return float(periodic_decay_rate(d.K, d.L, [math.exp(log_tau)])[0]) - rate

    lo, hi = math.log(1e-9), math.log(1e3)
    if gap(lo) > 0 or gap(hi) < 0:
        return ""
    tau = math.exp(brentq(gap, lo, hi, xtol=1e-10))
    shorter = float(np.mean(d.dwells < tau)) * 100
    return (
        f"; the curve reaches it only at τ = {tau * 1e3:.2g} ms, longer than "
        f"{shorter:.4g} % of these dwell times"
    )


def _friedland_park_row(rep: Reproduction) -> Row | None:
    """The Friedland–Park observer's final estimate on the LuGre plants, where it ran."""
    finals = [
        f"{rep.results[(c, 'friedland-park')].metrics.final_a_c_hat:.3g}"
        for c in ("lugre-62.8", "lugre-220")
        if (c, "friedland-park") in rep.results
    ]
    if not finals:
        return None
    return Row("final â_c of the Friedland–Park observer, LuGre runs",
               f"{' and '.join(finals)} rad/s²")  # fmt: skip


def drift_criterion(t: Mapping[str, float], ctx: ClaimContext) -> str:
    """The criterion sentence, written from the thresholds ``t``."""
    long = ctx.rep.extra["long-hold"]
    window = _drift_window(ctx)
    return (
        "Explained when four computations agree: (1) where it ends — after one "
        f"{long.scenario.settings.t_end:g} s hold (LuGre, ωn = 62.8 rad/s) |â_c| ≤ "
        f"{t['target_fraction'] * 100:g} % of Fc/J; (2) mechanism — in every hold from "
        f"{STEADY_SKIP:g} s after the jump (both LuGre cases) the fall of â_c is "
        f"L·TV(θ), the distance travelled times L, within {t['prediction_error'] * 100:g} "
        "%; (3) not the observer's convergence — the decay rate of (13) at the recorded "
        "dwell times of sgn(w) (`frictionlab stability`'s curve, time-weighted; from the "
        "holds of the trace and, where the run has it, the step grid's dwell record) is "
        f"below {times(t['theory_fraction'])} the measured rate ln(â_start/â_end)/T; (4) "
        f"scaling — over [{STEADY_SKIP:g}, {window[1]:g}] s of the first hold, doubling K "
        f"leaves the rate of fall within {t['scaling_tolerance'] * 100:g} % (the decay of "
        "(13) would double it) and halving L halves it, within the same tolerance. All "
        "four: supported; three: partly supported. Reported beside them: the travel per "
        "half cycle of w against the bristle length, the time near the sliding deflection "
        f"(z·sgn(w) ≥ {BRISTLE_NEAR:g} h(w)/σ0, reached about 3 bristle lengths after a "
        "reversal) and the least-squares Coulomb level ⟨F sgn w⟩/J beside â_c."
    )
