"""Position references ``r(t)``, rad: square wave, step, sine, and a sampled signal.

Discontinuous references (square wave, step) are held constant over each integration
step and sampled at the step's midpoint, so a jump falls exactly on the step boundary
nearest its true time, and the result does not depend on floating-point rounding of
``n * dt``. Smooth references are evaluated at every Runge–Kutta stage.
"""

from __future__ import annotations

import math
from typing import Annotated, ClassVar, Literal, NamedTuple

import numpy as np
from numpy.typing import ArrayLike, NDArray
from pydantic import Field, field_validator, model_validator

from frictionlab._block import BlockKernel, block_function
from frictionlab._params import Params

__all__ = ["AnyReference", "Sampled", "Sine", "SquareWave", "Step"]

_EMPTY = np.zeros(1)
_INF = math.inf


class PeriodicParams(NamedTuple):
    """The numbers of a square wave."""

    amplitude: float  # rad
    frequency: float  # Hz
    offset: float  # rad


class StepParams(NamedTuple):
    """The numbers of a step."""

    amplitude: float  # rad
    offset: float  # rad
    time: float  # s


class SineParams(NamedTuple):
    """The numbers of a sine."""

    amplitude: float  # rad
    frequency: float  # Hz
    offset: float  # rad
    phase: float  # rad


@block_function
def square_value(p, a, t, t_mid):
    """Square wave, high on the first half period.

    The level is the one at the step midpoint ``t_mid``, so a jump falls on a step boundary.
    """
    phase = p.frequency * t_mid
    phase -= np.floor(phase)  # a float: math.floor gives an int64, which overflows
    if phase < 0.5:
        return p.offset + p.amplitude, 0.0
    return p.offset - p.amplitude, 0.0


@block_function
def square_next_jump(p, a, t):
    """The first half period boundary ``k / (2 f)`` after ``t``."""
    two_f = 2.0 * p.frequency
    k = np.floor(t * two_f) + 1.0
    jump = k / two_f
    if jump <= t:  # rounding of t * 2f
        jump = (k + 1.0) / two_f
    return jump


@block_function
def step_value(p, a, t, t_mid):
    """Step; the level at the step midpoint ``t_mid``."""
    if t_mid >= p.time:
        return p.offset + p.amplitude, 0.0
    return p.offset, 0.0


@block_function
def step_next_jump(p, a, t):
    """The step time if it is after ``t``."""
    if t < p.time:
        return p.time
    return _INF


@block_function
def sine_value(p, a, t, t_mid):
    """Sine at the stage time ``t`` (smooth: no ``next_jump`` role)."""
    om = 2.0 * math.pi * p.frequency
    arg = om * t + p.phase
    return p.offset + p.amplitude * math.sin(arg), p.amplitude * om * math.cos(arg)


@block_function
def sampled_value(p, a, t, t_mid):
    """Linear interpolation of ``a = (ts, rs)``, held outside the span."""
    ts = a[0]
    rs = a[1]
    n = ts.shape[0]
    if t <= ts[0]:
        return rs[0], 0.0
    if t >= ts[n - 1]:
        return rs[n - 1], 0.0
    i = np.searchsorted(ts, t, side="right") - 1
    slope = (rs[i + 1] - rs[i]) / (ts[i + 1] - ts[i])
    return rs[i] + slope * (t - ts[i]), slope


@block_function
def sampled_value_near_uniform(p, a, t, t_mid):
    """:func:`sampled_value` for samples close to uniform, without a branch.

    The interval is guessed from the mean spacing and corrected twice by comparisons
    (:func:`near_uniform_interval`), which :meth:`Sampled.kernel` has checked is exact for
    these samples; the value is held outside the span as in :func:`sampled_value`, to the
    bit. Branch-free because the inlined loop is: with an early ``return`` or a search
    inside it, a run driven by a 5,000-sample log took 720 ns per RK4 step against 250
    for one driven by a sine (the same LuGre axis, the same machine); this costs what the
    sine does.
    """
    ts = a[0]
    rs = a[1]
    n = ts.shape[0]
    tc = min(max(t, ts[0]), ts[n - 1])
    i = near_uniform_interval(ts, tc)
    slope = (rs[i + 1] - rs[i]) / (ts[i + 1] - ts[i])
    value = rs[i] + slope * (tc - ts[i])
    above = 1.0 * (t >= ts[n - 1])  # held at the last sample, exactly
    inside = (t > ts[0]) * (t < ts[n - 1])
    return value * (1.0 - above) + rs[n - 1] * above, slope * inside


