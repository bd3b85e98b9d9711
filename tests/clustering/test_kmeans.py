"""Batched k-means: optimum on small sets (brute force), transfer stability, input checks."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from papa_analysis.clustering import kmeans
from papa_analysis.clustering.kmeans import batch_kmeans
from papa_analysis.errors import InputError


def _brute_force_sse(points: np.ndarray, k: int) -> float:
    best = np.inf
    for labels in itertools.product(range(k), repeat=len(points)):
        lab = np.array(labels)
        if len(set(labels)) < k:
            continue
        sse = sum(((points[lab == c] - points[lab == c].mean(axis=0)) ** 2).sum() for c in range(k))
        best = min(best, sse)
    return best


@pytest.mark.parametrize(("n", "k"), [(10, 2), (8, 3)])
def test_reaches_the_global_optimum_on_small_sets(n, k):
    rng = np.random.default_rng(n * k)
    sets = rng.uniform(size=(6, n, 2))  # unclustered data: several local optima
    fit = batch_kmeans(sets, k, n_init=10, rng=np.random.default_rng(1))
    for s in range(len(sets)):
        assert fit.sse[s] == pytest.approx(_brute_force_sse(sets[s], k), rel=1e-12)


def test_result_is_stable_under_single_transfers():
    rng = np.random.default_rng(5)
    sets = rng.uniform(size=(40, 30, 2))
    fit = batch_kmeans(sets, 3, n_init=1, rng=np.random.default_rng(2))
    for pts, lab, sse in zip(sets, fit.labels, fit.sse, strict=True):
        for i, b in itertools.product(range(len(pts)), range(3)):
            if b == lab[i] or (lab == lab[i]).sum() == 1:
                continue
            moved = lab.copy()
            moved[i] = b
            new = sum(
                ((pts[moved == c] - pts[moved == c].mean(axis=0)) ** 2).sum() for c in range(3)
            )
            assert new >= sse - 1e-12


def test_centres_labels_and_sse_agree():
    pts = np.array([[0, 0], [0, 1], [0.2, 0.5], [5, 0], [5, 1], [9, 9]], dtype=float)
    fit = kmeans(pts, 3, random_state=0)
    labels, centres = fit.labels[0], fit.centres[0]
    for c in range(3):
        assert np.allclose(centres[c], pts[labels == c].mean(axis=0))
    assert fit.sse[0] == pytest.approx(((pts - centres[labels]) ** 2).sum())
    assert sorted(np.bincount(labels).tolist()) == [1, 2, 3]


def test_reproducible():
    pts = np.random.default_rng(0).uniform(size=(25, 2))
    a = kmeans(pts, 3, random_state=11)
    b = kmeans(pts, 3, random_state=np.random.default_rng(11))
    assert np.array_equal(a.labels, b.labels)


@pytest.mark.parametrize(
    ("points", "k", "kwargs", "match"),
    [
        ([[0, 0], [0, 0], [1, 1]], 3, {}, r"number of distinct points \(2\)"),
        ([[0, 0], [1, 1]], 0, {}, "between 1 and"),
        ([[0, 0], [1, 1]], 1.5, {}, "must be an integer"),
        ([[0, np.nan], [1, 1]], 1, {}, r"rows \[0\]"),
        ([[0, 0], [1, 1]], 1, {"n_init": 0}, "n_init must be an integer >= 1"),
    ],
)
def test_bad_input(points, k, kwargs, match):
    with pytest.raises(InputError, match=match):
        kmeans(points, k, **kwargs)


def test_batch_rejects_k_above_n():
    with pytest.raises(InputError, match="k must be between 1 and n = 2"):
        batch_kmeans(np.zeros((1, 2, 2)), 3, n_init=1, rng=np.random.default_rng(0))
