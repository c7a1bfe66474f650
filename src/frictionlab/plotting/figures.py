"""Figures of simulation results. matplotlib is imported only when a figure is made."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from frictionlab.io.atomic import atomic_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.sim.result import SimulationResult

__all__ = ["plot_comparison", "plot_result", "save_figure"]

# Colours that stay distinct in print and for common colour-vision deficiencies.
MODE_COLOURS = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9")


def _pyplot():
    import matplotlib

    if matplotlib.get_backend().lower() not in (
        "agg",
        "svg",
        "pdf",
        "module://matplotlib_inline.backend_inline",
    ):
        matplotlib.use("Agg", force=True)
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 150) -> Path:
    """Save ``fig`` to ``path`` atomically; the suffix picks the format (png, svg, pdf)."""
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi, bbox_inches="tight")
    return path


def _label(result: SimulationResult) -> str:
    return result.scenario.compensator.kind


def plot_comparison(
    results: Sequence[SimulationResult],
    labels: Sequence[str] | None = None,
    *,
    title: str | None = None,
    path: str | Path | None = None,
    show_estimate: bool = True,
) -> Figure:
    """Position (A), tracking error (B) and, optionally, ``a_c_hat`` (C) of several runs.

    Parameters
    ----------
    results : sequence of SimulationResult
        Runs on the same time axis, e.g. the three compensation modes of one case.
    labels : sequence of str, optional
        Legend entries; default: each run's compensator kind.
    title : str, optional
        Figure title.
    path : str or Path, optional
        Save the figure there (PNG, SVG, PDF by suffix), atomically.
    show_estimate : bool
        Add panel C with each estimating compensator's ``a_c_hat`` against ``Fc / J``.

    Returns
    -------
    matplotlib.figure.Figure
    """
    plt = _pyplot()
    labels = list(labels) if labels is not None else [_label(r) for r in results]
    estimating = [
        (res, lab)
        for res, lab in zip(results, labels, strict=True)
        if res.metrics.final_a_c_hat is not None
    ]
    n_panels = 3 if show_estimate and estimating else 2
    fig, axes = plt.subplots(n_panels, 1, figsize=(7.5, 2.6 * n_panels), sharex=True)
    ax_pos, ax_err = axes[0], axes[1]
    first = results[0]
    ax_pos.plot(first.t, first["r"], color="0.6", lw=1.0, ls="--", label="reference r")
    ax_pos.plot(first.t, first["r_f"], color="0.3", lw=1.0, ls=":", label="pre-filtered $r_f$")
    for i, (res, lab) in enumerate(zip(results, labels, strict=True)):
        colour = MODE_COLOURS[i % len(MODE_COLOURS)]
        ax_pos.plot(res.t, res["theta"], color=colour, lw=1.1, label=lab)
        ax_err.plot(res.t, res["e"] * 1e3, color=colour, lw=1.0, label=lab)
    ax_pos.set_ylabel("position θ (rad)")
    ax_pos.legend(loc="best", fontsize=8, ncol=2, framealpha=0.85)
    ax_pos.set_title("A: position response", loc="left", fontsize=9)
    ax_err.set_ylabel("tracking error e (mrad)")
    ax_err.axhline(0.0, color="0.7", lw=0.6)
    ax_err.set_title("B: tracking error $e = r_f - θ$", loc="left", fontsize=9)
    ax_err.legend(loc="best", fontsize=8, ncol=3, framealpha=0.85)
    if n_panels == 3:
        ax_est = axes[2]
        for i, (res, lab) in enumerate(zip(results, labels, strict=True)):
            if res.metrics.final_a_c_hat is None:
                continue
            colour = MODE_COLOURS[i % len(MODE_COLOURS)]
            ax_est.plot(res.t, res["a_c_hat"], color=colour, lw=1.0, label=lab)
        ax_est.axhline(first.coulomb_target, color="k", lw=0.8, ls="--", label="true $F_c/J$")
        ax_est.set_ylabel("$\\hat a_c$ (rad/s²)")
        ax_est.set_title("C: Coulomb coefficient estimate", loc="left", fontsize=9)
        ax_est.legend(loc="best", fontsize=8, framealpha=0.85)
    axes[-1].set_xlabel("time t (s)")
    for ax in axes:
        ax.grid(True, lw=0.4, alpha=0.5)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    if path is not None:
        save_figure(fig, path)
    return fig


def plot_result(
    result: SimulationResult, *, path: str | Path | None = None, title: str | None = None
) -> Figure:
    """Position, tracking error and friction estimate of one run (see :func:`plot_comparison`)."""
    return plot_comparison(
        [result], [_label(result)], title=title or result.scenario.name, path=path
    )
