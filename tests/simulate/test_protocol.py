"""Protocol: blocks, trial schedules and the pass-point set."""

from __future__ import annotations

import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.geometry import TARGET_COLORS, TaskGeometry
from papa_analysis.simulate import Protocol, StudyConfig, pass_points, trial_schedule

GEOMETRY = TaskGeometry()


def test_default_blocks_switch_sides():
    blocks = Protocol().blocks()
    assert blocks["block"].tolist() == [1, 2]
    assert blocks["phase"].tolist() == ["experimental"] * 2
    assert blocks["n_trials"].tolist() == [150, 150]
    assert blocks["swap"].tolist() == [False, True]


def test_practice_blocks_come_first():
    blocks = Protocol(practice=True).blocks()
    assert blocks["phase"].tolist() == ["practice", "practice", "experimental", "experimental"]
    assert blocks["n_trials"].tolist() == [12, 20, 150, 150]  # paper, section 2.1.4
    assert blocks["layout"].tolist()[:2] == ["centre-green", "random"]
    assert blocks["swap"].tolist() == [False, False, False, True]


def test_schedule_is_balanced_random_and_inside_the_box():
    s = trial_schedule(np.random.default_rng(0), GEOMETRY, Protocol(), 150, "random")
    assert s["trial"].tolist() == list(range(1, 151))
    assert s["color"].value_counts().to_dict() == dict.fromkeys(TARGET_COLORS, 30)
    assert s["color"].iloc[:5].tolist() != list(TARGET_COLORS)  # shuffled
    assert s["disc_x"].between(*GEOMETRY.appearance_x_m).all()
    assert s["disc_y"].between(*GEOMETRY.appearance_y_m).all()
    assert s["iti_s"].between(*Protocol().iti_s).all()
    again = trial_schedule(np.random.default_rng(0), GEOMETRY, Protocol(), 150, "random")
    assert again.equals(s)


def test_uneven_trial_counts_stay_balanced():
    counts = trial_schedule(np.random.default_rng(1), GEOMETRY, Protocol(), 7, "random")
    assert sorted(counts["color"].value_counts().tolist()) == [1, 1, 1, 2, 2]


def test_first_practice_block_is_green_at_the_centre():
    s = trial_schedule(np.random.default_rng(0), GEOMETRY, Protocol(), 12, "centre-green")
    assert (s["color"] == "G").all()
    assert np.allclose(s["disc_x"], 0.125) and np.allclose(s["disc_y"], 0.445)


def test_pass_points_crowd_towards_the_receivers_hand():
    protocol = Protocol()
    for receiver, toward_passer in (("B", -1), ("A", 1)):
        pts = pass_points(GEOMETRY, receiver, protocol)
        rx, ry = GEOMETRY.rest(receiver)
        assert pts.shape == (64, 2)
        dx = rx - 0.04 - pts[:, 0]  # offsets from the region's corner, upstream
        dy = toward_passer * (pts[:, 1] - ry) - 0.03  # and towards the passer
        for offsets in (np.unique(dx.round(12)), np.unique(dy.round(12))):
            np.testing.assert_allclose(offsets[[0, -1]], [0.01, 0.15])
            ratios = offsets[1:] / offsets[:-1]  # logarithmic (geometric) spacing
            np.testing.assert_allclose(ratios, ratios[0])
        assert np.median(dx) < 0.075 and np.median(dy) < 0.075  # denser near the corner


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_trials": 0}, "n_trials must be an integer >= 1, got 0"),
        ({"n_blocks": 1.5}, "n_blocks must be an integer >= 1"),
        ({"log_jitter": 1.0}, r"log_jitter must be in \[0, 1\)"),
        ({"update_rate_hz": -80}, "update_rate_hz must be a finite number > 0"),
        ({"iti_s": (2.0, 1.0)}, "iti_s must be"),
        ({"pass_points_per_axis": 1}, "pass_points_per_axis must be an integer >= 2"),
        ({"pass_offset_min_m": 0.2}, "pass_offset_min_m must be smaller than"),
        ({"practice_trials": (12, 0)}, "practice_trials must be two integers >= 1"),
    ],
)
def test_bad_protocols(kwargs, match):
    with pytest.raises(InputError, match=match):
        Protocol(**kwargs)


def test_lift_must_reach_the_release_height():
    with pytest.raises(
        InputError, match=r"lift_peak_m .* must exceed the geometry's lift_height_m"
    ):
        StudyConfig(protocol=Protocol(lift_peak_m=0.04))


def test_bad_schedules():
    rng = np.random.default_rng(0)
    with pytest.raises(InputError, match="unknown layout 'spiral'"):
        trial_schedule(rng, GEOMETRY, Protocol(), 5, "spiral")
    with pytest.raises(InputError, match="n_trials must be an integer >= 1"):
        trial_schedule(rng, GEOMETRY, Protocol(), 0, "random")
