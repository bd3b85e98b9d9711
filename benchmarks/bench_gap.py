"""Benchmark: gap statistic of pass locations for a study-sized trials table.

30 pairs x 2 passing sides x ~40 passes, k = 1..3, B = 100 reference sets, 10 k-means starts.
Ours: ``pass_location_clusters`` (every start of every reference set of a group in one array
computation; groups spread over processes). Baselines, measured in the same run: a loop over
reference sets calling scikit-learn ``KMeans(n_init=10)`` per set and k (the usual hand-written
version), and the same loop calling our k-means on one set at a time; both are timed on a few
groups and scaled to all of them (they are that slow).

    .venv/bin/python benchmarks/bench_gap.py
"""

from __future__ import annotations

import time
import warnings

import numpy as np
import pandas as pd
from sklearn.cluster import KMeans

from papa_analysis.clustering import pass_location_clusters
from papa_analysis.clustering.gap import _reference_sets
from papa_analysis.clustering.kmeans import batch_kmeans

N_PAIRS, PASSES, B, K_MAX, N_INIT = 30, 40, 100, 3, 10
SKLEARN_GROUPS = 1  # groups timed for each baseline (scaled to all): the loops are slow
LOOP_GROUPS = 10


def make_trials(seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    parts = []
    for pair in range(N_PAIRS):
        for side, centre in (("A", (0.30, 0.62)), ("B", (0.33, 0.18))):
            n = int(rng.integers(PASSES - 8, PASSES + 9))
            xy = rng.normal(centre, (0.04, 0.03), (n, 2))
            parts.append(
                pd.DataFrame(
                    {
                        "session_id": f"S{pair:02d}",
                        "block": 1 if side == "A" else 2,
                        "trial": np.arange(1, n + 1),
                        "passed": True,
                        "pickup_side": side,
                        "release_x": xy[:, 0],
                        "release_y": xy[:, 1],
                    }
                )
            )
    return pd.concat(parts, ignore_index=True)


def log_w_per_set_loop(points: np.ndarray, rng: np.random.Generator, fit) -> np.ndarray:
    """E log W_k by drawing and clustering one reference set at a time."""
    out = np.zeros((B, K_MAX))
    for b in range(B):
        ref = _reference_sets(points, 1, "pca", rng)[0]
        for k in range(1, K_MAX + 1):
            out[b, k - 1] = np.log(0.5 * fit(ref, k, rng))
    return out.mean(axis=0)


def sklearn_sse(ref: np.ndarray, k: int, rng: np.random.Generator) -> float:
    if k == 1:
        return float(((ref - ref.mean(axis=0)) ** 2).sum())
    seed = int(rng.integers(2**31))
    return float(KMeans(n_clusters=k, n_init=N_INIT, random_state=seed).fit(ref).inertia_)


def our_sse(ref: np.ndarray, k: int, rng: np.random.Generator) -> float:
    if k == 1:
        return float(((ref - ref.mean(axis=0)) ** 2).sum())
    return float(batch_kmeans(ref[None], k, n_init=N_INIT, rng=rng).sse[0])


def main() -> None:
    trials = make_trials()
    groups = [
        g[["release_x", "release_y"]].to_numpy()
        for _, g in trials.groupby(["session_id", "pickup_side"])
    ]
    print(f"{len(groups)} groups (pair x side), {len(trials)} passes, B = {B}, k = 1..{K_MAX}")

    timings = {}
    for jobs in (1, 2):
        t0 = time.perf_counter()
        res = pass_location_clusters(trials, n_refs=B, random_state=1, jobs=jobs, progress=False)
        timings[jobs] = time.perf_counter() - t0
    ours_k1 = res.choice["k_globalmax"].eq(1).sum()

    rng = np.random.default_rng(2)
    t0 = time.perf_counter()
    for pts in groups[:LOOP_GROUPS]:
        log_w_per_set_loop(pts, rng, our_sse)
    loop_ours = (time.perf_counter() - t0) / LOOP_GROUPS * len(groups)

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        t0 = time.perf_counter()
        for pts in groups[:SKLEARN_GROUPS]:
            log_w_per_set_loop(pts, rng, sklearn_sse)
        loop_sklearn = (time.perf_counter() - t0) / SKLEARN_GROUPS * len(groups)

    print(f"  ours, pass_location_clusters jobs=2             {timings[2]:7.2f} s  (target < 10 s)")
    print(f"  ours, pass_location_clusters jobs=1             {timings[1]:7.2f} s")
    print(
        f"  baseline: per-reference-set loop, our k-means   {loop_ours:7.2f} s  "
        f"(1 process; {LOOP_GROUPS} groups timed, scaled to {len(groups)})"
    )
    print(
        f"  baseline: per-reference-set loop, sklearn KMeans {loop_sklearn:6.1f} s  "
        f"(1 process; {SKLEARN_GROUPS} groups timed, scaled to {len(groups)})"
    )
    print(
        f"  speed-up vs sklearn loop: x{loop_sklearn / timings[2]:.0f} (jobs=2), "
        f"x{loop_sklearn / timings[1]:.0f} (jobs=1)"
    )
    print(f"  k = 1 chosen (largest gap) for {ours_k1} of {len(res.choice)} groups")


if __name__ == "__main__":
    main()