@block_function
def near_uniform_interval(ts, t):
    """``searchsorted(ts, t, side="right") - 1`` in ``[0, n - 2]`` for ``ts[0] <= t <= ts[-1]``,
    where the guess from the mean spacing is within one interval of the answer."""
    n = ts.shape[0]
    i = int((t - ts[0]) / (ts[n - 1] - ts[0]) * (n - 1))
    i = min(max(i, 0), n - 2)
    i = min(max(i - (ts[i] > t) + (ts[i + 1] <= t), 0), n - 2)
    return min(max(i - (ts[i] > t) + (ts[i + 1] <= t), 0), n - 2)


def guess_is_near(ts: NDArray[np.float64]) -> bool:
    """Whether the mean-spacing guess of :func:`near_uniform_interval` is within one
    interval of the right one for every ``t`` in the span of ``ts`` (the guess is monotone
    in ``t``, so checking the samples themselves bounds it everywhere)."""
    n = ts.size
    if n < 3:
        return True
    guess = np.floor((ts - ts[0]) / (ts[-1] - ts[0]) * (n - 1))
    k = np.arange(n)
    # In [ts[k], ts[k+1]) the answer is k; the guess runs from guess[k] to guess[k+1].
    deviation = np.maximum(np.abs(guess[:-1] - k[:-1]), np.abs(guess[1:] - k[:-1]))
    return bool(deviation.max() <= 1)


@block_function
def sampled_next_jump(p, a, t):
    """The next sample time after ``t`` (the slope ``r'`` jumps there)."""
    ts = a[0]
    i = np.searchsorted(ts, t, side="right")
    if i >= ts.shape[0]:
        return _INF
    return ts[i]


class _Reference(Params):
    """Block members shared by the references (``docs/blocks.md``)."""

    kernel: ClassVar[BlockKernel]

    def block_params(self) -> tuple[float, ...]:
        """The numbers its compiled ``value`` reads: a NamedTuple read by name."""
        raise NotImplementedError

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        """Arrays its compiled functions read; none by default."""
        return ()


class SquareWave(_Reference):
    """Square wave ``offset ± amplitude``, starting high at ``t = 0``; zero mean by default.

    Parameters
    ----------
    amplitude : float
        Half the peak-to-peak swing, rad, ``amplitude >= 0``. Paper: 0.02.
    frequency : float
        Hz, ``frequency > 0``. Paper: 0.1 (jumps at 5 s, 10 s, 15 s).
    offset : float
        Mean value, rad.

    References
    ----------
    Paper section 4: the square-wave position reference of figures 2–5.
    """

    kind: Literal["square"] = "square"
    amplitude: float = Field(ge=0, description="amplitude, rad (>= 0)")
    frequency: float = Field(gt=0, description="frequency, Hz (> 0)")
    offset: float = Field(default=0.0, description="mean value, rad")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"value": "square_value", "next_jump": "square_next_jump"}
    )

    def block_params(self) -> PeriodicParams:
        return PeriodicParams(self.amplitude, self.frequency, self.offset)

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return _EMPTY, _EMPTY

    def __call__(self, t: ArrayLike) -> NDArray[np.float64]:
        """``r(t)``, rad (high on ``[k/f, k/f + 1/(2f))``).

        The phase is computed as the kernel computes it (``x - floor(x)``), so that the two
        agree to the bit wherever the step resolves the wave.
        """
        x = np.asarray(t, dtype=float) * self.frequency
        phase = x - np.floor(x)
        return np.where(phase < 0.5, self.offset + self.amplitude, self.offset - self.amplitude)


