"""What output-error identification fits of each catalogue model: coordinates, start, bounds.

Each fitted quantity lives in an internal coordinate that keeps the model valid for every
value the optimiser tries and makes the steps comparable: the logarithm of a positive
parameter (a step of 0.01 is 1 % of it), the stiction excess ``Fs − Fc`` by its
logarithm (so ``Fs >= Fc`` always holds), the elasto-plastic breakaway deflection as a
logistic fraction of ``Fc/σ0``, and an offset linearly in units of the start's ``Fc``.

Start values (:func:`parameter_space`) come from the least-squares estimates (``J``,
``Fc``, ``Fv``, offset) and from typical contact values: a pre-sliding deflection
``Fc/σ0`` of :data:`PRESLIDING_DEFLECTION`, a bristle damping ratio of
:data:`BRISTLE_DAMPING_RATIO`, a stiction excess of :data:`STICTION_EXCESS` ``Fc``, a
Stribeck velocity of :data:`STRIBECK_FRACTION` of the log's largest speed. A given
start (a static map's parameters, :func:`start_at`) replaces some of these, clipped into
the same bounds.
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from frictionlab._params import ParameterError
from frictionlab.friction.models import FRICTION_MODELS, FrictionModel

__all__ = [
    "FITTABLE_MODELS",
    "PRESLIDING_DEFLECTION",
    "Coordinate",
    "ParameterSpace",
    "parameter_space",
]

PRESLIDING_DEFLECTION = 1e-5
"""Start of ``Fc/σ0``, rad or m: 10 µrad (the paper's LuGre: 0.285/3.5e4 = 8 µrad)."""
BRISTLE_DAMPING_RATIO = 0.02
"""Start of the bristle mode's damping ratio ``σ1 / (2 sqrt(σ0 J))`` (paper: 0.014)."""
STICTION_EXCESS = 0.2
"""Start of ``(Fs − Fc) / Fc``."""
STRIBECK_FRACTION = 0.02
"""Start of the Stribeck (or breakaway) velocity as a fraction of the largest ``|q'|``."""
KARNOPP_BAND_FRACTION = 1e-3
"""Karnopp's stick band ``dv`` (not fitted: a numerical width) as a fraction of max ``|q'|``."""

# Model -> the fields fitted, in order. Other fields keep their defaults (Dahl's
# alpha = 1, the initial states z0 = 0, Karnopp's band dv from KARNOPP_BAND_FRACTION).
_FITTED = {
    "coulomb": ("Fc", "Fv"),
    "stribeck": ("Fc", "Fs", "ws", "Fv"),
    "lugre": ("Fc", "Fs", "ws", "Fv", "sigma0", "sigma1"),
    "dahl": ("Fc", "sigma0", "Fv"),
    "elasto-plastic": ("Fc", "Fs", "ws", "Fv", "sigma0", "sigma1", "z_ba"),
    "tanh": ("Fc", "Fbrk", "w_brk", "Fv"),
    "karnopp": ("Fc", "Fs", "Fv"),
    "coulomb-stick": ("Fc", "Fs", "Fv"),
    "asymmetric": ("Fc_pos", "Fc_neg", "Fv", "F0"),
}
FITTABLE_MODELS = tuple(_FITTED)
"""Catalogue models ``--fit-model`` fits (``all`` is these, in this order)."""

_EXCESS_OF = {"Fs": "Fc", "Fbrk": "Fc"}
_VELOCITIES = ("ws", "w_brk")
_UNIT_KIND = {
    "Fc": "force", "Fs": "force", "Fbrk": "force", "Fc_pos": "force", "Fc_neg": "force",
    "F0": "force", "offset": "force", "Fv": "viscous", "ws": "velocity", "w_brk": "velocity",
    "sigma0": "stiffness", "sigma1": "viscous", "z_ba": "position", "inertia": "inertia",
}  # fmt: skip


@dataclass(frozen=True)
class Coordinate:
    """One fitted quantity: its name, how its internal coordinate maps to it, its start.

    ``kind`` is ``"log"`` (value ``exp(x)``), ``"excess"`` (``value = base + exp(x)``
    with ``base`` the fitted ``of``), ``"fraction"`` (``z_ba = Fc/σ0 · 1/(1 + e^−x)``)
    or ``"linear"`` (``value = scale · x``).
    """

    name: str
    kind: str
    start: float
    lower: float
    upper: float
    of: str = ""
    scale: float = 1.0


@dataclass(frozen=True)
class ParameterSpace:
    """The internal coordinates of one model's fit and the map back to parameters.

    Attributes
    ----------
    model : str
        Catalogue name.
    coordinates : tuple of Coordinate
        Fitted quantities: the model's fields, then ``offset`` and ``inertia`` where
        they are fitted.
    fixed : dict
        The model's fields that are not fitted, with their values.
    """

    model: str
    coordinates: tuple[Coordinate, ...]
    fixed: Mapping[str, float]

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(c.name for c in self.coordinates)

    @property
    def x0(self) -> np.ndarray:
        return np.array([c.start for c in self.coordinates])

    @property
    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return (np.array([c.lower for c in self.coordinates]),
                np.array([c.upper for c in self.coordinates]))  # fmt: skip

    def values(self, x: np.ndarray) -> dict[str, float]:
        """Physical values (SI) of the fitted quantities at internal point ``x``."""
        out: dict[str, float] = {}
        for c, xi in zip(self.coordinates, x, strict=True):
            if c.kind == "log":
                out[c.name] = math.exp(xi)
            elif c.kind == "linear":
                out[c.name] = float(c.scale * xi)
            elif c.kind == "excess":
                out[c.name] = out[c.of] + math.exp(xi)
            else:  # fraction of Fc/sigma0
                out[c.name] = out["Fc"] / out["sigma0"] / (1.0 + math.exp(-xi))
        return out

    def friction(self, values: Mapping[str, float]) -> FrictionModel:
        """The friction model with ``values`` (fitted) and the fixed fields."""
        fields = {k: v for k, v in values.items() if k not in ("offset", "inertia")}
        return FRICTION_MODELS.get(self.model)(**self.fixed, **fields)

    def jacobian(self, x: np.ndarray) -> np.ndarray:
        """``d values / d x`` at ``x`` (central differences of the closed-form map)."""
        p = len(x)
        G = np.empty((p, p))
        for j in range(p):
            h = 1e-6 * max(1.0, abs(x[j]))
            up, down = x.copy(), x.copy()
            up[j] += h
            down[j] -= h
            G[:, j] = (np.array(list(self.values(up).values()))
                       - np.array(list(self.values(down).values()))) / (2 * h)  # fmt: skip
        return G


def unit_of(name: str, axis) -> str:
    """The unit of a fitted quantity on ``axis`` (:class:`frictionlab.io.logs.Axis`)."""
    kind = _UNIT_KIND.get(name, "force")
    if kind == "force":
        return axis.force
    if kind == "viscous":
        return axis.viscous
    if kind == "velocity":
        return axis.velocity
    if kind == "position":
        return axis.position
    if kind == "inertia":
        return axis.inertia
    return f"{axis.force}/{axis.position}"


def _log(name: str, start: float, down: float, up: float) -> Coordinate:
    return Coordinate(name, "log", math.log(start), math.log(start / down), math.log(start * up))


def parameter_space(
    model: str,
    *,
    inertia: float,
    coulomb: float,
    viscous: float,
    offset: float | None,
    max_speed: float,
    fit_inertia: bool,
) -> ParameterSpace:
    """The coordinates, start and bounds of fitting ``model`` (see the module docstring).

    Parameters
    ----------
    model : str
        One of :data:`FITTABLE_MODELS`.
    inertia, coulomb, viscous : float
        Least-squares (or given) ``J``, ``Fc``, ``Fv``, SI units.
    offset : float or None
        Least-squares offset, fitted from there; ``None``: no offset term.
    max_speed : float
        Largest ``|q'|`` of the log, rad/s or m/s.
    fit_inertia : bool
        Fit ``J`` (from ``inertia``, within a factor 3) or hold it.

    Raises
    ------
    ParameterError
        A model that is not fitted by output error (the message lists those that are).
    """
    if model not in _FITTED:
        raise ParameterError(
            f"--fit-model: {model!r} is not fitted by output error; allowed: "
            f"{', '.join(FITTABLE_MODELS)} or all"
        )
    if not (math.isfinite(max_speed) and max_speed > 0):
        raise ParameterError("--fit-model: the log does not move (largest |q'| is 0)")
    Fc = coulomb if math.isfinite(coulomb) and coulomb > 0 else 1e-3
    Fv = max(viscous, 1e-3 * Fc / max_speed) if math.isfinite(viscous) else Fc / max_speed
    sigma0 = Fc / PRESLIDING_DEFLECTION
    w_s = STRIBECK_FRACTION * max_speed
    starts = {
        "Fc": _log("Fc", Fc, 20.0, 20.0),
        "Fc_pos": _log("Fc_pos", Fc, 20.0, 20.0),
        "Fc_neg": _log("Fc_neg", Fc, 20.0, 20.0),
        "Fv": _log("Fv", Fv, 1e3, 100.0),
        "ws": _log("ws", w_s, 100.0, 20.0),
        # tanh's slope Fbrk / w_brk at rest is a stiffness RK4 must resolve.
        "w_brk": _log("w_brk", w_s, 20.0, 20.0),
        # The stiffness may double only: the integration step is chosen for the upper
        # bound (frictionlab.estimation.output_error.integration_step), and a fit that
        # ends there is run again from its result.
        "sigma0": _log("sigma0", sigma0, 100.0, 2.0),
        "sigma1": _log(
            "sigma1", BRISTLE_DAMPING_RATIO * 2 * math.sqrt(sigma0 * inertia), 1e3, 10.0
        ),  # fmt: skip
        "F0": Coordinate("F0", "linear", (offset or 0.0) / Fc, -20.0, 20.0, scale=Fc),
    }
    coordinates = []
    for name in _FITTED[model]:
        if name in _EXCESS_OF:
            excess = STICTION_EXCESS * Fc
            coordinates.append(Coordinate(name, "excess", math.log(excess),
                                          math.log(excess * 1e-4), math.log(excess * 25),
                                          of=_EXCESS_OF[name]))  # fmt: skip
        elif name == "z_ba":
            coordinates.append(Coordinate(name, "fraction", 0.0, -6.0, 6.0))
        else:
            coordinates.append(starts[name])
    if offset is not None and model != "asymmetric":  # asymmetric's F0 is the offset
        coordinates.append(Coordinate("offset", "linear", offset / Fc, -20.0, 20.0, scale=Fc))
    if fit_inertia:
        coordinates.append(_log("inertia", inertia, 3.0, 3.0))
    fixed: dict[str, float] = {}
    if model == "karnopp":
        fixed["dv"] = KARNOPP_BAND_FRACTION * max_speed
    return ParameterSpace(model, tuple(coordinates), fixed)


def _internal(space: ParameterSpace, values: Mapping[str, float]) -> list[float]:
    """The internal point of ``values`` (every fitted quantity of ``space``)."""
    x = []
    for c in space.coordinates:
        v = values[c.name]
        if c.kind == "log":
            x.append(math.log(v))
        elif c.kind == "linear":
            x.append(v / c.scale)
        elif c.kind == "excess":
            x.append(math.log(max(v - values[c.of], 1e-300)))
        else:
            frac = min(max(v * values["sigma0"] / values["Fc"], 1e-12), 1.0 - 1e-12)
            x.append(math.log(frac / (1.0 - frac)))
    return x


def with_start(space: ParameterSpace, values: Mapping[str, float]) -> ParameterSpace:
    """``space`` re-centred on ``values`` (a fit that ended on a bound runs again)."""
    x = _internal(space, values)
    coordinates = tuple(
        Coordinate(
            c.name, c.kind, xi, xi + (c.lower - c.start), xi + (c.upper - c.start), c.of, c.scale
        )  # fmt: skip
        for c, xi in zip(space.coordinates, x, strict=True)
    )
    return ParameterSpace(space.model, coordinates, space.fixed)


def start_at(space: ParameterSpace, start: Mapping[str, float]) -> ParameterSpace:
    """``space`` with its start moved to ``start``, clipped into the bounds (kept).

    Parameters
    ----------
    space : ParameterSpace
        The fit's coordinates (their bounds from the least-squares start).
    start : mapping of str to float
        Some of ``space.names`` -> a start value, SI units; the others keep theirs.
        ``Fs`` below the start's ``Fc`` (an excess ``<= 0``) starts on its lower bound.

    Raises
    ------
    ParameterError
        A name the model does not fit (the message lists those it does), or a value
        that is not a finite number (positive where the coordinate is a logarithm).
    """
    names = space.names
    kinds = {c.name: c.kind for c in space.coordinates}
    for name, value in start.items():
        if name not in kinds:
            raise ParameterError(
                f"--oe-start: {name!r} is not fitted by {space.model!r}; it fits "
                f"{', '.join(names)}"
            )
        ok = isinstance(value, numbers.Real) and not isinstance(value, bool)
        if not ok or not math.isfinite(value) or (kinds[name] == "log" and value <= 0):
            need = " > 0" if kinds[name] == "log" else ""
            raise ParameterError(
                f"--oe-start: {name} must be a finite number{need}; got {value!r}"
            )
    values = {**space.values(space.x0), **{k: float(v) for k, v in start.items()}}
    x = _internal(space, values)
    coordinates = tuple(
        Coordinate(c.name, c.kind, min(max(xi, c.lower), c.upper), c.lower, c.upper, c.of,
                   c.scale)  # fmt: skip
        for c, xi in zip(space.coordinates, x, strict=True)
    )
    return ParameterSpace(space.model, coordinates, space.fixed)
