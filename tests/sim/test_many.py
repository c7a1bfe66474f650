"""simulate_many: the reference engine's arrays equal single runs; failures and refusals."""

import math

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.sim.many import METRIC_NAMES


def _short(case: str, mode: str, t_end: float = 0.05, dt: float = 1e-5) -> fl.Scenario:
    return fl.paper_scenario(case, mode).with_settings(dt=dt, t_end=t_end, output_rate=2000.0)


def _metrics_of(result: fl.SimulationResult) -> list[float]:
    return [math.nan if v is None else v for v in result.metrics.as_dict().values()]


def test_metric_names_are_those_of_metrics_json():
    result = fl.simulate(_short("coulomb-62.8", "none", 0.01))
    assert METRIC_NAMES == tuple(result.metrics.as_dict())


def test_single_engine_equals_simulate_and_keeps_traces():
    base = _short("lugre-62.8", "adaptive")
    scenarios = [base, base.with_values({"compensator.K": 36.0})]
    runs = fl.simulate_many(scenarios, keep="traces", engine="single")
    assert runs.ok.tolist() == [True, True]
    assert runs.reason == ("", "")
    for i, scenario in enumerate(scenarios):
        direct = fl.simulate(scenario)
        got = [runs.metrics[name][i] for name in METRIC_NAMES]
        np.testing.assert_array_equal(got, _metrics_of(direct))  # the same run, bit for bit
        for k, column in enumerate(runs.columns):
            np.testing.assert_array_equal(runs.traces[i, :, k], direct[column])
        np.testing.assert_array_equal(runs.time, direct.t)
    assert runs.metrics["itae"][0] != runs.metrics["itae"][1]
    assert "t" not in runs.columns and "theta" in runs.columns


def test_a_metric_that_does_not_apply_is_nan():
    runs = fl.simulate_many([_short("coulomb-62.8", "none", 0.01)], engine="single")
    assert math.isnan(runs.metrics["final_a_c_hat"][0])  # none has no estimate: null
    assert runs.traces is None and runs.time is None and runs.columns == ()


def test_traces_of_different_structures_are_refused():
    scenarios = [_short("lugre-62.8", "adaptive"), _short("lugre-62.8", "none")]
    with pytest.raises(fl.ParameterError, match="scenario 1 .* keep='traces' needs one loop"):
        fl.simulate_many(scenarios, keep="traces", engine="single")


def test_a_failed_run_is_marked_and_the_others_run():
    # RK4 on the LuGre plant diverges at dt = 1e-4 s (stable up to about 1e-5 s here;
    # tests/sim/test_batch.py uses the same case).
    bad = fl.paper_scenario("lugre-62.8", "none").with_settings(dt=1e-4, t_end=0.5)
    good = _short("coulomb-62.8", "none", 0.02)
    runs = fl.simulate_many([good, bad, good], engine="single")
    assert runs.ok.tolist() == [True, False, True]
    assert runs.reason[0] == runs.reason[2] == ""
    assert "paper-lugre-62.8-none" in runs.reason[1]
    assert all(math.isnan(runs.metrics[name][1]) for name in METRIC_NAMES)
    assert runs.metrics["itae"][0] == fl.simulate(good).metrics.itae


def test_options_are_refused_with_their_name():
    good = _short("coulomb-62.8", "none", 0.01)
    with pytest.raises(fl.ParameterError, match="simulate_many.keep"):
        fl.simulate_many([good], keep="all")
    with pytest.raises(fl.ParameterError, match="simulate_many.engine"):
        fl.simulate_many([good], engine="gpu")
    with pytest.raises(fl.ParameterError, match="simulate_many.jobs"):
        fl.simulate_many([good], jobs=0)
    with pytest.raises(fl.ParameterError, match="scenario 1 is a str"):
        fl.simulate_many([good, "paper-lugre-62.8-adaptive"])


