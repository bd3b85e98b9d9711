"""Other labs' logs imported with a mapping alone, and every mistake class with its message.

Fixtures: tests/importers/data/make_lab_fixtures.py (mappings in examples/mappings/).
"""

from __future__ import annotations

import re
import shutil
import warnings
from pathlib import Path

import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.importers import import_wide
from papa_analysis.importers.plausibility import ImportCheckWarning
from papa_analysis.io import save_dataset, validate_dataset, validate_tables

ROOT = Path(__file__).resolve().parents[2]
MAPPINGS = ROOT / "examples" / "mappings"
DATA = Path(__file__).parent / "data"
FIXTURES = {
    "unity2p": ("unity2p", "table_*.csv"),
    "optical": ("optical", "S*.csv"),
    "c3d": ("mocap", "*.c3d"),
    "motive": ("mocap", "*_motive.csv"),
    "vicon": ("mocap", "*_vicon.csv"),
    "reach": ("reach", "*.tsv"),
    "unity": ("unity", "pickplace_*.csv"),
}


def _logs(name: str, folder: Path | None = None) -> list[Path]:
    sub, pattern = FIXTURES[name]
    return sorted((folder or DATA / sub).glob(pattern))


def _import(name: str, folder: Path | None = None, **kwargs):
    """Import a fixture, failing on any plausibility warning."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", ImportCheckWarning)
        mapping = folder / "map.toml" if folder else MAPPINGS / f"{name}.toml"
        return import_wide(_logs(name, folder), mapping, **kwargs)


@pytest.fixture
def copy(tmp_path):
    """``copy(name)``: a writable copy of a fixture's folder and mapping (``map.toml``)."""

    def make(name: str) -> Path:
        sub, _ = FIXTURES[name]
        for f in (DATA / sub).iterdir():
            shutil.copy(f, tmp_path / f.name)
        text = (MAPPINGS / f"{name}.toml").read_text()
        text = text.replace(
            f"../../tests/importers/data/{sub}/participants.csv", "participants.csv"
        )
        (tmp_path / "map.toml").write_text(text)
        return tmp_path

    return make


def _edit(path: Path, old: str, new: str) -> None:
    text = path.read_text()
    assert old in text, old
    path.write_text(text.replace(old, new))


def _warnings(name: str, folder: Path) -> list[str]:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        ds = import_wide(_logs(name, folder), folder / "map.toml")
    issued = [str(w.message) for w in caught if issubclass(w.category, ImportCheckWarning)]
    assert issued == ds.meta.provenance.get("warnings", [])
    return issued


# --- each kind of log imports with its mapping alone, and validates -------------------------


@pytest.mark.parametrize("name", ["unity2p", "optical", "c3d", "motive", "vicon"])
def test_each_lab_fixture_imports_and_validates(name, tmp_path):
    ds = _import(name)
    assert [p for p in validate_tables(ds) if p.severity == "error"] == []
    assert set(ds.frames["point"]) == {"hand_A", "hand_B", "disc"}
    assert ds.trials["trial"].tolist() == [1, 2]
    # positions are back in the table frame: hands rest near their side's edge
    starts = ds.frames.dropna(subset=["x"]).groupby(["trial", "point"]).first()
    assert starts.xs("hand_A", level="point")["y"].lt(0.3).all()
    assert starts.xs("hand_B", level="point")["y"].gt(0.6).all()
    out = save_dataset(ds, tmp_path / name)
    assert [p for p in validate_dataset(out) if p.severity == "error"] == []


def test_two_files_per_trial_keep_each_players_clock():
    ds = _import("unity2p")
    f = ds.frames
    a = f.loc[f["point"] == "hand_A", "time"].to_numpy()
    b = f.loc[f["point"] == "hand_B", "time"].to_numpy()
    assert not np.isin(b, a).all()  # hand_B keeps machine B's own time stamps
    assert ds.blocks[["actor_A", "actor_B"]].values.tolist() == [["P01", "P02"]]
    assert ds.meta.provenance["files"][1]["name"] == "table_S01_B.csv"


def test_one_file_per_segment_without_a_time_column():
    ds = _import("optical")
    hand = ds.frames[(ds.frames["point"] == "hand_A") & (ds.frames["trial"] == 1)]
    assert np.diff(hand["time"].to_numpy()) == pytest.approx(1 / 120)
    assert ds.meta.nominal_rate_hz == 120
    # trial 2's file starts at row 0 again: laid after trial 1 on the block clock
    offsets = ds.meta.provenance["clock_offsets"]
    assert [o["trial"] for o in offsets] == [1, 2]
    assert offsets[0]["offset_s"] == 0 and offsets[1]["offset_s"] > hand["time"].max()
    lost = ds.frames[(ds.frames["point"] == "hand_B") & ds.frames["x"].isna()]
    assert lost.groupby("trial").size().tolist() == [5, 5]  # the Occluded flag's rows


