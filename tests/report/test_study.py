"""The study report on a small simulated dataset: every section present, none faked."""

from __future__ import annotations

import json

import pandas as pd
import pytest

from papa_analysis.cli import main
from papa_analysis.io import save_dataset
from papa_analysis.report import build_report
from papa_analysis.report.sections.movement import STAGES as MOVEMENT_STAGES
from papa_analysis.report.study import STAGES, ensure_default_study, report_dataset
from papa_analysis.simulate import Protocol, StudyConfig, save_simulated_study


@pytest.fixture(scope="module")
def one_process_report(small_report):
    return small_report


def test_every_section_is_present(one_process_report):
    result = one_process_report
    md = (result.out / "report.md").read_text()
    for stage in STAGES:
        assert f"## {stage.title}" in md, stage.title
    assert "## At a glance: this dataset and the paper" in md
    assert "## Warnings from the analyses" in md
    assert "SIMULATED data" in md
    # the report's one seed: printed, recorded, and the same one every stage was given
    assert "Every random step of the analyses uses seed 1." in md
    assert json.loads((result.out / "provenance.json").read_text())["seed"] == 1
    for fig in (
        "fig3_task_layout",
        "fig2_potentials_hysteresis",
        "tree_pickup",
        "fig7_division_of_labour",
        "emd_by_group",
        "fig4_gap_values",
        "fig5_heatmap_and_profile",
        "fig7_pass_percentages",
        "fig8_heatmaps_by_condition",
    ):
        assert (result.out / "figures" / f"{fig}.png").stat().st_size > 10_000, fig
    table = pd.read_csv(result.out / "tables" / "paper_vs_dataset.csv")
    assert set(table["verdict"]) <= {"same", "differs", "n/a"}
    assert len(table) >= 10
    # nothing typed in: every value cell was computed from this dataset or the model
    assert table["value"].notna().all()
    prov = json.loads((result.out / "provenance.json").read_text())
    assert prov["dataset_simulated"] is True
    missing = [s.key for s in result.sections[1:] for b in s.blocks if _is_missing(b)]
    # the small study has no questionnaire; everything else must be computed, and the
    # first screen says so
    assert missing == ["questionnaire"]
    assert [b.what for b in result.sections[0].blocks if _is_missing(b)] == ["Exit questionnaire"]


def test_stages_in_parallel_give_the_same_report(small_study, one_process_report, tmp_path):
    parallel = report_dataset(small_study, tmp_path / "two", random_state=1, jobs=2, progress=False)
    one = one_process_report.out
    names = sorted(p.name for p in (one / "tables").iterdir())
    assert names == sorted(p.name for p in (parallel.out / "tables").iterdir())
    for name in names:
        assert (one / "tables" / name).read_bytes() == (
            parallel.out / "tables" / name
        ).read_bytes(), name
    assert (one / "report.md").read_text() == (parallel.out / "report.md").read_text()
    pd.testing.assert_frame_equal(one_process_report.warnings, parallel.warnings)
    assert list(parallel.timings["stage"]) == ["per-session work"] + [s.key for s in STAGES]


def test_dataset_without_hai_says_why(small_study, tmp_path):
    from papa_analysis.io import load_dataset

    ds = load_dataset(small_study)
    hhi = ds.sessions[ds.sessions["condition"] == "HHI"]
    keep = set(hhi["session_id"])
    sub = ds.with_tables(
        sessions=hhi,
        blocks=ds.blocks[ds.blocks["session_id"].isin(keep)],
        trials=ds.trials[ds.trials["session_id"].isin(keep)],
        frames=ds.frames[ds.frames["session_id"].isin(keep)],
        participants=ds.participants[ds.participants["participant_id"].str.startswith("hhi")],
    )
    path = save_dataset(sub, tmp_path / "hhi-only")
    result = report_dataset(path, tmp_path / "r", progress=False, jobs=1)
    missing = {s.key: b.why for s in result.sections[1:] for b in s.blocks if _is_missing(b)}
    assert set(missing) == {"division", "pass-percentages", "questionnaire"}
    assert "the dataset has no HAI sessions" in missing["division"]
    # heat maps and same-side EMDs need no second condition
    for fig in ("fig8_heatmaps_by_condition", "emd_by_group", "fig5_heatmap_and_profile"):
        assert (result.out / "figures" / f"{fig}.png").exists(), fig
    skipped = result.warnings[result.warnings["category"] == "not computed"]
    assert set(skipped["stage"]) == set(missing)


