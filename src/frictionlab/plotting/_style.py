"""What every figure of frictionlab shares: the figure itself, saving, the modes' style,
the angle unit, the min/max envelope. matplotlib is imported only inside these functions.

Conventions (issue 10, item 6), in one place:

* Figures are :class:`matplotlib.figure.Figure` objects on an Agg canvas with constrained
  layout; pyplot and its global state are never used, so no display is needed and a
  figure is freed when dropped.
* Position and tracking error share one unit in a figure, chosen from the position's size
  (:func:`angle_unit`: mrad for the paper's ±20 mrad) and said on the axis.
* Every axis label is ``quantity (unit)``, the unit in parentheses, made by
  :func:`axis_label` (``position θ (mrad)``, ``friction F (N·m)``, ``count (–)`` for a
  pure number); never ``[unit]``.
* A run's legend entry says what its scenario is (:func:`compensation_label`): a fixed
  compensation is "misidentified" only when its static map differs from the plant's.
* Compensation modes keep one colour, label and line width (:data:`MODE_STYLE`), and are
  listed in the paper's order none, fixed, adaptive (:data:`MODE_ORDER`). Legends sit
  outside the axes (:func:`outside_legend`), so they never cover data.
* Every time series is drawn as its min/max envelope (:func:`envelope`), at most
  ``2 * bins + 2`` points whatever the trace's rate, so the cost of a figure does not grow
  with ``--output-rate`` and the chattering's extent is kept without aliasing.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike, NDArray

from frictionlab.errors import ParameterError
from frictionlab.io.atomic import atomic_path

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = [
    "ENVELOPE_BINS",
    "MODE_ORDER",
    "MODE_STYLE",
    "PALETTE",
    "angle_unit",
    "axis_label",
    "compensation_label",
    "envelope",
    "mode_rank",
    "mode_style",
    "new_figure",
    "outside_legend",
    "save_figure",
    "save_formats",
]

#: Colour, label and line width of each compensation mode (Okabe–Ito, colour-blind safe).
MODE_STYLE: dict[str, tuple[str, str, float]] = {
    "none": ("#0072B2", "no compensation", 1.1),
    "fixed": ("#D55E00", "fixed, misidentified", 0.7),
    "adaptive": ("#009E73", "adaptive observer", 1.2),
    "friedland-park": ("#CC79A7", "Friedland–Park", 1.1),
    "none-stick": ("#E69F00", "no compensation, exact stick", 1.1),
    "chatter-free": ("#56B4E9", "chatter-free compensation", 1.2),
}

#: Legend order of the modes, as in the paper's figures.
MODE_ORDER = ("none", "fixed", "adaptive", "friedland-park", "none-stick", "chatter-free")

#: Colours of runs or methods told apart by index (several runs of one mode): Okabe–Ito.
PALETTE = (
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#F0E442"
)  # fmt: skip

#: Bins of :func:`envelope` by default: more than the pixels across a 7-inch axis at 200 dpi.
ENVELOPE_BINS = 2000


def mode_style(mode: str, index: int = 0) -> tuple[str, str, float]:
    """``(colour, label, line width)`` of a compensation mode; others get spare colours."""
    if mode in MODE_STYLE:
        return MODE_STYLE[mode]
    return (PALETTE[index % len(PALETTE)], mode, 1.0)


def axis_label(quantity: str, unit: str) -> str:
    """The label of an axis, ``"quantity (unit)"``: the one unit notation of every figure.

    Parameters
    ----------
    quantity : str
        What is drawn, with its symbol (``"tracking error e"``).
    unit : str
        Its unit as printed (``"mrad"``, ``"N·m"``); ``"–"`` for a pure number.
    """
    return f"{quantity} ({unit})"


#: Speeds (rad/s) at which a fixed compensation's static map is compared with the
#: plant's: both signs, from well below to well above the paper's Stribeck velocity.
_MAP_SPEEDS = np.concatenate([-np.geomspace(10.0, 1e-4, 41), np.geomspace(1e-4, 10.0, 41)])


def compensation_label(scenario) -> str:
    """Legend entry of a run, from what its scenario is.

    The modes' label (:data:`MODE_STYLE`) for the compensator's ``kind``, except for a
    fixed compensation: "fixed, exact static map" when its model's steady-state torque
    equals the plant friction's at every speed of ``±[1e-4, 10]`` rad/s (relative 1e-9),
    "fixed, misidentified" otherwise (the paper's 5 % case); the kind's own name for a
    compensator without a style.

    Parameters
    ----------
    scenario : Scenario
        The run's scenario (its ``compensator`` and ``friction``).
    """
    kind = scenario.compensator.kind
    if kind != "fixed":
        return mode_style(kind)[1]
    own = np.asarray(scenario.compensator.friction.force(_MAP_SPEEDS), dtype=float)
    plant = np.asarray(scenario.friction.force(_MAP_SPEEDS), dtype=float)
    same = plant.shape == own.shape and np.allclose(own, plant, rtol=1e-9, atol=0.0)
    return "fixed, exact static map" if same else "fixed, misidentified"


def mode_rank(mode: str) -> int:
    """Position of ``mode`` in :data:`MODE_ORDER` (unknown modes last)."""
    return MODE_ORDER.index(mode) if mode in MODE_ORDER else len(MODE_ORDER)


def new_figure(width: float, height: float, *, layout: str | None = "constrained") -> Figure:
    """An empty figure (inches) on an Agg canvas; no pyplot.

    ``layout="constrained"`` by default; ``None`` for a figure that places its axes
    itself (cheaper to save: constrained layout measures every text before drawing).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), layout=layout)
    FigureCanvasAgg(fig)
    return fig


