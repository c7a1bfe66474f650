"""Observer gain design and switching-system stability analysis (paper section 2)."""

from frictionlab._lazy import exported_names, lazy_exports

# Public name -> defining module, imported on first use (frictionlab._lazy): the
# design formulas do not load the decay-rate machinery and scipy.optimize with them.
_EXPORTS = {
    "DecayRateCurve": "frictionlab.analysis.curves",
    "DesignSpecificationError": "frictionlab.errors",
    "DwellDistribution": "frictionlab.analysis.decay",
    "DwellTimeStatistics": "frictionlab.analysis.dwell",
    "ErrorSimulation": "frictionlab.analysis.errorsim",
    "ObserverDesign": "frictionlab.analysis.design",
    "RandomDwellDecay": "frictionlab.analysis.decay",
    "ShiftedExponentialDwell": "frictionlab.analysis.decay",
    "StabilityAnalysis": "frictionlab.analysis.switching",
    "UniformDwell": "frictionlab.analysis.decay",
    "VelocityLogError": "frictionlab.analysis.velocity_log",
    "analyse_stability": "frictionlab.analysis.switching",
    "common_lyapunov_residual": "frictionlab.analysis.switching",
    "damping_from_overshoot": "frictionlab.analysis.design",
    "decay_rate_curve": "frictionlab.analysis.curves",
    "default_dwell_grid": "frictionlab.analysis.curves",
    "default_exponential_bound": "frictionlab.analysis.switching",
    "design_from_damping": "frictionlab.analysis.design",
    "design_from_gains": "frictionlab.analysis.design",
    "design_from_specs": "frictionlab.analysis.design",
    "dwell_time_bound": "frictionlab.analysis.switching",
    "dwell_time_decay_lower_bound": "frictionlab.analysis.decay",
    "dwell_time_statistics": "frictionlab.analysis.dwell",
    "error_system_eigenvalues": "frictionlab.analysis.switching",
    "error_system_matrices": "frictionlab.analysis.switching",
    "exact_settling_time": "frictionlab.analysis.design",
    "exponential_bound_constant": "frictionlab.analysis.switching",
    "exponential_bound_tradeoff": "frictionlab.analysis.switching",
    "fit_decay_rate": "frictionlab.analysis.errorsim",
    "injected_bound_constant": "frictionlab.analysis.decay",
    "injected_decay_bound": "frictionlab.analysis.decay",
    "injected_periodic_decay_rate": "frictionlab.analysis.decay",
    "injection_gains": "frictionlab.analysis.decay",
    "is_observable": "frictionlab.analysis.switching",
    "output_matrix": "frictionlab.analysis.switching",
    "paper_settling_time": "frictionlab.analysis.design",
    "periodic_decay_rate": "frictionlab.analysis.decay",
    "random_dwell_decay_rate": "frictionlab.analysis.decay",
    "read_velocity_log": "frictionlab.analysis.velocity_log",
    "second_order_overshoot": "frictionlab.analysis.design",
    "simulate_switching_error": "frictionlab.analysis.errorsim",
    "spectral_abscissa": "frictionlab.analysis.switching",
    "switching_instants": "frictionlab.analysis.dwell",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = exported_names(__name__, _EXPORTS)
