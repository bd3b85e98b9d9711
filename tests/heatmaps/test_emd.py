"""Exact EMD: agreement with POT's dense exact solver, worked examples, metric properties."""

from __future__ import annotations

import numpy as np
import ot
import pytest
import scipy.sparse as sp
from scipy.spatial.distance import cdist
from scipy.stats import wasserstein_distance

from papa_analysis.errors import InputError
from papa_analysis.heatmaps import _gridflow
from papa_analysis.heatmaps.emd import emd
from papa_analysis.heatmaps.histogram import Histogram2D, grid_edges
from papa_analysis.heatmaps.synthetic import synthetic_histogram

RTOL = 1e-9


def pot_dense(a: np.ndarray, b: np.ndarray, cell_size: tuple[float, float], metric: str):
    """POT 0.9.7 ot.emd2 (dense network simplex) with the full-grid ground cost in metres."""
    nx, ny = a.shape
    centres = np.column_stack(np.unravel_index(np.arange(nx * ny), (nx, ny))) * cell_size
    cost = cdist(centres, centres, metric)
    return ot.emd2(a.ravel() / a.sum(), b.ravel() / b.sum(), cost, numItermax=10**8)


def pot_sparse_transshipment(a: np.ndarray, b: np.ndarray, dx: float, dy: float) -> float:
    """POT 0.9.7 sparse ot.emd2 on the grid graph turned into a transport problem.

    Every cell is a source with mass a + 1 and a sink with mass b + 1; a source reaches its
    own sink at cost 0 and the sinks of its 4 neighbours at cost dx or dy. The spare unit
    lets mass pass through a cell, so this is exactly the min-cost flow on the grid graph.
    """
    nx, ny = a.shape
    cell = np.arange(nx * ny).reshape(nx, ny)
    tails = [cell.ravel(), cell[:-1].ravel(), cell[1:].ravel()]
    tails += [cell[:, :-1].ravel(), cell[:, 1:].ravel()]
    heads = [cell.ravel(), cell[1:].ravel(), cell[:-1].ravel()]
    heads += [cell[:, 1:].ravel(), cell[:, :-1].ravel()]
    costs = [np.zeros(cell.size)] + [np.full(t.size, dx) for t in tails[1:3]]
    costs += [np.full(t.size, dy) for t in tails[3:]]
    matrix = sp.coo_matrix(
        (np.concatenate(costs), (np.concatenate(tails), np.concatenate(heads))),
        shape=(cell.size, cell.size),
    )
    p, q = a.ravel() / a.sum() + 1.0, b.ravel() / b.sum() + 1.0
    return ot.emd2(p, q, matrix, numItermax=10**9)


def random_pair(rng: np.random.Generator, shape: tuple[int, int], sparsity: float):
    a = rng.integers(0, 50, shape) * (rng.random(shape) > sparsity)
    b = rng.integers(0, 50, shape) * (rng.random(shape) > sparsity)
    a.flat[0] += 1
    b.flat[-1] += 1
    return a, b


@pytest.mark.parametrize(
    ("shape", "sparsity", "seed"),
    [
        ((1, 1), 0.0, 0),
        ((2, 2), 0.0, 1),
        ((9, 12), 0.0, 2),
        ((12, 9), 0.7, 3),
        ((17, 23), 0.5, 4),
        ((31, 25), 0.9, 5),
        ((1, 40), 0.3, 6),
        ((40, 1), 0.3, 7),
    ],
)
@pytest.mark.parametrize("ground", ["cityblock", "euclidean"])
def test_agrees_with_pot_dense_on_random_histograms(shape, sparsity, seed, ground):
    rng = np.random.default_rng(seed)
    a, b = random_pair(rng, shape, sparsity)
    cell_size = (0.033, 0.0144)
    reference = pot_dense(a, b, cell_size, ground)  # POT 0.9.7 ot.emd2, dense, full grid
    assert emd(a, b, ground=ground, cell_size=cell_size) == pytest.approx(reference, rel=RTOL)


