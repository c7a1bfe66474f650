"""Figures 2–5 and the Friedland–Park comparison. matplotlib is imported lazily.

The traces are recorded at 10 kHz; for plotting each line is reduced to the minimum and
maximum of short bins (:func:`envelope`), which keeps the chattering's envelope without
aliasing it and keeps the SVG files small.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.plotting import save_figure

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.analysis.design import ObserverDesign
    from frictionlab.sim.result import SimulationResult

__all__ = [
    "MODE_STYLE",
    "envelope",
    "plot_case",
    "plot_designs",
    "plot_friedland_park",
    "save_both",
]

#: Colour, label and line width of each compensation mode (colour-blind safe palette).
MODE_STYLE: dict[str, tuple[str, str, float]] = {
    "none": ("#0072B2", "no compensation", 1.0),
    "fixed": ("#D55E00", "fixed, misidentified", 0.8),
    "adaptive": ("#009E73", "adaptive observer", 1.2),
    "friedland-park": ("#CC79A7", "Friedland–Park", 1.1),
}


def _pyplot():
    import matplotlib

    matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def envelope(
    t: ArrayLike, y: ArrayLike, *, points_per_second: float = 500.0
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Min/max reduction of ``y(t)`` to about ``2 × points_per_second`` samples per second.

    Parameters
    ----------
    t, y : array_like, shape (n,)
        Uniformly sampled series (s, any unit).
    points_per_second : float
        Bins per second; each bin contributes its minimum and its maximum, in time order.

    Returns
    -------
    (t, y) : ndarrays
        The reduced series; the input itself when it is already coarser.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if t.size < 4:
        return t, y
    rate = (t.size - 1) / (t[-1] - t[0])
    size = int(rate // points_per_second)
    if size < 3:
        return t, y
    n = (t.size // size) * size
    tb, yb = t[:n].reshape(-1, size), y[:n].reshape(-1, size)
    i_min, i_max = yb.argmin(axis=1), yb.argmax(axis=1)
    first = np.minimum(i_min, i_max)
    second = np.maximum(i_min, i_max)
    rows = np.arange(tb.shape[0])
    t_out = np.column_stack([tb[rows, first], tb[rows, second]]).ravel()
    y_out = np.column_stack([yb[rows, first], yb[rows, second]]).ravel()
    return np.concatenate([t_out, t[n:]]), np.concatenate([y_out, y[n:]])


def save_both(fig: Figure, stem: str | Path) -> list[Path]:
    """Save ``fig`` as ``stem.png`` (200 dpi) and ``stem.svg``; close it."""
    stem = Path(stem)
    paths = [
        save_figure(fig, stem.with_suffix(".png"), dpi=200),
        save_figure(fig, stem.with_suffix(".svg")),
    ]
    _pyplot().close(fig)
    return paths


def _detail_limit(results: Sequence[SimulationResult], skip: float = 1.0) -> float:
    """A y-range (mrad) that shows the hold behaviour: 1.3 × the largest hold |e|."""
    from frictionlab.report.traces import hold_windows

    largest = 0.0
    for res in results:
        t, e = np.asarray(res.t), np.asarray(res["e"])
        for a, b in hold_windows(t, res["r"], skip=skip):
            inside = (t >= a) & (t < b)
            largest = max(largest, float(np.abs(e[inside]).max()))
    return max(1.3 * largest * 1e3, 0.05)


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
        Their modes (keys of :data:`MODE_STYLE`).
    title : str
        Figure title.
    """
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(7.0, 7.8), sharex=True)
    ax_pos, ax_err, ax_det = axes
    first = results[0]
    # The chattering fixed compensation is drawn first (underneath) and left out of the
    # detail panel's range, so that the other modes' hold behaviour stays visible.
    order = sorted(range(len(modes)), key=lambda i: modes[i] != "fixed")
    calm = [results[i] for i in order if modes[i] != "fixed"] or list(results)
    limit = _detail_limit(calm)
    for i in order:
        res, mode = results[i], modes[i]
        colour, label, lw = MODE_STYLE[mode]
        alpha = 0.55 if mode == "fixed" else 1.0
        ax_pos.plot(
            *_scaled(envelope(res.t, res["theta"])), color=colour, lw=lw, alpha=alpha, label=label
        )
        te, ee = _scaled(envelope(res.t, res["e"]))
        ax_err.plot(te, ee, color=colour, lw=lw, alpha=alpha)
        if mode != "fixed" or len(calm) == len(results):
            ax_det.plot(te, ee, color=colour, lw=lw)
    ax_pos.plot(first.t, first["r"] * 1e3, color="k", lw=0.9, ls=(0, (4, 3)), label="reference r")
    ax_pos.set_ylabel("position θ (mrad)")
    ax_pos.set_title("A: square-wave position response", loc="left", fontsize=9)
    ax_err.set_ylabel("error e (mrad)")
    ax_err.set_title("B: tracking error e = r_f − θ", loc="left", fontsize=9)
    ax_det.set_ylim(-limit, limit)
    ax_det.set_ylabel("error e (mrad)")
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
    handles, labels = ax_pos.get_legend_handles_labels()
    fig.tight_layout(rect=(0, 0, 1, 0.955))
    fig.legend(
        handles,
        labels,
        loc="upper center",
        ncol=4,
        fontsize=7.5,
        bbox_to_anchor=(0.5, 0.968),
        frameon=False,
    )
    return fig


