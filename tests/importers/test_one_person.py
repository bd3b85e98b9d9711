"""A one-person reach log: hands-only analyses run, analyses of a pair say they need two.

The fixture is tests/importers/data/reach/ (a tab-separated millimetre log whose clock
restarts every trial), imported with examples/mappings/reach.toml.
"""

from __future__ import annotations

import warnings
from pathlib import Path

import pandas as pd
import pytest

from papa_analysis.cli import main
from papa_analysis.decisions import decision_table
from papa_analysis.errors import LeftOutWarning, NotIdentifiableError
from papa_analysis.events import movement_segments
from papa_analysis.heatmaps import dataset_signatures, trajectory_histogram
from papa_analysis.importers import import_wide
from papa_analysis.io import load_dataset, save_dataset, validate_dataset, validate_tables
from papa_analysis.kinematics import segment_profiles
from papa_analysis.report import build_report
from papa_analysis.report.study import STAGES
from papa_analysis.stats import division_of_labour
from tests.conftest import EXAMPLE

ROOT = Path(__file__).resolve().parents[2]
LOGS = sorted((Path(__file__).parent / "data" / "reach").glob("*.tsv"))
TWO = "needs two actors: every session of the dataset has one (blocks.actor_B is empty)"
#: The report's stages that need a pair, and those a one-person dataset of another label skips.
PAIR_STAGES = {"trees", "passes", "model-validation", "division", "pass-percentages"}


@pytest.fixture(scope="module")
def reach(tmp_path_factory):
    ds = import_wide(LOGS, ROOT / "examples" / "mappings" / "reach.toml")
    return save_dataset(ds, tmp_path_factory.mktemp("reach") / "reach")


def _load(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # the condition label is not one of the study's
        return load_dataset(path)


def test_the_one_person_log_validates_and_runs_the_hands_only_analyses(reach):
    assert [p for p in validate_dataset(reach) if p.severity == "error"] == []
    ds = _load(reach)
    assert ds.blocks["actor_B"].isna().all() and ds.actors()["side"].tolist() == ["A"]
    moves = movement_segments(ds.frames, blocks=ds.blocks)
    assert len(moves) == 8 and set(moves["truncated"]) == {""}  # out and back, 4 trials
    assert set(moves["participant_id"]) == {"P07"}
    profiles = segment_profiles(ds.frames, moves.assign(subtask="movement"))
    assert (profiles.segments["note"] == "").all()
    assert profiles.segments["peak_time_rel"].between(0.3, 0.7).all()
    hist = trajectory_histogram(ds.frames, geometry=ds.geometry, points=("hand_A",))
    assert hist.counts.sum() == (ds.frames["point"] == "hand_A").sum()
    actors = dataset_signatures(ds, level="actor")
    assert actors.index["participant_id"].tolist() == ["P07"]  # no unit for the empty side


def test_analyses_of_a_pair_say_they_need_two_actors(reach):
    ds = _load(reach)
    with pytest.raises(NotIdentifiableError, match="pair signatures needs two actors"):
        dataset_signatures(ds, level="pair")
    with pytest.raises(NotIdentifiableError, match="division of labour needs two actors"):
        division_of_labour(ds.trials.assign(pickup_side="A"), ds.blocks, ds.sessions)
    hhi = ds.with_tables(sessions=ds.sessions.assign(condition="HHI"))
    with pytest.raises(NotIdentifiableError, match="decision table needs two actors"):
        decision_table(hhi, "pickup")


def test_a_one_person_session_beside_pairs_is_left_out_by_name():
    ds = load_dataset(EXAMPLE)
    alone = ds.blocks["session_id"] == ds.blocks["session_id"].iloc[0]
    blocks = ds.blocks.assign(actor_B=ds.blocks["actor_B"].where(~alone))
    sid = ds.blocks["session_id"].iloc[0]
    said = (
        r"division of labour: 1 session\(s\) left out \(one actor: blocks.actor_B is empty, "
        rf"and this analysis needs two\): {sid}"
    )
    with pytest.warns(LeftOutWarning, match=said):
        result = division_of_labour(ds.trials, blocks, ds.sessions)
    assert sid not in set(result.values["session_id"])


def test_the_report_says_which_sections_need_two_actors(reach, tmp_path):
    ds = _load(reach)
    stages = [s for s in STAGES if s.key not in {"model", "published"}]
    result = build_report(ds, tmp_path / "report", stages, progress=False)
    missing = result.warnings[result.warnings["category"] == "not computed"]
    said = dict(zip(missing["stage"], missing["message"], strict=True))
    for key in PAIR_STAGES:
        assert said[key].endswith(TWO), said[key]
    text = (tmp_path / "report" / "report.md").read_text()
    assert f"**Not computed:** Division of labour (HHI vs HAI) — {TWO}" in text


def test_papa_commands_run_on_the_one_person_log(reach, tmp_path, capsys):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["movements", str(reach), "--out", str(tmp_path / "m.csv")]) == 0
        assert main(["profiles", str(reach), "--out", str(tmp_path / "p.csv")]) == 0
        assert main(["heatmaps", str(reach), "--out", str(tmp_path / "maps")]) == 0
    said = capsys.readouterr().out
    assert "8 movements profiled" in said
    assert "1 heat map(s)" in said  # side A only: nobody stood on side B
    assert len(pd.read_csv(tmp_path / "p.csv")) == 8


def test_side_b_tracked_in_a_one_person_block_is_an_error():
    ds = load_dataset(EXAMPLE)
    first = ds.blocks["session_id"] == ds.blocks["session_id"].iloc[0]
    blocks = ds.blocks.assign(actor_B=ds.blocks["actor_B"].where(~first))
    found = validate_tables(ds.with_tables(blocks=blocks))
    assert [(p.table, p.column, p.message) for p in found] == [
        (
            "frames",
            "point",
            "hand_B is tracked in a block with no actor on side B (blocks.actor_B is empty): "
            "name the block's actor_B, or leave the point out",
        )
    ]
