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

# The subpackages are namespaces (fl.analysis.periodic_decay_rate, fl.sim.hold_peak_to_peak,
# fl.estimation.estimate_friction, fl.io.save_result); the names below are what a user
# needs most, and everything else is one namespace down. Every name is imported on first use
# (frictionlab._lazy): ``import frictionlab`` loads none of numpy, pydantic, scipy, numba
# or matplotlib. frictionlab.report and frictionlab.plotting are not listed here.
from frictionlab._lazy import exported_names, lazy_exports

__version__ = "0.1.0"

#: Public name -> the module that defines it (a namespace maps to itself).
_EXPORTS = {
    "COMPENSATORS": "frictionlab.observers",
    "FRICTION_MODELS": "frictionlab.friction",
    "GRAHAM_LATHROP_STEP": "frictionlab.control",
    "ITAEPID": "frictionlab.control",
    "PAPER_REFERENCE": "frictionlab.sim",
    "PID": "frictionlab.control",
    "REGRESSOR_TERMS": "frictionlab.observers",
    "SCENARIOS": "frictionlab.sim",
    "AdaptiveObserver": "frictionlab.observers",
    "BatchError": "frictionlab.errors",
    "BatchRuns": "frictionlab.sim",
    "BlockCompositionError": "frictionlab.errors",
    "ColumnFileError": "frictionlab.errors",
    "LogError": "frictionlab.errors",
    "OutputFolderError": "frictionlab.errors",
    "OutputLockedError": "frictionlab.errors",
    "OutputNotAFolderError": "frictionlab.errors",
    "OutputNotOursError": "frictionlab.errors",
    "OutputPermissionError": "frictionlab.errors",
    "TranslationError": "frictionlab.errors",
    "ConvergenceReport": "frictionlab.sim",
    "Coulomb": "frictionlab.friction",
    "DesignSpecificationError": "frictionlab.errors",
    "FixedCompensation": "frictionlab.observers",
    "FrictionLabError": "frictionlab.errors",
    "FrictionLabWarning": "frictionlab.errors",
    "FriedlandPark": "frictionlab.observers",
    "LuGre": "frictionlab.friction",
    "Metrics": "frictionlab.sim",
    "NoCompensation": "frictionlab.observers",
    "ObserverDesign": "frictionlab.analysis",
    "ObserverState": "frictionlab.observers",
    "ObserverTrace": "frictionlab.observers",
    "ParameterError": "frictionlab.errors",
    "Plant": "frictionlab.plant",
    "Sampled": "frictionlab.sim",
    "Scenario": "frictionlab.sim",
    "Sensor": "frictionlab.sim",
    "SimulationError": "frictionlab.errors",
    "SimulationResult": "frictionlab.sim",
    "SimulationSettings": "frictionlab.sim",
    "Sine": "frictionlab.sim",
    "SquareWave": "frictionlab.sim",
    "Sweep": "frictionlab.sweep",
    "SweepError": "frictionlab.errors",
    "StabilityAnalysis": "frictionlab.analysis",
    "Step": "frictionlab.sim",
    "StreamingAdaptiveObserver": "frictionlab.observers",
    "StreamingFriedlandPark": "frictionlab.observers",
    "StreamingMultiParameterObserver": "frictionlab.observers",
    "StribeckViscous": "frictionlab.friction",
    "UnknownNameError": "frictionlab.errors",
    "VelocityLogError": "frictionlab.errors",
    "analyse_stability": "frictionlab.analysis",
    "check_convergence": "frictionlab.sim",
    "default_compensator": "frictionlab.sim",
    "design_from_damping": "frictionlab.analysis",
    "design_from_gains": "frictionlab.analysis",
    "design_from_specs": "frictionlab.analysis",
    "dwell_time_statistics": "frictionlab.analysis",
    "get_scenario": "frictionlab.sim",
    "itae_pid_gains": "frictionlab.control",
    "itae_polynomial": "frictionlab.control",
    "load_scenario": "frictionlab.io",
    "paper_scenario": "frictionlab.sim",
    "periodic_decay_rate": "frictionlab.analysis",
    "random_dwell_decay_rate": "frictionlab.analysis",
    "run_batch": "frictionlab.sim",
    "simulate": "frictionlab.sim",
    "simulate_many": "frictionlab.sim",
    "load_sweep": "frictionlab.sweep",
    "run_sweep": "frictionlab.sweep",
    "analysis": "frictionlab.analysis",
    "control": "frictionlab.control",
    "errors": "frictionlab.errors",
    "estimation": "frictionlab.estimation",
    "friction": "frictionlab.friction",
    "io": "frictionlab.io",
    "observers": "frictionlab.observers",
    "sim": "frictionlab.sim",
    "sweep": "frictionlab.sweep",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

# Derived from the table (constants, classes, functions, then the namespaces): a name is
# exported by its one line above.
__all__ = exported_names(__name__, _EXPORTS, also=["__version__"])
