"""Helpers shared by the subcommands: an output's folder is checked before any work."""

from __future__ import annotations

import pytest

from papa_analysis.cli import main
from tests.conftest import EXAMPLE


@pytest.mark.parametrize(
    "args",
    [
        ["fit", str(EXAMPLE), "--decision", "pickup", "--out", "{out}"],
        ["power", "--test", "emd-pairs", "--pairs", "4", "--out", "{out}"],
        ["calibrate", str(EXAMPLE), "--out", "{out}"],
        ["check-model", str(EXAMPLE), "--actors", "absent.toml", "--out", "{out}"],
    ],
    ids=lambda args: args[0],
)
def test_an_output_in_a_missing_folder_stops_before_the_work(args, tmp_path, capsys):
    out = tmp_path / "no-such-folder" / "result"
    assert main([a.replace("{out}", str(out)) for a in args]) == 1
    assert f"--out: the folder {out.parent} does not exist" in capsys.readouterr().err
