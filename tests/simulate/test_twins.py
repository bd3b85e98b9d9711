"""Twin studies: the observed design again, each participant replaced by their twin."""

from __future__ import annotations

from dataclasses import replace

import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.io import load_dataset, save_dataset
from papa_analysis.simulate import (
    Actors,
    Protocol,
    StudyConfig,
    save_twin_studies,
    simulate_study,
    simulate_twins,
    study_design,
)

TINY = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=3, practice=True, practice_trials=(2, 2)))


@pytest.fixture(scope="module")
def study():
    return simulate_study(n_hhi=1, n_deception=1, n_informed=1, random_state=8, config=TINY)


def test_design_is_the_studys_own(study):
    design = study_design(study)
    assert len(design.blocks) == 12
    assert design.blocks["layout"].tolist()[:4] == ["centre-green", "random", "random", "random"]
    twin = simulate_twins(design, Actors.from_simulated(study), random_state=1, config=TINY)[0]
    for table in ("sessions", "blocks", "participants"):
        pd.testing.assert_frame_equal(getattr(twin, table), getattr(study, table))
    counts = twin.trials.groupby(["session_id", "block"]).size()
    assert counts.equals(study.trials.groupby(["session_id", "block"]).size())
    assert twin.meta.provenance["design"]["twin_of"] == study.meta.name
    # the twins are the study's people; fresh discs and noise make different trials
    assert not twin.trials["disc_x"].equals(study.trials["disc_x"])


def test_replicates_are_reproducible_and_independent_of_their_number(study):
    design, actors = study_design(study), Actors.from_simulated(study)
    two = simulate_twins(design, actors, replicates=2, random_state=3, config=TINY)
    one = simulate_twins(design, actors, replicates=1, random_state=3, config=TINY, jobs=2)
    pd.testing.assert_frame_equal(one[0].frames, two[0].frames, check_exact=True)
    assert not two[0].frames["x"].equals(two[1].frames["x"])


def test_saved_twins_are_the_simulated_ones(study, tmp_path):
    design, actors = study_design(study), Actors.from_simulated(study)
    saved = save_twin_studies(
        tmp_path / "twins", design, actors, replicates=2, random_state=3, config=TINY
    )
    assert [s.path.name for s in saved] == ["replicate-001", "replicate-002"]
    memory = simulate_twins(design, actors, replicates=2, random_state=3, config=TINY)
    back = load_dataset(saved[1].path)
    pd.testing.assert_frame_equal(
        back.trials.reset_index(drop=True), memory[1].trials, check_dtype=False
    )
    with pytest.raises(InputError, match="exists"):
        save_twin_studies(tmp_path / "twins", design, actors, random_state=3, config=TINY)


def test_a_participant_without_parameters_is_named(study, tmp_path):
    actors = Actors.from_simulated(study)
    fewer = replace(
        actors,
        participants={k: v for k, v in actors.participants.items() if k != "hhi01-p2"},
    )
    with pytest.raises(InputError, match=r"no parameters for 1 participant.*hhi01-p2"):
        simulate_twins(study_design(study), fewer, config=TINY)
    recorded = save_dataset(study, tmp_path / "copy", validate=False)
    assert len(study_design(load_dataset(recorded, frames=False)).blocks) == 12
