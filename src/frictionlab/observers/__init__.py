"""Friction compensators (none, fixed model, the paper's adaptive observer, Friedland–Park)
and their discrete-time streaming forms, with the multi-parameter adaptive observer.

The streaming observers are numba kernels; they are imported on first use
(:mod:`frictionlab._lazy`), so a scenario that names a compensator loads no compiler.
"""

from frictionlab._lazy import lazy_exports
from frictionlab.observers.compensators import (
    COMPENSATORS,
    AdaptiveObserver,
    AnyCompensator,
    FixedCompensation,
    FriedlandPark,
    NoCompensation,
)

_STREAMING = "frictionlab.observers.streaming"
_EXPORTS = {
    name: _STREAMING
    for name in (
        "REGRESSOR_TERMS",
        "ObserverState",
        "ObserverTrace",
        "StreamingAdaptiveObserver",
        "StreamingFriedlandPark",
        "StreamingMultiParameterObserver",
    )
}

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS)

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