# ------------------------------------------------------------------ the batch kernel

_LUGRE = {"model": "lugre", "Fc": 0.285, "Fs": 0.335, "ws": 0.01, "Fv": 0.018,
          "sigma0": 3.5e4, "sigma1": 0.1}  # fmt: skip  # Table 2
# Loops beyond the paper's: a friction model or compensator of the catalogue put into
# the paper's Coulomb or LuGre adaptive scenario (numbers from tests/sim/
# test_block_codegen.py's EXAMPLES). coulomb-stick has the exact stick phase.
OTHERS = {
    "coulomb-stick": ("paper-coulomb-62.8-adaptive",
                      {"friction": {"model": "coulomb-stick", "Fc": 0.285, "Fs": 0.335}}),
    "karnopp+adaptive-smooth": ("paper-coulomb-62.8-none", {
        "friction": {"model": "karnopp", "Fc": 0.285, "Fs": 0.335, "dv": 1e-3, "Fv": 0.01},
        "compensator": {"kind": "adaptive-smooth", "K": 72.0, "L": 1296.0, "epsilon": 0.01}}),
    "gms+multi-parameter": ("paper-coulomb-62.8-none", {
        "friction": {"model": "gms", "k": (2e4, 1e4, 5e3), "alpha": (0.5, 0.3, 0.2),
                     "sigma": (0.1, 0.0, 0.2), "Fc": 0.285, "Fs": 0.335, "ws": 0.01,
                     "C": 20.0},
        "compensator": {"kind": "multi-parameter", "K": 72.0,
                        "gamma": (1296.0, 5184.0, 1296.0)}}),
    "lugre+lugre-observer": ("paper-lugre-62.8-none", {
        "compensator": {"kind": "lugre-observer", "friction": _LUGRE, "k": 1e-3}}),
}  # fmt: skip
PAPER = [f"paper-{case}-{mode}" for case in ("coulomb-62.8", "lugre-62.8")
         for mode in ("none", "fixed", "adaptive", "friedland-park")]  # fmt: skip


def _base(name: str) -> fl.Scenario:
    if name in OTHERS:
        paper, change = OTHERS[name]
        data = fl.get_scenario(paper).model_dump(mode="json")
        data.update(change)
        scenario = fl.Scenario.from_dict(data)
    else:
        scenario = fl.get_scenario(name)
    return scenario.with_settings(dt=1e-5, t_end=0.1, output_rate=1000.0)


def _variants(base: fl.Scenario) -> list[fl.Scenario]:
    """Three runs of one loop with different numbers: the inertia, and on the LuGre plant
    its Coulomb level (each run its own 1/h(w) table: the kernel's stacked arrays)."""
    J = base.plant.J
    out = [base, base.with_values({"plant.J": 1.1 * J}), base.with_values({"plant.J": 0.9 * J})]
    if isinstance(base.friction, fl.LuGre):
        out[1] = out[1].with_values({"friction.Fc": 0.27})
    return out


def _assert_batch_equals_single(batch, single):
    """Metric by metric, the batch kernel's run is the single run's.

    Not bit for bit: numba compiles both with fastmath "contract", which lets LLVM fuse
    a*b + c into one rounding where it chooses, and it chooses per compiled context (the
    single loop's rk4_step is a function of its own, the batch kernel's is inlined into
    the loop over runs and vectorised). The state then differs from step to step in the
    last bit (measured on the LuGre adaptive loop: w first differs by 7e-21 rad/s at
    step 215), and the metrics by a few 1e-16 relative (at most 2.3e-15 measured over
    0.5 s runs of the paper's loops); 1e-12 leaves room for longer runs.
    """
    assert batch.ok.tolist() == single.ok.tolist()
    # A diverging run's message names the step that failed and the state at its start,
    # which the divergence has grown from the last-bit differences (see the test of it),
    # and on LuGre from those of 1/h(w), tabulated in the single loop and computed in the
    # batch kernel (agreeing to 8e-15, tests/friction/test_tables.py): the observer's
    # divergence at damping 0.35 reached overflow 3 steps earlier in the batch (measured:
    # step 13480 against 13483 of a blow-up from |w| ~ 1 to 1e308). So the step is
    # compared to within 10, the rest of the message exactly.
    for mine, theirs in zip(batch.reason, single.reason, strict=True):
        head, step = _failed_step(mine)
        assert (head, None if step is None else pytest.approx(step, abs=10)) == _failed_step(
            theirs
        )
    for name in METRIC_NAMES:
        a, b = batch.metrics[name], single.metrics[name]
        np.testing.assert_array_equal(np.isnan(a), np.isnan(b), err_msg=name)
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=0.0, err_msg=name)


