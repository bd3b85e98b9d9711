"""Group summaries and combine_groups."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.stats import GroupSummary, combine_groups, describe_groups


def test_summary_from_data_and_table_agree():
    d = pd.DataFrame({"c": list("aabbb"), "v": [1.0, 2.0, 4.0, 5.0, 9.0]})
    raw = GroupSummary.from_data(d, "v", "c")
    table = GroupSummary.from_table(describe_groups(d, "v", "c"), "c")
    assert raw.labels == table.labels == ("a", "b")
    assert raw.ss_within == pytest.approx(table.ss_within)
    assert raw.ss_between == pytest.approx(((1.5 - 4.2) ** 2) * 2 + ((6 - 4.2) ** 2) * 3)


def test_combine_groups_equals_merging_raw_data():
    rng = np.random.default_rng(3)
    a, b = rng.normal(0, 1, 7), rng.normal(2, 3, 5)
    parts = pd.DataFrame(
        {
            "group": ["a", "b"],
            "n": [7, 5],
            "mean": [a.mean(), b.mean()],
            "sd": [a.std(ddof=1), b.std(ddof=1)],
        }
    )
    out = combine_groups(parts, name="ab").iloc[0]
    merged = np.r_[a, b]
    assert out["group"] == "ab" and out["n"] == 12
    assert out["mean"] == pytest.approx(merged.mean())
    assert out["sd"] == pytest.approx(merged.std(ddof=1))


def test_combine_paper_hai_deception():
    # Section 4.2.1: agents 28.0 (SD 3.2, n 10) and participants 26.6 (SD 9.2, n 10)
    # pooled to M 27.3, SD 6.7, N 20 (Tukey sentence)
    parts = pd.DataFrame(
        {"group": ["agent", "human"], "n": [10, 10], "mean": [28.0, 26.6], "sd": [3.2, 9.2]}
    )
    out = combine_groups(parts).iloc[0]
    assert (out["n"], round(out["mean"], 1), round(out["sd"], 1)) == (20, 27.3, 6.7)


def test_combine_single_value():
    with pytest.raises(InputError, match="single value"):
        combine_groups(pd.DataFrame({"group": ["a"], "n": [1], "mean": [1.0], "sd": [np.nan]}))
