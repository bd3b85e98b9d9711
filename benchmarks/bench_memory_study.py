"""Peak memory of ``papa simulate`` and ``papa report`` as sessions grow (target: flat).

Each command runs in a fresh process, as a user meets it; its peak resident set size comes
from the kernel's accounting of the finished child (``bench_memory.peak_rss_mb``: a small
launcher process, ``getrusage(RUSAGE_CHILDREN)``). Both run with ``--jobs 1``, so the figure is
one process's whole peak (with more jobs each worker holds about one session more).

Baselines, measured in the same run on the same folders, the all-in-memory approach both
commands used before:

- simulate: a fresh process that runs ``save_dataset(simulate_study(...))``, the whole study
  in memory and then saved (what ``papa simulate`` did);
- report: a fresh process that runs ``load_dataset`` on the folder, every frame in memory at
  once, which the report did before any stage ran (its peak was higher still: 1.8 GB at 30
  sessions, issue 20).

The study has the default design's shape (2 blocks of 150 trials a session), a third of the
sessions in each condition. ``papa report`` at 90 sessions takes several minutes on two
busy cores: ``--sessions 6 30`` leaves it out.

Run: ``.venv/bin/python benchmarks/bench_memory_study.py [--sessions 6 30 90]``.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_memory import peak_rss_mb

BIN = Path(sys.executable).parent
WHOLE_SIMULATE = (
    "import sys; from papa_analysis.io import save_dataset; "
    "from papa_analysis.simulate import simulate_study; n = int(sys.argv[2]); "
    "save_dataset(simulate_study(n_hhi=n, n_deception=n, n_informed=n, random_state=2019), "
    "sys.argv[1], validate=False)"
)
WHOLE_LOAD = "import sys; from papa_analysis.io import load_dataset; load_dataset(sys.argv[1])"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sessions", type=int, nargs="+", default=[6, 30, 90])
    args = parser.parse_args()
    if any(n % 3 or n < 3 for n in args.sessions):
        raise SystemExit("--sessions must be multiples of 3 (a third per condition)")
    papa = str(BIN / "papa")
    print(f"{'sessions':>8} {'command':<44} {'peak RSS':>10} {'time':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        for n in args.sessions:
            data, whole = Path(tmp) / f"s{n}", Path(tmp) / f"w{n}"
            k = str(n // 3)
            design = ["--hhi", k, "--hai-deception", k, "--hai-informed", k]
            simulate = [papa, "simulate", "--out", str(data), "--seed", "2019", *design]
            runs = [
                ("papa simulate --jobs 1", [*simulate, "--jobs", "1"]),
                ("baseline: simulate_study + save_dataset", [sys.executable, "-c",
                 WHOLE_SIMULATE, str(whole), k]),
                ("papa report --jobs 1", [papa, "report", str(data), "--jobs", "1", "--out",
                 f"{tmp}/r{n}"]),
                ("baseline: load_dataset (every frame)", [sys.executable, "-c", WHOLE_LOAD,
                 str(data)]),
            ]  # fmt: skip
            for label, command in runs:
                mb, seconds = peak_rss_mb(command)
                print(f"{n:>8} {label:<44} {mb:>7,.0f} MB {seconds:>6.1f} s", flush=True)
    print("target: papa simulate and papa report flat as sessions grow")


if __name__ == "__main__":
    main()
