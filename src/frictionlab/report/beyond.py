"""Claims beyond the paper's text, on figures 2 and 4, each checked by a computation.

* ``lugre-estimate-drift`` (figure 4): what the figures show but no text does — â_c
  falls in every LuGre hold from Fc/J — explained by :mod:`frictionlab.report.drift`
  and checked four ways: where it goes (the long hold), how much it falls (``L·TV(θ)``
  per hold), that the error system's own decay at the hold's dwell times is too slow to
  be the cause, and how its rate scales with the gains (∝ L, independent of K).
* ``coulomb-stick-step`` (figure 2): the Coulomb plant with an exact stick phase
  beside the paper's pure ``sgn`` model; its uncompensated error no longer depends on
  the step.
* ``chatter-free`` (figure 4): the chatter-free form of the compensation beside the
  paper's: the hold peak-to-peak of ``u`` and the ITAE.

The thresholds are one table, :data:`BEYOND_THRESHOLDS`, like
:data:`frictionlab.report.claims.THRESHOLDS`. A claim whose runs are not in the
reproduction (its block is not registered) is left out, never decided on nothing; a
run that is there but unusable raises ``ParameterError``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np
from scipy.optimize import brentq

from frictionlab.analysis.decay.periodic import periodic_decay_rate
from frictionlab.errors import ParameterError
from frictionlab.report.claims import (
    NOT_SUPPORTED,
    PARTLY,
    STEADY_SKIP,
    SUPPORTED,
    THRESHOLDS,
    TRANSIENT_SKIP,
    VELOCITY_THRESHOLD,
    Claim,
)
from frictionlab.report.drift import (
    HoldDrift,
    dwell_decay_rate,
    histogram_decay_rate,
    hold_drift,
)
from frictionlab.report.runs import GAIN_RUNS, Reproduction
from frictionlab.report.traces import hold_peak_to_peak, hold_stats
from frictionlab.sim.result import SimulationResult

__all__ = [
    "BEYOND_THRESHOLDS",
    "CHATTER_DWELL_MAX",
    "CHATTER_SETTLE",
    "DRIFT_CASES",
    "drift_measures",
    "evaluate_beyond_claims",
]

#: Time after each jump left out of the chatter-free claim's hold peak-to-peak of u, s:
#: the second half of the paper's 5 s holds, where every compensator's move and the slips
#: after it are over (the convention of ``frictionlab.sim.metrics.hold_peak_to_peak``,
#: branch i8-comp; the paper form's chatter is stationary from about 0.5 s on).
CHATTER_SETTLE = 2.5

#: Longest dwell time of the hold oscillation, s: the step-grid dwell record of a whole
#: run (``SimulationResult.dwell``) also holds the dwells of the moves between holds
#: (80 ms and longer on the paper's LuGre runs, against at most 12 ms in a hold), which
#: the drift claim leaves out.
CHATTER_DWELL_MAX = 0.05

#: The LuGre cases whose adaptive runs the drift claim measures.
DRIFT_CASES = ("lugre-62.8", "lugre-220")

#: Thresholds of the claims beyond the paper (named as in ``THRESHOLDS``).
BEYOND_THRESHOLDS: Mapping[str, Mapping[str, float]] = MappingProxyType(
    {
        # |final â_c| / (Fc/J) after the long hold; max |L·TV(θ) − fall| / fall per hold;
        # decay rate of (13) at the dwell times / measured rate of the drift.
        # The fall rate with K doubled / the paper's (1 if (13)'s decay is not the cause,
        # 2 if it were: rate ≈ K L τ²/12) and with L halved / the paper's (0.5), relative.
        "lugre-estimate-drift": {
            "target_fraction": 0.01,
            "prediction_error": 0.05,
            "theory_fraction": 0.5,
            "scaling_tolerance": 0.1,
        },
        # |RMS e at dt/2 / RMS e at dt − 1|, exact-stick Coulomb plant, no compensation.
        "coulomb-stick-step": {"dt_change": 0.02},
        # Hold peak-to-peak of u, paper form / chatter-free, in every hold; ITAE ratio − 1
        # at most (one-sided: a lower ITAE than the paper form's is better, not a failure).
        "chatter-free": {"peak_ratio": 10.0, "itae_change": 0.1},
    }
)


def _thresholds(claim: str, overrides: Mapping[str, float] | None) -> dict[str, float]:
    values = dict(BEYOND_THRESHOLDS[claim])
    unknown = set(overrides or {}) - set(values)
    if unknown:
        raise ParameterError(
            f"claim {claim!r} has no threshold {sorted(unknown)}; it has {sorted(values)}"
        )
    values.update(overrides or {})
    return values


def _finite(claim: str, what: str, value: float | None, *, positive: bool = False) -> float:
    if value is None or not math.isfinite(value) or (positive and not value > 0):
        raise ParameterError(f"claim {claim!r} cannot be decided: {what} is {value!r}")
    return float(value)


def _verdict(passed: list[bool]) -> str:
    """All checks passed: supported; all but one: partly; else not supported."""
    n = sum(passed)
    return SUPPORTED if n == len(passed) else PARTLY if n == len(passed) - 1 else NOT_SUPPORTED


def drift_measures(rep: Reproduction) -> dict[str, HoldDrift]:
    """:func:`frictionlab.report.drift.hold_drift` of the adaptive run of each :data:`DRIFT_CASES`.

    Parameters
    ----------
    rep : Reproduction
        The runs.

    References
    ----------
    Paper eqs. (12)–(14); :mod:`frictionlab.report.drift`.
    """
    return {c: hold_drift(rep.results[(c, "adaptive")], skip=STEADY_SKIP) for c in DRIFT_CASES}


def _drift(rep: Reproduction, drifts: Mapping[str, HoldDrift], thresholds=None) -> Claim | None:
    name = "lugre-estimate-drift"
    t = _thresholds(name, thresholds)
    long = rep.extra.get("long-hold")
    gains = [rep.extra.get(k) for k in GAIN_RUNS]
    if long is None or None in gains:
        return None
    window = (STEADY_SKIP, min(g.scenario.settings.t_end for g in gains))
    paper_fall = _fall_rate(name, rep.results[("lugre-62.8", "adaptive")], window)
    ratio_k, ratio_l = (_fall_rate(name, g, window) / paper_fall for g in gains)
    target = _finite(name, "Fc/J of the long hold", long.coulomb_target, positive=True)
    final = _finite(name, "â_c at the end of the long hold", float(long["a_c_hat"][-1]))
    fraction = abs(final) / target
    errors, theory, on_grid, measured, parts = {}, {}, {}, {}, []
    for case, d in drifts.items():
        if not d.windows:
            raise ParameterError(f"claim {name!r} cannot be decided: {case} has no hold")
        errors[case] = _finite(name, f"{case} drift prediction error", d.worst_prediction_error)
        rates = [_finite(name, f"{case} drift rate", r, positive=True) for r in d.rate_measured]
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
        parts.append(
            f"{case}: â_c falls from {min(d.a_start):.4g}–{max(d.a_start):.4g} to "
            f"{min(d.a_end):.4g}–{max(d.a_end):.4g} rad/s² per hold (rate "
            f"{min(rates):.3g}–{max(rates):.3g} 1/s, mean {measured[case]:.3g}); L·TV(θ) "
            f"predicts falls of {min(d.fall_predicted):.4g}–{max(d.fall_predicted):.4g} "
            f"against {min(d.fall_measured):.4g}–{max(d.fall_measured):.4g} measured (worst "
            f"{errors[case] * 100:.2g} % off), and a rate L<|w|>/â_c of "
            f"{min(d.rate_predicted):.3g}–{max(d.rate_predicted):.3g} 1/s; "
            f"{d.dwells.size} dwell times of sgn(w), median {p50:.3g} ms (10–90 %: "
            f"{p10:.3g}–{p90:.3g} ms), at which (13) decays at {theory[case]:.3g} 1/s "
            f"({theory[case] / measured[case] * 100:.2g} % of the drift's rate)"
            + (
                f"; the step-grid record of the whole run (dwells under "
                f"{CHATTER_DWELL_MAX * 1e3:g} ms, the first second of each hold included) "
                f"gives {on_grid[case]:.3g} 1/s"
                if case in on_grid
                else ""
            )
            + _crossing_text(d, measured[case])
        )
    checks = [
        fraction <= t["target_fraction"],
        max(errors.values()) <= t["prediction_error"],
        all(
            max(theory[c], on_grid.get(c, 0.0)) <= t["theory_fraction"] * measured[c]
            for c in drifts
        ),
        abs(ratio_k - 1.0) <= t["scaling_tolerance"]
        and abs(ratio_l / 0.5 - 1.0) <= t["scaling_tolerance"],
    ]
    evidence = (
        f"After a single {long.scenario.settings.t_end:g} s hold â_c ends at {final:.3g} "
        f"rad/s² ({fraction * 100:.2g} % of Fc/J = {target:.4g}). "
        + "; ".join(parts)
        + _friedland_park_note(rep)
        + f". Over [{window[0]:g}, {window[1]:g}] s of the first hold (ωn = 62.8) â_c falls "
        f"at {paper_fall:.4g} rad/s³; with K doubled at ×{ratio_k:.3g} that rate, with L "
        f"halved at ×{ratio_l:.3g}: proportional to L and independent of K, as (12) with "
        "e_w ≈ w says (the decay of (13), ≈ K L τ²/12, would double with K)"
        + ". So (12) is not converging to Fc/J in the holds: at rest on its bristles the "
        "LuGre plant has no friction that switches with sgn(w), the relay J â_c sgn(w) only "
        "shakes it, the observer (2) cannot follow the shaking (e_w ≈ w), and (12) lowers "
        "â_c by L per radian travelled, towards 0; the 'about 340 rad/s²' of figure 4 is "
        "where a 5 s hold ends, and the next slide brings â_c back to Fc/J."
    )
    return Claim(
        key=name,
        figure="Figure 4",
        paper=(
            "Not in the paper's text: in every LuGre hold of figures 4 and 5 the estimate â_c "
            "falls from Fc/J instead of staying there. What is (12) converging to, and why "
            "at that rate?"
        ),
        criterion=(
            "Explained when four computations agree: (1) target — after one "
            f"{long.scenario.settings.t_end:g} s hold (LuGre, ωn = 62.8 rad/s) |â_c| ≤ "
            f"{t['target_fraction'] * 100:g} % of Fc/J; (2) mechanism — in every hold from "
            f"{STEADY_SKIP:g} s after the jump (both LuGre cases) the fall of â_c is "
            f"L·TV(θ), the distance travelled times L, within {t['prediction_error'] * 100:g} "
            "%; (3) not the observer's convergence — the decay rate of (13) at the recorded "
            "dwell times of sgn(w) (`frictionlab stability`'s curve, time-weighted; from the "
            "holds of the trace and, where the run has it, the step grid's dwell record) is "
            "below "
            f"{_fraction(t['theory_fraction'])} the measured rate ln(â_start/â_end)/T; (4) "
            f"scaling — over [{STEADY_SKIP:g}, {window[1]:g}] s of the first hold, doubling K "
            f"leaves the rate of fall within {t['scaling_tolerance'] * 100:g} % (the decay of "
            "(13) would double it) and halving L halves it, within the same tolerance. All "
            "four: supported; three: partly supported."
        ),
        verdict=_verdict(checks),
        evidence=evidence,
        numbers={
            "long_hold_final_a_c_hat": final,
            "long_hold_fraction_of_target": fraction,
            **{f"prediction_error_{c}": v for c, v in errors.items()},
            **{f"drift_rate_{c}": v for c, v in measured.items()},
            **{f"dwell_decay_rate_{c}": v for c, v in theory.items()},
            **{f"dwell_decay_rate_step_grid_{c}": v for c, v in on_grid.items()},
            "fall_rate_paper": paper_fall,
            "fall_rate_ratio_2K": ratio_k,
            "fall_rate_ratio_half_L": ratio_l,
        },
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
    return _finite(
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
        f"; the curve reaches the drift's rate only at τ = {tau * 1e3:.2g} ms, longer than "
        f"{shorter:.4g} % of these dwell times"
    )


def _friedland_park_note(rep: Reproduction) -> str:
    """The Friedland–Park observer's final estimate on the LuGre plants, where it ran."""
    finals = [
        f"{rep.results[(c, 'friedland-park')].metrics.final_a_c_hat:.3g}"
        for c in DRIFT_CASES
        if (c, "friedland-park") in rep.results
    ]
    if not finals:
        return ""
    return (
        f"; the Friedland–Park observer ends the LuGre runs at {' and '.join(finals)} "
        "rad/s², near 0 as well"
    )


