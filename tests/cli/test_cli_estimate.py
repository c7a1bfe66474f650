"""The ``estimate`` command on the EMPS record and on bad input."""

import json
import re

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from frictionlab.cli import app

runner = CliRunner()

# The benchmark authors' symmetric IDIM-LS identification of EMPS (kg, N·s/m, N, N), and
# the record's drive gain gtau (N/V): the same numbers, and source, as tests/estimation/
# test_emps.py (test modules do not import each other under --import-mode=importlib).
PUBLISHED = {"inertia": 95.1089, "viscous": 203.5034, "coulomb": 20.3935, "offset": -3.1648}
EMPS_ARGS = ["--columns", "time=t,position=qm,input=vir", "--input-gain", "35.15065188",
             "--axis", "linear"]  # fmt: skip


@pytest.fixture(scope="module")
def emps_run(emps_path, tmp_path_factory):
    out = tmp_path_factory.mktemp("emps") / "estimate"
    result = runner.invoke(app, ["estimate", str(emps_path), *EMPS_ARGS, "--out", str(out),
                                 "--json"])  # fmt: skip
    assert result.exit_code == 0, result.output
    return out, result


def test_json_on_stdout_is_estimates_json(emps_run):
    out, result = emps_run
    assert json.loads(result.stdout) == json.loads((out / "estimates.json").read_text())


def test_estimates_json_keys_units_and_values(emps_run):
    out, _ = emps_run
    data = json.loads((out / "estimates.json").read_text(encoding="utf-8"))
    assert {"least_squares", "adaptive", "multi_parameter", "friedland_park"} <= set(data)
    assert set(data["least_squares"]) == {"inertia", "coulomb", "viscous", "offset"}
    assert set(data["multi_parameter"]) == {"coulomb", "viscous", "offset"}
    assert set(data["adaptive"]) == set(data["friedland_park"]) == {"coulomb"}
    units = {"inertia": "kg", "coulomb": "N", "viscous": "N·s/m", "offset": "N"}  # linear axis
    for method in ("least_squares", "adaptive", "multi_parameter", "friedland_park"):
        for term, entry in data[method].items():
            assert set(entry) == {"value", "std", "unit"}
            assert entry["unit"] == units[term]
            assert entry["std"] >= 0
    for term, value in PUBLISHED.items():  # the 3 % criterion
        assert data["least_squares"][term]["value"] == pytest.approx(value, rel=0.03)
    for term in ("coulomb", "viscous"):  # and 10 % of least squares for the observer
        mp, ls = data["multi_parameter"][term]["value"], data["least_squares"][term]["value"]
        assert mp == pytest.approx(ls, rel=0.10)
    # The settings used are recorded: columns, gain, axis, differentiation, gains.
    assert data["log"]["columns"] == {"time": "t", "position": "qm", "input": "vir"}
    assert data["log"]["input_gain"] == 35.15065188 and data["log"]["axis"] == "linear"
    assert data["settings"]["differentiation"]["method"] == "butterworth"
    # The authors' 100 Hz design; reported: the pair's -3 dB point (tests/estimation/
    # test_derivatives.py checks it against the frequency response).
    assert data["settings"]["differentiation"]["design_cutoff_hz"] == 100.0
    assert data["settings"]["differentiation"]["cutoff_hz"] == pytest.approx(90.146, rel=1e-4)
    gains = data["settings"]["observers"]["gains"]
    # Defaults: settling time 5 % of 24.84 s; K = 2·6/T, L = (6/T)² by (62)-(63), (66).
    assert gains["settling_time_s"] == pytest.approx(0.05 * 24.84)
    assert gains["K_per_s"] == pytest.approx(12 / (0.05 * 24.84))
    assert gains["L_per_s2"] == pytest.approx((6 / (0.05 * 24.84)) ** 2)
    assert data["diagnostics"]["least_squares"]["condition_number"] > 1
    assert 0 < data["diagnostics"]["least_squares"]["force_reconstruction_error"] < 0.05


def test_series_files_carry_units(emps_run):
    out, _ = emps_run
    header = (out / "estimates_over_time.csv").read_text(encoding="utf-8").split("\n", 1)[0]
    names = header.split(",")
    assert names[:5] == ["t [s]", "position [m]", "velocity [m/s]", "acceleration [m/s²]",
                         "input [N]"]  # fmt: skip
    assert "multi_parameter_viscous [N·s/m]" in names and "adaptive_F_hat [N]" in names
    table = np.loadtxt(out / "estimates_over_time.csv", delimiter=",", skiprows=1)
    assert table.shape == (24841, len(names))  # every sample: the log is below 50 000
    with xr.open_dataset(out / "estimates_over_time.nc", engine="scipy") as ds:
        assert ds["multi_parameter_viscous"].attrs["units"] == "N s/m"
        assert ds.attrs["axis"] == "linear"
        np.testing.assert_allclose(ds["multi_parameter_viscous"].values,
                                   table[:, names.index("multi_parameter_viscous [N·s/m]")],
                                   rtol=1e-9)  # fmt: skip


def svg_texts(path):
    return [
        re.sub(r"\s+", " ", t)
        for t in re.findall(r"<text[^>]*>([^<]*)</text>", path.read_text(encoding="utf-8"))
    ]


