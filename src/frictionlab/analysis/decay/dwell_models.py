"""Laws of the dwell time between sign changes of ``w`` (random switching).

A law is any object of the :class:`DwellDistribution` protocol: a ``mean`` (s) and a
``sample(rng, n)`` of ``n`` dwell times (s, ``> 0``). The Monte Carlo of
:func:`frictionlab.analysis.random_dwell_decay_rate` needs nothing else, so a new law
(a measured histogram, a gamma law) is a small class, not a change of the estimator.

References
----------
Paper, Remark 2.3 (the dwell time of ``w``'s sign changes).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from frictionlab.analysis._validate import check_range
from frictionlab.errors import ParameterError

__all__ = ["DwellDistribution", "ShiftedExponentialDwell", "UniformDwell"]


@runtime_checkable
class DwellDistribution(Protocol):
    """A law of dwell times, s: what the random-dwell Monte Carlo needs of it.

    Examples
    --------
    >>> from frictionlab.analysis import DwellDistribution, UniformDwell
    >>> isinstance(UniformDwell(1e-3, 3e-3), DwellDistribution)
    True
    """

    @property
    def mean(self) -> float:
        """Mean dwell time, s, ``> 0``."""
        ...

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` dwell times, s, each ``> 0``, shape (n,)."""
        ...


@dataclass(frozen=True)
class UniformDwell:
    """Dwell times drawn uniformly from ``[tau_min, tau_max]``, s."""

    tau_min: float
    tau_max: float

    def __post_init__(self) -> None:
        check_range("tau_min", self.tau_min)
        if not (math.isfinite(self.tau_max) and self.tau_max >= self.tau_min):
            raise ParameterError(f"tau_max must be finite and >= tau_min; got {self.tau_max!r}")

    @property
    def mean(self) -> float:
        """Mean dwell time, s."""
        return 0.5 * (self.tau_min + self.tau_max)

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` dwell times, s."""
        return rng.uniform(self.tau_min, self.tau_max, size=n)


@dataclass(frozen=True)
class ShiftedExponentialDwell:
    """Dwell times ``tau_min + Exp(mean_excess)``, s: a Poisson process with dead time."""

    tau_min: float
    mean_excess: float

    def __post_init__(self) -> None:
        check_range("tau_min", self.tau_min)
        check_range("mean_excess", self.mean_excess)

    @property
    def mean(self) -> float:
        """Mean dwell time, s."""
        return self.tau_min + self.mean_excess

    def sample(self, rng: np.random.Generator, n: int) -> NDArray[np.float64]:
        """``n`` dwell times, s."""
        return self.tau_min + rng.exponential(self.mean_excess, size=n)
