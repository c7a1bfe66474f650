"""Figures of the stability analysis. Matplotlib is imported here, lazily, with Agg.

Files are written atomically: to a temporary file in the target folder, then
``os.replace``, so a reader never sees half a figure.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

if TYPE_CHECKING:
    from frictionlab.analysis.curves import DecayRateCurve

__all__ = ["plot_decay_rate_curve", "plot_exponential_bound_tradeoff"]


def _new_figure(width: float = 7.0, height: float = 4.5):
    # Figure + the Agg canvas: no pyplot, no global state, no display needed.
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout="constrained")
    FigureCanvasAgg(fig)
    return fig


def _save(fig, out_dir: str | Path, stem: str) -> list[Path]:
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for fmt in ("png", "svg"):
        target = out / f"{stem}.{fmt}"
        fd, tmp = tempfile.mkstemp(prefix=f".{stem}.", suffix=f".{fmt}.tmp", dir=out)
        try:
            with os.fdopen(fd, "wb") as fh:
                fig.savefig(fh, format=fmt, dpi=150)
            os.replace(tmp, target)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise
        written.append(target)
    return written


def plot_decay_rate_curve(
    curve: DecayRateCurve, out_dir: str | Path, *, stem: str = "decay_rate"
) -> list[Path]:
    """Decay rate against dwell time: exact, Monte Carlo, and the theory's bounds.

    Parameters
    ----------
    curve : DecayRateCurve
    out_dir : str or Path
        Created if missing.
    stem : str, optional
        File name without extension.

    Returns
    -------
    list of Path
        The PNG and SVG written.
    """
    fig = _new_figure()
    ax = fig.add_subplot()
    ax.semilogx(curve.tau, curve.periodic, "C0-", lw=2, label="periodic switching (monodromy)")
    if curve.random_tau.size:
        ax.errorbar(
            curve.random_tau,
            curve.random_rate,
            yerr=curve.random_stderr,
            fmt="C1o",
            ms=5,
            label="random dwell U[τ/2, 3τ/2] (Lyapunov exponent)",
        )
    ax.axhline(
        curve.time_invariant_rate,
        color="k",
        ls="--",
        lw=1,
        label=f"time-invariant rate −max Re λ(A_i) = {curve.time_invariant_rate:.4g} 1/s",
    )
    ax.semilogx(
        curve.tau,
        curve.lower_bound,
        "C2:",
        lw=2,
        label="guaranteed: max_δ (δ − ln M(δ)/τ), (30)–(32)",
    )
    ax.semilogx(
        curve.tau,
        curve.injected_bound,
        "C3-.",
        lw=1.5,
        label=f"paper (55) μ̂ for A_σ+L_σC, λ = {curve.injected_lambda:.4g} 1/s",
    )
    ax.axvline(
        curve.dwell_time_bound,
        color="0.5",
        lw=1,
        label=f"dwell-time bound (32) ln M/δ = {curve.dwell_time_bound:.3g} s",
    )
    ax.set_xlabel("dwell time τ (s)")
    ax.set_ylabel("decay rate of ‖e(t)‖ (1/s)")
    ax.set_title(f"Observer error system (13), K = {curve.K:g} 1/s, L = {curve.L:g} 1/s²")
    finite = np.concatenate([curve.periodic, [curve.time_invariant_rate]])
    ax.set_ylim(0.0, 1.15 * float(np.nanmax(finite)))
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(loc="upper left", fontsize=8)
    return _save(fig, out_dir, stem)


def plot_exponential_bound_tradeoff(
    deltas: NDArray[np.float64],
    M: NDArray[np.float64],
    delta_default: float,
    out_dir: str | Path,
    *,
    stem: str = "exponential_bound",
) -> list[Path]:
    """``M(δ)`` of (30) and the dwell-time bound ``ln M/δ`` of (32) against ``δ``.

    Parameters
    ----------
    deltas, M : ndarray, shape (n,)
        Decay rates, 1/s, and the constants ``M(δ)``.
    delta_default : float
        The chosen ``δ``, 1/s, marked on the plot.
    out_dir : str or Path
    stem : str, optional

    Returns
    -------
    list of Path
    """
    fig = _new_figure(7.0, 4.0)
    ax = fig.add_subplot()
    ax.semilogy(deltas, M, "C0-", lw=2, label="M(δ) = sup_t ‖e^{A_i t}‖₂ e^{δt}")
    ax.set_xlabel("δ (1/s)")
    ax.set_ylabel("M (–)")
    ax2 = ax.twinx()
    ax2.semilogy(deltas, np.log(M) / deltas, "C1--", lw=1.5, label="ln M(δ)/δ (s)")
    ax2.set_ylabel("dwell-time bound ln M/δ (s)")
    ax.axvline(delta_default, color="0.5", lw=1, label=f"chosen δ = {delta_default:.4g} 1/s")
    ax.grid(True, which="both", alpha=0.3)
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="upper left", fontsize=8)
    ax.set_title("Exponential bound (30) of the subsystems (14)")
    return _save(fig, out_dir, stem)
