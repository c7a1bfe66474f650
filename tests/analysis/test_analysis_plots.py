"""Figures are written atomically as PNG and SVG; no pyplot at import time."""

import os
import subprocess
import sys

import numpy as np
import pytest

from frictionlab.analysis import decay_rate_curve, exponential_bound_tradeoff
from frictionlab.plotting.analysis import (
    decay_rate_figure,
    plot_decay_rate_curve,
    plot_exponential_bound_tradeoff,
)


def test_decay_figure_files(tmp_path):
    curve = decay_rate_curve(72.0, 1296.0, np.geomspace(1e-3, 1.0, 12), n_random=3, n_intervals=500)
    written = plot_decay_rate_curve(curve, tmp_path)
    assert sorted(p.name for p in written) == ["decay_rate.png", "decay_rate.svg"]
    assert (tmp_path / "decay_rate.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert b"<svg" in (tmp_path / "decay_rate.svg").read_bytes()[:2000]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["decay_rate.png", "decay_rate.svg"]


def test_tradeoff_figure_files(tmp_path):
    deltas, M = exponential_bound_tradeoff(72.0, 1296.0, n=10)
    written = plot_exponential_bound_tradeoff(deltas, M, 29.0, tmp_path / "sub")
    assert all(p.stat().st_size > 1000 for p in written)


def test_import_does_not_load_pyplot():
    code = "import sys, frictionlab.analysis; print('matplotlib.pyplot' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_paper_55_is_not_drawn_as_a_rate_of_e():
    # (55) bounds the injected operator A_σ + L_σC, not e: at τ = 2 s it is 33.86 1/s
    # against 33.52 for e (docs/analysis.md), so it must not share the axis of ‖e‖.
    curve = decay_rate_curve(72.0, 1296.0, np.geomspace(1e-2, 2.0, 8), n_random=0)
    fig = decay_rate_figure(curve)
    by_label = {ax.get_ylabel(): ax for ax in fig.axes}
    e_axis = by_label["decay rate of ‖e(t)‖ (1/s)"]
    assert not any("(55)" in line.get_label() for line in e_axis.get_lines())
    (other,) = [ax for ax in fig.axes if ax is not e_axis]
    assert any("(55)" in line.get_label() for line in other.get_lines())
    assert "not a bound on the rate of e" in other.get_title()
    # What the lower panel shows is consistent: (55) below the injected operator's rate.
    ok = np.isfinite(curve.injected_bound)
    assert ok.any() and np.all(curve.injected_bound[ok] <= curve.injected_periodic[ok] + 1e-9)


def test_figure_files_get_the_umask_mode(tmp_path):
    deltas, M = exponential_bound_tradeoff(72.0, 1296.0, n=10)
    old = os.umask(0o027)  # a plain open() would give 0o640
    try:
        written = plot_exponential_bound_tradeoff(deltas, M, 29.0, tmp_path)
    finally:
        os.umask(old)
    assert [p.stat().st_mode & 0o777 for p in written] == [0o640, 0o640]


def test_a_figure_whose_svg_fails_leaves_the_old_png(tmp_path, monkeypatch):
    from matplotlib.figure import Figure

    deltas, M = exponential_bound_tradeoff(72.0, 1296.0, n=10)
    (tmp_path / "exponential_bound.png").write_bytes(b"old")
    real = Figure.savefig

    def savefig(self, fname, *args, format=None, **kwargs):
        if format == "svg":
            raise OSError("disk full")
        return real(self, fname, *args, format=format, **kwargs)

    monkeypatch.setattr(Figure, "savefig", savefig)
    with pytest.raises(OSError, match="disk full"):
        plot_exponential_bound_tradeoff(deltas, M, 29.0, tmp_path)
    assert (tmp_path / "exponential_bound.png").read_bytes() == b"old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["exponential_bound.png"]
