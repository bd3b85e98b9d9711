"""Benchmark: exact city-block EMD per pair, pairwise EMD of a default-sized study, memory.

Run:  .venv/bin/python benchmarks/bench_emd.py [--full]

Baselines, measured in the same run on the same trajectory-like signatures
(papa_analysis.heatmaps.synthetic: 150 trials of both hands, ~71,000 samples per block):

* POT's dense exact ``ot.emd2`` with the city-block cost matrix between the non-empty cells
  (what POT solves when given the full grid; it drops empty cells itself), at 50 x 62;
* POT's sparse network simplex on the grid graph written as a transport problem (each cell a
  source with a + 1 and a sink with b + 1, arcs to itself and its 4 neighbours), at both sizes;
* HiGHS's dual simplex (scipy.optimize.linprog) on the arcs of the grid graph, at 50 x 62.

The dense POT baseline at 150 x 133 takes about 3 minutes and 5 GB per pair here (about
10,500 non-empty cells per signature), so it runs only with ``--full``, which also runs the
whole pairwise study at 150 x 133 instead of projecting it from its pair-level part.

Targets (issue 8): <= 20 ms per pair at 50 x 62, <= 0.5 s at 150 x 133, all pairwise EMDs of
the default study at 50 x 62 in <= 15 s on 2 cores, memory < 1 GB at 150 x 133.
"""

from __future__ import annotations

import argparse
import multiprocessing
import resource
import time

import numpy as np
import ot
import pandas as pd
import scipy.sparse as sp
from scipy.optimize import linprog
from scipy.spatial.distance import cdist

from papa_analysis.heatmaps import Signatures, emd, pairwise_emd, synthetic_histogram

SIGNATURE, FULL = (50, 62), (150, 133)


def pot_dense(a, b) -> float:
    """POT ot.emd2, dense city-block cost (m) between the non-empty cells of a and of b."""
    p, q = a.counts.ravel() / a.n_counted, b.counts.ravel() / b.n_counted
    rows, cols = np.flatnonzero(p), np.flatnonzero(q)
    ny = a.shape[1]
    scale = np.array(a.cell_size)
    cost = cdist(
        np.column_stack(np.divmod(rows, ny)) * scale,
        np.column_stack(np.divmod(cols, ny)) * scale,
        "cityblock",
    )
    return ot.emd2(p[rows], q[cols], cost, numItermax=10**9)


def pot_sparse(a, b) -> float:
    """POT ot.emd2 with a sparse cost: the grid graph as a transport problem."""
    nx, ny = a.shape
    dx, dy = a.cell_size
    cell = np.arange(nx * ny).reshape(nx, ny)
    pairs = [
        (cell, cell, 0.0),
        (cell[:-1], cell[1:], dx),
        (cell[1:], cell[:-1], dx),
        (cell[:, :-1], cell[:, 1:], dy),
        (cell[:, 1:], cell[:, :-1], dy),
    ]
    tails = np.concatenate([t.ravel() for t, _, _ in pairs])
    heads = np.concatenate([h.ravel() for _, h, _ in pairs])
    costs = np.concatenate([np.full(t.size, c) for t, _, c in pairs])
    matrix = sp.coo_matrix((costs, (tails, heads)), shape=(cell.size, cell.size))
    p = a.counts.ravel() / a.n_counted + 1.0
    q = b.counts.ravel() / b.n_counted + 1.0
    return ot.emd2(p, q, matrix, numItermax=10**9)


def highs(a, b) -> float:
    """HiGHS dual simplex (scipy.optimize.linprog) on the arcs of the grid graph."""
    nx, ny = a.shape
    dx, dy = a.cell_size
    cell = np.arange(nx * ny).reshape(nx, ny)
    tails = np.concatenate(
        [cell[:-1].ravel(), cell[1:].ravel(), cell[:, :-1].ravel(), cell[:, 1:].ravel()]
    )
    heads = np.concatenate(
        [cell[1:].ravel(), cell[:-1].ravel(), cell[:, 1:].ravel(), cell[:, :-1].ravel()]
    )
    n_x_arcs = 2 * (nx - 1) * ny
    costs = np.where(np.arange(tails.size) < n_x_arcs, dx, dy)
    arcs = np.arange(tails.size)
    incidence = sp.csr_matrix(
        (np.r_[-np.ones(arcs.size), np.ones(arcs.size)], (np.r_[tails, heads], np.r_[arcs, arcs])),
        shape=(cell.size, arcs.size),
    )
    net = b.counts.ravel() / b.n_counted - a.counts.ravel() / a.n_counted
    return linprog(costs, A_eq=incidence, b_eq=net, bounds=(0, None), method="highs-ds").fun


def per_pair(solver, pairs) -> tuple[float, list[float]]:
    values = []
    start = time.perf_counter()
    for a, b in pairs:
        values.append(solver(a, b))
    return (time.perf_counter() - start) / len(pairs), values


def signature_pairs(bins, n, seed) -> list:
    return [
        (
            synthetic_histogram(seed + 2 * k, bins),
            synthetic_histogram(seed + 2 * k + 1, bins, pass_rate=0.5),
        )
        for k in range(n)
    ]


