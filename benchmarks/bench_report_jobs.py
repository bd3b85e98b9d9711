"""Benchmark: ``papa report`` on the default study (30 sessions), 2 worker processes vs 1.

Ours: the whole command in a fresh process with ``--jobs 2`` (stages side by side). Baseline,
measured in the same run: the same command with ``--jobs 1``. Both reports must be identical
(every table, ``report.md``); the script checks that too. The default study is simulated
first into a temporary folder (seed 2019, as ``make report``).

Target (issue 20): >= 1.7x faster on 2 cores.

    .venv/bin/python benchmarks/bench_report_jobs.py
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PAPA = Path(sys.executable).with_name("papa")


def timed(*args: str) -> float:
    t0 = time.perf_counter()
    subprocess.run([str(PAPA), *args], check=True, capture_output=True)
    return time.perf_counter() - t0


def same_report(a: Path, b: Path) -> bool:
    files = sorted(p.relative_to(a) for p in (a / "tables").iterdir())
    files.append(Path("report.md"))
    return all((a / f).read_bytes() == (b / f).read_bytes() for f in files)


def main() -> None:
    # the machine may be shared: the ratio means something only on two otherwise idle cores
    before = os.getloadavg()[0]
    with tempfile.TemporaryDirectory() as tmp:
        data = Path(tmp) / "default-study"
        timed("simulate", "--out", str(data), "--seed", "2019", "--jobs", "2")
        ours = timed("report", str(data), "--seed", "2019", "--jobs", "2", "--out", f"{tmp}/r2")
        one = timed("report", str(data), "--seed", "2019", "--jobs", "1", "--out", f"{tmp}/r1")
        identical = same_report(Path(tmp) / "r1", Path(tmp) / "r2")
    print("papa report on the default study (30 sessions)")
    print(f"  ours, --jobs 2                {ours:7.1f} s  (target >= 1.7x the baseline)")
    print(f"  baseline: --jobs 1            {one:7.1f} s  (x{one / ours:.2f})")
    print(f"  tables and report.md identical: {identical}")
    print(f"  load average (1 min) before {before:.1f}, after {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()
