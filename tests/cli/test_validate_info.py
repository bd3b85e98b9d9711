"""``papa validate`` and ``papa info``."""

from __future__ import annotations

import subprocess
import sys

import pytest

from papa_analysis.cli import build_parser, main
from tests.conftest import EXAMPLE


def test_validate_valid_dataset(capsys):
    assert main(["validate", str(EXAMPLE)]) == 0
    assert "valid (0 error(s), 0 warning(s))" in capsys.readouterr().out


def test_validate_prints_every_problem_and_exits_1(example_copy, capsys):
    participants = example_copy / "participants.csv"
    participants.write_text(participants.read_text().replace("P02,human", "P02,humn"))
    trials = example_copy / "trials.csv"
    trials.write_text(trials.read_text().replace(",M,", ",P,"))
    assert main(["validate", str(example_copy)]) == 1
    out = capsys.readouterr().out
    assert "participants.csv [participants] column 'kind', row 2: value 'humn'" in out
    assert "trials.csv [trials] column 'color'" in out
    assert "INVALID (2 error(s)" in out


def test_info_prints_summary(capsys):
    assert main(["info", str(EXAMPLE)]) == 0
    out = capsys.readouterr().out
    assert "frames" in out and "4,800 rows" in out
    assert "HAI-informed" in out and "70.0 Hz median measured" in out
    assert "measured per session: 70.0 Hz in each of 2 sessions" in out


def test_info_shows_the_spread_of_session_rates(tmp_path, capsys):
    from dataclasses import replace

    from papa_analysis.io import load_dataset, save_dataset

    ds = load_dataset(EXAMPLE)
    slow = ds.frames["session_id"].astype(str) == "S02"
    frames = ds.frames.copy()
    frames.loc[slow, "time"] = frames.loc[slow, "time"] * 1.25  # logged at 56 Hz
    trials = ds.trials.copy()
    late = trials["session_id"].astype(str) == "S02"
    for col in ("appear_time", "pickup_time", "release_time", "receive_time", "place_time"):
        trials.loc[late, col] = trials.loc[late, col] * 1.25
    out = save_dataset(replace(ds, frames=frames, trials=trials), tmp_path / "mixed")
    assert main(["info", str(out)]) == 0
    said = capsys.readouterr().out
    assert "measured per session: 56.0 to 70.0 Hz over 2 sessions, slowest S02, fastest S01" in said


def test_info_on_invalid_dataset_is_one_clear_error(tmp_path, capsys):
    assert main(["info", str(tmp_path / "missing")]) == 1
    err = capsys.readouterr().err
    assert "papa info: error: dataset" in err and "does not exist" in err
    assert "Traceback" not in err


@pytest.mark.parametrize("command", ["validate", "info"])
def test_every_subcommand_help_has_an_example(command, capsys):
    with pytest.raises(SystemExit):
        main([command, "--help"])
    assert "example:" in capsys.readouterr().out


def test_all_registered_commands_have_examples():
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    for name, command in sub.choices.items():
        assert "example:" in (command.epilog or ""), name


def test_python_dash_m_entry_point():
    done = subprocess.run(
        [sys.executable, "-m", "papa_analysis", "validate", str(EXAMPLE)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 0, done.stderr