def _failed_step(why: str) -> tuple[str, int | None]:
    """A failure's message without the failing step's time, index and state, and the index."""
    if "became non-finite in the RK4 step from t = " not in why:
        return why, None
    head, rest = why.split("became non-finite in the RK4 step from t = ")
    step = int(rest.split("(step ")[1].split(" of ")[0])
    tail = rest.split(" s (step ")[1].split(" of ", 1)[1].split("state at the start")[0]
    return head + tail, step


@pytest.mark.parametrize("name", PAPER + sorted(OTHERS))
def test_batch_equals_single_for_every_paper_loop_and_others(name):
    scenarios = _variants(_base(name))
    batch = fl.simulate_many(scenarios, engine="batch", jobs=1)
    single = fl.simulate_many(scenarios, engine="single")
    assert batch.ok.all()
    _assert_batch_equals_single(batch, single)


def test_batch_traces_equal_single_traces_and_threads_change_nothing(monkeypatch):
    from frictionlab.sim import _batchrun

    scenarios = _variants(_base("paper-lugre-62.8-adaptive"))
    one = fl.simulate_many(scenarios, keep="traces", jobs=1)
    monkeypatch.setattr(_batchrun, "CHUNK_RUNS", 1)  # three chunks on two threads
    two = fl.simulate_many(scenarios, keep="traces", jobs=2)
    single = fl.simulate_many(scenarios, keep="traces", engine="single")
    assert one.columns == single.columns
    np.testing.assert_array_equal(one.time, single.time)
    # The traces carry the same last-bit differences as the metrics (see above).
    np.testing.assert_allclose(one.traces, single.traces, rtol=1e-9, atol=1e-15)
    # Each run is computed by one thread, the same code whatever the chunking: bit for bit.
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(one.metrics[name], two.metrics[name])
    np.testing.assert_array_equal(one.traces, two.traces)


def test_a_diverging_run_is_failed_with_its_reason_and_the_others_are_not_touched():
    # RK4 on the paper's LuGre plant diverges at dt = 1e-4 s with sigma0 = 3.5e4 N·m/rad
    # (at t = 0.1772 s); sigma0 = 1e4 and 3e3 run (tried with engine="single").
    base = fl.paper_scenario("lugre-62.8", "none").with_settings(dt=1e-4, t_end=0.5)
    scenarios = [base.with_values({"friction.sigma0": s}) for s in (1e4, 3.5e4, 3e3)]
    batch = fl.simulate_many(scenarios, jobs=1)
    single = fl.simulate_many(scenarios, engine="single")
    assert batch.ok.tolist() == [True, False, True]
    assert "became non-finite in the RK4 step from t = 0.1772 s" in batch.reason[1]
    _assert_batch_equals_single(batch, single)  # the same step, the others' metrics

    # The state at that step: the divergence (to |w| ~ 5e263 rad/s in 1772 steps) has
    # grown the last-bit differences of the two compilations to about 1e-3 relative
    # (measured: w = 5.32181e+263 against 5.316e+263).
    def state(why):
        text = why.split("state at the start of that step: ")[1].split(". ")[0]
        return [float(item.split("=")[1]) for item in text.split(", ")]

    np.testing.assert_allclose(state(batch.reason[1]), state(single.reason[1]), rtol=1e-2)


