"""Start-up time of the ``papa`` command, as a user meets it: each command in a fresh process.

Prints the median wall and CPU time of several runs of each command beside the baseline
measured in the same run, ``python -c pass`` (the interpreter's own start-up), and the wall
time targets of issue 17 (for an idle 2-core machine):

- ``papa --version``, ``papa --help`` and ``python -c "import papa_analysis"``: <= 0.3 s;
- ``papa validate tests/data/example-dataset``: <= 1.5 s;
- ``papa simulate`` of the default study (30 sessions, ``--jobs 2``): <= 8 s, start-up, the
  worker processes and saving included. Numba's cache is warmed first (one small
  simulation), as it is from a user's second run on.

Run: ``.venv/bin/python benchmarks/bench_startup.py [--runs 7] [--simulate-runs 3]``
"""

from __future__ import annotations

import argparse
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
PAPA = str(Path(sys.executable).with_name("papa"))


def timed(command: list[str], runs: int) -> tuple[float, float]:
    """Median wall and CPU time (s) of ``runs`` fresh-process runs of ``command``.

    CPU time is user + system of the process and its workers: on a busy machine it stays
    close to what the command costs on an idle one, where wall time does not.
    """
    walls, cpus = [], []
    for _ in range(runs):
        before = _children_cpu()
        start = time.perf_counter()
        done = subprocess.run(command, cwd=ROOT, capture_output=True, text=True)
        walls.append(time.perf_counter() - start)
        cpus.append(_children_cpu() - before)
        if done.returncode != 0:
            sys.exit(f"{' '.join(command)} failed:\n{done.stderr}")
    return statistics.median(walls), statistics.median(cpus)


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=7, help="runs per short command")
    parser.add_argument("--simulate-runs", type=int, default=3, help="runs of papa simulate")
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out = str(Path(tmp) / "study")
        simulate = [PAPA, "simulate", "--out", out, "--seed", "2019", "--jobs", "2"]
        warm = [*simulate, "--hhi", "1", "--hai-deception", "1", "--hai-informed", "0"]
        timed(warm, 1)  # fills numba's cache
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
        print(f"{'command':42s} {'wall':>9s} {'vs python':>9s} {'cpu':>9s} {'wall target':>11s}")
        for label, command, runs, target in cases:
            seconds, cpu = timed(command, runs)
            baseline = baseline or seconds
            goal = f"<= {target:g} s" if target is not None else "baseline"
            print(
                f"{label:42s} {seconds:7.3f} s {seconds / baseline:8.1f}x {cpu:7.3f} s {goal:>11s}"
            )


if __name__ == "__main__":
    main()
