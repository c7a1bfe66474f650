"""Friction compensators (none, fixed model, the paper's adaptive observer, Friedland–Park,
the multi-parameter observer, the LuGre observer, a disturbance observer and a chatter-free
form of the paper's) and the discrete-time streaming observers.

The streaming observers are numba kernels; they are imported on first use
(:mod:`frictionlab._lazy`), so a scenario that names a compensator loads no compiler.
"""

from frictionlab._lazy import imported_names, lazy_exports
from frictionlab.observers.adaptive_smooth import SmoothAdaptiveObserver
from frictionlab.observers.compensators import (
    COMPENSATORS,
    AdaptiveObserver,
    FixedCompensation,
    FriedlandPark,
    NoCompensation,
)
from frictionlab.observers.dob import DisturbanceObserver
from frictionlab.observers.lugre_observer import LuGreObserver
from frictionlab.observers.multi_parameter import MultiParameterObserver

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

# The names the imports above bind and the lazy table (frictionlab._lazy): listed once.
__all__ = imported_names(globals(), lazy=_EXPORTS)
