"""The text of the reproduction report, as blocks for :mod:`frictionlab.report.render`."""

from __future__ import annotations

import math
from dataclasses import dataclass

from frictionlab import __version__
from frictionlab.report.beyond import BEYOND_THRESHOLDS
from frictionlab.report.context import (
    STEADY_SKIP,
    TRANSIENT_SKIP,
    VELOCITY_THRESHOLD,
    ClaimContext,
)
from frictionlab.report.framework import Claim
from frictionlab.report.render import Block, Bullets, Figure, Heading, Paragraph, TableBlock
from frictionlab.report.runs import CASES, FIG3_DESIGNS, REFINED_RUNS, Reproduction
from frictionlab.report.tables import PRINTED_PID, Table, printed_gain_differences
from frictionlab.sim.paper import PAPER_LUGRE, PAPER_PLANT

__all__ = ["ReportTables", "build_document", "claim_table", "step_check_table"]

_ICON = {"supported": "✔ supported", "partly supported": "◐ partly supported"}


@dataclass(frozen=True)
class ReportTables:
    """The tables of one report."""

    pid: Table
    metrics: Table
    design: Table
    friedland_park: Table
    step_check: Table


def step_check_table(ctx: ClaimContext) -> Table:
    """Metrics of the refined runs at ``dt`` and ``dt / 2`` and their relative change."""
    rep, measures = ctx.rep, ctx.measures
    rows: list[list] = []
    for key in REFINED_RUNS:
        coarse, fine = rep.results[key].metrics, rep.refined[key].metrics
        for name, label, scale in (
            ("itae", "ITAE (rad·s²)", 1.0),
            ("iae", "IAE (rad·s)", 1.0),
            ("rms_error", "RMS e (mrad)", 1e3),
            ("max_abs_error", "max |e| (mrad)", 1e3),
        ):
            a, b = getattr(coarse, name) * scale, getattr(fine, name) * scale
            rows.append([f"{key[0]} {key[1]}", label, a, b, _change_percent(a, b)])
        a, b = measures.steady[key].reversal_rate, measures.refined_steady[key].reversal_rate
        rows.append([f"{key[0]} {key[1]}", "hold reversals/s", a, b, _change_percent(a, b)])
    dt = rep.settings.dt
    return Table(
        title=f"Step-size check: the same run at dt = {dt:g} s and dt/2 = {dt / 2:g} s",
        header=["run", "measure", f"dt = {dt:g} s", f"dt = {dt / 2:g} s", "change (%)"],
        rows=rows,
    )


def _change_percent(a: float, b: float) -> float | None:
    """Relative change from ``a`` to ``b``, percent; None where ``a`` is 0."""
    return (b - a) / a * 100.0 if a else None


#: The integral metrics compared in the step-size check's summary.
_INTEGRAL_METRICS = (("itae", "ITAE"), ("iae", "IAE"), ("rms_error", "RMS e"))


def _largest_change(rep: Reproduction, key: tuple[str, str]) -> tuple[float, str]:
    """The largest relative change of ``key``'s integral metrics from dt to dt/2, percent."""
    coarse, fine = rep.results[key].metrics, rep.refined[key].metrics
    changes = [
        (abs(_change_percent(getattr(coarse, attr), getattr(fine, attr)) or 0.0), label)
        for attr, label in _INTEGRAL_METRICS
    ]
    return max(changes)


def _step_check_text(rep: Reproduction) -> str:
    """What the step-size check shows, from its numbers."""
    parts = []
    for key in REFINED_RUNS:
        change, label = _largest_change(rep, key)
        parts.append(f"{key[0]} {key[1]} by at most {change:.2g} % ({label})")
    text = (
        "Between dt and dt/2 the integral metrics (ITAE, IAE, RMS e) change: "
        + "; ".join(parts)
        + "."
    )
    coulomb = ("coulomb-62.8", "none")
    if coulomb in rep.refined and _largest_change(rep, coulomb)[0] > 1.0:
        text += (
            " The uncompensated Coulomb case is not converged in the step, because its hold "
            "behaviour depends on the step (see the list below)."
        )
    return text