def svg_ids(path):
    return re.findall(r'<g id="([^"]+)"', path.read_text(encoding="utf-8"))


def test_friction_figure_content(emps_run):
    out, _ = emps_run
    svg = out / "friction_vs_velocity.svg"
    texts = svg_texts(svg)
    assert "velocity q' (m/s)" in texts and "friction force (N)" in texts
    # 24841 samples less the border, 56 at each end (five periods of 90.15 Hz).
    assert any(t.startswith("measured u − J q'' (24729 samples)") for t in texts)
    models = sorted(i for i in svg_ids(svg) if i.startswith("model-"))
    assert models == ["model-adaptive", "model-friedland_park", "model-least_squares",
                      "model-multi_parameter"]  # fmt: skip
    assert (out / "friction_vs_velocity.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_estimates_figure_content(emps_run):
    out, _ = emps_run
    svg = out / "estimates_over_time.svg"
    texts = svg_texts(svg)
    for label in ("time t (s)", "Coulomb level (N)", "viscous coefficient (N·s/m)", "offset (N)"):
        assert label in texts
    ids = svg_ids(svg)
    coulomb = sorted(i for i in ids if i.startswith("estimate-") and i.endswith("-coulomb"))
    assert coulomb == [
        "estimate-adaptive-coulomb",
        "estimate-friedland_park-coulomb",
        "estimate-least_squares-coulomb",
        "estimate-multi_parameter-coulomb",
    ]
    viscous = sorted(i for i in ids if i.endswith("-viscous"))  # only LS and multi-parameter
    assert viscous == ["estimate-least_squares-viscous", "estimate-multi_parameter-viscous"]


def test_fixed_inertia_and_one_observer(emps_path, tmp_path):
    out = tmp_path / "fixed"
    result = runner.invoke(
        app,
        [
            "estimate",
            str(emps_path),
            *EMPS_ARGS,
            "--inertia",
            "95.1089",
            "--observers",
            "multi-parameter",
            "--out",
            str(out),
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads((out / "estimates.json").read_text(encoding="utf-8"))
    assert data["least_squares"]["inertia"] == {"value": 95.1089, "std": 0.0, "unit": "kg"}
    assert "adaptive" not in data and "multi_parameter" in data
    assert data["settings"]["observers"]["J"] == 95.1089
    assert "least_squares" in result.stdout and "multi_parameter" in result.stdout


def test_wrong_mat_variable_lists_the_variables(emps_path, tmp_path):
    result = runner.invoke(
        app,
        [
            "estimate",
            str(emps_path),
            "--columns",
            "time=t,position=q,input=vir",
            "--out",
            str(tmp_path / "o"),
        ],
    )
    assert result.exit_code == 2
    assert "missing variable(s) q (found: gtau, kp, kv, qg, qm, t, vir)" in result.output
    assert not (tmp_path / "o").exists()


def test_gain_beyond_the_discretisation_limit_is_refused(emps_path, tmp_path):
    # K·Ts <= 2 (the streaming observers' limit): K = 3000 1/s at Ts = 1 ms is 3.
    result = runner.invoke(app, ["estimate", str(emps_path), *EMPS_ARGS, "--K", "3000",
                                 "--out", str(tmp_path / "o")])  # fmt: skip
    assert result.exit_code == 2
    assert "K·Ts = 3 exceeds 2" in result.output


def test_cutoff_above_nyquist_is_refused(emps_path, tmp_path):
    result = runner.invoke(app, ["estimate", str(emps_path), *EMPS_ARGS, "--cutoff", "600",
                                 "--out", str(tmp_path / "o")])  # fmt: skip
    assert result.exit_code == 2
    assert "--cutoff must be in (0, 500) Hz" in result.output


def one_way_csv(path):
    """A semicolon-separated log that only moves forwards: offset and Coulomb inseparable."""
    t = np.arange(3000) * 1e-3
    q = 0.5 * t + 0.02 * np.sin(2 * np.pi * 0.8 * t)  # speed 0.5 ± 0.1, always > 0
    v = np.gradient(q, t)
    u = 2.0 * np.gradient(v, t) + 0.3 + 0.1 * v + 0.05
    rows = "\n".join(f"{a:.6f};{b:.9f};{c:.9f}" for a, b, c in zip(t, q, u, strict=True))
    path.write_text("time;pos;force\n" + rows + "\n", encoding="utf-8")
    return path


def test_unexcited_terms_are_warned_on_stderr(tmp_path):
    log = one_way_csv(tmp_path / "oneway.csv")
    result = runner.invoke(app, ["estimate", str(log), "--columns",
                                 "time=time,position=pos,input=force", "--observers", "none",
                                 "--out", str(tmp_path / "o")])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert "warning: coulomb is not excited: the log moves in the positive direction" in (
        result.stderr
    )
    data = json.loads((tmp_path / "o" / "estimates.json").read_text(encoding="utf-8"))
    assert data["least_squares"]["coulomb"]["std"] is None  # undetermined, not a number
    assert any("offset is not excited" in w for w in data["warnings"])
    assert data["least_squares"]["coulomb"]["unit"] == "N·m"  # rotary by default
