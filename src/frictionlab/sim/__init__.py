"""Closed-loop simulation: scenarios, the compiled RK4 engine, results, metrics."""

from frictionlab.sim.batch import BatchError, run_batch
from frictionlab.sim.convergence import ConvergenceReport, check_convergence
from frictionlab.sim.engine import SimulationError, simulate
from frictionlab.sim.metrics import percent_overshoot, settling_time
from frictionlab.sim.paper import SCENARIOS, get_scenario, paper_scenario
from frictionlab.sim.reference import Sampled, Sine, SquareWave, Step
from frictionlab.sim.result import SERIES, UNITS, Metrics, SimulationResult
from frictionlab.sim.scenario import PAPER_REFERENCE, Scenario, SimulationSettings, load_scenario

__all__ = [
    "PAPER_REFERENCE",
    "SCENARIOS",
    "BatchError",
    "SERIES",
    "UNITS",
    "ConvergenceReport",
    "Metrics",
    "Sampled",
    "Scenario",
    "SimulationError",
    "SimulationResult",
    "SimulationSettings",
    "Sine",
    "SquareWave",
    "Step",
    "check_convergence",
    "get_scenario",
    "load_scenario",
    "paper_scenario",
    "run_batch",
    "percent_overshoot",
    "settling_time",
    "simulate",
]
