"""Reproduction of the paper's section 4: runs, claims checked from the traces, report."""

from frictionlab.report.claims import Claim, evaluate_claims, measure_traces
from frictionlab.report.reproduction import ReproductionSummary, reproduce, write_outputs
from frictionlab.report.runs import (
    CASES,
    FIG3_DESIGNS,
    MODES,
    QUICK_DT,
    Reproduction,
    ReproductionSettings,
    run_reproduction,
)
from frictionlab.report.traces import hold_stats, slip_events, velocity_reversals

__all__ = [
    "CASES",
    "FIG3_DESIGNS",
    "MODES",
    "QUICK_DT",
    "Claim",
    "Reproduction",
    "ReproductionSettings",
    "ReproductionSummary",
    "evaluate_claims",
    "hold_stats",
    "measure_traces",
    "reproduce",
    "run_reproduction",
    "slip_events",
    "velocity_reversals",
    "write_outputs",
]