def _fraction(x: float) -> str:
    return "half of" if x == 0.5 else f"{x:g} ×"


def _stick(rep: Reproduction, thresholds=None) -> Claim | None:
    name = "coulomb-stick-step"
    t = _thresholds(name, thresholds)
    coarse, fine = rep.extra.get("stick"), rep.extra.get("stick-half-dt")
    if coarse is None or fine is None:
        return None
    rms = _finite(name, "RMS e, stick, dt", coarse.metrics.rms_error, positive=True)
    rms_half = _finite(name, "RMS e, stick, dt/2", fine.metrics.rms_error, positive=True)
    change = rms_half / rms - 1.0
    key = ("coulomb-62.8", "none")
    text = (
        f"Exact stick: RMS e {rms * 1e3:.4g} mrad at dt = {coarse.scenario.settings.dt:g} s, "
        f"{rms_half * 1e3:.4g} mrad at dt/2 ({change * 100:+.2g} %); ITAE "
        f"{coarse.metrics.itae:.4g} and {fine.metrics.itae:.4g} rad·s²."
    )
    numbers: dict = {"rms_stick": rms, "rms_stick_half_dt": rms_half, "change_stick": change}
    text += _stick_growth_text(coarse, numbers)
    if key in rep.refined:
        p, p_half = rep.results[key].metrics.rms_error, rep.refined[key].metrics.rms_error
        pure = _finite(name, "RMS e, pure sgn, dt", p, positive=True)
        pure_change = _finite(name, "RMS e, pure sgn, dt/2", p_half) / pure - 1.0
        numbers.update({"rms_sgn": pure, "rms_sgn_half_dt": p_half, "change_sgn": pure_change})
        text += (
            f" The paper's pure sgn model: {pure * 1e3:.4g} and {p_half * 1e3:.4g} mrad "
            f"({pure_change * 100:+.2g} %)."
        )
    return Claim(
        key=name,
        figure="Figure 2",
        paper=(
            "Beyond the paper: the Coulomb plant of figure 2 with an exact stick phase "
            "(velocity held at 0 while |u| ≤ Fc, breakaway and stopping located as events) "
            "instead of F = Fc sgn(w) with sgn(0) = 0, whose uncompensated hold error depends "
            "on the step."
        ),
        criterion=(
            "No compensation, exact stick (Fc = Fs = 0.285 N·m, Fv = 0): the RMS error "
            f"changes by at most {t['dt_change'] * 100:g} % between dt and dt/2. The paper's "
            "growing-error criterion is applied to the stick plant too (reported beside the "
            "verdict, not part of it)."
        ),
        verdict=SUPPORTED if abs(change) <= t["dt_change"] else NOT_SUPPORTED,
        evidence=text,
        numbers=numbers,
    )


