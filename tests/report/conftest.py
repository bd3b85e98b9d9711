"""A small simulated study and its report, shared by the report tests.

Both are built once per test run: under pytest-xdist the first worker that needs them
builds them under a file lock in the run's shared temporary folder and the others read
what it left there (pytest-xdist's documented way to run a session fixture once). Tests
only read them.
"""

from __future__ import annotations

import fcntl
import pickle
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from papa_analysis.io import save_dataset
from papa_analysis.report.study import report_dataset
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study


def _once(factory: pytest.TempPathFactory, worker_id: str, name: str, build: Callable) -> Any:
    """``build(folder)`` once per run, its result shared by every worker."""
    if worker_id == "master":  # not under xdist
        return build(factory.mktemp(name))
    folder = factory.getbasetemp().parent / name
    with open(folder.with_suffix(".lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        done = folder / "result.pickle"
        if done.exists():
            return pickle.loads(done.read_bytes())
        folder.mkdir(exist_ok=True)
        value = build(folder)
        done.write_bytes(pickle.dumps(value))
        return value


def _small_study(folder: Path) -> Path:
    config = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=40))
    ds = simulate_study(
        n_hhi=3,
        n_deception=2,
        n_informed=2,
        random_state=5,
        config=config,
        jobs=1,
        name="small-study",
    )
    return save_dataset(ds, folder / "small-study")


@pytest.fixture(scope="session")
def small_study(tmp_path_factory, worker_id):
    return _once(tmp_path_factory, worker_id, "small-study", _small_study)


@pytest.fixture(scope="session")
def small_report(small_study, tmp_path_factory, worker_id):
    """The small study's report, seed 1, one process: read by the section and browser tests."""

    def build(folder: Path):
        return report_dataset(small_study, folder / "report", random_state=1, jobs=1)

    return _once(tmp_path_factory, worker_id, "small-report", build)
