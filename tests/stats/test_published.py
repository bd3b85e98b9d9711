"""The check of the published statistics: the paper's numbers against each other."""

from __future__ import annotations

import copy

import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.stats import check_published, format_check, load_published
from papa_analysis.stats.published import CHECK_COLUMNS


@pytest.fixture(scope="module")
def table() -> pd.DataFrame:
    return check_published()


def row(table, test, quantity, basis_contains=""):
    hit = table[
        (table["test"] == test)
        & (table["quantity"] == quantity)
        & table["basis"].str.contains(basis_contains, regex=False)
    ]
    assert len(hit) == 1, (test, quantity, basis_contains, hit)
    return hit.iloc[0]


def test_data_file_is_cited_and_complete():
    data = load_published()
    assert data["source"]["title"].startswith("A Hierarchical Behavioral Dynamic Approach")
    ids = [t["id"] for t in data["tests"]]
    assert ids == [
        "division_of_labour",
        "pass_percentages",
        "emd_pairs",
        "emd_individuals",
        "exit_questionnaire",
    ]
    for test in data["tests"]:
        assert test["where"]
        for g in test.get("groups", []) + test.get("subgroups", []):
            assert isinstance(g["mean"], str) and isinstance(g["n"], int), g


def test_table_layout(table):
    assert list(table.columns) == list(CHECK_COLUMNS)
    assert table["agrees"].dtype == bool
    assert (table.loc[~table["agrees"], "note"] != "").all()


def test_table1_reproduces(table):
    # Paper Table 1 and Section 4.2.1: F(2, 27) = 0.43, p = .65, BF10 0.281, P(M|data)
    # 0.781 / 0.219, BF_M 3.565 / 0.281, error % 0.010 -- all agree within rounding
    t = table[table["test"] == "division_of_labour"]
    assert t["agrees"].all()
    assert round(row(table, "division_of_labour", "F(2, 27)")["recomputed"], 3) == 0.427
    post = row(table, "division_of_labour", "P(M|data), HHI/HAI model")
    assert round(post["recomputed"], 3) == 0.219
    err = row(table, "division_of_labour", "error %, HHI/HAI model")
    assert round(err["recomputed"], 3) == 0.010


def test_pass_percentages_pooled_groups_and_swapped_p(table):
    # Section 4.2.1: agent 28.0 / participant 26.6 pool to 27.3 (SD 6.7); F(2, 57) = 3.157
    assert row(table, "pass_percentages", "M of HAI-deception")["agrees"]
    assert row(table, "pass_percentages", "SD of HAI-informed")["agrees"]
    assert row(table, "pass_percentages", "F(2, 57)")["agrees"]
    assert row(table, "pass_percentages", "Tukey p, HAI-informed vs HHI")["agrees"]
    # printed 0.204 (HHI vs deception) and 0.755 (informed vs deception) are swapped
    a = row(table, "pass_percentages", "Tukey p, HHI vs HAI-deception")
    b = row(table, "pass_percentages", "Tukey p, HAI-informed vs HAI-deception")
    assert not a["agrees"] and not b["agrees"]
    assert round(a["recomputed"], 3) == 0.755 and round(b["recomputed"], 3) == 0.204
    assert "look swapped" in a["note"] and "look swapped" in b["note"]


def test_emd_pairs_hhi_sd_is_the_inconsistent_number(table):
    # Section 4.2.2: HHI SD 27.03 with SE 15.41 and N 10: 27.03 / sqrt(10) = 8.55
    se = row(table, "emd_pairs", "SE of HHI")
    assert not se["agrees"] and round(se["recomputed"], 2) == 8.55
    assert "implies SD = SE x sqrt(N) = 48.73" in se["note"]
    assert row(table, "emd_pairs", "SE of HAI-informed")["agrees"]
    printed = row(table, "emd_pairs", "F(2, 27)", "printed M, SD, N")
    from_se = row(table, "emd_pairs", "F(2, 27)", "SD = SE x sqrt(N) for HHI")
    assert not printed["agrees"] and round(printed["recomputed"], 2) == 22.96
    assert from_se["agrees"] and round(from_se["recomputed"], 2) == 11.52
    assert "the printed SD of HHI is the inconsistent number" in printed["note"]
    for pair in ("HHI vs HAI-deception", "HHI vs HAI-informed", "HAI-deception vs HAI-informed"):
        assert row(table, "emd_pairs", f"Tukey p, {pair}", "SD = SE")["agrees"]


def test_emd_individuals(table):
    assert row(table, "emd_individuals", "F(2, 57)")["agrees"]
    assert row(table, "emd_individuals", "Tukey p, HHI humans vs PAPA instances")["agrees"]
    bad = row(table, "emd_individuals", "Tukey p, HHI humans vs HAI humans")
    assert not bad["agrees"] and "0.014 is printed for HHI vs HAI-informed" in bad["note"]
    bonf = row(table, "emd_individuals", "Tukey p, HAI humans vs PAPA instances")
    assert not bonf["agrees"] and "Bonferroni-corrected t test" in bonf["note"]
    assert "p = 0.5346" in bonf["note"]


def test_every_disagreement_is_explained_in_the_report(table):
    text = format_check(table)
    bad = table[~table["agrees"]]
    assert f"Disagreements: {len(bad)} of {len(table)} checks" in text
    for note in bad["note"]:
        assert note in text
    assert "passed more in the HAI-deception condition" in text


def test_a_consistent_invented_paper_has_no_disagreement():
    data = copy.deepcopy(load_published())
    test = next(t for t in data["tests"] if t["id"] == "emd_pairs")
    test["groups"][0]["sd"] = "48.73"
    data["tests"] = [test]
    out = check_published(data)
    assert out["agrees"].all()


def test_malformed_results():
    data = copy.deepcopy(load_published())
    test = next(t for t in data["tests"] if t["id"] == "pass_percentages")
    test["tukey"][0]["a"] = "nobody"
    with pytest.raises(InputError, match="names an unknown group"):
        check_published({"tests": [test]})
    test = next(t for t in data["tests"] if t["id"] == "emd_pairs")
    test["groups"][0]["mean"] = "about 300"
    with pytest.raises(InputError, match="cannot read 'about 300'"):
        check_published({"tests": [test]})
