"""Reading measured logs: formats, column mapping, and one test per malformed case."""

import h5py
import numpy as np
import pytest
from scipy.io import savemat

from frictionlab.io.logs import AXES, LogError, parse_columns, read_log

COLUMNS = "time=t,position=q,input=v"


def write_csv(path, rows, header="t,q,v", sep=","):
    lines = [header.replace(",", sep)] + [sep.join(str(x) for x in row) for row in rows]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def good_rows(n=10, ts=0.001):
    return [(k * ts, 0.01 * k, 0.5 * (-1) ** k) for k in range(n)]


@pytest.mark.parametrize("sep", [",", ";", "\t", "|", " "], ids=["comma", "semicolon", "tab",
                                                              "pipe", "space"])  # fmt: skip
def test_delimiter_is_sniffed(tmp_path, sep):
    path = write_csv(tmp_path / "log.csv", good_rows(), sep=sep)
    log = read_log(path, COLUMNS, input_gain=2.0)
    np.testing.assert_allclose(log.t, np.arange(10) * 0.001)
    np.testing.assert_allclose(log.input, 2.0 * 0.5 * (-1.0) ** np.arange(10))  # u = gain·column
    assert log.sample_time == pytest.approx(0.001, rel=1e-12)


def test_only_mapped_columns_are_read_and_extra_columns_may_be_text(tmp_path):
    rows = [(k * 0.01, "label", k, 1.0) for k in range(5)]
    path = write_csv(tmp_path / "log.csv", rows, header="t,note,q,v")
    log = read_log(path, COLUMNS)
    np.testing.assert_array_equal(log.position, np.arange(5.0))


def test_axis_units_are_attached(tmp_path):
    path = write_csv(tmp_path / "log.csv", good_rows())
    assert read_log(path, COLUMNS, axis="linear").axis.force == "N"
    assert read_log(path, COLUMNS).axis == AXES["rotary"]
    assert AXES["rotary"].inertia == "kg·m²" and AXES["linear"].viscous == "N·s/m"


def test_mat_v5(tmp_path):
    path = tmp_path / "log.mat"
    savemat(path, {"t": np.arange(5.0)[:, None] * 0.1, "q": np.arange(5.0), "v": np.ones(5)})
    log = read_log(path, COLUMNS, input_gain=3.0)
    np.testing.assert_allclose(log.input, 3.0)


def test_mat_v73_hdf5(tmp_path):
    # MATLAB v7.3 stores a n×1 column vector as a (1, n) HDF5 dataset (column-major).
    path = tmp_path / "log73.mat"
    with h5py.File(path, "w") as fh:
        fh["t"] = (np.arange(6.0) * 0.5)[None, :]
        fh["q"] = np.arange(6.0)[None, :]
        fh["v"] = np.full((1, 6), 2.0)
    log = read_log(path, COLUMNS)
    np.testing.assert_allclose(log.t, np.arange(6.0) * 0.5)
    assert log.sample_time == 0.5


def test_mat_v73_missing_variable_lists_the_variables(tmp_path):
    path = tmp_path / "log73.mat"
    with h5py.File(path, "w") as fh:
        fh["t"] = np.arange(3.0)[None, :]
        fh["qm"] = np.arange(3.0)[None, :]
    with pytest.raises(LogError, match=r"missing variable\(s\) q, v \(found: qm, t\)"):
        read_log(path, COLUMNS)


# --- malformed logs: each its own error ------------------------------------------------


def test_missing_csv_column_lists_the_header(tmp_path):
    path = write_csv(tmp_path / "log.csv", good_rows(), header="t,pos,v")
    with pytest.raises(LogError, match=r"missing column\(s\) q in the header \(found: t, pos, v\)"):
        read_log(path, COLUMNS)


def test_missing_mat_variable_lists_the_variables(tmp_path):
    path = tmp_path / "log.mat"
    savemat(path, {"t": np.arange(3.0), "qm": np.arange(3.0), "vir": np.arange(3.0)})
    with pytest.raises(LogError, match=r"missing variable\(s\) q, v \(found: t, qm, vir\)"):
        read_log(path, COLUMNS)


def test_non_monotonic_time_names_the_line(tmp_path):
    rows = good_rows()
    rows[6], rows[7] = rows[7], rows[6]  # data row 7 (file line 8) goes back in time
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:9: time is not increasing"):
        read_log(path, COLUMNS)


def test_non_uniform_time_states_the_tolerance(tmp_path):
    rows = good_rows()
    rows[5] = (0.00505, *rows[5][1:])  # 5 % late: steps 1.05 and 0.95 ms around it
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:7: non-uniform time: step 0.00105 s.*"
                                       r"allowed deviation 0.01 of it"):  # fmt: skip
        read_log(path, COLUMNS)
    # A looser stated tolerance accepts it; so does a log that need not be uniform.
    assert read_log(path, COLUMNS, time_tolerance=0.1).n_samples == 10
    assert read_log(path, COLUMNS, uniform=False).n_samples == 10