def _stick_growth_text(run: SimulationResult, numbers: dict) -> str:
    """The paper's growing-error criterion (``coulomb-growing-error``) on the stick plant."""
    t = THRESHOLDS["coulomb-growing-error"]
    g = hold_stats(run, skip=TRANSIENT_SKIP, threshold=VELOCITY_THRESHOLD)
    if not g.windows:
        raise ParameterError("claim 'coulomb-stick-step' cannot be decided: no hold window")
    pairs = zip(g.abs_error_max, g.abs_error_start, g.abs_error_end, strict=True)
    rise = [hi / lo if lo > 0 else math.inf for hi, lo, _ in pairs]
    pairs = zip(g.abs_error_max, g.abs_error_end, strict=True)
    kept = [end / hi if hi > 0 else 0.0 for hi, end in pairs]
    numbers.update({"stick_rise_ratio": rise, "stick_end_over_max": kept})
    grows, until = min(rise) >= t["rise"], min(kept) >= t["kept"]
    met = "met" if grows and until else "met for the growth only" if grows else "not met"
    grows_by = _span(rise, lambda x: f"×{x:.3g}")
    ends_at = _span(kept, lambda x: f"{x * 100:.0f} %")
    return (
        f" On the stick plant the hold error grows {grows_by} from {TRANSIENT_SKIP:g} s "
        f"after the jump and ends the holds at {ends_at} of its maximum: the paper's "
        f"growing-error criterion (×{t['rise']:g}, {t['kept'] * 100:g} %) is {met} there."
    )


