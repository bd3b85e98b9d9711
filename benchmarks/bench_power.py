"""Benchmark: ``papa power --test emd-pairs --pairs 4,10 --replicates 20`` as a user runs it.

Ours: the whole command in a fresh process on 2 worker processes (target, issue 20: a few
minutes on 2 cores). Baseline, measured in the same run: the same command on 1 process with
5 of the 20 replicates, scaled by 4 (the sweep is replicates x sizes independent studies, so
its cost is linear in replicates). Both use the paper's protocol (2 blocks of 150 trials), the
default population and 840 simulated sessions in all.

    .venv/bin/python benchmarks/bench_power.py
"""

from __future__ import annotations

import subprocess
import sys
import tempfile
import time
from pathlib import Path

PAPA = Path(sys.executable).with_name("papa")
BASE = ["power", "--test", "emd-pairs", "--pairs", "4,10", "--seed", "1", "--no-progress"]


def timed(args: list[str], out: Path) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(PAPA), *args, "--out", str(out)], check=True, capture_output=True)
    return time.perf_counter() - t0


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        ours = timed([*BASE, "--replicates", "20", "--jobs", "2"], Path(tmp) / "ours")
        one = timed([*BASE, "--replicates", "5", "--jobs", "1"], Path(tmp) / "one") * 4
        table = (Path(tmp) / "ours" / "power.csv").read_text()
    print("papa power --test emd-pairs --pairs 4,10 --replicates 20 (840 sessions)")
    print(f"  ours, --jobs 2, whole command           {ours:7.1f} s  (target: a few minutes)")
    print(f"  baseline: --jobs 1 (5 replicates x 4)    {one:7.1f} s  (x{one / ours:.2f} ours)")
    print(table)


if __name__ == "__main__":
    main()
