"""The parallel batch runner: order, equality with ``simulate``, errors named."""

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.sim.batch import BatchError, run_batch
from frictionlab.sim.engine import SimulationError


def _short(case: str, mode: str, t_end: float) -> fl.Scenario:
    return fl.paper_scenario(case, mode).with_settings(dt=1e-5, t_end=t_end)


@pytest.fixture(scope="module")
def scenarios():
    # Different lengths, so that the runs finish out of submission order.
    return [
        _short("lugre-62.8", "adaptive", 0.6),
        _short("coulomb-62.8", "none", 0.1),
        _short("coulomb-62.8", "fixed", 0.3),
        _short("lugre-220", "friedland-park", 0.2),
    ]


@pytest.mark.parametrize("jobs", [1, 2])
def test_results_come_back_in_input_order_equal_to_simulate(scenarios, jobs):
    results = run_batch(scenarios, jobs=jobs, progress=False)
    assert [r.scenario.name for r in results] == [s.name for s in scenarios]
    for scenario, result in zip(scenarios, results, strict=True):
        direct = fl.simulate(scenario)
        # The kernel is deterministic: a worker process gives the same numbers bit for bit.
        assert result.metrics == direct.metrics
        assert set(result.series) == set(direct.series)
        np.testing.assert_array_equal(result["theta"], direct["theta"])
        assert not result["theta"].flags.writeable


def test_rebuilt_result_keeps_the_result_api(scenarios):
    (result,) = run_batch(scenarios[:1], jobs=1, progress=False)
    assert result.coulomb_target == pytest.approx(0.285 / 3.8623e-4)  # Table 2: Fc / J
    assert fl.io.to_pandas(result).shape[0] == result.t.size


@pytest.mark.parametrize("jobs", [1, 2])
def test_a_failing_run_is_reraised_with_its_scenario_name(jobs):
    # RK4 on the LuGre plant diverges at dt = 1e-4 s (stable up to about 1e-5 s here).
    bad = fl.paper_scenario("lugre-62.8", "none").with_settings(dt=1e-4, t_end=1.0)
    good = _short("coulomb-62.8", "none", 0.05)
    with pytest.raises(BatchError, match="paper-lugre-62.8-none") as info:
        run_batch([good, bad], jobs=jobs, progress=False)
    assert info.value.scenario_name == "paper-lugre-62.8-none"
    assert isinstance(info.value.__cause__, SimulationError)


def test_empty_batch_and_bad_jobs():
    assert run_batch([], progress=False) == []
    with pytest.raises(ValueError, match="jobs"):
        run_batch([_short("coulomb-62.8", "none", 0.01)], jobs=0)


def test_abort_ends_running_workers_and_drops_queued_runs():
    import time
    from concurrent.futures import ProcessPoolExecutor

    from frictionlab.sim.batch import _abort, _ignore_interrupts

    pool = ProcessPoolExecutor(max_workers=2, initializer=_ignore_interrupts)
    futures = [pool.submit(time.sleep, 60) for _ in range(8)]  # 2 run, 6 wait
    while not any(f.running() for f in futures):
        time.sleep(0.01)
    processes = list(pool._processes.values())
    started = time.monotonic()
    _abort(pool)

    # The pool's manager thread joins the same processes and settles the futures after
    # _abort returns: when it wins the waitpid race, Process.is_alive() reads True for an
    # instant after the process has died (ECHILD in Popen.poll), and the waiting futures
    # are cancelled or failed with BrokenProcessPool depending on which it sees first. So
    # give it a moment; 5 s is far below the 60 s sleeps, so a worker that was not ended,
    # or a waiting run that started, still fails the test.
    def settled():
        return not any(p.is_alive() for p in processes) and all(f.done() for f in futures)

    while not settled() and time.monotonic() - started < 5.0:
        time.sleep(0.01)
    assert processes and not any(p.is_alive() for p in processes)
    for f in futures:  # none ran to the end: each was cancelled or broken off
        assert f.done() and (f.cancelled() or f.exception() is not None)


def test_batch_error_names_the_scenario_once():
    error = BatchError("paper-x", "scenario 'paper-x': the state became non-finite")
    assert str(error) == "scenario 'paper-x' failed: the state became non-finite"


