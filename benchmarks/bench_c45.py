"""Fit time of C45Classifier beside a warm Weka J48 on the same data, at 3,000, 30,000 and
300,000 rows (both as CPU seconds of one fit).

Data: 10 numeric features (rounded to 3 decimals), 3 classes with label noise. Ours is the
median of a few fits in this process after one warm-up fit (numba's compiled fit is
then loaded; its first-call cost in a fresh process is printed separately). J48 (Weka 3.6,
``-C 0.25 -M 2``) runs in one JVM that first fits the same data a few times, so the JIT has
compiled it, then reports the median thread CPU time of the timed fits
(``benchmarks/j48/J48Timing.java``). The leaves of both trees are printed side by side (Weka
orders the class values by first appearance in the CSV, which can break a tie otherwise).

Without Java and Weka (``/usr/share/java/weka.jar``, Debian's ``weka`` package) the J48
figures are read from ``benchmarks/j48/j48_times.json``, which records the command and
machine that produced them. ``--store`` measures J48 and rewrites that file.

Run: .venv/bin/python benchmarks/bench_c45.py [--store] [--sizes 3000 30000 300000]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

HERE = Path(__file__).parent / "j48"
STORED = HERE / "j48_times.json"
WEKA_JAR = Path("/usr/share/java/weka.jar")
SIZES = (3_000, 30_000, 300_000)


def make_data(n_rows: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n_rows, 10)).round(3)
    score = X[:, 0] + 0.5 * X[:, 1] - 0.8 * X[:, 2] * (X[:, 3] > 0) + rng.normal(0, 0.7, n_rows)
    y = np.digitize(score, [-0.7, 0.7])
    return X, y


def repeats_for(n_rows: int) -> int:
    return 5 if n_rows <= 3_000 else 3 if n_rows <= 30_000 else 1


def first_call_seconds(cache_dir: str | None = None) -> float:
    """A fresh process's import and first fit on 300 rows, loading numba's cached machine
    code, or compiling it when ``cache_dir`` is an empty numba cache (a first run)."""
    code = (
        "import time; t = time.perf_counter(); import numpy as np; "
        "from papa_analysis.decisions import C45Classifier; "
        "X = np.random.default_rng(0).normal(size=(300, 3)); "
        "C45Classifier().fit(X, X[:, 0] > 0); print(time.perf_counter() - t)"
    )
    env = dict(os.environ, **({"NUMBA_CACHE_DIR": cache_dir} if cache_dir else {}))
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True, env=env
    )
    return float(out.stdout.strip())


def ours(n_rows: int) -> tuple[float, int]:
    from papa_analysis.decisions import C45Classifier

    X, y = make_data(n_rows)
    tree = C45Classifier().fit(X, y)  # warm-up
    times = []
    for _ in range(repeats_for(n_rows)):
        start = time.process_time()  # CPU time, like J48's: the machine may be shared
        tree = C45Classifier().fit(X, y)
        times.append(time.process_time() - start)
    return statistics.median(times), tree.n_leaves_


def j48_command(csv: Path, classes: Path, n_rows: int) -> list[str]:
    warmups = 5 if n_rows <= 30_000 else 1
    return [
        "java",
        "-cp",
        f"{WEKA_JAR}:{classes}",
        "J48Timing",
        str(csv),
        str(warmups),
        str(repeats_for(n_rows) + 2),
        "-C",
        "0.25",
        "-M",
        "2",
    ]


def measure_j48(sizes: tuple[int, ...]) -> dict[str, dict[str, float | str]]:
    out: dict[str, dict[str, float | str]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        classes = Path(tmp)
        subprocess.run(
            ["javac", "-cp", str(WEKA_JAR), "-d", tmp, str(HERE / "J48Timing.java")], check=True
        )
        for n_rows in sizes:
            X, y = make_data(n_rows)
            frame = pd.DataFrame(X, columns=[f"x{j}" for j in range(X.shape[1])])
            frame["label"] = [f"c{v}" for v in y]
            csv = classes / f"data{n_rows}.csv"
            frame.to_csv(csv, index=False)
            command = j48_command(csv, classes, n_rows)
            line = subprocess.run(command, capture_output=True, text=True, check=True).stdout
            fields = dict(item.split("=") for item in line.split())
            out[str(n_rows)] = {
                "cpu_s": float(fields["cpu_s"]),
                "wall_s": float(fields["wall_s"]),
                "leaves": int(fields["leaves"]),
                "command": " ".join(command).replace(tmp, "$TMP"),
            }
    return out


def _java_version() -> str:
    out = subprocess.run(["java", "-version"], capture_output=True, text=True, check=True)
    return out.stderr.splitlines()[0]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--store", action="store_true", help="measure J48 and rewrite the file")
    parser.add_argument("--sizes", type=int, nargs="+", default=list(SIZES))
    args = parser.parse_args()
    sizes = tuple(args.sizes)
    have_java = WEKA_JAR.exists() and shutil.which("java") and shutil.which("javac")
    if have_java:
        j48 = measure_j48(sizes)
        source = "measured now"
        if args.store:
            STORED.write_text(
                json.dumps(
                    {
                        "machine": f"{platform.machine()}, {os.cpu_count()} cores",
                        "java": _java_version(),
                        "weka": str(WEKA_JAR.resolve()),
                        "produced_by": ".venv/bin/python benchmarks/bench_c45.py --store",
                        "note": "CPU s of one J48 fit in a warm JVM (median of the timed "
                        "fits); data as make_data; wall_s is inflated on a shared machine",
                        "sizes": j48,
                    },
                    indent=2,
                )
                + "\n"
            )
    else:
        j48 = json.loads(STORED.read_text())["sizes"]
        source = f"stored in {STORED} (no Java/Weka here)"
    with tempfile.TemporaryDirectory() as empty_cache:
        cold = first_call_seconds(empty_cache)
    print(
        f"fresh process, import + first 300-row fit: {first_call_seconds():.2f} s with numba's "
        f"cache, {cold:.2f} s compiling (the very first run after installing)"
    )
    print(f"J48 figures: {source}")
    print(f"{'rows':>8} {'ours (s)':>9} {'J48 (s)':>9} {'ours/J48':>9} {'leaves ours/J48':>16}")
    for n_rows in sizes:
        t_ours, leaves = ours(n_rows)
        ref = j48.get(str(n_rows))
        if ref is None:
            print(f"{n_rows:>8} {t_ours:>9.3f} {'-':>9} {'-':>9} {leaves:>9}/-")
            continue
        print(
            f"{n_rows:>8} {t_ours:>9.3f} {ref['cpu_s']:>9.3f} {t_ours / ref['cpu_s']:>9.2f} "
            f"{leaves:>9}/{ref['leaves']}"
        )


if __name__ == "__main__":
    main()
