"""Loading, validating and saving datasets, including every malformed-input case."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.io import (
    DatasetError,
    DatasetWarning,
    iter_sessions,
    load_dataset,
    save_dataset,
    validate_dataset,
)
from tests.conftest import EXAMPLE


def errors(path: Path) -> list[str]:
    return [str(p) for p in validate_dataset(path) if p.severity == "error"]


def edit_csv(folder: Path, rel: str, func) -> None:
    path = folder / rel
    df = pd.read_csv(path, dtype=str, keep_default_na=False)
    func(df)
    df.to_csv(path, index=False)


def frames_file(folder: Path) -> str:
    return "frames/session_id=S01.csv"


def test_example_is_valid_and_loads_typed():
    assert errors(EXAMPLE) == []
    ds = load_dataset(EXAMPLE)
    assert ds.frames["time"].dtype == "float64"
    assert ds.frames["point"].dtype == "category"
    assert ds.trials["passed"].dtype == "boolean"
    assert len(ds.frames) == 4800
    assert ds.meta.geometry.table_length_m == 1.65
    assert ds.meta.nominal_rate_hz == 70.0


@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_round_trip_preserves_tables(tmp_path, fmt):
    ds = load_dataset(EXAMPLE)
    out = save_dataset(ds, tmp_path / "copy", format=fmt)
    back = load_dataset(out)
    for name, table in ds.tables().items():
        pd.testing.assert_frame_equal(
            back.tables()[name].astype(object), table.astype(object), check_dtype=False
        )
    assert back.meta == ds.meta


def test_frames_are_stored_sorted_whatever_their_order_in_memory(tmp_path):
    ds = load_dataset(EXAMPLE)
    in_order = save_dataset(ds, tmp_path / "in-order")
    # another order in which time still increases within each trial and point
    by_point = ["point", "session_id", "block", "trial", "time"]
    shuffled = ds.frames.sort_values(by_point, ascending=[False, False, True, False, True])
    shuffled = shuffled.reset_index(drop=True)
    ds_shuffled = type(ds)(**{**ds.tables(), "frames": shuffled}, meta=ds.meta)
    out = save_dataset(ds_shuffled, tmp_path / "shuffled")
    key = ["session_id", "block", "trial", "point", "time"]
    for folder in (in_order, out):
        frames = load_dataset(folder).frames
        expected = frames.sort_values(key, kind="stable").reset_index(drop=True)
        pd.testing.assert_frame_equal(frames, expected, check_exact=True)
    pd.testing.assert_frame_equal(
        load_dataset(out).frames, load_dataset(in_order).frames, check_exact=True
    )


def test_subset_of_sessions_and_columns(tmp_path):
    out = save_dataset(load_dataset(EXAMPLE), tmp_path / "pq")
    ds = load_dataset(out, sessions=["S02"], columns={"frames": ["x"]})
    assert set(ds.frames["session_id"].astype(str)) == {"S02"}
    assert set(ds.trials["session_id"]) == {"S02"}
    assert list(ds.frames.columns) == ["session_id", "block", "trial", "time", "point", "x"]


def test_iter_sessions_yields_one_session_each(tmp_path):
    out = save_dataset(load_dataset(EXAMPLE), tmp_path / "pq")
    seen = [set(ds.frames["session_id"].astype(str)) for ds in iter_sessions(out)]
    assert seen == [{"S01"}, {"S02"}]


def test_unknown_session_requested(tmp_path):
    with pytest.raises(InputError, match=r"requested sessions \['S99'\]"):
        load_dataset(EXAMPLE, sessions=["S99"])


def test_missing_folder(tmp_path):
    with pytest.raises(DatasetError, match="dataset folder does not exist"):
        load_dataset(tmp_path / "nope")


def test_missing_descriptor(tmp_path):
    (tmp_path / "empty").mkdir()
    assert any(
        "missing: a dataset folder needs a datapackage.json" in e
        for e in errors(tmp_path / "empty")
    )


def test_missing_table_file(example_copy):
    (example_copy / "trials.csv").unlink()
    assert any("trials.csv [trials]" in e and "does not exist" in e for e in errors(example_copy))


def test_table_not_listed(example_copy):
    pkg = json.loads((example_copy / "datapackage.json").read_text())
    pkg["resources"] = [r for r in pkg["resources"] if r["name"] != "blocks"]
    (example_copy / "datapackage.json").write_text(json.dumps(pkg))
    assert any(
        "[blocks]" in e and "table 'blocks' is missing from datapackage.json" in e
        for e in errors(example_copy)
    )


def test_descriptor_not_json(example_copy):
    (example_copy / "datapackage.json").write_text("{not json")
    assert any("not valid JSON" in e for e in errors(example_copy))


def test_descriptor_violates_profile(example_copy):
    pkg = json.loads((example_copy / "datapackage.json").read_text())
    pkg["resources"][0]["format"] = "xlsx"
    (example_copy / "datapackage.json").write_text(json.dumps(pkg))
    assert any("resources/0/format" in e and "xlsx" in e for e in errors(example_copy))


def test_truncated_parquet(tmp_path):
    out = save_dataset(load_dataset(EXAMPLE), tmp_path / "pq")
    part = out / "frames" / "session_id=S01.parquet"
    part.write_bytes(part.read_bytes()[:200])
    found = errors(out)
    assert any("session_id=S01.parquet [frames]" in e and "cut off" in e for e in found)
    pkg = json.loads((out / "datapackage.json").read_text())
    for res in pkg["resources"]:
        res.pop("papa_files", None)  # without the records, reading the file fails
    (out / "datapackage.json").write_text(json.dumps(pkg))
    assert any(
        "session_id=S01.parquet [frames]" in e and "cannot read the Parquet" in e
        for e in errors(out)
    )


def test_csv_wrong_delimiter(example_copy):
    path = example_copy / "sessions.csv"
    path.write_text(path.read_text().replace(",", ";"))
    assert any("sessions.csv [sessions]" in e and "semicolons" in e for e in errors(example_copy))


def test_csv_bom_is_a_warning_and_loads(example_copy):
    path = example_copy / "sessions.csv"
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    with pytest.warns(DatasetWarning, match="byte-order mark"):
        ds = load_dataset(example_copy)
    assert list(ds.sessions.columns) == ["session_id", "condition"]


def test_quoted_numbers_are_read_as_numbers(example_copy):
    path = example_copy / "participants.csv"
    lines = path.read_text().splitlines()
    lines[1] = lines[1].replace("1.62", '"1.62"')
    path.write_text("\n".join(lines) + "\n")
    assert '"1.62"' in path.read_text()
    ds = load_dataset(example_copy)
    assert ds.participants["height_m"].iloc[0] == 1.62


def test_decimal_comma_gets_a_hint(example_copy):
    edit_csv(
        example_copy,
        "participants.csv",
        lambda df: df.__setitem__("height_m", ["1,62", "1.80", "1.71", "1.75"]),
    )
    found = errors(example_copy)
    assert any(
        "column 'height_m', row 1: value '1,62'" in e and "decimal commas" in e for e in found
    )


def test_missing_required_column_names_close_match(example_copy):
    path = example_copy / "trials.csv"
    path.write_text(path.read_text().replace(",appear_time,", ",appear_tme,", 1))
    found = errors(example_copy)
    assert any(
        "trials.csv [trials] column 'appear_time'" in e
        and "required column is missing" in e
        and "did you mean 'appear_tme'" in e
        for e in found
    )


def test_unknown_extra_column_is_a_warning_and_kept(example_copy):
    edit_csv(example_copy, "sessions.csv", lambda df: df.__setitem__("room", ["1", "2"]))
    with pytest.warns(DatasetWarning, match="column 'room'.*not in the schema"):
        ds = load_dataset(example_copy)
    assert list(ds.sessions["room"]) == ["1", "2"]


def test_wrong_type(example_copy):
    def bad(df):
        df.loc[3, "time"] = "soon"

    edit_csv(example_copy, frames_file(example_copy), bad)
    found = errors(example_copy)
    assert any(
        "session_id=S01.csv [frames] column 'time', row 4: value 'soon' — expected a number" in e
        for e in found
    )


def test_nan_in_required_field(example_copy):
    def bad(df):
        df.loc[[0, 2], "kind"] = "NaN"

    edit_csv(example_copy, "participants.csv", bad)
    found = errors(example_copy)
    assert any(
        "column 'kind', rows 1, 3" in e and "missing value in a required field" in e for e in found
    )


def test_duplicate_primary_key(example_copy):
    def bad(df):
        df.loc[1, "trial"] = "1"

    edit_csv(example_copy, "trials.csv", bad)
    found = errors(example_copy)
    assert any(
        "trials.csv [trials]" in e and "row 2" in e and "duplicate primary key" in e for e in found
    )


def test_foreign_key_trial_of_unknown_session(example_copy):
    def bad(df):
        df.loc[0, "session_id"] = "S77"

    edit_csv(example_copy, "trials.csv", bad)
    found = errors(example_copy)
    assert any(
        "trials.csv [trials] column 'session_id,block', row 1: value ('S77', 1)" in e
        and "no matching row in table 'blocks'" in e
        for e in found
    )


def test_foreign_key_frame_of_unknown_trial(example_copy):
    def bad(df):
        df.loc[df["trial"] == "3", "trial"] = "9"

    edit_csv(example_copy, frames_file(example_copy), bad)
    found = errors(example_copy)
    assert any(
        "[frames] column 'session_id,block,trial'" in e and "'trials'" in e and "(+" in e
        for e in found
    )


def test_time_not_increasing(example_copy):
    def bad(df):
        df.loc[5, "time"] = df.loc[3, "time"]

    edit_csv(example_copy, frames_file(example_copy), bad)
    found = errors(example_copy)
    assert any("column 'time', row" in e and "does not increase" in e for e in found)


@pytest.mark.parametrize(("scale", "unit"), [(100, "centimetres"), (1000, "millimetres")])
def test_positions_in_other_units_get_a_hint(example_copy, scale, unit):
    def bad(df):
        df["x"] = (df["x"].astype(float) * scale).map(repr)

    edit_csv(example_copy, frames_file(example_copy), bad)
    found = errors(example_copy)
    assert any("column 'x'" in e and "far outside the table" in e and unit in e for e in found)


@pytest.mark.parametrize(
    ("rel", "column", "value", "expected"),
    [
        ("participants.csv", "kind", "robot", "one of ['human', 'agent']"),
        ("trials.csv", "color", "P", "not one of the dataset's targets ['M', 'Y', 'G', 'B', 'R']"),
    ],
)
def test_value_outside_enum(example_copy, rel, column, value, expected):
    def bad(df):
        df.loc[1, column] = value

    edit_csv(example_copy, rel, bad)
    found = errors(example_copy)
    assert any(f"column '{column}', row 2: value '{value}'" in e and expected in e for e in found)


def test_empty_table(example_copy):
    path = example_copy / "sessions.csv"
    path.write_text(path.read_text().splitlines()[0] + "\n")
    found = errors(example_copy)
    assert any("sessions.csv [sessions]" in e and "table has no rows" in e for e in found)


def test_every_problem_is_collected(example_copy):
    edit_csv(example_copy, "blocks.csv", lambda df: df.__setitem__("phase", ["warmup"] * len(df)))
    edit_csv(
        example_copy,
        "participants.csv",
        lambda df: df.__setitem__("kind", ["human", "robot", "human", "agent"]),
    )
    assert len(errors(example_copy)) >= 2


def test_error_message_lists_problems(example_copy):
    edit_csv(
        example_copy,
        "blocks.csv",
        lambda df: df.__setitem__("phase", ["experimental", "XX", "experimental", "experimental"]),
    )
    with pytest.raises(DatasetError) as info:
        load_dataset(example_copy)
    assert "blocks.csv [blocks] column 'phase', row 2: value 'XX'" in str(info.value)
    assert len(info.value.problems) == 1


def test_save_refuses_invalid_tables_and_writes_nothing(tmp_path):
    ds = load_dataset(EXAMPLE)
    broken = ds.with_tables(
        frames=ds.frames.assign(x=np.where(ds.frames.index == 7, np.inf, ds.frames["x"]))
    )
    with pytest.raises(DatasetError, match=r"row 8.*expected a finite number"):
        save_dataset(broken, tmp_path / "out")
    assert list(tmp_path.iterdir()) == []


def test_save_without_validation_writes_trusted_tables_unchecked(tmp_path):
    ds = load_dataset(EXAMPLE)
    broken = ds.with_tables(blocks=ds.blocks.assign(phase="XX"))
    save_dataset(broken, tmp_path / "out", validate=False)  # the check is skipped, not moved
    with pytest.raises(DatasetError, match="value 'XX'"):
        load_dataset(tmp_path / "out")


def test_save_does_not_overwrite_by_default(tmp_path):
    ds = load_dataset(EXAMPLE)
    save_dataset(ds, tmp_path / "out")
    with pytest.raises(Exception, match="already exists"):
        save_dataset(ds, tmp_path / "out")
    save_dataset(ds, tmp_path / "out", overwrite=True)


def test_save_rejects_bad_format_and_name(tmp_path):
    from dataclasses import replace

    ds = load_dataset(EXAMPLE)
    with pytest.raises(ValueError, match="format must be"):
        save_dataset(ds, tmp_path / "x", format="xlsx")
    with pytest.raises(ValueError, match="dataset name 'Bad Name'"):
        save_dataset(ds.with_tables(meta=replace(ds.meta, name="Bad Name")), tmp_path / "y")


def test_partition_with_rows_of_another_session(example_copy):
    def bad(df):
        df.loc[0, "session_id"] = "S02"

    edit_csv(example_copy, frames_file(example_copy), bad)
    assert any("partition file of session 'S01'" in e for e in errors(example_copy))
