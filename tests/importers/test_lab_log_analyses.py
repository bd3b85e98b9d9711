"""Other labs' logs, imported with a mapping alone, run the analyses and find the task.

Not merely exit 0: where the fixture's disc is carried across the table (a pass from A to B
in trial 1, B alone in trial 2; see tests/importers/data/make_lab_fixtures.py) the pick-ups,
the pass and the subtask segments are found. None of these fixtures logs the target colour
(trials.color is empty), so the placement is at the target the disc ends the trial on.
"""

from __future__ import annotations

import shutil
import warnings

import numpy as np
import pandas as pd
import pytest

from papa_analysis.cli import main
from papa_analysis.events import derive_events, subtask_segments
from papa_analysis.io import load_dataset, save_dataset
from papa_analysis.report import build_report
from papa_analysis.report.study import STAGES
from tests.importers.test_lab_logs import DATA, MAPPINGS, _import

CARRIED = ["unity2p", "optical", "c3d", "motive", "vicon"]
#: Fast report stages: the model fit and the published-data checks are left out.
REPORT_STAGES = [s for s in STAGES if s.key not in {"model", "published"}]


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """``saved(name)``: the fixture imported and saved (once per module)."""
    root = tmp_path_factory.mktemp("lab-logs")
    cache: dict[str, object] = {}

    def make(name: str):
        if name not in cache:
            cache[name] = save_dataset(_import(name), root / name)
        return cache[name]

    return make


def _load(path):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_dataset(path)


@pytest.mark.parametrize("name", CARRIED)
def test_pickups_pass_and_placement_are_found_where_the_disc_is_carried(name, saved):
    ds = _load(saved(name))
    assert ds.trials["color"].isna().all()  # the logs say nothing of the target
    ev = derive_events(ds)
    assert ev["pickup_side"].tolist() == ["A", "B"]
    assert ev["passed"].tolist() == [True, False]
    assert ev["receive_side"].tolist()[0] == "B"
    assert ev["outcome"].tolist() == ["placed", "placed"]
    assert ev["place_side"].tolist() == ["B", "B"]
    assert ev["note"].str.endswith("the M target; the placement is there").tolist() == [True, False]
    assert ev["note"].str.endswith("the R target; the placement is there").tolist() == [False, True]
    # each pick-up is when a hand is at the disc, before the disc has moved far
    f = ds.frames
    for row in ev.itertuples():
        disc = f[(f["trial"] == row.trial) & (f["point"] == "disc")].set_index("time")
        hand = f[(f["trial"] == row.trial) & (f["point"] == f"hand_{row.pickup_side}")]
        near = hand.iloc[(hand["time"] - row.pickup_time).abs().argmin()]
        at = disc.iloc[disc.index.get_indexer([row.pickup_time], method="nearest")[0]]
        gap = ((near[["x", "y"]].to_numpy(float) - at[["x", "y"]].to_numpy(float)) ** 2).sum()
        assert gap**0.5 <= ds.geometry.contact_distance_m + 0.005
        assert row.pickup_time < row.place_time
    if name == "unity2p":
        # hand_B is on machine B's clock: none of its samples shares the disc's time stamp,
        # yet B's receive (trial 1) and pick-up (trial 2) are found, by interpolation
        b = f.loc[f["point"] == "hand_B", "time"].to_numpy()
        assert not np.isin(b, f.loc[f["point"] == "disc", "time"].to_numpy()).any()
        logged_b = pd.read_csv(DATA / "unity2p" / "table_S01_B.csv")
        assert len(b) == len(logged_b)  # every sample of machine B kept, none dropped
        # the logger's own Place event and the derived placement agree within a frame
        logged = ds.trials["place_time"].to_numpy()
        assert abs(ev["place_time"].to_numpy() - logged).max() <= 1.5 / 72


@pytest.mark.parametrize("name", ["unity2p", "optical"])
def test_papa_commands_find_the_subtasks(name, saved, tmp_path, capsys):
    path = saved(name)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["movements", str(path), "--out", str(tmp_path / "m.csv")]) == 0
        assert main(["profiles", str(path), "--out", str(tmp_path / "p.csv")]) == 0
        assert main(["heatmaps", str(path), "--out", str(tmp_path / "maps")]) == 0
    said = capsys.readouterr().out
    assert "subtasks profiled" in said
    assert len(pd.read_csv(tmp_path / "m.csv")) > 0
    profiles = pd.read_csv(tmp_path / "p.csv")
    counts = profiles.groupby(["trial", "subtask"]).size().to_dict()
    # trial 1: A carries to the pass, B receives and places; trial 2: B carries to target
    assert counts.get((1, "pickup-to-pass")) == 1
    assert counts.get((1, "receive-to-target")) == 1
    assert counts.get((2, "pickup-to-target")) == 1
    assert profiles["note"].isna().all()  # every segment has a profile
    assert any((tmp_path / "maps").iterdir())
    expect = subtask_segments(_load(path)).segments
    assert len(profiles) == len(expect)


