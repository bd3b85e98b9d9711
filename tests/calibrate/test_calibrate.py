"""calibrate and papa calibrate / check-model: the loop from a study to its twins' check."""

from __future__ import annotations

import contextlib
import io
import warnings

import pandas as pd
import pytest

from papa_analysis.calibrate import calibrate
from papa_analysis.calibrate.calibrate import MIN_PASSES, _releases
from papa_analysis.cli import main
from papa_analysis.errors import InputError
from papa_analysis.fit import FitWarning, fit_movement
from papa_analysis.io import load_dataset, save_dataset
from papa_analysis.simulate import (
    read_actors,
    study_design,
    twin_study,
    write_actors,
)
from tests.calibrate.conftest import TINY


@pytest.fixture(scope="module")
def calibrated_files(tiny_study, tmp_path_factory):
    """``papa calibrate`` of the tiny study, once: its folder, actors file and stderr.

    The command line and the function are one computation (the calibration studies take
    the data's design, not the protocol of ``config``), so the tests of the function read
    the command's file.
    """
    folder = tmp_path_factory.mktemp("calibrated")
    data = save_dataset(tiny_study, folder / "study")
    actors = folder / "actors.toml"
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(["calibrate", str(data), "--out", str(actors), "--calibration-studies", "2",
                     "--jobs", "2", "--no-progress"])  # fmt: skip
    assert code == 0, err.getvalue()
    assert f"wrote {actors}" in out.getvalue()
    return data, actors, err.getvalue()


@pytest.fixture(scope="module")
def calibrated(calibrated_files):
    _, actors, err = calibrated_files
    prefix = "papa calibrate: warning: "
    return read_actors(actors), [
        line.removeprefix(prefix) for line in err.splitlines() if line.startswith(prefix)
    ]


def test_every_participant_gets_their_fitted_movements(tiny_study, calibrated):
    actors, messages = calibrated
    people = tiny_study.participants.astype({"participant_id": str})
    assert list(actors.participants) == people["participant_id"].tolist()
    assert actors.source == tiny_study.meta.name
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # who it leaves out: calibrate's fallback below
        table = fit_movement(tiny_study, n_boot=0)
    fitted = table.set_index(["participant_id", "parameter"])
    delays = table[table["parameter"] == "reaction_delay_s"].set_index("participant_id")
    delays = delays["estimate"]
    for row in people.itertuples():
        twin = actors.participants[row.participant_id]
        assert twin.height_m == pytest.approx(row.height_m)
        assert twin.arm_length_m == pytest.approx(row.arm_length_m)
        if row.kind == "agent":
            assert twin.movement == TINY.papa.movement
            assert twin.decision == TINY.papa.decision
            continue
        est = fitted["estimate"].xs(row.participant_id)
        assert twin.movement.v_max_mps == pytest.approx(est["v_max_mps"])
        assert twin.movement.k_g == pytest.approx(est["k_g"])
        if row.participant_id in delays.index:
            assert twin.reaction_delay_s == pytest.approx(delays[row.participant_id])
        else:  # too few clear-cut reaches: the others' mean, else the population centre's
            fallback = delays.mean() if len(delays) else TINY.population.reaction_delay_s[0]
            assert twin.reaction_delay_s == pytest.approx(fallback)
            gap = [m for m in messages if "reaction_delay_s of" in m]
            assert gap and row.participant_id in gap[0]
        assert twin.noise.heading_diffusion == pytest.approx(est["heading_diffusion"])
        # what frames do not show is the population centre's
        assert twin.noise.drive_noise_sd == TINY.population.noise.drive_noise_sd
        # decisions on the agent's scale, inside the calibration grids
        assert 1.5 <= twin.decision.sigma_pickup <= 6.0
        assert 1.3 - 0.5 <= twin.decision.sigma_s <= 1.6 + 0.5
        assert 2.0 <= twin.decision.delta_s <= 8.0
    assert actors.population.n_participants == int((people["kind"] == "human").sum())
    # a pass offset for whoever passed often enough to show one
    passes = _releases(tiny_study)["participant_id"].value_counts()
    for pid, twin in actors.participants.items():
        estimated = twin.kind == "human" and passes.get(pid, 0) >= MIN_PASSES
        assert (twin.pass_offset_m != (0.0, 0.0)) == estimated, pid
    # a value put at its grid's bound is said to be
    sigma = actors.participants["hhi01-p1"].decision.sigma_pickup
    clipped = any("sigma = " in m and "outside its calibration grid" in m for m in messages)
    assert clipped == (sigma in (1.5, 6.0))


def test_the_actors_file_round_trips_and_makes_twins(tiny_study, calibrated, tmp_path):
    actors, _ = calibrated
    path = write_actors(actors, tmp_path / "actors.toml")
    back = read_actors(path)
    assert back.participants == actors.participants
    assert back.population == actors.population
    twin = twin_study(study_design(tiny_study), back, 5, config=TINY)
    assert len(twin.trials) == len(tiny_study.trials)
    assert twin.meta.provenance["design"]["actors_source"] == tiny_study.meta.name


def test_without_decisions_the_population_centre_decides(tiny_study):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)  # the tiny study's fallbacks
        actors = calibrate(tiny_study, config=TINY, decisions=False)
    human = actors.participants["hhi01-p1"]
    assert human.decision.sigma_pickup == TINY.papa.decision.sigma_pickup
    assert human.decision.sigma_s == pytest.approx(
        TINY.papa.decision.sigma_s + TINY.population.sigma_s_offset
    )
    with pytest.raises(InputError, match="calibration_studies"):
        calibrate(tiny_study, calibration_studies=1)
    with pytest.raises(InputError, match="dataset"):
        calibrate(object())


def test_calibrate_then_check_puts_the_study_inside_its_twins(calibrated_files, tmp_path, capsys):
    """The issue's done criterion, end to end through the command line."""
    data, actors, _ = calibrated_files
    assert main(["calibrate", str(data), "--out", str(actors), "--no-decisions"]) == 1
    assert "already exists (pass --overwrite" in capsys.readouterr().err
    out = tmp_path / "check.csv"
    check = ["check-model", str(data), "--actors", str(actors), "--replicates", "4"]
    assert main([*check, "--seed", "2", "--out", str(out), "--jobs", "2", "--no-progress"]) == 0
    printed = capsys.readouterr().out
    table = pd.read_csv(out)
    decided = table[table["verdict"] != "not computed"]
    assert len(decided) >= 15
    inside = (decided["verdict"] == "inside").mean()
    assert inside >= 0.9, decided[decided["verdict"] == "outside"]
    assert f"{(decided['verdict'] == 'inside').sum()} of {len(decided)} computed" in printed
    replicates = pd.read_csv(tmp_path / "check-replicates.csv")
    assert sorted(replicates["replicate"].unique()) == [0, 1, 2, 3]


def test_simulate_twins_from_the_command_line(tiny_study, calibrated, tmp_path, capsys):
    actors, _ = calibrated
    path = write_actors(actors, tmp_path / "actors.toml")
    data = save_dataset(tiny_study, tmp_path / "study")
    out = tmp_path / "twins"
    args = ["simulate", "--actors", str(path), "--design-of", str(data), "--replicates", "2"]
    assert main([*args, "--out", str(out), "--seed", "3", "--jobs", "1"]) == 0
    assert "2 twin studies of" in capsys.readouterr().out
    second = load_dataset(out / "replicate-002")
    assert len(second.trials) == len(tiny_study.trials)
    assert main([*args, "--out", str(tmp_path / "x"), "--trials", "4"]) == 1
    assert "leave out the design options" in capsys.readouterr().err
