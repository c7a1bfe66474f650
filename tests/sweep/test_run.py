"""run_sweep: the runs equal single simulations; the Dataset's layout; files; resume."""

import math

import numpy as np
import pytest

import frictionlab as fl
from frictionlab.errors import SweepError
from frictionlab.sim.many import METRIC_NAMES
from frictionlab.sweep import expand, open_dataset

SHORT = {"t_end": 0.1, "dt": 1e-4}


def _gains(chunk=None, **options) -> fl.Sweep:
    return fl.Sweep.from_dict({
        "base": "paper-coulomb-62.8-adaptive",
        "settings": SHORT,
        "axis": [{"path": "compensator.K", "values": [36.0, 72.0, 144.0]},
                 {"path": "compensator.L", "logspace": [2.0, 4.0, 3]}],
        "sweep": {"chunk": chunk, **options} if chunk else options,
    })  # fmt: skip


def test_a_sweep_of_n_runs_equals_n_single_runs_metric_by_metric():
    sweep = _gains(chunk=4)
    ds = fl.run_sweep(sweep)
    plan = expand(sweep)
    assert ds["itae"].shape == (3, 3)
    flat = {name: ds[name].values.ravel() for name in METRIC_NAMES}
    for i, scenario in enumerate(plan.scenarios):
        single = fl.simulate(scenario).metrics.as_dict()
        for name in METRIC_NAMES:
            want = math.nan if single[name] is None else single[name]
            # simulate_many's reference engine is simulate itself (bit for bit); its batch
            # kernel runs the same block functions over arrays of runs, equal to rounding:
            # 1e-12 relative (the bound), NaN where a metric is null.
            np.testing.assert_allclose(flat[name][i], want, rtol=1e-12, atol=0.0,
                                       err_msg=f"{name} run {i}")  # fmt: skip
    assert (ds["status"].values == "ok").all()
    assert len(np.unique(flat["itae"])) == 9  # every run is its own


def test_a_failed_run_is_marked_with_its_reason_and_the_others_run():
    # The LuGre case at dt = 1e-4 s outruns RK4's limit of the bristle mode with a fast
    # observer (L = 1e4); the slow one stays finite over 0.1 s (both measured).
    sweep = fl.Sweep.from_dict({
        "base": "paper-lugre-62.8-adaptive", "settings": SHORT,
        "axis": [{"path": "compensator.L", "values": [100.0, 1.0e4]}],
    })  # fmt: skip
    ds = fl.run_sweep(sweep)
    assert ds["status"].values.tolist() == ["ok", "failed"]
    assert ds["reason"].values[0] == ""
    assert "non-finite" in ds["reason"].values[1]
    assert math.isnan(ds["itae"].values[1]) and math.isfinite(ds["itae"].values[0])
    assert ds.attrs["failed"] == 1 and ds.attrs["runs"] == 2


def test_dataset_layout_of_cross_zip_and_draws():
    cross = fl.run_sweep(_gains())
    assert cross["itae"].dims == ("compensator.K", "compensator.L")
    assert cross["itae"].attrs["units"] == "rad·s²"  # the one notation (sim.series.METRIC_UNITS)
    assert set(METRIC_NAMES) | {"status", "reason"} <= set(cross.data_vars)
    assert cross.attrs["sweep_sha256"] == expand(_gains()).digest
    assert cross.attrs["frictionlab_version"] == fl.__version__
    assert cross.attrs["axes"] == "compensator.K,compensator.L" and cross.attrs["draws"] == ""

    zipped = fl.run_sweep(_gains(mode="zip"))
    assert zipped["itae"].dims == ("run",) and zipped.sizes["run"] == 3
    assert zipped["compensator.L"].dims == ("run",)

    drawn = fl.run_sweep(fl.Sweep.from_dict({
        "base": "paper-coulomb-62.8-adaptive", "settings": SHORT,
        "draw": [{"path": "friction.Fc", "distribution": "normal", "mean": 0.285, "std": 0.02}],
        "sweep": {"draws": 4, "seed": 3},
    }))  # fmt: skip
    assert drawn["itae"].dims == ("run",) and drawn.sizes["run"] == 4
    np.testing.assert_array_equal(
        drawn["friction.Fc"].values, np.random.default_rng([3, 0]).normal(0.285, 0.02, 4)
    )
    assert drawn.attrs["draws"] == "friction.Fc"


def test_keep_traces_adds_each_series_over_time():
    ds = fl.run_sweep(fl.Sweep.from_dict({
        "base": "paper-coulomb-62.8-adaptive", "settings": {**SHORT, "output_rate": 100.0},
        "axis": [{"path": "compensator.K", "values": [36.0, 72.0]}],
        "sweep": {"keep": "traces"},
    }))  # fmt: skip
    assert ds["theta"].dims == ("compensator.K", "t")
    single = fl.simulate(expand(fl.Sweep.from_dict({
        "base": "paper-coulomb-62.8-adaptive", "settings": {**SHORT, "output_rate": 100.0},
        "axis": [{"path": "compensator.K", "values": [72.0]}],
    })).scenarios[0])  # fmt: skip
    # The batch kernel equals the single run to rounding (1e-12 relative, as the metrics;
    # 1e-15 rad absolute near theta's zero crossings, rounding of the 0.02 rad amplitude).
    np.testing.assert_allclose(ds["theta"].sel({"compensator.K": 72.0}).values, single["theta"],
                               rtol=1e-12, atol=1e-15)  # fmt: skip
    np.testing.assert_array_equal(ds["t"].values, single.t)