@pytest.mark.parametrize(("name", "lost"), [("c3d", 3), ("motive", 3), ("vicon", 2)])
def test_mocap_exports_lose_samples_as_missing_positions(name, lost):
    ds = _import(name)
    missing = ds.frames[ds.frames["x"].isna()]
    assert set(missing["point"]) == {"hand_B"}
    assert missing.groupby("trial").size().tolist() == [lost, lost]


def test_the_single_person_log_with_a_restarting_clock_in_millimetres():
    ds = _import("reach")
    hand = ds.frames[ds.frames["point"] == "hand_A"]
    assert hand["time"].is_monotonic_increasing  # four trials laid end to end
    assert ds.trials["appear_time"].tolist() == pytest.approx([0.0, 1.8, 3.6, 5.4])
    assert hand["y"].min() == pytest.approx(0.15, abs=0.002)  # 150 mm with a decimal comma
    assert ds.blocks["actor_A"].tolist() == ["P07"] and ds.blocks["actor_B"].isna().all()
    assert set(ds.frames["point"]) == {"hand_A", "extra_object"}


# --- time stamps ------------------------------------------------------------------------------


def test_a_clock_restarting_without_the_mapping_saying_so_is_an_error(copy):
    folder = copy("reach")
    _edit(folder / "map.toml", 'restarts = "trial"', "")
    with pytest.raises(
        InputError,
        match=r"reach_P07.tsv: trial 2 of session P07 block 1 starts at 0 s, before trial 1 "
        r"\(.*reach_P07.tsv\) ended at 1.79 s: a clock that restarts every trial\? Set "
        r'\[time\] restarts = "trial"',
    ):
        import_wide(_logs("reach", folder), folder / "map.toml")


def test_a_time_stamp_going_backwards_names_file_rows_values_and_count(copy):
    folder = copy("unity")
    log = folder / "pickplace_S01_2019-03-14.csv"
    lines = log.read_text().splitlines()
    for row in (5, 30):  # swap two rows twice: each swap is one step back
        lines[row], lines[row + 1] = lines[row + 1], lines[row]
    log.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as info:
        import_wide([log], folder / "map.toml")
    message = str(info.value)
    t5, t6 = (float(lines[r].split(",")[0]) for r in (5, 6))
    assert message.startswith(f"{log}: time goes backwards 2 time(s) within a trial")
    assert f"row 6 reads {t6:g} s after row 5 read {t5:g} s; rows 6, 31." in message
    assert "never re-sorted" in message


@pytest.mark.parametrize(
    ("policy", "dropped_row"), [("keep-first", "rows 341, 342"), ("keep-last", "rows 340, 341")]
)
def test_duplicate_time_stamps_are_dropped_as_the_mapping_says_and_reported(
    copy, policy, dropped_row
):
    folder = copy("unity")
    log = folder / "pickplace_S02_2019-03-14.csv"
    lines = log.read_text().splitlines()
    last = lines[-1].split(",")
    changed = [*last[:8], "0.5", *last[9:]]  # the same time stamp, another position
    log.write_text("\n".join([*lines, lines[-1], ",".join(changed)]) + "\n")
    with pytest.raises(InputError, match=r"2 repeated time stamp\(s\) within a trial"):
        import_wide([log], folder / "map.toml")
    _edit(folder / "map.toml", 'unit = "s" ', f'duplicates = "{policy}"\nunit = "s" ')
    ds = import_wide([log], folder / "map.toml")
    assert ds.meta.provenance["dropped"] == [
        f"pickplace_S02_2019-03-14.csv: dropped 2 row(s) repeating a time stamp ({policy}): "
        f"{dropped_row}"
    ]
    kept = ds.frames[ds.frames["point"] == "hand_A"].iloc[-1]
    logged_x = 0.5 if policy == "keep-last" else float(last[8])
    assert kept["x"] == pytest.approx(logged_x + 0.825)


def test_rows_of_point_files_joined_on_the_row_must_match(copy):
    folder = copy("optical")
    seg = folder / "S01_P03_P04_B1_T01_Disc.csv"
    seg.write_text("\n".join(seg.read_text().splitlines()[:-3]) + "\n")
    with pytest.raises(InputError, match=r"T01_Disc.csv: 518 rows, but .*T01_P1RHand.csv has 521"):
        import_wide(_logs("optical", folder), folder / "map.toml")
    seg.unlink()
    with pytest.raises(InputError, match=r"no file for point\(s\) \['disc'\] of this recording"):
        import_wide(_logs("optical", folder), folder / "map.toml")