def _verdict(claim: Claim) -> str:
    """The verdict with its mark, and the claim's caveat where it has one."""
    text = _ICON.get(claim.verdict, "✘ " + claim.verdict)
    return f"{text} ({claim.caveat})" if claim.caveat else text


_MET = {True: "✔", False: "✘", None: "—"}


def claim_table(claim: Claim) -> Table:
    """A claim's table: each measured quantity, its value, its criterion and whether met."""
    return Table(
        title="",
        header=["quantity", "value", "criterion", "met"],
        rows=[[r.quantity, r.value, r.criterion or "—", _MET[r.met]] for r in claim.rows],
    )


def _claim_blocks(claims: list[Claim], figure: str) -> list[Block]:
    blocks: list[Block] = []
    for c in claims:
        if figure not in c.figure:
            continue
        blocks += [
            Heading(3, f"Claim: {c.paper}"),
            Paragraph(f"**Criterion.** {c.criterion}"),
            TableBlock(claim_table(c)),
            Paragraph(f"**Verdict: {_verdict(c)}.** {c.conclusion}"),
        ]
    return blocks


def _printed_gains_text() -> str:
    """How the printed (78)–(81) relate to (72), from the numbers (docs/paper-notes.md)."""

    def off(wn: float, printed: dict[str, float]) -> dict[str, float]:
        """Printed minus derived at ``wn``, percent of derived, per gain."""
        return {name: d[2] for name, d in printed_gain_differences(wn, printed).items()}

    low = off(62.8, PRINTED_PID[62.8])
    high, seventy_pi = off(220.0, PRINTED_PID[220.0]), off(70.0 * math.pi, PRINTED_PID[220.0])
    return (
        "The printed PID coefficients (78)–(81) are not all (72) with J = 3.8623e-4 kg·m² "
        "rounded: at 62.8 rad/s the printed Kp = "
        f"{PRINTED_PID[62.8]['Kp']:g} is {low['Kp']:+.2f} % off (72), more than its rounding "
        f"(Kd = {PRINTED_PID[62.8]['Kd']:g} is {low['Kd']:+.1f} %, one significant digit); "
        'the printed values for "220 rad/s" are (72) at ωn = 70π ≈ 219.91 rad/s (Kp and Ki, '
        "printed to four or more digits, differ by at most "
        f"{max(abs(seventy_pi['Kp']), abs(seventy_pi['Ki'])):.3f} % there, against "
        f"{max(abs(high['Kp']), abs(high['Ki'])):.2f} % at 220). We derive the gains at the ωn the "
        "paper states, we do not copy them. (80) is printed twice; the second should be the "
        "pre-filter (81)."
    )


