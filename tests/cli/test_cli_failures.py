"""Commands that failed or accepted meaningless input (issue 20, item 5): each is now one
``error: ...`` line with exit status 2 (bad input) or 1 (a failed computation)."""

import socket

import h5py
import numpy as np
import pytest
from typer.testing import CliRunner

from frictionlab.cli import app

runner = CliRunner()
COLUMNS = ["--columns", "time=t,position=q,input=u"]


def _refused(result, code: int, *fragments: str) -> None:
    """One error line naming ``fragments``, the exit status, no traceback or warning."""
    assert result.exit_code == code, result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output and "warning:" not in result.output
    errors = [line for line in result.stderr.splitlines() if line.startswith("error: ")]
    assert len(errors) == 1, result.stderr
    for fragment in fragments:
        assert fragment in errors[0], errors[0]


def write_log(path, position=None, u=None, n=3000):
    """A 1 kHz CSV log ``t,q,u`` of an axis moving both ways (J = 0.05, Fc = 0.5)."""
    t = np.arange(n) * 1e-3
    q = 0.3 * np.sin(2 * np.pi * 0.7 * t) if position is None else position(t)
    v = np.gradient(q, t)
    u = 0.05 * np.gradient(v, t) + 0.5 * np.sign(v) + 0.2 * v if u is None else u(t)
    table = zip(t.tolist(), q.tolist(), u.tolist(), strict=True)
    rows = "\n".join(f"{a:.6f},{b!r},{c!r}" for a, b, c in table)
    path.write_text("t,q,u\n" + rows + "\n", encoding="utf-8")
    return path


def truncated_mat(path):
    with h5py.File(path, "w") as fh:
        for name in ("t", "q", "u", "w"):
            fh[name] = (np.arange(3000) * 1e-3)[None, :]
    path.write_bytes(path.read_bytes()[:5000])
    return path


def test_reproduce_with_a_step_beyond_rk4s_limit_is_one_error(tmp_path):
    out = tmp_path / "rep"
    result = runner.invoke(app, ["reproduce", "--dt", "1e-3", "--out", str(out)])
    # The LuGre plant's bristle mode at dt = 1 ms: a failed computation (exit 1), with the
    # step that would work.
    _refused(result, 1, "scenario 'paper-lugre-62.8-none' failed", "Use dt <= ")
    assert f"{out} was left unchanged" in result.stderr and not out.exists()


@pytest.mark.parametrize("command", ["estimate", "stability"])
def test_truncated_mat73_log_is_one_error(tmp_path, command):
    path = truncated_mat(tmp_path / "cut.mat")
    args = (["estimate", str(path), *COLUMNS] if command == "estimate" else
            ["stability", "--K", "72", "--L", "1296", "--velocity-log", str(path)])  # fmt: skip
    result = runner.invoke(app, [*args, "--out", str(tmp_path / "o")])
    _refused(result, 2, "cut.mat: cannot read as a MATLAB v7.3 (HDF5) file, it is truncated")


@pytest.mark.parametrize(
    ("make", "extra", "fragments"),
    [
        # The input at 1e300: least squares' squares overflow (it printed inertia
        # 5.6e285 and a force error of nan %).
        (lambda p: write_log(p, u=lambda t: 1e300 * np.sign(np.cos(4.4 * t))), [],
         ["column 'u' (input × gain) reaches 1e+300 N·m", "values up to 1e+100"]),
        # A position that never changes (it printed inertia 8e11 ± 1.4e13).
        (lambda p: write_log(p, position=lambda t: np.full(t.size, 0.25)), [],
         ["the position (column 'q') never changes (it is 0.25 rad in all 3000 samples)"]),
        # An input of zero throughout (force error 0/0).
        (lambda p: write_log(p, u=lambda t: np.zeros(t.size)), [],
         ["the input (column 'u') is 0 in all 3000 samples"]),
        # A known J so large that J q'' overflows (matplotlib's "Axis limits cannot be NaN
        # or Inf", blamed on --out).
        (write_log, ["--inertia", "1e308"], ["--inertia 1e+308: J·q'' reaches beyond float64"]),
    ],
    ids=["input-1e300", "never-moves", "no-input", "inertia-1e308"],
)
def test_a_log_that_cannot_identify_anything_is_refused_with_the_reason(
    tmp_path, make, extra, fragments
):
    log = make(tmp_path / "log.csv")
    out = tmp_path / "o"
    result = runner.invoke(app, ["estimate", str(log), *COLUMNS, *extra, "--out", str(out)])
    _refused(result, 2, *fragments)
    assert "--out" not in result.stderr and not out.exists()


