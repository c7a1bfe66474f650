"""The figure of an experiment: its reference, the simulated axis's log, the windows to measure."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from frictionlab.plotting._style import PALETTE, axis_label, envelope, new_figure, outside_legend

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.estimation.experiment_data import SimulatedExperiment
    from frictionlab.estimation.experiments import ExperimentDesign

__all__ = ["plot_experiment"]


def plot_experiment(design: ExperimentDesign, data: SimulatedExperiment | None = None) -> Figure:
    """Position, velocity and (with ``data``) the logged torque against time.

    The reference is drawn in grey, the simulated axis's measured signals in colour
    (min/max envelopes); each segment's measurement window (after its settle time) is
    shaded green and its settle time orange, so a reader sees what the identification
    will average. A measured signal under 1/20 of its reference's range (the pre-sliding
    motion) gets its own scale on the right.

    Parameters
    ----------
    design : ExperimentDesign
    data : SimulatedExperiment, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    rotary = design.axis == "rotary"
    length = "rad" if rotary else "m"
    rows = 3 if data is not None or design.drive == "torque" else 2
    fig = new_figure(7.5, 2.0 * rows + 0.8)
    axes = fig.subplots(rows, 1, sharex=True)
    signals = [("position", length, design.position), ("velocity", f"{length}/s", design.velocity)]
    handles, labels = [], []
    for ax, (name, unit, ref) in zip(axes, signals, strict=False):
        h_ref = None
        if ref is not None:
            (h_ref,) = ax.plot(*envelope(design.t, ref), color="0.55", lw=1.0)
        if data is not None:
            measured = data.position if name == "position" else data.velocity
            target = ax
            if ref is not None and _much_smaller(measured, ref):  # pre-sliding: µrad, not mrad
                target = ax.twinx()
                target.set_ylabel(axis_label("measured", unit), color=PALETTE[0])
            (h_meas,) = target.plot(*envelope(data.t, measured), color=PALETTE[0], lw=0.8)
            if name == "position":
                if h_ref is not None:
                    handles.append(h_ref)
                    labels.append("reference")
                handles.append(h_meas)
                labels.append("simulated axis (measured)")
        elif name == "position" and h_ref is not None:
            handles.append(h_ref)
            labels.append("reference")
        ax.set_ylabel(axis_label(name, unit))
    ax = axes[-1]
    if design.torque is not None:
        (h_t,) = ax.plot(*envelope(design.t, design.torque), color="0.55", lw=1.0)
        if data is None:
            handles.append(h_t)
            labels.append("reference (applied open loop)")
    if data is not None:
        (h_u,) = ax.plot(*envelope(data.t, data.input), color=PALETTE[1], lw=0.8)
        level = float(data.scenario.friction.coulomb_level)
        for sign in (1.0, -1.0):
            ax.axhline(sign * level, color="0.3", lw=0.6, ls="--")
        handles.append(h_u)
        labels.append("logged torque" if rotary else "logged force")
    if rows == 3:
        ax.set_ylabel(axis_label("torque", "N·m") if rotary else axis_label("force", "N"))
    for ax in axes:
        for seg in design.segments:
            if seg.settled > seg.start:
                ax.axvspan(seg.start, seg.settled, color=PALETTE[4], alpha=0.10, lw=0)
            ax.axvspan(seg.settled, seg.end, color=PALETTE[2], alpha=0.12, lw=0)
        ax.grid(True, lw=0.3, alpha=0.5)
    from matplotlib.patches import Patch

    handles += [Patch(color=PALETTE[4], alpha=0.25), Patch(color=PALETTE[2], alpha=0.3)]
    labels += ["settle time", "measured window"]
    if data is not None:
        from matplotlib.lines import Line2D

        handles.append(Line2D([], [], color="0.3", lw=0.6, ls="--"))
        labels.append("± Coulomb level of the simulated model")
    axes[-1].set_xlabel(axis_label("time", "s"))
    axes[-1].set_xlim(0.0, float(np.max(design.t)))
    fig.suptitle(
        f"{design.kind} experiment ({design.drive} drive): {len(design.segments)} segment(s), "
        f"{design.duration:.4g} s at {design.sample_rate:g} Hz",
        fontsize=10,
    )
    outside_legend(fig, handles, labels, ncol=4)
    return fig


def _much_smaller(measured: np.ndarray, reference: np.ndarray) -> bool:
    """Whether the measured signal is under 1/20 of the reference's range (own axis then)."""
    span = float(np.ptp(reference))
    return span > 0 and float(np.ptp(measured)) < span / 20
