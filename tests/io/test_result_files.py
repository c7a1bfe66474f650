"""Results out: CSV, netCDF, .mat, JSON; conversion to xarray and pandas; atomic writes."""

import json

import numpy as np
import pytest
import scipy.io
import xarray as xr

import frictionlab as fl
from frictionlab.io import (
    atomic_directory,
    atomic_path,
    save_result,
    to_pandas,
    to_xarray,
    write_metrics_json,
)
from frictionlab.io.results import read_trace
from frictionlab.sim.series import SERIES, UNITS

# The LuGre bristle state, then the adaptive observer's (issue 16, item 6), with units.
STATES = {"z": "rad", "compensator_w_hat": "rad/s", "compensator_a_c_hat": "rad/s²"}


@pytest.fixture(scope="module")
def lugre_result():
    return fl.simulate(fl.get_scenario("paper-lugre-62.8-adaptive"), t_end=0.2, dt=1e-6)


def test_series_and_containers(lugre_result):
    assert list(lugre_result.series) == [*SERIES, *STATES]
    frame = to_pandas(lugre_result)
    # Indexed by time (issue 10, item 7): t is the index, the other series the columns.
    assert list(frame.columns) == [*SERIES[1:], *STATES]
    assert frame.index.name == "t"
    np.testing.assert_array_equal(frame.index.to_numpy(), lugre_result.t)
    assert len(frame) == 201  # 0.2 s at 1 kHz, both ends
    # Selecting by seconds: samples 100..150 of a 1 kHz trace lie in [0.0995, 0.1505] s
    # (half a sample either side, clear of the rounding of k * 1e-3).
    assert len(frame.loc[0.0995:0.1505]) == 51
    assert frame.attrs["units"]["t"] == "s"
    assert frame.attrs["units"]["theta"] == "rad" and frame.attrs["units"]["u"] == "N·m"
    assert frame.attrs["metrics"]["itae"] == lugre_result.metrics.itae
    ds = to_xarray(lugre_result)
    assert ds["theta"].attrs["units"] == "rad"
    assert ds.attrs["metric_itae"] == pytest.approx(lugre_result.metrics.itae)
    with pytest.raises(ValueError):
        lugre_result["theta"][0] = 1.0  # read-only arrays


def test_e_is_rf_minus_theta(lugre_result):
    np.testing.assert_allclose(lugre_result["e"], lugre_result["r_f"] - lugre_result["theta"])


def test_file_round_trips(lugre_result, tmp_path):
    csv = save_result(lugre_result, tmp_path / "trace.csv")
    table = np.genfromtxt(csv, delimiter=",", names=True)
    np.testing.assert_allclose(table["theta"], lugre_result["theta"], rtol=1e-9, atol=1e-15)
    nc = save_result(lugre_result, tmp_path / "trace.nc")
    with xr.open_dataset(nc, engine="scipy") as ds:
        np.testing.assert_array_equal(ds["a_c_hat"].values, lugre_result["a_c_hat"])
    mat = scipy.io.loadmat(save_result(lugre_result, tmp_path / "trace.mat"))
    np.testing.assert_array_equal(mat["w"].ravel(), lugre_result["w"])
    units = mat["units"][0, 0]
    assert str(units["w"][0]) == "rad/s" and str(units["z"][0]) == "rad"
    with pytest.raises(ValueError, match="unknown result format"):
        save_result(lugre_result, tmp_path / "trace.xlsx")


@pytest.mark.parametrize("fmt", ["csv", "nc", "mat", "parquet"])
def test_each_format_reads_back_with_units(lugre_result, tmp_path, fmt):
    path = save_result(lugre_result, tmp_path / f"trace.{fmt}")
    stored = read_trace(path)
    names = [*SERIES, *STATES]
    assert list(stored.series) == names
    # Units: from the file for nc, mat and parquet; CSV has no units row, its columns
    # carry the schema's SI units and the blocks' declared ones by contract.
    assert stored.units == {n: {**UNITS, **STATES}[n] for n in names}
    for name in names:
        # CSV holds 10 significant digits (%.10g); the binary formats are exact.
        if fmt == "csv":
            np.testing.assert_allclose(
                stored.series[name], lugre_result[name], rtol=1e-9, atol=1e-300
            )
        else:
            np.testing.assert_array_equal(stored.series[name], lugre_result[name])
    if fmt != "csv":
        assert stored.metrics["itae"] == lugre_result.metrics.itae
        assert stored.metrics["a_c_hat_settling_time"] is None  # not settled by 0.2 s


