"""The local process pool: its workers share the cores instead of each taking them all."""

from __future__ import annotations

import os

import pytest

from papa_analysis.errors import InputError
from papa_analysis.parallel import THREAD_VARIABLES, default_jobs, parallel_map, share_cores


def _blas_threads(_: object) -> tuple[int, str]:
    from threadpoolctl import threadpool_info

    blas = [pool["num_threads"] for pool in threadpool_info() if pool["user_api"] == "blas"]
    return max(blas), os.environ["OPENBLAS_NUM_THREADS"]


def test_each_pool_worker_gets_its_share_of_the_cores():
    share = max(1, default_jobs() // 2)
    assert parallel_map(_blas_threads, [1, 2, 3], jobs=2) == [(share, str(share))] * 3


def test_share_cores_sets_the_pools_and_the_environment_of_child_processes(monkeypatch):
    from threadpoolctl import threadpool_info, threadpool_limits

    for name in THREAD_VARIABLES:
        monkeypatch.setenv(name, "64")  # so that the test's end restores them
    with threadpool_limits(None):  # restores this process's pools afterwards
        assert share_cores(10 * default_jobs()) == 1
        assert {p["num_threads"] for p in threadpool_info() if p["user_api"] == "blas"} == {1}
        assert {os.environ[name] for name in THREAD_VARIABLES} == {"1"}


@pytest.mark.parametrize("bad", [0, True, 1.5])
def test_share_cores_needs_a_count_of_processes(bad):
    with pytest.raises(InputError, match="share_cores: n_processes"):
        share_cores(bad)