def test_dopri5_runs_are_run_one_by_one_beside_the_batch():
    rk4 = _base("paper-coulomb-62.8-fixed")
    dopri5 = rk4.with_settings(integrator="dopri5")
    runs = fl.simulate_many([rk4, dopri5, rk4])
    single = fl.simulate_many([rk4, dopri5, rk4], engine="single")
    _assert_batch_equals_single(runs, single)
    assert runs.metrics["itae"][1] == single.metrics["itae"][1]  # the same run, bit for bit


def test_sampled_and_jumping_loops_are_run_one_by_one_beside_the_batch():
    # The batch loop has neither sample instants nor jumps (sim/_batchrun.py): a sampled
    # loop and a GMS loop (element modes) must give exactly their single runs' numbers.
    rk4 = _base("paper-coulomb-62.8-adaptive")
    sampled = rk4.with_values({"controller.sample_time": 1e-3})
    gms = _base("gms+multi-parameter")
    runs = fl.simulate_many([rk4, sampled, gms, rk4])
    single = fl.simulate_many([rk4, sampled, gms, rk4], engine="single")
    _assert_batch_equals_single(runs, single)
    for i in (1, 2):  # the same runs, bit for bit
        assert runs.metrics["itae"][i] == single.metrics["itae"][i]
    assert runs.metrics["itae"][1] != runs.metrics["itae"][0]  # the sample time did count


def test_batch_refuses_traces_of_different_grids_naming_the_field():
    base = _base("paper-coulomb-62.8-none").with_settings(t_end=0.01)
    with pytest.raises(fl.ParameterError, match=r"scenario 1 .* settings\.dt = 2e-05"):
        fl.simulate_many([base, base.with_settings(dt=2e-5)], keep="traces")
    with pytest.raises(fl.ParameterError, match=r"settings\.output_rate"):
        fl.simulate_many([base, base.with_settings(output_rate=500.0)], keep="traces")
    other = _base("paper-coulomb-62.8-adaptive").with_settings(t_end=0.01)
    with pytest.raises(fl.ParameterError, match="scenario 1 .* one loop structure"):
        fl.simulate_many([base, other], keep="traces")
    # Metrics alone: grouped, each group its kernel.
    runs = fl.simulate_many([base, other, base.with_settings(dt=2e-5)])
    assert runs.ok.all()
    assert runs.metrics["itae"][0] == fl.simulate_many([base]).metrics["itae"][0]


def test_the_loop_over_runs_is_vectorised_across_runs():
    # inspect_asm needs a module compiled in this process, not loaded from numba's cache.
    import re

    import llvmlite.binding as llvm

    from frictionlab.sim import _batch, _codegen
    from frictionlab.sim.engine import _estimate_target, loop_inputs

    base = _base("paper-coulomb-62.8-adaptive").with_settings(t_end=1e-4)
    inputs = [loop_inputs(base)] * 2
    packed = _batch.pack(inputs, [_estimate_target(base)] * 2, base.settings, False)
    module = _codegen.source_module(_batch.batch_source(packed.batch, cache=False))
    p = packed
    # The entry the runs of a loop without exact stick spend their steps in (the one that
    # tests each step is the same loop with the test, compiled for a run that failed).
    steps = module.batch_steps_lazy
    steps(p.X, p.Q, p.dt, 0, 0, p.n_steps, p.decimation, p.ACC, p.out, p.keep, 0, 0, 0,
          p.decimation)  # fmt: skip
    asm = steps.inspect_asm(steps.signatures[0])
    wide = "zmm" if "+avx512f" in llvm.get_host_cpu_features().flatten() else "ymm"
    # Packed FMAs on full-width registers: 8 runs per instruction with AVX-512 (the
    # step's arithmetic; a scalar loop would have vfmadd...sd on xmm only).
    packed_fma = re.findall(rf"vfn?m(?:add|sub)\d+pd\s+[^\n]*%{wide}", asm)
    assert len(packed_fma) > 20, f"{len(packed_fma)} packed FMAs on {wide}"
    # The frame is realigned to 64 bytes for the spilled registers (alignstack(64),
    # sim/_batchcompiler.py): without it a spill crossed a cache line or not by chance.
    assert re.search(r"andq\s+\$-64, %rsp", asm), "the batch kernel's stack is not realigned"