def test_estimate_errors_show_plain_numbers(tmp_path):
    # A time that goes back at line 6: the message said "t = np.float64(0.002) s".
    log = write_log(tmp_path / "log.csv")
    lines = log.read_text(encoding="utf-8").split("\n")
    lines[5] = lines[5].replace("0.004000", "0.002000", 1)
    log.write_text("\n".join(lines), encoding="utf-8")
    result = runner.invoke(app, ["estimate", str(log), *COLUMNS, "--out", str(tmp_path / "o")])
    _refused(result, 2, "log.csv:6: time is not increasing (t = 0.002 s after 0.003 s)")
    assert "np." not in result.stderr


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["--columns", "time=t,position=t,input=t"],
         "--columns: column 't' is given for time and position and input"),
        ([*COLUMNS, "--observers", ","], "--observers: ',' names no observer"),
        ([*COLUMNS, "--observers", " , ,"], "names no observer"),
    ],
    ids=["one-column-three-roles", "comma", "commas"],
)  # fmt: skip
def test_meaningless_estimate_options_are_refused(tmp_path, args, fragment):
    log = write_log(tmp_path / "log.csv")
    result = runner.invoke(app, ["estimate", str(log), *args, "--out", str(tmp_path / "o")])
    _refused(result, 2, fragment)


def test_a_nul_byte_in_a_data_line_is_refused(tmp_path):
    log = write_log(tmp_path / "log.csv")
    data = log.read_bytes().split(b"\n")
    data[9] += b"\0"  # line 10
    log.write_bytes(b"\n".join(data))
    result = runner.invoke(app, ["estimate", str(log), *COLUMNS, "--out", str(tmp_path / "o")])
    _refused(result, 2, "log.csv:10: a NUL byte")


@pytest.mark.parametrize(("folder", "fragment"), [("", "names no folder"),
                                                  (".", "is the current folder")])  # fmt: skip
def test_clean_refuses_a_folder_no_run_writes(folder, fragment):
    result = runner.invoke(app, ["clean", folder])
    _refused(result, 2, f"FOLDER: {folder!r}" if not folder else "FOLDER: .", fragment)


@pytest.mark.parametrize(
    ("args", "fragment"),
    [
        (["--integrator", "dopri5", "--dt", "1e-5"], "--dt is RK4's fixed step and dopri5 "
                                                     "chooses its own steps"),
        (["--rtol", "1e-6"], "--rtol is dopri5's tolerance, which the fixed-step rk4"),
        (["--rtol", "1e-6", "--atol", "1e-9"], "--rtol and --atol are dopri5's tolerances"),
    ],
    ids=["dt-with-dopri5", "rtol-with-rk4", "both-with-rk4"],
)  # fmt: skip
def test_step_options_the_integrator_would_ignore_are_refused(tmp_path, args, fragment):
    out = tmp_path / "o"
    result = runner.invoke(app, ["simulate", "-s", "paper-coulomb-62.8-adaptive", *args,
                                 "--t-end", "0.002", "--out", str(out)])  # fmt: skip
    _refused(result, 2, fragment)
    assert not out.exists()


def test_compare_refuses_dt_on_a_dopri5_base(tmp_path):
    base = tmp_path / "base.toml"
    base.write_text(
        'name = "d5"\n[plant]\nJ = 2e-3\n[friction]\nmodel = "coulomb"\nFc = 0.3\n'
        '[controller]\nkind = "pid"\nKp = 20.0\nKi = 300.0\nKd = 0.5\n[compensator]\n'
        'kind = "none"\n[reference]\nkind = "sine"\namplitude = 0.1\nfrequency = 0.5\n'
        '[settings]\nt_end = 0.01\nintegrator = "dopri5"\n',
        encoding="utf-8",
    )
    result = runner.invoke(app, ["compare", str(base), "--dt", "1e-5",
                                 "--out", str(tmp_path / "o")])  # fmt: skip
    _refused(result, 2, "--dt is RK4's fixed step")


def test_app_on_a_port_in_use_says_so_before_loading_the_kernel():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        result = runner.invoke(app, ["app", "--port", str(port), "--no-browser"])
    _refused(result, 2, f"--port {port}: cannot listen on 127.0.0.1:{port}")
    assert "loading the simulation kernel" not in result.output


def test_reproduce_prints_a_verdicts_caveat_beside_it(monkeypatch, tmp_path):
    # issue 20 item 2: a fragile verdict says so wherever it is shown, the command's
    # summary included (a stand-in reproduction: the real one is tests/report's)
    from types import SimpleNamespace

    import frictionlab.report.reproduction as reproduction

    claims = [SimpleNamespace(verdict="supported", key="chatter-free", caveat="fragile: x7.6"),
              SimpleNamespace(verdict="supported", key="fig2-adaptive", caveat="")]  # fmt: skip
    summary = SimpleNamespace(settings=SimpleNamespace(dt=1e-6), wall_seconds=1.0,
                              simulation_seconds=0.5, claims=claims, out=tmp_path)  # fmt: skip
    monkeypatch.setattr(reproduction, "reproduce", lambda *a, **k: summary)
    result = CliRunner().invoke(app, ["reproduce", "--out", str(tmp_path / "r")])
    assert result.exit_code == 0, result.output
    assert "chatter-free  (fragile: x7.6)" in result.output
    assert "fig2-adaptive\n" in result.output
