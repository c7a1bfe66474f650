"""Friction compensators: none, fixed model, the paper's adaptive observer, Friedland–Park."""

from frictionlab.observers.compensators import (
    COMPENSATORS,
    AdaptiveObserver,
    AnyCompensator,
    FixedCompensation,
    FriedlandPark,
    NoCompensation,
)

__all__ = [
    "COMPENSATORS",
    "AdaptiveObserver",
    "AnyCompensator",
    "FixedCompensation",
    "FriedlandPark",
    "NoCompensation",
]
