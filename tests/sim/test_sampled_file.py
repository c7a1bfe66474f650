"""A sampled reference read from a CSV or .mat column (``[reference] file = ..., column = ...``)."""

from pathlib import Path

import h5py
import numpy as np
import pytest
import scipy.io
from typer.testing import CliRunner

import frictionlab as fl
from frictionlab import ParameterError
from frictionlab.cli import app

ROOT = Path(__file__).resolve().parents[2]
BASE = (ROOT / "scenarios" / "my-axis-stribeck-fixed.toml").read_text()

# A ramp to 10 mrad and back, times in s, positions in rad.
T = [0.0, 0.5, 1.0, 1.5]
R = [0.0, 0.01, 0.01, 0.0]


def _scenario_text(reference: str) -> str:
    old = 'kind = "sine"\namplitude = 0.1\nfrequency = 0.5\n'
    assert old in BASE
    return BASE.replace(old, reference).replace("t_end = 4.0", "t_end = 1.5")


def _write_csv(path: Path, header: str = "t,pos", rows=None) -> Path:
    rows = rows if rows is not None else [f"{t},{r}" for t, r in zip(T, R, strict=True)]
    path.write_text("\n".join([header, *rows]) + "\n", encoding="utf-8")
    return path


@pytest.fixture()
def scenario_dir(tmp_path):
    folder = tmp_path / "study"
    folder.mkdir()
    _write_csv(folder / "ref.csv")
    scipy.io.savemat(folder / "ref.mat", {"time": np.array(T)[:, None], "pos": np.array(R)})
    # MATLAB v7.3 is HDF5 with column-major n×1 vectors stored as (1, n) datasets.
    with h5py.File(folder / "ref73.mat", "w") as fh:
        fh["time"] = np.array(T)[None, :]
        fh["pos"] = np.array(R)[None, :]
    return folder


@pytest.mark.parametrize(
    "reference",
    [
        'kind = "sampled"\nfile = "ref.csv"\ncolumn = "pos"\n',
        'kind = "sampled"\nfile = "ref.mat"\ncolumn = "pos"\ntime_column = "time"\n',
        'kind = "sampled"\nfile = "ref73.mat"\ncolumn = "pos"\ntime_column = "time"\n',
    ],
)
def test_file_reference_is_the_sampled_reference(scenario_dir, tmp_path, monkeypatch, reference):
    path = scenario_dir / "s.toml"
    path.write_text(_scenario_text(reference))
    # The relative path is found beside the scenario file, not in the current folder.
    monkeypatch.chdir(tmp_path)
    loaded = fl.load_scenario(Path("study") / "s.toml")
    assert loaded.reference == fl.Sampled.from_arrays(T, R)
    inline = fl.load_scenario(path).with_values({"reference": {"kind": "sampled", "t": T, "r": R}})
    assert fl.simulate(loaded).metrics == fl.simulate(inline).metrics


def test_the_cli_runs_a_file_reference(scenario_dir):
    path = scenario_dir / "s.toml"
    path.write_text(_scenario_text('kind = "sampled"\nfile = "ref.csv"\ncolumn = "pos"\n'))
    result = CliRunner().invoke(app, ["simulate", str(path), "--out", str(scenario_dir / "o")])
    assert result.exit_code == 0, result.output
    trace = np.genfromtxt(scenario_dir / "o" / "trace.csv", delimiter=",", names=True)
    # r is the linear interpolation of the file's samples: 5 mrad at t = 0.25 s.
    assert np.interp(0.25, trace["t"], trace["r"]) == pytest.approx(0.005, rel=1e-12)


def _fake_v73(path: Path) -> Path:
    # The 128-byte header of a MATLAB v7.3 (HDF5) file: text, subsystem offset, version
    # 0x0200 and the endian indicator "IM" (MATLAB's MAT-file format documentation).
    header = b"MATLAB 7.3 MAT-file, Platform: GLNXA64".ljust(116, b" ") + b"\0" * 8
    path.write_bytes(header + b"\x00\x02IM" + b"\0" * 64)
    return path


