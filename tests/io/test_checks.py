"""Text columns to numbers (``io.checks.coerce_table``): Arrow's fast parse of plain number
text and ``pandas.to_numeric``'s judgement of every value give the same table and problems."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.io.checks import coerce_table
from papa_analysis.schema import table_schema

SCHEMA = table_schema("participants")


def _table(heights: list[str], dtype: str) -> pd.DataFrame:
    n = len(heights)
    return pd.DataFrame(
        {
            "participant_id": [f"p{i}" for i in range(n)],
            "height_m": pd.Series(heights, dtype=dtype),
        }
    )


@pytest.mark.parametrize(
    ("heights", "expected", "problem"),
    [
        # plain number text: parsed by Arrow
        (["1.62", "1.8", "", "1.75e0"], [1.62, 1.8, np.nan, 1.75], None),
        # padded: refused by Arrow, read by pandas.to_numeric after stripping
        ([" 1.62", "1.8 ", "", "1.7"], [1.62, 1.8, np.nan, 1.7], None),
        # the schema's missing values ("", "NA", "NaN", "nan") are missing; Arrow also
        # reads "NAN" as not-a-number, but it is no missing value: reported
        (["1.62", "NaN", "NA", "1.7"], [1.62, np.nan, np.nan, 1.7], None),
        (["1.62", "NAN", "1.7", "1.7"], [1.62, np.nan, 1.7, 1.7], "row 2: value 'NAN'"),
        (["1,62", "1.8", "1.7", "1.7"], [np.nan, 1.8, 1.7, 1.7], "decimal commas"),
    ],
)
@pytest.mark.parametrize("dtype", ["str", "object"])
def test_text_to_numbers(heights, expected, problem, dtype):
    # "str" is how a CSV file is read: Arrow strings, the fast parse's input
    arrow = isinstance(_table(heights, dtype)["height_m"].array, pd.arrays.ArrowStringArray)
    assert arrow == (dtype == "str")
    typed, problems = coerce_table(_table(heights, dtype), SCHEMA, "participants.csv")
    np.testing.assert_array_equal(typed["height_m"].to_numpy(), expected)
    assert typed["height_m"].dtype == "float64"
    found = [str(p) for p in problems if p.column == "height_m"]
    if problem is None:
        assert found == []
    else:
        assert len(found) == 1 and problem in found[0] and "expected a number" in found[0]


def test_infinity_is_read_then_refused_as_not_finite():
    typed, problems = coerce_table(_table(["1.6", "inf", "1.7"], "str"), SCHEMA, "p.csv")
    assert np.isinf(typed["height_m"].iloc[1])
    assert any("expected a finite number" in p.message for p in problems)
