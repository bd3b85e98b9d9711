"""describe_groups: M, SD, SE, N per group."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.stats import describe_groups


def test_describe_as_the_paper_reports():
    d = pd.DataFrame({"c": ["x"] * 4 + ["y"] * 3, "v": [1.0, 2.0, 3.0, 4.0, 5.0, 5.0, 8.0]})
    out = describe_groups(d, "v", "c")
    assert list(out.columns) == ["c", "n", "mean", "sd", "se"]
    x = out.iloc[0]
    assert (x["n"], x["mean"]) == (4, 2.5)
    assert x["sd"] == pytest.approx(np.std([1, 2, 3, 4], ddof=1))
    assert x["se"] == pytest.approx(x["sd"] / 2)


def test_describe_reports_empty_categories_and_groups_of_one():
    d = pd.DataFrame(
        {"c": pd.Categorical(["b", "b", "a"], categories=["a", "b", "z"]), "v": [1.0, 3.0, 2.0]}
    )
    out = describe_groups(d, "v", "c")
    assert out["c"].astype(str).tolist() == ["a", "b", "z"]
    assert out["n"].tolist() == [1, 2, 0]
    assert np.isnan(out["sd"].iloc[0]) and np.isnan(out["mean"].iloc[2])


def test_describe_two_factors():
    d = pd.DataFrame({"c": list("aabb"), "k": list("xyxx"), "v": [1.0, 2.0, 3.0, 5.0]})
    out = describe_groups(d, "v", ["c", "k"])
    assert out[["c", "k", "n"]].astype(str).values.tolist() == [
        ["a", "x", "1"],
        ["a", "y", "1"],
        ["b", "x", "2"],
    ]


def test_describe_bad_inputs():
    with pytest.raises(InputError, match="missing or infinite values"):
        describe_groups(pd.DataFrame({"c": ["a"], "v": [np.nan]}), "v", "c")
    with pytest.raises(InputError, match="missing group labels"):
        describe_groups(pd.DataFrame({"c": [None, "a"], "v": [1.0, 2.0]}), "v", "c")
    with pytest.raises(InputError, match="names no column"):
        describe_groups(pd.DataFrame({"v": [1.0]}), "v", [])