def test_gap_names_the_line_and_the_missing_samples(tmp_path):
    rows = [r for k, r in enumerate(good_rows(20)) if k not in (8, 9, 10)]  # 3 rows lost
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:10: gap in time: 0.004 s .* about 3 sample"):
        read_log(path, COLUMNS)


def test_nan_names_the_line_and_column(tmp_path):
    rows = good_rows()
    rows[3] = (rows[3][0], "nan", rows[3][2])
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:5: column 'q' holds NaN"):
        read_log(path, COLUMNS)


def test_empty_cell_is_reported_like_nan(tmp_path):
    rows = good_rows()
    rows[2] = (rows[2][0], rows[2][1], "")
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:4: column 'v' holds NaN or an empty cell"):
        read_log(path, COLUMNS)


def test_nan_in_mat_names_the_row(tmp_path):
    path = tmp_path / "log.mat"
    q = np.arange(5.0)
    q[2] = np.nan
    savemat(path, {"t": np.arange(5.0), "q": q, "v": np.ones(5)})
    with pytest.raises(LogError, match=r"row 3: column 'q' holds NaN"):  # 1-based, as MATLAB
        read_log(path, COLUMNS)


def test_text_cell_names_the_line_and_column(tmp_path):
    rows = good_rows()
    rows[4] = (rows[4][0], "1.2.3", rows[4][2])
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:6: column 'q' holds '1.2.3', not a number"):
        read_log(path, COLUMNS)


def test_duplicated_rows_are_refused_with_the_repair_named(tmp_path):
    rows = good_rows()
    rows.insert(4, rows[3])  # line 6 repeats line 5
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:6: duplicated row \(same as line 5\).*"
                                       r"--drop-duplicates"):  # fmt: skip
        read_log(path, COLUMNS)


def test_drop_duplicates_is_an_opt_in_stated_repair(tmp_path):
    rows = good_rows()
    rows.insert(4, rows[3])
    path = write_csv(tmp_path / "log.csv", rows)
    log = read_log(path, COLUMNS, drop_duplicates=True)
    assert log.n_samples == 10
    np.testing.assert_allclose(log.t, np.arange(10) * 0.001)
    assert log.repairs == ("dropped 1 duplicated row(s): line 6",)


def test_repeated_time_with_other_values_is_not_repaired(tmp_path):
    rows = good_rows()
    rows.insert(4, (rows[3][0], 99.0, 0.0))  # same time as line 5, other values
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError, match=r"log.csv:6: time .* repeats line 5 with different"):
        read_log(path, COLUMNS, drop_duplicates=True)


def test_too_few_samples(tmp_path):
    path = write_csv(tmp_path / "log.csv", good_rows(3))
    with pytest.raises(LogError, match=r"too few samples: 3; at least 5"):
        read_log(path, COLUMNS, min_samples=5)


@pytest.mark.parametrize("gain", [0.0, float("inf"), float("nan")])
def test_out_of_range_gain_is_refused_with_its_limit(tmp_path, gain):
    path = write_csv(tmp_path / "log.csv", good_rows())
    with pytest.raises(LogError, match=r"--input-gain must be a finite, non-zero number"):
        read_log(path, COLUMNS, input_gain=gain)


@pytest.mark.parametrize("tolerance", [0.0, 0.5, -1.0])
def test_out_of_range_time_tolerance_is_refused(tmp_path, tolerance):
    path = write_csv(tmp_path / "log.csv", good_rows())
    with pytest.raises(LogError, match=r"time tolerance must be in \(0, 0.5\)"):
        read_log(path, COLUMNS, time_tolerance=tolerance)


def test_unequal_mat_lengths(tmp_path):
    path = tmp_path / "log.mat"
    savemat(path, {"t": np.arange(5.0), "q": np.arange(4.0), "v": np.ones(5)})
    with pytest.raises(LogError, match=r"different lengths \(t 5, q 4, v 5\)"):
        read_log(path, COLUMNS)


