"""Reference values of tests/stats: R oracle outputs committed under ``oracle/``."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

ORACLE = Path(__file__).parent / "oracle"


def read_oracle(name: str) -> dict[str, float]:
    """The ``key=value`` lines of ``oracle/<name>.out.txt`` (see oracle/make_goldens.sh)."""
    values: dict[str, float] = {}
    for line in (ORACLE / f"{name}.out.txt").read_text().splitlines():
        key, sep, value = line.partition("=")
        if not sep or " " in key:
            continue
        try:
            values[key] = float(value)
        except ValueError:
            continue
    return values


def read_groups(name: str) -> pd.DataFrame:
    """``oracle/<name>.csv``: columns group (text) and value."""
    return pd.read_csv(ORACLE / f"{name}.csv", dtype={"group": str})


@pytest.fixture
def plantgrowth() -> pd.DataFrame:
    """R's PlantGrowth data set (weight ~ group), as written by make_goldens.sh."""
    return read_groups("plantgrowth")
