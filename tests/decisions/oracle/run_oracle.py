"""Run the Weka J48 oracle on every golden case and save its output (run by make_goldens.sh).

Each case is a dataset (CSV written by make_datasets.py; the class is its last column), J48's
``-M`` and ``-C``, and the value order:

* ``sorted``: the oracle reads the CSV with ``--value-order sorted`` (nominal values and
  classes sorted, numerically when all are numbers), which is what C45Classifier does with
  object columns; nominal ARFF attributes whose values look like numbers are forced nominal.
* ``arff``: the oracle reads Weka's original ARFF file, with the header's value order; the
  test rebuilds that order with categorical dtypes from ``<name>.levels.json``.

Writes ``goldens/<case>.txt`` (Weka's output without its timing lines, then the oracle's
key=value block) and ``goldens/index.csv`` listing the cases.

Usage: python run_oracle.py DATA_DIR [J48_ORACLE]
"""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from pathlib import Path

from make_datasets import ARFF_DATASETS, EXAMPLES  # the sibling script (same folder)

GENERATED = ["gen_missing", "gen_ties", "gen_categorical", "gen_precision", "gen_decisions"]
ARFF_ORDER = ["weather.nominal", "credit-g", "breast-cancer", "vote", "labor", "contact-lenses"]
EXTRA = [
    ("diabetes", 2, 0.1, "sorted"),
    ("credit-g", 2, 0.5, "sorted"),
    ("credit-g", 5, 0.1, "arff"),
    ("gen_missing", 5, 0.1, "sorted"),
    ("gen_decisions", 25, 0.25, "sorted"),
    ("gen_decisions", 80, 0.25, "sorted"),
    ("gen_small_leaf", 80, 0.25, "sorted"),
]


def cases() -> list[tuple[str, int, float, str]]:
    out = []
    for name in ARFF_DATASETS + GENERATED:
        out += [(name, 2, 0.25, "sorted"), (name, 50, 0.25, "sorted")]
    for name in ARFF_ORDER:
        out += [(name, 2, 0.25, "arff"), (name, 50, 0.25, "arff")]
    return out + EXTRA


def numeric_looking_nominals(data: Path, name: str) -> list[str]:
    levels_file = data / f"{name}.levels.json"
    if not levels_file.exists():
        return []
    levels = json.loads(levels_file.read_text())

    def is_number(text: str) -> bool:
        try:
            float(text)
        except ValueError:
            return False
        return True

    return [column for column, values in levels.items() if all(map(is_number, values))]


def main(data: Path, oracle: str) -> None:
    goldens = data / "goldens"
    goldens.mkdir(exist_ok=True)
    index = []
    for name, minobj, conf, order in cases():
        csv_path = data / f"{name}.csv"
        with csv_path.open() as fh:
            class_column = next(csv.reader(fh))[-1]
        source = EXAMPLES / f"{name}.arff" if order == "arff" else csv_path
        cmd = [oracle, str(source), "--class", class_column, "--minobj", str(minobj)]
        cmd += ["--conf", str(conf)]
        nominal = numeric_looking_nominals(data, name)
        if order == "sorted":
            cmd += ["--value-order", "sorted"]
            if nominal:
                cmd += ["--nominal", ",".join(nominal)]
        output = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        kept = [line for line in output.splitlines() if not line.startswith("Time taken")]
        case = f"{name}__M{minobj}__C{conf}__{order}"
        (goldens / f"{case}.txt").write_text("\n".join(kept) + "\n")
        index.append([case, name, class_column, minobj, conf, order, ";".join(nominal)])
        print(case, file=sys.stderr)
    with (goldens / "index.csv").open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(["case", "dataset", "class", "minobj", "conf", "order", "nominal"])
        writer.writerows(index)


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2] if len(sys.argv) > 2 else "/work/shared/oracles/j48")
