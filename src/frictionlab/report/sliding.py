"""Whether the plant slides in the LuGre holds: half-cycle measures of the bristle state
and the least-squares Coulomb level of the friction.

The drift of â_c in the LuGre holds (:mod:`frictionlab.report.drift`) is a bias of (12)
under the relay's limit cycle; these measures say what the plant does in that cycle, from
the trace: how far it travels each half cycle of ``w`` against the bristle length
``h(w)/σ0``, how long its bristle state is near the sliding deflection
``z_ss(w) = h(w)/σ0`` in the direction of motion (:data:`BRISTLE_NEAR`), how long its
friction has the sign of ``w``, and the Coulomb level that fits the friction best,
``⟨F sgn w⟩/⟨sgn² w⟩``, to set beside ``â_c``.

References
----------
Paper eqs. (12), (74)–(76); issue 20, item 1.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from frictionlab.errors import ParameterError
from frictionlab.report.traces import hold_windows
from frictionlab.sim.result import SimulationResult

__all__ = [
    "BRISTLE_NEAR",
    "coulomb_level",
    "half_cycle_measures",
    "plant_series",
    "windowed_coulomb_level",
]

#: The bristle state counts as *near its sliding deflection* where
#: ``z·sgn(w) >= BRISTLE_NEAR · h(w)/σ0``. From a reversal, with ``h`` constant, (74) gives
#: ``z = z_ss (1 − 2 exp(−s σ0/h))`` after a travel ``s``: 0.9 is reached after
#: ``ln 20 ≈ 3`` bristle lengths, and above it the bristle force ``σ0 z`` is within 10 %
#: of the sliding level ``h(w)``, the friction the static map (77) up to ``σ1 z'`` and
#: ``Fv w``: the plant slides and its friction switches with ``sgn(w)``.
BRISTLE_NEAR = 0.9


def coulomb_level(friction: NDArray[np.float64], sign: NDArray[np.float64]) -> float:
    """The least-squares ``c`` of ``friction ≈ c·sign``: ``Σ F sgn / Σ sgn²``, N·m (NaN at rest)."""
    n = float(np.sum(sign * sign))
    return float(np.sum(friction * sign)) / n if n > 0 else math.nan


def half_cycle_measures(theta, sign, z, z_ss, friction) -> dict[str, float]:
    """The half-cycle measures of one hold; NaN with fewer than two sign changes of ``w``.

    Parameters
    ----------
    theta, sign, z, z_ss, friction : ndarray, shape (n,)
        Position (rad), ``sgn(w)``, bristle state and ``h(w)/σ0`` (rad) and friction
        (N·m) over the hold; ``friction`` may be ``z`` itself where the trace has no
        friction (its sign is then the bristle force's).

    Returns
    -------
    dict
        ``bristle_fraction`` (time of the complete half cycles with
        ``z·sgn(w) >= BRISTLE_NEAR·z_ss``), ``bristle_fraction_median`` (the median over
        the half cycles), ``friction_sign_fraction``, ``travel_per_half_cycle`` (rad) and
        ``bristle_length`` (mean ``z_ss``, rad); see
        :class:`frictionlab.report.drift.HoldDrift`.
    """
    changes = np.flatnonzero(sign[1:] != sign[:-1]) + 1  # first sample of each new sign
    keys = ("bristle_fraction", "bristle_fraction_median", "friction_sign_fraction",
            "travel_per_half_cycle", "bristle_length")  # fmt: skip
    if changes.size < 2:
        return dict.fromkeys(keys, math.nan)
    first, last = int(changes[0]), int(changes[-1])
    s = slice(first, last)
    near = z[s] * sign[s] >= BRISTLE_NEAR * z_ss[s]
    per_cycle = [float(np.mean(near[a - first : b - first])) for a, b in
                 zip(changes[:-1], changes[1:], strict=True)]  # fmt: skip
    return {
        "bristle_fraction": float(np.mean(near)),
        "bristle_fraction_median": float(np.median(per_cycle)),
        "friction_sign_fraction": float(np.mean(friction[s] * sign[s] > 0)),
        "travel_per_half_cycle": float(np.sum(np.abs(np.diff(theta[first : last + 1]))))
        / (changes.size - 1),
        "bristle_length": float(np.mean(z_ss[s])),
    }


def plant_series(result: SimulationResult) -> dict:
    """The friction (with ``J``) and the bristle state (with ``h(w)/σ0``) of ``result``,
    where its trace and its friction model have them."""
    series = getattr(result, "series", {})
    out: dict = {}
    plant = getattr(result.scenario, "plant", None)
    if "friction" in series and plant is not None:
        out.update(friction=series["friction"], inertia=float(plant.J))
    model = getattr(result.scenario, "friction", None)
    if "z" in series and hasattr(model, "stribeck_curve") and hasattr(model, "sigma0"):
        w = np.asarray(series["w"], dtype=float)
        out.update(z=series["z"], z_ss=model.stribeck_curve(w) / model.sigma0)
    return out


def windowed_coulomb_level(
    result: SimulationResult, *, skip: float, width: float = 0.25
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """The least-squares Coulomb level ``Σ F sgn w / Σ sgn² w / J`` over stretches of
    ``width`` seconds of each hold, to draw beside ``â_c``.

    Parameters
    ----------
    result : SimulationResult
        A run whose trace has the friction (series ``friction``) and a
        piecewise-constant reference.
    skip : float
        Time after each jump left out, s.
    width : float
        Length of each stretch, s, ``> 0``.

    Returns
    -------
    t, level : ndarray
        The stretches' mid times (s) and levels (rad/s²), a NaN between holds so that a
        line drawn through them breaks there. A rest of a hold shorter than half a
        stretch is left out.

    Raises
    ------
    ParameterError
        ``width`` not > 0, or no friction in the trace.
    """
    if not (math.isfinite(width) and width > 0):
        raise ParameterError(f"width must be a finite number > 0 s, got {width!r}")
    plant = plant_series(result)
    if "friction" not in plant:
        raise ParameterError(f"{result.scenario.name!r} has no friction in its trace")
    t = np.asarray(result.t, dtype=float)
    w = np.asarray(result["w"], dtype=float)
    friction = np.asarray(plant["friction"], dtype=float)
    mids, levels = [], []
    for start, end in hold_windows(t, result["r"], skip=skip):
        for a in np.arange(start, end - 0.5 * width, width):
            inside = (t >= a) & (t < min(a + width, end))
            mids.append(a + 0.5 * width)
            levels.append(coulomb_level(friction[inside], np.sign(w[inside])) / plant["inertia"])
        mids.append(end)
        levels.append(math.nan)
    return np.asarray(mids), np.asarray(levels)