def test_ragged_csv_row(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t,q,v\n0,0,0\n0.001,0,0,7\n")
    with pytest.raises(LogError, match=r"log.csv:3: 4 fields, the header has 3"):
        read_log(path, COLUMNS)


@pytest.mark.parametrize(
    ("spec", "message"),
    [
        ("time=t,input=v", "exactly one of position=NAME or velocity=NAME"),
        ("time=t,position=q,velocity=w", "exactly one of position=NAME or velocity=NAME"),
        ("position=q,input=v", "time=NAME is required"),
        ("time=t,position=q,torque=v", "unknown role 'torque'; allowed: time, position"),
        ("time=t,position", "'position' is not ROLE=NAME"),
        ("time=t,position=,input=v", "role 'position' has an empty column name"),
        ("time=t,time=s,position=q", "role 'time' is given twice"),
    ],
)
def test_column_mapping_errors(spec, message):
    with pytest.raises(LogError, match=message):
        parse_columns(spec)


def test_unknown_axis(tmp_path):
    path = write_csv(tmp_path / "log.csv", good_rows())
    with pytest.raises(LogError, match=r"unknown axis 'prismatic'; allowed: rotary, linear"):
        read_log(path, COLUMNS, axis="prismatic")


def test_the_emps_record_reads_with_its_published_shape(emps_path):
    # README of the data: 24841 samples at 1 kHz, gtau = 35.15065188 N/V.
    log = read_log(emps_path, "time=t,position=qm,input=vir", input_gain=35.15065188,
                   axis="linear")  # fmt: skip
    assert log.n_samples == 24841
    assert log.sample_time == pytest.approx(1e-3, rel=1e-9)


# --- issue 20, item 5: inputs that ended in a traceback or were accepted though meaningless


def truncated_mat73(path):
    """A MATLAB v7.3 (HDF5) log cut in half, as a copy interrupted on its way."""
    with h5py.File(path, "w") as fh:
        for name in ("t", "q", "v"):
            fh[name] = np.arange(2000.0)[None, :]
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    return path


def test_truncated_mat73_is_a_log_error_naming_the_file(tmp_path):
    path = truncated_mat73(tmp_path / "cut.mat")
    with pytest.raises(LogError, match=r"cut.mat: cannot read as a MATLAB v7.3 \(HDF5\) file, "
                                       r"it is truncated or damaged"):  # fmt: skip
        read_log(path, COLUMNS)


@pytest.mark.parametrize("name", [1.5, None, True])
def test_a_column_name_that_is_no_string_nor_index_is_refused_with_the_role(tmp_path, name):
    # issue 20 item 5: a TypeError once; an int is a 0-based index (issue 17), a bool is not
    path = write_csv(tmp_path / "log.csv", good_rows())
    with pytest.raises(LogError, match=r"role 'time' needs a column name \(a string\); got "):
        read_log(path, {"time": name, "position": "q"})


def test_an_integer_column_name_is_a_column_index(tmp_path):
    path = write_csv(tmp_path / "log.csv", good_rows())
    by_name = read_log(path, COLUMNS)
    by_index = read_log(path, {"time": 0, "position": "q", "input": "v"})
    np.testing.assert_array_equal(by_index.t, by_name.t)


@pytest.mark.parametrize(
    ("spec", "roles"),
    [("time=t,position=t,input=t", "time and position and input"),
     ("time=t,position=q,input=q", "position and input")],
)  # fmt: skip
def test_one_column_for_two_roles_is_refused(spec, roles):
    with pytest.raises(LogError, match=rf"column '\w' is given for {roles}; each role needs"):
        parse_columns(spec)


@pytest.mark.parametrize("where", ["mapped", "unmapped"])
def test_nul_byte_in_a_data_line_is_refused_with_its_line(tmp_path, where):
    # Line 5 (the header is line 1) gets a NUL byte; pandas skipped it silently in a
    # column that is not read.
    rows = [(*row, "note") for row in good_rows()]
    path = write_csv(tmp_path / "log.csv", rows, header="t,q,v,remark")
    lines = path.read_text(encoding="utf-8").split("\n")
    lines[4] = lines[4] + "\0" if where == "unmapped" else lines[4].replace(",", "\0,", 1)
    path.write_text("\n".join(lines), encoding="utf-8")
    with pytest.raises(LogError, match=r"log.csv:5: a NUL byte \(\\x00\); a text CSV holds none"):
        read_log(path, COLUMNS)


def test_time_in_messages_is_a_plain_number(tmp_path):
    # Not numpy's repr (np.float64(0.002)).
    rows = good_rows(6)
    rows[3] = (0.001, *rows[3][1:])
    path = write_csv(tmp_path / "log.csv", rows)
    with pytest.raises(LogError) as info:
        read_log(path, COLUMNS)
    assert "(t = 0.001 s after 0.002 s)" in str(info.value) and "np." not in str(info.value)


def test_nul_byte_in_a_whitespace_separated_log_is_refused(tmp_path):
    path = write_csv(tmp_path / "log.txt", good_rows(), sep=" ")
    lines = path.read_text(encoding="utf-8").split("\n")
    lines[6] += " \0"
    path.write_text("\n".join(lines), encoding="utf-8")
    with pytest.raises(LogError, match=r"log.txt:7: a NUL byte"):
        read_log(path, COLUMNS)
