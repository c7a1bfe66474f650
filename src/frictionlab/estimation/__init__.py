"""Friction identification on measured logs: derivatives of a position, least squares,
the streaming observers run offline, output-error fits of the catalogue models
(:func:`fit_output_error`), and the whole comparison (:func:`estimate_friction`)."""

from frictionlab.estimation.derivatives import (
    DIFFERENTIATION_METHODS,
    Derivatives,
    differentiate,
    savgol_window_for,
)
from frictionlab.estimation.least_squares import (
    FRICTION_TERMS,
    ExcitationWarning,
    LeastSquaresResult,
    friction_regressor,
    identify_least_squares,
)
from frictionlab.estimation.oe_parameters import FITTABLE_MODELS
from frictionlab.estimation.offline import (
    OBSERVER_KEYS,
    OBSERVERS,
    ObserverGains,
    ObserverRun,
    default_gains,
    run_observer,
)
from frictionlab.estimation.output_error import OutputErrorFit, fit_output_error
from frictionlab.estimation.pipeline import Estimate, FrictionEstimate, estimate_friction

__all__ = [
    "DIFFERENTIATION_METHODS",
    "FITTABLE_MODELS",
    "FRICTION_TERMS",
    "OBSERVERS",
    "OBSERVER_KEYS",
    "Derivatives",
    "Estimate",
    "ExcitationWarning",
    "FrictionEstimate",
    "LeastSquaresResult",
    "ObserverGains",
    "ObserverRun",
    "OutputErrorFit",
    "default_gains",
    "differentiate",
    "estimate_friction",
    "fit_output_error",
    "friction_regressor",
    "identify_least_squares",
    "run_observer",
    "savgol_window_for",
]
