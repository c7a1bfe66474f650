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
    assert cross["itae"].attrs["units"] == "rad s^2"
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
    assert seen == [4, 6, 8, 9]  # started from the 4 runs on disk: 3 chunks computed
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


def test_chunk_size_is_about_a_second_of_work_and_at_least_16_chunks():
    from frictionlab.sweep.run import chunk_size

    plan = expand(_gains())  # 9 runs of 1000 steps: ceil(9 / 16) = 1 run a chunk
    assert chunk_size(plan) == 1
    big = expand(fl.Sweep.from_dict({
        "base": "paper-coulomb-62.8-adaptive", "settings": {"t_end": 2.0, "dt": 1e-5},
        "axis": [{"path": "compensator.K", "linspace": [10.0, 200.0, 1000]}],
    }))  # fmt: skip
    # 2e5 steps x 100 ns = 20 ms a run: 50 runs are one second (CHUNK_SECONDS).
    assert chunk_size(big) == 50