@pytest.fixture
def python_sigint():
    """Python's own SIGINT handler (a test run started in the background ignores SIGINT)."""
    import signal

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_a_ctrl_c_while_the_pool_forks_stops_every_worker(monkeypatch, python_sigint):
    """A Ctrl-C is held back while the pool forks; it is raised as that block ends and
    must still stop the pool (the campaign found workers left running, and the parent
    waiting for them at exit, when it escaped the clean-up)."""
    import os
    import signal

    from frictionlab.sim import batch

    class InterruptedPool(batch.ProcessPoolExecutor):
        def __init__(self, *args, **kwargs):
            os.kill(os.getpid(), signal.SIGINT)  # noted, raised when the pool is complete
            super().__init__(*args, **kwargs)

    workers: list[int] = []
    abort = batch._abort

    def recording_abort(pool):
        workers.extend(p.pid for p in pool._processes.values())
        abort(pool)

    monkeypatch.setattr(batch, "ProcessPoolExecutor", InterruptedPool)
    monkeypatch.setattr(batch, "_abort", recording_abort)
    runs = [_short("coulomb-62.8", "none", 2.0), _short("coulomb-62.8", "fixed", 2.0)]
    with pytest.raises(KeyboardInterrupt):
        run_batch(runs, jobs=2, progress=False)
    assert len(workers) == 2
    # Killed and reaped: no worker process is left, not even a zombie. Checked at the OS
    # level, not with multiprocessing.active_children(): the pool's manager thread and
    # _abort both wait for the killed workers, and the one that loses that race leaves
    # its Process object without a return code although the process is gone (seen in
    # about one run in five), so active_children() would still list it.
    for pid in workers:
        with pytest.raises(ProcessLookupError):
            os.kill(pid, 0)


def test_a_ctrl_c_while_the_kernel_loads_is_raised_when_it_has_loaded(monkeypatch, python_sigint):
    """numba's loading or compiling is not cut in half (llvmlite's half-built objects
    print "Exception ignored ..." when collected; the campaign found one): the interrupt
    is noted and raised once the kernel call returns."""
    import os
    import signal
    import time

    from frictionlab.sim import kernel

    real = kernel.compiled_loop
    steps = []

    def interrupted(*args):
        os.kill(os.getpid(), signal.SIGINT)
        time.sleep(0.05)  # Python code, as numba's loader is: a plain handler raises here
        steps.append("loaded")
        return real(*args)

    monkeypatch.setattr(kernel, "compiled_loop", interrupted)
    with pytest.raises(KeyboardInterrupt):
        fl.simulate(_short("coulomb-62.8", "none", 1e-3))
    assert steps == ["loaded"]


_COLD_BATCH = """
import frictionlab as fl
from frictionlab.sim import kernel
from frictionlab.sim._precompile import is_compiled
from frictionlab.sim.batch import run_batch
from frictionlab.sim.engine import loop_inputs

runs = [fl.paper_scenario("coulomb-62.8", mode).with_settings(dt=1e-5, t_end=t_end)
        for mode, t_end in (("friedland-park", 0.05), ("friedland-park", 0.02), ("none", 0.03))]
assert not any(is_compiled(s) for s in runs)  # fresh caches
results = run_batch(runs, jobs=2, progress=False)
# Compiled by the workers, into the shared cache; this process compiled nothing.
assert all(is_compiled(s) for s in runs)
for s in runs:
    assert not kernel.compiled_loop(loop_inputs(s).layout).run_rk4.signatures
for s, r in zip(runs, results):
    assert r.metrics == fl.simulate(s).metrics, s.name  # loaded from that cache here
print("ok")
"""


def test_a_cold_batch_compiles_each_new_combination_in_the_workers(tmp_path):
    import os
    import subprocess
    import sys

    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
           "FRICTIONLAB_KERNEL_DIR": str(tmp_path / "loops")}  # fmt: skip
    done = subprocess.run(
        [sys.executable, "-c", _COLD_BATCH], env=env, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0 and done.stdout.strip() == "ok", done.stderr[-2000:]
