"""Building blocks of the streaming observers: state snapshot, trace, settings, shared class.

Private: the public names are re-exported by :mod:`frictionlab.observers.streaming`.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, ClassVar

import numpy as np
from pydantic import Field, model_validator

from frictionlab._params import ParameterError, Params
from frictionlab.observers.regressor import terms_problem

K_TS_LIMIT = 2.0
"""Largest ``K·Ts``: beyond it the discrete pole of the ``e_w`` mode turns negative real."""
GAMMA_TS2_LIMIT = 4.0
"""Largest ``phi'Gamma phi·Ts²`` (``L·Ts²`` for the paper's observer): beyond it the
discrete error poles leave the right half of the unit disc (see the docs page)."""
OVERFLOW_REASON = (
    "at this speed the gain it sets overflows a float: no sample time or gain makes it "
    "stable; the sample is not a speed the axis can have"
)
"""The reason given for a speed whose gain is not even a finite number (``|w| = 1e308``)."""


@dataclass(frozen=True, eq=False)
class ObserverState:
    """Immutable snapshot of a streaming observer's state.

    Attributes
    ----------
    observer : str
        ``"multi-parameter"``, ``"adaptive"`` or ``"friedland-park"``.
    names : tuple of str
        Names of ``values``: ``w_prev``, ``u_prev`` (the previous sample, rad/s or m/s and
        N·m or N), ``started`` (0 before the first sample, else 1), then the observer's
        states: ``w_hat`` and ``theta_<term>`` (parameters divided by ``J``), or ``a_c_hat``.
    values : ndarray, shape (len(names),)
        The numbers, a read-only copy.

    References
    ----------
    ``docs/multi-parameter-observer.md`` (the state, its save and restore).
    """

    observer: str
    names: tuple[str, ...]
    values: np.ndarray

    def __post_init__(self) -> None:
        values = np.array(self.values, dtype=np.float64, copy=True)
        if values.shape != (len(self.names),) or not np.all(np.isfinite(values)):
            raise ParameterError(
                f"ObserverState.values: must be {len(self.names)} finite numbers, one per "
                f"name {list(self.names)} (got {self.values!r})"
            )
        values.flags.writeable = False
        object.__setattr__(self, "names", tuple(self.names))
        object.__setattr__(self, "values", values)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ObserverState):
            return NotImplemented
        return (
            self.observer == other.observer
            and self.names == other.names
            and np.array_equal(self.values, other.values)
        )

    __hash__ = None  # type: ignore[assignment]

    def to_dict(self) -> dict[str, Any]:
        """JSON-able dict; floats round-trip exactly through ``json`` (shortest repr)."""
        return {
            "observer": self.observer,
            "names": list(self.names),
            "values": [float(v) for v in self.values],
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> ObserverState:
        """Inverse of :meth:`to_dict`; a missing or unknown key is a ParameterError."""
        keys = {"observer", "names", "values"}
        if not isinstance(data, Mapping) or set(data) != keys:
            got = sorted(data) if isinstance(data, Mapping) else type(data).__name__
            raise ParameterError(
                f"ObserverState: needs exactly the keys {sorted(keys)} (got {got})"
            )
        values = data["values"]
        if not isinstance(values, Sequence) or any(
            isinstance(v, bool) or not isinstance(v, int | float) for v in values
        ):
            raise ParameterError(
                f"ObserverState.values: must be a list of numbers (got {values!r})"
            )
        names, observer = data["names"], data["observer"]
        if isinstance(names, str) or not isinstance(names, Sequence):
            raise ParameterError(f"ObserverState.names: must be a list of names (got {names!r})")
        if not isinstance(observer, str) or not all(isinstance(n, str) for n in names):
            raise ParameterError(
                f"ObserverState: observer and names must be strings (got {observer!r}, {names!r})"
            )
        return cls(observer, tuple(names), np.array(values, dtype=np.float64))


@dataclass(frozen=True)
class ObserverTrace:
    """Result of :meth:`run`: one value per sample.

    Attributes
    ----------
    F_hat : ndarray, shape (n,)
        Friction estimate at each sample, N·m or N.
    w_hat : ndarray, shape (n,) or None
        Velocity estimate, rad/s or m/s; None for Friedland–Park (it has none).
    parameters : mapping of str to ndarray, shape (n,)
        Each estimated term in force units: coulomb levels N·m or N, viscous N·m·s/rad or
        N·s/m, offset N·m or N.

    References
    ----------
    ``docs/multi-parameter-observer.md``; paper (2), (3), (12) for the adaptive observer.
    """

    F_hat: np.ndarray
    w_hat: np.ndarray | None
    parameters: Mapping[str, np.ndarray]


class MultiParameterSettings(Params):
    J: float = Field(gt=0, description="observer inertia, kg·m² or kg (> 0)")
    K: float = Field(gt=0, description="velocity-observer gain, 1/s (> 0)")
    gamma: tuple[float, ...] = Field(description="adaptation gains, one per term (> 0)")
    Ts: float = Field(gt=0, description="sample time, s (> 0)")
    terms: tuple[str, ...]
    theta0: tuple[float, ...] = Field(description="initial estimates, force units")
    w_hat0: float = Field(description="initial velocity estimate, rad/s or m/s")

    @model_validator(mode="after")
    def _check(self) -> MultiParameterSettings:
        problem = terms_problem(self.terms)
        if problem:
            raise ValueError(problem)
        terms = self.terms
        for name, values in (("gamma", self.gamma), ("theta0", self.theta0)):
            if len(values) != len(terms):
                raise ValueError(f"{name}: needs one value per term {terms!r} (got {values!r})")
        if any(g <= 0 for g in self.gamma):
            raise ValueError(f"gamma: every gain must be > 0 (got {self.gamma!r})")
        return self


class FriedlandParkSettings(Params):
    J: float = Field(gt=0, description="observer inertia, kg·m² or kg (> 0)")
    k: float = Field(gt=0, description="gain of g(w) = k|w|^mu (> 0)")
    mu: float = Field(ge=1, description="exponent of g(w) = k|w|^mu (>= 1)")
    Ts: float = Field(gt=0, description="sample time, s (> 0)")
    a_c_hat0: float = Field(description="initial estimate, rad/s² or m/s²")


def build_settings(
    cls: type[Params], owner: str, rename: Mapping[str, str] | None = None, **values: Any
) -> Any:
    """Build a settings object; its errors name the public class and its argument
    (``owner.field``; ``rename`` maps a settings field to the argument's name)."""
    try:
        return cls(**values)
    except ParameterError as exc:
        message = str(exc).replace(cls.__name__, owner)
        # A model validator's error reads "owner: field: why"; make it "owner.field: why".
        message = re.sub(rf"{owner}: (\w+): ", rf"{owner}.\1: ", message)
        for field, argument in (rename or {}).items():
            message = message.replace(f"{owner}.{field}", f"{owner}.{argument}")
        raise ParameterError(message) from None


def per_term(value: Any, n: int) -> tuple[Any, ...]:
    """A scalar repeated once per term, or a sequence (length checked by the settings)."""
    if isinstance(value, str | bytes) or not np.iterable(value):
        return (value,) * n
    return tuple(np.asarray(value, dtype=object).ravel().tolist())


class StreamingObserverBase:
    """Shared machinery: state array, step, run, save/restore (not public)."""

    observer: ClassVar[str]
    _state_names: tuple[str, ...]
    _state: np.ndarray
    _initial: np.ndarray
    _snapshot_index: np.ndarray
    _speed_limit: float

    def reset(self) -> None:
        """Back to the initial state (before the first sample)."""
        self._state = self._initial.copy()

    @property
    def state(self) -> ObserverState:
        """Snapshot of the state; assign one back to restore it exactly."""
        return ObserverState(self.observer, self._state_names, self._state[self._snapshot_index])

    @state.setter
    def state(self, value: ObserverState) -> None:
        if not isinstance(value, ObserverState):
            raise ParameterError(f"state: must be an ObserverState (got {type(value).__name__})")
        if value.observer != self.observer or value.names != self._state_names:
            raise ParameterError(
                f"state: belongs to a {value.observer} observer with {list(value.names)}; this "
                f"{self.observer} observer needs {list(self._state_names)}"
            )
        state = np.zeros_like(self._initial)
        state[self._snapshot_index] = value.values
        self._state = state

    @property
    def speed_limit(self) -> float:
        """Largest ``|w|`` a sample may have (rad/s or m/s) for the discretisation's limit;
        ``inf`` where the limit does not depend on the speed."""
        return self._speed_limit

    @staticmethod
    def _sample(w: Any, u: Any) -> tuple[float, float]:
        """``(w, u)`` as floats; a string or a boolean is refused, not converted."""
        if type(w) is float and type(u) is float:  # the usual case, kept cheap
            return w, u
        for name, value in (("w", w), ("u", u)):
            if isinstance(value, bool | np.bool_ | str | bytes) or not isinstance(
                value, int | float | np.integer | np.floating
            ):
                raise ParameterError(f"{name}: must be a number (got {value!r})")
        return float(w), float(u)

    def _check_sample(self, w: float, u: float, where: str) -> None:
        for name, value in (("w", w), ("u", u)):
            if not math.isfinite(value):
                raise ParameterError(f"{name}: must be finite{where} (got {value!r})")
        if abs(w) > self._speed_limit:
            raise ParameterError(
                f"w: |w| = {abs(w):.6g}{where} exceeds the speed limit {self._speed_limit:.6g} "
                f"of the discretisation: {self._speed_limit_reason(abs(w))}"
            )

    def _speed_limit_reason(self, speed: float) -> str:
        raise NotImplementedError

    def _arrays(self, w: Any, u: Any) -> tuple[np.ndarray, np.ndarray]:
        arrays = []
        for name, value in (("w", w), ("u", u)):
            a = np.asarray(value)
            if a.dtype.kind not in "iuf":  # no silent conversion of strings or booleans
                raise ParameterError(f"{name}: must be numbers (got an array of {a.dtype})")
            arrays.append(np.ascontiguousarray(a, dtype=np.float64))
        w, u = arrays
        if w.ndim != 1 or u.shape != w.shape:
            raise ParameterError(
                f"w, u: must be 1-D arrays of the same length (got shapes {w.shape}, {u.shape})"
            )
        return w, u

    def _refused(self, w: np.ndarray, u: np.ndarray, index: int) -> ParameterError:
        try:
            self._check_sample(float(w[index]), float(u[index]), f" at sample {index}")
        except ParameterError as exc:
            return exc
        raise AssertionError("the kernel refused a sample the Python check accepts")


def check_K(owner: str, K: float, Ts: float) -> None:
    if K * Ts > K_TS_LIMIT:
        raise ParameterError(
            f"{owner}.K: K·Ts = {K * Ts:.6g} exceeds {K_TS_LIMIT:g}, the limit of the "
            f"discretisation (the discrete pole of the velocity-error mode turns negative "
            f"real); use Ts <= {K_TS_LIMIT / K:.6g} s or K <= {K_TS_LIMIT / Ts:.6g}"
        )
