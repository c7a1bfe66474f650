"""Recorder exports: metadata, units rows, decimal commas, column indices, units to SI."""

import math

import numpy as np
import pytest

from frictionlab.io.logs import LogError, read_log

N = 12
TIME_MS = np.arange(N) * 2.0  # ms: a 500 Hz trace
RPM = 100.0 + 0.25 * np.arange(N)  # rpm
CURRENT = 12.5 + 0.1 * np.arange(N)  # % of the rated current


def spreadsheet_export(path, *, decimal=",", sep=";", quote=True, bom=True, crlf=True):
    """A drive trace as a spreadsheet re-saves it: a preamble, an empty first header
    name, a units row, quoted cells with decimal commas, a notes column, trailing ``;``."""
    end = "\r\n" if crlf else "\n"
    lines = [f"Device:{sep}X200 servo{sep}{sep}{sep}", f"Sample rate:{sep}500 Hz{sep}{sep}{sep}",
             "Trace of axis 1", f"{sep}velocity{sep}current{sep}notes{sep}",
             f"ms{sep}rpm{sep}%{sep}{sep}"]  # fmt: skip
    for k in range(N):
        cells = [f"{TIME_MS[k]:g}", f"{RPM[k]:.2f}", f"{CURRENT[k]:.2f}"]
        cells = [c.replace(".", decimal) for c in cells]
        if quote:
            cells = [f'"{c}"' for c in cells]
        note = "start, ramp done" if k == 0 else ""
        lines.append(sep.join([*cells, f'"{note}"' if note else "", ""]))
    text = ("\ufeff" if bom else "") + end.join(lines) + end
    path.write_bytes(text.encode("utf-8"))
    return path


def test_a_spreadsheet_export_round_trips_to_si(tmp_path):
    path = spreadsheet_export(tmp_path / "trace.csv")
    log = read_log(path, "time=0,velocity=velocity,input=2", input_gain=0.02)
    np.testing.assert_allclose(log.t, TIME_MS * 1e-3, rtol=1e-15)  # ms -> s
    np.testing.assert_allclose(log.velocity, RPM * 2 * math.pi / 60, rtol=1e-15)  # rpm -> rad/s
    np.testing.assert_allclose(log.input, 0.02 * CURRENT, rtol=1e-15)  # % · gain, not converted
    assert log.units == {"time": "ms", "velocity": "rpm", "input": "%"}
    assert log.metadata == {"Device": "X200 servo", "Sample rate": "500 Hz", "Trace of axis 1": ""}
    assert log.sample_time == pytest.approx(2e-3)


@pytest.mark.parametrize(
    "options",
    [{"decimal": ".", "sep": ","}, {"decimal": ".", "sep": ";"}, {"quote": False},
     {"bom": False, "crlf": False}],
    ids=["comma-delimited", "semicolon-decimal-point", "unquoted", "plain-utf8-lf"],
)  # fmt: skip
def test_variants_of_the_export_read_the_same(tmp_path, options):
    path = spreadsheet_export(tmp_path / "trace.csv", **options)
    log = read_log(path, "time=0,velocity=1,input=2")
    np.testing.assert_allclose(log.velocity, RPM * 2 * math.pi / 60, rtol=1e-15)
    np.testing.assert_allclose(log.input, CURRENT, rtol=1e-15)


@pytest.mark.parametrize(
    ("unit", "option", "factor"),
    [("rad/s", "rad/s", 1.0), ("rpm", "[RPM]", 2 * math.pi / 60), ("deg/s", "°/s", math.pi / 180),
     ("1/min", "rpm", 2 * math.pi / 60)],
)  # fmt: skip
def test_velocity_units(tmp_path, unit, option, factor):
    path = tmp_path / "log.csv"
    path.write_text(f"t,w,u\ns,{unit},V\n0,1,0\n0.001,2,0\n0.002,3,0\n")
    from_row = read_log(path, "time=t,velocity=w,input=u")
    np.testing.assert_allclose(from_row.velocity, factor * np.array([1.0, 2, 3]), rtol=1e-15)
    bare = tmp_path / "bare.csv"
    bare.write_text("t,w,u\n0,1,0\n0.001,2,0\n0.002,3,0\n")
    given = read_log(bare, "time=t,velocity=w,input=u", velocity_unit=option)
    np.testing.assert_allclose(given.velocity, from_row.velocity, rtol=1e-15)