@pytest.mark.parametrize(
    ("ground", "bins", "seed"),
    [
        ("cityblock", (25, 31), 10),
        ("cityblock", (31, 25), 11),
        ("cityblock", (50, 62), 12),
        ("euclidean", (25, 31), 10),
        ("euclidean", (31, 25), 11),
    ],
)
def test_agrees_with_pot_dense_on_trajectory_histograms(ground, bins, seed):
    a = synthetic_histogram(seed, bins, n_trials=60)
    b = synthetic_histogram(seed + 100, bins, n_trials=60, pass_rate=0.5)
    reference = pot_dense(a.counts, b.counts, a.cell_size, ground)  # POT 0.9.7 ot.emd2 dense
    assert emd(a, b, ground=ground) == pytest.approx(reference, rel=RTOL)


def test_agrees_with_pot_sparse_at_full_heat_map_resolution():
    a = synthetic_histogram(20, "figure8", n_trials=80)
    b = synthetic_histogram(21, "figure8", n_trials=80, pass_rate=0.6)
    dx, dy = a.cell_size
    reference = pot_sparse_transshipment(a.counts, b.counts, dx, dy)  # POT 0.9.7 sparse ot.emd2
    assert emd(a, b) == pytest.approx(reference, rel=RTOL)


def test_one_dimensional_grid_matches_the_closed_form():
    rng = np.random.default_rng(3)
    u, v = rng.random(57), rng.random(57)
    centres = np.arange(57) * 0.02
    reference = wasserstein_distance(centres, centres, u, v)  # scipy 1.17 1-D Wasserstein
    assert emd(u[None, :], v[None, :], cell_size=(1.0, 0.02)) == pytest.approx(reference)
    assert emd(u[:, None], v[:, None], cell_size=(0.02, 1.0)) == pytest.approx(reference)


@pytest.mark.parametrize("cell_size", [(1.0, 1.0), (0.02, 0.02), (0.033, 0.0144)])
def test_unit_mass_moved_two_cells_along_x_and_three_along_y(cell_size):
    dx, dy = cell_size
    a, b = np.zeros((5, 6)), np.zeros((5, 6))
    a[0, 0], b[2, 3] = 1.0, 1.0
    # hand-computed: city-block 2 dx + 3 dy (5 cells when square); Euclidean sqrt(13) cells
    assert emd(a, b, cell_size=cell_size) == pytest.approx(2 * dx + 3 * dy, rel=1e-12)
    euclid = emd(a, b, ground="euclidean", cell_size=cell_size)
    assert euclid == pytest.approx(np.hypot(2 * dx, 3 * dy), rel=1e-12)
    if dx == dy:
        assert emd(a, b, cell_size=cell_size) == pytest.approx(5 * dx)
        assert euclid == pytest.approx(np.sqrt(13) * dx)


def test_scaling_does_not_matter_and_shared_mass_stays():
    rng = np.random.default_rng(8)
    a, b = random_pair(rng, (11, 13), 0.4)
    for ground in ("cityblock", "euclidean"):
        base = emd(a, b, ground=ground, cell_size=(0.1, 0.1))
        assert emd(7 * a, 0.5 * b, ground=ground, cell_size=(0.1, 0.1)) == pytest.approx(base)
        assert emd(a, 3 * a, ground=ground, cell_size=(0.1, 0.1)) == 0.0


@pytest.mark.parametrize("ground", ["cityblock", "euclidean"])
def test_metric_properties(ground):
    rng = np.random.default_rng(9)
    hists = [rng.random((14, 10)) * (rng.random((14, 10)) > 0.5) + 1e-3 for _ in range(5)]
    d = np.array([[emd(p, q, ground=ground, cell_size=(0.05, 0.02)) for q in hists] for p in hists])
    assert np.allclose(np.diag(d), 0.0)
    assert np.allclose(d, d.T, rtol=1e-12, atol=0)
    assert (d[~np.eye(5, dtype=bool)] > 0).all()
    for i in range(5):
        for j in range(5):
            assert (d[i, j] <= d[i] + d[:, j] + 1e-12).all()


