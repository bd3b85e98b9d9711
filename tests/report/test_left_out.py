"""A report on a valid study with unusable sessions names each one it leaves out."""

from __future__ import annotations

import numpy as np
import pandas as pd

from papa_analysis.io import load_dataset
from papa_analysis.report import build_report
from papa_analysis.report.study import STAGES

#: Trial columns a trial that timed out before anyone picked the disc up has no value in.
EVENTS = [
    "pickup_side", "pickup_time", "passed", "release_time", "release_x", "release_y",
    "receive_side", "receive_time", "place_side", "place_time",
]  # fmt: skip


def _with_unusable_sessions(path):
    """hhi02 only practised, hhi03's side B was never tracked, dec01 never picked up."""
    ds = load_dataset(path)
    blocks = ds.blocks.copy()
    blocks.loc[blocks["session_id"] == "hhi02", "phase"] = "practice"
    frames = ds.frames.copy()
    lost = (frames["session_id"] == "hhi03") & (frames["point"] == "hand_B")
    frames.loc[lost, ["x", "y", "z"]] = np.nan
    trials = ds.trials.copy()
    idle = trials["session_id"] == "dec01"
    for column in EVENTS:
        trials[column] = trials[column].where(~idle)
    trials.loc[idle, "outcome"] = "timeout"
    return ds.with_tables(blocks=blocks, frames=frames, trials=trials)


def test_every_session_left_out_is_named_in_the_warnings_section(small_study, tmp_path):
    dataset = _with_unusable_sessions(small_study)
    stages = [
        s
        for s in STAGES
        if s.key in {"division", "trajectories", "trees", "movement", "model-validation", "passes"}
    ]
    result = build_report(dataset, tmp_path / "r", stages, progress=False)
    left_out = result.warnings[result.warnings["category"] == "LeftOutWarning"]
    said = set(zip(left_out["message"], left_out["stage"], strict=True))
    hhi02 = "1 session(s) left out (no experimental block): hhi02"
    assert said == {
        (f"division of labour: {hhi02}", "division"),
        ("division of labour: 1 pair(s) left out (no value (NaN)): dec01", "division"),
        (f"signatures: {hhi02}", "trajectories"),
        (
            "signatures: 2 unit(s) left out (no sample counted): "
            "hhi03/hhi03-p2 block 1, hhi03/hhi03-p1 block 2",
            "trajectories",
        ),
        (f"pass_location_clusters: {hhi02}", "passes"),
        (f"mean_pass_location: {hhi02}", "passes"),
        (f"decision table: {hhi02}", "trees"),
        (f"decision table: {hhi02}", "model-validation"),
    }
    # one actor never tracked no longer costs the whole EMD analysis
    assert "not computed" not in set(result.warnings["category"])
    emd = pd.read_csv(result.out / "tables" / "emd_pairwise_individual_level.csv")
    units = set(emd["unit_i"]) | set(emd["unit_j"])
    assert "hhi03/hhi03-p1" in units and "hhi03/hhi03-p2" in units  # each in its tracked block
    assert not any(u.startswith("hhi02/") for u in units)
    page = (result.out / "report.md").read_text()
    assert "left out (no experimental block): hhi02" in page
