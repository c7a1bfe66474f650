"""Figures of the paper's reproduction (``frictionlab reproduce``): figures 2–5, the
Friedland–Park comparison and the drift of the estimate in the LuGre holds.

The traces are recorded at 10 kHz; every line is drawn as its min/max envelope
(:func:`frictionlab.plotting._style.envelope`), which keeps the chattering's extent
without aliasing it and bounds the points (and the SVG's size) whatever the rate. Angles
share one unit per figure (mrad for the paper's ±20 mrad), the modes their style and the
paper's legend order (:mod:`frictionlab.plotting._style`).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.plotting._style import (
    MODE_STYLE,
    angle_unit,
    envelope,
    mode_rank,
    new_figure,
    outside_legend,
    save_formats,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.analysis.design import ObserverDesign
    from frictionlab.sim.result import SimulationResult

__all__ = ["plot_case", "plot_designs", "plot_drift", "plot_friedland_park", "save_both"]


def save_both(fig: Figure, stem: str | Path) -> list[Path]:
    """Save ``fig`` as ``stem.png`` (200 dpi) and ``stem.svg``, as a set."""
    return save_formats(fig, stem, ("png", "svg"), dpi=200)


def _detail_limit(results: Sequence[SimulationResult], scale: float, skip: float = 1.0) -> float:
    """A y-range (in the figure's unit, ``scale`` per rad) that shows the hold behaviour:
    1.3 × the largest |e| in the holds, at least 0.05 mrad."""
    from frictionlab.report.traces import hold_windows

    largest = 0.0
    for res in results:
        t, e = np.asarray(res.t), np.asarray(res["e"])
        for a, b in hold_windows(t, res["r"], skip=skip):
            inside = (t >= a) & (t < b)
            largest = max(largest, float(np.abs(e[inside]).max()))
    return max(1.3 * largest, 5e-5) * scale


def plot_case(
    results: Sequence[SimulationResult],
    modes: Sequence[str],
    *,
    title: str,
) -> Figure:
    """A paper figure 2, 4 or 5: position (A), tracking error (B) and its detail (C).

    Parameters
    ----------
    results : sequence of SimulationResult
        The runs of one case, one per mode.
    modes : sequence of str
        Their modes (keys of :data:`frictionlab.plotting._style.MODE_STYLE`).
    title : str
        Figure title.
    """
    fig = new_figure(7.0, 8.0)
    axes = fig.subplots(3, 1, sharex=True)
    ax_pos, ax_err, ax_det = axes
    first = results[0]
    scale, unit = angle_unit(first["r"], *(r["theta"] for r in results))
    # The chattering fixed compensation is drawn first (underneath, thinner, lighter) and
    # left out of the detail panel's range, so that the other modes' hold behaviour stays
    # visible; the legend lists the modes in the paper's order whatever the drawing order.
    order = sorted(range(len(modes)), key=lambda i: (modes[i] != "fixed", mode_rank(modes[i])))
    calm = [results[i] for i in order if modes[i] != "fixed"] or list(results)
    limit = _detail_limit(calm, scale)
    handles = {}
    for i in order:
        res, mode = results[i], modes[i]
        colour, label, lw = MODE_STYLE[mode]
        under = mode == "fixed"
        kw = {
            "color": colour,
            "lw": lw,
            "alpha": 0.6 if under else 1.0,
            "zorder": 1 if under else 2,
        }
        t, theta = envelope(res.t, res["theta"])
        (handles[i],) = ax_pos.plot(t, theta * scale, label=label, **kw)
        te, ee = envelope(res.t, res["e"])
        ax_err.plot(te, ee * scale, **kw)
        if mode != "fixed" or len(calm) == len(results):
            ax_det.plot(te, ee * scale, color=colour, lw=lw)
    t, r = envelope(first.t, first["r"])
    (ref,) = ax_pos.plot(t, r * scale, color="k", lw=0.9, ls=(0, (4, 3)), zorder=3)
    ax_pos.set_ylabel(f"position θ ({unit})")
    ax_pos.set_title("A: square-wave position response", loc="left", fontsize=9)
    ax_err.set_ylabel(f"error e ({unit})")
    ax_err.set_title("B: tracking error e = r_f − θ", loc="left", fontsize=9)
    ax_det.set_ylim(-limit, limit)
    ax_det.set_ylabel(f"error e ({unit})")
    ax_det.set_title(
        "C: error in the holds, enlarged (spikes at the reversals clipped; fixed "
        "compensation left out, see B)",
        loc="left",
        fontsize=9,
    )
    ax_det.set_xlabel("time t (s)")
    for ax in axes:
        ax.grid(True, lw=0.4, alpha=0.5)
        ax.axhline(0.0, color="0.75", lw=0.5, zorder=0)
    ax_det.set_xlim(float(first.t[0]), float(first.t[-1]))
    fig.suptitle(title, fontsize=10)
    legend = sorted(handles, key=lambda i: mode_rank(modes[i]))
    outside_legend(
        fig,
        [handles[i] for i in legend] + [ref],
        [MODE_STYLE[modes[i]][1] for i in legend] + ["reference r"],
        ncol=4,
    )
    return fig


def _is_paper_design(design: ObserverDesign) -> bool:
    return abs(design.K - 72.0) < 1e-9 and abs(design.L - 1296.0) < 1e-9


#: Line styles of the designs at another ωn than the paper's: distinct hues (Okabe–Ito,
#: not on the ζ series' colour map) and dash patterns, so they read apart from the ζ series.
_OTHER_WN_STYLES = (
    ("#009E73", (0, (6, 2))),
    ("#0072B2", (0, (5, 1.5, 1, 1.5))),
    ("#56B4E9", (0, (2, 1.5))),
    ("#CC79A7", (0, (8, 2, 2, 2))),
)


def _design_styles(
    designs: Sequence[tuple[ObserverDesign, SimulationResult]],
) -> list[tuple[object, object, float]]:
    """(colour, line style, width) of each design of figure 3.

    The paper's design is black and thick. The others at the paper's ωn form a ζ series:
    solid lines along a sequential map (plasma, cut before its pale yellow end), dark to
    light with growing ζ. Designs at another ωn get the dashed styles of
    :data:`_OTHER_WN_STYLES`, in the order of ωn.
    """
    from matplotlib import colormaps

    cmap = colormaps["plasma"]
    paper_wn = next((d.wn for d, _ in designs if _is_paper_design(d)), designs[0][0].wn)
    series = sorted(
        (i for i, (d, _) in enumerate(designs) if d.wn == paper_wn and not _is_paper_design(d)),
        key=lambda i: designs[i][0].zeta,
    )
    others = sorted(
        (i for i, (d, _) in enumerate(designs) if d.wn != paper_wn),
        key=lambda i: designs[i][0].wn,
    )
    styles: list[tuple[object, object, float]] = [("k", "-", 1.8)] * len(designs)
    for rank, i in enumerate(series):
        styles[i] = (cmap(0.75 * rank / max(1, len(series) - 1)), "-", 1.1)
    for rank, i in enumerate(others):
        colour, dashes = _OTHER_WN_STYLES[rank % len(_OTHER_WN_STYLES)]
        styles[i] = (colour, dashes, 1.4)
    return styles


def plot_designs(
    designs: Sequence[tuple[ObserverDesign, SimulationResult]], *, t_max: float = 1.2
) -> Figure:
    """Figure 3: â_c(t) for each observer design against the true Fc/J.

    Parameters
    ----------
    designs : sequence of (ObserverDesign, SimulationResult)
    t_max : float
        Right end of the time axis, s.
    """
    fig = new_figure(7.0, 4.2)
    ax = fig.add_subplot()
    target = designs[0][1].coulomb_target
    for (design, res), (colour, dashes, lw) in zip(designs, _design_styles(designs), strict=True):
        paper = _is_paper_design(design)
        label = (
            f"ζ = {design.zeta:g}, ωn = {design.wn:g} rad/s (K = {design.K:g}, L = {design.L:g})"
        )
        if paper:
            label += ", paper"
        t, a = envelope(*_until(res.t, res["a_c_hat"], t_max))
        ax.plot(t, a, color=colour, lw=lw, ls=dashes, label=label)
    ax.axhline(target, color="0.3", lw=0.9, ls="--", label=f"true Fc/J = {target:.1f} rad/s²")
    ax.set_xlim(0.0, t_max)
    ax.set_xlabel("time t (s)")
    ax.set_ylabel("Coulomb coefficient estimate â_c (rad/s²)")
    ax.set_title(
        "Figure 3: â_c(t) for observer designs by (62)–(63), Coulomb plant, ωn(PID) = 62.8 rad/s",
        fontsize=9,
    )
    ax.grid(True, lw=0.4, alpha=0.5)
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
    return fig


def _until(t: ArrayLike, y: ArrayLike, t_max: float) -> tuple[NDArray, NDArray]:
    t, y = np.asarray(t), np.asarray(y)
    keep = t <= t_max
    return t[keep], y[keep]


def plot_friedland_park(
    cases: Sequence[str],
    runs: Sequence[tuple[SimulationResult, SimulationResult]],
    *,
    t_max: float = 20.0,
) -> Figure:
    """Adaptive observer against Friedland–Park: â_c(t) (top) and error e(t) (bottom).

    Parameters
    ----------
    cases : sequence of str
        Column titles.
    runs : sequence of (adaptive result, Friedland–Park result)
        One pair per case.
    t_max : float
        Right end of the time axis, s.
    """
    fig = new_figure(3.3 * len(cases), 5.6)
    axes = fig.subplots(2, len(cases), squeeze=False)
    scale, unit = angle_unit(*(res["r"] for pair in runs for res in pair))
    for j, (case, pair) in enumerate(zip(cases, runs, strict=True)):
        ax_a, ax_e = axes[0, j], axes[1, j]
        limit = _detail_limit(pair, scale, skip=1.0)
        for res, mode in zip(pair, ("adaptive", "friedland-park"), strict=True):
            colour, label, lw = MODE_STYLE[mode]
            t, a = envelope(*_until(res.t, res["a_c_hat"], t_max))
            ax_a.plot(t, a, color=colour, lw=lw, label=label)
            te, ee = envelope(*_until(res.t, res["e"], t_max))
            ax_e.plot(te, ee * scale, color=colour, lw=lw, label=label)
        ax_a.axhline(pair[0].coulomb_target, color="0.3", lw=0.9, ls="--", label="true Fc/J")
        ax_a.set_title(case, fontsize=9)
        ax_e.set_ylim(-limit, limit)
        ax_e.set_xlabel("time t (s)")
        for ax in (ax_a, ax_e):
            ax.set_xlim(0.0, t_max)
            ax.grid(True, lw=0.4, alpha=0.5)
    axes[0, 0].set_ylabel("â_c (rad/s²)")
    axes[1, 0].set_ylabel(f"error e ({unit}), holds detail")
    axes[0, 0].legend(loc="lower right", fontsize=8, framealpha=0.9)
    fig.suptitle(
        "Remark 2.6: adaptive observer (K = 72, L = 1296) against Friedland–Park (g = 36|w|)",
        fontsize=10,
    )
    return fig


def plot_drift(
    cases: Sequence[str],
    histograms: Sequence[tuple[ArrayLike, ArrayLike]],
    drift_rates: Sequence[float],
    traces: Sequence[tuple[ArrayLike, ArrayLike, ArrayLike]],
    *,
    K: float,
    L: float,
    source: str = "step grid",
    levels: Sequence[tuple[ArrayLike, ArrayLike]] | None = None,
) -> Figure:
    """The drift of â_c in the LuGre holds: dwell times against (13)'s decay-rate curve.

    Left: the histogram of the dwell times of sgn(w) (log-spaced bins) of each case, and
    on the right-hand axis the decay rate of the error system (13) under periodic
    switching with that dwell time (``frictionlab stability``'s curve) with the measured
    rate of the drift as a level. Right: â_c(t) as simulated and as (12) predicts it with
    ``e_w = w`` (``â_c(t_0) − L·TV(θ)`` per hold), and, where given, the least-squares
    Coulomb level of the plant's friction, ``⟨F sgn w⟩/J``, over stretches of each hold.
    One legend below both panels, clear of the data.

    Parameters
    ----------
    cases : sequence of str
        Case names, one per entry of the other sequences.
    histograms : sequence of (edges, counts)
        Dwell-time histogram of each case: bin edges (s, finite, > 0) and counts.
    drift_rates : sequence of float
        Measured mean rate of the drift, ln(â_start/â_end)/T, of each case, 1/s.
    traces : sequence of (t, measured, predicted)
        Time (s), simulated and predicted â_c (rad/s², NaN where not predicted).
    K, L : float
        The observer's gains, 1/s and 1/s².
    source : str
        Where the dwell times come from, for the axis label.
    levels : sequence of (t, level), optional
        Per case, times (s) and the friction's least-squares Coulomb level divided by
        ``J`` (rad/s², NaN to break the line).
    """
    from frictionlab.analysis.decay.periodic import periodic_decay_rate
    from frictionlab.plotting._style import PALETTE

    fig = new_figure(10.0, 4.8)
    ax_h, ax_a = fig.subplots(1, 2)
    # The axis spans the occupied bins, in whole decades.
    spans = [1e-4, 1e-2]
    for edges, counts in histograms:
        full = np.flatnonzero(np.asarray(counts) > 0)
        if full.size:
            spans += [float(edges[full[0]]), float(edges[full[-1] + 1])]
    lo = 10 ** np.floor(np.log10(min(spans)))
    hi = 10 ** np.ceil(np.log10(max(spans)))
    ax_r = ax_h.twinx()
    tau = np.geomspace(lo, hi, 200)
    ax_r.loglog(tau, periodic_decay_rate(K, L, tau), color="k", lw=1.2,
                label=f"decay rate of (13), K = {K:g}, L = {L:g}")  # fmt: skip
    for i, (case, (edges, counts), rate) in enumerate(
        zip(cases, histograms, drift_rates, strict=True)
    ):
        colour = PALETTE[i % len(PALETTE)]
        ax_h.stairs(np.asarray(counts, dtype=float), np.asarray(edges, dtype=float),
                    color=colour, alpha=0.45, fill=True, label=case)  # fmt: skip
        ax_r.axhline(rate, color=colour, ls="--", lw=1.0, label=f"drift rate of â_c, {case}")
    ax_h.set_xscale("log")
    ax_h.set_xlim(lo, hi)
    ax_h.set_xlabel(f"dwell time of sgn(w) in the holds (s)\n{source}")
    ax_h.set_ylabel("count")
    ax_r.set_ylabel("rate (1/s)")
    ax_h.set_title("A: dwell times against the decay-rate curve", loc="left", fontsize=9)
    handles = ax_h.get_legend_handles_labels()
    extra = ax_r.get_legend_handles_labels()
    legend_handles, legend_labels = handles[0] + extra[0], handles[1] + extra[1]
    for i, (case, (t, measured, predicted)) in enumerate(zip(cases, traces, strict=True)):
        colour = PALETTE[i % len(PALETTE)]
        tm, am = envelope(t, measured)
        ax_a.plot(tm, am, color=colour, lw=1.0, label=f"{case}, simulated")
        # Decimated, NaN (outside the holds) kept so that the line breaks between holds.
        ax_a.plot(np.asarray(t)[::50], np.asarray(predicted, dtype=float)[::50], color="k",
                  ls=(0, (2, 2)), lw=0.8, zorder=3,
                  label=f"{case}, â_c(t₀) − L·TV(θ)")  # fmt: skip
        if levels is not None:
            ax_a.plot(*levels[i], color=colour, ls="none", marker="o", ms=2.5, zorder=4,
                      label=f"{case}, friction ⟨F sgn w⟩/J")  # fmt: skip
    ax_a.set_xlabel("time t (s)")
    ax_a.set_ylabel("â_c (rad/s²)")
    ax_a.set_title("B: â_c simulated and predicted by (12) with e_w = w", loc="left", fontsize=9)
    more = ax_a.get_legend_handles_labels()
    # One legend below both panels (the house helper), clear of the histogram and traces.
    outside_legend(fig, legend_handles + more[0], legend_labels + more[1], ncol=3)
    for ax in (ax_h, ax_a):
        ax.grid(True, lw=0.4, alpha=0.5)
    fig.suptitle("The drift of â_c in the LuGre holds", fontsize=10)
    return fig
