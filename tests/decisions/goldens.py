"""Read the committed J48 goldens and their datasets the way the oracle typed them."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

DATA = Path(__file__).parent / "data"
GOLDENS = DATA / "goldens"
MISSING = {"", "?", "na", "nan"}  # the oracle's missing-value spellings (case-insensitive)


@dataclass(frozen=True)
class Golden:
    """One oracle run: the case, its data and what Weka printed."""

    case: str
    dataset: str
    class_column: str
    minobj: int
    conf: float
    order: str
    nominal: tuple[str, ...]
    tree: str
    values: dict[str, str]


def cases() -> list[str]:
    return pd.read_csv(GOLDENS / "index.csv")["case"].tolist()


def read_golden(case: str) -> Golden:
    row = pd.read_csv(GOLDENS / "index.csv", keep_default_na=False).set_index("case").loc[case]
    text = (GOLDENS / f"{case}.txt").read_text()
    tree = re.search(r"J48 pruned tree\n-+\n\n?(.*?)\n\nNumber of Leaves", text, re.S).group(1)
    block = text.split("# j48 oracle: machine-readable summary\n")[1]
    values = dict(line.split("=", 1) for line in block.strip().splitlines())
    nominal = tuple(c for c in row["nominal"].split(";") if c)
    return Golden(
        case,
        row["dataset"],
        row["class"],
        int(row["minobj"]),
        float(row["conf"]),
        row["order"],
        nominal,
        tree,
        values,
    )


def _is_number(text: str) -> bool:
    try:
        value = float(text)
    except ValueError:
        return False
    return np.isfinite(value)


def load(golden: Golden) -> tuple[pd.DataFrame, pd.Series]:
    """The dataset typed as the oracle's CSV reader types it, value order as in the run."""
    raw = pd.read_csv(DATA / f"{golden.dataset}.csv", dtype=str, keep_default_na=False)
    levels_file = DATA / f"{golden.dataset}.levels.json"
    levels = json.loads(levels_file.read_text()) if levels_file.exists() else {}
    columns = {}
    for name in raw.columns:
        cells = raw[name].str.strip()
        missing = cells.str.lower().isin(MISSING)
        present = cells[~missing]
        nominal = name == golden.class_column or name in golden.nominal
        if not nominal and present.map(_is_number).all():
            columns[name] = np.array(
                [np.nan if m else float(v) for v, m in zip(cells, missing, strict=True)]
            )
            continue
        values = cells.where(~missing, None)
        if golden.order == "arff":
            categories = levels[name]
        elif present.map(_is_number).all():
            categories = sorted(set(present), key=float)
        else:
            columns[name] = values.astype(object)
            continue
        columns[name] = pd.Categorical(values, categories=categories)
    frame = pd.DataFrame(columns)
    y = frame.pop(golden.class_column)
    if not isinstance(y.dtype, pd.CategoricalDtype):
        y = y.astype(object)
    return frame, y
