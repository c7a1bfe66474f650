"""The Dask path: a LocalCluster of worker processes gives the local Dataset to the bit,
also when a worker is killed while the sweep runs (Dask reruns its tasks elsewhere)."""

import os
import signal

import pytest

import frictionlab as fl

distributed = pytest.importorskip("distributed")

SWEEP = {
    "base": "paper-coulomb-62.8-adaptive",
    "settings": {"t_end": 0.1, "dt": 1e-4},
    "axis": [{"path": "compensator.K", "values": [36.0, 72.0, 144.0]},
             {"path": "compensator.L", "logspace": [2.0, 4.0, 4]}],
    "sweep": {"chunk": 2},
}  # fmt: skip


@pytest.fixture(scope="module")
def local_dataset():
    return fl.run_sweep(fl.Sweep.from_dict(SWEEP))


@pytest.fixture(scope="module")
def cluster():
    """The LocalCluster ``--cluster local`` starts (2 worker processes), shared by the tests
    (starting one costs seconds)."""
    from frictionlab.sweep.run import _client

    with _client(None, "local", 2) as client:
        assert client.cluster.processes and len(client.scheduler_info()["workers"]) == 2
        yield client.cluster


def test_the_scheduler_path_gives_the_local_dataset_bit_for_bit(local_dataset, cluster, tmp_path):
    seen = []
    ds = fl.run_sweep(
        fl.Sweep.from_dict(SWEEP), tmp_path / "out", scheduler=cluster.scheduler_address,
        on_client=lambda client: seen.append(client.dashboard_link),
    )  # fmt: skip
    assert ds.identical(local_dataset)
    assert seen and seen[0].startswith("http")
    assert len(list((tmp_path / "out" / "chunks").iterdir())) == 6


def test_a_worker_killed_half_way_changes_nothing(cluster):
    # Chunks of about 0.1 s (4 runs of 2e6 steps at about 10 ns a run-step in the batch
    # kernel, docs/performance.md), so the killed worker is busy with one when it dies.
    # (With chunks ten times shorter it could die holding a computed chunk not yet
    # fetched, which run.py's _compute now waits for again: distributed raised a
    # RuntimeError from the failed fetch once in CI.)
    slow = {**SWEEP, "settings": {"t_end": 2.0, "dt": 1e-6},
            "axis": [{"path": "compensator.K", "linspace": [36.0, 144.0, 16]}],
            "sweep": {"chunk": 4}}  # fmt: skip
    with distributed.Client(cluster) as client:
        pids = list(client.run(os.getpid).values())
    killed = []

    def kill_one_worker(done, total):
        if 0 < done < total and not killed:
            os.kill(pids[0], signal.SIGKILL)  # its nanny starts a new one; its tasks rerun
            killed.append(done)

    ds = fl.run_sweep(
        fl.Sweep.from_dict(slow), scheduler=cluster.scheduler_address, progress=kill_one_worker
    )
    assert killed, "the worker was never killed: the test proved nothing"
    assert ds.identical(fl.run_sweep(fl.Sweep.from_dict(slow)))
