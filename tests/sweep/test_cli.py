"""``frictionlab sweep``: killed and resumed, the same Dataset; its errors; its summary."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

import frictionlab as fl
from frictionlab.sweep import open_dataset

SRC = Path(__file__).resolve().parents[2] / "src"

# 24 runs of 5e5 steps (about 6 ms each at the batch kernel's ~12 ns a run-step, 50 ms at
# the single run's ~100 ns, docs/performance.md), 2 a chunk: 12 chunks, so the test's kill
# lands after the first and before the last.
SLOW = """\
base = "paper-coulomb-62.8-adaptive"
[settings]
t_end = 0.5
dt = 1e-6
[[axis]]
path = "compensator.K"
linspace = [36.0, 144.0, 24]
[sweep]
chunk = 2
"""

QUICK = """\
base = "paper-lugre-62.8-adaptive"
[settings]
t_end = 0.05
dt = 1e-4
[[axis]]
path = "compensator.K"
values = [36.0, 72.0]
[[axis]]
path = "compensator.L"
values = [100.0, 1296.0, 5000.0]
"""


def _cli(*args, cwd, **kwargs):
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    command = [sys.executable, "-m", "frictionlab", "sweep", *map(str, args)]
    return subprocess.Popen(command, cwd=cwd, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, **kwargs)  # fmt: skip


def _run(*args, cwd):
    process = _cli(*args, cwd=cwd)
    out, err = process.communicate(timeout=300)
    return process.returncode, out, err


def test_killed_after_the_first_chunk_then_resumed_gives_the_same_dataset(tmp_path):
    sweep = tmp_path / "slow.toml"
    sweep.write_text(SLOW, encoding="utf-8")
    out = tmp_path / "out"
    process = _cli(sweep, "--out", out, "--jobs", "1", cwd=tmp_path)
    chunks = out / "chunks"
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and process.poll() is None:
        if chunks.is_dir() and any(p.suffix == ".npz" for p in chunks.iterdir()):
            break
        time.sleep(0.002)
    process.send_signal(signal.SIGKILL)
    process.communicate(timeout=60)
    landed = sorted(p.name for p in chunks.iterdir() if p.suffix == ".npz")
    assert 1 <= len(landed) < 12, landed  # killed half-way, not before nor after
    assert not (out / "results.nc").exists()
    code, text, err = _run(sweep, "--out", out, "--resume", "--json", cwd=tmp_path)
    assert code == 0, err
    summary = json.loads(text)
    assert summary["runs"] == 24 and summary["failed"] == 0
    whole = fl.run_sweep(sweep)
    assert open_dataset(out / "results.nc").identical(whole)


def test_ctrl_c_exits_130_leaves_the_chunks_and_says_how_to_resume(tmp_path):
    sweep = tmp_path / "slow.toml"
    sweep.write_text(SLOW, encoding="utf-8")
    out = tmp_path / "out"
    process = _cli(sweep, "--out", out, "--jobs", "1", cwd=tmp_path)
    deadline = time.monotonic() + 240
    while time.monotonic() < deadline and process.poll() is None:
        if (out / "chunks").is_dir() and any(
            p.suffix == ".npz" for p in (out / "chunks").iterdir()
        ):
            break
        time.sleep(0.002)
    process.send_signal(signal.SIGINT)
    _, err = process.communicate(timeout=60)
    assert process.returncode == 130, err
    assert f"--out {out} --resume computes the rest" in err
    landed = [p for p in (out / "chunks").iterdir() if p.suffix == ".npz"]
    assert 1 <= len(landed) < 12
    assert not (out / "results.nc").exists()


def test_summary_files_and_figure(tmp_path, monkeypatch):
    from typer.testing import CliRunner

    from frictionlab.cli import app

    monkeypatch.chdir(tmp_path)
    sweep = tmp_path / "quick.toml"
    sweep.write_text(QUICK, encoding="utf-8")
    runner = CliRunner()
    result = runner.invoke(app, ["sweep", str(sweep), "--out", "res", "--json", "--format", "zarr"])
    assert result.exit_code == 0, result.output
    summary = json.loads(result.stdout)
    assert summary["dims"] == {"compensator.K": 2, "compensator.L": 3}
    assert summary["files"] == ["res/results.zarr", "res/figure.png", "res/figure.svg"]
    assert all((tmp_path / f).exists() for f in summary["files"])
    best = summary["best"]
    ds = open_dataset(tmp_path / "res" / "results.zarr")
    assert best["itae"] == float(ds["itae"].where(ds["status"] == "ok").min())
    result = runner.invoke(app, ["sweep", str(sweep), "--out", "res"])  # the folder replaced
    assert result.exit_code == 0, result.output
    assert "6 runs (compensator.K 2 x compensator.L 3), 0 failed" in result.stdout
    assert sorted(p.name for p in (tmp_path / "res").iterdir()) == [
        ".frictionlab-output", "chunks", "figure.png", "figure.svg", "results.nc", "sweep.json",
    ]  # fmt: skip  (no results.zarr of the run before)


@pytest.mark.parametrize(
    ("body", "args", "expected"),
    [
        (QUICK.replace("compensator.L", "compensator.M"), (),
         "error: axis compensator.M: unknown path"),
        (QUICK.replace("values = [36.0, 72.0]", "values = []"), (),
         "error: {file}: axis.0: axis compensator.K: values has 0 entries"),
        (QUICK, ("--scheduler", "tcp://127.0.0.1:1", "--cluster", "local"),
         "error: give --scheduler ADDRESS or --cluster local, not both"),
        (QUICK, ("--format", "hdf"), "error: --format must be one of netcdf, zarr"),
        (QUICK, ("--scheduler", "tcp://127.0.0.1:1", "--jobs", "2"),
         "error: --jobs is the cores of a local sweep"),
        (QUICK, ("--cluster", "slurm"), "error: --cluster: only 'local' is built in"),
        (QUICK, ("--resume",), "error: --resume: {out} holds no sweep"),
    ],
)  # fmt: skip
def test_bad_input_is_one_error_line_exit_2(tmp_path, body, args, expected):
    sweep = tmp_path / "bad.toml"
    sweep.write_text(body, encoding="utf-8")
    out = (tmp_path / "out").resolve()
    code, _, err = _run(sweep, "--out", out, *args, cwd=tmp_path)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(expected.format(file=sweep, out=out)), err
