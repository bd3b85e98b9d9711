"""The hands-only workflow from the command line: movements, profiles, heat maps."""

from __future__ import annotations

import re
from pathlib import Path

import pandas as pd
import pytest

from papa_analysis.cli import main
from papa_analysis.events import movements as segmentation
from papa_analysis.io import save_dataset
from papa_analysis.io.files import write_csv
from tests.conftest import EXAMPLE, hands_only_dataset


@pytest.fixture(scope="module")
def hands_only(tmp_path_factory):
    folder = tmp_path_factory.mktemp("hands-only")
    return save_dataset(hands_only_dataset(folder), folder / "dataset")


def test_movements_of_a_hands_only_log(hands_only, tmp_path, capsys):
    out = tmp_path / "movements.csv"
    assert main(["movements", str(hands_only), "--out", str(out)]) == 0
    moves = pd.read_csv(out, keep_default_na=False)
    assert list(moves.columns) == list(segmentation.MOVEMENT_COLUMNS)
    assert len(moves) > 10 and set(moves["dims"]) == {"x+y"}
    assert set(moves["truncated"]) <= {"", "start", "end", "both"}
    assert f"{len(moves)} movements (speed over x+y) -> {out}" in capsys.readouterr().out
    tall = tmp_path / "xyz.csv"
    assert main(["movements", str(hands_only), "--out", str(tall), "--dims", "x,y,z"]) == 0
    assert set(pd.read_csv(tall)["dims"]) == {"x+y+z"}


def test_speed_options_quote_the_segmentation_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["movements", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for option, value in (
        ("--onset-fraction", segmentation.ONSET_FRACTION),
        ("--min-peak-speed", segmentation.MIN_PEAK_SPEED_M_S),
        ("--smooth-s", segmentation.SMOOTH_S),
    ):
        assert re.search(rf"{option} \S+ .*?\(default {value}\b", text), option


def test_profiles_of_subtasks_and_of_movements(hands_only, tmp_path, capsys):
    out, samples = tmp_path / "profiles.csv", tmp_path / "samples.csv"
    args = ["profiles", str(EXAMPLE), "--out", str(out), "--samples", str(samples)]
    assert main([*args, "--n-samples", "16"]) == 0
    table = pd.read_csv(out, keep_default_na=False)
    assert set(table["subtask"]) >= {"rest-to-pickup", "pickup-to-target"}  # a tracked disc
    assert len(pd.read_csv(samples)) == 16 * (table["note"] == "").sum()
    assert "speed over x+y+z" in capsys.readouterr().out
    moved = tmp_path / "moved.csv"
    assert main(["profiles", str(hands_only), "--out", str(moved), "--dims", "x,y"]) == 0
    said = capsys.readouterr().out
    assert re.search(r"\d+ movements profiled, speed over x\+y", said)
    assert set(pd.read_csv(moved)["subtask"]) == {"movement"}


def test_profiles_say_when_there_is_nothing_to_profile(tmp_path, capsys):
    # the example's synthetic reaches all start at the trial's first sample
    args = ["profiles", str(EXAMPLE), "--out", str(tmp_path / "p.csv"), "--segments", "movements"]
    assert main(args) == 1
    err = capsys.readouterr()
    assert "12 of 12 movements left out: cut at a trial edge" in err.out
    assert "no movements to profile were found" in err.err
    assert not (tmp_path / "p.csv").exists()


def test_heatmaps_per_side_with_same_side_emds(hands_only, tmp_path, capsys):
    out = tmp_path / "maps"
    assert main(["heatmaps", str(hands_only), "--out", str(out)]) == 0
    cells = pd.read_csv(out / "heatmap_cells.csv")
    assert set(cells["side"]) == {"A", "B"} and (cells["count"] > 0).all()
    assert (out / "heatmaps.png").stat().st_size > 10_000
    pairs = pd.read_csv(out / "emd_pairs.csv")
    assert list(pairs.columns) == ["block", "side", "unit_i", "unit_j", "emd"]
    assert (pairs["emd"] > 0).all()
    per_actor = pd.read_csv(out / "emd_per_actor.csv")
    assert set(per_actor["side"]) == {"A", "B"}
    capsys.readouterr()
    # two sessions of two conditions: no two actors share a condition, block and side
    assert main(["heatmaps", str(EXAMPLE), "--out", str(tmp_path / "c"), "--by", "condition"]) == 0
    said = capsys.readouterr().out
    assert "4 heat map(s)" in said and "no EMD written" in said


def test_a_failed_table_write_leaves_the_old_file_whole(tmp_path, monkeypatch):
    path = write_csv(pd.DataFrame({"a": [1, 2]}), tmp_path / "t.csv")
    before = path.read_text()

    def half_then_fail(self, target, **kwargs):
        Path(target).write_text("a\n1\n")
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(pd.DataFrame, "to_csv", half_then_fail)
    with pytest.raises(OSError, match="No space left"):
        write_csv(pd.DataFrame({"a": [3, 4, 5]}), path)
    assert path.read_text() == before
    assert [p.name for p in tmp_path.iterdir()] == ["t.csv"]  # no partial file left


def test_an_output_path_that_cannot_be_used_is_a_clear_error(tmp_path, capsys):
    taken = tmp_path / "taken"
    taken.write_text("a file, not a folder")
    assert main(["heatmaps", str(EXAMPLE), "--out", str(taken)]) == 1
    err = capsys.readouterr().err
    assert f"--out {taken}: cannot make the output folder" in err
    missing = tmp_path / "no-such-folder" / "m.csv"
    assert main(["movements", str(EXAMPLE), "--out", str(missing)]) == 1
    assert f"{missing}: its folder {missing.parent} does not exist" in capsys.readouterr().err
