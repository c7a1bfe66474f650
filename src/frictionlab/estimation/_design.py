"""The data of an experiment design and the checks its values share
(:mod:`frictionlab.estimation.experiments` builds the designs)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ParameterError

__all__ = [
    "AXES",
    "DRIVES",
    "MAX_SAMPLES",
    "ExperimentDesign",
    "Profile",
    "Segment",
    "check_axis",
    "check_drive",
    "check_size",
    "common_checks",
    "positive",
    "whole_number",
]

MAX_SAMPLES = 20_000_000
"""Most samples of one design (the trace limit of a simulation)."""


@dataclass(frozen=True)
class Segment:
    """One stretch of an experiment to measure.

    Attributes
    ----------
    kind : str
        ``"plateau"`` (constant velocity), ``"sine"`` (pre-sliding) or ``"ramp"``
        (breakaway).
    start : float
        When the segment's motion begins, s: a plateau's speed is reached, a sine or a
        ramp starts.
    settled : float
        The end of the settle time, s: the measurement window is ``[settled, end]``.
    end : float
        End of the segment, s.
    velocity : float
        A plateau's commanded velocity, a ramp's rate, or a sine's peak velocity,
        rad/s or m/s, signed; for a torque drive the ramp's or sine's peak torque,
        N·m or N, signed.
    """

    kind: str
    start: float
    settled: float
    end: float
    velocity: float

    def as_dict(self) -> dict[str, Any]:
        """The segment as plain numbers (``experiment.json``)."""
        return {
            "kind": self.kind,
            "start": self.start,
            "settled": self.settled,
            "end": self.end,
            "velocity": self.velocity,
        }


DRIVES = ("position", "torque")
"""How a design drives the axis: its position loop tracks a position reference, or the
torque (force) is applied open loop."""


@dataclass(frozen=True, eq=False)
class ExperimentDesign:
    """A reference for the axis (a position for its loop, or a torque), and what to measure.

    Attributes
    ----------
    kind : str
        One of :data:`EXPERIMENTS`.
    t : ndarray, shape (n,)
        Sample times, s, uniform at ``sample_rate``, from 0.
    position : ndarray, shape (n,) or None
        The position reference ``r(t)``, rad or m (``drive="position"``).
    velocity : ndarray, shape (n,) or None
        Its derivative ``r'(t)``, rad/s or m/s (``drive="position"``).
    segments : tuple of Segment
        The stretches to measure, in time order.
    axis : str
        ``"rotary"`` or ``"linear"``.
    sample_rate : float
        Hz.
    parameters : dict
        The values the design was made with, defaults filled in (SI).
    drive : {"position", "torque"}
        The axis's position loop tracks ``position``, or ``torque`` is applied open loop.
    torque : ndarray, shape (n,) or None
        The torque (force) to apply, N·m or N (``drive="torque"``).
    """

    kind: str
    t: NDArray[np.float64]
    position: NDArray[np.float64] | None
    velocity: NDArray[np.float64] | None
    segments: tuple[Segment, ...]
    axis: str
    sample_rate: float
    parameters: dict[str, Any] = field(default_factory=dict)
    drive: str = "position"
    torque: NDArray[np.float64] | None = None

    @property
    def duration(self) -> float:
        """The experiment's length, s."""
        return float(self.t[-1])

    @property
    def travel(self) -> tuple[float, float] | None:
        """The lowest and highest reference position, rad or m (None for a torque drive)."""
        if self.position is None:
            return None
        return float(self.position.min()), float(self.position.max())

    def reference(self):
        """The design as a ``sampled`` reference (:class:`~frictionlab.sim.reference.
        Sampled`): positions for the position loop, or torques for an open loop."""
        from frictionlab.sim.reference import Sampled

        values = self.position if self.drive == "position" else self.torque
        return Sampled.from_arrays(self.t, values)

    def columns(self) -> dict[str, NDArray[np.float64]]:
        """The reference file's columns: ``t, position, velocity`` or ``t, torque``."""
        if self.drive == "position":
            return {"t": self.t, "position": self.position, "velocity": self.velocity}
        return {"t": self.t, "torque": self.torque}

    def summary(self) -> dict[str, Any]:
        """The design in plain numbers: kind, drive, axis, rate, duration, travel,
        parameters, segments (``experiment.json``)."""
        travel = self.travel
        return {
            "kind": self.kind,
            "drive": self.drive,
            "axis": self.axis,
            "sample_rate": self.sample_rate,
            "duration": self.duration,
            "samples": int(self.t.size),
            "travel": None if travel is None else list(travel),
            "parameters": dict(self.parameters),
            "segments": [s.as_dict() for s in self.segments],
        }


