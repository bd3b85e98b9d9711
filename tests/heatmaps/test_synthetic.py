"""Trajectory-like test histograms: reproducible, on the table, shaped like signatures."""

from __future__ import annotations

import numpy as np

from papa_analysis.geometry import TaskGeometry
from papa_analysis.heatmaps.synthetic import synthetic_hand_positions, synthetic_histogram


def test_same_seed_same_positions_and_different_seeds_differ():
    a = synthetic_hand_positions(5, n_trials=4)
    assert np.array_equal(a, synthetic_hand_positions(np.random.default_rng(5), n_trials=4))
    assert not np.array_equal(a[:100], synthetic_hand_positions(6, n_trials=4)[:100])


def test_histogram_has_dense_rests_and_covers_the_table():
    h = synthetic_histogram(1, "signature")
    geometry = TaskGeometry()
    assert h.shape == (50, 62) and h.n_counted + h.n_outside > 30_000
    for side in ("A", "B"):
        x, y = geometry.rest(side)
        rest = h.counts[np.searchsorted(h.x_edges, x) - 1, np.searchsorted(h.y_edges, y) - 1]
        assert rest > 50 * h.counts[h.counts > 0].mean()
    assert 0.3 < (h.counts > 0).mean() < 0.95
