"""``papa fit``: CSV output, options, clear errors."""

from __future__ import annotations

import pandas as pd
import pytest

from papa_analysis.cli import main
from papa_analysis.io import save_dataset
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

# Expected diagnostics of weakly determined fits; tests that need them use pytest.warns.
pytestmark = pytest.mark.filterwarnings("ignore::papa_analysis.fit.fit.FitWarning")


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    config = StudyConfig(protocol=Protocol(n_trials=40))
    ds = simulate_study(n_hhi=2, n_deception=1, n_informed=0, random_state=5, config=config, jobs=1)
    path = tmp_path_factory.mktemp("fit") / "study"
    save_dataset(ds, path)
    return path


def test_fit_pickup_writes_estimates(study, tmp_path, capsys):
    out = tmp_path / "fit.csv"
    preds = tmp_path / "pred.csv"
    code = main(
        [
            "fit",
            str(study),
            "--decision",
            "pickup",
            "--out",
            str(out),
            "--predictions",
            str(preds),
            "--cv-folds",
            "0",
            "--no-progress",
        ]
    )
    assert code == 0
    table = pd.read_csv(out)
    assert table["parameter"].tolist() == ["sigma", "kappa"]
    assert {"estimate", "ci_low", "ci_high", "log_likelihood", "accuracy", "cv_accuracy"} <= set(
        table.columns
    )
    assert (table["decision"] == "pickup").all() and (table["delta"] == "height").all()
    assert len(pd.read_csv(preds)) == 3 * 2 * 40
    printed = capsys.readouterr().out
    assert "sigma" in printed and f"wrote {out}" in printed


def test_fit_pass_by_pair_with_bootstrap(study, tmp_path):
    out = tmp_path / "pass.csv"
    code = main(
        [
            "fit",
            str(study),
            "--decision",
            "pass",
            "--by",
            "pair",
            "--bootstrap",
            "3",
            "--condition",
            "HHI",
            "--cv-folds",
            "0",
            "--out",
            str(out),
            "--no-progress",
        ]
    )
    assert code == 0
    table = pd.read_csv(out)
    assert set(table["group"]) <= {"hhi01", "hhi02"}
    fitted = table[table["estimate"].notna()]
    assert (fitted["ci_method"] == "bootstrap-block").all()


def test_fit_exponent_delta(study, tmp_path):
    out = tmp_path / "exp.csv"
    assert (
        main(
            [
                "fit",
                str(study),
                "--decision",
                "pickup",
                "--delta",
                "exponent",
                "--cv-folds",
                "0",
                "--out",
                str(out),
                "--no-progress",
            ]
        )
        == 0
    )
    assert "gamma" in set(pd.read_csv(out)["parameter"])


def test_height_exponent_is_passed_to_the_fit(study, tmp_path):
    def sigma(*extra):
        out = tmp_path / f"h{len(extra)}.csv"
        args = ["fit", str(study), "--decision", "pickup", "--cv-folds", "0", "--no-progress"]
        assert main([*args, *extra, "--out", str(out)]) == 0
        table = pd.read_csv(out).set_index("parameter")
        return table.loc["sigma", "estimate"], table.loc["sigma", "log_likelihood"]

    literal, flat = sigma(), sigma("--height-exponent", "0")
    assert literal != flat  # gamma changes the drives, so the maximum moves
    assert sigma("--height-exponent", "1") == literal


@pytest.mark.parametrize(
    ("extra", "message"),
    [
        (["--decision", "pass", "--delta", "height"], "--delta applies to the pick-up decision"),
        (["--decision", "pickup", "--condition", "HAI-informed"], "no trial left"),
        (["--decision", "pass", "--height-exponent", "0"], "applies to the pick-up decision only"),
        (
            ["--decision", "pickup", "--delta", "exponent", "--height-exponent", "0"],
            "fixes gamma, which --delta exponent fits",
        ),
        (["--decision", "pickup", "--height-exponent", "nan"], "expected a finite number, got nan"),
        (["--decision", "pickup", "--scale", "agent", "--by", "pair"], "--scale trial only"),
        (
            ["--decision", "pass", "--scale", "agent", "--calibration-studies", "1"],
            "expected an integer >= 2",
        ),
    ],
)
def test_errors_are_one_clear_line(study, tmp_path, capsys, extra, message):
    assert main(["fit", str(study), *extra, "--out", str(tmp_path / "x.csv")]) == 1
    assert message in capsys.readouterr().err


def test_missing_output_folder_is_named(study, tmp_path, capsys):
    out = tmp_path / "missing" / "x.csv"
    assert main(["fit", str(study), "--decision", "pickup", "--out", str(out)]) == 1
    assert "does not exist" in capsys.readouterr().err


def test_fit_on_the_agent_scale(tmp_path, capsys):
    """--scale agent calibrates on simulated studies of the data's design and writes the
    agent-scale estimate (the recovery itself is tests/fit/test_agent_scale.py)."""
    # one pair and one short block: the calibration simulates 10 studies of this design
    config = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=30))
    one_pair = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=5, config=config)
    study = tmp_path / "study"
    save_dataset(one_pair, study)
    out = tmp_path / "agent.csv"
    args = ["fit", str(study), "--decision", "pickup", "--scale", "agent"]
    assert main([*args, "--calibration-studies", "2", "--no-progress", "--out", str(out)]) == 0
    table = pd.read_csv(out)
    assert table["scale"].tolist() == ["agent"]
    assert table["parameter"].tolist() == ["sigma"]
    assert table["ci_method"].tolist() == ["indirect-inference"]
    assert table["estimate"].iloc[0] > 0
