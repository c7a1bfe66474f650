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

from frictionlab._lazy import lazy_exports

__version__ = "0.1.0"

# Public name -> the module that defines it, imported on first use (frictionlab._lazy):
# ``import frictionlab`` loads none of numpy, pydantic, scipy, numba or matplotlib.
_EXPORTS = {
    "ParameterError": "frictionlab._params",
    "DesignSpecificationError": "frictionlab.analysis",
    "ObserverDesign": "frictionlab.analysis",
    "StabilityAnalysis": "frictionlab.analysis",
    "analyse_stability": "frictionlab.analysis",
    "design_from_damping": "frictionlab.analysis",
    "design_from_gains": "frictionlab.analysis",
    "design_from_specs": "frictionlab.analysis",
    "dwell_time_statistics": "frictionlab.analysis",
    "periodic_decay_rate": "frictionlab.analysis",
    "random_dwell_decay_rate": "frictionlab.analysis",
    "GRAHAM_LATHROP_STEP": "frictionlab.control",
    "ITAEPID": "frictionlab.control",
    "PID": "frictionlab.control",
    "itae_pid_gains": "frictionlab.control",
    "itae_polynomial": "frictionlab.control",
    "FRICTION_MODELS": "frictionlab.friction",
    "Coulomb": "frictionlab.friction",
    "LuGre": "frictionlab.friction",
    "StribeckViscous": "frictionlab.friction",
    "COMPENSATORS": "frictionlab.observers",
    "AdaptiveObserver": "frictionlab.observers",
    "FixedCompensation": "frictionlab.observers",
    "FriedlandPark": "frictionlab.observers",
    "NoCompensation": "frictionlab.observers",
    "REGRESSOR_TERMS": "frictionlab.observers",
    "ObserverState": "frictionlab.observers",
    "ObserverTrace": "frictionlab.observers",
    "StreamingAdaptiveObserver": "frictionlab.observers",
    "StreamingFriedlandPark": "frictionlab.observers",
    "StreamingMultiParameterObserver": "frictionlab.observers",
    "Plant": "frictionlab.plant",
    "PAPER_REFERENCE": "frictionlab.sim",
    "SCENARIOS": "frictionlab.sim",
    "BatchError": "frictionlab.sim",
    "ConvergenceReport": "frictionlab.sim",
    "Metrics": "frictionlab.sim",
    "Sampled": "frictionlab.sim",
    "Scenario": "frictionlab.sim",
    "SimulationError": "frictionlab.sim",
    "SimulationResult": "frictionlab.sim",
    "SimulationSettings": "frictionlab.sim",
    "Sine": "frictionlab.sim",
    "SquareWave": "frictionlab.sim",
    "Step": "frictionlab.sim",
    "check_convergence": "frictionlab.sim",
    "get_scenario": "frictionlab.sim",
    "load_scenario": "frictionlab.sim",
    "paper_scenario": "frictionlab.sim",
    "run_batch": "frictionlab.sim",
    "simulate": "frictionlab.sim",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = [*_EXPORTS, "__version__"]
