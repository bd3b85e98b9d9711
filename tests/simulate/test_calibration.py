"""The default parameters reproduce the paper's figures, measured on simulated tables.

One moderately sized seeded study (6 HHI + 2 HAI-deception + 6 HAI-informed sessions, the
default 2 blocks of 150 trials) and the issue's calibration bands. The paper's values
(sections 2.1.4, 2.2.2, 4.2.1) are quoted beside each band. Seeds 1, 2 and 3 all pass; the
figures of the default study are in docs/simulation.md (``python -m tests.simulate.measures``).
"""

from __future__ import annotations

import pytest

from papa_analysis.simulate import simulate_study
from tests.simulate.measures import (
    block_durations,
    movements,
    pass_rates,
    pickup_share_difference,
)


@pytest.fixture(scope="module")
def study():
    return simulate_study(n_hhi=6, n_deception=2, n_informed=6, random_state=2, jobs=1)


def test_subtask_movements_peak_near_the_middle_at_human_speeds(study):
    mv = movements(study)
    assert len(mv) > 5000
    assert 1.0 <= mv["peak_speed"].mean() <= 1.45  # paper: mean 1.231 m/s, median 1.252
    assert 0.45 <= mv["peak_at"].mean() <= 0.65  # paper: 57 % (SD 15 %)
    long = mv[mv["path"] > 1.0]["peak_speed"].mean()
    short = mv[mv["path"].between(0.3, 0.6)]["peak_speed"].mean()
    assert long > short  # paper: peak speed correlates with distance, r = 0.89


def test_hhi_pass_rate_and_the_informed_condition(study):
    rates = pass_rates(study)
    humans = rates[rates["kind"] == "human"]
    hhi = humans[humans["condition"] == "HHI"]["pass_rate"]
    informed = humans[humans["condition"] == "HAI-informed"]["pass_rate"]
    assert 0.15 <= hhi.mean() <= 0.35  # paper: 24.4 % (SD 18.0 %)
    assert informed.mean() > hhi.mean()  # paper: 33.0 % vs 24.4 %
    papa = rates[rates["kind"] == "agent"]["pass_rate"]
    assert papa.std() < hhi.std()  # paper: PAPA SD 3.2 % vs HHI SD 18.0 %


def test_division_of_labour_is_balanced(study):
    shares = pickup_share_difference(study)
    assert shares["share_difference"].mean() < 0.20  # paper: 10.9 %, 6.7 %, 9.1 %


def test_blocks_last_ten_to_fifteen_minutes(study):
    minutes = block_durations(study)["duration_s"] / 60
    assert 10 <= minutes.mean() <= 15  # paper, section 2.1.4: each block lasted 10-15 minutes
    assert minutes.between(9, 16).all()


def test_no_trial_runs_out_of_time(study):
    assert (study.trials["outcome"] == "placed").all()
