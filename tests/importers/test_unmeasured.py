"""Participants without body measurements: imported as missing, and the analyses that need
them say which measurement of which participant is missing."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import pytest

from papa_analysis.decisions import decision_table, decision_tree_analysis
from papa_analysis.decisions.model_prediction import predict_passes, predict_pickups
from papa_analysis.errors import InputError, LeftOutWarning, NotIdentifiableError
from papa_analysis.importers import import_wide
from papa_analysis.io import load_dataset, validate_tables
from tests.conftest import EXAMPLE

ROOT = Path(__file__).resolve().parents[2]
REACH = Path(__file__).parent / "data" / "reach"


def _mapping(tmp_path: Path, participants: str) -> Path:
    """reach.toml with its [participants] section replaced by ``participants``."""
    text = (ROOT / "examples" / "mappings" / "reach.toml").read_text()
    head = text[: text.index("[participants]")]
    path = tmp_path / "map.toml"
    path.write_text(head + participants)
    for log in REACH.glob("*.tsv"):
        shutil.copy(log, tmp_path / log.name)
    return path


def test_a_mapping_without_participants_imports_every_actor_unmeasured(tmp_path):
    mapping = _mapping(tmp_path, "")
    ds = import_wide(sorted(tmp_path.glob("*.tsv")), mapping)
    people = ds.participants
    assert people["participant_id"].tolist() == ["P07"] and people["kind"].tolist() == ["human"]
    assert not {"height_m", "arm_length_m"} & set(people.columns)  # nothing invented
    assert [p for p in validate_tables(ds) if p.severity == "error"] == []


def test_participants_values_without_a_file(tmp_path):
    mapping = _mapping(tmp_path, '[participants]\nvalues = { kind = "agent" }\n')
    ds = import_wide(sorted(tmp_path.glob("*.tsv")), mapping)
    assert ds.participants["kind"].tolist() == ["agent"]


def test_participants_columns_without_a_file_is_an_error(tmp_path):
    mapping = _mapping(tmp_path, '[participants]\ncolumns = { height_m = "Height" }\n')
    with pytest.raises(
        InputError, match=re.escape("[participants] columns name a file's columns: give the file")
    ):
        import_wide(sorted(tmp_path.glob("*.tsv")), mapping)


@pytest.fixture(scope="module")
def unmeasured():
    ds = load_dataset(EXAMPLE)
    return ds.with_tables(participants=ds.participants.drop(columns=["height_m", "arm_length_m"]))


def test_the_pickup_tree_leaves_the_body_size_attributes_out_by_name(unmeasured):
    said = (
        "pickup tree: 4 attribute(s) left out (no participant has participants.arm_length_m "
        "or participants.height_m): height_A, height_B, arm_length_A, arm_length_B"
    )
    with pytest.warns(LeftOutWarning, match=re.escape(said)):
        result = decision_tree_analysis(unmeasured, conditions=None, min_num_obj=2, n_folds=2)
    assert not {"height_A", "arm_length_B"} & set(result.steps["attribute"].dropna())


def test_the_decision_model_names_the_unmeasured_participants(unmeasured):
    pickups = decision_table(unmeasured, "pickup", conditions=None)
    who = ", ".join(sorted(set(pickups["actor_A"]) | set(pickups["actor_B"])))
    with pytest.raises(
        NotIdentifiableError,
        match=re.escape(
            "the pick-up drive (equation 6) needs participants.arm_length_m: no value for "
            f"participant(s) {who}"
        ),
    ):
        predict_pickups(pickups)
    passes = decision_table(unmeasured, "pass", conditions=None)
    with pytest.raises(NotIdentifiableError, match=r"the pass drive \(equation 4\) needs"):
        predict_passes(passes)
