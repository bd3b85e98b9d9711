"""Pass-location clustering per pair and side, Figure 4 data, mean pass locations."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.clustering import (
    RULES,
    figure4_data,
    gap_statistic,
    mean_pass_location,
    pass_location_clusters,
)
from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry

BLOBS_B = [(0.25, 0.15), (0.55, 0.15), (0.40, 0.40)]


def _trials() -> pd.DataFrame:
    """S1: side A passes 30 times around one point, side B 36 times at three points;
    S2: side A passes twice, side B never; a practice block (3) with many passes."""
    rng = np.random.default_rng(42)
    rows = []

    def add(session, block, side, x, y, passed=True):
        rows.append(
            {
                "session_id": session,
                "block": block,
                "trial": len(rows) + 1,
                "passed": passed,
                "pickup_side": side,
                "release_x": x if passed else np.nan,
                "release_y": y if passed else np.nan,
            }
        )

    for x, y in rng.normal((0.30, 0.62), 0.03, (30, 2)):
        add("S1", 1, "A", x, y)
    for cx, cy in BLOBS_B:
        for x, y in rng.normal((cx, cy), 0.01, (12, 2)):
            add("S1", 2, "B", x, y)
    add("S2", 1, "A", 0.3, 0.6)
    add("S2", 2, "A", 0.32, 0.61)
    for _ in range(5):
        add("S2", 1, "B", np.nan, np.nan, passed=False)
    for x, y in rng.normal((1.2, 0.4), 0.01, (10, 2)):
        add("S2", 3, "B", x, y)
    return pd.DataFrame(rows)


BLOCKS = pd.DataFrame(
    {
        "session_id": ["S1", "S1", "S2", "S2", "S2"],
        "block": [1, 2, 1, 2, 3],
        "phase": ["experimental"] * 4 + ["practice"],
    }
)


@pytest.fixture(scope="module")
def result():
    return pass_location_clusters(
        _trials(), blocks=BLOCKS, n_refs=100, random_state=1, jobs=1, progress=False
    )


def test_choice_per_pair_and_side(result):
    choice = result.choice.set_index(["session_id", "side"])
    assert list(choice.index) == [("S1", "A"), ("S1", "B"), ("S2", "A")]  # S2 B never passed
    assert choice.loc[("S1", "A"), "n_passes"] == 30
    assert choice.loc[("S1", "A"), "k_globalmax"] == 1
    assert choice.loc[("S1", "B"), "k_globalmax"] == 3
    assert all(choice.loc[("S1", "B"), f"k_{r}"] == 3 for r in RULES)
    s2 = choice.loc[("S2", "A")]
    assert s2["n_passes"] == 2 and pd.isna(s2["k_globalmax"])
    assert "fewer than min_passes = 4" in s2["note"]
    assert result.min_passes == 4 and result.rule == "globalmax"


def test_gaps_match_gap_statistic_with_the_spawned_seed(result):
    gaps = result.gaps
    assert list(gaps.columns) == [
        "session_id", "side", "n_passes", "k", "log_w", "expected_log_w", "gap", "sd_k",
        "s_k", "note",
    ]  # fmt: skip
    assert sorted(set(zip(gaps["session_id"], gaps["side"], strict=True))) == [
        ("S1", "A"),
        ("S1", "B"),
    ]
    # observed log W is deterministic: recompute it for S1 A
    trials = _trials()
    pts = trials.query("session_id == 'S1' and pickup_side == 'A'")[["release_x", "release_y"]]
    direct = gap_statistic(pts.to_numpy(), n_refs=10, random_state=0)
    mine = gaps.query("session_id == 'S1' and side == 'A'")
    assert mine["log_w"].iloc[0] == pytest.approx(direct["log_w"].iloc[0], abs=1e-12)


def test_centres_in_table_coordinates(result):
    centres = result.centres
    assert list(centres.columns) == ["session_id", "side", "k", "cluster", "x", "y", "n"]
    b = centres.query("session_id == 'S1' and side == 'B'")
    assert b["k"].tolist() == [3, 3, 3] and b["n"].tolist() == [12, 12, 12]
    for cx, cy in BLOBS_B:  # each blob (SD 0.01, 12 points) has a centre within 0.01 m
        assert np.hypot(b["x"] - cx, b["y"] - cy).min() < 0.01
    a = centres.query("session_id == 'S1' and side == 'A'")
    pts = _trials().query("session_id == 'S1' and pickup_side == 'A'")
    assert a["x"].iloc[0] == pytest.approx(pts["release_x"].mean())
    assert a["cluster"].tolist() == [1]


def test_results_do_not_depend_on_jobs(result):
    two = pass_location_clusters(
        _trials(), blocks=BLOCKS, n_refs=100, random_state=1, jobs=2, progress=False
    )
    pd.testing.assert_frame_equal(result.gaps, two.gaps)
    pd.testing.assert_frame_equal(result.choice, two.choice)
    pd.testing.assert_frame_equal(result.centres, two.centres)


def test_without_blocks_practice_passes_count():
    res = pass_location_clusters(_trials(), n_refs=10, random_state=1, jobs=1, progress=False)
    choice = res.choice.set_index(["session_id", "side"])
    assert choice.loc[("S2", "B"), "n_passes"] == 10


def test_min_passes_and_rule_options():
    res = pass_location_clusters(
        _trials(),
        blocks=BLOCKS,
        min_passes=2,
        rule="firstSEmax",
        n_refs=20,
        random_state=1,
        jobs=1,
        progress=False,
    )
    choice = res.choice.set_index(["session_id", "side"])
    # two passes: only k = 1 has a gap (k = 2 gives W = 0), so every rule picks 1
    assert choice.loc[("S2", "A"), "k_firstSEmax"] == 1
    assert res.gaps.query("session_id == 'S2'")["gap"].notna().tolist() == [True, False, False]
    assert res.rule == "firstSEmax"


def test_identical_passes_give_a_note_not_a_crash():
    trials = pd.DataFrame(
        {
            "session_id": "S9",
            "block": 1,
            "trial": range(1, 7),
            "passed": True,
            "pickup_side": "B",
            "release_x": 0.3,
            "release_y": 0.2,
        }
    )
    res = pass_location_clusters(trials, n_refs=5, random_state=0, jobs=1, progress=False)
    assert pd.isna(res.choice["k_globalmax"].iloc[0])
    assert "no k has a defined gap" in res.choice["note"].iloc[0]
    assert res.centres.empty


def test_no_passes_gives_empty_tables():
    trials = _trials().assign(passed=False)
    res = pass_location_clusters(trials, n_refs=5, random_state=0, jobs=1, progress=False)
    assert res.choice.empty and res.gaps.empty and res.centres.empty
    assert "k" in res.gaps.columns
    assert figure4_data(res.gaps).empty


def test_figure4_data(result):
    fig = figure4_data(result.gaps)
    assert list(fig.columns) == ["side", "k", "n_sessions", "mean_gap", "sd_gap"]
    expected = result.gaps.groupby(["side", "k"])["gap"].mean().to_numpy()
    assert np.allclose(fig["mean_gap"], expected)
    assert fig["n_sessions"].tolist() == [1] * 6
    # two sessions: mean and SD (n - 1) by hand
    g = pd.DataFrame({"side": ["B"] * 4, "k": [1, 1, 2, 2], "gap": [0.2, 0.6, np.nan, 0.1]})
    fig = figure4_data(g)
    assert fig["mean_gap"].tolist() == pytest.approx([0.4, 0.1])
    assert fig["sd_gap"].iloc[0] == pytest.approx(np.std([0.2, 0.6], ddof=1))
    assert fig["n_sessions"].tolist() == [2, 1]


def test_mean_pass_location():
    trials = _trials()
    geometry = TaskGeometry()
    out = mean_pass_location(trials, geometry, blocks=BLOCKS).set_index("side")
    a_passes = trials.query("pickup_side == 'A' and passed")
    assert out.loc["A", "n_passes"] == 32 and out.loc["A", "n_sessions"] == 2
    assert out.loc["A", "x"] == pytest.approx(a_passes["release_x"].mean())
    per_session = a_passes.groupby("session_id")["release_y"].mean().mean()
    assert out.loc["A", "session_mean_y"] == pytest.approx(per_session)
    assert out.loc["A", "receiver_side"] == "B"
    assert (out.loc["A", "receiver_rest_x"], out.loc["A", "receiver_rest_y"]) == geometry.rest_B_m
    dist = np.hypot(out.loc["A", "x"] - 0.825, out.loc["A", "y"] - 0.74)
    assert out.loc["A", "distance_to_receiver_rest"] == pytest.approx(dist)
    assert out.loc["B", "n_passes"] == 36  # practice passes of S2 left out


@pytest.mark.parametrize(
    ("change", "kwargs", "match"),
    [
        (lambda t: t.drop(columns="release_y"), {}, r"trials lacks column\(s\) \['release_y'\]"),
        (lambda t: t.assign(passed="yes"), {}, "'passed' must be boolean"),
        (
            lambda t: t.assign(release_x=t["release_x"].where(t["trial"] != 3)),
            {},
            r"lack pickup_side \(A/B\) or a finite release_x.*\('S1', 1, 3, 'A'\)",
        ),
        (lambda t: t.assign(pickup_side="C"), {}, "lack pickup_side"),
        (lambda t: t, {"rule": "largest"}, "rule must be one of"),
        (lambda t: t, {"min_passes": 0}, "min_passes must be an integer >= 1"),
        (lambda t: t, {"k_max": 0}, "k_max must be an integer >= 1"),
        (lambda t: t, {"n_init": 0}, "n_init must be an integer >= 1"),
        (lambda t: t, {"blocks": BLOCKS.iloc[:2]}, r"not in blocks: \[\('S2', 1\)"),
        (lambda t: t, {"blocks": BLOCKS.drop(columns="phase")}, "blocks lacks column"),
    ],
)
def test_bad_input(change, kwargs, match):
    with pytest.raises(InputError, match=match):
        pass_location_clusters(change(_trials()), jobs=1, progress=False, n_refs=5, **kwargs)


def test_bad_input_other_functions():
    with pytest.raises(InputError, match="geometry must be a TaskGeometry"):
        mean_pass_location(_trials(), {"rest_A_m": (0, 0)})
    with pytest.raises(InputError, match="trials: expected a pandas DataFrame"):
        mean_pass_location(_trials().to_numpy(), TaskGeometry())
    with pytest.raises(InputError, match=r"gaps lacks column\(s\) \['gap'\]"):
        figure4_data(pd.DataFrame({"side": ["A"], "k": [1]}))