def default_study(bins) -> tuple[Signatures, Signatures]:
    """Pair- and actor-level signatures of 30 sessions (10 per condition) x 2 blocks."""
    conditions = {"HHI": 0.25, "HAI-deception": 0.28, "HAI-informed": 0.35}
    pair_rows, pair_hists, actor_rows, actor_hists = [], [], [], []
    seed = 1000
    for condition, rate in conditions.items():
        for s in range(10):
            session = f"{condition}-{s:02d}"
            for block in (1, 2):
                seed += 1
                pair_rows.append({"unit": session, "condition": condition, "block": block})
                pair_hists.append(synthetic_histogram(seed, bins, pass_rate=rate))
                for who in ("P", "C"):
                    kind = "agent" if who == "C" and condition != "HHI" else "human"
                    group = f"{kind} in {'HHI' if condition == 'HHI' else 'HAI'}"
                    seed += 1
                    actor_rows.append(
                        {"unit": f"{session}/{who}", "agent_group": group, "block": block}
                    )
                    hist = synthetic_histogram(seed, bins, n_trials=75, pass_rate=rate)
                    actor_hists.append(hist)
    edges = (pair_hists[0].x_edges, pair_hists[0].y_edges)
    pairs = Signatures(pd.DataFrame(pair_rows), np.stack([h.counts for h in pair_hists]), *edges)
    actors = Signatures(pd.DataFrame(actor_rows), np.stack([h.counts for h in actor_hists]), *edges)
    return pairs, actors


def timed_pairwise(pairs: Signatures, actors: Signatures, jobs: int) -> tuple[float, float, int]:
    """Wall time, CPU time of worker processes and count of every pairwise EMD."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    a = pairwise_emd(pairs, within=("condition", "block"), jobs=jobs, progress=False)
    b = pairwise_emd(actors, within=("agent_group", "block"), jobs=jobs, progress=False)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime
    return wall, cpu, len(a) + len(b)


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def _full_resolution_emd_memory(queue) -> None:
    a, b = signature_pairs(FULL, 1, 7)[0]
    before = _peak_rss_mb()
    emd(a, b)
    queue.put((before, _peak_rss_mb()))


def peak_memory_mb() -> tuple[float, float]:
    """Peak resident memory of a fresh process before and after one EMD at 150 x 133."""
    context = multiprocessing.get_context("spawn")
    queue = context.Queue()
    child = context.Process(target=_full_resolution_emd_memory, args=(queue,))
    child.start()
    before, after = queue.get()
    child.join()
    return before, after


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--full", action="store_true", help="dense POT and pairwise at 150x133")
    args = parser.parse_args()

    warm = signature_pairs((8, 9), 1, 0)
    emd(*warm[0])  # compile (or load the cached compiled solver) before timing

    print("== EMD per pair, city-block ground distance (s, one core)")
    small = signature_pairs(SIGNATURE, 12, 10)
    ours, ours_values = per_pair(emd, small)
    dense, dense_values = per_pair(pot_dense, small[:3])
    sparse, _ = per_pair(pot_sparse, small[:3])
    simplex, _ = per_pair(highs, small[:2])
    err = max(abs(o / d - 1) for o, d in zip(ours_values, dense_values, strict=False))
    print(f"50 x 62    ours {ours:.4f}   target <= 0.020 s")
    print(f"           POT dense {dense:.3f}  ratio {dense / ours:,.0f}x")
    print(f"           POT sparse (transport form) {sparse:.4f}  ratio {sparse / ours:.1f}x")
    print(f"           HiGHS dual simplex (linprog) {simplex:.3f}  ratio {simplex / ours:.0f}x")
    print(f"           max relative difference to POT dense: {err:.1e}")

    large = signature_pairs(FULL, 4, 20)
    ours_full, ours_full_values = per_pair(emd, large)
    sparse_full, sparse_values = per_pair(pot_sparse, large[:2])
    err = max(abs(o / s - 1) for o, s in zip(ours_full_values, sparse_values, strict=False))
    print(f"150 x 133  ours {ours_full:.3f}    target <= 0.5 s")
    ratio = sparse_full / ours_full
    print(f"           POT sparse (transport form) {sparse_full:.3f}  ratio {ratio:.1f}x")
    print(f"           max relative difference to POT sparse: {err:.1e}")
    if args.full:
        dense_full, dense_full_values = per_pair(pot_dense, large[:1])
        print(
            f"           POT dense {dense_full:.1f}  ratio {dense_full / ours_full:,.0f}x  "
            f"(relative difference {abs(ours_full_values[0] / dense_full_values[0] - 1):.1e})"
        )
    else:
        print("           POT dense: about 160-190 s and 5 GB per pair here; run with --full")

    print("== Pairwise EMD of a default-sized study: 30 pairs and 60 actors x 2 blocks")
    pairs, actors = default_study(SIGNATURE)
    serial, _, n = timed_pairwise(pairs, actors, jobs=1)
    parallel, worker_cpu, _ = timed_pairwise(pairs, actors, jobs=2)
    print(f"50 x 62    {n} EMDs: 1 core {serial:.1f} s, 2 cores {parallel:.1f} s  target <= 15 s")
    print(f"           (CPU time of the 2 workers: {worker_cpu:.1f} s; the cores are shared)")
    full_pairs, full_actors = default_study(FULL)
    if args.full:
        full_time, full_cpu, _ = timed_pairwise(full_pairs, full_actors, jobs=2)
        print(f"150 x 133  {n} EMDs on 2 cores: {full_time:.0f} s (worker CPU {full_cpu:.0f} s)")
    else:
        start = time.perf_counter()
        some = pairwise_emd(full_pairs, within=("condition", "block"), jobs=2, progress=False)
        wall = time.perf_counter() - start
        print(
            f"150 x 133  the {len(some)} pair-level EMDs on 2 cores: {wall:.0f} s; all {n} "
            f"projected: {wall * n / len(some):.0f} s (run with --full to measure)"
        )

    print("== Memory")
    before, after = peak_memory_mb()
    print(
        f"150 x 133  peak resident memory of a fresh process: {before:.0f} MB after imports and "
        f"synthesis, {after:.0f} MB after one EMD  target < 1024 MB"
    )


if __name__ == "__main__":
    main()
