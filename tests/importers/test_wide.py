"""Mapped import of wide per-frame logs (papa_analysis.importers.wide)."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.events import compare_events, derive_events
from papa_analysis.importers import import_wide
from papa_analysis.importers.plausibility import ImportCheckWarning
from papa_analysis.io import load_dataset, save_dataset, validate_dataset, validate_tables

ROOT = Path(__file__).resolve().parents[2]
UNITY = ROOT / "examples" / "mappings" / "unity.toml"
DATA = Path(__file__).parent / "data" / "unity"
LOGS = sorted(DATA.glob("pickplace_*.csv"))


@pytest.fixture(scope="module")
def unity():
    return import_wide(LOGS, UNITY)


@pytest.fixture
def lab(tmp_path):
    """A writable copy of the fixture logs and a mapping pointing at its participants file."""
    for f in DATA.iterdir():
        shutil.copy(f, tmp_path / f.name)
    text = UNITY.read_text().replace(
        "../../tests/importers/data/unity/participants.csv", "participants.csv"
    )
    (tmp_path / "map.toml").write_text(text)
    return tmp_path


def _run(folder: Path, files=None):
    logs = files or sorted(folder.glob("pickplace_*.csv"))
    return import_wide(logs, folder / "map.toml")


def _edit(path: Path, old: str, new: str, count: int = 0) -> None:
    text = path.read_text()
    assert old in text
    path.write_text(text.replace(old, new, count) if count else text.replace(old, new))


def test_the_unity_fixture_imports_to_a_valid_dataset(unity, tmp_path):
    assert [p for p in validate_tables(unity) if p.severity == "error"] == []
    out = save_dataset(unity, tmp_path / "unity")
    # the acceptance check `papa validate` runs
    assert [p for p in validate_dataset(out) if p.severity == "error"] == []
    assert unity.sessions.values.tolist() == [["S01", "HHI"], ["S02", "HHI"]]
    assert unity.blocks[["block", "actor_A", "actor_B"]].values.tolist() == [
        [1, "P01", "P02"],
        [2, "P02", "P01"],
        [1, "P03", "P04"],
    ]
    assert unity.trials["trial"].tolist() == [1, 2, 1, 2, 1, 2]  # logged from 0, offset 1
    assert unity.participants["height_m"].tolist() == pytest.approx([1.62, 1.80, 1.71, 1.75])
    assert unity.participants["kind"].eq("human").all()
    assert unity.meta.provenance["mapping"]["name"] == "unity.toml"
    assert len(unity.meta.provenance["files"]) == 2


def test_positions_land_in_the_table_frame(unity):
    # first row of the S01 log: Disc at Unity (-0.69823, 0.995, -0.045); origin
    # (-0.825, 0.995, -0.445), table x = Unity x - ox, y = Unity z - oz, z = Unity y - oy
    first = unity.frames[
        (unity.frames["session_id"] == "S01") & (unity.frames["point"] == "disc")
    ].iloc[0]
    assert (first["x"], first["y"], first["z"]) == pytest.approx((0.12677, 0.4, 0.0), abs=1e-9)
    hands = unity.frames[unity.frames["point"] != "disc"]
    assert hands["z"].between(0.0, 0.2).all()
    assert unity.trials.loc[0, ["disc_x", "disc_y"]].tolist() == pytest.approx([0.12677, 0.4])
    assert unity.frames["holder"].isin(["A", "B", None]).all()


def test_logged_and_derived_events_agree_on_the_fixture(unity):
    logged = unity.trials
    assert logged["outcome"].tolist() == ["placed"] * 5 + ["timeout"]
    assert logged["release_time"].notna().sum() == 2  # the two passes
    for holder in ("logged", "derived"):
        result = compare_events(logged, derive_events(unity, holder=holder), 1 / 70)
        assert result.agreement_rate == 1.0, result.per_trial["disagreements"].tolist()


def test_unknown_column_lists_the_closest_names(lab):
    _edit(lab / "pickplace_S01_2019-03-14.csv", "HandA_x", "HandA_X", count=1)
    with pytest.raises(InputError) as info:
        _run(lab)
    msg = str(info.value)
    assert "pickplace_S01_2019-03-14.csv: column 'HandA_x' named by [points.hand_A] x" in msg
    assert "(closest: 'HandA_X'" in msg


def test_missing_time_column(lab):
    _edit(lab / "pickplace_S02_2019-03-14.csv", "Time,", "Timestamp,", count=1)
    with pytest.raises(
        InputError,
        match=r"S02_2019-03-14.csv: column 'Time' named by \[time\] column.*closest: 'Timestamp'",
    ):
        _run(lab)


def test_coordinates_in_another_unit_get_a_hint(lab):
    _edit(lab / "map.toml", 'units = "m"', 'units = "cm"')
    with pytest.raises(InputError) as info:
        _run(lab)
    msg = str(info.value)
    assert "pickplace_S01_2019-03-14.csv: after mapping" in msg
    assert "stay within 0.0" in msg
    assert "the logger's unit is 'm', not 'cm': set [transform] units = \"m\"" in msg


def test_values_logged_in_millimetres_get_a_hint(lab):
    log = lab / "pickplace_S02_2019-03-14.csv"
    table = pd.read_csv(log, keep_default_na=False)
    coords = [c for c in table.columns if c[-2:] in ("_x", "_y", "_z")]
    table[coords] = table[coords] * 1000
    table.to_csv(log, index=False)
    _edit(lab / "map.toml", "origin = [-0.825, 0.995, -0.445]", "origin = [-825.0, 995.0, -445.0]")
    with pytest.raises(InputError, match="unit is 'mm', not 'm'"):
        _run(lab, [log])


def test_wrong_axes_get_an_origin_and_axis_hint(lab):
    _edit(lab / "map.toml", "origin = [-0.825, 0.995, -0.445]", "origin = [-0.825, 0.0, -0.445]")
    with pytest.raises(
        InputError, match=r"table z spans .*no other unit fits: check \[transform\] origin"
    ):
        _run(lab)
    _edit(lab / "map.toml", "[dataset]\n", "[dataset]\ncheck_ranges = false\n")
    # imported as asked, but the hands resting a metre above the table top are said
    with pytest.warns(ImportCheckWarning, match="the hands rest at heights from"):
        assert len(_run(lab).frames) > 0


def test_bad_numbers_and_empty_times(lab):
    log = lab / "pickplace_S02_2019-03-14.csv"
    lines = log.read_text().splitlines()
    cells = lines[3].split(",")
    cells[9] = "abc"
    lines[3] = ",".join(cells)
    log.write_text("\n".join(lines) + "\n")
    with pytest.raises(
        InputError,
        match=r"S02_2019-03-14.csv: column 'HandA_y' \(\[points.hand_A\] y\) row 3 holds "
        r"'abc', not a number",
    ):
        _run(lab, [log])
    cells[9], cells[0] = "1.0", ""
    lines[3] = ",".join(cells)
    log.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError, match=r"time column 'Time' is empty in 1 row\(s\): 3$"):
        _run(lab, [log])


def test_repeated_time_stamps(lab):
    log = lab / "pickplace_S02_2019-03-14.csv"
    lines = log.read_text().splitlines()
    log.write_text("\n".join([*lines, lines[-1]]) + "\n")
    with pytest.raises(
        InputError,
        match=r"S02_2019-03-14.csv: 1 repeated time stamp\(s\) within a trial \(hand_A, hand_B, "
        r"disc\): row 341 repeats 5.63808 s of row 340; rows 341. Set \[time\] duplicates",
    ):
        _run(lab, [log])
    s01 = lab / "pickplace_S01_2019-03-14.csv"
    with pytest.raises(
        InputError,
        match=r"4 trial\(s\) found in more than one file: session S01 block 1 trial 1 in "
        rf"{re.escape(str(s01))} and {re.escape(str(s01))};",
    ):
        _run(lab, [s01] * 2)


def test_file_name_pattern_must_match(lab):
    renamed = lab / "session7.csv"
    shutil.copy(lab / "pickplace_S02_2019-03-14.csv", renamed)
    with pytest.raises(
        InputError,
        match=re.escape(
            "session7.csv: the file name does not match [ids] session filename pattern "
            "'^pickplace_([A-Za-z0-9]+)_'"
        ),
    ):
        _run(lab, [renamed])


def test_ids_must_be_whole_numbers_counted_from_one(lab):
    _edit(
        lab / "map.toml", 'trial = { column = "Trial", offset = 1 }', 'trial = { column = "Trial" }'
    )
    with pytest.raises(
        InputError,
        match=r"\[ids\] trial gives 0 in row 1; blocks and trials are numbered from 1 "
        r"\(set offset = 1",
    ):
        _run(lab)
    _edit(lab / "map.toml", 'trial = { column = "Trial" }', 'trial = { column = "PlayerA" }')
    with pytest.raises(
        InputError, match=r"\[ids\] trial must be a whole number, row 1 holds 'P01'"
    ):
        _run(lab)


def test_ids_must_be_constant_where_the_schema_says(lab):
    _edit(lab / "map.toml", 'condition = { value = "HHI" }', 'condition = { column = "DiscColor" }')
    with pytest.raises(InputError, match=r"\[ids\] condition of mapping .* takes several values"):
        _run(lab)


def test_unknown_holder_and_trial_values(lab):
    _edit(lab / "map.toml", 'none = ["None", ""]', 'none = [""]')
    with pytest.raises(
        InputError,
        match=r"\[holder\] column 'Holder' holds \['None'\] that the mapping does not assign",
    ):
        _run(lab)
    _edit(lab / "map.toml", 'none = [""]', 'none = ["None", ""]')
    _edit(lab / "map.toml", 'Appear = "", ', "")
    with pytest.raises(
        InputError,
        match=r"\[trials.outcome\] column 'Event' holds \['Appear'\] in trial "
        r".*which its map does not translate",
    ):
        _run(lab)
    _edit(
        lab / "map.toml",
        'map = { Place = "placed", Timeout = "timeout", PickUp',
        'map = { Appear = "placed", Place = "placed", Timeout = "timeout", PickUp',
    )
    with pytest.raises(
        InputError, match=r"takes several values within trial .*\['placed', 'timeout'\]"
    ):
        _run(lab, [lab / "pickplace_S02_2019-03-14.csv"])


def test_participants_file_problems(lab):
    _edit(lab / "map.toml", 'length_unit = "cm"', 'length_unit = "m"')
    with pytest.raises(
        InputError,
        match=r"participants.height_m reaches 180 m, above its maximum 2.5 m; the values look "
        r"like cm: set \[participants\] length_unit = \"cm\"",
    ):
        _run(lab)
    _edit(lab / "map.toml", 'length_unit = "m"', 'length_unit = "cm"')
    _edit(lab / "participants.csv", "P04,", "P99,")
    with pytest.raises(InputError, match=r"lacks the actor\(s\) \['P04'\] named in the logs"):
        _run(lab)
    _edit(lab / "participants.csv", "P99,", "P04,")
    _edit(lab / "participants.csv", "Arm (cm)", "Arm")
    with pytest.raises(
        InputError,
        match=r"has no column 'Arm \(cm\)' for participants.arm_length_m \(closest: 'Arm'",
    ):
        _run(lab)
    (lab / "participants.csv").unlink()
    with pytest.raises(
        InputError,
        match=r"participants file .*participants.csv \(mapping .*map.toml\) does not exist",
    ):
        _run(lab)


def test_missing_and_empty_logs(lab):
    with pytest.raises(InputError, match="import_wide: no log files given"):
        import_wide([], lab / "map.toml")
    with pytest.raises(InputError, match=r"log file .*absent.csv does not exist"):
        _run(lab, [lab / "absent.csv"])
    empty = lab / "pickplace_S09_x.csv"
    empty.write_text((lab / "pickplace_S02_2019-03-14.csv").read_text().splitlines()[0] + "\n")
    with pytest.raises(
        InputError, match=r"pickplace_S09_x\.csv: the file has a header but no rows"
    ):
        _run(lab, [empty])


def test_two_dimensional_logger_and_extra_points(lab, unity):
    # a logger of table-plane positions only: no height column, axes already the table's
    text = (lab / "map.toml").read_text()
    for name in ("HandA", "HandB", "Disc"):
        text = text.replace(f'y = "{name}_y"\nz = "{name}_z"', f'y = "{name}_z"')
    text = text.replace('y = "+z"\nz = "+y"', 'y = "+y"\nz = "+z"')
    text = text.replace("[-0.825, 0.995, -0.445]", "[-0.825, -0.445, 0.0]")
    text = text.replace(
        "[points.disc]", '[points.extra_tracker]\nx = "HandB_x"\ny = "HandB_z"\n\n[points.disc]'
    )
    (lab / "map.toml").write_text(text)
    ds = _run(lab)
    assert ds.frames["z"].isna().all()
    flat = ds.frames[ds.frames["point"] != "extra_tracker"].reset_index(drop=True)
    np.testing.assert_allclose(flat[["x", "y"]], unity.frames[["x", "y"]], atol=1e-12)
    extra = ds.frames[ds.frames["point"] == "extra_tracker"]
    hand_b = ds.frames[ds.frames["point"] == "hand_B"]
    np.testing.assert_allclose(extra["x"].to_numpy(), hand_b["x"].to_numpy())


def test_a_log_without_disc_or_events_imports_to_a_valid_dataset(lab, tmp_path):
    """Other tabletop tasks: hands only, no disc, no colour, no event columns."""
    text = (lab / "map.toml").read_text()
    text = re.sub(r"\[points\.disc\]\n(?:[a-z] = .*\n)+", "", text)
    text = re.sub(r"\[holder\]\n(?:.*\n)+?\n", "", text)
    text = re.sub(r"\[trials\.[a-z_]+\]\n(?:.*\n)+?\n", "", text)
    (lab / "map.toml").write_text(text)
    ds = _run(lab)
    assert "disc" not in set(ds.frames["point"].astype(str))
    out = save_dataset(ds, tmp_path / "no-disc")
    assert [p for p in validate_dataset(out) if p.severity == "error"] == []
    loaded = load_dataset(out)
    assert loaded.trials["color"].isna().all() and loaded.trials["disc_x"].isna().all()
