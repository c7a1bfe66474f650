"""Long runs (issue 8, item 7): said before they start, shown while they run, and a
Ctrl-C stops them within 0.5 s with exit status 130 and no output folder."""

import os
import signal
import subprocess
import sys
import time

import pytest

from frictionlab.cli._progress import NS_PER_STEP, WARN_ABOVE, RunProgress, announce_long_run

INTERRUPT_BOUND = 0.5
"""Seconds from the SIGINT to the end of the process (issue 8, item 7)."""


def _frictionlab(*args: str, **kwargs) -> subprocess.Popen:
    kwargs.setdefault("env", {**os.environ, "PYTHONUNBUFFERED": "1"})
    return subprocess.Popen(
        [sys.executable, "-m", "frictionlab", *args],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kwargs,
    )



def _interrupt(run: subprocess.Popen, what: str) -> tuple[int, float, str]:
    """Send ``run`` a SIGINT (Ctrl-C): its exit status, the seconds it took to end, and
    its standard error; the test fails if it has not ended 30 s later."""
    sent = time.perf_counter()
    run.send_signal(signal.SIGINT)
    try:
        rc = run.wait(timeout=30)
    except subprocess.TimeoutExpired:
        run.kill()
        pytest.fail(f"{what} ignored Ctrl-C for 30 s")
    return rc, time.perf_counter() - sent, run.stderr.read()

def test_ctrl_c_stops_a_long_simulate_in_time_with_130_and_no_output(tmp_path):
    # Load (or compile) the loop once, so the long run below is in its chunks soon.
    warm = _frictionlab(
        "simulate", "-s", "paper-lugre-62.8-adaptive", "--t-end", "1e-3",
        "--out", str(tmp_path / "warm"),
    )  # fmt: skip
    assert warm.wait(timeout=600) == 0, warm.stderr.read()
    out = tmp_path / "long"
    run = _frictionlab(
        "simulate", "-s", "paper-lugre-62.8-adaptive", "--t-end", "1e4", "--out", str(out)
    )
    # 1e4 s at dt = 1 us is 1e10 steps: the run says so on stderr before it starts.
    lines = [run.stderr.readline() for _ in range(1)]
    while not lines[-1].startswith("note:") and lines[-1] and len(lines) < 5:
        lines.append(run.stderr.readline())  # a warning may come first
    assert lines[-1].startswith("note: 1e+10 RK4 steps"), lines
    time.sleep(3.0)  # validation, the cached loop's load, then well inside the chunks
    assert run.poll() is None, "the run ended by itself"
    rc, took, stderr = _interrupt(run, "the run")
    assert rc == 130, stderr
    assert took <= INTERRUPT_BOUND, f"stopped {took:.2f} s after the SIGINT"
    assert "Traceback" not in stderr
    assert not out.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["warm"]  # no staging left


def test_a_long_run_is_announced_and_a_short_one_is_not(capsys):
    # NS_PER_STEP ns per step: WARN_ABOVE s is WARN_ABOVE / NS_PER_STEP * 1e9 steps.
    limit = round(WARN_ABOVE / (NS_PER_STEP * 1e-9))
    assert announce_long_run(limit, 1e-6) == pytest.approx(WARN_ABOVE)
    assert capsys.readouterr().err == ""
    # 2e10 steps at 100 ns: 2000 s, about 33 min (2000 / 60 = 33.3).
    assert announce_long_run(10**10, 1e-6, runs=2) == pytest.approx(2e10 * NS_PER_STEP * 1e-9)
    err = capsys.readouterr().err
    assert "2e+10 RK4 steps" in err and "about 33 min" in err and "Ctrl-C" in err


