"""Figures of a friction estimate on a measured log (matplotlib imported lazily).

* :func:`plot_estimates_over_time` — one panel per friction term: every observer's
  estimate against time, the least-squares value with its ±3σ band, and reference
  values when given;
* :func:`plot_friction_map` — friction force against velocity: the measured points
  ``u − J q''`` (a 2-D histogram above :data:`SCATTER_LIMIT` points), the identified
  model and each observer's model, its estimates averaged over the last 20 % of the log
  (``tail_fraction``);
* :func:`plot_output_error` — the measured velocity against the velocity simulated
  with each model fitted by output error (best first, with its fit and held-out
  errors), and the simulation error of each, the held-out part shaded.

Every drawn estimate or model line carries a ``gid`` (``estimate-<method>-<term>``,
``model-<method>``, ``reference-<term>``), which SVG output keeps as the element id, so
that a figure's content can be checked from its file; SVG text is kept as text.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from frictionlab.plotting._style import (
    PALETTE,
    axis_label,
    envelope,
    new_figure,
    outside_legend,
    save_formats,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.estimation.pipeline import FrictionEstimate

__all__ = [
    "SCATTER_LIMIT",
    "plot_estimates_over_time",
    "plot_friction_map",
    "plot_output_error",
    "save_estimate_figures",
]

SCATTER_LIMIT = 30_000
"""Above this many samples the measured points are drawn as a 2-D histogram."""
HISTOGRAM_POINTS = 1_000_000
"""The 2-D histogram counts every k-th sample, at most this many."""

_LABELS = {
    "least_squares": "least squares",
    "adaptive": "adaptive (paper)",
    "multi_parameter": "multi-parameter",
    "friedland_park": "Friedland–Park",
}
_COLOUR = {
    "adaptive": PALETTE[1],
    "multi_parameter": PALETTE[2],
    "friedland_park": PALETTE[3],
}
_TERM_NAMES = {
    "coulomb": "Coulomb level",
    "coulomb_positive": "Coulomb level, q' > 0",
    "coulomb_negative": "Coulomb level, q' < 0",
    "viscous": "viscous coefficient",
    "offset": "offset",
}


def _terms(result: FrictionEstimate) -> list[str]:
    seen: list[str] = []
    for terms in result.estimates.values():
        seen += [t for t in terms if t != "inertia" and t not in seen]
    from frictionlab.estimation import FRICTION_TERMS

    return sorted(seen, key=FRICTION_TERMS.index)


def plot_estimates_over_time(
    result: FrictionEstimate, *, reference: Mapping[str, float] | None = None
) -> Figure:
    """Each friction term's estimates against time (one panel per term).

    Parameters
    ----------
    result : FrictionEstimate
    reference : mapping, optional
        Term -> a reference value (e.g. a published identification), drawn dotted.
    """
    from frictionlab.estimation.offline import OBSERVER_KEYS

    terms = _terms(result)
    axis = result.log.axis
    fig = new_figure(8.0, 2.3 * len(terms) + 0.8)
    axes = fig.subplots(len(terms), 1, sharex=True, squeeze=False)
    t = result.log.t[:: result.stride]
    ls = result.least_squares
    tail = result.settings["observers"]["tail_fraction"]
    t_tail = result.log.t[int(round((1.0 - tail) * (result.log.n_samples - 1)))]
    for ax, term in zip(axes[:, 0], terms, strict=True):
        if result.observers:
            ax.axvspan(t_tail, t[-1], color=PALETTE[4], alpha=0.12, lw=0,
                       label=f"last {100 * tail:.0f} %: observers' mean, std")  # fmt: skip
        for name, run in result.observers.items():
            key = OBSERVER_KEYS[name]
            if term in run.series:
                (line,) = ax.plot(*envelope(t, run.series[term]), lw=1.0, color=_COLOUR[key],
                                  label=_LABELS[key])  # fmt: skip
                line.set_gid(f"estimate-{key}-{term}")
        if term in ls.values:
            value, std = ls.values[term], ls.std[term]
            (line,) = ax.plot(t[[0, -1]], [value, value], color="black", ls="--", lw=1.2,
                              label=f"least squares {value:.4g}")  # fmt: skip
            line.set_gid(f"estimate-least_squares-{term}")
            if np.isfinite(std):
                ax.axhspan(value - 3 * std, value + 3 * std, color="0.8", alpha=0.6, lw=0)
        if reference and term in reference:
            (line,) = ax.plot(t[[0, -1]], [reference[term]] * 2, color=PALETTE[0], ls=":",
                              lw=1.5, label=f"reference {reference[term]:.4g}")  # fmt: skip
            line.set_gid(f"reference-{term}")
        ax.set_ylabel(axis_label(_TERM_NAMES[term], axis.unit(term)))
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7, loc="best", ncol=2)
        _clip_to_estimates(ax, result, term)
    axes[-1, 0].set_xlabel(axis_label("time t", "s"))
    fig.suptitle(
        f"Friction estimates against time: {result.log.path.name}, {axis.kind} axis "
        f"(observers' J = {result.inertia:.5g} {axis.inertia})",
        fontsize=10,
    )
    return fig


def _clip_to_estimates(ax, result: FrictionEstimate, term: str) -> None:
    """Keep the observers' start-up transient from flattening the picture: y limits from
    the second half of each estimate and the least-squares value."""
    values = []
    for run in result.observers.values():
        if term in run.series:
            s = run.series[term]
            values.append(s[s.size // 2 :])
    if term in result.least_squares.values:
        values.append(np.array([result.least_squares.values[term]]))
    if not values:
        return
    stacked = np.concatenate(values)
    lo, hi = float(stacked.min()), float(stacked.max())
    pad = 0.25 * (hi - lo) + 0.05 * max(abs(lo), abs(hi), 1e-12)
    ax.set_ylim(lo - pad, hi + pad)


def plot_friction_map(result: FrictionEstimate) -> Figure:
    """Friction force against velocity: measured points, identified and observers' models."""
    from frictionlab.estimation.offline import OBSERVER_KEYS

    axis = result.log.axis
    used = result.window
    v = result.derivatives.velocity[used]
    measured = result.log.input[used] - result.inertia * result.derivatives.acceleration[used]
    fig = new_figure(7.5, 5.0)
    ax = fig.subplots()
    if v.size <= SCATTER_LIMIT:
        ax.plot(v, measured, ".", ms=1.5, color="0.55", alpha=0.5, rasterized=True,
                label=f"measured u − J q'' ({v.size} samples)")  # fmt: skip
    else:
        from matplotlib.colors import LogNorm

        # At most HISTOGRAM_POINTS evenly spaced samples: the density is the same and a
        # 10⁷-sample log costs a second, not ten.
        step = max(1, v.size // HISTOGRAM_POINTS)
        vs, ms = v[::step], measured[::step]
        lo, hi = np.percentile(ms, [0.1, 99.9])
        *_, image = ax.hist2d(vs, ms, bins=(300, 200), range=[[vs.min(), vs.max()], [lo, hi]],
                              cmap="Greys", norm=LogNorm(), rasterized=True)  # fmt: skip
        fig.colorbar(image, ax=ax, label="samples per bin")
        ax.plot(
            [], [], "s", color="0.5", label=f"measured u − J q'' ({v.size} samples, 2-D histogram)"
        )
    grid = np.concatenate([np.linspace(v.min(), 0.0, 400), np.linspace(0.0, v.max(), 400)])
    ls = result.least_squares
    (line,) = ax.plot(grid, ls.friction(grid), color="black", lw=2.0,
                      label="least squares: " + _model_text(ls.values, axis))  # fmt: skip
    line.set_gid("model-least_squares")
    tail = 100 * result.settings["observers"]["tail_fraction"]  # run.values: the tail means
    for name, run in result.observers.items():
        key = OBSERVER_KEYS[name]
        (line,) = ax.plot(
            grid,
            run.friction(grid),
            color=_COLOUR[key],
            lw=1.5,
            ls="--",
            label=f"{_LABELS[key]}, mean of the last {tail:.0f} %: "
            + _model_text(run.values, axis),
        )
        line.set_gid(f"model-{key}")
    ax.set_xlabel(axis_label("velocity q'", axis.velocity))
    ax.set_ylabel(axis_label(f"friction {axis.force_name}", axis.force))
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="upper left")
    ax.set_title(
        f"Friction against velocity: {result.log.path.name}, {axis.kind} axis", fontsize=10
    )
    return fig


