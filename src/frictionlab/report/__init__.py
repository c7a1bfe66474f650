"""Reproduction of the paper's section 4: runs, claims checked from the traces, report."""

from frictionlab._lazy import imported_names
from frictionlab.report.beyond import evaluate_beyond_claims
from frictionlab.report.claims import evaluate_claims
from frictionlab.report.context import ClaimContext, measure_traces
from frictionlab.report.drift import dwell_decay_rate, histogram_decay_rate, hold_drift
from frictionlab.report.framework import Claim, ClaimSpec, Row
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

# Every name the imports above bind (frictionlab._lazy.imported_names): listed once.
__all__ = imported_names(globals())