class Step(_Reference):
    """Step from ``offset`` to ``offset + amplitude`` at ``time``.

    Parameters
    ----------
    amplitude : float
        Step height, rad.
    time : float
        Step time, s, ``time >= 0``.
    offset : float
        Initial value, rad.

    References
    ----------
    Paper section 4 (the reference signals of the simulations).
    """

    kind: Literal["step"] = "step"
    amplitude: float = Field(description="step height, rad")
    time: float = Field(default=0.0, ge=0, description="step time, s (>= 0)")
    offset: float = Field(default=0.0, description="initial value, rad")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"value": "step_value", "next_jump": "step_next_jump"}
    )

    def block_params(self) -> StepParams:
        return StepParams(self.amplitude, self.offset, self.time)

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return _EMPTY, _EMPTY

    def __call__(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        return np.where(t >= self.time, self.offset + self.amplitude, self.offset)


class Sine(_Reference):
    """Sine ``offset + amplitude sin(2 pi frequency t + phase)``.

    Parameters
    ----------
    amplitude : float
        rad, ``amplitude >= 0``.
    frequency : float
        Hz, ``frequency > 0``.
    phase : float
        rad.
    offset : float
        rad.

    References
    ----------
    Paper section 4 (the reference signals of the simulations).
    """

    kind: Literal["sine"] = "sine"
    amplitude: float = Field(ge=0, description="amplitude, rad (>= 0)")
    frequency: float = Field(gt=0, description="frequency, Hz (> 0)")
    phase: float = Field(default=0.0, description="phase, rad")
    offset: float = Field(default=0.0, description="mean value, rad")

    kernel: ClassVar[BlockKernel] = BlockKernel(
        __name__, {"value": "sine_value"}
    )

    def block_params(self) -> SineParams:
        return SineParams(self.amplitude, self.frequency, self.offset, self.phase)

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return _EMPTY, _EMPTY

    def __call__(self, t: ArrayLike) -> NDArray[np.float64]:
        t = np.asarray(t, dtype=float)
        return self.offset + self.amplitude * np.sin(2 * np.pi * self.frequency * t + self.phase)


class Sampled(_Reference):
    """A user-supplied sampled reference, linearly interpolated, held outside its span.

    In a scenario file either the samples themselves (``t = [...]``, ``r = [...]``) or a
    file and its columns: ``file = "ref.csv"``, ``column = "r"`` and optionally
    ``time_column`` (default ``"t"``); a relative ``file`` is found beside the scenario
    file (:func:`frictionlab.io.read_sampled` reads it, as
    :func:`frictionlab.io.load_scenario` does for a scenario file).

    Parameters
    ----------
    t : list of float
        Sample times, s, strictly increasing, at least two.
    r : list of float
        Positions, rad, same length as ``t``.

    References
    ----------
    Paper section 4 (the reference signals of the simulations).
    """

    kind: Literal["sampled"] = "sampled"
    t: tuple[float, ...] = Field(description="sample times, s (strictly increasing)")
    r: tuple[float, ...] = Field(description="positions, rad")

    @field_validator("t")
    @classmethod
    def _increasing(cls, t: tuple[float, ...]) -> tuple[float, ...]:
        if len(t) < 2:
            raise ValueError("needs at least two samples")
        if np.any(np.diff(t) <= 0):
            raise ValueError("sample times must be strictly increasing")
        return t

    @model_validator(mode="after")
    def _same_length(self) -> Sampled:
        if len(self.t) != len(self.r):
            raise ValueError(f"t and r must have the same length ({len(self.t)} != {len(self.r)})")
        return self

    @classmethod
    def from_arrays(cls, t: ArrayLike, r: ArrayLike) -> Sampled:
        """Build from two 1-D arrays (s, rad)."""
        t_arr = np.asarray(t, dtype=float).ravel()
        r_arr = np.asarray(r, dtype=float).ravel()
        return cls(t=tuple(t_arr.tolist()), r=tuple(r_arr.tolist()))

    @property
    def kernel(self) -> BlockKernel:
        """The compiled functions: branch-free for samples close to uniform (a log)."""
        if guess_is_near(np.asarray(self.t, dtype=float)):
            return _SAMPLED_NEAR_UNIFORM
        return _SAMPLED

    def block_params(self) -> tuple[float, ...]:
        return (0.0,)

    def block_arrays(self) -> tuple[np.ndarray, ...]:
        ts, rs = self.samples()
        return (np.ascontiguousarray(ts), np.ascontiguousarray(rs))

    def samples(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        return np.asarray(self.t, dtype=float), np.asarray(self.r, dtype=float)

    def __call__(self, t: ArrayLike) -> NDArray[np.float64]:
        ts, rs = self.samples()
        return np.interp(np.asarray(t, dtype=float), ts, rs)


_SAMPLED = BlockKernel(__name__, {"value": "sampled_value", "next_jump": "sampled_next_jump"})
_SAMPLED_NEAR_UNIFORM = BlockKernel(
    __name__, {"value": "sampled_value_near_uniform", "next_jump": "sampled_next_jump"}
)

AnyReference = Annotated[SquareWave | Step | Sine | Sampled, Field(discriminator="kind")]
