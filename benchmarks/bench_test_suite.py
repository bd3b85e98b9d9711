"""Wall time of the whole test suite, as ``make test`` runs it (issue 17: <= 3 min on 2 cores).

Runs the suite once in a fresh process with the options of ``make test`` (two workers,
work stealing) and prints its wall and CPU time beside the baseline measured in the same
run: collecting the tests without running any (``pytest --collect-only``, what every
worker pays before its first test). Then the modules that cost the most, summed over their
tests (setup and teardown included), which is where to look when the suite slows down.

The figure is meaningful on an idle machine only: another job on the cores lengthens the
wall time, not the CPU time. A shared or throttled machine also runs every core slower, so
the speed of one core is printed before and after the suite (a fixed pure-Python loop, best
of five): the suite's time scales with it (on the 2-core development machine the loop took
12 ms when the suite took 136 s, and 23 ms when it took 257 s). Numba's cache should be
warm (any earlier run of the suite); on a fresh clone the first run also compiles the
simulator and the other compiled code.

Run: ``.venv/bin/python benchmarks/bench_test_suite.py [--jobs 2] [--top 15]``
"""

from __future__ import annotations

import argparse
import os
import re
import resource
import subprocess
import sys
import time
import timeit
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
TARGET_S = 180.0
#: ``--durations`` lines: seconds, phase, test id.
DURATION = re.compile(r"^([0-9.]+)s (setup|call|teardown)\s+(\S+)$")


def run(args: list[str]) -> tuple[float, float, str]:
    """Wall and CPU time (s, this process's children) of ``pytest args``, and its output."""
    env = dict(os.environ, PYTHONDONTWRITEBYTECODE="")  # as make test: bytecode is kept
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-p", "no:cacheprovider", *args],
        cwd=ROOT, env=env, capture_output=True, text=True,
    )  # fmt: skip
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
    if done.returncode != 0:
        sys.exit(f"pytest {' '.join(args)} failed:\n{done.stdout[-3000:]}{done.stderr[-3000:]}")
    return wall, cpu, done.stdout


def core_speed_ms() -> float:
    """Milliseconds one core takes for a fixed pure-Python loop (best of five)."""
    return 1000 * min(timeit.repeat("sum(range(10**6))", number=10, repeat=5)) / 10


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--jobs", type=int, default=2, help="test workers (make test: 2)")
    parser.add_argument("--top", type=int, default=15, help="costliest modules to list")
    args = parser.parse_args()
    speed_before = core_speed_ms()
    collect_wall, collect_cpu, _ = run(["--collect-only", "-q"])
    wall, cpu, out = run(
        ["-n", str(args.jobs), "--dist", "worksteal", "-q", "--durations=0", "-rs"]
    )
    speed_after = core_speed_ms()
    modules: dict[str, float] = defaultdict(float)
    for line in out.splitlines():
        match = DURATION.match(line.strip())
        if match:
            modules[match.group(3).split("::")[0]] += float(match.group(1))
    summary = [line for line in out.splitlines() if " passed" in line][-1:]
    print(f"{'':32}{'wall s':>9}{'CPU s':>9}")
    print(f"{'baseline: pytest --collect-only':32}{collect_wall:9.1f}{collect_cpu:9.1f}")
    print(f"{f'make test (-n {args.jobs})':32}{wall:9.1f}{cpu:9.1f}   target <= {TARGET_S:.0f} s")
    print(*summary)
    print(
        f"one core: sum(range(10**6)) in {speed_before:.1f} ms before, {speed_after:.1f} ms after"
    )
    total = sum(modules.values())
    print(f"\ncostliest modules (seconds summed over their tests, {total:.0f} s in all):")
    for name, seconds in sorted(modules.items(), key=lambda kv: -kv[1])[: args.top]:
        print(f"{seconds:8.1f}  {name}")


if __name__ == "__main__":
    main()