# --- file format ------------------------------------------------------------------------------


def test_decimal_commas_and_delimiters_get_their_setting_named(copy):
    folder = copy("reach")
    _edit(folder / "map.toml", 'decimal = ","', "")
    with pytest.raises(InputError, match=r'decimal commas: set \[file\] decimal = ","'):
        import_wide(_logs("reach", folder), folder / "map.toml")
    _edit(folder / "map.toml", 'delimiter = "\\t"', "")
    with pytest.raises(
        InputError,
        match=r"reach_P07.tsv: the header row is separated by '\\t', not by ',' as mapping "
        r'.*map.toml says: set \[file\] delimiter = "\\t"',
    ):
        import_wide(_logs("reach", folder), folder / "map.toml")
    semicolons = folder / "reach_P08.tsv"
    semicolons.write_text((folder / "reach_P07.tsv").read_text().replace("\t", ";"))
    with pytest.raises(InputError, match=r'set \[file\] delimiter = ";"'):
        import_wide([semicolons], folder / "map.toml")


def test_a_mocap_export_in_other_units_than_the_mapping_says(copy):
    folder = copy("motive")
    _edit(folder / "map.toml", 'units = "m"', 'units = "mm"')
    with pytest.raises(
        InputError,
        match=r"_motive.csv: the export's coordinates are in 'm' but mapping .* says "
        r'\[transform\] units = "mm": set units = "m"',
    ):
        import_wide(_logs("motive", folder), folder / "map.toml")


def test_an_unknown_marker_lists_the_closest_names(copy):
    folder = copy("vicon")
    _edit(folder / "map.toml", '"Sub1:RFIN"', '"RFIN"')
    with pytest.raises(
        InputError,
        match=re.escape("column 'RFIN/X' named by [points.hand_A] x")
        + r".*closest: [^)]*'Sub1:RFIN/X'",
    ):
        import_wide(_logs("vicon", folder), folder / "map.toml")


def test_a_file_of_another_format_is_refused_clearly(copy):
    folder = copy("c3d")
    with pytest.raises(InputError, match=r"not an OptiTrack Motive CSV export"):
        import_wide(_logs("vicon", folder), MAPPINGS / "motive.toml")
    with pytest.raises(InputError, match=r"no 'Trajectories' section"):
        import_wide(_logs("motive", folder), MAPPINGS / "vicon.toml")
    with pytest.raises(InputError, match=r"not a readable C3D file"):
        import_wide(_logs("motive", folder), MAPPINGS / "c3d.toml")


# --- plausibility warnings after mapping -----------------------------------------------------


def test_swapped_hands_are_on_the_wrong_side(copy):
    folder = copy("unity")
    text = (folder / "map.toml").read_text()
    (folder / "map.toml").write_text(
        text.replace("HandA_", "HandX_").replace("HandB_", "HandA_").replace("HandX_", "HandB_")
    )
    found = _warnings("unity", folder)
    assert any(
        w.startswith("hand_A starts 6 of 6 trials nearer side B's rest position than side A's, "
                     "in pickplace_S01_2019-03-14.csv, pickplace_S02_2019-03-14.csv")
        for w in found
    )  # fmt: skip
    assert any(w.startswith("hand_B starts 6 of 6 trials nearer side A's") for w in found)


def test_both_hands_on_one_side(copy):
    folder = copy("unity")
    _edit(
        folder / "map.toml",
        'x = "HandB_x"\ny = "HandB_y"\nz = "HandB_z"',
        'x = "HandA_x"\ny = "HandA_y"\nz = "HandA_z"',
    )
    found = _warnings("unity", folder)
    assert (
        "both hands start on the same side of the table in 6 of 6 trials, in "
        "pickplace_S01_2019-03-14.csv, pickplace_S02_2019-03-14.csv"
    ) in " ".join(found)


def test_a_mirror_image_mapping(copy):
    folder = copy("unity2p")
    _edit(folder / "map.toml", 'logger_handedness = "left"', 'logger_handedness = "right"')
    found = _warnings("unity2p", folder)
    assert len(found) == 1
    assert found[0].endswith(
        "[transform] (x = +x, y = +z, z = +y) mirrors handedness, but the logger is "
        "right-handed, so the table comes out mirror-imaged (sides or the targets' order "
        "reversed): swap two axes or flip one axis's sign"
    )


def test_hands_resting_below_the_table_top(copy):
    folder = copy("optical")
    _edit(
        folder / "map.toml",
        "origin = [-825.0, -445.0, -760.0]",
        "origin = [-825.0, -445.0, -460.0]",  # 30 cm too high: the hands rest below the top
    )
    found = _warnings("optical", folder)
    assert len(found) == 1
    assert re.fullmatch(
        r"the hands rest at heights from -0.2\d* to -0.2\d* m above the table top, expected "
        r"-0.1 to 0.25 m, in S01_P03_P04_B1_T01_P1RHand.csv \(-0.2\d* m\), "
        r"S01_P03_P04_B1_T02_P1RHand.csv \(-0.2\d* m\): is \[transform\] origin on the table "
        r"top and table z the logger's up axis\?",
        found[0],
    )


