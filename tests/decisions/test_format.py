"""Weka's number formats in a printed tree."""

from __future__ import annotations

import pandas as pd
import pytest

from papa_analysis.decisions._format import java_double_str, weka_round2, weka_threshold
from tests.decisions.goldens import DATA

# Java 17 Double.toString and Weka 3.6.14 weka.core.Utils (oracle/number_formats.jsh).
FORMATS = pd.read_csv(DATA / "number_formats.csv", dtype=str).to_dict("records")


@pytest.mark.parametrize("row", FORMATS, ids=[r["value"] for r in FORMATS])
def test_formats_match_java_and_weka(row):
    value = float(row["value"])
    assert java_double_str(value) == row["java_tostring"]
    assert weka_threshold(value) == row["double_to_string_6"]
    assert weka_round2(value) == row["round_double_2"]


def test_special_values():
    assert java_double_str(float("nan")) == "NaN"
    assert java_double_str(float("-inf")) == "-Infinity"
    assert weka_threshold(1e300) == "1.0E300"  # beyond a Java long: plain toString