def test_format_argument_overrides_the_suffix(lugre_result, tmp_path):
    path = save_result(lugre_result, tmp_path / "trace.dat", format="nc")
    assert path.read_bytes()[:3] == b"CDF"  # netCDF classic magic number
    with pytest.raises(ValueError, match="unknown result format 'xls'"):
        save_result(lugre_result, tmp_path / "trace.xls", format="xls")


def test_netcdf_is_the_default_above_the_stated_size():
    from frictionlab.io.results import CSV_MAX_VALUES, default_format

    # 20 s at 1 kHz, 12 series: 240 012 values -> CSV; 20 s at 100 kHz: 2.4e7 -> netCDF.
    assert default_format(20_001, 12) == "csv"
    assert default_format(2_000_001, 12) == "nc"
    assert default_format(CSV_MAX_VALUES, 1) == "csv"
    assert default_format(CSV_MAX_VALUES + 1, 1) == "nc"


def test_metrics_json_has_null_not_nan(tmp_path):
    path = write_metrics_json({"itae": 1.0, "a_c_hat_settling_time": None}, tmp_path / "m.json")
    assert json.loads(path.read_text()) == {"itae": 1.0, "a_c_hat_settling_time": None}
    with pytest.raises(ValueError, match="not finite"):
        write_metrics_json({"itae": float("nan")}, tmp_path / "bad.json")
    assert not (tmp_path / "bad.json").exists()


def test_failed_write_leaves_the_old_file(tmp_path):
    target = tmp_path / "data.txt"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_path(target) as tmp:
        tmp.write_text("half")
        raise RuntimeError("disk full")
    assert target.read_text() == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["data.txt"]


def test_failed_directory_write_leaves_the_old_folder(tmp_path):
    folder = tmp_path / "results"
    with atomic_directory(folder) as staging:
        (staging / "a.txt").write_text("first")
    with pytest.raises(RuntimeError), atomic_directory(folder) as staging:
        (staging / "a.txt").write_text("second")
        raise RuntimeError("crash half-way")
    assert (folder / "a.txt").read_text() == "first"
    with atomic_directory(folder) as staging:
        (staging / "b.txt").write_text("third")
    assert sorted(p.name for p in folder.iterdir()) == [".frictionlab-output", "b.txt"]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["results"]


def test_directory_swap_refuses_a_foreign_folder(tmp_path, monkeypatch):
    foreign = tmp_path / "thesis"
    (foreign / "chapters").mkdir(parents=True)
    (foreign / "notes.txt").write_text("precious")
    with pytest.raises(FileExistsError, match="not written by frictionlab"):
        with atomic_directory(foreign) as staging:
            (staging / "a.txt").write_text("x")
    assert (foreign / "notes.txt").read_text() == "precious"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["thesis"]  # no staging left
    monkeypatch.chdir(foreign / "chapters")
    for folder in (foreign / "chapters", foreign, tmp_path / "."):
        with pytest.raises(ValueError, match="current folder or one above"):
            with atomic_directory(folder):
                pass
    (tmp_path / "file").write_text("x")
    with pytest.raises(NotADirectoryError):
        with atomic_directory(tmp_path / "file"):
            pass
    empty = tmp_path / "empty"
    empty.mkdir()
    with atomic_directory(empty) as staging:  # an empty folder may be replaced
        (staging / "a.txt").write_text("x")
    assert (empty / "a.txt").exists()


def test_written_files_get_the_usual_modes(tmp_path):
    import os
    import stat

    umask = os.umask(0o022)
    try:
        with atomic_path(tmp_path / "f.txt") as tmp:
            tmp.write_text("x")
        with atomic_directory(tmp_path / "d") as staging:
            (staging / "g.txt").write_text("y")
    finally:
        os.umask(umask)
    # mkstemp/mkdtemp would leave 0600/0700; a plain open()/mkdir() gives 0644/0755.
    assert stat.S_IMODE((tmp_path / "f.txt").stat().st_mode) == 0o644
    assert stat.S_IMODE((tmp_path / "d").stat().st_mode) == 0o755


@pytest.mark.parametrize(
    ("method", "function"),
    [
        ("save", "frictionlab.io.save_result"),
        ("to_xarray", "frictionlab.io.to_xarray"),
        ("to_pandas", "frictionlab.io.to_pandas"),
        ("plot", "frictionlab.plotting.plot_result"),
    ],
)
def test_a_moved_conversion_says_where_it_went(lugre_result, method, function):
    # Issue 16, item 7: the result is data; its conversions are functions of io and
    # plotting, and the old method names point there.
    with pytest.raises(AttributeError, match=f"{method}.*{function}"):
        getattr(lugre_result, method)
    with pytest.raises(AttributeError, match="no attribute 'nonsense'"):
        lugre_result.nonsense  # noqa: B018
    assert not hasattr(lugre_result, "save")
