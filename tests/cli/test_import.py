"""``papa import`` and ``papa events``."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from papa_analysis.cli import main
from papa_analysis.importers import export_bids
from papa_analysis.io import load_dataset
from tests.conftest import EXAMPLE

ROOT = Path(__file__).resolve().parents[2]
UNITY = ROOT / "examples" / "mappings" / "unity.toml"
LOGS = sorted((ROOT / "tests" / "importers" / "data" / "unity").glob("pickplace_*.csv"))


def test_import_unity_logs_then_validate(tmp_path, capsys):
    out = tmp_path / "unity"
    args = ["import", "--mapping", str(UNITY), "--out", str(out), *map(str, LOGS)]
    assert main(args) == 0
    said = capsys.readouterr().out
    assert "imported 2 file(s): 2 session(s), 3 block(s), 6 trial(s)" in said
    assert main(["validate", str(out)]) == 0
    assert "valid (0 error(s), 0 warning(s))" in capsys.readouterr().out
    assert main(args) == 1  # exists
    assert "exists" in capsys.readouterr().err
    assert main([*args[: -len(LOGS)], "--overwrite", "--format", "csv", *map(str, LOGS)]) == 0


def test_a_mapping_error_is_one_clear_message_and_writes_nothing(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text(LOGS[1].read_text().replace("HandB_z", "HandB_Z", 1))
    shutil.copy(LOGS[1], tmp_path / "pickplace_S02_x.csv")
    out = tmp_path / "out"
    code = main(["import", "--mapping", str(UNITY), "--out", str(out), str(bad)])
    err = capsys.readouterr().err
    assert code == 1 and "Traceback" not in err
    assert (
        "papa import: error:" in err and "column 'HandB_z'" in err and "closest: 'HandB_Z'" in err
    )
    assert not out.exists()


def test_import_bids_folder(tmp_path, capsys):
    bids = export_bids(load_dataset(EXAMPLE), tmp_path / "bids")
    out = tmp_path / "back"
    assert main(["import", "--bids", "--out", str(out), str(bids)]) == 0
    assert len(load_dataset(out).frames) == len(load_dataset(EXAMPLE).frames)
    capsys.readouterr()
    assert main(["import", "--bids", "--out", str(out), str(bids), str(bids)]) == 1
    assert "--bids takes one BIDS folder, got 2 paths" in capsys.readouterr().err


def test_events_reports_agreement(tmp_path, capsys):
    csv = tmp_path / "derived.csv"
    assert main(["events", str(EXAMPLE), "--out", str(csv)]) == 0
    said = capsys.readouterr().out
    assert "agree with logged ones on 12 of 12 trials" in said and csv.exists()
    # the example logger attaches the disc at the disc's centre, 4-5 frames after contact
    assert main(["events", str(EXAMPLE), "--holder", "derived"]) == 0
    said = capsys.readouterr().out
    assert "on 0 of 12 trials" in said
    assert "S01 block 1 trial 1: pickup_time: logged 1.2000, derived 1.1429 (4.0 frames)" in said
    assert "... and 2 more" in said


@pytest.mark.parametrize("command", ["import", "events", "export"])
def test_help_has_an_example(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    assert "example:" in capsys.readouterr().out


def test_export_bids_then_import_it_back(tmp_path, capsys):
    bids = tmp_path / "bids"
    assert main(["export", str(EXAMPLE), "--bids", "--out", str(bids)]) == 0
    said = capsys.readouterr().out
    assert (
        f"exported 2 session(s), 4 recording(s) (one per block), 4,800 frame rows -> {bids}" in said
    )
    assert main(["export", str(EXAMPLE), "--bids", "--out", str(bids)]) == 1
    assert "exists" in capsys.readouterr().err
    back = tmp_path / "back"
    assert main(["import", "--bids", "--out", str(back), str(bids)]) == 0
    assert load_dataset(back).frames.equals(load_dataset(EXAMPLE).frames)


def test_import_prints_what_it_dropped_and_its_warnings(tmp_path, capsys):
    logs = tmp_path / "logs"
    logs.mkdir()
    for f in (ROOT / "tests" / "importers" / "data" / "unity2p").iterdir():
        shutil.copy(f, logs / f.name)
    log = logs / "table_S01_A.csv"
    lines = log.read_text().splitlines()
    log.write_text("\n".join([*lines, lines[-1]]) + "\n")
    mapping = tmp_path / "map.toml"
    text = (ROOT / "examples" / "mappings" / "unity2p.toml").read_text()
    text = text.replace(
        "../../tests/importers/data/unity2p/participants.csv", str(logs / "participants.csv")
    )
    text = text.replace('column = "Time"', 'column = "Time"\nduplicates = "keep-last"')
    mapping.write_text(text.replace("nominal_rate_hz = 72", "nominal_rate_hz = 50"))
    files = [str(logs / "table_S01_A.csv"), str(logs / "table_S01_B.csv")]
    assert main(["import", "--mapping", str(mapping), "--out", str(tmp_path / "out"), *files]) == 0
    err = capsys.readouterr().err
    n = len(lines) - 1
    assert (
        "papa import: note: table_S01_A.csv: dropped 1 row(s) repeating a time stamp "
        f"(keep-last): rows {n}"
    ) in err
    assert (
        "papa import: warning: 6 trial track(s) are sampled at 72 Hz, more than 20% from "
        "the nominal 50 Hz"
    ) in err
