"""Figures of the stability analysis (``frictionlab stability --out``).

Drawn on :func:`frictionlab.plotting._style.new_figure` (Agg, no pyplot) and saved with
:func:`~frictionlab.plotting._style.save_formats`: each file is a temporary file in the
target folder, the umask's usual mode, then ``os.replace``, so a reader never sees half a
figure, and the PNG and SVG of one figure are both rendered before either replaces an old
file, so a failure leaves neither new. ``frictionlab stability --out`` writes
the whole set of figures into an :func:`~frictionlab.io.atomic.atomic_directory`.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import NDArray

from frictionlab.plotting._style import axis_label, new_figure, save_formats

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from frictionlab.analysis.curves import DecayRateCurve
    from frictionlab.analysis.dwell import DwellTimeStatistics

__all__ = [
    "decay_rate_figure",
    "dwell_time_histogram_figure",
    "exponential_bound_figure",
    "plot_decay_rate_curve",
    "plot_dwell_time_histogram",
    "plot_exponential_bound_tradeoff",
]


def _save(fig, out_dir: str | Path, stem: str) -> list[Path]:
    return save_formats(fig, Path(out_dir) / stem, ("png", "svg"), dpi=150)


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
    return _save(decay_rate_figure(curve), out_dir, stem)


def decay_rate_figure(curve: DecayRateCurve) -> Figure:
    """The figure of ``plot_decay_rate_curve``, unsaved (a ``matplotlib.figure.Figure``).

    Two panels: the rates of ``e`` (exact periodic, Monte Carlo, the guaranteed lower
    bound of (30)–(32)); below, the paper's (55) with the exact rate of the injected
    operator ``A_σ + L_σC`` it bounds, which is not a bound on the rate of ``e``.
    """
    fig = new_figure(7.0, 6.5)
    ax, ax55 = fig.subplots(2, 1, sharex=True, height_ratios=[2.2, 1.0])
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
        label=(
            r"time-invariant rate $-\max\,\mathrm{Re}\,\lambda(A_i)$"
            f" = {curve.time_invariant_rate:.4g} 1/s"
        ),
    )
    ax.semilogx(
        curve.tau,
        curve.lower_bound,
        "C2:",
        lw=2,
        label=r"guaranteed lower bound $\max_\delta\,(\delta - \ln M(\delta)/\tau)$, (30)–(32)",
    )
    for a in (ax, ax55):
        a.axvline(
            curve.dwell_time_bound,
            color="0.5",
            lw=1,
            label=rf"dwell-time bound (32) $\ln M/\delta$ = {curve.dwell_time_bound:.3g} s",
        )
        a.grid(True, which="both", alpha=0.3)
    ax.set_ylabel(axis_label("decay rate of ‖e(t)‖", "1/s"))
    ax.set_title(f"Observer error system (13), K = {curve.K:g} 1/s, L = {curve.L:g} 1/s²")
    finite = np.concatenate([curve.periodic, [curve.time_invariant_rate]])
    ax.set_ylim(0.0, 1.15 * float(np.nanmax(finite)))
    ax.legend(loc="center left", fontsize=8)  # clear of the α line and of the curves
    # (55) is a rate of the injected operator, not of e: its own panel, with the exact
    # rate of that operator it bounds.
    lam = curve.injected_lambda
    ax55.semilogx(
        curve.tau,
        curve.injected_periodic,
        "C3-",
        lw=1.5,
        alpha=0.6,
        label=rf"exact periodic rate of $A_\sigma + L_\sigma C$, $\lambda$ = {lam:.4g} 1/s",
    )
    ax55.semilogx(
        curve.tau,
        curve.injected_bound,
        "C3-.",
        lw=1.5,
        label=(
            r"paper (55) $\hat\mu = \lambda - \ln(M\lambda^2)/\tau$, "
            r"bound for $A_\sigma + L_\sigma C$"
        ),
    )
    ax55.set_title(
        r"Injected operator $A_\sigma + L_\sigma C$ of (46), not the error e: (55) is not a bound "
        "on the rate of e",
        fontsize=9,
    )
    ax55.set_ylabel(axis_label("decay rate", "1/s"))
    ax55.set_xlabel(axis_label("dwell time τ", "s"))
    top = np.concatenate([curve.injected_periodic, curve.injected_bound, [lam]])
    ax55.set_ylim(0.0, 1.15 * float(np.nanmax(top)))
    ax55.legend(loc="upper left", fontsize=8)
    return fig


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
    fig = exponential_bound_figure(deltas, M, delta_default)
    return _save(fig, out_dir, stem)


def exponential_bound_figure(
    deltas: NDArray[np.float64], M: NDArray[np.float64], delta_default: float
) -> Figure:
    """The figure of ``plot_exponential_bound_tradeoff``, unsaved (a matplotlib Figure)."""
    fig = new_figure(7.0, 4.0)
    ax = fig.add_subplot()
    ax.semilogy(deltas, M, "C0-", lw=2,
                label=r"$M(\delta) = \sup_t\,\|e^{A_i t}\|_2\,e^{\delta t}$")  # fmt: skip
    ax.set_xlabel(axis_label("δ", "1/s"))
    ax.set_ylabel(axis_label("M", "–"))
    ax2 = ax.twinx()
    ax2.semilogy(deltas, np.log(M) / deltas, "C1--", lw=1.5,
                 label=r"$\ln M(\delta)/\delta$ (s)")  # fmt: skip
    ax2.set_ylabel(axis_label("dwell-time bound ln M/δ", "s"))
    ax.axvline(delta_default, color="0.5", lw=1, label=f"chosen δ = {delta_default:.4g} 1/s")
    ax.grid(True, which="both", alpha=0.3)
    lines = ax.get_legend_handles_labels()
    lines2 = ax2.get_legend_handles_labels()
    ax.legend(lines[0] + lines2[0], lines[1] + lines2[1], loc="upper center", fontsize=8)
    ax.set_title("Exponential bound (30) of the subsystems (14)")
    return fig


def plot_dwell_time_histogram(
    stats: DwellTimeStatistics, out_dir: str | Path, *, stem: str = "dwell_time"
) -> list[Path]:
    """Histogram of the intervals between sign changes of ``w`` against the bound (32).

    Parameters
    ----------
    stats : DwellTimeStatistics
        From ``dwell_time_statistics`` with ``required_dwell_time`` set to ``ln M/δ``.
    out_dir : str or Path
    stem : str, optional

    Returns
    -------
    list of Path
        The PNG and SVG written.
    """
    return _save(dwell_time_histogram_figure(stats), out_dir, stem)


def dwell_time_histogram_figure(stats: DwellTimeStatistics) -> Figure:
    """The figure of ``plot_dwell_time_histogram``, unsaved (a matplotlib Figure)."""
    fig = new_figure(7.0, 4.0)
    ax = fig.add_subplot()
    if stats.intervals.size:
        edges, counts = stats.histogram_edges, stats.histogram_counts
        ax.stairs(
            counts,
            edges,
            fill=True,
            color="C0",
            alpha=0.7,
            label=f"intervals between sign changes of w ({stats.intervals.size})",
        )
        ax.axvline(
            stats.minimum, color="C0", lw=1, ls=":", label=f"minimum = {stats.minimum:.4g} s"
        )
    else:
        ax.text(0.5, 0.5, "fewer than two sign changes of w", ha="center", transform=ax.transAxes)
    if stats.required_dwell_time is not None:
        ax.axvline(
            stats.required_dwell_time,
            color="C3",
            lw=1.5,
            label=rf"dwell-time bound (32) $\ln M/\delta$ = {stats.required_dwell_time:.4g} s",
        )
    verdict = {
        True: "Prop. 2.2 condition holds",
        False: "Prop. 2.2 condition fails (it is only sufficient: stability may still hold)",
        None: "Prop. 2.2 condition undetermined",
    }[stats.satisfies_dwell_condition]
    ax.set_title(f"Dwell time of the velocity log, deadband {stats.deadband:g} rad/s\n{verdict}")
    ax.set_xlabel(axis_label("interval between sign changes τ", "s"))
    ax.set_ylabel(axis_label("count", "–"))
    ax.set_xlim(left=0.0)
    ax.grid(True, alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    return fig