@pytest.mark.parametrize(
    ("dt", "rate"),
    # RK4: 1.5e6 steps in the 1.5 s since the first chunk, 1e6 steps/s. dopri5 (dt None)
    # counts simulated microseconds: 1.5 simulated s in 1.5 s, 1 s/s.
    [(1e-6, "1e+06 steps/s"), (None, "1 s/s")],
)
def test_the_bar_waits_two_seconds_then_shows_time_rate_and_eta(monkeypatch, dt, rate):
    import frictionlab.cli._progress as progress

    clock = [100.0]
    monkeypatch.setattr(progress.time, "perf_counter", lambda: clock[0])
    shown = []

    class FakeBar:
        def __init__(self, *columns, **kwargs):
            self.columns = [getattr(c, "text_format", type(c).__name__) for c in columns]

        def start(self):
            shown.append("start")

        def add_task(self, label, total, rate, elapsed):
            shown.append(("task", label, total))
            return 0

        def update(self, task, **fields):
            shown.append(fields)

        def stop(self):
            shown.append("stop")

    import rich.progress

    monkeypatch.setattr(rich.progress, "Progress", FakeBar)
    bar = RunProgress("run", t_end=10.0, dt=dt, enabled=True)
    with bar:
        clock[0] += 1.0
        bar(256, 10_000_000)  # the first chunk, which loaded the loop
        assert shown == []  # 1 s in: nothing yet
        clock[0] += 1.5
        bar(1_500_256, 10_000_000)
    # 2.5 s in: 1.5e6 steps in the 1.5 s since the first chunk, 1e6 steps/s; of 1e7 steps
    # of 1 us, 1.500256 of 10 simulated s.
    assert shown[0] == "start" and shown[1] == ("task", "run", 10.0)
    assert shown[-2] == {
        "completed": pytest.approx(1.500256), "rate": rate, "elapsed": "0:00:02"
    }  # fmt: skip
    assert shown[-1] == "stop"
    assert bar.fraction == 0.1500256


def test_the_convergence_check_reports_progress_over_both_runs():
    import frictionlab as fl

    scenario = fl.get_scenario("paper-coulomb-62.8-none").with_settings(t_end=0.02, dt=1e-5)
    calls = []
    fl.check_convergence(scenario, progress=lambda done, n: calls.append((done, n)))
    # 0.02 s at 1e-5 s is 2000 steps, then 4000 at dt/2: 6000 in all, counted up once.
    assert calls[-1] == (6000, 6000)
    assert {n for _, n in calls} == {6000}
    done = [d for d, _ in calls]
    assert done == sorted(done) and (2000, 6000) in calls


def test_ctrl_c_while_a_new_combination_compiles_stops_in_time(tmp_path):
    # Fresh caches: the loop of this combination is not compiled anywhere, and its
    # compile takes seconds (3.8 s for a new one, benchmarks/bench_blocks.py). It runs
    # in a child process that the Ctrl-C kills (frictionlab.sim._precompile).
    env = {
        "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
        "FRICTIONLAB_KERNEL_DIR": str(tmp_path / "loops"),
    }
    out = tmp_path / "out"
    run = _frictionlab(
        "simulate", "-s", "paper-lugre-62.8-friedland-park", "--t-end", "1e4", "--out", str(out),
        env={**os.environ, "PYTHONUNBUFFERED": "1", **env}, start_new_session=True,
    )  # fmt: skip
    line = run.stderr.readline()
    while line and not line.startswith("note:"):  # said just before the run starts
        line = run.stderr.readline()
    assert line.startswith("note:"), run.stderr.read()
    time.sleep(1.0)  # inside the compile
    assert not list((tmp_path / "numba").rglob("*run_rk4*.nbi")), "compiled already"
    rc, took, stderr = _interrupt(run, "the compile")
    assert rc == 130, stderr
    assert took <= INTERRUPT_BOUND, f"stopped {took:.2f} s after the SIGINT"
    assert "Traceback" not in stderr and not out.exists()
    # The compiling child went with it: nothing of the session is left.
    with pytest.raises(ProcessLookupError):
        os.killpg(run.pid, 0)
