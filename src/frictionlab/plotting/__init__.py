"""Figures, all of them: simulation results, the stability analysis, the paper's
reproduction. matplotlib is imported only when a figure is made (no pyplot at all).

The shared conventions (angle unit, min/max envelope, the modes' style and legend order,
saving as a set) live in :mod:`frictionlab.plotting._style`.
"""

from frictionlab._lazy import imported_names
from frictionlab.plotting._style import (
    MODE_ORDER,
    MODE_STYLE,
    angle_unit,
    envelope,
    save_figure,
    save_formats,
)
from frictionlab.plotting.analysis import (
    decay_rate_figure,
    plot_decay_rate_curve,
    plot_dwell_time_histogram,
    plot_exponential_bound_tradeoff,
)
from frictionlab.plotting.estimates import (
    plot_estimates_over_time,
    plot_friction_map,
    save_estimate_figures,
)
from frictionlab.plotting.friction import (
    force_velocity_figure,
    plot_friction_models,
    presliding_figure,
)
from frictionlab.plotting.report import plot_case, plot_designs, plot_friedland_park, save_both
from frictionlab.plotting.simulation import plot_comparison, plot_result
from frictionlab.plotting.static_map import plot_static_map, save_static_map_figure

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