def test_histograms_and_arrays_give_the_same_distance():
    a = synthetic_histogram(30, (20, 16), n_trials=20)
    b = synthetic_histogram(31, (20, 16), n_trials=20)
    assert emd(a, b) == emd(a.counts, b.counts, cell_size=a.cell_size)
    assert emd(a, b.counts) == emd(a, b)
    assert emd(a, b, cell_size=a.cell_size) == emd(a, b)


def test_city_block_is_at_least_euclidean():
    a = synthetic_histogram(32, (20, 16), n_trials=20)
    b = synthetic_histogram(33, (20, 16), n_trials=20)
    assert emd(a, b) >= emd(a, b, ground="euclidean")


def bad_input_cases():
    x, y = grid_edges((3, 4))
    good = np.ones((3, 4))
    other_grid = Histogram2D(np.ones((3, 4), np.int64), *grid_edges((3, 4), extent=(0, 1, 0, 1)))
    nan, negative, infinite = good.copy(), good.copy(), good.copy()
    nan[1, 2], negative[0, 3], infinite[2, 0] = np.nan, -1.0, np.inf
    hist = Histogram2D(np.ones((3, 4), np.int64), x, y)
    return [
        ((hist, other_grid), {}, "different grids"),
        ((good, np.ones((4, 3))), {"cell_size": (1, 1)}, "same grid shape"),
        ((good, np.zeros((3, 4))), {"cell_size": (1, 1)}, r"b: the histogram is empty"),
        ((np.zeros((3, 4)), good), {"cell_size": (1, 1)}, r"a: the histogram is empty"),
        ((good, nan), {"cell_size": (1, 1)}, r"b: counts must be finite.*cell \(1, 2\) = nan"),
        ((negative, good), {"cell_size": (1, 1)}, r"a: counts must be .*cell \(0, 3\) = -1"),
        ((good, infinite), {"cell_size": (1, 1)}, r"cell \(2, 0\) = inf"),
        ((good, good), {}, "cell_size: required"),
        ((good, good), {"cell_size": (0, 1)}, "positive finite"),
        ((good, good), {"cell_size": "ab"}, r"cell_size: expected \(dx, dy\)"),
        ((hist, hist), {"cell_size": (1, 1)}, "contradicts"),
        ((good, good), {"cell_size": (1, 1), "ground": "L2"}, "ground: expected one of"),
        ((np.ones(4), np.ones(4)), {"cell_size": (1, 1)}, "non-empty 2-D array"),
        ((good, [["x"] * 4] * 3), {"cell_size": (1, 1)}, "b: expected a 2-D array"),
    ]


@pytest.mark.parametrize(("args", "kwargs", "message"), bad_input_cases())
def test_bad_inputs_raise_input_error(args, kwargs, message):
    with pytest.raises(InputError, match=message):
        emd(*args, **kwargs)


def test_pot_stopping_early_is_an_error(monkeypatch):
    def stopped(*args, **kwargs):
        return 0.5, {"result_code": 3, "warning": "numItermax reached before optimality."}

    monkeypatch.setattr(ot, "emd2", stopped)
    a, b = np.eye(3), np.ones((3, 3))
    with pytest.raises(_gridflow.EMDSolverError, match="numItermax reached"):
        emd(a, b, ground="euclidean", cell_size=(1, 1))


def test_network_simplex_reports_its_pivot_limit(monkeypatch):
    a = synthetic_histogram(40, (16, 16), n_trials=10).counts.astype(float)
    supply = (a / a.sum() - 1 / a.size).ravel()
    mask = _gridflow._comb_tree(16, 16)
    *_, status = _gridflow._network_simplex(supply, mask, 16, 16, 1.0, 1.0, 0)
    assert status == _gridflow.PIVOT_LIMIT
    monkeypatch.setattr(
        _gridflow, "_network_simplex", lambda *args: (np.nan, None, _gridflow.PIVOT_LIMIT)
    )
    with pytest.raises(_gridflow.EMDSolverError, match="status 1"):
        _gridflow.grid_l1_transport(supply.reshape(16, 16), 1.0, 1.0)