def test_a_rate_far_from_nominal_and_a_rate_changing_within_a_trial(copy):
    folder = copy("unity2p")
    _edit(folder / "map.toml", "nominal_rate_hz = 72", "nominal_rate_hz = 120")
    found = _warnings("unity2p", folder)
    assert len(found) == 1 and found[0].startswith(
        "6 trial track(s) are sampled at 72 Hz, more than 20% from the nominal 120 Hz, "
        "in table_S01_A.csv:"
    )
    _edit(folder / "map.toml", "nominal_rate_hz = 120", "nominal_rate_hz = 72")
    log = folder / "table_S01_B.csv"
    lines = log.read_text().splitlines()
    trial_1 = [k for k, line in enumerate(lines) if ",1,1," in line]
    first_half = set(trial_1[: len(trial_1) // 2][1::2])
    log.write_text("\n".join(li for k, li in enumerate(lines) if k not in first_half) + "\n")
    found = _warnings("unity2p", folder)
    assert len(found) == 1 and found[0].startswith(
        "the sampling rate changes within 1 trial track(s) (e.g. from 36 to 72 Hz between its "
        "halves), in table_S01_A.csv"
    )


def test_a_network_replicated_partner_hand(copy):
    folder = copy("unity2p")
    text = (folder / "map.toml").read_text()
    head, tail = text.split("[points.hand_B]")
    tail = tail.replace("file = '_B\\.csv$'", "file = '_A\\.csv$'").replace(
        "OwnHand", "PartnerHand"
    )
    (folder / "map.toml").write_text(head + "[points.hand_B]" + tail)
    (folder / "table_S01_B.csv").unlink()
    found = _warnings("unity2p", folder)
    assert found == [
        "hand_B repeats its previous position exactly in 50% of its samples while it moves, in "
        "table_S01_A.csv: a partner's hand replicated over the network at a lower rate than "
        "the log's?"
    ]


def test_messages_show_plain_values(copy):
    folder = copy("unity")
    _edit(
        folder / "map.toml", 'actor_B = { column = "PlayerB" }', 'actor_B = { column = "Holder" }'
    )
    with pytest.raises(InputError) as info:
        import_wide(_logs("unity", folder), folder / "map.toml")
    assert "{'session_id': 'S01', 'block': 1}" in str(info.value)
    assert "np." not in str(info.value)


def test_a_frame_column_with_a_rate_gives_the_time(copy):
    folder = copy("vicon")
    _edit(
        folder / "map.toml",
        'restarts = "trial"',
        'column = "Frame"\nrate_hz = 50\nrestarts = "trial"',
    )
    ds = import_wide(_logs("vicon", folder), folder / "map.toml")
    hand = ds.frames[(ds.frames["point"] == "hand_A") & (ds.frames["trial"] == 1)]
    assert hand["time"].iloc[0] == pytest.approx(1 / 50)  # Vicon counts frames from 1
    assert np.diff(hand["time"].to_numpy()) == pytest.approx(1 / 50)


def test_a_restarted_clock_serves_the_steps_downstream(tmp_path):
    from papa_analysis.events import movement_segments
    from papa_analysis.importers import export_bids, import_bids

    ds = _import("c3d")
    moves = movement_segments(ds.frames, blocks=ds.blocks)
    assert set(moves["trial"]) == {1, 2} and set(moves["participant_id"]) == {"P01", "P02"}
    # every movement lies on the block clock, inside its own trial's frames
    spans = ds.frames.groupby("trial")["time"].agg(["min", "max"])
    lo = spans.loc[moves["trial"], "min"].to_numpy()
    hi = spans.loc[moves["trial"], "max"].to_numpy()
    assert ((lo <= moves["t_start"].to_numpy()) & (moves["t_end"].to_numpy() <= hi)).all()
    assert (moves.loc[moves["trial"] == 2, "t_start"] > spans.loc[1, "max"]).all()
    back = import_bids(export_bids(ds, tmp_path / "bids"))
    order = ["trial", "point", "time"]
    ours = ds.frames.astype({"point": str}).sort_values(order)
    theirs = back.frames.astype({"point": str}).sort_values(order)
    np.testing.assert_array_equal(theirs["time"].to_numpy(), ours["time"].to_numpy())
    np.testing.assert_array_equal(theirs["x"].to_numpy(), ours["x"].to_numpy())
