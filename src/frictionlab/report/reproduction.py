"""``reproduce``: every result of the paper's section 4 into one folder, atomically.

The folder is built beside its destination and swapped in whole
(:func:`frictionlab.io.atomic.atomic_directory`): a reproduction that fails half-way
leaves the previous complete results in place.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from frictionlab.io.atomic import atomic_directory, write_text_atomic
from frictionlab.plotting.report import (
    plot_case,
    plot_designs,
    plot_drift,
    plot_friedland_park,
    save_both,
)
from frictionlab.report.beyond import evaluate_beyond_claims
from frictionlab.report.claims import evaluate_claims
from frictionlab.report.context import (
    CHATTER_DWELL_MAX,
    DRIFT_CASES,
    STEADY_SKIP,
    ClaimContext,
)
from frictionlab.report.document import ReportTables, build_document, step_check_table
from frictionlab.report.drift import HoldDrift, predicted_estimate
from frictionlab.report.framework import Claim
from frictionlab.report.render import render_html, render_markdown
from frictionlab.report.runs import CASES, Reproduction, ReproductionSettings, run_reproduction
from frictionlab.report.sliding import windowed_coulomb_level
from frictionlab.report.tables import (
    design_table,
    friedland_park_table,
    metrics_table,
    pid_table,
    write_csv,
)

__all__ = ["ReproductionSummary", "reproduce", "write_outputs"]

_TITLES = {
    "coulomb-62.8": "Figure 2: Coulomb plant, ITAE PID ωn = 62.8 rad/s",
    "lugre-62.8": "Figure 4: LuGre plant (Table 2), ITAE PID ωn = 62.8 rad/s",
    "lugre-220": "Figure 5: LuGre plant (Table 2), ITAE PID ωn = 220 rad/s",
}
_FIGURES = {"coulomb-62.8": "fig2", "lugre-62.8": "fig4", "lugre-220": "fig5"}
_FIG_MODES = ("none", "fixed", "adaptive")


@dataclass(frozen=True)
class ReproductionSummary:
    """What one reproduction produced.

    Attributes
    ----------
    out : Path
        The output folder.
    settings : ReproductionSettings
    claims : list of Claim
    simulation_seconds, wall_seconds : float
        Wall time of the simulations and of the whole reproduction, s.
    """

    out: Path
    settings: ReproductionSettings
    claims: list[Claim]
    simulation_seconds: float
    wall_seconds: float


def _clean(value):
    """JSON-safe: non-finite floats become None, tuples lists, keys strings."""
    if isinstance(value, dict):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_clean(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


#: Extra runs drawn beside the paper's modes: key of ``Reproduction.extra`` -> (figure
#: case, style mode of :data:`frictionlab.plotting._style.MODE_STYLE`).
_EXTRA_IN_FIGURES = {
    "stick": ("coulomb-62.8", "none-stick"),
    "chatter-free": ("lugre-62.8", "chatter-free"),
}


def _drift_json(drifts: dict[str, HoldDrift]) -> dict:
    return {
        case: {
            "windows_s": d.windows,
            "a_c_hat_start": d.a_start,
            "a_c_hat_end": d.a_end,
            "fall_measured": d.fall_measured,
            "fall_predicted_L_TV": d.fall_predicted,
            "rate_measured_per_s": d.rate_measured,
            "rate_predicted_per_s": d.rate_predicted,
            "dwell_decay_rate_per_s": d.dwell_rate,
            "dwell_count": int(d.dwells.size),
            "dwell_median_s": float(np.median(d.dwells)) if d.dwells.size else None,
            "a_c_hat_mean": d.a_mean,
            "coulomb_level_least_squares": d.coulomb_level,
            "bristle_near_fraction": d.bristle_fraction,
            "bristle_near_fraction_median": d.bristle_fraction_median,
            "friction_sign_fraction": d.friction_sign_fraction,
            "travel_per_half_cycle_rad": d.travel_per_half_cycle,
            "bristle_length_rad": d.bristle_length,
        }
        for case, d in drifts.items()
    }


def _metrics_json(ctx: ClaimContext, claims: list[Claim]) -> dict:
    rep, measures = ctx.rep, ctx.measures
    cases: dict = {}
    for case in CASES:
        none_itae = rep.results[(case, "none")].metrics.itae
        cases[case] = {}
        for (c, mode), result in rep.results.items():
            if c != case:
                continue
            hold = measures.steady[(c, mode)]
            cases[case][mode] = {
                **result.metrics.as_dict(),
                "coulomb_target": result.coulomb_target,
                "itae_improvement_over_none": none_itae / result.metrics.itae,
                "hold_reversals_per_s": hold.reversal_rate,
                "hold_slips_per_s": hold.slip_rate,
                "hold_error_peak_to_peak": hold.max_peak_to_peak,
                "reversal_overshoot_percent": measures.overshoot[(c, mode)],
            }
    refined = {
        f"{c}/{m}": {"dt": r.scenario.settings.dt, **r.metrics.as_dict()}
        for (c, m), r in rep.refined.items()
    }
    return _clean(
        {
            "settings": asdict(rep.settings),
            "units": {
                "itae": "rad·s²",
                "iae": "rad·s",
                "rms_error": "rad",
                "max_abs_error": "rad",
                "final_a_c_hat": "rad/s²",
                "coulomb_target": "rad/s²",
                "a_c_hat_settling_time": "s",
                "hold_error_peak_to_peak": "rad",
                "coulomb_level_least_squares": "rad/s²",
            },
            "cases": cases,
            "half_step": refined,
            "extra": {
                k: {
                    "scenario": r.scenario.name,
                    "dt": r.scenario.settings.dt,
                    **r.metrics.as_dict(),
                }
                for k, r in rep.extra.items()
            },  # fmt: skip
            "drift": _drift_json(ctx.drifts),
            "claims": [{**asdict(c), "evidence": c.evidence} for c in claims],
        }
    )


def write_outputs(
    rep: Reproduction, folder: str | Path, *, started: float | None = None
) -> list[Claim]:
    """Evaluate the claims and write figures, tables, metrics and the report into ``folder``.

    Parameters
    ----------
    rep : Reproduction
        The runs.
    folder : str or Path
        An existing folder (normally the staging folder of :func:`reproduce`).
    started : float, optional
        ``time.perf_counter()`` at the start of the reproduction, for the reported wall
        time; default: the simulations' time only.
    """
    folder = Path(folder)
    ctx = ClaimContext.of(rep)
    claims = evaluate_claims(ctx) + evaluate_beyond_claims(ctx)
    for case in CASES:
        results = [rep.results[(case, mode)] for mode in _FIG_MODES]
        modes = list(_FIG_MODES)
        for key, (c, mode) in _EXTRA_IN_FIGURES.items():
            if c == case and key in rep.extra:
                results.append(rep.extra[key])
                modes.append(mode)
        save_both(plot_case(results, modes, title=_TITLES[case]), folder / _FIGURES[case])
    save_both(_drift_figure(ctx), folder / "fig_drift")
    save_both(plot_designs(rep.designs), folder / "fig3")
    pairs = [(rep.results[(c, "adaptive")], rep.results[(c, "friedland-park")]) for c in CASES]
    save_both(plot_friedland_park(CASES, pairs), folder / "fig_friedland_park")
    tables = ReportTables(
        pid=pid_table(),
        metrics=metrics_table(rep),
        design=design_table(rep),
        friedland_park=friedland_park_table(rep),
        step_check=step_check_table(ctx),
    )
    write_csv(tables.design, folder / "design_table.csv")
    write_csv(tables.metrics, folder / "metrics.csv")
    write_csv(tables.pid, folder / "pid_table.csv")
    payload = _metrics_json(ctx, claims)
    write_text_atomic(
        folder / "metrics.json", json.dumps(payload, indent=2, allow_nan=False) + "\n"
    )
    wall = time.perf_counter() - started if started is not None else rep.simulation_seconds
    blocks = build_document(rep, claims, tables, wall_seconds=wall)
    write_text_atomic(folder / "report.md", render_markdown(blocks))
    title = "frictionlab: reproduction of the friction-observer paper, section 4"
    write_text_atomic(folder / "report.html", render_html(blocks, folder, title=title))
    return claims


def _dwell_histogram(run, drift: HoldDrift) -> tuple[np.ndarray, np.ndarray]:
    """The run's step-grid dwell record below :data:`CHATTER_DWELL_MAX`, or else a
    histogram of the hold dwell times of its trace (8 log bins per octave, as the record)."""
    record = getattr(run, "dwell", None)
    if record is not None:
        edges, counts = np.asarray(record.edges), np.asarray(record.counts)
        n = int(np.count_nonzero(edges[1:] <= CHATTER_DWELL_MAX))  # edges increase
        return edges[: n + 1], counts[:n]
    d = drift.dwells[drift.dwells > 0]
    lo = float(d.min()) if d.size else 1e-4
    edges = lo * 2.0 ** (np.arange(0, 8 * 10) / 8.0)
    return edges, np.histogram(d, bins=edges)[0].astype(float)


def _drift_figure(ctx: ClaimContext):
    """The drift figure of the LuGre adaptive runs (:func:`plot_drift`)."""
    rep, drifts = ctx.rep, ctx.drifts
    runs = [rep.results[(c, "adaptive")] for c in DRIFT_CASES]
    any_drift = drifts[DRIFT_CASES[0]]
    on_grid = all(getattr(r, "dwell", None) is not None for r in runs)
    return plot_drift(
        DRIFT_CASES,
        [_dwell_histogram(r, drifts[c]) for r, c in zip(runs, DRIFT_CASES, strict=True)],
        [float(np.nanmean(drifts[c].rate_measured)) for c in DRIFT_CASES],
        [(r.t, r["a_c_hat"], predicted_estimate(r, skip=STEADY_SKIP)) for r in runs],
        K=any_drift.K,
        L=any_drift.L,
        levels=[windowed_coulomb_level(r, skip=STEADY_SKIP) for r in runs]
        if all("friction" in r.series for r in runs)
        else None,
        source=(
            f"step grid, whole run, under {CHATTER_DWELL_MAX * 1e3:g} ms"
            if on_grid
            else "10 kHz trace"
        ),
    )


def reproduce(
    out: str | Path = "frictionlab-reproduction",
    *,
    dt: float | None = None,
    quick: bool = False,
    jobs: int | None = None,
    progress: bool = True,
) -> ReproductionSummary:
    """Regenerate every result of section 4 into the folder ``out``.

    Parameters
    ----------
    out : str or Path
        Output folder; replaced whole, and only when the reproduction succeeds.
    dt : float, optional
        RK4 step, s. Default 1e-6 (the paper's), with ``quick`` 5e-6.
    quick : bool
        The coarse pass (larger default step).
    jobs : int, optional
        Worker processes (default: one per core).
    progress : bool
        Progress bar on stderr (when it is a terminal).

    Returns
    -------
    ReproductionSummary

    Raises
    ------
    frictionlab.sim.batch.BatchError
        A run failed (for instance a step too large for the LuGre plant); ``out`` is
        left as it was.
    ValueError
        ``dt`` is not a finite number > 0; a claim cannot be decided on the runs
        (:mod:`frictionlab.report.claims`); ``out`` may not be replaced (the current
        folder or one above it). ``out`` is left as it was.
    OSError
        ``out`` is a file or a foreign non-empty folder, or writing failed.
    """
    started = time.perf_counter()
    settings = ReproductionSettings.make(dt=dt, quick=quick, jobs=jobs)
    with atomic_directory(out) as staging:
        rep = run_reproduction(settings, progress=progress)
        claims = write_outputs(rep, staging, started=started)
    return ReproductionSummary(
        out=Path(out).resolve(),
        settings=settings,
        claims=claims,
        simulation_seconds=rep.simulation_seconds,
        wall_seconds=time.perf_counter() - started,
    )
