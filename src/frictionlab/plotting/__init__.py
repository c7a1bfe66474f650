"""Figures (matplotlib imported lazily, when a figure is made)."""

from frictionlab.plotting.estimates import (
    plot_estimates_over_time,
    plot_friction_map,
    save_estimate_figures,
)
from frictionlab.plotting.figures import plot_comparison, plot_result, save_figure

__all__ = [
    "plot_comparison",
    "plot_estimates_over_time",
    "plot_friction_map",
    "plot_result",
    "save_estimate_figures",
    "save_figure",
]
