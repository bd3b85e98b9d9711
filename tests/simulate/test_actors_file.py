"""Actors files: round trip, and every kind of bad file refused with file, participant, key."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.simulate import (
    Actors,
    FittedPopulation,
    Protocol,
    StudyConfig,
    papa_actor,
    read_actors,
    simulate_study,
    write_actors,
)
from papa_analysis.simulate.actors_file import actors_toml

TINY = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=3))


@pytest.fixture(scope="module")
def actors():
    study = simulate_study(n_hhi=2, n_deception=1, n_informed=0, random_state=4, config=TINY)
    return Actors.from_simulated(study)


def test_round_trip_keeps_every_parameter(actors, tmp_path):
    path = write_actors(actors, tmp_path / "actors.toml")
    back = read_actors(path)
    assert back.participants == actors.participants
    assert back.population == actors.population
    assert back.source == actors.source
    assert actors_toml(back) == path.read_text()


def test_numpy_numbers_are_written_as_numbers(actors, tmp_path):
    # a fit's estimates are often NumPy floats: the file must still be TOML
    pid, actor = next(iter(actors.participants.items()))
    offset = (np.float64(0.015), np.float64(-0.004))
    numpy = Actors.of({**actors.participants, pid: replace(actor, pass_offset_m=offset)})
    back = read_actors(write_actors(numpy, tmp_path / "actors.toml"))
    assert back.participants[pid].pass_offset_m == pytest.approx((0.015, -0.004))


def test_population_is_over_the_humans_only(actors):
    humans = [a for a in actors.participants.values() if a.kind == "human"]
    assert actors.population.n_participants == len(humans) == 5
    heights = [a.height_m for a in humans]
    assert actors.population.mean["height_m"] == pytest.approx(np.mean(heights))
    assert actors.population.sd["height_m"] == pytest.approx(np.std(heights, ddof=1))
    # PAPA (the agent) keeps its own parameters and is not in the distribution
    assert actors.participants["dec01-papa"] == papa_actor()


def test_fitted_population_draws_valid_reproducible_people(actors):
    pop = actors.population
    draws = [pop.draw(np.random.default_rng(s), papa_actor()) for s in range(50)]
    again = [pop.draw(np.random.default_rng(s), papa_actor()) for s in range(50)]
    assert draws == again
    assert {d.kind for d in draws} == {"human"}
    heights = np.array([d.height_m for d in draws])
    assert abs(heights.mean() - pop.mean["height_m"]) < 3 * pop.sd["height_m"] / np.sqrt(50) + 1e-9
    # arms scale with height, as the fitted proportions say
    ratio = np.array([d.arm_length_m / d.height_m for d in draws])
    assert ratio.mean() == pytest.approx(pop.mean["arm_to_height"], rel=0.05)
    shifted = pop.draw(np.random.default_rng(0), papa_actor(), sigma_s_shift=-0.1)
    assert shifted.decision.sigma_s == pytest.approx(draws[0].decision.sigma_s - 0.1)


def test_a_fitted_population_plugs_into_a_study_config(actors):
    config = replace(TINY, population=actors.population)
    ds = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=1, config=config)
    assert set(ds.participants["kind"]) == {"human"}


def test_study_config_draws_new_people_from_the_population(actors):
    config = actors.study_config(TINY)
    assert config.population is actors.population
    assert config.protocol == TINY.protocol and config.papa == TINY.papa
    ds = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=1, config=config)
    twins = set(actors.participants.values())
    drawn = set(Actors.from_simulated(ds).participants.values())
    assert not twins & drawn  # new people, not the calibrated ones
    with pytest.raises(InputError, match=r"Actors\.study_config: config: expected a StudyConfig"):
        actors.study_config("default")


def _edited(actors, tmp_path, old, new, count=1):
    text = actors_toml(actors)
    assert old in text, old
    path = tmp_path / "bad.toml"
    path.write_text(text.replace(old, new, count))
    return path


P1 = "[participants.hhi01-p1]\n"
KIND = P1 + 'kind = "human"\n'
HEIGHT = KIND + "height_m = "
BAD_PARTICIPANT = [
    (P1, P1 + "speed = 3\n", "unknown key(s) ['speed']"),
    (KIND, P1, "missing key(s) ['kind']"),
    (HEIGHT, HEIGHT + "-", "height_m must be in [0.5, 2.5] m"),
    (KIND, KIND.replace("human", "robot"), "kind must be 'human' or 'agent'"),
    (HEIGHT, HEIGHT + '"tall" #', "height_m must be a number"),
    (
        "[participants.hhi01-p1.movement]\n",
        "[participants.hhi01-p1.movement]\nfast = 1\n",
        "unknown key(s) ['fast']",
    ),
]


@pytest.mark.parametrize(("old", "new", "expected"), BAD_PARTICIPANT)
def test_bad_participant_names_file_participant_and_key(actors, tmp_path, old, new, expected):
    path = _edited(actors, tmp_path, old, new)
    with pytest.raises(InputError) as err:
        read_actors(path)
    message = str(err.value)
    assert str(path) in message
    assert "participant 'hhi01-p1'" in message
    assert expected in message


def test_movement_gain_out_of_range_is_refused(actors, tmp_path):
    path = _edited(actors, tmp_path, "\nk_v = ", "\nk_v = -")
    with pytest.raises(InputError, match=r"\[movement\]: MovementParams: k_v must be a finite"):
        read_actors(path)


def test_bad_population_and_bad_files(actors, tmp_path):
    path = _edited(
        actors, tmp_path, "[population.sd]\nheight_m = ", "[population.sd]\nheight_m = -"
    )
    with pytest.raises(InputError, match=r"\[population\].*sd.height_m must be >= 0"):
        read_actors(path)
    path = _edited(
        actors,
        tmp_path,
        "[population.mean]\nheight_m = ",
        "[population.mean]\nwidth = 1\nheight_m = ",
    )
    with pytest.raises(InputError, match=r"unknown key\(s\) \['width'\]"):
        read_actors(path)
    path = _edited(actors, tmp_path, 'format = "papa-actors"', 'format = "other"')
    with pytest.raises(InputError, match="not an actors file"):
        read_actors(path)
    (tmp_path / "broken.toml").write_text("participants = [\n")
    with pytest.raises(InputError, match=r"broken\.toml: not a valid TOML file"):
        read_actors(tmp_path / "broken.toml")
    with pytest.raises(InputError, match="cannot read the actors file"):
        read_actors(tmp_path / "missing.toml")


def test_recorded_data_has_no_true_actors():
    from papa_analysis.io import load_dataset

    with pytest.raises(InputError, match="records no simulated actors"):
        Actors.from_simulated(load_dataset("tests/data/example-dataset", frames=False))
    with pytest.raises(InputError, match="no human"):
        Actors.of({"a": papa_actor()})
    with pytest.raises(InputError, match="n_participants"):
        FittedPopulation()