def _inconsistencies(rep: Reproduction) -> list[str]:
    dt = rep.settings.dt
    return [
        "The paper gives K = 72, L = 1296 as ζ = 1 and ωn = 226.19 rad/s. By (62)–(63) they "
        "mean ζ = 1 and ωn = 36 rad/s; 226.19 = 36·2π, a rad/s–Hz mix-up. Ts = 6/ωn = 0.167 s "
        "agrees with 36 rad/s. We use 36 rad/s.",
        "(64) is infinite at ζ = 1 (ln 0); the paper uses (66), Ts = 6/ωn, there, and so do "
        "we. For ζ > 1 the paper gives no rule; the design table uses the exact 2 % settling "
        "time of the over-damped second-order step (rule `exact`, from "
        "`frictionlab.analysis.design`).",
        _printed_gains_text(),
        "The fixed compensation of the LuGre plant is the static map (77) with the 5 % "
        "misidentified F̂c = 0.299, F̂s = 0.352; the paper does not say which viscous term and "
        "Stribeck velocity it keeps. We keep the true Fv = 0.018 N·m·s/rad and ws = 0.01 rad/s.",
        "The Friedland–Park observer (56) is printed as z' = g'(w) u/J, without the "
        "−â_c sgn(w) term; without it the error dynamics (59) do not follow. We use the "
        "original observer z' = g'(w)(u/J − â_c sgn(w)), â_c = z − g(w), with g(w) = k|w|^μ; "
        "the paper gives no k, μ: we take μ = 1, k = 36 1/s, so its error decays at the "
        "adaptive design's ωn = 36 rad/s.",
        "Fixed-step RK4 is fourth-order only where the right-hand side is smooth; across the "
        "sgn(w) switches it is first order, so late trajectories drift between step sizes; "
        "compare metrics, not trajectories (step-size check above). The paper's step is "
        f"0.001 ms; this reproduction used dt = {dt:g} s.",
        "The pure Coulomb plant F = Fc sgn(w), sgn(0) = 0, has no stick model: where it should "
        "stick, RK4 dithers around w = 0 and the position creeps, by an amount that depends on "
        "dt. The uncompensated error's growth during the holds changes when dt is halved "
        "(growing-error claim, step-size check), so part of it is numerical; the claim is "
        "checked at dt/2 as well"
        + (
            ", and on a plant with an exact stick phase (claim on the exact-stick plant)."
            if "stick" in rep.extra
            else "."
        ),
        "The paper does not list the observer designs of figure 3; we use "
        + ", ".join(f"(ζ = {z:g}, ωn = {w:g})" for z, w in FIG3_DESIGNS)
        + " rad/s, which span under- to over-damped and include K = 72, L = 1296.",
    ]