def test_linear_units_and_counts(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t,x,u\nus,counts,N\n0,0,1\n1000,2000,1\n2000,4000,1\n")
    log = read_log(path, "time=t,position=x,input=u", axis="linear", counts_per_unit=1e6)
    np.testing.assert_allclose(log.t, [0, 1e-3, 2e-3], rtol=1e-15)  # us -> s
    np.testing.assert_allclose(log.position, [0, 2e-3, 4e-3], rtol=1e-15)  # 1e6 counts/m
    mm = tmp_path / "mm.csv"
    mm.write_text("t,v,u\n0,5,1\n0.001,5,1\n")
    log = read_log(mm, "time=t,velocity=v,input=u", axis="linear", velocity_unit="mm/s")
    np.testing.assert_allclose(log.velocity, [5e-3, 5e-3], rtol=1e-15)


# --- each malformed export has its own clear error, naming the file and the line --------


def test_a_preamble_without_a_header(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("Device:;X200\nDate:;2026-12-01\n0;1,5;2\n1;1,5;2\n")
    with pytest.raises(LogError, match=r"log.csv:3: 2 metadata line\(s\) .* followed by numbers, "
                       r"not by a header row"):  # fmt: skip
        read_log(path, "time=0,velocity=1,input=2")


def test_a_units_row_naming_an_unknown_unit(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t;v;u\nms;furlong/fortnight;%\n0;1;2\n1;1;2\n")
    with pytest.raises(LogError, match=r"log.csv:2: column 'v' \(velocity\): unknown velocity "
                       r"unit 'furlong/fortnight'; known: rad/s, rpm, deg/s, m/s, mm/s; or pass "
                       r"--velocity-unit"):  # fmt: skip
        read_log(path, "time=t,velocity=v,input=u")
    # the option says what the column is, and the row's unknown unit is then not asked
    log = read_log(path, "time=t,velocity=v,input=u", velocity_unit="rad/s")
    np.testing.assert_allclose(log.velocity, [1.0, 1.0])


def test_a_missing_column_index(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t;v;u\n0;1;2\n1;1;2\n")
    with pytest.raises(LogError, match=r"log.csv:1: no column with index 5: the header has 3 "
                       r"column\(s\), 0 to 2 \(0: t, 1: v, 2: u\)"):  # fmt: skip
        read_log(path, "time=0,velocity=1,input=5")


def test_non_numeric_cells(tmp_path):
    path = spreadsheet_export(tmp_path / "trace.csv", quote=False)
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    lines[9] = lines[9].replace(lines[9].split(";")[1], "#WERT!")  # a spreadsheet's error cell
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(LogError, match=r"trace.csv:10: column 'velocity' holds '#WERT!', not a "
                       "number"):  # fmt: skip
        read_log(path, "time=0,velocity=1,input=2")


def test_a_unit_that_contradicts_the_option(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t,w,u\ns,rpm,V\n0,1,0\n0.001,2,0\n")
    with pytest.raises(LogError, match=r"log.csv:2: column 'w' is in 'rpm' by the file \(units "
                       r"row or name\), --velocity-unit says 'deg/s'"):  # fmt: skip
        read_log(path, "time=t,velocity=w,input=u", velocity_unit="deg/s")


def test_a_unit_of_the_other_axis_and_counts_without_a_scale(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t,x,u\n0,1,0\n0.001,2,0\n")
    with pytest.raises(LogError, match=r"--velocity-unit: velocity unit 'rpm' is for a rotary "
                       r"axis; this one is linear"):  # fmt: skip
        read_log(path, "time=t,velocity=x,input=u", axis="linear", velocity_unit="rpm")
    with pytest.raises(LogError, match=r"--position-unit: a position in counts needs "
                       r"--counts-per-unit"):  # fmt: skip
        read_log(path, "time=t,position=x,input=u", position_unit="counts")


def test_index_and_name_clash(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t,2,u\n0,1,0\n0.001,2,0\n")
    with pytest.raises(LogError, match=r"column '2' is both the name of column 1 and the index "
                       "of column 2"):  # fmt: skip
        read_log(path, "time=t,velocity=2,input=u")


def test_an_extra_field_still_shifts_and_is_refused(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t;v;u;notes\nms;rad/s;V;\n0;1;2;\n1;1;2;x;7\n")
    with pytest.raises(LogError, match=r"log.csv:4: 5 fields, the header has 4"):
        read_log(path, "time=t,velocity=v,input=u")


def test_a_row_too_short_for_a_mapped_column(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text("t;notes;v\n0;a;1\n1;b\n")
    with pytest.raises(LogError, match=r"log.csv:3: 2 fields, the header has 3"):
        read_log(path, "time=t,velocity=v")


def test_index_columns_in_a_mat_file_are_refused(tmp_path):
    from scipy.io import savemat

    path = tmp_path / "log.mat"
    savemat(path, {"t": np.arange(3.0), "w": np.ones(3)})
    with pytest.raises(LogError, match=r"column index 0 given; a .mat file's variables are named"):
        read_log(path, "time=0,velocity=w")


def test_numpy_savetxt_commented_header_names_the_columns(tmp_path):
    path = tmp_path / "log.csv"
    np.savetxt(
        path,
        np.column_stack([np.arange(4) * 1e-3, np.ones(4), np.zeros(4)]),
        delimiter=",",
        header="t,w,u",
    )  # fmt: skip  (writes "# t,w,u")
    assert path.read_text().startswith("# t,w,u")
    log = read_log(path, {"time": "t", "velocity": "w", "input": 2})  # an int is an index
    np.testing.assert_allclose(log.velocity, np.ones(4))


def test_a_known_unit_in_brackets_in_the_name(tmp_path):
    # frictionlab's own estimates_over_time.csv names its columns "velocity [m/s]"
    path = tmp_path / "log.csv"
    path.write_text("t [ms],velocity [rpm],u [V],w [filtered]\n0,60,1,0\n1,60,1,0\n")
    log = read_log(path, "time=0,velocity=1,input=2")
    assert log.units == {
        "time": "ms",
        "velocity": "rpm",
    }  # a name's [V]: an input unit is not read from names
    np.testing.assert_allclose(log.velocity, [2 * math.pi, 2 * math.pi], rtol=1e-15)
    np.testing.assert_allclose(log.t, [0.0, 1e-3])
    other = read_log(path, "time=0,velocity=3,input=2")  # [filtered] is no unit: ignored
    assert "velocity" not in other.units