@pytest.mark.parametrize(
    ("setup", "reference", "message"),
    [
        (None, 'file = "missing.csv"\ncolumn = "pos"', "missing.csv does not exist"),
        (None, 'file = "ref.csv"\ncolumn = "p"', "missing column(s) p in the header (found: t,"),
        (None, 'file = "ref.csv"', "reference.column: missing"),
        (None, 'file = "ref.csv"\ncolumn = 3', "reference.column: must be a string (got 3)"),
        (None, 'file = "ref.csv"\ncolumn = "pos"\nt = [0.0, 1.0]', "unknown parameter beside"),
        (None, 'file = "ref.mat"\ncolumn = "pos"', "missing variable(s) t (found: time, pos)"),
        (lambda d: _write_csv(d / "bad.csv", rows=["0,0", "0.5,abc"]), 'file = "bad.csv"\n'
         'column = "pos"', "bad.csv:3: column 'pos' holds 'abc', not a number"),
        (lambda d: _write_csv(d / "bad.csv", rows=["0,0", "0.5"]), 'file = "bad.csv"\n'
         'column = "pos"', "bad.csv:3: 1 fields, the header has 2"),
        (lambda d: _write_csv(d / "bad.csv", rows=["0,0", "0.5,nan"]), 'file = "bad.csv"\n'
         'column = "pos"', "column 'pos' holds a non-finite value (nan) at sample 2"),
        (lambda d: _write_csv(d / "bad.csv", rows=["0,0", "0,1"]), 'file = "bad.csv"\n'
         'column = "pos"', "sample times must be strictly increasing"),
        (lambda d: _write_csv(d / "bad.csv", rows=["0,0"]), 'file = "bad.csv"\n'
         'column = "pos"', "needs at least two samples"),
        (lambda d: (d / "bad.csv").write_bytes(b"t,pos\n0,\xff\n"), 'file = "bad.csv"\n'
         'column = "pos"', "not a UTF-8 text file"),
        (lambda d: (d / "bad.mat").write_text("t,pos\n"), 'file = "bad.mat"\n'
         'column = "pos"', "cannot read as a MATLAB .mat file"),
        (lambda d: _fake_v73(d / "bad.mat"), 'file = "bad.mat"\ncolumn = "pos"',
         "cannot read as a MATLAB .mat file"),
        (lambda d: scipy.io.savemat(d / "bad.mat", {"t": np.eye(3), "pos": np.ones(3)}),
         'file = "bad.mat"\ncolumn = "pos"', "variable 't' is a (3, 3) matrix, not a vector"),
        (lambda d: (d / "ref.xlsx").write_text(""), 'file = "ref.xlsx"\ncolumn = "pos"',
         "unknown format '.xlsx'; use a .csv or .mat file"),
    ],
)  # fmt: skip
def test_malformed_files_are_refused_clearly(scenario_dir, setup, reference, message):
    if setup is not None:
        setup(scenario_dir)
    path = scenario_dir / "s.toml"
    path.write_text(_scenario_text(f'kind = "sampled"\n{reference}\n'))
    with pytest.raises(ParameterError) as info:
        fl.load_scenario(path)
    assert str(info.value).startswith(f"{path}: reference.")
    assert message in str(info.value)
    # The command line says the same, with exit status 2 and no traceback.
    result = CliRunner().invoke(app, ["simulate", str(path), "--out", str(scenario_dir / "o")])
    assert result.exit_code == 2
    assert message in result.output and "Traceback" not in result.output


def test_truncated_mat73_file_is_a_parameter_error(tmp_path):
    # Issue 20: h5py's OSError came through Sampled.from_file (now io.read_sampled).
    path = tmp_path / "ref.mat"
    with h5py.File(path, "w") as fh:
        fh["t"] = np.linspace(0.0, 1.0, 2000)[None, :]
        fh["pos"] = np.zeros((1, 2000))
    path.write_bytes(path.read_bytes()[:3000])
    with pytest.raises(ParameterError, match=r"ref.mat: cannot read as a MATLAB v7.3"):
        fl.io.read_sampled(path, column="pos")


def test_from_dict_takes_samples_and_points_a_file_to_io(scenario_dir):
    # Issue 16, item 7: sim reads no file (io.load_scenario and io.read_sampled do), so a
    # file reference handed to Scenario.from_dict is refused with where to read it.
    data = fl.get_scenario("paper-coulomb-62.8-none").model_dump()
    data["reference"] = {"kind": "sampled", "file": str(scenario_dir / "ref.csv"), "column": "pos"}
    with pytest.raises(ParameterError, match=r"reference.file: .*frictionlab.io.load_scenario"):
        fl.Scenario.from_dict(data)
    sampled = fl.io.read_sampled(scenario_dir / "ref.csv", "pos")
    assert sampled == fl.Sampled(t=tuple(T), r=tuple(R))
    data["reference"] = sampled.model_dump()
    assert fl.Scenario.from_dict(data).reference == sampled
