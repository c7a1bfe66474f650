"""Friction identification on measured logs: derivatives of a position, least squares,
the streaming observers run offline, and the whole comparison (:func:`estimate_friction`);
the experiments to run on a new axis and the log a simulated axis gives on them."""

from frictionlab.estimation.derivatives import (
    DIFFERENTIATION_METHODS,
    Derivatives,
    differentiate,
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
    "EXPERIMENTS",
    "FRICTION_TERMS",
    "OBSERVERS",
    "OBSERVER_KEYS",
    "Derivatives",
    "Estimate",
    "ExcitationWarning",
    "ExperimentDesign",
    "FrictionEstimate",
    "LeastSquaresResult",
    "MeasurementNoise",
    "ObserverGains",
    "ObserverRun",
    "Segment",
    "SimulatedExperiment",
    "axis_scenario",
    "breakaway_experiment",
    "constant_velocity_experiment",
    "default_gains",
    "differentiate",
    "estimate_friction",
    "friction_regressor",
    "identify_least_squares",
    "presliding_experiment",
    "run_observer",
    "savgol_window_for",
    "simulate_experiment",
]
