"""Friction identification on measured logs: derivatives of a position, least squares,
the streaming observers run offline, output-error fits of the catalogue models
(:func:`fit_output_error`), and the whole comparison (:func:`estimate_friction`); the
steady-state map from constant-velocity plateaus (:func:`estimate_map`); the
experiments to run on a new axis and the log a simulated axis gives on them."""

from frictionlab.estimation.derivatives import (
    DIFFERENTIATION_METHODS,
    Derivatives,
    butterworth_cutoff,
    differentiate,
    savgol_cutoff,
    savgol_window_for,
)
from frictionlab.estimation.experiment_data import (
    MeasurementNoise,
    SimulatedExperiment,
    axis_scenario,
    simulate_experiment,
)
from frictionlab.estimation.experiments import (
    EXPERIMENTS,
    ExperimentDesign,
    Segment,
    breakaway_experiment,
    constant_velocity_experiment,
    presliding_experiment,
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
    "EXPERIMENTS",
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
    "ExperimentDesign",
    "FrictionEstimate",
    "LeastSquaresResult",
    "MapFit",
    "MapSelection",
    "MeasurementNoise",
    "ObserverGains",
    "ObserverRun",
    "OutputErrorFit",
    "Plateau",
    "PlateauSearch",
    "Segment",
    "SimulatedExperiment",
    "StaticMapFit",
    "axis_scenario",
    "breakaway_experiment",
    "butterworth_cutoff",
    "constant_velocity_experiment",
    "default_gains",
    "differentiate",
    "estimate_friction",
    "estimate_map",
    "find_plateaus",
    "fit_output_error",
    "fit_static_map",
    "friction_regressor",
    "identify_least_squares",
    "presliding_experiment",
    "run_observer",
    "savgol_cutoff",
    "savgol_window_for",
    "simulate_experiment",
]
