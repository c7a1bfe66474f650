"""Figures (matplotlib imported lazily, when a figure is made)."""

from frictionlab.plotting.figures import plot_comparison, plot_result, save_figure

__all__ = ["plot_comparison", "plot_result", "save_figure"]
