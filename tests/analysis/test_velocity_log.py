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


@pytest.mark.parametrize(
    "content",
    [
        "t,w\n0,1\n".encode("utf-16"),  # UTF-16 with its BOM ff fe
        bytes(range(128, 256)) * 4,  # bytes that are no UTF-8 text
    ],
    ids=["utf-16", "binary"],
)
def test_non_utf8_csv_is_a_velocity_log_error(tmp_path, content):
    path = tmp_path / "log.csv"
    path.write_bytes(content)
    with pytest.raises(VelocityLogError, match="not a UTF-8 text file"):
        read_velocity_log(path)


def test_utf8_bom_is_accepted(tmp_path):
    path = tmp_path / "log.csv"
    path.write_bytes(b"\xef\xbb\xbft,w\n0,1\n1,-1\n")  # UTF-8 BOM, as spreadsheet programs write
    t, w = read_velocity_log(path)
    np.testing.assert_array_equal(w, [1.0, -1.0])


def test_a_folder_is_not_called_missing(tmp_path):
    with pytest.raises(VelocityLogError, match="is a directory"):
        read_velocity_log(tmp_path)