def build_document(
    rep: Reproduction,
    claims: list[Claim],
    tables: ReportTables,
    *,
    wall_seconds: float,
) -> list[Block]:
    """The whole report, in the order of the paper's section 4."""
    s = rep.settings
    lugre = PAPER_LUGRE
    reference = rep.results[(CASES[0], "none")].scenario.reference
    half_period = 0.5 / reference.frequency
    n_runs = len(rep.results) + len(rep.designs) + len(rep.refined) + len(rep.extra)
    counts = {v: sum(c.verdict == v for c in claims) for v in {c.verdict for c in claims}}
    blocks: list[Block] = [
        Heading(
            1, "Reproduction of section 4 of “A novel observer design for friction estimation”"
        ),
        Paragraph(
            f"Generated by `frictionlab reproduce` (frictionlab {__version__}). RK4 with a fixed "
            f"step **dt = {s.dt:g} s**"
            + (" (the coarse `--quick` pass)" if s.quick else "")
            + f"; figures 2, 4, 5 and the Friedland–Park runs span {s.t_end:g} s, the figure-3 "
            f"runs the first {s.design_horizon:g} s (â_c converges within the first hold, "
            f"before the first direction change at {half_period:g} s). Traces recorded at "
            f"{s.output_rate:g} Hz; metrics accumulated on the full step grid. {n_runs} runs in "
            f"parallel took {rep.simulation_seconds:.1f} s of wall time, the whole reproduction "
            f"{wall_seconds:.1f} s."
        ),
        Paragraph(
            "Set-up (Table 2): J = "
            f"{PAPER_PLANT.J:g} kg·m², Fc = {lugre.Fc:g} N·m, Fs = {lugre.Fs:g} N·m, "
            f"ws = {lugre.ws:g} rad/s, Fv = {lugre.Fv:g} N·m·s/rad, σ0 = {lugre.sigma0:g} N·m/rad, "
            f"σ1 = {lugre.sigma1:g} N·m·s/rad; square-wave reference of ±{reference.amplitude:g} "
            f"rad about {reference.offset:g} rad at {reference.frequency:g} Hz through the "
            "pre-filter (73); ITAE PID (72) at ωn = 62.8 or 220 rad/s; "
            "adaptive observer K = 72 1/s, L = 1296 1/s²; misidentified fixed compensation "
            "F̂c = 0.299 N·m (and F̂s = 0.352 N·m on the LuGre plant)."
        ),
        Heading(2, "Verdicts"),
        Paragraph(
            ", ".join(f"{n} {v}" for v, n in sorted(counts.items()))
            + " of the paper's claims"
            + (
                f" and of the {n_beyond} beyond it (figures the paper's text does not explain, "
                "models it does not have)"
                if (n_beyond := sum(c.key in BEYOND_THRESHOLDS for c in claims))
                else ""
            )
            + ", each decided by the criterion stated with it below."
        ),
        TableBlock(
            Table(
                title="The claims of section 4 and this reproduction's verdict",
                header=["figure", "claim", "verdict"],
                rows=[[c.figure, c.paper, _verdict(c)] for c in claims],
            )
        ),
        Paragraph(
            "Measures used by the criteria: a *hold* is the interval between two reference "
            f"jumps. Growth of the error is measured from {TRANSIENT_SKIP:g} s after each jump "
            f"(the loop's transient is over); oscillations from {STEADY_SKIP:g} s after. A "
            f"*velocity reversal* is a change of direction of w beyond ±{VELOCITY_THRESHOLD:g} "
            "rad/s (the Stribeck velocity: sliding, not pre-sliding); a *slip* is |w| rising "
            "above that level. Peak-to-peak is max e − min e in a hold."
        ),
        Heading(2, "PID design"),
        TableBlock(
            tables.pid,
            note="The pre-filter (73) H(s) = Ki/(Kd s² + Kp s + Ki) uses the same coefficients.",
        ),
        Heading(2, "Figure 2 — Coulomb plant, ωn = 62.8 rad/s"),
        Figure(
            "fig2",
            "Figure 2: Coulomb plant, PID at ωn = 62.8 rad/s: without compensation, fixed "
            "compensation with F̂c = 0.299 N·m, adaptive observer K = 72, L = 1296"
            + (
                "; and without compensation on the plant with an exact stick phase"
                if "stick" in rep.extra
                else ""
            )
            + ".",
        ),
        *_claim_blocks(claims, "Figure 2"),
        Heading(2, "Figure 3 — observer designs (62)–(66) against simulation"),
        Figure(
            "fig3",
            "Figure 3: â_c(t) on the Coulomb plant for observer designs chosen by (ζ, ωn) "
            f"through (62)–(63); first {s.design_horizon:g} s of each run (axis to 1.2 s).",
        ),
        TableBlock(
            tables.design,
            note=(
                "Ts*, PO*: 2 % settling time and percent overshoot of â_c(t) towards Fc/J from "
                "â_c(0) = 0, measured on the trace; '—' where â_c has not settled."
            ),
        ),
        *_claim_blocks(claims, "Figure 3"),
        Heading(2, "Figure 4 — LuGre plant, ωn = 62.8 rad/s"),
        Figure(
            "fig4",
            "Figure 4: LuGre plant (Table 2), PID at ωn = 62.8 rad/s: without compensation, "
            "fixed compensation by (77) with F̂c = 0.299, F̂s = 0.352, adaptive observer"
            + ("; and the chatter-free compensation" if "chatter-free" in rep.extra else "")
            + ".",
        ),
        *_claim_blocks(claims, "Figure 4"),
        Figure(
            "fig_drift",
            "The drift of â_c in the LuGre holds (adaptive observer, ωn = 62.8 and 220 rad/s): "
            "a bias of (12) under the relay's limit cycle, which is faster than the observer. "
            "A: dwell times of sgn(w) in the holds, against the decay rate of (13) for "
            "periodic switching with that dwell time (too slow to be the cause) and the "
            "measured rate of the drift. B: â_c simulated, and as (12) gives it when ŵ does "
            "not follow w, falling by L per radian travelled (â_c(t₀) − L·TV(θ) in each "
            "hold); dots, the least-squares Coulomb level ⟨F sgn w⟩/J of the sliding "
            "plant's friction over 0.25 s stretches of each hold, which follows â_c down.",
        ),
        Heading(2, "Figure 5 — LuGre plant, ωn = 220 rad/s"),
        Figure(
            "fig5",
            "Figure 5: LuGre plant, PID at ωn = 220 rad/s: the same three modes.",
        ),
        *[b for b in _claim_blocks(claims, "Figure 5")],
        Heading(2, "Best tracking across the figures"),
        *_claim_blocks(claims, "Figures 2, 4, 5"),
        Heading(2, "Friedland–Park comparison (Remark 2.6)"),
        Figure(
            "fig_friedland_park",
            "The adaptive observer beside the Friedland–Park observer: estimate â_c (top) and "
            "tracking error in the holds (bottom), every case.",
        ),
        TableBlock(tables.friedland_park),
        Paragraph(_friedland_park_text(rep)),
        Heading(2, "All metrics"),
        TableBlock(
            tables.metrics,
            note=(
                "ITAE = ∫ t|e| dt (68), IAE = ∫ |e| dt, RMS and max of e = r_f − θ over the run. "
                "The last column is the improvement ratio over no compensation (> 1: better)."
            ),
        ),
        Heading(2, "Step-size check"),
        TableBlock(tables.step_check),
        Paragraph(_step_check_text(rep)),
        Heading(2, "Where the paper is inconsistent or silent, and what we chose"),
        Bullets(_inconsistencies(rep)),
        Heading(2, "Files"),
        Bullets(
            [
                "`report.md`, `report.html` — this report (the HTML embeds the figures).",
                "`fig2`, `fig3`, `fig4`, `fig5`, `fig_friedland_park`, `fig_drift` — `.png` and "
                "`.svg`.",
                "`metrics.json` — every case × mode: metrics, hold measures; the claims.",
                "`design_table.csv`, `metrics.csv`, `pid_table.csv` — the tables, full precision.",
            ]
        ),
    ]
    return blocks


