"""Stage timings of the report on the default simulated study (targets: under 60 s cached,
under 3 minutes with the simulation).

Baseline, measured in the same run: loading and validating the dataset alone, the floor
under any report. Run: ``.venv/bin/python benchmarks/bench_report.py [--data DIR]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from papa_analysis.io import load_dataset
from papa_analysis.report.study import ensure_default_study, report_dataset


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--data", default="reports/default-study/data")
    parser.add_argument("--seed", type=int, default=2019)
    args = parser.parse_args()
    start = time.perf_counter()
    simulated = ensure_default_study(args.data, random_state=args.seed)
    t_sim = time.perf_counter() - start
    start = time.perf_counter()
    load_dataset(args.data)
    t_load = time.perf_counter() - start
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        result = report_dataset(args.data, Path(out), random_state=args.seed, progress=False)
        t_report = time.perf_counter() - start
    print(f"simulate default study: {t_sim:6.1f} s ({'simulated' if simulated else 'cached'})")
    for row in result.timings.itertuples():
        print(f"  stage {row.stage:<18}{row.seconds:6.1f} s")
    print(f"report (load + every stage + writing): {t_report:6.1f} s; target < 60 s cached")
    print(f"baseline, load + validate only:        {t_load:6.1f} s")


if __name__ == "__main__":
    main()
