"""Write the CSV datasets the J48 goldens are computed on (run by make_goldens.sh).

* Weka's example ARFF files (Debian package ``weka``, /usr/share/doc/weka/examples) are
  converted to CSV; the declared value order of every nominal attribute is saved beside
  them as ``<name>.levels.json`` so that a test can rebuild the ARFF header.
* Generated datasets (fixed seeds) cover missing values, categorical columns, ties and
  near-equal values.

Usage: python make_datasets.py OUT_DIR
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.io import arff

EXAMPLES = Path("/usr/share/doc/weka/examples")
ARFF_DATASETS = [
    "iris",
    "weather.nominal",
    "weather.numeric",
    "diabetes",
    "credit-g",
    "breast-cancer",
    "labor",
    "vote",
    "glass",
    "ionosphere",
    "segment-challenge",
    "contact-lenses",
]


def convert_arff(name: str, out: Path) -> None:
    data, meta = arff.loadarff(EXAMPLES / f"{name}.arff")
    frame = pd.DataFrame(data)
    levels = {}
    for column in meta.names():
        kind, values = meta[column]
        if kind == "nominal":
            decoded = frame[column].str.decode("utf-8")
            frame[column] = decoded.where(decoded != "?", None)
            levels[column] = list(values)
    frame.to_csv(out / f"{name}.csv", index=False)
    (out / f"{name}.levels.json").write_text(json.dumps(levels, indent=1) + "\n")


def _with_missing(frame: pd.DataFrame, rng: np.random.Generator, rate: float) -> pd.DataFrame:
    frame = frame.astype(object)
    for column in frame.columns:
        if column != "class":
            frame.loc[rng.random(len(frame)) < rate, column] = None
    return frame


def gen_missing(rng: np.random.Generator) -> pd.DataFrame:
    n = 500
    x1 = rng.normal(size=n).round(3)
    x2 = rng.uniform(0, 10, size=n).round(2)
    c1 = rng.choice(["a", "b", "c", "d"], size=n)
    c2 = rng.choice(["p", "q"], size=n)
    score = x1 + 0.3 * x2 + np.where(c1 == "a", 1.5, 0.0) - np.where(c2 == "q", 1.0, 0.0)
    score += rng.normal(scale=0.8, size=n)
    label = np.select([score < 0.5, score < 2.5], ["lo", "mid"], "hi")
    frame = pd.DataFrame({"x1": x1, "x2": x2, "c1": c1, "c2": c2, "class": label})
    return _with_missing(frame, rng, 0.15)


def gen_ties(rng: np.random.Generator) -> pd.DataFrame:
    n = 300
    a = rng.integers(0, 6, size=n)
    b = rng.integers(0, 4, size=n)
    c = rng.normal(size=n).round(1)
    flip = rng.random(n) < 0.2
    label = np.where(((a >= 3) & (b != 1)) ^ flip, "yes", "no")
    frame = pd.DataFrame({"a": a, "b": b, "c": c, "class": label})
    return pd.concat([frame, frame.iloc[:60]], ignore_index=True)


def gen_categorical(rng: np.random.Generator) -> pd.DataFrame:
    n = 600
    colour = rng.choice(["red", "green", "blue"], size=n)
    shape = rng.choice([f"s{i:02d}" for i in range(12)], size=n)
    size = rng.choice(["S", "M", "L", "XL"], size=n, p=[0.4, 0.3, 0.2, 0.1])
    flag = rng.choice(["True", "False"], size=n)
    weight = rng.gamma(2.0, 3.0, size=n).round(2)
    label = np.where(colour == "red", "k1", np.where(size == "S", "k2", "k3"))
    label = np.where((weight > 9) & (flag == "True"), "k4", label)
    noise = rng.random(n) < 0.15
    label[noise] = rng.choice(["k1", "k2", "k3", "k4"], size=noise.sum())
    return pd.DataFrame(
        {
            "colour": colour,
            "shape": shape,
            "size": size,
            "flag": flag,
            "weight": weight,
            "class": label,
        }
    )


def gen_precision(rng: np.random.Generator) -> pd.DataFrame:
    n = 400
    small = rng.uniform(0, 1e-3, size=n)
    large = rng.uniform(-2e5, 2e5, size=n)
    close = 1.0 + 3e-6 * rng.integers(0, 40, size=n)
    signed = rng.normal(size=n)
    label = np.where((small > 4e-4) & (large < 5e4), "p", "n")
    label = np.where(close > 1.00006, np.where(signed > 0, "p", "n"), label)
    return pd.DataFrame(
        {"small": small, "large": large, "close": close, "signed": signed, "class": label}
    )


def gen_decisions(rng: np.random.Generator) -> pd.DataFrame:
    """3,000 decisions from distances and body sizes, as in the study's analyses."""
    n = 3000
    d_self = rng.uniform(0.05, 0.9, size=n)
    d_other = rng.uniform(0.05, 0.9, size=n)
    h_self = rng.normal(1.72, 0.08, size=n)
    h_other = rng.normal(1.72, 0.08, size=n)
    arm_self = 0.36 * h_self + rng.normal(0, 0.01, size=n)
    disc = rng.choice(["near", "middle", "far"], size=n)
    target = rng.choice(["left", "right"], size=n)
    rest = rng.uniform(0.2, 0.7, size=n)
    alpha = 2.8 * (d_self / arm_self - d_other / (0.36 * h_other)) + rng.normal(0, 0.5, size=n)
    label = np.where(alpha < 0, "pickup", "wait")
    frame = pd.DataFrame(
        {
            "d_self": d_self.round(4),
            "d_other": d_other.round(4),
            "h_self": h_self.round(3),
            "h_other": h_other.round(3),
            "arm_self": arm_self.round(3),
            "disc": disc,
            "target": target,
            "rest": rest.round(4),
            "class": label,
        }
    )
    return _with_missing(frame, rng, 0.01)


def gen_small_leaf(rng: np.random.Generator) -> pd.DataFrame:
    """A pure block of 30 rows at the top: J48 -M 80 still cuts it off (minSplit = 25)."""
    x = rng.permutation(2000).astype(float)
    return pd.DataFrame({"x": x, "class": np.where(x < 1970, "a", "b")})


GENERATED = {
    "gen_missing": gen_missing,
    "gen_ties": gen_ties,
    "gen_categorical": gen_categorical,
    "gen_precision": gen_precision,
    "gen_decisions": gen_decisions,
    "gen_small_leaf": gen_small_leaf,
}


def main(out: Path) -> None:
    out.mkdir(parents=True, exist_ok=True)
    for name in ARFF_DATASETS:
        convert_arff(name, out)
    for seed, (name, make) in enumerate(GENERATED.items(), start=1):
        make(np.random.default_rng(seed)).to_csv(out / f"{name}.csv", index=False)


if __name__ == "__main__":
    main(Path(sys.argv[1]))