def positive(name: str, value: float, *, upper: float | None = None) -> float:
    """``value`` as a float in ``(0, upper]``, else a ParameterError naming ``name``."""
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ParameterError(f"{name} must be a number > 0; got {value!r}") from None
    if not (math.isfinite(x) and x > 0):
        bound = "" if upper is None else f" and <= {upper:g}"
        raise ParameterError(f"{name} must be a finite number > 0{bound}; got {value!r}")
    if upper is not None and x > upper:
        raise ParameterError(f"{name} must be <= {upper:g}; got {value!r}")
    return x


def whole_number(name: str, value: int, low: int, high: int) -> int:
    if (
        isinstance(value, bool)
        or not isinstance(value, int | np.integer)
        or not (low <= value <= high)
    ):
        raise ParameterError(f"{name} must be a whole number in [{low}, {high}]; got {value!r}")
    return int(value)


AXES = ("rotary", "linear")


def check_drive(drive: str) -> str:
    if drive not in DRIVES:
        raise ParameterError(f"drive must be one of {', '.join(DRIVES)}; got {drive!r}")
    return drive


def check_axis(axis: str) -> str:
    if axis not in AXES:
        raise ParameterError(f"axis must be one of {', '.join(AXES)}; got {axis!r}")
    return axis


def common_checks(
    J: float, Fc: float, wn: float, sample_rate: float, settle: float | None, settle_wn: float
):
    """``J``, ``Fc``, ``wn``, ``sample_rate`` and ``settle`` checked (ParameterError naming
    the one out of range); ``settle`` defaults to ``settle_wn / wn``."""
    J = positive("J", J)
    Fc = positive("Fc", Fc)
    wn = positive("wn", wn)
    sample_rate = positive("sample_rate", sample_rate, upper=1e6)
    if sample_rate < 1.0:
        raise ParameterError(f"sample_rate must be in [1, 1e6] Hz; got {sample_rate!r}")
    # The ITAE loop's integral gain J wn³ (72) sizes the settle times and the sine.
    Ki = J * wn**3 if wn < 1e100 else math.inf
    if not (math.isfinite(Ki) and Ki > 0 and math.isfinite(Fc / Ki)):
        raise ParameterError(
            f"wn = {wn!r} rad/s with J = {J!r}: the loop's integral gain J wn^3 = {Ki!r} "
            "is out of range (not a finite number > 0); check J and wn"
        )
    settle = settle_wn / wn if settle is None else positive("settle", settle)
    return J, Fc, wn, sample_rate, settle


class Profile:
    """A velocity profile built piece by piece: constant-acceleration ramps and holds.

    The position is the exact integral (piecewise quadratic); both are evaluated on the
    sample grid at the end.
    """

    def __init__(self) -> None:
        self.knots_t = [0.0]
        self.knots_v = [0.0]

    @property
    def now(self) -> float:
        return self.knots_t[-1]

    @property
    def speed(self) -> float:
        return self.knots_v[-1]

    def ramp_to(self, v: float, acceleration: float) -> None:
        duration = abs(v - self.speed) / acceleration
        if duration > 0:
            self.knots_t.append(self.now + duration)
            self.knots_v.append(v)

    def hold(self, duration: float) -> None:
        self.knots_t.append(self.now + duration)
        self.knots_v.append(self.speed)

    def sample(self, sample_rate: float) -> tuple[NDArray, NDArray, NDArray]:
        n = math.ceil(self.now * sample_rate - 1e-9) + 1
        t = np.arange(n) / sample_rate
        kt = np.asarray(self.knots_t)
        kv = np.asarray(self.knots_v)
        v = np.interp(t, kt, kv)
        # Exact position: the integral of the piecewise-linear velocity up to each knot,
        # then the partial trapezoid inside the knot interval.
        knot_pos = np.concatenate([[0.0], np.cumsum(np.diff(kt) * (kv[1:] + kv[:-1]) / 2)])
        i = np.clip(np.searchsorted(kt, t, side="right") - 1, 0, kt.size - 1)
        r = knot_pos[i] + (t - kt[i]) * (kv[i] + v) / 2
        # The sums of +v and -v legs leave rounding (1e-17 rad) where the axis is back at 0.
        r[np.abs(r) < 1e-12 * max(1.0, float(np.max(np.abs(r))))] = 0.0
        return t, r, v


def check_size(duration: float, sample_rate: float) -> None:
    if duration * sample_rate > MAX_SAMPLES:
        raise ParameterError(
            f"the experiment lasts {duration:.4g} s, {duration * sample_rate:.3g} samples at "
            f"{sample_rate:g} Hz; at most {MAX_SAMPLES:.0e} (a shorter experiment: fewer "
            "levels or cycles, shorter holds or ramps; or a lower sample_rate)"
        )
