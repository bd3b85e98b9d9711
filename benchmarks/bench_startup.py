"""Start-up time of the ``papa`` command, as a user meets it: each command in a fresh process.

Prints the median wall time of several runs of each command beside the baseline measured in
the same run, ``python -c pass`` (the interpreter's own start-up), and the target of issue 17:

- ``papa --version``, ``papa --help`` and ``python -c "import papa_analysis"``: <= 0.3 s;
- ``papa validate tests/data/example-dataset``: <= 1.5 s;
- ``papa simulate`` of the default study (30 sessions, ``--jobs 2``): <= 8 s, start-up, the
  worker processes and saving included. Numba's cache is warmed first (one small
  simulation), as it is from a user's second run on.

Run: ``.venv/bin/python benchmarks/bench_startup.py [--runs 7] [--simulate-runs 3]``
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PAPA = str(Path(sys.executable).with_name("papa"))


def wall(command: list[str], runs: int) -> float:
    """Median wall time (s) of ``runs`` fresh-process runs of ``command``."""
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        subprocess.run(command, cwd=ROOT, check=True, stdout=subprocess.DEVNULL)
        times.append(time.perf_counter() - start)
    return statistics.median(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="runs per short command")
    parser.add_argument("--simulate-runs", type=int, default=3, help="runs of papa simulate")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "study")
        simulate = [PAPA, "simulate", "--out", out, "--seed", "2019", "--jobs", "2"]
        subprocess.run(  # warm numba's cache
            [*simulate, "--hhi", "1", "--hai-deception", "1", "--hai-informed", "0"],
            cwd=ROOT,
            check=True,
            stdout=subprocess.DEVNULL,
        )
        cases = [
            ("python -c pass", [sys.executable, "-c", "pass"], args.runs, None),
            ("papa --version", [PAPA, "--version"], args.runs, 0.3),
            ("papa --help", [PAPA, "--help"], args.runs, 0.3),
            (
                "import papa_analysis",
                [sys.executable, "-c", "import papa_analysis"],
                args.runs,
                0.3,
            ),
            (
                "papa validate tests/data/example-dataset",
                [PAPA, "validate", "tests/data/example-dataset"],
                args.runs,
                1.5,
            ),
            (
                "papa simulate (default study, --jobs 2)",
                [*simulate, "--overwrite"],
                args.simulate_runs,
                8.0,
            ),
        ]
        baseline = None
        print(f"{'command':44s} {'median wall':>11s} {'vs python':>10s} {'target':>8s}")
        for label, command, runs, target in cases:
            seconds = wall(command, runs)
            baseline = baseline or seconds
            goal = f"<= {target:g} s" if target is not None else "baseline"
            print(f"{label:44s} {seconds:9.3f} s {seconds / baseline:9.1f}x {goal:>8s}")


if __name__ == "__main__":
    main()