def _scaled(pair: tuple[NDArray, NDArray]) -> tuple[NDArray, NDArray]:
    return pair[0], pair[1] * 1e3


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
    plt = _pyplot()
    cmap = plt.get_cmap("plasma")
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
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7.0, 4.2))
    target = designs[0][1].coulomb_target
    for (design, res), (colour, dashes, lw) in zip(designs, _design_styles(designs), strict=True):
        paper = _is_paper_design(design)
        label = (
            f"ζ = {design.zeta:g}, ωn = {design.wn:g} rad/s (K = {design.K:g}, L = {design.L:g})"
        )
        if paper:
            label += ", paper"
        t, a = np.asarray(res.t), np.asarray(res["a_c_hat"])
        keep = t <= t_max
        ax.plot(t[keep], a[keep], color=colour, lw=lw, ls=dashes, label=label)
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
    fig.tight_layout()
    return fig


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
    plt = _pyplot()
    fig, axes = plt.subplots(2, len(cases), figsize=(3.3 * len(cases), 5.4), squeeze=False)
    for j, (case, pair) in enumerate(zip(cases, runs, strict=True)):
        ax_a, ax_e = axes[0, j], axes[1, j]
        limit = _detail_limit(pair, skip=1.0)
        for res, mode in zip(pair, ("adaptive", "friedland-park"), strict=True):
            colour, label, lw = MODE_STYLE[mode]
            t, a = envelope(res.t, res["a_c_hat"])
            keep = t <= t_max
            ax_a.plot(t[keep], a[keep], color=colour, lw=lw, label=label)
            te, ee = _scaled(envelope(res.t, res["e"]))
            keep = te <= t_max
            ax_e.plot(te[keep], ee[keep], color=colour, lw=lw, label=label)
        ax_a.axhline(pair[0].coulomb_target, color="0.3", lw=0.9, ls="--", label="true Fc/J")
        ax_a.set_title(case, fontsize=9)
        ax_e.set_ylim(-limit, limit)
        ax_e.set_xlabel("time t (s)")
        for ax in (ax_a, ax_e):
            ax.set_xlim(0.0, t_max)
            ax.grid(True, lw=0.4, alpha=0.5)
    axes[0, 0].set_ylabel("â_c (rad/s²)")
    axes[1, 0].set_ylabel("error e (mrad), holds detail")
    axes[0, 0].legend(loc="lower right", fontsize=8, framealpha=0.9)
    fig.suptitle(
        "Remark 2.6: adaptive observer (K = 72, L = 1296) against Friedland–Park (g = 36|w|)",
        fontsize=10,
    )
    fig.tight_layout()
    return fig
