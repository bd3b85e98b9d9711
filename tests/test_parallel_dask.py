"""The Dask engine: a real ``distributed.LocalCluster`` (2 worker processes) gives the same
tables as the local process pool for the same seed, for every parallel function."""

from __future__ import annotations

import pandas as pd
import pytest
from distributed import Client, LocalCluster

from papa_analysis.cli import main
from papa_analysis.clustering import pass_location_clusters
from papa_analysis.errors import InputError, PapaError
from papa_analysis.fit import fit_pass
from papa_analysis.io import load_dataset
from papa_analysis.parallel import open_executor, parallel_map
from papa_analysis.power import study_power
from papa_analysis.simulate import Protocol, StudyConfig, save_simulated_study, simulate_study

SMALL = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=20))


@pytest.fixture(scope="module")
def client():
    # one cluster for the module: starting one costs seconds
    with (
        LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
        ) as cluster,
        Client(cluster) as c,
    ):
        yield c


@pytest.fixture(scope="module")
def study():
    return simulate_study(
        n_hhi=2, n_deception=1, n_informed=1, random_state=5, config=SMALL, jobs=1
    )


def _assert_same_dataset(a, b):
    for name, table in a.tables().items():
        pd.testing.assert_frame_equal(table, b.tables()[name], obj=name, check_exact=True)
    assert a.meta.provenance == b.meta.provenance


def test_the_cluster_has_two_worker_processes(client):
    assert len(client.scheduler_info()["workers"]) == 2
    assert parallel_map(abs, [-3, 1, -2], executor=client) == [3, 1, 2]


def test_simulation_on_the_cluster_equals_the_local_pool(client, study):
    local = simulate_study(
        n_hhi=2, n_deception=1, n_informed=1, random_state=5, config=SMALL, jobs=2
    )
    remote = simulate_study(
        n_hhi=2, n_deception=1, n_informed=1, random_state=5, config=SMALL, executor=client
    )
    _assert_same_dataset(local, remote)
    _assert_same_dataset(study, remote)


def test_streamed_simulation_on_the_cluster_writes_the_same_files(client, tmp_path):
    design = {"n_hhi": 2, "n_deception": 1, "n_informed": 1, "random_state": 5, "config": SMALL}
    local = save_simulated_study(tmp_path / "local", **design, jobs=2).path
    remote = save_simulated_study(tmp_path / "remote", **design, executor=client).path
    files = sorted(p.relative_to(local) for p in local.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(remote) for p in remote.rglob("*") if p.is_file())
    assert all((local / f).read_bytes() == (remote / f).read_bytes() for f in files)


def test_bootstrap_fit_on_the_cluster_equals_the_local_pool(client, study):
    options = {"bootstrap": 4, "cv_folds": 0, "n_starts": 1, "random_state": 3}
    local = fit_pass(study, jobs=2, **options)
    remote = fit_pass(study, executor=client, **options)
    pd.testing.assert_frame_equal(local.bootstrap, remote.bootstrap)
    pd.testing.assert_frame_equal(local.estimates, remote.estimates)


def test_gap_statistics_on_the_cluster_equal_the_local_pool(client, study):
    hhi = study.trials[study.trials["session_id"].str.startswith("hhi")]
    args = {"blocks": study.blocks, "n_refs": 10, "random_state": 2, "progress": False}
    local = pass_location_clusters(hhi, jobs=2, **args)
    remote = pass_location_clusters(hhi, executor=client, **args)
    pd.testing.assert_frame_equal(local.gaps, remote.gaps)


def test_power_sweep_on_the_cluster_equals_the_local_pool(client):
    args = {"config": SMALL, "random_state": 6}
    local = study_power("division-equivalence", [2, 3], 1, jobs=2, **args)
    remote = study_power("division-equivalence", [2, 3], 1, executor=client, **args)
    pd.testing.assert_frame_equal(local.replicates, remote.replicates)
    pd.testing.assert_frame_equal(local.summary, remote.summary)


def test_cli_scheduler_address_matches_jobs_1(client, tmp_path):
    common = ["simulate", "--seed", "9", "--hhi", "1", "--hai-deception", "1"]
    common += ["--hai-informed", "0", "--blocks", "1", "--trials", "5"]
    address = client.scheduler.address  # a running scheduler, as on another machine
    assert main([*common, "--out", str(tmp_path / "pool"), "--jobs", "1"]) == 0
    assert main([*common, "--out", str(tmp_path / "dask"), "--scheduler", address]) == 0
    _assert_same_dataset(load_dataset(tmp_path / "pool"), load_dataset(tmp_path / "dask"))


def test_local_scheduler_starts_and_stops_a_cluster():
    with open_executor("local:1") as executor:
        assert len(executor.scheduler_info()["workers"]) == 1
        assert parallel_map(abs, [-1, -2], executor=executor) == [1, 2]
    assert executor.status == "closed"


@pytest.mark.parametrize("value", ["local", "local:0", "local:two"])
def test_bad_local_scheduler_is_named(value):
    with pytest.raises(InputError, match="expected local:N with N >= 1"), open_executor(value):
        pass


def test_an_unreachable_scheduler_is_an_error_not_a_hang():
    # port 9 on the loopback (discard) has no dask scheduler
    with (
        pytest.raises(PapaError, match="no dask scheduler answered"),
        open_executor("tcp://127.0.0.1:9", timeout=1),
    ):
        pass
