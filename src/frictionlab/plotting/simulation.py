"""Figures of simulation results (``frictionlab simulate``, ``compare``, ``plot_result``).

Functions over :class:`~frictionlab.sim.result.SimulationResult`; the shared conventions
(unit, envelope, modes' style and order, legend outside the axes) are
:mod:`frictionlab.plotting._style`'s.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from frictionlab.errors import ParameterError
from frictionlab.plotting._style import (
    PALETTE,
    angle_unit,
    axis_label,
    compensation_label,
    envelope,
    mode_rank,
    mode_style,
    new_figure,
    outside_legend,
    save_figure,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.sim.result import SimulationResult

__all__ = ["plot_comparison", "plot_result"]

# Margins of the fixed layout, inches: the title and panel A's title above, the time
# axis's label and the two-row legend below; each further row of the legend adds _ROW.
_TOP = 0.65
_BOTTOM = 1.05
_ROW = 0.18


def plot_comparison(
    results: Sequence[SimulationResult],
    labels: Sequence[str] | None = None,
    *,
    title: str | None = None,
    path: str | Path | None = None,
    show_estimate: bool = True,
    show_control: bool = False,
) -> Figure:
    """Position (A), tracking error (B) and, optionally, the control torque ``u`` and
    ``a_c_hat`` (the panels that follow) of several runs.

    Position and error share one unit, chosen from the position's size and named on the
    axes (mrad for the paper's ±20 mrad). Each line is the min/max envelope of its series
    (at most about 4000 points, whatever the trace rate). The fixed compensation's dense
    chattering band is drawn beneath the other modes, thinner and lighter, so that it
    hides none of them; the legend, in the paper's order none, fixed, adaptive, sits above
    the panels, clear of the data.

    Parameters
    ----------
    results : sequence of SimulationResult
        Runs on the same time axis, e.g. the three compensation modes of one case.
    labels : sequence of str, optional
        Legend entries; default: what each scenario is
        (:func:`~frictionlab.plotting._style.compensation_label`: ``no compensation``,
        ``fixed, misidentified``, ...).
    title : str, optional
        Figure title.
    path : str or Path, optional
        Save the figure there (PNG, SVG, PDF by suffix), atomically.
    show_estimate : bool
        Add a panel with each compensator's ``a_c_hat`` (rad/s²) against ``Fc / J``.
    show_control : bool
        Add a panel with each run's control torque ``u = F_hat + u_p`` (N·m), before the
        estimate's.

    Returns
    -------
    matplotlib.figure.Figure
    """
    modes = [r.scenario.compensator.kind for r in results]
    styles = [mode_style(m, i) for i, m in enumerate(modes)]
    default_labels = [compensation_label(r.scenario) for r in results]
    if len(set(modes)) < len(modes):
        # Several runs of one mode (a sweep): one colour each, not one per mode.
        styles = [(PALETTE[i % len(PALETTE)], m, 1.1) for i, m in enumerate(modes)]
        default_labels = list(modes)
    labels = list(labels) if labels is not None else default_labels
    if len(labels) != len(results):
        raise ParameterError(f"{len(labels)} labels for {len(results)} results")
    estimating = [i for i, r in enumerate(results) if r.metrics.final_a_c_hat is not None]
    panels = ["position", "error"] + ["control"] * show_control
    panels += ["estimate"] * bool(show_estimate and estimating)
    n_panels = len(panels)
    # A fixed layout, in inches: constrained layout would measure every text first and
    # cost a tenth of a second more per figure (issue 10: the figure was the largest
    # share of `simulate`'s time outside the kernel).
    # Legend entries: the runs, r, r_f (at most) and the true Fc/J; three a row.
    rows = -(-(len(results) + 2 + ("estimate" in panels)) // 3)
    bottom = _BOTTOM + _ROW * max(0, rows - 2)
    height = _TOP + bottom + 2.3 * n_panels
    fig = new_figure(7.5, height, layout=None)
    axes = fig.subplots(
        n_panels,
        1,
        sharex=True,
        gridspec_kw={
            "left": 0.85 / 7.5,
            "right": 1 - 0.2 / 7.5,
            "top": 1 - _TOP / height,
            "bottom": bottom / height,
            # A 0.5 in gap for each panel's title; hspace is a fraction of an axes' height.
            "hspace": 0.5 / ((2.3 * n_panels - 0.5 * (n_panels - 1)) / n_panels),
        },
    )
    ax_pos, ax_err = axes[0], axes[1]
    first = results[0]
    scale, unit = angle_unit(first["r"], *(r["theta"] for r in results))
    handles: dict[int, object] = {}
    # Beneath first: the fixed compensation's chattering, then the others by the paper's
    # order; the legend lists them in that order whatever the drawing order.
    for i in sorted(range(len(results)), key=lambda i: (modes[i] != "fixed", mode_rank(modes[i]))):
        res, (colour, _, lw) = results[i], styles[i]
        under = modes[i] == "fixed" and len(results) > 1
        kw = {
            "color": colour,
            "lw": lw,
            "alpha": 0.6 if under else 1.0,
            "zorder": 1 if under else 2,
        }
        t, theta = envelope(res.t, res["theta"])
        (handles[i],) = ax_pos.plot(t, theta * scale, label=labels[i], **kw)
        t, e = envelope(res.t, res["e"])
        ax_err.plot(t, e * scale, **kw)
        if show_control:
            t, u = envelope(res.t, res["u"])
            axes[panels.index("control")].plot(t, u, **kw)
        if "estimate" in panels and i in estimating:
            t, a = envelope(res.t, res["a_c_hat"])
            axes[panels.index("estimate")].plot(t, a, **kw)
    t, r = envelope(first.t, first["r"])
    (ref,) = ax_pos.plot(t, r * scale, color="k", lw=0.9, ls=(0, (4, 3)), zorder=3)
    order = sorted(handles, key=lambda i: (mode_rank(modes[i]), i))
    entries = [handles[i] for i in order] + [ref]
    names = [labels[i] for i in order] + ["reference r"]
    # Without the pre-filter (73) the controller tracks r itself (r_f = r in the trace).
    prefiltered = any(res.scenario.controller.prefilter for res in results)
    if prefiltered:
        t, rf = envelope(first.t, first["r_f"])
        (ref_f,) = ax_pos.plot(t, rf * scale, color="0.35", lw=0.9, ls=":", zorder=3)
        entries.append(ref_f)
        names.append("pre-filtered $r_f$")
    ax_pos.set_ylabel(axis_label("position θ", unit))
    ax_pos.set_title("A: position response", loc="left", fontsize=9)
    ax_err.set_ylabel(axis_label("tracking error e", unit))
    ax_err.axhline(0.0, color="0.7", lw=0.6, zorder=0)
    error = "$e = r_f - θ$" if prefiltered else "$e = r - θ$"
    ax_err.set_title(f"B: tracking error {error}", loc="left", fontsize=9)
    letters = dict(zip(panels, "ABCD", strict=False))
    if show_control:
        ax_u = axes[panels.index("control")]
        ax_u.set_ylabel(axis_label("control torque u", "N·m"))
        ax_u.set_title(f"{letters['control']}: control torque $u = \\hat F + u_p$", loc="left",
                       fontsize=9)  # fmt: skip
    if "estimate" in panels:
        ax_est = axes[panels.index("estimate")]
        (target,) = ax_est.plot(
            [first.t[0], first.t[-1]], [first.coulomb_target] * 2, color="k", lw=0.8, ls="--"
        )
        ax_est.set_ylabel(axis_label("$\\hat a_c$", "rad/s²"))
        ax_est.set_title(f"{letters['estimate']}: Coulomb coefficient estimate", loc="left",
                         fontsize=9)  # fmt: skip
        entries.append(target)
        names.append("true $F_c/J$")
    axes[-1].set_xlabel(axis_label("time t", "s"))
    axes[-1].set_xlim(float(first.t[0]), float(first.t[-1]))
    for ax in axes:
        ax.grid(True, lw=0.4, alpha=0.5)
    if title:
        fig.suptitle(title, fontsize=10)
    outside_legend(fig, entries, names, ncol=min(len(entries), 3), bottom=bottom)
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_result(
    result: SimulationResult, *, path: str | Path | None = None, title: str | None = None
) -> Figure:
    """Position, tracking error and friction estimate of one run (see :func:`plot_comparison`)."""
    return plot_comparison([result], title=title or result.scenario.name, path=path)
