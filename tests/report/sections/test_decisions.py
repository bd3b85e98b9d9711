"""The report's reading of the paper's tree pattern (section 2.2.1)."""

from __future__ import annotations

from dataclasses import replace

import pytest

from papa_analysis.report.sections.decisions import (
    paper_pattern_kept,
    simulated_humans_height_exponent,
)
from papa_analysis.simulate import HumanPopulation, Protocol, StudyConfig, simulate_study


@pytest.mark.parametrize(
    ("attributes", "kept"),
    [
        # the paper's final pick-up tree: hand distances, height and arm length
        ({"hand_disc_distance_A", "hand_disc_distance_B", "height_A", "arm_length_B"}, True),
        ({"hand_disc_distance_B", "waist_height_A"}, True),
        ({"hand_disc_distance_A", "hand_disc_distance_B"}, False),  # no body size
        ({"arm_length_A", "height_B"}, False),  # no hand distance
        (set(), False),
    ],
)
def test_pickup_pattern_needs_hand_distance_and_body_size(attributes, kept):
    ok, rule = paper_pattern_kept("pickup", attributes)
    assert ok is kept
    assert rule == "same when the tree keeps a hand-to-disc distance and a body-size attribute"


def test_pass_pattern_needs_rest_target_distance():
    assert paper_pattern_kept("pass", {"holder_rest_target_distance"})[0]
    assert not paper_pattern_kept("pass", {"disc_x", "holder_previous_pass"})[0]


def _tiny_study():
    config = StudyConfig(
        protocol=Protocol(n_blocks=1, n_trials=4),
        population=HumanPopulation(pickup_height_exponent=-0.25),
    )
    return simulate_study(
        n_hhi=1, n_deception=0, n_informed=0, random_state=1, config=config, jobs=1
    )


def test_humans_height_exponent_read_from_a_simulated_dataset():
    study = _tiny_study()
    assert simulated_humans_height_exponent(study) == -0.25


def test_humans_height_exponent_absent_for_recorded_or_unknown_provenance():
    study = _tiny_study()
    recorded = replace(study, meta=replace(study.meta, simulated=False))
    assert simulated_humans_height_exponent(recorded) is None
    bare = replace(study, meta=replace(study.meta, provenance={"generator": "elsewhere"}))
    assert simulated_humans_height_exponent(bare) is None