def _span(values: list[float], fmt) -> str:
    """``"lo–hi"`` of ``values`` formatted by ``fmt``; one value where both read the same."""
    lo, hi = fmt(min(values)), fmt(max(values))
    return lo if lo == hi else f"{lo}–{hi}"


def _chatter_free(rep: Reproduction, thresholds=None) -> Claim | None:
    name = "chatter-free"
    t = _thresholds(name, thresholds)
    free = rep.extra.get("chatter-free")
    if free is None:
        return None
    paper = rep.results[("lugre-62.8", "adaptive")]
    pp_paper = hold_peak_to_peak(paper, "u", skip=CHATTER_SETTLE)
    pp_free = hold_peak_to_peak(free, "u", skip=CHATTER_SETTLE)
    if len(pp_paper) != len(pp_free):
        raise ParameterError(f"claim {name!r}: the two runs have different hold windows")
    ratios = [a / b if b > 0 else math.inf for a, b in zip(pp_paper, pp_free, strict=True)]
    itae = _finite(name, "ITAE, paper form", paper.metrics.itae, positive=True)
    itae_free = _finite(name, "ITAE, chatter-free", free.metrics.itae, positive=True)
    change = itae_free / itae - 1.0
    quieter = min(ratios) >= t["peak_ratio"]
    as_good = change <= t["itae_change"]
    # The same from STEADY_SKIP, where the moves of the chatter-free form may still slip.
    early = [
        a / b if b > 0 else math.inf
        for a, b in zip(
            hold_peak_to_peak(paper, "u", skip=STEADY_SKIP),
            hold_peak_to_peak(free, "u", skip=STEADY_SKIP),
            strict=True,
        )
    ]
    kind = free.scenario.compensator.kind
    return Claim(
        key=name,
        figure="Figure 4",
        paper=(
            "Beyond the paper: a chatter-free form of the compensation (`" + kind + "`) keeps "
            "the paper's tracking without the relay's oscillation in the LuGre holds."
        ),
        criterion=(
            f"LuGre plant, ωn = 62.8 rad/s, every hold from {CHATTER_SETTLE:g} s after the jump "
            "(its second half, after the move and any slip): "
            f"peak-to-peak of u at least {t['peak_ratio']:g} × smaller than with the paper's "
            f"form, and an ITAE at most {t['itae_change'] * 100:g} % above the paper form's "
            "(one-sided: lower is better). Both: supported; one: partly supported."
        ),
        verdict=SUPPORTED
        if quieter and as_good
        else PARTLY
        if quieter or as_good
        else (NOT_SUPPORTED),
        evidence=(
            f"Hold peak-to-peak of u: {min(pp_paper):.3g}–{max(pp_paper):.3g} N·m (paper "
            f"form) against {min(pp_free):.3g}–{max(pp_free):.3g} N·m (×{min(ratios):.3g} to "
            f"×{max(ratios):.3g} smaller; from {STEADY_SKIP:g} s after the jump ×"
            f"{min(early):.3g} to ×{max(early):.3g}); ITAE {itae_free:.4g} against "
            f"{itae:.4g} rad·s² "
            f"({change * 100:+.2g} %); final â_c {free.metrics.final_a_c_hat:.4g} against "
            f"{paper.metrics.final_a_c_hat:.4g} rad/s²."
        ),
        numbers={
            "u_peak_to_peak_paper": pp_paper,
            "u_peak_to_peak_chatter_free": pp_free,
            "itae_paper": itae,
            "itae_chatter_free": itae_free,
            "peak_ratio_from_steady_skip": early,
        },
    )


