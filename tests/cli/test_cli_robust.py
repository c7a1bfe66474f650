"""The command line under bad flags and faults (issue 12, items 3, 4, 5, 6, 7, 10)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from frictionlab.cli import app
from frictionlab.cli.analysis import MAX_N_TAU
from frictionlab.io.atomic import OUTPUT_MARKER

runner = CliRunner()
SRC = Path(__file__).resolve().parents[2] / "src"
SMALL = ["--t-end", "0.002", "--dt", "1e-5"]


def _no_traceback(result) -> None:
    assert result.exception is None or isinstance(result.exception, SystemExit), result.exception
    assert "Traceback" not in result.output


# ------------------------------------------------------------------ item 3: flag ranges
@pytest.mark.parametrize(
    ("flags", "what"),
    [
        (["--seed", "-1"], "--seed"),
        (["--n-tau", "30000000"], "--n-tau"),
        (["--n-tau", "1"], "--n-tau"),
    ],
)
def test_stability_flags_have_ranges(tmp_path, flags, what):
    result = runner.invoke(app, ["stability", "--K", "72", "--L", "1296", *flags,
                                 "--out", str(tmp_path / "o")])  # fmt: skip
    _no_traceback(result)
    assert result.exit_code == 2
    assert what in result.output
    assert not (tmp_path / "o").exists()


def test_the_largest_n_tau_is_accepted():
    result = runner.invoke(app, ["stability", "--K", "72", "--L", "1296", "--json",
                                 "--n-tau", str(MAX_N_TAU)])  # fmt: skip
    assert result.exit_code == 0, result.output
    assert len(json.loads(result.output)["decay_rate"]) == MAX_N_TAU


# ------------------------------------------------------------ item 10: repeated options
@pytest.mark.parametrize(
    "args",
    [
        ["simulate", "--scenario", "paper-coulomb-62.8-none", "--scenario", "x"],
        ["simulate", "-s", "paper-coulomb-62.8-none", "--scenario=x"],
        ["design", "--K", "72", "--K", "1", "--L", "1296"],
    ],
)
def test_an_option_given_twice_is_refused(args):
    result = runner.invoke(app, args)
    _no_traceback(result)
    assert result.exit_code == 2
    assert "given twice" in result.output


def test_dt_of_the_file_is_not_checked_when_dt_overrides_it(tmp_path):
    scenario = tmp_path / "s.toml"
    text = Path(__file__).resolve().parents[2] / "scenarios" / "my-axis-stribeck-fixed.toml"
    # t_end = 4 s is not a whole number of 3 ms steps: the file alone is refused ...
    scenario.write_text(text.read_text().replace("dt = 1e-5", "dt = 3e-3"))
    alone = runner.invoke(app, ["simulate", str(scenario), "--out", str(tmp_path / "a")])
    assert alone.exit_code == 2 and "whole number of steps" in alone.output
    # ... but --dt replaces it before validation.
    result = runner.invoke(app, ["simulate", str(scenario), "--dt", "1e-4", "--t-end", "0.01",
                                 "--out", str(tmp_path / "b")])  # fmt: skip
    assert result.exit_code == 0, result.output


def test_simulate_closes_its_figure(tmp_path):
    """pyplot keeps figures until closed: a process running many commands (a test run, an
    app) would otherwise grow, and matplotlib warns after 20 (found by the campaign)."""
    import matplotlib.pyplot as plt

    before = set(plt.get_fignums())
    args = ["simulate", "--scenario", "paper-coulomb-62.8-none", *SMALL]
    for k in range(2):
        result = runner.invoke(app, [*args, "--out", str(tmp_path / f"o{k}")])
        assert result.exit_code == 0, result.output
    assert set(plt.get_fignums()) == before


# --------------------------------------------------- items 4, 5: full disk, read-only, clean
@pytest.fixture
def disk(tmp_path):
    return tmp_path / "disk"


def test_stability_out_on_a_full_disk_is_one_error_and_leaves_the_old_folder(disk, tmpfs):
    tmpfs(disk, "size=100k")  # holds the marker, not the six figures
    out = disk / "stab"
    out.mkdir()
    (out / OUTPUT_MARKER).write_text("earlier run\n")
    result = runner.invoke(app, ["stability", "--K", "72", "--L", "1296", "--out", str(out)])
    _no_traceback(result)
    assert result.exit_code == 2
    assert "No space left on device" in result.output and "nothing was changed" in result.output
    assert sorted(p.name for p in disk.iterdir()) == ["stab"]  # no staging folder left
    assert (out / OUTPUT_MARKER).read_text() == "earlier run\n"


def test_simulate_into_a_read_only_folder_is_refused_before_simulating(disk, tmpfs):
    tmpfs(disk, "size=64k,ro")
    result = runner.invoke(app, ["simulate", "--scenario", "paper-coulomb-62.8-none", *SMALL,
                                 "--out", str(disk / "out")])  # fmt: skip
    _no_traceback(result)
    assert result.exit_code == 2 and "--out: cannot write" in result.output


def test_clean_restores_the_folder_a_crash_left_aside(tmp_path):
    out = tmp_path / "out"
    old = tmp_path / ".out.old.abc123"  # what a kill between the two renames leaves
    old.mkdir()
    (old / OUTPUT_MARKER).write_text("")
    (old / "metrics.json").write_text("{}")
    staging = tmp_path / ".out.new.def456"
    staging.mkdir()
    (staging / OUTPUT_MARKER).write_text("")
    result = runner.invoke(app, ["clean", str(out)])
    assert result.exit_code == 0, result.output
    assert "restored" in result.output and "removed .out.new.def456" in result.output
    assert (out / "metrics.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]
    again = runner.invoke(app, ["clean", str(out)])
    assert again.exit_code == 0 and "nothing to clean" in again.output


# ------------------------------------------------------- item 6: Ctrl-C to reproduce's parent
def _children(pid: int) -> list[int]:
    found = []
    for task in Path(f"/proc/{pid}/task").glob("*"):
        with_children = task / "children"
        if with_children.exists():
            found += [int(c) for c in with_children.read_text().split()]
    return found


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("when", ["pool starting", "workers running"])
def test_sigint_to_the_parent_of_reproduce_ends_everything_cleanly(tmp_path, when):
    """Ctrl-C as the pool forks its workers, and while they simulate.

    (Earlier, during Python's own imports, an interrupt is the interpreter's to report.)
    """
    out = tmp_path / "rep"
    proc = subprocess.Popen(
        [sys.executable, "-c", "from frictionlab.cli import main; main()",
         "reproduce", "--quick", "--jobs", "2", "--out", str(out)],
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, cwd=tmp_path,
        # A test run started in the background ignores SIGINT, and a child would inherit
        # that: give the child the usual disposition.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )  # fmt: skip
    workers: list[int] = []
    wanted = 1 if when == "pool starting" else 2
    deadline = time.monotonic() + 120
    while len(workers) < wanted and time.monotonic() < deadline:
        workers = _children(proc.pid)
        time.sleep(0.01)
    assert len(workers) >= wanted, "the pool did not start"
    if when == "workers running":
        time.sleep(0.5)
    proc.send_signal(signal.SIGINT)  # the parent only, not its process group
    try:
        _, err = proc.communicate(timeout=15)  # the hang was > 60 s
    except subprocess.TimeoutExpired:
        proc.kill()
        proc.communicate()
        pytest.fail("reproduce did not end within 15 s of SIGINT")
    assert proc.returncode in (130, 1), err  # 130: interrupted; 1: "Aborted!" by click
    assert "Traceback" not in err and "Exception ignored" not in err, err
    assert "Bad file descriptor" not in err, err
    for pid in workers:
        assert not Path(f"/proc/{pid}").exists() or "zombie" in _status(pid)
    assert not out.exists() and not list(tmp_path.glob(".rep.*"))


def _status(pid: int) -> str:
    try:
        return Path(f"/proc/{pid}/status").read_text().lower()
    except FileNotFoundError:
        return "zombie"


# ----------------------------------------------------- item 7: no writable numba cache anywhere
def test_without_a_writable_numba_cache_design_works_and_simulate_says_so_once(tmp_path, tmpfs):
    """The package, NUMBA_CACHE_DIR and HOME all on a read-only tmpfs (as root, chmod
    would not stop a write; a read-only mount does)."""
    ro = tmpfs(tmp_path / "ro", "size=64m")
    shutil.copytree(SRC / "frictionlab", ro / "src" / "frictionlab",
                    ignore=shutil.ignore_patterns("__pycache__"))  # fmt: skip
    (ro / "home").mkdir()
    subprocess.run(["mount", "-o", "remount,ro", str(ro)], check=True)
    env = {**os.environ, "PYTHONPATH": str(ro / "src"), "HOME": str(ro / "home"),
           "XDG_CACHE_HOME": str(ro / "home"), "NUMBA_CACHE_DIR": str(ro / "numba"),
           "PYTHONDONTWRITEBYTECODE": "1"}  # fmt: skip
    cli = [sys.executable, "-c", "from frictionlab.cli import main; main()"]
    where = "import frictionlab; print(frictionlab.__file__)"
    check = subprocess.run(
        [sys.executable, "-c", where], env=env, capture_output=True, text=True
    )
    assert check.stdout.startswith(str(ro)), check.stdout + check.stderr
    design = subprocess.run([*cli, "design", "--K", "72", "--L", "1296", "--json"],
                            env=env, capture_output=True, text=True, cwd=tmp_path)  # fmt: skip
    assert design.returncode == 0, design.stderr
    assert design.stderr == ""  # needs no kernel: says nothing about the cache
    assert json.loads(design.stdout)["wn"] == 36.0  # sqrt(1296), (62)-(63)
    sim = subprocess.run(
        [*cli, "simulate", "--scenario", "paper-coulomb-62.8-adaptive", *SMALL,
         "--out", str(tmp_path / "out")],
        env=env, capture_output=True, text=True, cwd=tmp_path, timeout=300,
    )  # fmt: skip
    assert sim.returncode == 0, sim.stderr
    assert sim.stderr.count("no writable cache") == 1, sim.stderr
    assert "Traceback" not in sim.stderr
