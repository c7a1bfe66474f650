"""Friction identification on measured logs: derivatives of a position, least squares,
the streaming observers run offline, and the whole comparison (:func:`estimate_friction`)."""

from frictionlab.estimation.derivatives import (
    DIFFERENTIATION_METHODS,
    Derivatives,
    butterworth_cutoff,
    differentiate,
    savgol_cutoff,
    savgol_window_for,
)
from frictionlab.estimation.least_squares import (
    FRICTION_TERMS,
    ExcitationWarning,
    LeastSquaresResult,
    friction_regressor,
    identify_least_squares,
)
from frictionlab.estimation.offline import (
    OBSERVER_KEYS,
    OBSERVERS,
    ObserverGains,
    ObserverRun,
    default_gains,
    run_observer,
)
from frictionlab.estimation.pipeline import Estimate, FrictionEstimate, estimate_friction

__all__ = [
    "DIFFERENTIATION_METHODS",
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
    "butterworth_cutoff",
    "default_gains",
    "differentiate",
    "estimate_friction",
    "friction_regressor",
    "identify_least_squares",
    "run_observer",
    "savgol_cutoff",
    "savgol_window_for",
]
