"""Closed-loop simulation: scenarios, the compiled RK4 engine, results, metrics."""

from frictionlab._lazy import exported_names, lazy_exports

# Public name -> defining module, imported on first use (frictionlab._lazy): importing
# frictionlab.sim.series or .scenario does not load numba and the kernel.
_EXPORTS = {
    "BatchError": "frictionlab.sim.batch",
    "run_batch": "frictionlab.sim.batch",
    "BatchRuns": "frictionlab.sim.many",
    "simulate_many": "frictionlab.sim.many",
    "ConvergenceReport": "frictionlab.sim.convergence",
    "check_convergence": "frictionlab.sim.convergence",
    "default_compensator": "frictionlab.sim.defaults",
    "SimulationError": "frictionlab.sim.engine",
    "simulate": "frictionlab.sim.engine",
    "hold_peak_to_peak": "frictionlab.sim.metrics",
    "percent_overshoot": "frictionlab.sim.metrics",
    "settling_time": "frictionlab.sim.metrics",
    "SCENARIOS": "frictionlab.sim.paper",
    "get_scenario": "frictionlab.sim.paper",
    "paper_scenario": "frictionlab.sim.paper",
    "Sampled": "frictionlab.sim.reference",
    "Sine": "frictionlab.sim.reference",
    "SquareWave": "frictionlab.sim.reference",
    "Step": "frictionlab.sim.reference",
    "SERIES": "frictionlab.sim.series",
    "UNITS": "frictionlab.sim.series",
    "DESCRIPTIONS": "frictionlab.sim.series",
    "Metrics": "frictionlab.sim.result",
    "SimulationResult": "frictionlab.sim.result",
    "PAPER_REFERENCE": "frictionlab.sim.scenario",
    "Scenario": "frictionlab.sim.scenario",
    "SimulationSettings": "frictionlab.sim.scenario",
    "Sensor": "frictionlab.sim.sensors",
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

__all__ = exported_names(__name__, _EXPORTS)
