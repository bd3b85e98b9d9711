"""The report's model-check section: the check, its figure and EMD before/after."""

from __future__ import annotations

import pandas as pd
import pytest

from papa_analysis.calibrate import population_twins
from papa_analysis.calibrate.section import model_check_stage
from papa_analysis.errors import InputError
from papa_analysis.io import save_dataset
from papa_analysis.io.load import read_small_tables
from papa_analysis.report.runner import Context, build_report
from tests.calibrate.conftest import TINY


def test_the_section_holds_the_check_and_the_emd_before_and_after(
    tiny_study, true_actors, tmp_path
):
    data = save_dataset(tiny_study, tmp_path / "study")
    stage = model_check_stage(true_actors, replicates=2, random_state=3, config=TINY)
    result = build_report(
        read_small_tables(data),
        tmp_path / "report",
        [stage],
        context=Context(random_state=0, options={"data": str(data)}),
        dataset_path=data,
    )
    (section,) = [s for s in result.sections if s.key == "model-check"]
    names = {getattr(b, "name", None) for b in section.blocks}
    assert {"model_check", "model_check_emd_before_after"} <= names
    table = pd.read_csv(tmp_path / "report" / "tables" / "model_check.csv")
    assert (table["n_replicates"].max()) == 2
    emd = pd.read_csv(tmp_path / "report" / "tables" / "model_check_emd_before_after.csv")
    assert set(emd["group"]) >= {"human in HAI", "agent in HAI", "human in HAI - agent in HAI"}
    gap = emd[emd["group"] == "human in HAI - agent in HAI"].iloc[0]
    rows = emd.set_index("group")
    expected = rows.loc["human in HAI", "after_mean"] - rows.loc["agent in HAI", "after_mean"]
    if isinstance(expected, pd.Series):  # one row per level: compare the individual level
        expected = expected.iloc[0]
    assert gap["after_mean"] == pytest.approx(expected)
    assert "inside" in (tmp_path / "report" / "report.md").read_text()


def test_population_twins_are_the_centre_with_their_own_bodies(tiny_study):
    base = population_twins(tiny_study, config=TINY)
    human = base.participants["hhi01-p1"]
    row = tiny_study.participants.set_index("participant_id").loc["hhi01-p1"]
    assert human.height_m == pytest.approx(row["height_m"])
    assert human.movement == TINY.papa.movement
    assert human.noise == TINY.population.noise
    assert human.pass_offset_m == (0.0, 0.0)
    with pytest.raises(InputError, match="replicates"):
        model_check_stage(base, replicates=1)


def test_papa_report_reads_the_actors_file_first(tiny_study, tmp_path, capsys):
    from papa_analysis.cli import main

    data = save_dataset(tiny_study, tmp_path / "study")
    missing = tmp_path / "nope.toml"
    args = ["report", str(data), "--out", str(tmp_path / "r"), "--actors", str(missing)]
    assert main(args) == 1
    assert f"{missing}: cannot read the actors file" in capsys.readouterr().err
    assert not (tmp_path / "r").exists()
