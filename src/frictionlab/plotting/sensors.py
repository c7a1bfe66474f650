"""The sensor-effects figure: the estimate and the tracking error as each effect grows.

One column per effect (encoder counts, velocity noise, delay, delay with the predictor),
the Coulomb estimate ``a_c_hat`` above and the tracking error ``e`` below (on a symmetric
log scale, linear within 0.5 mrad), one line per level of the effect, from the weakest
(light) to the strongest (dark), beside the plant's ``Fc/J``. ``docs/sensor-effects.md``;
``examples/sensor_effects.py`` runs the sweep.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from frictionlab.errors import ParameterError
from frictionlab.plotting._style import angle_unit, axis_label, envelope, new_figure, save_formats

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["plot_sensor_effects"]


def plot_sensor_effects(
    groups: Sequence[tuple[str, Sequence[tuple[str, Any]]]],
    path: str | Path | None = None,
    *,
    title: str = "",
) -> Figure:
    """Draw each effect's runs: ``a_c_hat(t)`` (top) and ``e(t)`` (bottom) per column.

    Parameters
    ----------
    groups : sequence of (str, sequence of (str, SimulationResult or None))
        One column per effect: its title and its runs, each with its legend label,
        weakest first (the first is usually the ideal sensor); None for a run that
        diverged (a legend entry without a line, its label saying so).
    path : str or Path, optional
        Save as ``path`` with the suffix replaced by ``.png`` and ``.svg``.
    title : str
        The figure's title.

    Returns
    -------
    matplotlib.figure.Figure

    Raises
    ------
    ParameterError
        No group, or a group without runs.
    """
    if not groups or any(not runs for _, runs in groups):
        raise ParameterError("plot_sensor_effects: every group needs at least one run")
    from matplotlib import colormaps
    from matplotlib.ticker import FuncFormatter, NullFormatter

    cmap = colormaps["viridis"]
    errors = [np.asarray(r["e"]) for _, runs in groups for _, r in runs if r is not None]
    scale, unit = angle_unit(*errors)
    ncol = len(groups)
    fig = new_figure(3.3 * ncol, 7.0)
    axes = fig.subplots(2, ncol, sharex=True, squeeze=False)
    for col, (name, runs) in enumerate(groups):
        top, bottom = axes[0, col], axes[1, col]
        targets = [r.coulomb_target for _, r in runs if r is not None]
        if targets:
            top.axhline(targets[0], color="0.3", lw=0.8, ls="--", label="plant Fc/J")
        for i, (label, result) in enumerate(runs):
            colour = cmap(0.85 * (1.0 - i / max(1, len(runs) - 1)))
            if result is None:
                top.plot([], [], color=colour, lw=0.9, ls=":", label=label)
                continue
            t = np.asarray(result.t)
            z = len(runs) - i  # the weaker effects drawn over the stronger ones
            top.plot(*envelope(t, result["a_c_hat"]), color=colour, lw=0.9, label=label, zorder=z)
            tt, ee = envelope(t, np.asarray(result["e"]) * scale)
            bottom.plot(tt, ee, color=colour, lw=0.7, zorder=z)
        # Symmetric log: the hold's fraction of a mrad and a coarse encoder's limit cycle
        # of tens of mrad in one panel (linear within 0.5 mrad).
        bottom.set_yscale("symlog", linthresh=0.5e-3 * scale, linscale=0.5)
        low, high = bottom.get_ylim()
        decades = [10.0**k * 1e-3 * scale for k in range(4)]  # 1, 10, 100, 1000 mrad
        ticks = [-d for d in decades[::-1]] + [0.0] + decades
        bottom.set_yticks([v for v in ticks if low <= v <= high])
        bottom.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
        bottom.yaxis.set_minor_formatter(NullFormatter())
        top.set_title(name, fontsize=9)
        # Below the column, outside the axes: it covers no data (plotting/_style.py).
        handles, labels = top.get_legend_handles_labels()
        bottom.legend(
            handles, labels, fontsize=6.5, frameon=False, loc="upper center",
            bbox_to_anchor=(0.5, -0.22), ncol=1,
        )  # fmt: skip
        bottom.set_xlabel(axis_label("time t", "s"))
        if col == 0:
            top.set_ylabel(axis_label("estimate â_c", "rad/s²"))
            bottom.set_ylabel(axis_label("tracking error e, symmetric log", unit))
    if title:
        fig.suptitle(title, fontsize=10)
    if path is not None:
        save_formats(fig, Path(path).with_suffix(""))
    return fig
