"""How the report scales with the study: stage timings of ``papa report`` at 6, 30 and 90
sessions (a third of each condition), each size beside the previous one.

Targets: 90 sessions in at most 3.3x the 30-session time (linear cost in sessions), and the
30-session report in at most 30 s on 2 cores. Each report runs as a user meets it: the
``papa`` command in a fresh process (imports, numba's cached machine code, loading, every
stage, writing). The stage timings come from the report's ``provenance.json``.

Baseline, measured in the same run for every size: loading and validating the dataset alone
in a fresh process, the floor under any report, so the ratios stay meaningful on a loaded
machine. Studies are simulated once (seed ``--seed``) into ``--root`` and reused.

Run: ``.venv/bin/python benchmarks/bench_report.py [--sizes 6 30 90] [--root DIR]``
"""

from __future__ import annotations

import argparse
import itertools
import json
import subprocess
import sys
import tempfile
import time
from pathlib import Path

PAPA = Path(sys.executable).with_name("papa")
TARGET_RATIO = 3.3  # 90 sessions / 30 sessions
TARGET_30 = 30.0  # seconds


def ensure_study(root: Path, n_sessions: int, seed: int) -> Path:
    """The simulated study of ``n_sessions`` (equal thirds), simulated once."""
    path = root / f"study-{n_sessions}"
    if not (path / "datapackage.json").is_file():
        third = str(n_sessions // 3)
        command = [str(PAPA), "simulate", "--out", str(path), "--seed", str(seed)]
        command += ["--hhi", third, "--hai-deception", third, "--hai-informed", third]
        subprocess.run([*command, "--overwrite"], check=True, stdout=subprocess.DEVNULL)
    return path


def timed(command: list[str]) -> float:
    start = time.perf_counter()
    subprocess.run(command, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - start


def measure(data: Path, seed: int) -> dict[str, float]:
    load = timed(
        [
            sys.executable,
            "-c",
            f"from papa_analysis.io import load_dataset; load_dataset({str(data)!r})",
        ]
    )
    with tempfile.TemporaryDirectory() as out:
        total = timed([str(PAPA), "report", str(data), "--out", out, "--seed", str(seed)])
        stages = json.loads((Path(out) / "provenance.json").read_text())["timings_s"]
    row = {"baseline: load + validate": load, **stages}
    row["start, load and writing"] = total - sum(stages.values())
    row["report total"] = total
    return row


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[6, 30, 90])
    parser.add_argument("--root", type=Path, default=Path("reports/bench-studies"))
    parser.add_argument("--seed", type=int, default=2019)
    args = parser.parse_args()
    results = {}
    for n in args.sizes:
        results[n] = measure(ensure_study(args.root, n, args.seed), args.seed)
        print(f"measured {n} sessions: {results[n]['report total']:.1f} s", flush=True)
    sizes = list(results)
    names = list(results[sizes[-1]])
    header = f"{'seconds':<28}" + "".join(f"{f'{n} sessions':>13}" for n in sizes)
    header += "".join(f"{f'{b}/{a}':>9}" for a, b in itertools.pairwise(sizes))
    print(header)
    for name in names:
        values = [results[n].get(name, float("nan")) for n in sizes]
        line = f"{name:<28}" + "".join(f"{v:>13.1f}" for v in values)
        line += "".join(
            f"{b / a if a > 0 else float('nan'):>9.2f}" for a, b in itertools.pairwise(values)
        )
        print(line)
    for a, b in itertools.pairwise(sizes):
        extra = (results[b]["report total"] - results[a]["report total"]) / (b - a)
        print(f"cost per added session, {a} -> {b}: {extra:.2f} s")
    if 30 in results:
        t30 = results[30]["report total"]
        print(f"30-session report: {t30:.1f} s (target <= {TARGET_30:.0f} s on 2 cores)")
    if 30 in results and 90 in results:
        ratio = results[90]["report total"] / results[30]["report total"]
        print(f"90 / 30 sessions: {ratio:.2f}x (target <= {TARGET_RATIO}x: linear in sessions)")


if __name__ == "__main__":
    main()
