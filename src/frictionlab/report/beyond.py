"""Claims beyond the paper's text, on figures 2 and 4, each a declaration checked by a computation.

* ``lugre-estimate-drift`` (figure 4): what the figures show but no text does — â_c
  falls in every LuGre hold from Fc/J — explained by :mod:`frictionlab.report.drift`
  and checked four ways: where it goes (the long hold), how much it falls (``L·TV(θ)``
  per hold), that the error system's own decay at the hold's dwell times is too slow to
  be the cause, and how its rate scales with the gains (∝ L, independent of K). Beside
  them, from the trace: how far the plant slides each half cycle against the bristle
  length, how long the bristle state is near its sliding deflection, and the
  least-squares Coulomb level of the friction beside â_c.
* ``coulomb-stick-step`` (figure 2): the Coulomb plant with an exact stick phase
  beside the paper's pure ``sgn`` model; its uncompensated error no longer depends on
  the step.
* ``chatter-free`` (figure 4): the chatter-free form of the compensation beside the
  paper's: the hold peak-to-peak of ``u`` and the ITAE, with how fragile the ratio is
  (from 1 s after each jump, and at ``dt / 2``).

They are declarations of :mod:`frictionlab.report.framework`, like the paper's claims;
the thresholds are one table, :data:`BEYOND_THRESHOLDS`. A claim whose runs are not in
the reproduction (its block is not registered) is left out, never decided on nothing; a
run that is there but unusable raises ``ParameterError``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

from frictionlab.errors import ParameterError
from frictionlab.report.claims import THRESHOLDS
from frictionlab.report.context import (
    CHATTER_SETTLE,
    STEADY_SKIP,
    TRANSIENT_SKIP,
    VELOCITY_THRESHOLD,
    ClaimContext,
)
from frictionlab.report.drift import HoldDrift
from frictionlab.report.drift_claim import decide_drift, drift_available, drift_criterion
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
    span,
)
from frictionlab.report.runs import Reproduction
from frictionlab.report.traces import hold_peak_to_peak, hold_stats
from frictionlab.sim.result import SimulationResult

__all__ = ["BEYOND_CLAIMS", "BEYOND_THRESHOLDS", "evaluate_beyond_claims"]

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


# --- coulomb-stick-step ------------------------------------------------------------------


def _stick(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "coulomb-stick-step"
    rep = ctx.rep
    coarse, fine = rep.extra["stick"], rep.extra["stick-half-dt"]
    rms = finite(name, "RMS e, stick, dt", coarse.metrics.rms_error, positive=True)
    rms_half = finite(name, "RMS e, stick, dt/2", fine.metrics.rms_error, positive=True)
    change = rms_half / rms - 1.0
    ok = abs(change) <= t["dt_change"]
    numbers: dict = {"rms_stick": rms, "rms_stick_half_dt": rms_half, "change_stick": change}
    rows = [
        Row(f"RMS e, exact stick, dt = {coarse.scenario.settings.dt:g} s and dt/2",
            f"{rms * 1e3:.4g} and {rms_half * 1e3:.4g} mrad"),
        Row("RMS e change dt → dt/2, exact stick", f"{change * 100:+.2g} %",
            f"≤ ±{t['dt_change'] * 100:g} %", ok),
        Row("ITAE, exact stick, dt and dt/2",
            f"{coarse.metrics.itae:.4g} and {fine.metrics.itae:.4g} rad·s²"),
    ]  # fmt: skip
    key = ("coulomb-62.8", "none")
    if key in rep.refined:
        p, p_half = rep.results[key].metrics.rms_error, rep.refined[key].metrics.rms_error
        pure = finite(name, "RMS e, pure sgn, dt", p, positive=True)
        pure_change = finite(name, "RMS e, pure sgn, dt/2", p_half) / pure - 1.0
        numbers.update({"rms_sgn": pure, "rms_sgn_half_dt": p_half, "change_sgn": pure_change})
        rows.append(Row("RMS e, the paper's pure sgn model, dt → dt/2",
                        f"{pure * 1e3:.4g} → {p_half * 1e3:.4g} mrad "
                        f"({pure_change * 100:+.2g} %)"))  # fmt: skip
    growth_row, met = _stick_growth(coarse, numbers)
    rows.append(growth_row)
    return Decision(
        rows,
        SUPPORTED if ok else NOT_SUPPORTED,
        "With an exact stick phase the uncompensated error "
        + ("no longer depends on the step" if ok else "still depends on the step")
        + f", and the paper's growing-error criterion is {met} there.",
        numbers,
    )


def _stick_growth(run: SimulationResult, numbers: dict) -> tuple[Row, str]:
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
    grows_by = span(rise, lambda x: f"×{x:.3g}")
    ends_at = span(kept, lambda x: f"{x * 100:.0f} %")
    row = Row(
        f"exact stick: hold error grows from {TRANSIENT_SKIP:g} s after the jump; its end / max",
        f"grows {grows_by} from {TRANSIENT_SKIP:g} s; ends at {ends_at}",
        f"the paper's ×{t['rise']:g} and {t['kept'] * 100:g} % (reported)",
    )
    return row, met


def _stick_criterion(t, ctx) -> str:
    return (
        "No compensation, exact stick (Fc = Fs = 0.285 N·m, Fv = 0): the RMS error "
        f"changes by at most {t['dt_change'] * 100:g} % between dt and dt/2. The paper's "
        "growing-error criterion is applied to the stick plant too (reported beside the "
        "verdict, not part of it)."
    )


# --- chatter-free ------------------------------------------------------------------------


def _ratios(paper: SimulationResult, free: SimulationResult, skip: float) -> list[float]:
    a, b = hold_peak_to_peak(paper, "u", skip=skip), hold_peak_to_peak(free, "u", skip=skip)
    if len(a) != len(b):
        raise ParameterError("claim 'chatter-free': the two runs have different hold windows")
    return [x / y if y > 0 else math.inf for x, y in zip(a, b, strict=True)]


def _chatter_free(ctx: ClaimContext, t: Mapping[str, float]) -> Decision:
    name = "chatter-free"
    rep = ctx.rep
    free = rep.extra["chatter-free"]
    paper = rep.results[("lugre-62.8", "adaptive")]
    pp_paper = hold_peak_to_peak(paper, "u", skip=CHATTER_SETTLE)
    pp_free = hold_peak_to_peak(free, "u", skip=CHATTER_SETTLE)
    ratios = _ratios(paper, free, CHATTER_SETTLE)
    itae = finite(name, "ITAE, paper form", paper.metrics.itae, positive=True)
    itae_free = finite(name, "ITAE, chatter-free", free.metrics.itae, positive=True)
    change = itae_free / itae - 1.0
    quieter = min(ratios) >= t["peak_ratio"]
    as_good = change <= t["itae_change"]
    # The same from STEADY_SKIP, where the moves of the chatter-free form may still slip,
    # and at dt/2, where a slip may fall later: how fragile the ratio is.
    early = _ratios(paper, free, STEADY_SKIP)
    numbers: dict = {
        "u_peak_to_peak_paper": pp_paper,
        "u_peak_to_peak_chatter_free": pp_free,
        "itae_paper": itae,
        "itae_chatter_free": itae_free,
        "peak_ratio_from_steady_skip": early,
    }
    ratio_text = lambda r: span(r, lambda x: f"×{x:.2g}")  # noqa: E731
    newton_metres = lambda r: span(r, lambda x: f"{x:.3g}")  # noqa: E731
    rows = [
        Row(f"hold peak-to-peak of u from {CHATTER_SETTLE:g} s, paper form and chatter-free",
            f"{newton_metres(pp_paper)} and {newton_metres(pp_free)} N·m"),
        Row("the same, paper / chatter-free, every hold", ratio_text(ratios),
            f"≥ {t['peak_ratio']:g}", quieter),
        Row("ITAE, chatter-free against paper form",
            f"{itae_free:.4g} against {itae:.4g} rad·s² ({change * 100:+.2g} %)",
            f"≤ +{t['itae_change'] * 100:g} %", as_good),
        Row(f"robustness: the ratio from {STEADY_SKIP:g} s after each jump", ratio_text(early),
            f"≥ {t['peak_ratio']:g} for a robust result (reported)"),
    ]  # fmt: skip
    fragile = []
    if min(early) < t["peak_ratio"]:
        fragile.append(f"×{min(early):.2g} from {STEADY_SKIP:g} s after the jump")
    half = rep.extra.get("chatter-free-half-dt")
    if half is not None:
        refined = rep.refined.get(("lugre-62.8", "adaptive"))
        base = refined if refined is not None else paper
        at_half = _ratios(base, half, CHATTER_SETTLE)
        numbers["peak_ratio_half_dt"] = at_half
        rows.append(Row(f"robustness: the ratio from {CHATTER_SETTLE:g} s at dt/2 = "
                        f"{half.scenario.settings.dt:g} s", ratio_text(at_half),
                        f"≥ {t['peak_ratio']:g} for a robust result (reported)"))  # fmt: skip
        if min(at_half) < t["peak_ratio"]:
            fragile.append(f"×{min(at_half):.2g} at dt/2")
    rows.append(Row("final â_c, chatter-free and paper form",
                    f"{free.metrics.final_a_c_hat:.4g} and {paper.metrics.final_a_c_hat:.4g} "
                    "rad/s²"))  # fmt: skip
    verdict = SUPPORTED if quieter and as_good else PARTLY if quieter or as_good else NOT_SUPPORTED
    caveat = "fragile: " + ", ".join(fragile) + " in the worst hold" if fragile else ""
    also = f"from {STEADY_SKIP:g} s after each jump" + (" and at dt/2" if half else "")
    robust = (
        f", but the evidence is fragile: in the worst hold the ratio is {' and '.join(fragile)}"
        ", where a slip after a move falls inside the window"
        if fragile
        else f", and it holds {also} too"
    )
    return Decision(
        rows,
        verdict,
        f"At this step the chatter-free form is {'quieter' if quieter else 'not quieter'} "
        f"by the criterion and tracks {'as well or better' if as_good else 'worse'}{robust}.",
        numbers,
        caveat=caveat,
    )


def _chatter_free_statement(ctx: ClaimContext) -> str:
    kind = ctx.rep.extra["chatter-free"].scenario.compensator.kind
    return (
        "Beyond the paper: a chatter-free form of the compensation (`" + kind + "`) keeps "
        "the paper's tracking without the relay's oscillation in the LuGre holds."
    )


def _chatter_free_criterion(t, ctx) -> str:
    return (
        f"LuGre plant, ωn = 62.8 rad/s, every hold from {CHATTER_SETTLE:g} s after the jump "
        "(its second half, after the move and any slip): "
        f"peak-to-peak of u at least {t['peak_ratio']:g} × smaller than with the paper's "
        f"form, and an ITAE at most {t['itae_change'] * 100:g} % above the paper form's "
        "(one-sided: lower is better). Both: supported; one: partly supported. How robust "
        f"the ratio is (from {STEADY_SKIP:g} s after each jump, and at dt/2) is reported "
        "with the verdict."
    )


#: The claims beyond the paper, in figure order.
BEYOND_CLAIMS: tuple[ClaimSpec, ...] = (
    ClaimSpec(
        "coulomb-stick-step", "Figure 2",
        "Beyond the paper: the Coulomb plant of figure 2 with an exact stick phase (velocity "
        "held at 0 while |u| ≤ Fc, breakaway and stopping located as events) instead of "
        "F = Fc sgn(w) with sgn(0) = 0, whose uncompensated hold error depends on the step.",
        BEYOND_THRESHOLDS["coulomb-stick-step"], _stick_criterion, _stick,
        available=lambda ctx: "stick" in ctx.rep.extra and "stick-half-dt" in ctx.rep.extra,
    ),
    ClaimSpec(
        "lugre-estimate-drift", "Figure 4",
        "Not in the paper's text: in every LuGre hold of figures 4 and 5 the estimate â_c "
        "falls from Fc/J instead of staying there. Why, and why at that rate?",
        BEYOND_THRESHOLDS["lugre-estimate-drift"], drift_criterion, decide_drift,
        available=drift_available,
    ),
    ClaimSpec(
        "chatter-free", "Figure 4", _chatter_free_statement,
        BEYOND_THRESHOLDS["chatter-free"], _chatter_free_criterion, _chatter_free,
        available=lambda ctx: "chatter-free" in ctx.rep.extra,
    ),
)  # fmt: skip


def evaluate_beyond_claims(
    rep: Reproduction | ClaimContext,
    drifts: Mapping[str, HoldDrift] | None = None,
    *,
    thresholds: Mapping[str, Mapping[str, float]] | None = None,
) -> list[Claim]:
    """The claims beyond the paper whose runs are in ``rep``, in figure order.

    Parameters
    ----------
    rep : Reproduction or ClaimContext
        The runs (``rep.extra`` holds those of :data:`frictionlab.report.runs.EXTRA_RUNS`),
        or their context with the measures already taken.
    drifts : mapping, optional
        With a Reproduction: :func:`~frictionlab.report.context.drift_measures` of it
        (computed when not given).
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
    Issue 8, item 6; issue 20, items 1 and 2; ``docs/reproduction.md``.
    """
    if isinstance(rep, ClaimContext):
        ctx = rep
    else:
        ctx = ClaimContext(rep, drifts=dict(drifts) if drifts is not None else {})
    return evaluate_specs(BEYOND_CLAIMS, ctx, thresholds)
