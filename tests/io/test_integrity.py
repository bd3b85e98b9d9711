"""Files are what the descriptor says: sizes, hashes, row counts, stray files, links out."""

from __future__ import annotations

import json
import os

import pandas as pd
import pytest

from papa_analysis.cli import main
from papa_analysis.io import load_dataset, save_dataset, validate_dataset
from tests.conftest import EXAMPLE


@pytest.fixture
def saved(tmp_path):
    return save_dataset(load_dataset(EXAMPLE), tmp_path / "data", format="csv")


def drop_records(out) -> None:
    """Remove the integrity records, as a descriptor written by hand would lack them."""
    pkg = json.loads((out / "datapackage.json").read_text())
    for res in pkg["resources"]:
        for key in ("papa_files", "hash", "bytes"):
            res.pop(key, None)
    (out / "datapackage.json").write_text(json.dumps(pkg))


def messages(path, **kwargs) -> list[str]:
    return [str(p) for p in validate_dataset(path, **kwargs)]


def test_descriptor_records_rows_bytes_and_hash(saved):
    pkg = json.loads((saved / "datapackage.json").read_text())
    trials = next(r for r in pkg["resources"] if r["name"] == "trials")
    assert trials["hash"].startswith("sha256:") and trials["bytes"] > 0
    assert trials["papa_files"] == [
        {"path": "trials.csv", "rows": 12, "bytes": trials["bytes"], "hash": trials["hash"]}
    ]
    frames = next(r for r in pkg["resources"] if r["name"] == "frames")
    assert [f["rows"] for f in frames["papa_files"]] == [2400, 2400]
    assert messages(saved) == []


def test_csv_cut_off_mid_line_is_an_error(saved):
    part = saved / "frames" / "session_id=S01.csv"
    data = part.read_bytes()
    part.write_bytes(data[: len(data) // 2])  # half a session gone, the last line cut
    found = messages(saved)
    assert any("session_id=S01.csv [frames]" in m and "cut off" in m for m in found)
    assert any(m.startswith("error") for m in found)


def test_same_size_edit_is_caught_by_the_hash_unless_fast(saved):
    part = saved / "trials.csv"
    text = part.read_text()
    part.write_text(text.replace(",M,", ",Y,", 1))
    assert any("differs from the SHA-256" in m for m in messages(saved))
    assert messages(saved, fast=True) == []


def test_rows_lost_with_the_size_kept_are_counted(saved):
    pkg = json.loads((saved / "datapackage.json").read_text())
    for res in pkg["resources"]:
        for f in res.get("papa_files", []):
            if f["path"] == "trials.csv":
                f["rows"] = 13
    (saved / "datapackage.json").write_text(json.dumps(pkg))
    assert any("holds 12 rows but datapackage.json records 13" in m for m in messages(saved))


def test_unlisted_file_is_a_warning(saved):
    (saved / "frames" / "session_id=S03.csv").write_text("x\n")
    (saved / ".DS_Store").write_text("")
    found = validate_dataset(saved)
    assert [(p.severity, p.file) for p in found] == [("warning", "frames/session_id=S03.csv")]


def test_symlink_out_of_the_folder_is_refused(saved, tmp_path):
    outside = tmp_path / "elsewhere.csv"
    os.replace(saved / "trials.csv", outside)
    os.symlink(outside, saved / "trials.csv")
    found = messages(saved)
    assert any("trials.csv [trials]" in m and "outside the dataset folder" in m for m in found)


def test_filtered_parquet_index_is_not_aligned_on(tmp_path):
    out = save_dataset(load_dataset(EXAMPLE), tmp_path / "pq")
    path = out / "trials.parquet"
    trials = pd.read_parquet(path)
    kept = trials[trials["trial"] != 2]  # index 0, 2, 3, ... stored by pandas
    kept.to_parquet(path)
    drop_records(out)  # else the edit itself is the error reported
    ds_trials = pd.read_parquet(path)
    assert list(ds_trials.index) != list(range(len(ds_trials)))  # the trap is set
    found = [p for p in validate_dataset(out) if p.severity == "error"]
    # the trials are read in place (no shifted rows, no all-missing row); the frames of the
    # removed trials now point nowhere, which is the one real problem
    assert found and all("no matching row in table 'trials'" in p.message for p in found)
    loaded = pd.read_parquet(path).reset_index(drop=True)
    from papa_analysis.io.checks import coerce_table
    from papa_analysis.schema import table_schema

    typed, problems = coerce_table(pd.read_parquet(path), table_schema("trials"), "t")
    assert problems == []
    assert list(typed["trial"]) == list(loaded["trial"])
    assert typed["session_id"].notna().all()


def test_parquet_number_stored_as_text_is_an_error(tmp_path):
    out = save_dataset(load_dataset(EXAMPLE), tmp_path / "pq", format="parquet")
    part = out / "frames" / "session_id=S01.parquet"
    frames = pd.read_parquet(part)
    frames["time"] = frames["time"].map(repr)
    frames.to_parquet(part, index=False)
    assert any("cut off or changed" in m for m in messages(out))
    drop_records(out)
    found = messages(out)
    assert any(
        "[frames] column 'time'" in m and "stored as text" in m and "type number" in m
        for m in found
    )


def test_validate_cli_fast_flag(saved, capsys):
    part = saved / "trials.csv"
    part.write_text(part.read_text().replace(",M,", ",Y,", 1))
    assert main(["validate", str(saved)]) == 1
    assert main(["validate", "--fast", str(saved)]) == 0
    assert "valid (0 error(s)" in capsys.readouterr().out


def test_malformed_record_is_a_descriptor_error(saved):
    pkg = json.loads((saved / "datapackage.json").read_text())
    pkg["resources"][0]["papa_files"][0]["bytes"] = "many"
    (saved / "datapackage.json").write_text(json.dumps(pkg))
    assert any("papa_files/0/bytes" in m and "'many'" in m for m in messages(saved))