def _is_missing(block):
    return type(block).__name__ == "Missing"


def test_cli_report(tmp_path, capsys):
    from tests.conftest import EXAMPLE

    # the sections themselves are tested on the small study above; this is the command
    assert main(["report", str(EXAMPLE), "--out", str(tmp_path / "cli"), "--jobs", "1"]) == 0
    assert "report written to" in capsys.readouterr().out
    assert (tmp_path / "cli" / "index.html").exists()


def test_cli_pdf_without_a_browser_says_how_to_get_one(tmp_path, monkeypatch, capsys):
    from tests.conftest import EXAMPLE

    monkeypatch.setenv("PAPA_CHROMIUM", str(tmp_path / "no-such-chromium"))
    args = ["report", str(EXAMPLE), "--out", str(tmp_path / "r"), "--jobs", "1", "--pdf"]
    assert main(args) == 1
    err = capsys.readouterr().err
    assert "--pdf" in err and "apt-get install chromium chromium-driver" in err
    assert "No report written" in err and not (tmp_path / "r").exists()  # said before the work


def test_default_study_cache_is_reused(tmp_path, monkeypatch):
    calls = []

    def fake(path, **kwargs):
        calls.append(kwargs)
        return save_simulated_study(
            path,
            n_hhi=1,
            n_deception=0,
            n_informed=0,
            random_state=kwargs["random_state"],
            config=StudyConfig(protocol=Protocol(n_blocks=1, n_trials=5)),
            name="default-study",
            overwrite=kwargs["overwrite"],
        )

    monkeypatch.setattr("papa_analysis.simulate.save_simulated_study", fake)
    assert ensure_default_study(tmp_path / "d", random_state=3) is True
    assert ensure_default_study(tmp_path / "d", random_state=3) is False
    assert ensure_default_study(tmp_path / "d", random_state=4) is True
    assert len(calls) == 2


def test_log_without_disc_reports_movements_and_says_why(tmp_path):
    """A hands-only log (another tabletop task): every disc-dependent section says why,
    and velocity profiles still come from speed-segmented movements."""
    import re

    from tests.conftest import hands_only_dataset

    ds = hands_only_dataset(tmp_path)
    path = save_dataset(ds, tmp_path / "no-disc")
    result = report_dataset(path, tmp_path / "r", progress=False, jobs=1)
    md = (result.out / "report.md").read_text()
    assert md.count("no 'disc' point") >= 3
    assert re.search(r"Instead, \d+ hand movements segmented from speed alone", md)
    for fig in ("fig5_heatmap_and_profile", "fig8_heatmaps_by_condition", "emd_by_group"):
        assert (result.out / "figures" / f"{fig}.png").exists(), fig
    # the only comparison left is about the model, so no headline claims agreement
    assert "No published result could be computed from this recorded dataset" in md
    assert "published results lead to the same conclusion" not in md
    # every skipped part is in the warnings
    skipped = result.warnings[result.warnings["category"] == "not computed"]
    assert len(skipped) >= 3
    drawn = pd.read_csv(result.out / "tables" / "speed_profile_movements.csv")
    assert drawn[["ci_low", "ci_high"]].notna().all().all()  # 4 participants: a band
    # one session, two participants: a 95 % band would mean nothing, so it is flagged
    one = ds.with_tables(
        sessions=ds.sessions[ds.sessions["session_id"] == "S01"],
        blocks=ds.blocks[ds.blocks["session_id"] == "S01"],
        trials=ds.trials[ds.trials["session_id"] == "S01"],
        frames=ds.frames[ds.frames["session_id"] == "S01"],
        participants=ds.participants[ds.participants["participant_id"].isin(["P01", "P02"])],
    )
    small = build_report(one, tmp_path / "r1", MOVEMENT_STAGES)
    assert "band over only 2 participant(s)" in " ".join(small.warnings["message"])
    drawn = pd.read_csv(small.out / "tables" / "speed_profile_movements.csv")
    assert drawn[["ci_low", "ci_high"]].isna().all().all()
