"""Figures of a sweep's Dataset (``frictionlab sweep``).

* one crossed axis (or zipped axes): ITAE and max|e| against the parameter;
* two crossed axes: a heat map of ITAE; over ``compensator.K`` x ``compensator.L`` with
  the critically damped design ``K = 2 sqrt(L)`` of (62)-(63) (``zeta = 1``) drawn;
* draws (Monte-Carlo): the histogram of ITAE, the failure rate, and ITAE against the
  first drawn parameter.

Failed runs are marked (a red cross; a grey cell). Conventions of
:mod:`frictionlab.plotting._style`.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from frictionlab.plotting._style import PALETTE, axis_label, new_figure, outside_legend
from frictionlab.sim.series import METRIC_UNITS

if TYPE_CHECKING:
    import xarray as xr
    from matplotlib.figure import Figure

__all__ = ["plot_sweep"]

_FAILED = "#D55E00"
_LABELS = {
    "itae": "ITAE (68)",
    "iae": "IAE",
    "rms_error": "RMS error",
    "max_abs_error": "max |e|",
    "final_a_c_hat": "final â_c",
    "a_c_hat_settling_time": "settling time of â_c",
    "a_c_hat_overshoot_percent": "overshoot of â_c",
}


def _metric_label(name: str) -> str:
    return axis_label(_LABELS.get(name, name), METRIC_UNITS.get(name, "–"))


def _paths(ds: xr.Dataset, key: str) -> list[str]:
    text = str(ds.attrs.get(key, ""))
    return [p for p in text.split(",") if p]


def _short(path: str) -> str:
    """The last part of a path (``K`` of ``compensator.K``), for a legend entry."""
    return path.rsplit(".", 1)[-1]


def _path_label(ds: xr.Dataset, path: str) -> str:
    """``"compensator.K (1/s)"``: the path and its unit (the coordinate's ``units``)."""
    unit = ds[path].attrs.get("units")
    return axis_label(path, unit) if unit else path


def _logarithmic(values: np.ndarray) -> bool:
    """Spread over more than a decade, all positive: a log axis."""
    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    return values.size > 1 and values.min() > 0 and values.max() / values.min() > 20.0


def _title(ds: xr.Dataset) -> str:
    failed, runs = int(ds.attrs.get("failed", 0)), int(ds.attrs.get("runs", 0))
    return f"{ds.attrs.get('base_scenario', 'sweep')}: {runs} runs, {failed} failed"


def plot_sweep(ds: xr.Dataset, *, metric: str = "itae") -> Figure | None:
    """The sweep's figure, by its layout; None for more than two crossed axes.

    Parameters
    ----------
    ds : xarray.Dataset
        A sweep's results (:func:`frictionlab.run_sweep`).
    metric : str
        The metric drawn (a variable of ``ds``), ITAE by default.
    """
    draws = _paths(ds, "draws")
    dims = [d for d in ds[metric].dims if d != "t"]
    if draws:
        return _monte_carlo(ds, metric, draws[0])
    if dims == ["run"]:
        axes = _paths(ds, "axes")
        return _one_axis(ds, metric, axes[0]) if axes else None
    if len(dims) == 1:
        return _one_axis(ds, metric, dims[0])
    if len(dims) == 2:
        return _heat_map(ds, metric, dims)
    return None


def _one_axis(ds: xr.Dataset, metric: str, path: str) -> Figure:
    x = np.asarray(ds[path].values, dtype=float)
    ok = ds["status"].values == "ok"
    fig = new_figure(6.4, 5.0)
    panels = fig.subplots(2, 1, sharex=True)
    colours = (PALETTE[0], PALETTE[2])  # not PALETTE[1], the failed runs' colour
    for ax, name, colour in zip(panels, (metric, "max_abs_error"), colours, strict=True):
        y = np.asarray(ds[name].values, dtype=float)
        order = np.argsort(x, kind="stable")
        ax.plot(x[order][ok[order]], y[order][ok[order]], "o-", color=colour, ms=4, lw=1.2)
        if (~ok).any():
            floor = np.nanmin(y[ok]) if ok.any() else 0.0
            ax.plot(x[~ok], np.full((~ok).sum(), floor), "x", color=_FAILED, ms=7, mew=1.5,
                    label="failed run")  # fmt: skip
            ax.legend(fontsize=8, frameon=False)
        ax.set_ylabel(_metric_label(name))
        if _logarithmic(y[ok]):
            ax.set_yscale("log")
        ax.grid(True, alpha=0.3)
    if _logarithmic(x):
        panels[1].set_xscale("log")
    base = ds[path].attrs.get("base_value")
    if isinstance(base, int | float | np.floating):
        for ax in panels:
            ax.axvline(float(base), color="black", ls=":", lw=1)
        panels[0].annotate(f"base {base:g}", (float(base), 1.0), xycoords=("data", "axes fraction"),
                           ha="left", va="top", fontsize=8, xytext=(3, -3),
                           textcoords="offset points")  # fmt: skip
    panels[1].set_xlabel(_path_label(ds, path))
    fig.suptitle(_title(ds), fontsize=10)
    return fig


def _edges(values: np.ndarray, log: bool) -> np.ndarray:
    """Cell edges around sorted centres (geometric midpoints on a log axis)."""
    v = np.log10(values) if log else np.asarray(values, dtype=float)
    if v.size == 1:
        mid = np.array([v[0] - 0.5, v[0] + 0.5])
    else:
        inner = 0.5 * (v[1:] + v[:-1])
        mid = np.concatenate([[2 * v[0] - inner[0]], inner, [2 * v[-1] - inner[-1]]])
    return 10.0**mid if log else mid


def _heat_map(ds: xr.Dataset, metric: str, dims: list[str]) -> Figure:
    from matplotlib.colors import LogNorm, Normalize

    # Over the observer's gains the adaptation gain L goes across, K up (as (62)-(63)).
    y_dim, x_dim = dims
    if set(dims) == {"compensator.K", "compensator.L"}:
        y_dim, x_dim = "compensator.K", "compensator.L"
    data = ds[metric].transpose(y_dim, x_dim)
    ok = (ds["status"] == "ok").transpose(y_dim, x_dim).values
    x = np.asarray(ds[x_dim].values, dtype=float)
    y = np.asarray(ds[y_dim].values, dtype=float)
    xo, yo = np.argsort(x), np.argsort(y)
    x, y = x[xo], y[yo]
    z = np.asarray(data.values, dtype=float)[np.ix_(yo, xo)]
    ok = ok[np.ix_(yo, xo)]
    xlog, ylog = _logarithmic(x), _logarithmic(y)
    fig = new_figure(6.8, 5.0)
    ax = fig.add_subplot()
    finite = z[ok & np.isfinite(z)]
    norm = Normalize()
    if finite.size and finite.min() > 0 and finite.max() / finite.min() > 20:
        norm = LogNorm(finite.min(), finite.max())
    from matplotlib import colormaps

    cmap = colormaps["viridis"].with_extremes(bad="#BBBBBB")  # a failed run's cell: grey
    mesh = ax.pcolormesh(_edges(x, xlog), _edges(y, ylog), np.where(ok, z, np.nan),
                         norm=norm, cmap=cmap, shading="flat")  # fmt: skip
    if finite.size:  # every run failed: no scale to show
        fig.colorbar(mesh, ax=ax, label=_metric_label(metric))
    if (~ok).any():
        gx, gy = np.meshgrid(x, y)
        ax.plot(gx[~ok], gy[~ok], "x", color=_FAILED, ms=6, mew=1.3, label="failed run (grey)")
    if finite.size:
        best = np.unravel_index(np.nanargmin(np.where(ok, z, np.nan)), z.shape)
        name = metric.upper() if metric == "itae" else metric
        where = f"{_short(x_dim)} = {x[best[1]]:.4g}, {_short(y_dim)} = {y[best[0]]:.4g}"
        ax.plot(x[best[1]], y[best[0]], "*", color="white", mec="black", ms=13,
                label=f"least {name}: {where}")  # fmt: skip
    bx, by = ds[x_dim].attrs.get("base_value"), ds[y_dim].attrs.get("base_value")
    if all(isinstance(b, int | float | np.floating) for b in (bx, by)):
        ax.plot(float(bx), float(by), "P", color="white", mec="black", ms=10,
                label=f"base: {_short(x_dim)} = {bx:.4g}, {_short(y_dim)} = {by:.4g}")  # fmt: skip
    if (x_dim, y_dim) == ("compensator.L", "compensator.K"):
        from frictionlab.analysis.design import design_from_damping

        lo, hi = _edges(x, xlog)[[0, -1]]
        grid = np.geomspace(lo, hi, 200) if xlog else np.linspace(lo, hi, 200)
        grid = grid[grid > 0]
        k = np.array([design_from_damping(1.0, math.sqrt(L)).K for L in grid])
        ax.plot(grid, k, "-", color="white", lw=2.4)
        ax.plot(grid, k, "--", color="black", lw=1.2, label="ζ = 1: K = 2√L, (62)–(63)")
    ax.set_xlim(*_edges(x, xlog)[[0, -1]])
    ax.set_ylim(*_edges(y, ylog)[[0, -1]])
    if xlog:
        ax.set_xscale("log")
    if ylog:
        ax.set_yscale("log")
    ax.set_xlabel(_path_label(ds, x_dim))
    ax.set_ylabel(_path_label(ds, y_dim))
    ax.set_title(_title(ds), fontsize=10)
    handles, labels = ax.get_legend_handles_labels()
    outside_legend(fig, handles, labels, ncol=2)
    return fig


def _monte_carlo(ds: xr.Dataset, metric: str, drawn: str) -> Figure:
    ok = ds["status"].values.ravel() == "ok"
    values = np.asarray(ds[metric].values, dtype=float).ravel()
    runs, failed = ok.size, int((~ok).sum())
    fig = new_figure(9.0, 4.0)
    hist, scatter = fig.subplots(1, 2)
    good = values[ok & np.isfinite(values)]
    if good.size:
        hist.hist(good, bins=min(50, max(5, int(math.sqrt(good.size)))), color=PALETTE[0],
                  edgecolor="white", linewidth=0.5)  # fmt: skip
        for q, style in ((50, "-"), (95, "--")):
            level = np.percentile(good, q)
            hist.axvline(level, color="black", ls=style, lw=1, label=f"{q} %: {level:.3g}")
        hist.legend(fontsize=8, frameon=False)
    hist.set_xlabel(_metric_label(metric))
    hist.set_ylabel("runs")
    hist.set_title(f"failure rate {failed}/{runs} = {100.0 * failed / runs:.1f} %", fontsize=9)
    x = np.asarray(ds[drawn].values, dtype=float).ravel()
    scatter.plot(x[ok], values[ok], ".", color=PALETTE[0], ms=4, alpha=0.7, label="ok")
    if failed:
        floor = np.nanmin(good) if good.size else 0.0
        scatter.plot(x[~ok], np.full(failed, floor), "x", color=_FAILED, ms=6,
                     label="failed run")  # fmt: skip
    scatter.set_xlabel(_path_label(ds, drawn) + ", drawn")
    scatter.set_ylabel(_metric_label(metric))
    scatter.legend(fontsize=8, frameon=False)
    for ax in (hist, scatter):
        ax.grid(True, alpha=0.3)
    fig.suptitle(_title(ds), fontsize=10)
    return fig