@pytest.mark.parametrize("name", ["unity2p", "optical"])
def test_the_report_has_the_subtask_movements(name, saved, tmp_path):
    ds = _load(saved(name))
    result = build_report(ds, tmp_path / "report", REPORT_STAGES, progress=False)
    text = (tmp_path / "report" / "report.md").read_text()
    assert "Subtask movements of the 1 HHI pairs" in text
    assert "hand movements segmented from speed alone" not in text
    table = pd.read_csv(tmp_path / "report" / "tables" / "subtask_table.csv")
    assert len(table) > 0
    skipped = result.warnings[result.warnings["stage"] == "movement"]
    assert (skipped["category"] != "not computed").all(), skipped


def test_a_hand_marker_off_the_grasp_point_is_told_to_the_mapping(tmp_path):
    """A marker 4 cm behind the grasp point never reaches the default contact distance;
    the trial's note says what to change, and ``[geometry] hand_radius_m`` in the mapping
    brings the pick-ups back."""

    def offset(ds):
        f = ds.frames.copy()
        point = f["point"].astype(str)
        # each marker sits 4 cm towards its actor's edge of the table
        f.loc[point == "hand_A", "y"] -= 0.04
        f.loc[point == "hand_B", "y"] += 0.04
        return ds.with_tables(frames=f)

    ev = derive_events(offset(_import("optical")))
    assert ev["pickup_side"].isna().all()
    assert (
        ev["note"]
        .str.contains(
            r"no hand came within contact_distance_m \(0\.075 m\).*raise hand_radius_m in the "
            r"geometry \(\[geometry\] in a mapping\)"
        )
        .all()
    )
    for f in (DATA / "optical").iterdir():
        shutil.copy(f, tmp_path / f.name)
    text = (MAPPINGS / "optical.toml").read_text()
    text = text.replace("../../tests/importers/data/optical/participants.csv", "participants.csv")
    (tmp_path / "map.toml").write_text(f"{text}\n[geometry]\nhand_radius_m = 0.07\n")
    ds = offset(_import("optical", tmp_path))
    assert ds.geometry.contact_distance_m == pytest.approx(0.115)
    ev = derive_events(ds)
    assert ev["pickup_side"].tolist() == ["A", "B"]
    assert ev["passed"].tolist() == [True, False]


def test_a_disc_nobody_picks_up_falls_back_to_movements_and_says_so(tmp_path, capsys):
    """With no pick-up found (markers off the grasp point, geometry not told), profiles and
    the report's movement stage profile speed-segmented movements and say why."""
    ds = _import("optical")
    f = ds.frames.copy()
    point = f["point"].astype(str)
    f.loc[point == "hand_A", "y"] -= 0.04
    f.loc[point == "hand_B", "y"] += 0.04
    ds = ds.with_tables(frames=f)
    assert derive_events(ds)["pickup_side"].isna().all()
    path = save_dataset(ds, tmp_path / "off")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        assert main(["profiles", str(path), "--out", str(tmp_path / "p.csv")]) == 0
        # asked for explicitly, subtasks that are not there are still an error
        assert main(["profiles", str(path), "--segments", "subtasks", "--out", "x.csv"]) == 1
    said = capsys.readouterr()
    assert "the disc is tracked but no subtask segment was found" in said.out
    assert "profiling movements segmented from speed instead" in said.out
    assert "movements profiled" in said.out
    assert "no subtasks to profile were found" in said.err
    profiles = pd.read_csv(tmp_path / "p.csv")
    assert len(profiles) >= 4 and set(profiles["subtask"]) == {"movement"}
    stages = [s for s in STAGES if s.key in {"task", "movement"}]
    build_report(_load(path), tmp_path / "report", stages, progress=False)
    text = (tmp_path / "report" / "report.md").read_text()
    assert "the disc is tracked but no subtask segment was found in this session" in text
    assert "hand movements segmented from speed alone" in text
