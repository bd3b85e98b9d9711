"""``papa simulate``."""

from __future__ import annotations

from papa_analysis.cli import build_parser, main
from papa_analysis.io import load_dataset, validate_dataset

SMALL = ["--hhi", "1", "--hai-deception", "1", "--hai-informed", "0", "--blocks", "1"]


def test_simulate_writes_a_valid_dataset(tmp_path, capsys):
    out = tmp_path / "sim"
    args = ["simulate", "--out", str(out), "--seed", "4", *SMALL, "--trials", "5", "--jobs", "1"]
    assert main(args) == 0
    assert f"{out}: 2 sessions, 10 trials" in capsys.readouterr().out
    assert validate_dataset(out) == []
    ds = load_dataset(out)
    assert ds.meta.simulated and ds.meta.provenance["seed"] == 4
    assert sorted(ds.sessions["condition"]) == ["HAI-deception", "HHI"]


def test_simulate_refuses_to_overwrite_and_reports_bad_options(tmp_path, capsys):
    out = tmp_path / "sim"
    out.mkdir()
    assert main(["simulate", "--out", str(out), "--seed", "1", *SMALL, "--trials", "5"]) == 1
    assert "already exists (pass --overwrite to replace it)" in capsys.readouterr().err
    args = ["simulate", "--out", str(out), "--overwrite", "--seed", "1", *SMALL, "--trials", "5"]
    assert main([*args, "--jobs", "1"]) == 0
    assert validate_dataset(out) == []
    assert main(["simulate", "--out", str(tmp_path / "x"), "--trials", "0"]) == 1
    assert "n_trials must be an integer >= 1, got 0" in capsys.readouterr().err
    assert main(["simulate", "--out", str(tmp_path / "y"), "--hhi", "-2"]) == 1
    assert "number of HHI sessions must be an integer >= 0" in capsys.readouterr().err


def test_simulate_help_has_an_example():
    parser = build_parser()
    sub = parser._subparsers._group_actions[0].choices["simulate"]
    assert "papa simulate --out" in sub.format_help()