def save_figure(fig: Figure, path: str | Path, *, dpi: int = 150) -> Path:
    """Save ``fig`` to ``path`` atomically; the suffix picks the format (png, svg, pdf)."""
    path = Path(path)
    fmt = path.suffix.lstrip(".").lower() or "png"
    with atomic_path(path) as tmp:
        fig.savefig(tmp, format=fmt, dpi=dpi)
    return path


def save_formats(
    fig: Figure,
    stem: str | Path,
    formats: Iterable[str] = ("png", "svg"),
    *,
    dpi: int = 150,
) -> list[Path]:
    """Save ``fig`` as ``stem.<format>`` for each format, as a set.

    Every file is rendered before any replaces an old one (the atomic contexts replace
    on exit), and an error in any removes all the temporary files, so a failure leaves
    the old set whole.
    """
    stem = Path(stem)
    targets = [stem.with_name(f"{stem.name}.{fmt}") for fmt in formats]
    with contextlib.ExitStack() as stack:
        for target in targets:
            tmp = stack.enter_context(atomic_path(target))
            fig.savefig(tmp, format=target.suffix[1:], dpi=dpi)
    return targets


def angle_unit(*signals: ArrayLike) -> tuple[float, str]:
    """``(scale, unit)`` to draw angles of the size of ``signals`` (rad) in.

    mrad while the largest finite magnitude is below 1 rad (the paper's ±20 mrad square
    wave reads 20, not 0.02), µrad below 1 mrad, rad from 1 rad up.
    """
    peak = 0.0
    for s in signals:
        a = np.abs(np.asarray(s, dtype=float))
        a = a[np.isfinite(a)]
        if a.size:
            peak = max(peak, float(a.max()))
    if peak >= 1.0:
        return 1.0, "rad"
    if peak >= 1e-3 or peak == 0.0:
        return 1e3, "mrad"
    return 1e6, "µrad"


def envelope(
    t: ArrayLike, y: ArrayLike, *, bins: int = ENVELOPE_BINS
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Min/max reduction of ``y(t)`` to at most ``2 * bins + 2`` points.

    Parameters
    ----------
    t, y : array_like, shape (n,)
        Sample times (s, increasing) and values (any unit).
    bins : int
        Number of runs of consecutive samples, of equal length; each contributes its
        minimum and its maximum in time order. The first and the last sample are kept,
        so a line spans the whole trace.

    Returns
    -------
    (t, y) : ndarrays, shape (m,), m <= 2 * bins + 2
        The reduced series; the input itself when it has no more than ``2 * bins``
        samples.
    """
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if bins < 1:
        raise ParameterError(f"bins must be >= 1, got {bins}")
    if t.shape != y.shape or t.ndim != 1:
        raise ParameterError(f"t and y must be 1-D of one length, got {t.shape} and {y.shape}")
    if t.size <= 2 * bins:
        return t, y
    size = -(-t.size // bins)  # ceil: at most `bins` runs, the last one may be shorter
    runs = -(-t.size // size)
    padded = np.full(runs * size, np.nan)
    padded[: t.size] = y
    padded = padded.reshape(runs, size)
    # NaN (padding, or w_hat without an observer) is never an extreme unless the whole run
    # is NaN; then index 0 of the run is taken and the NaN drawn as a gap.
    missing = np.isnan(padded)
    i_min = np.where(missing, np.inf, padded).argmin(axis=1)
    i_max = np.where(missing, -np.inf, padded).argmax(axis=1)
    starts = np.arange(runs) * size
    pairs = np.column_stack([starts + np.minimum(i_min, i_max), starts + np.maximum(i_min, i_max)])
    index = np.concatenate([[0], np.minimum(pairs.ravel(), t.size - 1), [t.size - 1]])
    return t[index], y[index]


def outside_legend(
    fig: Figure, handles: Sequence, labels: Sequence[str], *, ncol: int, bottom: float | None = None
) -> None:
    """One legend for the whole figure, below the axes, read row by row.

    With constrained layout the layout makes room for it outside every axes; a figure
    without a layout engine passes ``bottom``, the height (inches) of the strip below its
    axes' labels that the legend fills. Either way it covers no data (nor the title
    above). matplotlib fills a legend's columns first; the entries are reordered so that
    the first row holds the first ``ncol`` entries.
    """
    ncol = max(1, min(ncol, len(handles)))
    rows = -(-len(handles) // ncol)
    order = [r * ncol + c for c in range(ncol) for r in range(rows) if r * ncol + c < len(handles)]
    where = {"loc": "outside lower center"}
    if bottom is not None:
        where = {"loc": "lower center", "bbox_to_anchor": (0.5, 0.04 / fig.get_figheight())}
    fig.legend(
        [handles[i] for i in order],
        [labels[i] for i in order],
        **where,
        ncol=ncol,
        fontsize=8,
        frameon=False,
    )
