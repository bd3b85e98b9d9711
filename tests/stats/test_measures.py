"""The study's measures on hand-built tables with known answers, and on a simulated study."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError, LeftOutWarning
from papa_analysis.stats import (
    compare_groups,
    division_of_labour,
    emd_comparisons,
    pass_percentages,
    questionnaire_counts,
)

CONDITIONS = ["HHI", "HAI-deception", "HAI-informed"]


def make_study(spec: dict[str, tuple[str, list[list[tuple[str | None, bool]]]]]):
    """Tables for sessions ``{id: (condition, [block trials, ...])}``.

    Each session has a practice block 1 (ten pick-ups by side A, all passed: it must never
    count) and experimental blocks 2, 3, ... with the actors switching sides; a block's
    trials are (pickup_side, passed) pairs.
    """
    sessions, blocks, trials, participants = [], [], [], []
    for sid, (cond, exp_blocks) in spec.items():
        sessions.append((sid, cond))
        a = f"{sid}-p1"
        b = f"{sid}-papa" if cond != "HHI" else f"{sid}-p2"
        participants += [(a, "human"), (b, "agent" if cond != "HHI" else "human")]
        blocks.append((sid, 1, "practice", a, b))
        trials += [(sid, 1, t + 1, "A", True) for t in range(10)]
        for i, block_trials in enumerate(exp_blocks):
            number = i + 2
            side_a, side_b = (a, b) if i % 2 == 0 else (b, a)
            blocks.append((sid, number, "experimental", side_a, side_b))
            trials += [
                (sid, number, t + 1, side, passed) for t, (side, passed) in enumerate(block_trials)
            ]
    return (
        pd.DataFrame(trials, columns=["session_id", "block", "trial", "pickup_side", "passed"]),
        pd.DataFrame(blocks, columns=["session_id", "block", "phase", "actor_A", "actor_B"]),
        pd.DataFrame(sessions, columns=["session_id", "condition"]),
        pd.DataFrame(participants, columns=["participant_id", "kind"]),
    )


def _block(sides: str, passes: str = "") -> list[tuple[str | None, bool]]:
    passes = passes or "0" * len(sides)
    return [(None if s == "-" else s, p == "1") for s, p in zip(sides, passes, strict=True)]


@pytest.fixture
def study():
    rng = np.random.default_rng(7)
    spec = {}
    for c, cond in enumerate(CONDITIONS):
        for k in range(3):
            b2 = "".join(rng.choice(["A", "B"], size=8))
            b3 = "".join(rng.choice(["A", "B"], size=8))
            passes = "".join(rng.choice(["0", "1"], size=8))
            spec[f"{cond[:3].lower()}{c}{k}"] = (cond, [_block(b2, passes), _block(b3, passes)])
    # a pair whose pick-ups are equal by actor but not by side (sides switch between blocks)
    spec["hhi-switch"] = ("HHI", [_block("AAAB"), _block("AA")])
    return make_study(spec)


def test_division_maps_sides_to_actors_and_skips_practice(study):
    trials, blocks, sessions, _ = study
    res = division_of_labour(trials, blocks, sessions)
    row = res.values.set_index("session_id").loc["hhi-switch"]
    # block 2: p1 on A picks 3, p2 1; block 3: p2 on A picks 2 -> 3 vs 3 (by side: 5 vs 1)
    assert (row["actor_1"], row["actor_2"]) == ("hhi-switch-p1", "hhi-switch-p2")
    assert (row["n_trials"], row["n_pickups"]) == (6, 6)
    assert (row["pct_1"], row["pct_2"], row["division_of_labour"]) == (50.0, 50.0, 0.0)
    assert res.unit == "pair" and res.tukey is None
    assert res.groups["condition"].astype(str).tolist() == CONDITIONS
    assert res.groups["n"].tolist() == [4, 3, 3]
    assert "unequal group sizes (pairs per group: HHI 4, HAI-deception 3, HAI-informed 3)" in (
        res.notes
    )


def test_division_tests_are_the_stats_functions(study):
    from papa_analysis.stats import anova, bayes_anova

    trials, blocks, sessions, _ = study
    res = division_of_labour(trials, blocks, sessions)
    pd.testing.assert_frame_equal(res.anova, anova(res.values, "division_of_labour", "condition"))
    pd.testing.assert_frame_equal(
        res.bayes, bayes_anova(res.values, "division_of_labour", "condition")
    )
    assert res.anova["df_within"].iloc[0] == 7


def test_division_trials_without_pickup_and_empty_pairs():
    spec = {
        "h1": ("HHI", [_block("AB-"), _block("AB")]),
        "h2": ("HHI", [_block("AAB"), _block("A")]),
        "h3": ("HHI", [_block("---"), _block("-")]),
        "d1": ("HAI-deception", [_block("AB"), _block("BB")]),
        "d2": ("HAI-deception", [_block("A"), _block("B")]),
    }
    trials, blocks, sessions, _ = make_study(spec)
    with pytest.warns(LeftOutWarning, match="h3"):
        res = division_of_labour(trials, blocks, sessions)
    v = res.values.set_index("session_id")
    assert (v.loc["h1", "n_trials"], v.loc["h1", "n_pickups"]) == (5, 4)
    assert np.isnan(v.loc["h3", "division_of_labour"])
    assert "division of labour: 1 pair(s) left out (no value (NaN)): h3" in res.notes
    assert any("no pair in group(s) ['HAI-informed']" in n for n in res.notes)
    assert res.anova["n_groups"].iloc[0] == 2


def test_single_condition_gives_notes_not_a_crash():
    spec = {"h1": ("HHI", [_block("AB"), _block("AB")]), "h2": ("HHI", [_block("AA"), _block("B")])}
    res = division_of_labour(*make_study(spec)[:3])
    assert res.anova is None and res.bayes is None
    assert any(
        n.startswith("ANOVA not computed: anova: needs at least 2 groups") for n in res.notes
    )
    assert any(n.startswith("Bayesian ANOVA not computed") for n in res.notes)


def test_constant_groups_give_notes_not_a_crash():
    spec = {
        "h1": ("HHI", [_block("AA"), _block("AA")]),
        "h2": ("HHI", [_block("AA"), _block("AA")]),
        "d1": ("HAI-deception", [_block("AB"), _block("AB")]),
        "d2": ("HAI-deception", [_block("AB"), _block("AB")]),
    }
    res = division_of_labour(*make_study(spec)[:3])
    assert res.anova is None
    assert any("is constant" in n for n in res.notes)


def test_sessions_without_experimental_blocks_are_noted():
    trials, blocks, sessions, _ = make_study(
        {"h1": ("HHI", [_block("AB"), _block("AA")]), "h2": ("HHI", [_block("A"), _block("B")])}
    )
    sessions = pd.concat([sessions, pd.DataFrame({"session_id": ["x9"], "condition": ["HHI"]})])
    with pytest.warns(LeftOutWarning) as caught:
        res = division_of_labour(trials, blocks, sessions)
    expected = "division of labour: 1 session(s) left out (no experimental block): x9"
    assert res.notes[0] == expected
    assert [str(w.message) for w in caught] == [expected]


def test_units_without_a_value_are_named_in_the_notes_and_warned():
    values = pd.DataFrame({"session_id": ["s1", "s2", "s3"], "cond": "HHI", "y": [1, np.nan, 2]})
    with pytest.warns(LeftOutWarning, match=r"demo: 1 pair\(s\) left out \(no value \(NaN\)\): s2"):
        res = compare_groups(
            values,
            "y",
            "cond",
            unit="pair",
            measure="demo",
            unit_columns=["session_id"],
            tests=["anova"],
        )
    assert res.notes[0] == "demo: 1 pair(s) left out (no value (NaN)): s2"


def test_pass_percentages_per_actor(study):
    trials, blocks, sessions, participants = study
    res = pass_percentages(trials, blocks, sessions, participants)
    assert res.unit == "actor" and len(res.values) == 20
    # check one actor by hand from the raw rows (experimental blocks only)
    exp = trials.merge(blocks[blocks["phase"] == "experimental"], on=["session_id", "block"])
    exp["who"] = np.where(exp["pickup_side"] == "A", exp["actor_A"], exp["actor_B"])
    mine = exp[exp["who"] == "hai20-papa"]
    row = res.values.set_index("participant_id").loc["hai20-papa"]
    assert row["n_pickups"] == len(mine) and row["n_passes"] == mine["passed"].sum()
    assert row["pass_pct"] == pytest.approx(100 * mine["passed"].mean())
    assert res.tukey is not None and len(res.tukey) == 3
    sub = res.subgroups
    assert sub[["condition", "kind"]].astype(str).values.tolist() == [
        ["HHI", "human"],
        ["HAI-deception", "human"],
        ["HAI-deception", "agent"],
        ["HAI-informed", "human"],
        ["HAI-informed", "agent"],
    ]


def test_pass_percentages_unknown_passed_and_no_pickups():
    spec = {
        "h1": ("HHI", [_block("AAB", "100"), _block("AA", "00")]),
        "h2": ("HHI", [_block("AA", "11"), _block("AB", "01")]),
        "i1": ("HAI-informed", [_block("AB", "10"), _block("AB", "00")]),
        "i2": ("HAI-informed", [_block("AA", "10"), _block("AA", "10")]),
    }
    trials, blocks, sessions, participants = make_study(spec)
    trials["passed"] = trials["passed"].astype("boolean")
    trials.loc[
        (trials["session_id"] == "h1") & (trials["block"] == 2) & (trials["trial"] == 2), "passed"
    ] = pd.NA
    res = pass_percentages(trials, blocks, sessions, participants)
    v = res.values.set_index("participant_id")
    assert (v.loc["h1-p1", "n_pickups"], v.loc["h1-p1", "n_unknown"]) == (2, 1)
    assert v.loc["h1-p1", "pass_pct"] == 100.0
    # h1-p2 picked up 1 (block 2, B) + 2 (block 3, A) = 3, passed none
    assert v.loc["h1-p2", "pass_pct"] == 0.0
    assert any("1 pick-up(s) with unknown 'passed'" in n for n in res.notes)


@pytest.mark.parametrize(
    ("edit", "match"),
    [
        (lambda t, b, s, p: (t.drop(columns="pickup_side"), b, s, p), "derive the trial events"),
        (lambda t, b, s, p: (t.assign(pickup_side="C"), b, s, p), "'pickup_side' must be 'A', 'B'"),
        (lambda t, b, s, p: (t.assign(block=9), b, s, p), r"\(session_id, block\) not in blocks"),
        (lambda t, b, s, p: (t, b, s.iloc[1:], p), "not in the sessions table"),
        (lambda t, b, s, p: (t, b.assign(actor_B="x"), s, p), "exactly two actors"),
        (lambda t, b, s, p: (t.assign(passed="maybe"), b, s, p), "'passed' must be boolean"),
        (lambda t, b, s, p: (t, b, s, p.iloc[1:]), "not in the participants table"),
        (lambda t, b, s, p: (t, b.drop(columns="phase"), s, p), r"lacks column\(s\) \['phase'\]"),
        (lambda t, b, s, p: ("trials", b, s, p), "trials: expected a pandas DataFrame"),
    ],
)
def test_bad_tables(study, edit, match):
    with pytest.raises(InputError, match=match):
        pass_percentages(*edit(*study))


def test_compare_groups_checks():
    v = pd.DataFrame({"c": ["a", "b"], "y": [1.0, 2.0]})
    with pytest.raises(InputError, match=r"unknown test\(s\) \['t'\]"):
        compare_groups(v, "y", "c", unit="u", measure="m", tests=["t"])
    with pytest.raises(InputError, match=r"group\(s\) \['b'\] outside the expected"):
        compare_groups(v, "y", "c", unit="u", measure="m", levels=["a"])
    with pytest.raises(InputError, match="must be numeric"):
        compare_groups(v.assign(y=["x", "z"]), "y", "c", unit="u", measure="m")
    res = compare_groups(v, "y", "c", unit="pair", measure="m")
    assert "group(s) ['a', 'b'] have a single pair: their SD is undefined" in res.notes
    assert res.anova is None and any("single value" in n for n in res.notes)


def _emd_table():
    rng = np.random.default_rng(11)
    rows = []
    for level, groups, n in (
        ("pair", CONDITIONS, 10),
        ("individual", ["human in HHI", "human in HAI", "agent in HAI"], 20),
    ):
        for g, centre in zip(groups, (316.0, 246.0, 271.0), strict=True):
            for u in range(n):
                for block in (1, 2):
                    rows.append((level, g, f"{level}-{g}-{u}", block, rng.normal(centre, 20)))
    return pd.DataFrame(rows, columns=["level", "group", "unit", "block", "emd"])


def test_emd_comparisons_aggregate_per_unit_then_test():
    table = _emd_table()
    out = emd_comparisons(table)
    assert list(out) == ["pair", "individual"]
    pair = out["pair"]
    assert len(pair.values) == 30 and (pair.values["n_values"] == 2).all()
    assert (pair.anova["df_between"].iloc[0], pair.anova["df_within"].iloc[0]) == (2, 27)
    assert out["individual"].anova["df_within"].iloc[0] == 57
    first = table[table["unit"] == "pair-HHI-0"]["emd"].mean()
    assert pair.values.set_index("unit").loc["pair-HHI-0", "emd"] == pytest.approx(first)
    assert len(pair.tukey) == 3 and pair.bayes is None


def test_emd_comparisons_take_the_heatmap_helpers_columns():
    # papa_analysis.heatmaps.pairwise.mean_emd_per_unit names its group column condition
    table = _emd_table().query("level == 'pair'").drop(columns="level")
    table = table.rename(columns={"group": "condition"})
    out = emd_comparisons(table)
    assert list(out) == ["emd"] and out["emd"].between == "condition"


def test_emd_comparisons_missing_values_and_errors():
    table = _emd_table().query("level == 'pair'")
    table.loc[table["unit"] == "pair-HHI-3", "emd"] = np.nan
    with pytest.warns(LeftOutWarning, match="pair-HHI-3"):
        res = emd_comparisons(table)["pair"]
    assert "EMD: 1 pair unit(s) left out (no value (NaN)): pair-HHI-3" in res.notes
    clash = table.copy()
    clash.loc[clash.index[0], "group"] = "HAI-informed"
    with pytest.raises(InputError, match="appear in more than one group"):
        emd_comparisons(clash)
    with pytest.raises(InputError, match="no group column"):
        emd_comparisons(table.drop(columns="group"))


def test_questionnaire_counts_reproduce_table2_layout():
    # Paper Table 2 (deception condition, 10 participants): Yes / Maybe / No counts
    table2 = {"Q1": (1, 3, 6), "Q2": (10, 0, 0), "Q3": (10, 0, 0), "Q4": (0, 0, 10)}
    rows = []
    for q, counts in table2.items():
        answers = [a for a, c in zip(("Yes", "Maybe", "No"), counts, strict=True) for _ in range(c)]
        rows += [(f"s{i}", f"p{i}", q, a) for i, a in enumerate(answers)]
    quest = pd.DataFrame(rows, columns=["session_id", "participant_id", "question", "answer"])
    out = questionnaire_counts(quest)
    wide = out.pivot(index="question", columns="answer", values="count")
    assert [tuple(wide.loc[q, ["Yes", "Maybe", "No"]]) for q in table2] == list(table2.values())
    assert (out["n_respondents"] == 10).all()
    assert out["answer"].tolist()[:3] == ["Yes", "Maybe", "No"]


def test_questionnaire_errors():
    with pytest.raises(InputError, match="has no exit questionnaire"):
        questionnaire_counts(None)
    q = pd.DataFrame(
        {
            "session_id": ["s", "s"],
            "participant_id": ["p", "p"],
            "question": ["Q", "Q"],
            "answer": ["Yes", "No"],
        }
    )
    with pytest.raises(InputError, match="answer a question twice"):
        questionnaire_counts(q)
    with pytest.raises(InputError, match="'answer' is missing"):
        questionnaire_counts(q.iloc[:1].assign(answer=None))


def test_other_answers_are_kept():
    q = pd.DataFrame(
        {"participant_id": ["p", "r"], "question": ["Q", "Q"], "answer": ["Yes", "Not sure"]}
    )
    assert questionnaire_counts(q)["answer"].tolist() == ["Yes", "Maybe", "No", "Not sure"]


def test_measures_run_on_a_simulated_study():
    from papa_analysis.simulate.protocol import Protocol
    from papa_analysis.simulate.study import StudyConfig, simulate_study

    cfg = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=12, practice=True))
    ds = simulate_study(random_state=5, config=cfg, jobs=1)
    div = division_of_labour(ds.trials, ds.blocks, ds.sessions)
    assert len(div.values) == 30 and div.groups["condition"].astype(str).tolist() == CONDITIONS
    assert div.anova is not None and div.bayes is not None
    passes = pass_percentages(ds.trials, ds.blocks, ds.sessions, ds.participants)
    assert len(passes.values) == 60
    assert set(passes.values["kind"]) == {"human", "agent"}
    assert passes.anova is not None and passes.tukey is not None


def test_sessions_of_another_condition_are_kept_but_left_out_of_the_comparison():
    trials, blocks, sessions, _ = make_study(
        {
            "h1": ("HHI", [_block("AB"), _block("AA")]),
            "h2": ("HHI", [_block("A"), _block("B")]),
            "s1": ("solo-reach", [_block("AB"), _block("B")]),
        }
    )
    expected = (
        "division of labour: 1 session(s) left out (condition 'solo-reach' is not one of the "
        "study's HHI, HAI-deception, HAI-informed): s1"
    )
    with pytest.warns(LeftOutWarning) as caught:
        res = division_of_labour(trials, blocks, sessions)
    assert expected in res.notes and expected in [str(w.message) for w in caught]
    assert set(res.values["session_id"]) == {"h1", "h2"}
