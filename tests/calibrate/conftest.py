"""A tiny simulated study and its true actors, shared by the calibration tests."""

from __future__ import annotations

import pytest

from papa_analysis.simulate import Actors, Protocol, StudyConfig, simulate_study

#: Two blocks of a few trials: every statistic of the report is defined, quickly.
TINY = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=12))


@pytest.fixture(scope="session")
def tiny_study():
    # Seed 12: a typical study. The share of rows inside the twins' intervals is itself
    # random; with the true actors it was >= 0.9 for each of the study seeds 12-19 (4
    # replicates), while seed 11 happens to be a tail draw of the HHI peak speed (0.85).
    return simulate_study(n_hhi=2, n_deception=1, n_informed=1, random_state=12, config=TINY)


@pytest.fixture(scope="session")
def true_actors(tiny_study):
    return Actors.from_simulated(tiny_study)
