"""The figure of ``frictionlab estimate-map``: the plateau points and every fitted map.

Top: each plateau's force level against its velocity, with error bars of one spread
(``force_std``, ``velocity_std``), and every static model's fitted map; the selected one
is drawn thicker. Bottom: the residuals ``u − F(v)`` of each model at the points. The
velocity axis is symmetric-logarithmic (linear within the slowest plateau's speed), so
log-spaced plateaus in both directions are evenly spread. Each map line carries the
``gid`` ``map-<model>`` (kept as the element id in SVG).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from frictionlab.plotting._style import (
    PALETTE,
    axis_label,
    new_figure,
    outside_legend,
    save_formats,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.estimation.map_result import StaticMapFit

__all__ = ["plot_static_map", "save_static_map_figure"]

_DASHES = ("--", "-.", ":", (0, (5, 1, 1, 1)))


def _grid(v: np.ndarray) -> np.ndarray:
    """Velocities to draw the maps at: log-spaced per direction, through the points."""
    a = np.abs(v[v != 0])
    lo, hi = float(a.min()), float(a.max())
    side = np.geomspace(lo * 0.8, hi * 1.1, 200)
    parts = []
    if np.any(v < 0):
        parts.append(-side[::-1])
    if np.any(v > 0):
        parts.append(side)
    return np.concatenate(parts)


def plot_static_map(fit: StaticMapFit) -> Figure:
    """Points with error bars, every static model's map, and the residuals.

    Parameters
    ----------
    fit : StaticMapFit

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = new_figure(8.0, 6.0)
    top, bottom = fig.subplots(2, 1, sharex=True, height_ratios=(2.2, 1.0))
    v = np.array([p.velocity for p in fit.points])
    F = np.array([p.force for p in fit.points])
    axis = fit.axis
    top.errorbar(
        v, F, yerr=[p.force_std for p in fit.points], xerr=[p.velocity_std for p in fit.points],
        fmt="o", ms=4, color="black", ecolor="0.5", elinewidth=0.8, capsize=2,
        label=f"plateaus ({len(fit.points)})", zorder=5,
    )  # fmt: skip
    grid = _grid(v)
    static = [name for name, m in fit.models.items() if m.steady_state_of is None]
    for i, name in enumerate(static):
        model = fit.models[name]
        twins = [n for n, m in fit.models.items() if m.steady_state_of == name]
        label = name + (f" (= {', '.join(twins)})" if twins else "")
        selected = name == fit.selected
        label += f", BIC {model.bic:.1f}" + (" — selected" if selected else "")
        colour = PALETTE[i % len(PALETTE)]
        dashes = _DASHES[i % len(_DASHES)]
        curve = fit.evaluate(name, grid)
        for side in (grid < 0, grid > 0):  # no line through v = 0, where sgn jumps
            if side.any():
                (line,) = top.plot(
                    grid[side], curve[side], color=colour, lw=2.2 if selected else 1.2,
                    ls="-" if selected else dashes, label=label, zorder=4 if selected else 3,
                )  # fmt: skip
                line.set_gid(f"map-{name}")
                label = "_nolegend_"
        bottom.plot(
            v, F - model.predicted, "o" if selected else ".", color=colour, ms=5 if selected else 4,
            label=name,
        )  # fmt: skip
    linthresh = float(np.min(np.abs(v[v != 0])))
    decades = 10.0 ** np.arange(
        np.ceil(np.log10(linthresh)), np.floor(np.log10(np.max(np.abs(v)) * 1.1)) + 1
    )
    ticks = [0.0]
    if np.any(v < 0):
        ticks = [-d for d in decades[::-1]] + ticks
    if np.any(v > 0):
        ticks = ticks + list(decades)
    for ax in (top, bottom):
        ax.set_xscale("symlog", linthresh=linthresh, linscale=0.5)
        ax.set_xticks(ticks)
        ax.axvline(0.0, color="0.8", lw=0.6)
        ax.grid(True, which="major", alpha=0.3)
    bottom.axhline(0.0, color="0.4", lw=0.8)
    top.set_ylabel(axis_label(axis.force_name, axis.force))
    bottom.set_ylabel(axis_label("residual", axis.force))
    bottom.set_xlabel(
        axis_label(f"velocity, symmetric log, linear below {linthresh:.3g}", axis.velocity)
    )
    sel = fit.selection
    evidence = sel.evidence if sel.runner_up is None else (
        f"{sel.evidence}, ΔBIC {sel.delta_bic:.3g} to {sel.runner_up}"
    )  # fmt: skip
    top.set_title(f"steady-state friction map: {fit.selected} selected ({evidence})", fontsize=10)
    handles, labels = top.get_legend_handles_labels()
    outside_legend(fig, handles, labels, ncol=2)
    return fig


def save_static_map_figure(fit: StaticMapFit, folder: str | Path) -> list[Path]:
    """Save :func:`plot_static_map` as ``map.png`` and ``map.svg`` in ``folder``."""
    return save_formats(plot_static_map(fit), Path(folder) / "map")