def evaluate_beyond_claims(
    rep: Reproduction,
    drifts: Mapping[str, HoldDrift] | None = None,
    *,
    thresholds: Mapping[str, Mapping[str, float]] | None = None,
) -> list[Claim]:
    """The claims beyond the paper whose runs are in ``rep``, in figure order.

    Parameters
    ----------
    rep : Reproduction
        The runs (``rep.extra`` holds those of :data:`frictionlab.report.runs.EXTRA_RUNS`).
    drifts : mapping, optional
        :func:`drift_measures` of ``rep`` (computed when not given).
    thresholds : mapping, optional
        ``{claim key: {threshold name: value}}`` replacing entries of
        :data:`BEYOND_THRESHOLDS`.

    Returns
    -------
    list of Claim
        ``coulomb-stick-step``, ``lugre-estimate-drift``, ``chatter-free``, each only when
        its runs are there.

    References
    ----------
    Issue 8, item 6; ``docs/reproduction.md``.
    """
    given = dict(thresholds or {})
    unknown = set(given) - set(BEYOND_THRESHOLDS)
    if unknown:
        raise ParameterError(
            f"no claim {sorted(unknown)}; the claims are {list(BEYOND_THRESHOLDS)}"
        )
    d = drifts if drifts is not None else drift_measures(rep)
    claims = [
        _stick(rep, given.get("coulomb-stick-step")),
        _drift(rep, d, given.get("lugre-estimate-drift")),
        _chatter_free(rep, given.get("chatter-free")),
    ]
    return [c for c in claims if c is not None]
