"""Friction compensators (none, fixed model, the paper's adaptive observer, Friedland–Park)
and their discrete-time streaming forms, with the multi-parameter adaptive observer."""

from frictionlab.observers.compensators import (
    COMPENSATORS,
    AdaptiveObserver,
    AnyCompensator,
    FixedCompensation,
    FriedlandPark,
    NoCompensation,
)
from frictionlab.observers.streaming import (
    REGRESSOR_TERMS,
    ObserverState,
    ObserverTrace,
    StreamingAdaptiveObserver,
    StreamingFriedlandPark,
    StreamingMultiParameterObserver,
)

__all__ = [
    "COMPENSATORS",
    "REGRESSOR_TERMS",
    "AdaptiveObserver",
    "AnyCompensator",
    "FixedCompensation",
    "FriedlandPark",
    "NoCompensation",
    "ObserverState",
    "ObserverTrace",
    "StreamingAdaptiveObserver",
    "StreamingFriedlandPark",
    "StreamingMultiParameterObserver",
]