def test_no_scenarios_give_empty_arrays():
    for engine in ("batch", "single"):
        runs = fl.simulate_many([], engine=engine)
        assert len(runs) == 0 and runs.metrics["itae"].shape == (0,) and runs.reason == ()


def test_the_single_engine_refuses_traces_of_different_grids_too():
    base = _base("paper-coulomb-62.8-none").with_settings(t_end=0.01)
    with pytest.raises(fl.ParameterError, match=r"settings\.t_end = 0\.02"):
        fl.simulate_many([base, base.with_settings(t_end=0.02)], keep="traces", engine="single")


def test_a_stop_request_ends_a_chunk_between_two_calls_of_the_kernel():
    import threading

    from frictionlab.sim import _batch
    from frictionlab.sim.engine import _estimate_target, loop_inputs

    base = _base("paper-coulomb-62.8-adaptive")
    packed = _batch.pack([loop_inputs(base)], [_estimate_target(base)], base.settings, False)
    module = _batch.batch_module(packed.batch)
    stop = threading.Event()
    stop.set()
    assert _batch.run_chunk(module, packed, 0, 1, stop) is False
    assert (packed.ACC[0] == 0.0).all()  # no step was taken: ITAE untouched
    assert _batch.run_chunk(module, packed, 0, 1, threading.Event()) is True
    assert packed.ACC[0, 0] == fl.simulate_many([base]).metrics["itae"][0]


def test_a_run_beyond_rk4s_limit_is_failed_with_the_single_runs_message():
    # The LuGre adaptive loop at dt = 1e-5 s over 2 s with an underdamped observer
    # (damping K / (2 sqrt(L)) = 0.42 and 0.35) outruns LuGre's RK4 limit (checked after
    # the run, state finite) and diverges, respectively (benchmarks/bench_sweep.py's grid
    # stays above 0.5 for that reason); the paper's design (K = 72, L = 1296) runs.
    base = fl.get_scenario("paper-lugre-62.8-adaptive").with_settings(dt=1e-5, t_end=2.0)
    gains = [(36.0, 1833.0), (36.0, 2592.0), (72.0, 1296.0)]
    scenarios = [base.with_values({"compensator.K": K, "compensator.L": L}) for K, L in gains]
    batch = fl.simulate_many(scenarios, jobs=1)
    single = fl.simulate_many(scenarios, engine="single")
    assert batch.ok.tolist() == [False, False, True]
    assert "beyond RK4's stability limit" in batch.reason[0]
    assert "became non-finite" in batch.reason[1]
    _assert_batch_equals_single(batch, single)


@pytest.mark.parametrize("name", ["paper-lugre-62.8-adaptive", "lugre+lugre-observer"])
def test_the_lugre_batch_kernels_read_no_table_and_call_no_exp(name):
    # Each run reading its own row of LuGre's 1/h(w) table is a gather per coefficient in
    # the vectorised loop (24 a step), and math.exp (the LuGre observer's h) a call per
    # run: the batch kernel compiles their batch forms instead (friction/models.py's
    # lugre_force_batch, observers/lugre_observer.py's bristle rate; both with exp_neg).
    from frictionlab.sim import _batch
    from frictionlab.sim._codegen import loop_source
    from frictionlab.sim.engine import _estimate_target, loop_inputs

    base = _base(name)
    inputs = [loop_inputs(base)] * 2
    packed = _batch.pack(inputs, [_estimate_target(base)] * 2, base.settings, False)
    source = _batch.batch_source(packed.batch, cache=False)
    single = loop_source(inputs[0].layout, cache=False)
    assert "gtab[" in single and "gtab[" not in source  # the single loop reads the table
    assert "force=frictionlab.friction.models.lugre_force_batch" in source
    assert "_b_friction_tables__exp_neg(" in source and "math.exp(" not in source
    assert ("math.exp(" in single) == (name == "lugre+lugre-observer")


