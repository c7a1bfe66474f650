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

Every error the package raises derives from :class:`FrictionLabError`
(:mod:`frictionlab.errors`).
"""

# The subpackages are namespaces: fl.analysis.periodic_decay_rate, fl.sim.kernel_inputs...
# The names below are what a user of the package needs most; everything else is one
# namespace down. frictionlab.report and frictionlab.plotting are not imported here
# (matplotlib and the reproduction stay out of ``import frictionlab``).
from frictionlab import analysis, control, errors, friction, io, observers, sim
from frictionlab.analysis import (
    ObserverDesign,
    StabilityAnalysis,
    VelocityLogError,
    analyse_stability,
    design_from_damping,
    design_from_gains,
    design_from_specs,
    dwell_time_statistics,
    periodic_decay_rate,
    random_dwell_decay_rate,
)
from frictionlab.control import GRAHAM_LATHROP_STEP, ITAEPID, PID, itae_pid_gains, itae_polynomial
from frictionlab.errors import (
    BatchError,
    DesignSpecificationError,
    FrictionLabError,
    ParameterError,
    SimulationError,
    UnknownNameError,
)
from frictionlab.friction import FRICTION_MODELS, Coulomb, LuGre, StribeckViscous
from frictionlab.observers import (
    COMPENSATORS,
    AdaptiveObserver,
    FixedCompensation,
    FriedlandPark,
    NoCompensation,
)
from frictionlab.plant import Plant
from frictionlab.sim import (
    PAPER_REFERENCE,
    SCENARIOS,
    ConvergenceReport,
    Metrics,
    Sampled,
    Scenario,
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

# Sorted (classes and constants first, as ruff's RUF022 sorts); the subpackages last.
__all__ = [
    "COMPENSATORS",
    "FRICTION_MODELS",
    "GRAHAM_LATHROP_STEP",
    "ITAEPID",
    "PAPER_REFERENCE",
    "PID",
    "SCENARIOS",
    "AdaptiveObserver",
    "BatchError",
    "ConvergenceReport",
    "Coulomb",
    "DesignSpecificationError",
    "FixedCompensation",
    "FrictionLabError",
    "FriedlandPark",
    "LuGre",
    "Metrics",
    "NoCompensation",
    "ObserverDesign",
    "ParameterError",
    "Plant",
    "Sampled",
    "Scenario",
    "SimulationError",
    "SimulationResult",
    "SimulationSettings",
    "Sine",
    "SquareWave",
    "StabilityAnalysis",
    "Step",
    "StribeckViscous",
    "UnknownNameError",
    "VelocityLogError",
    "__version__",
    "analyse_stability",
    "check_convergence",
    "design_from_damping",
    "design_from_gains",
    "design_from_specs",
    "dwell_time_statistics",
    "get_scenario",
    "itae_pid_gains",
    "itae_polynomial",
    "load_scenario",
    "paper_scenario",
    "periodic_decay_rate",
    "random_dwell_decay_rate",
    "run_batch",
    "simulate",
    # namespaces
    "analysis",
    "control",
    "errors",
    "friction",
    "io",
    "observers",
    "sim",
]
