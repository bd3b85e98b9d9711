"""DecisionStudy.like: the calibration studies of the agent-scale fits have the data's design."""

from __future__ import annotations

import pytest

from papa_analysis.errors import InputError
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study
from papa_analysis.simulate.decision_studies import DecisionStudy


def test_like_copies_the_hhi_design_block_for_block():
    config = StudyConfig(protocol=Protocol(n_blocks=3, n_trials=7))
    study = simulate_study(n_hhi=2, n_deception=1, n_informed=0, random_state=4, config=config)
    like = DecisionStudy.like(study, config)
    # one key per block, though the actors table has a row per side of each block
    assert (like.n_hhi, like.config.protocol.n_blocks, like.config.protocol.n_trials) == (2, 3, 7)
    twin = like({"sigma": 2.8}, 1)
    hhi = study.sessions.loc[study.sessions["condition"] == "HHI", "session_id"]
    assert len(twin.trials) == study.trials["session_id"].isin(hhi).sum() == 2 * 3 * 7


def test_like_needs_an_hhi_block():
    config = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=3))
    study = simulate_study(n_hhi=0, n_deception=1, n_informed=0, random_state=4, config=config)
    with pytest.raises(InputError, match="no experimental block of an HHI session"):
        DecisionStudy.like(study)
