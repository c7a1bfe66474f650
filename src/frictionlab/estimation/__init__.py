"""Friction identification on measured logs: derivatives of a position, least squares,
the streaming observers run offline, output-error fits of the catalogue models
(:func:`fit_output_error`), and the whole comparison (:func:`estimate_friction`); the
steady-state map from constant-velocity plateaus (:func:`estimate_map`); the
experiments to run on a new axis and the log a simulated axis gives on them."""

from frictionlab._lazy import imported_names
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

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
