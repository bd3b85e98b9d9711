"""Benchmark: ``gap_statistic`` against R ``cluster::clusGap`` on the same points and B.

Two Gaussian blobs in 2-D, n = 200 (B = 100) and n = 2,000 (B = 100); k = 1..3, 10 k-means
starts, squared distances (``d.power = 2``), scaled-PCA reference box, both sides. Ours runs in
this process after one warm-up call (numba compilation is a one-off per install); R's time is
``system.time(clusGap(...))`` inside ``Rscript benchmarks/r/clusgap_timing.R`` (R's own start
excluded). When ``Rscript`` with the ``cluster`` package is not installed the R figures stored
in ``benchmarks/r/clusgap_timings.csv`` are printed instead (with the machine state they were
measured in); ``--record`` rewrites that file from a run with R.

Target (issue 20): ours at least as fast as clusGap.

    .venv/bin/python benchmarks/bench_gap_vs_r.py [--record]
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.clustering import gap_statistic

HERE = Path(__file__).resolve().parent
R_SCRIPT = HERE / "r" / "clusgap_timing.R"
STORED = HERE / "r" / "clusgap_timings.csv"
CASES = ((200, 100), (2000, 100))
K_MAX, N_INIT = 3, 10


def points(n: int) -> np.ndarray:
    rng = np.random.default_rng(n)
    half = n // 2
    return np.vstack([rng.normal(0, 0.3, (half, 2)), rng.normal(1.5, 0.3, (n - half, 2))])


def r_seconds(x: np.ndarray, b: int) -> float | None:
    if shutil.which("Rscript") is None:
        return None
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "points.csv"
        pd.DataFrame(x, columns=["x", "y"]).to_csv(path, index=False)
        cmd = ["Rscript", str(R_SCRIPT), str(path), str(K_MAX), str(b), str(N_INIT)]
        run = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if run.returncode != 0:  # R without the cluster package
        print(f"  (Rscript failed: {run.stderr.strip()[:200]})")
        return None
    return float(run.stdout.strip().splitlines()[-1])


def main() -> None:
    record = "--record" in sys.argv[1:]
    gap_statistic(points(50), k_max=K_MAX, n_refs=5, random_state=0)  # compile once
    stored = pd.read_csv(STORED) if STORED.is_file() else None
    rows = []
    for n, b in CASES:
        x = points(n)
        t0 = time.perf_counter()
        gap_statistic(x, k_max=K_MAX, n_refs=b, n_init=N_INIT, random_state=1)
        ours = time.perf_counter() - t0
        r = r_seconds(x, b)
        source = "measured now"
        if r is None and stored is not None:
            hit = stored[(stored["n"] == n) & (stored["B"] == b)]
            r = float(hit["clusgap_s"].iloc[0]) if not hit.empty else None
            source = f"stored, {hit['measured'].iloc[0]}" if not hit.empty else "none"
        rows.append({"n": n, "B": b, "ours_s": ours, "clusgap_s": r})
        ratio = f"x{r / ours:.1f} faster than clusGap" if r else "no R figure"
        r_text = f"{r:7.2f} s ({source})" if r else "   n/a"
        print(f"  n = {n:5d}, B = {b}: ours {ours:7.2f} s   R clusGap {r_text}   {ratio}")
    if record:
        import platform

        stamp = f"{time.strftime('%Y-%m-%d')} {platform.node()} (load {_load():.1f})"
        table = pd.DataFrame(rows)[["n", "B", "clusgap_s"]].assign(
            measured=stamp,
            command=f"Rscript benchmarks/r/clusgap_timing.R POINTS.csv {K_MAX} B {N_INIT}",
        )
        if table["clusgap_s"].isna().any():
            raise SystemExit("--record needs Rscript with the cluster package")
        table.to_csv(STORED, index=False)
        print(f"  wrote {STORED}")


def _load() -> float:
    try:
        return float(Path("/proc/loadavg").read_text().split()[0])
    except OSError:
        return float("nan")


if __name__ == "__main__":
    main()
