"""Friction identification on measured logs: derivatives of a position, least squares,
the streaming observers run offline, output-error fits of the catalogue models
(:func:`fit_output_error`), the whole comparison (:func:`estimate_friction`), and
the steady-state map from constant-velocity plateaus (:func:`estimate_map`)."""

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
from frictionlab.estimation.map_result import MapFit, MapSelection, StaticMapFit
from frictionlab.estimation.map_runs import POSITION_CUTOFF, estimate_map
from frictionlab.estimation.oe_parameters import FITTABLE_MODELS
from frictionlab.estimation.offline import (
    OBSERVER_KEYS,
    OBSERVERS,
    ObserverGains,
    ObserverRun,
    default_gains,
    run_observer,
)
from frictionlab.estimation.output_error import ClosedLoop, OutputErrorFit, fit_output_error
from frictionlab.estimation.pipeline import Estimate, FrictionEstimate, estimate_friction
from frictionlab.estimation.plateaus import Plateau, PlateauSearch, find_plateaus
from frictionlab.estimation.static_map import STATIC_MAPS, STEADY_STATE_OF, fit_static_map

__all__ = [
    "DIFFERENTIATION_METHODS",
    "FITTABLE_MODELS",
    "FRICTION_TERMS",
    "OBSERVERS",
    "OBSERVER_KEYS",
    "POSITION_CUTOFF",
    "STATIC_MAPS",
    "STEADY_STATE_OF",
    "ClosedLoop",
    "Derivatives",
    "Estimate",
    "ExcitationWarning",
    "FrictionEstimate",
    "LeastSquaresResult",
    "MapFit",
    "MapSelection",
    "ObserverGains",
    "ObserverRun",
    "OutputErrorFit",
    "Plateau",
    "PlateauSearch",
    "StaticMapFit",
    "butterworth_cutoff",
    "default_gains",
    "differentiate",
    "estimate_friction",
    "estimate_map",
    "find_plateaus",
    "fit_output_error",
    "fit_static_map",
    "friction_regressor",
    "identify_least_squares",
    "run_observer",
    "savgol_cutoff",
    "savgol_window_for",
]
