"""Friction identification on measured logs: derivatives of a position, least squares."""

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

__all__ = [
    "DIFFERENTIATION_METHODS",
    "FRICTION_TERMS",
    "Derivatives",
    "ExcitationWarning",
    "LeastSquaresResult",
    "differentiate",
    "friction_regressor",
    "identify_least_squares",
    "savgol_window_for",
]
