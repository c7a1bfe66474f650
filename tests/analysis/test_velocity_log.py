"""Reading (t, w) from the CSV written by `frictionlab simulate` and from .mat files."""

import numpy as np
import pytest
from scipy.io import savemat

from frictionlab.analysis import VelocityLogError, read_velocity_log

TRACE_HEADER = "t,r,r_f,theta,w,w_hat,a_c_hat,friction,friction_hat,u,e"  # simulate's trace.csv


def test_reads_trace_csv(tmp_path):
    path = tmp_path / "trace.csv"
    rows = [TRACE_HEADER] + [f"{k * 0.1},0,0,0,{(-1) ** k * k},0,0,0,0,0,0" for k in range(5)]
    path.write_text("\n".join(rows) + "\n")
    t, w = read_velocity_log(path)
    np.testing.assert_allclose(t, [0, 0.1, 0.2, 0.3, 0.4])
    np.testing.assert_allclose(w, [0, -1, 2, -3, 4])


def test_reads_mat(tmp_path):
    path = tmp_path / "log.mat"
    savemat(path, {"t": np.linspace(0, 1, 5)[:, None], "w": np.arange(5.0)})
    t, w = read_velocity_log(path)
    assert t.shape == (5,) and w.shape == (5,)


def test_missing_file_and_columns(tmp_path):
    with pytest.raises(VelocityLogError, match="no such file"):
        read_velocity_log(tmp_path / "absent.csv")
    path = tmp_path / "bad.csv"
    path.write_text("time,velocity\n0,1\n1,2\n")
    with pytest.raises(VelocityLogError, match="missing column.*t, w"):
        read_velocity_log(path)
    mat = tmp_path / "bad.mat"
    savemat(mat, {"t": np.arange(3.0)})
    with pytest.raises(VelocityLogError, match="missing variable.*w"):
        read_velocity_log(mat)