#: A final estimate counts as converged within this fraction of Fc/J.
CONVERGED_WITHIN = 0.01

_OBSERVERS = {"adaptive": "adaptive", "friedland-park": "Friedland–Park"}


def _friedland_park_text(rep: Reproduction) -> str:
    """The Remark 2.6 comparison, in words derived from the table's numbers."""
    parts, lower = [], []
    for case in CASES:
        itae = {mode: rep.results[(case, mode)].metrics.itae for mode in _OBSERVERS}
        better = min(itae, key=itae.get)
        lower.append(better)
        parts.append(
            f"{case}: {_OBSERVERS[better]} lower (adaptive {itae['adaptive']:.4g}, "
            f"Friedland–Park {itae['friedland-park']:.4g} rad·s²)"
        )
    if len(set(lower)) > 1:
        overall = "Neither observer is uniformly better on tracking"
    else:
        overall = f"The {_OBSERVERS[lower[0]]} observer has the lower ITAE in every case"
    converged, off = [], []
    for case in CASES:
        for mode, label in _OBSERVERS.items():
            res = rep.results[(case, mode)]
            final, target = res.metrics.final_a_c_hat, res.coulomb_target
            name = f"{label} on {case} ({final:.4g} rad/s²)"
            if abs(final - target) <= CONVERGED_WITHIN * target:
                converged.append(name)
            else:
                off.append(name)
    target = rep.results[(CASES[0], "adaptive")].coulomb_target
    within = f"within {CONVERGED_WITHIN * 100:g} % of Fc/J = {target:.4g} rad/s²"
    if not off:
        estimates = f"Every final â_c is {within}."
    elif not converged:
        estimates = f"No final â_c is {within}: " + ", ".join(off) + "."
    else:
        estimates = (
            f"Final â_c {within}: " + ", ".join(converged) + "; not: " + ", ".join(off) + "."
        )
    return (
        "By ITAE: "
        + "; ".join(parts)
        + f". {overall}; the paper claims only that the new observer's gains follow from "
        "settling-time and overshoot specifications while Friedland–Park's k, μ are chosen "
        "heuristically. " + estimates
    )
