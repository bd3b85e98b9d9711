"""A small simulated study shared by the report tests (simulated once per worker)."""

from __future__ import annotations

import pytest

from papa_analysis.io import save_dataset
from papa_analysis.report.study import report_dataset
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study


@pytest.fixture(scope="session")
def small_study(tmp_path_factory):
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
    return save_dataset(ds, tmp_path_factory.mktemp("data") / "small-study")


@pytest.fixture(scope="session")
def small_report(small_study, tmp_path_factory):
    """The small study's report, seed 1, one process: read by the section and browser tests."""
    out = tmp_path_factory.mktemp("report") / "report"
    return report_dataset(small_study, out, random_state=1, jobs=1, progress=False)