def plot_output_error(result: FrictionEstimate) -> Figure:
    """Measured against simulated velocity for each output-error fit, and the errors.

    Top: the measured velocity (as the differentiator sees it) and each model's
    simulated velocity, ranked (best first) with its fit and validation errors in the
    legend; bottom: each model's simulation error. The held-out part is shaded; the
    gaps are the filter borders of the windows. A closed-loop (DIDIM) fit compares the
    force: the measured input against the simulated drive force.
    """
    axis = result.log.axis
    fits = result.output_error
    t = result.log.t
    fig = new_figure(8.0, 6.5 + 0.15 * len(fits))
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(3, 2))
    first = next(iter(fits.values()))
    start = first.settings["validation_windows"][0][0]
    closed = first.settings.get("loop") is not None  # DIDIM: the force is compared
    signal, unit = ("force (input)", axis.force) if closed else ("velocity", axis.velocity)
    for ax in (top, bottom):
        ax.axvspan(start, t[-1], color=PALETTE[4], alpha=0.12, lw=0)
    (line,) = top.plot(*envelope(t, first.velocity), color="0.35", lw=1.6, label="measured")
    line.set_gid("velocity-measured")
    colours = [c for i, c in enumerate(PALETTE) if i != 4] + ["#8C564B", "#7F7F7F"]
    for rank, (model, fit) in enumerate(fits.items()):
        colour = colours[rank % len(colours)]
        style = "--" if rank < len(colours) // 2 else ":"
        label = (f"{rank + 1}. {model}: fit {fit.fit_percent:.2f} %, "
                 f"validation {fit.validation_percent:.2f} %")  # fmt: skip
        (line,) = top.plot(*envelope(t, fit.simulated), color=colour, lw=1.0, ls=style,
                           label=label)  # fmt: skip
        line.set_gid(f"velocity-{model}")
        (line,) = bottom.plot(*envelope(t, fit.simulated - fit.velocity), color=colour,
                              lw=0.8, ls=style)  # fmt: skip
        line.set_gid(f"error-{model}")
    top.plot([], [], "s", color=PALETTE[4], alpha=0.3, label="held out (validation)")
    top.set_ylabel(axis_label(signal, unit))
    bottom.set_ylabel(axis_label("simulated − measured", unit))
    bottom.set_xlabel(axis_label("time", "s"))
    for ax in (top, bottom):
        ax.grid(alpha=0.3)
    handles, labels = top.get_legend_handles_labels()
    outside_legend(fig, handles, labels, ncol=2)
    fig.suptitle(
        f"Output error: {result.log.path.name}, the axis simulated "
        + ("inside the log's position loop" if closed else "with the log's input")
        + " (best first)",
        fontsize=10,
    )
    return fig


def _model_text(values: Mapping[str, float], axis) -> str:
    short = {"coulomb": "Fc", "coulomb_positive": "Fc+", "coulomb_negative": "Fc−",
             "viscous": "Fv", "offset": "off"}  # fmt: skip
    parts = [f"{short[t]} = {v:.4g}" for t, v in values.items() if t in short]
    return ", ".join(parts)


def save_estimate_figures(
    result: FrictionEstimate, folder: str | Path, *, reference: Mapping[str, float] | None = None
) -> list[Path]:
    """Write ``estimates_over_time`` and ``friction_vs_velocity`` (and ``output_error``
    when models were fitted) as PNG and SVG into ``folder`` (each file atomically); SVG
    keeps text as text and the lines' gids."""
    import matplotlib

    folder = Path(folder)
    written: list[Path] = []
    with matplotlib.rc_context({"svg.fonttype": "none"}):
        for name, fig in (
            ("estimates_over_time", plot_estimates_over_time(result, reference=reference)),
            ("friction_vs_velocity", plot_friction_map(result)),
        ):
            written += save_formats(fig, folder / name, ("png", "svg"))
        if result.output_error:
            written += save_formats(plot_output_error(result), folder / "output_error",
                                    ("png", "svg"))  # fmt: skip
    return written