@pytest.mark.parametrize("fmt", ["netcdf", "zarr"])
def test_the_files_read_back_as_the_same_dataset(tmp_path, fmt):
    ds = fl.run_sweep(_gains(chunk=4), tmp_path / "out", fmt=fmt)
    name = {"netcdf": "results.nc", "zarr": "results.zarr"}[fmt]
    back = open_dataset(tmp_path / "out" / name)
    assert back.identical(ds)
    assert sorted(p.name for p in (tmp_path / "out" / "chunks").iterdir()) == [
        "chunk-000000.npz",
        "chunk-000001.npz",
        "chunk-000002.npz",
    ]  # fmt: skip  9 runs, 4 a chunk


class _Stop(KeyboardInterrupt):
    pass


def test_interrupted_then_resumed_gives_the_same_dataset_and_computes_only_the_rest(tmp_path):
    whole = fl.run_sweep(_gains(chunk=2))
    out = tmp_path / "out"

    def stop_after_two_chunks(done, total):
        if done >= 4:
            raise _Stop  # a Ctrl-C as the second chunk has landed

    with pytest.raises(_Stop):
        fl.run_sweep(_gains(chunk=2), out, progress=stop_after_two_chunks)
    chunks = sorted((out / "chunks").iterdir())
    assert len(chunks) == 2 and not (out / "results.nc").exists()
    stamps = [p.stat().st_mtime_ns for p in chunks]
    partial = out / "chunks" / ".chunk-000002.npz.k1ll3d.tmp"  # what a kill mid-write leaves
    partial.write_bytes(b"PK\x03")
    seen = []
    resumed = fl.run_sweep(_gains(chunk=2), out, resume=True, progress=lambda d, n: seen.append(d))
    # From the 4 runs on disk, 3 chunks computed (2, 2 and 1 runs, in the order they land).
    assert seen[0] == 4 and seen[-1] == 9 and len(seen) == 4
    assert sorted(np.diff(seen).tolist()) == [1, 2, 2]
    assert [p.stat().st_mtime_ns for p in chunks] == stamps  # the stored ones untouched
    assert resumed.identical(whole)
    assert not partial.exists()
    assert open_dataset(out / "results.nc").identical(whole)


def test_resume_refuses_another_sweep_and_a_folder_without_one(tmp_path):
    out = tmp_path / "out"
    fl.run_sweep(_gains(chunk=4), out)
    other = fl.Sweep.from_dict({
        "base": "paper-coulomb-62.8-adaptive", "settings": SHORT,
        "axis": [{"path": "compensator.K", "values": [36.0, 72.0, 145.0]},
                 {"path": "compensator.L", "logspace": [2.0, 4.0, 3]}],
        "sweep": {"chunk": 4},
    })  # fmt: skip
    with pytest.raises(SweepError, match="holds another sweep"):
        fl.run_sweep(other, out, resume=True)
    with pytest.raises(SweepError, match="holds no sweep"):
        fl.run_sweep(other, tmp_path / "empty", resume=True)
    foreign = tmp_path / "foreign"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("mine", encoding="utf-8")
    with pytest.raises(FileExistsError):
        fl.run_sweep(other, foreign)
    assert (foreign / "notes.txt").read_text(encoding="utf-8") == "mine"


def test_chunk_size_keeps_the_batch_kernels_block_within_a_second_of_work():
    from frictionlab.sweep.run import BATCH_RUNS, LANE_RUNS, chunk_size

    assert (BATCH_RUNS, LANE_RUNS) == (64, 8)  # sim/_batchrun.CHUNK_RUNS; AVX-512 doubles

    def plan(n, t_end, dt, chunk=None):
        return expand(fl.Sweep.from_dict({
            "base": "paper-coulomb-62.8-adaptive", "settings": {"t_end": t_end, "dt": dt},
            "axis": [{"path": "compensator.K", "linspace": [10.0, 200.0, n]}],
            "sweep": {"chunk": chunk} if chunk else {},
        }))  # fmt: skip

    # 9 short runs: one chunk (fewer runs than a batch block).
    assert chunk_size(plan(9, 0.1, 1e-4)) == 9
    # 1000 runs of 2e5 steps, 8 ms each at 40 ns a run-step: 125 would be a second;
    # ceil(1000 / 16) = 63 is below the batch block, so 64.
    assert chunk_size(plan(1000, 2.0, 1e-5)) == 64
    # 10,000 such runs: ceil(10000 / 16) = 625 chunks' worth is over a second: 125.
    assert chunk_size(plan(10_000, 2.0, 1e-5)) == 125
    # runs of 2e6 steps (0.08 s each): 12 is a second, a lane of 8 is the floor anyway.
    assert chunk_size(plan(100, 2.0, 1e-6)) == 12
    # 20 s at 1 us (0.8 s a run): one run would be a second; a lane of 8 runs still.
    assert chunk_size(plan(100, 20.0, 1e-6)) == 8
    assert chunk_size(plan(100, 2.0, 1e-6, chunk=5)) == 5


def test_chunks_on_several_threads_give_the_dataset_of_one():
    sweep = _gains(chunk=2)  # 5 chunks: the first alone, then 4 on 2 threads
    assert fl.run_sweep(sweep, jobs=2).identical(fl.run_sweep(sweep, jobs=1))
