"""Figures of the friction models: force against velocity, pre-sliding hysteresis.

Each model is driven by a prescribed velocity outside the loop
(:func:`frictionlab.friction.friction_response`, the model's own block function), so the
figures show the model, not a closed loop. Drawn on
:func:`frictionlab.plotting._style.new_figure` (Agg, no pyplot) and saved as a set with
:func:`frictionlab.plotting._style.save_formats`.

* :func:`force_velocity_figure`: one panel per model, the steady-state map
  (``model.force``) and, for a model with states, a slow velocity sweep
  ``-w_max -> w_max -> -w_max``, whose loop around the map is the frictional lag and
  the stiction peak the states produce; a declared stick band (Karnopp's) is shaded.
* :func:`presliding_figure`: for each model that declares a pre-sliding range
  (``presliding_range()``: ``Fc/sigma0``, or ``Fc/sum(k)`` for GMS), the torque against
  the displacement over small sinusoidal displacements of a few sizes of it: the
  hysteresis loops.

Which panel gets what is the model's declaration (its states, ``stick_band()``,
``presliding_range()``), never its type.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from frictionlab.errors import ParameterError
from frictionlab.friction import FrictionModel, friction_response
from frictionlab.plotting._style import PALETTE, axis_label, new_figure, save_formats

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "force_velocity_figure",
    "plot_friction_models",
    "presliding_figure",
    "presliding_range",
]


def _has_states(model: FrictionModel) -> bool:
    return len(model.block_states()) > 0


def presliding_range(model: FrictionModel) -> float:
    """The displacement (rad) over which ``model`` goes from rest to sliding.

    What the model declares (``model.presliding_range()``): ``Fc/sigma0`` for a bristle
    or contact model (Dahl, LuGre, elasto-plastic), ``Fc/sum(k)`` for generalised
    Maxwell-slip.

    Parameters
    ----------
    model : FrictionModel
        A model that declares a pre-sliding range.

    Returns
    -------
    float
        Displacement, rad.

    References
    ----------
    ``docs/friction-models.md``.
    """
    scale = model.presliding_range()
    if scale is None:
        raise ParameterError(f"{type(model).__name__} declares no pre-sliding range")
    return scale


def _panels(count: int, width: float, height: float):
    cols = min(3, count)
    rows = -(-count // cols)
    fig = new_figure(width * cols, height * rows)
    axes = np.atleast_1d(fig.subplots(rows, cols, squeeze=False).ravel())
    for ax in axes[count:]:
        ax.set_visible(False)
    return fig, axes


def force_velocity_figure(
    models: Mapping[str, FrictionModel],
    *,
    w_max: float = 0.05,
    sweep_time: float = 2.0,
    samples: int = 801,
) -> Figure:
    """Torque against velocity of each model: steady-state map and a slow sweep.

    Parameters
    ----------
    models : mapping of str to FrictionModel
        Panel title -> model, one panel each.
    w_max : float
        Velocity range ``[-w_max, w_max]``, rad/s.
    sweep_time : float
        Duration of the sweep ``-w_max -> w_max -> -w_max`` (s) for a model with
        states; slower is closer to the map.
    samples : int
        Points of the map and of the sweep's trace.

    Returns
    -------
    matplotlib.figure.Figure

    References
    ----------
    ``docs/friction-models.md``, "Figures".
    """
    if not models:
        raise ParameterError("models must name at least one model")
    if not (w_max > 0 and sweep_time > 0 and samples >= 10):
        raise ParameterError("w_max and sweep_time must be > 0, samples >= 10")
    fig, axes = _panels(len(models), 3.3, 2.6)
    w = np.linspace(-w_max, w_max, samples)
    half = 0.5 * sweep_time

    def triangle(t: float) -> float:  # -w_max -> w_max at half, back to -w_max
        return w_max * (-1.0 + 2.0 * (t / half if t <= half else 2.0 - t / half))

    for ax, (title, model) in zip(axes, models.items(), strict=False):
        stick_band = model.stick_band()
        if stick_band is not None:
            dv, Fs = stick_band
            band = np.abs(w) < dv
            ax.fill_between(w, -Fs, Fs, where=band, color=PALETTE[4], alpha=0.35,
                            lw=0, label="stick band: balances u")  # fmt: skip
            w_map = w[~band]
            ax.plot(w_map[w_map < 0], model.force(w_map[w_map < 0]), color=PALETTE[0], lw=1.4)
            ax.plot(w_map[w_map > 0], model.force(w_map[w_map > 0]), color=PALETTE[0], lw=1.4,
                    label="steady state")  # fmt: skip
        else:
            ax.plot(w, model.force(w), color=PALETTE[0], lw=1.4, label="steady state")
        if _has_states(model):
            # Start from the steady state at -w_max (a short slide there), not from rest.
            settle = friction_response(model, np.linspace(0.0, 0.1 * sweep_time, 3),
                                       lambda _t: -w_max)  # fmt: skip
            t = np.linspace(0.0, sweep_time, samples)
            r = friction_response(model, t, triangle, initial=settle.states[:, -1])
            ax.plot(r.w, r.F, color=PALETTE[1], lw=0.9, label=f"sweep in {sweep_time:g} s")
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(axis_label("velocity w", "rad/s"), fontsize=8)
        ax.set_ylabel(axis_label("friction F", "N·m"), fontsize=8)
        ax.tick_params(labelsize=7)
        ax.axhline(0.0, color="0.8", lw=0.5)
        ax.axvline(0.0, color="0.8", lw=0.5)
        ax.legend(fontsize=6, frameon=False, loc="lower right")
    return fig


def presliding_figure(
    models: Mapping[str, FrictionModel],
    *,
    sizes: tuple[float, ...] = (0.5, 1.0, 2.0, 4.0),
    frequency: float = 1.0,
    samples: int = 801,
) -> Figure:
    """Pre-sliding hysteresis: torque against displacement for small oscillations.

    The displacement ``x = X sin(2 pi f t)`` over two periods from rest (the first
    quarter is the virgin curve), for ``X`` = each of ``sizes`` times the model's
    :func:`presliding_range`.

    Parameters
    ----------
    models : mapping of str to FrictionModel
        Panel title -> model; models without states are refused (no pre-sliding).
    sizes : tuple of float
        Amplitudes in units of the pre-sliding range, each ``> 0``.
    frequency : float
        Oscillation frequency, Hz, ``> 0``.
    samples : int
        Points per trace.

    Returns
    -------
    matplotlib.figure.Figure

    References
    ----------
    ``docs/friction-models.md``, "Figures".
    """
    if not models:
        raise ParameterError("models must name at least one model")
    static = [name for name, m in models.items() if m.presliding_range() is None]
    if static:
        raise ParameterError(
            f"models that declare no pre-sliding range (presliding_range) have no "
            f"pre-sliding: {', '.join(static)}"
        )
    if not (frequency > 0 and sizes and min(sizes) > 0 and samples >= 10):
        raise ParameterError("frequency and every size must be > 0, samples >= 10")
    fig, axes = _panels(len(models), 3.3, 2.6)
    omega = 2.0 * math.pi * frequency
    t = np.linspace(0.0, 2.0 / frequency, samples)
    for ax, (title, model) in zip(axes, models.items(), strict=False):
        scale = presliding_range(model)
        for i, size in enumerate(sizes):
            X = size * scale
            r = friction_response(model, t, lambda s, X=X: X * omega * math.cos(omega * s))
            ax.plot(r.x * 1e6, r.F, color=PALETTE[i % len(PALETTE)], lw=0.9,
                    label=f"X = {size:g} Fc/stiffness")  # fmt: skip
        ax.set_title(title, fontsize=9)
        ax.set_xlabel(axis_label("displacement x", "µrad"), fontsize=8)
        ax.set_ylabel(axis_label("friction F", "N·m"), fontsize=8)
        ax.tick_params(labelsize=7)
        ax.legend(fontsize=6, frameon=False, loc="lower right")
    return fig


def plot_friction_models(
    models: Mapping[str, FrictionModel], out_dir: str | Path, *, stem: str = "friction"
) -> list[Path]:
    """Save the force–velocity figure and, for the models with a pre-sliding range, the
    pre-sliding one.

    Parameters
    ----------
    models : mapping of str to FrictionModel
        Panel title -> model.
    out_dir : str or Path
        Existing folder.
    stem : str
        File names ``<stem>_force_velocity.{png,svg}``, ``<stem>_presliding.{png,svg}``.

    Returns
    -------
    list of Path
        The files written.

    References
    ----------
    ``docs/friction-models.md``, "Figures".
    """
    out = Path(out_dir)
    paths = save_formats(force_velocity_figure(models), out / f"{stem}_force_velocity")
    dynamic = {name: m for name, m in models.items() if m.presliding_range() is not None}
    if dynamic:
        paths += save_formats(presliding_figure(dynamic), out / f"{stem}_presliding")
    return paths