def test_a_chunk_runs_in_aligned_arrays_of_its_own_and_lands_in_the_batch():
    import threading

    from frictionlab.sim import _batch
    from frictionlab.sim.engine import _estimate_target, loop_inputs

    a = _batch._aligned(np.arange(24.0).reshape(3, 8)[:, 2:7])
    assert a.ctypes.data % _batch.ALIGN == 0 and a.flags.c_contiguous
    np.testing.assert_array_equal(a, np.arange(24.0).reshape(3, 8)[:, 2:7])
    base = _base("paper-coulomb-62.8-adaptive").with_settings(t_end=0.01)
    scenarios = _variants(base)
    inputs = [loop_inputs(s) for s in scenarios]
    packed = _batch.pack(inputs, [_estimate_target(s) for s in scenarios], base.settings, False)
    module = _batch.batch_module(packed.batch)
    # Run 1 alone (columns 1:2), then runs 0 and 2: each lands in its own column.
    for j0, j1 in ((1, 2), (0, 1), (2, 3)):
        assert _batch.run_chunk(module, packed, j0, j1, threading.Event())
    single = fl.simulate_many(scenarios, engine="single")
    np.testing.assert_allclose(packed.ACC[0], single.metrics["itae"], rtol=1e-12, atol=0)


def test_blocks_of_runs_change_no_number_and_a_refusal_comes_before_any_run(monkeypatch):
    # simulate_batch builds and packs BLOCK_RUNS runs while the threads integrate the
    # ones before: blocks of 2 (three groups of one layout, one of another, a dopri5 run
    # one by one) must give the same numbers as one block, bit for bit (each run's
    # arithmetic is its own whatever its neighbours: chunks have arrays of their own).
    from frictionlab.sim import _batch, _batchrun

    coulomb = _variants(_base("paper-coulomb-62.8-adaptive").with_settings(t_end=0.02))
    lugre = _base("paper-lugre-62.8-fixed").with_settings(t_end=0.02)
    scenarios = [*coulomb, lugre, coulomb[0].with_settings(integrator="dopri5"), coulomb[1]]
    whole = fl.simulate_many(scenarios, jobs=2)
    monkeypatch.setattr(_batchrun, "BLOCK_RUNS", 2)
    blocks = fl.simulate_many(scenarios, jobs=2)
    assert whole.ok.all() and blocks.reason == whole.reason
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(blocks.metrics[name], whole.metrics[name])
    # A scenario that fails its validation (a step made negative behind pydantic's back)
    # is refused before any chunk runs, wherever it is in the list.
    bad = lugre.model_copy(update={"settings": lugre.settings.model_copy(update={"dt": -1.0})})
    calls = []
    monkeypatch.setattr(_batch, "run_chunk", lambda *args: calls.append(args))
    with pytest.raises(fl.ParameterError, match="dt"):
        fl.simulate_many([*scenarios, bad], jobs=2)
    assert calls == []


