"""frictionlab — friction estimation and compensation for motion control.

The adaptive Coulomb-friction observer of the paper in ``docs/paper-notes.md``, with
friction models (Coulomb, Stribeck, LuGre), ITAE PID design, compensators, a compiled
closed-loop RK4 engine, results and figures.

Examples
--------
>>> import frictionlab as fl
>>> scenario = fl.get_scenario("paper-coulomb-62.8-adaptive").with_settings(t_end=0.5, dt=1e-5)
>>> result = fl.simulate(scenario)
>>> round(result.metrics.final_a_c_hat / result.coulomb_target, 2)
1.0
"""

from frictionlab._params import ParameterError
from frictionlab.analysis import (
    DesignSpecificationError,
    ObserverDesign,
    StabilityAnalysis,
    analyse_stability,
    design_from_damping,
    design_from_gains,
    design_from_specs,
    dwell_time_statistics,
    periodic_decay_rate,
    random_dwell_decay_rate,
)
from frictionlab.control import GRAHAM_LATHROP_STEP, ITAEPID, PID, itae_pid_gains, itae_polynomial
from frictionlab.friction import FRICTION_MODELS, Coulomb, LuGre, StribeckViscous
from frictionlab.observers import (
    COMPENSATORS,
    REGRESSOR_TERMS,
    AdaptiveObserver,
    FixedCompensation,
    FriedlandPark,
    NoCompensation,
    ObserverState,
    ObserverTrace,
    StreamingAdaptiveObserver,
    StreamingFriedlandPark,
    StreamingMultiParameterObserver,
)
from frictionlab.plant import Plant
from frictionlab.sim import (
    PAPER_REFERENCE,
    SCENARIOS,
    BatchError,
    ConvergenceReport,
    Metrics,
    Sampled,
    Scenario,
    SimulationError,
    SimulationResult,
    SimulationSettings,
    Sine,
    SquareWave,
    Step,
    check_convergence,
    get_scenario,
    load_scenario,
    paper_scenario,
    run_batch,
    simulate,
)

__version__ = "0.1.0"

__all__ = [
    "COMPENSATORS",
    "FRICTION_MODELS",
    "GRAHAM_LATHROP_STEP",
    "ITAEPID",
    "PAPER_REFERENCE",
    "PID",
    "REGRESSOR_TERMS",
    "SCENARIOS",
    "AdaptiveObserver",
    "BatchError",
    "run_batch",
    "DesignSpecificationError",
    "ObserverDesign",
    "StabilityAnalysis",
    "analyse_stability",
    "design_from_damping",
    "design_from_gains",
    "design_from_specs",
    "dwell_time_statistics",
    "periodic_decay_rate",
    "random_dwell_decay_rate",
    "ConvergenceReport",
    "Coulomb",
    "FixedCompensation",
    "FriedlandPark",
    "LuGre",
    "Metrics",
    "NoCompensation",
    "ObserverState",
    "ObserverTrace",
    "ParameterError",
    "Plant",
    "Sampled",
    "Scenario",
    "SimulationError",
    "SimulationResult",
    "SimulationSettings",
    "Sine",
    "SquareWave",
    "Step",
    "StreamingAdaptiveObserver",
    "StreamingFriedlandPark",
    "StreamingMultiParameterObserver",
    "StribeckViscous",
    "__version__",
    "check_convergence",
    "get_scenario",
    "itae_pid_gains",
    "itae_polynomial",
    "load_scenario",
    "paper_scenario",
    "simulate",
]
