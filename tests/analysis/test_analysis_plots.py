"""Figures are written atomically as PNG and SVG; no pyplot at import time."""

import subprocess
import sys

import numpy as np

from frictionlab.analysis import decay_rate_curve, exponential_bound_tradeoff
from frictionlab.analysis.plots import plot_exponential_bound_tradeoff


def test_decay_figure_files(tmp_path):
    curve = decay_rate_curve(72.0, 1296.0, np.geomspace(1e-3, 1.0, 12), n_random=3, n_intervals=500)
    written = curve.plot(tmp_path)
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
