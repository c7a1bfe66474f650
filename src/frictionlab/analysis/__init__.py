"""Observer gain design and switching-system stability analysis (paper section 2)."""

from frictionlab._lazy import lazy_exports

# Public name -> defining module, imported on first use (frictionlab._lazy): the
# design formulas do not load the decay-rate machinery and scipy.optimize with them.
_EXPORTS = {
    "DesignSpecificationError": "frictionlab.analysis._validate",
    "DecayRateCurve": "frictionlab.analysis.curves",
    "decay_rate_curve": "frictionlab.analysis.curves",
    "default_dwell_grid": "frictionlab.analysis.curves",
    "RandomDwellDecay": "frictionlab.analysis.decay",
    "ShiftedExponentialDwell": "frictionlab.analysis.decay",
    "UniformDwell": "frictionlab.analysis.decay",
    "dwell_time_decay_lower_bound": "frictionlab.analysis.decay",
    "injected_bound_constant": "frictionlab.analysis.decay",
    "injected_decay_bound": "frictionlab.analysis.decay",
    "injected_periodic_decay_rate": "frictionlab.analysis.decay",
    "injection_gains": "frictionlab.analysis.decay",
    "periodic_decay_rate": "frictionlab.analysis.decay",
    "random_dwell_decay_rate": "frictionlab.analysis.decay",
    "ObserverDesign": "frictionlab.analysis.design",
    "damping_from_overshoot": "frictionlab.analysis.design",
    "design_from_damping": "frictionlab.analysis.design",
    "design_from_gains": "frictionlab.analysis.design",
    "design_from_specs": "frictionlab.analysis.design",
    "exact_settling_time": "frictionlab.analysis.design",
    "paper_settling_time": "frictionlab.analysis.design",
    "second_order_overshoot": "frictionlab.analysis.design",
    "DwellTimeStatistics": "frictionlab.analysis.dwell",
    "dwell_time_statistics": "frictionlab.analysis.dwell",
    "switching_instants": "frictionlab.analysis.dwell",
    "ErrorSimulation": "frictionlab.analysis.errorsim",
    "fit_decay_rate": "frictionlab.analysis.errorsim",
    "simulate_switching_error": "frictionlab.analysis.errorsim",
    "StabilityAnalysis": "frictionlab.analysis.switching",
    "analyse_stability": "frictionlab.analysis.switching",
    "common_lyapunov_residual": "frictionlab.analysis.switching",
    "default_exponential_bound": "frictionlab.analysis.switching",
    "dwell_time_bound": "frictionlab.analysis.switching",
    "error_system_eigenvalues": "frictionlab.analysis.switching",
    "error_system_matrices": "frictionlab.analysis.switching",
    "exponential_bound_constant": "frictionlab.analysis.switching",
    "exponential_bound_tradeoff": "frictionlab.analysis.switching",
    "is_observable": "frictionlab.analysis.switching",
    "lyapunov_matrix": "frictionlab.analysis.switching",
    "output_matrix": "frictionlab.analysis.switching",
    "spectral_abscissa": "frictionlab.analysis.switching",
    "VelocityLogError": "frictionlab.analysis.velocity_log",
    "read_velocity_log": "frictionlab.analysis.velocity_log",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = list(_EXPORTS)