def test_a_failed_run_is_found_lazily_and_changes_no_other_runs_number(monkeypatch):
    # batch_steps_lazy leaves out the per-step test; run_chunk reads the state at the end
    # of each time chunk and integrates a run that failed in it again, alone, step by step
    # tested (_batch._replay_failures). The diverging run of the test above fails at step
    # 1772: with time chunks of 500 steps, in the fourth. 32 runs, so that the vectorised
    # loop runs them, with traces; the same batch with a stable run in that column gives
    # every other run the same state, accumulators and trace, bit for bit.
    import threading

    from frictionlab.sim import _batch
    from frictionlab.sim.engine import _estimate_target, loop_inputs

    base = fl.paper_scenario("lugre-62.8", "none").with_settings(dt=1e-4, t_end=0.5)
    sigma0 = [*np.geomspace(3e3, 1.2e4, 32)]
    monkeypatch.setattr(_batch, "CHUNK_STEPS", 500)
    results = {}
    for failing in (3.5e4, 5e3):
        values = sigma0[:5] + [failing] + sigma0[6:]
        scenarios = [base.with_values({"friction.sigma0": float(s)}) for s in values]
        inputs = [loop_inputs(s) for s in scenarios]
        packed = _batch.pack(inputs, [_estimate_target(s) for s in scenarios], base.settings,
                             True)  # fmt: skip
        module = _batch.batch_module(packed.batch)
        calls = []
        with monkeypatch.context() as spy:  # each entry's calls: (entry, first step, runs)
            for name in ("batch_steps", "batch_steps_lazy"):
                function = getattr(module, name)
                spy.setattr(module, name, lambda *a, f=function, k=name, c=calls: (
                    c.append((k, a[3], a[-3] - a[-4])), f(*a))[1])  # fmt: skip
            assert _batch.run_chunk(module, packed, 0, 32, threading.Event())
        results[failing] = (packed, calls)
    failed, calls = results[3.5e4]
    stable = results[5e3][0]
    fail_step = failed.ACC[_batch.B_FAIL_STEP]
    assert fail_step[5] == 1772 and (np.delete(fail_step, 5) == -1).all()
    others = np.arange(32) != 5
    np.testing.assert_array_equal(failed.X[:, others], stable.X[:, others])
    np.testing.assert_array_equal(failed.ACC[:, others], stable.ACC[:, others])
    np.testing.assert_array_equal(failed.out[others], stable.out[others])
    # Lazily throughout; the failed run alone (one run: 1 column) again over the fourth.
    starts = range(0, 5000, 500)
    assert calls == [("batch_steps_lazy", n, 32) for n in starts[:4]] + [
        ("batch_steps", 1500, 1)] + [("batch_steps_lazy", n, 32) for n in starts[4:]]
    # What the state is read for: a component inf or NaN, not the state's sum (which
    # overflows with every component finite).
    probe, nx = module.nonfinite_probe, module.NX
    assert probe((1e308,) * nx) == 0.0
    assert math.isnan(probe((1.0,) * (nx - 1) + (math.inf,)))
    assert math.isnan(probe((math.nan,) * nx))


def test_runs_that_fail_on_two_threads_are_found_and_reported(monkeypatch):
    # Chunks of 2 runs on 2 threads, a diverging run in each: the tested entry is called
    # (loaded, or compiled, once) from the pool's threads.
    from frictionlab.sim import _batch, _batchrun

    base = fl.paper_scenario("lugre-62.8", "none").with_settings(dt=1e-4, t_end=0.3)
    scenarios = [base.with_values({"friction.sigma0": s}) for s in (1e4, 3.5e4, 3.5e4, 3e3)]
    monkeypatch.setattr(_batchrun, "CHUNK_RUNS", 2)
    monkeypatch.setattr(_batch, "CHUNK_STEPS", 500)
    two = fl.simulate_many(scenarios, jobs=2)
    one = fl.simulate_many(scenarios, jobs=1)
    assert two.ok.tolist() == [True, False, False, True]
    assert two.reason == one.reason
    assert "in the RK4 step from t = 0.1772 s" in two.reason[1]
    for name in METRIC_NAMES:
        np.testing.assert_array_equal(two.metrics[name], one.metrics[name])
