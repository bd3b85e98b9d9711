"""Exact earth mover's distance between two histograms on the same grid.

Both histograms are scaled to unit mass, so the distance is the mean distance, in metres,
that the mass of one has to travel to take the shape of the other; cells are represented by
their centres.

Ground distances
----------------
``"cityblock"`` (default): ``|di| dx + |dj| dy`` between cells ``di`` columns and ``dj`` rows
apart. This is the paper's picture of dirt moved only between adjacent piles: the optimal
transport equals a minimum-cost flow on the grid graph joining 4-neighbours (Ling & Okada's
EMD-L1), solved exactly by a multiscale network simplex (:mod:`._gridflow`).

``"euclidean"``: ``sqrt((di dx)^2 + (dj dy)^2)``, solved exactly by POT's network simplex
(``ot.emd2``) on the non-empty cells only, after cancelling the mass both histograms share (a
metric ground distance never moves it). The iteration limit is raised and a solver that stops
early is an error, never a silently approximate answer. Its cost grows with the product of
the two supports: about 0.5 s per pair at 50 x 62, but 40 s and 1.8 GB at 150 x 133 on
trajectory-like signatures (about 6,000 cells gaining and 6,000 losing mass).

Choice of the city-block solver
-------------------------------
Measured with ``benchmarks/bench_emd.py`` on trajectory-like signatures (about 2,100 of
3,100 and 10,500 of 19,950 cells non-empty), one core of a shared 2-core machine, seconds per
pair at 50 x 62 / 150 x 133:

* POT's dense exact ``ot.emd2`` with the city-block cost matrix: 0.8-1.4 / 160-190 (5 GB);
* HiGHS dual simplex (``scipy.optimize.linprog(method="highs-ds")``) on the grid arcs:
  0.25-0.34 / 11;
* POT 0.9.7's sparse ``ot.emd2`` (it does take a sparse cost matrix) on the grid graph as a
  transport problem (each cell ships to itself and its 4 neighbours; masses + 1 so mass can
  pass through a cell): 0.023-0.09 / 0.39-1.2;
* this module's network simplex on the grid graph itself: 0.003-0.005 / 0.06-0.18.

All agree to 1e-11 relative or better. The ranges are the load of the shared machine.

References
----------
Rubner, Y., Tomasi, C. and Guibas, L. J. (2000). The earth mover's distance as a metric for
image retrieval. International Journal of Computer Vision 40(2), 99-121.

Ling, H. and Okada, K. (2007). An efficient earth mover's distance algorithm for robust
histogram comparison. IEEE Transactions on Pattern Analysis and Machine Intelligence 29(5),
840-853.
"""

from __future__ import annotations

import warnings
from collections.abc import Sequence

import numpy as np

from papa_analysis.errors import InputError
from papa_analysis.heatmaps._gridflow import EMDSolverError, grid_l1_transport
from papa_analysis.heatmaps.histogram import Histogram2D

GROUNDS: tuple[str, ...] = ("cityblock", "euclidean")

#: POT's status code for an optimal solution.
_POT_OPTIMAL = 1


def emd(
    a: Histogram2D | np.ndarray,
    b: Histogram2D | np.ndarray,
    *,
    ground: str = "cityblock",
    cell_size: Sequence[float] | None = None,
) -> float:
    """Earth mover's distance between two histograms of the same grid, in metres.

    Parameters
    ----------
    a, b : Histogram2D or array_like
        Non-negative, finite counts of shape ``(nx, ny)``, each with positive total; each is
        scaled to unit mass. Two :class:`Histogram2D` must have identical cell edges.
    ground : {"cityblock", "euclidean"}, default "cityblock"
        Ground distance between cell centres (see the module docstring).
    cell_size : (dx, dy), optional
        Cell width along x and y, m. Taken from the histograms when they are
        :class:`Histogram2D` (then it may only repeat their cell size); required for arrays.
        ``(1, 1)`` gives the distance in cells.

    Returns
    -------
    float
        The minimum, over all ways of moving ``a``'s unit mass onto ``b``'s, of the total
        mass times distance moved: the mean transport distance, m. It is a metric: zero for
        equal shapes, symmetric, and it obeys the triangle inequality.

    Raises
    ------
    InputError
        If the grids differ, a histogram is empty (zero total), has negative, missing or
        infinite counts, or an argument is malformed.
    EMDSolverError
        If a solver stops without a certified optimum (not expected).

    References
    ----------
    Ling, H. and Okada, K. (2007). An efficient earth mover's distance algorithm for robust
    histogram comparison. IEEE TPAMI 29(5), 840-853.

    Examples
    --------
    >>> a = np.zeros((3, 4)); a[0, 0] = 1
    >>> b = np.zeros((3, 4)); b[2, 3] = 1
    >>> emd(a, b, cell_size=(0.1, 0.2))  # 2 cells along x and 3 along y
    0.8
    >>> round(emd(a, b, ground="euclidean", cell_size=(1, 1)) ** 2, 9)
    13.0
    """
    if ground not in GROUNDS:
        raise InputError(f"ground: expected one of {list(GROUNDS)}, got {ground!r}")
    grid = _common_grid(a, b)
    p = unit_mass(a, "a")
    q = unit_mass(b, "b")
    if p.shape != q.shape:
        raise InputError(f"a and b must have the same grid shape, got {p.shape} and {q.shape}")
    dx, dy = _cell_size(grid, cell_size)
    return emd_unit_mass(p, q, dx, dy, ground)


def emd_unit_mass(p: np.ndarray, q: np.ndarray, dx: float, dy: float, ground: str) -> float:
    """EMD between two checked histograms already scaled to unit mass (no input checks)."""
    if ground == "cityblock":
        return grid_l1_transport(p - q, dx, dy)
    return _euclidean(p, q, dx, dy)


def unit_mass(counts: Histogram2D | np.ndarray, name: str) -> np.ndarray:
    """``counts`` as float64 scaled to total 1, after checking it is a valid histogram."""
    values = counts.counts if isinstance(counts, Histogram2D) else counts
    try:
        values = np.asarray(values, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(f"{name}: expected a 2-D array of counts, got {counts!r:.80}") from None
    if values.ndim != 2 or 0 in values.shape:
        raise InputError(f"{name}: expected a non-empty 2-D array of counts, got {values.shape}")
    bad = ~np.isfinite(values) | (values < 0)
    if bad.any():
        cell = tuple(int(i) for i in np.argwhere(bad)[0])
        raise InputError(
            f"{name}: counts must be finite and >= 0; {bad.sum()} cell(s) are not, the first "
            f"is cell {cell} = {values[cell]}"
        )
    total = values.sum()
    if total <= 0:
        raise InputError(
            f"{name}: the histogram is empty (zero total count); the EMD between unit masses "
            "needs at least one count"
        )
    return values / total


def _common_grid(a: object, b: object) -> Histogram2D | None:
    """The grid both histograms are on, if either carries one; raise if they differ."""
    grids = [h for h in (a, b) if isinstance(h, Histogram2D)]
    if len(grids) == 2 and not grids[0].same_grid(grids[1]):
        raise InputError(
            f"a and b are on different grids: {grids[0].shape} cells over {grids[0].extent} "
            f"and {grids[1].shape} cells over {grids[1].extent}"
        )
    return grids[0] if grids else None


def _cell_size(grid: Histogram2D | None, cell_size: Sequence[float] | None) -> tuple[float, float]:
    if cell_size is None:
        if grid is None:
            raise InputError("cell_size: required (dx, dy) in metres when a and b are arrays")
        return grid.cell_size
    try:
        dx, dy = (float(v) for v in cell_size)
    except (TypeError, ValueError):
        raise InputError(f"cell_size: expected (dx, dy) in metres, got {cell_size!r}") from None
    if not (np.isfinite([dx, dy]).all() and dx > 0 and dy > 0):
        raise InputError(f"cell_size: expected positive finite (dx, dy), got {cell_size!r}")
    if grid is not None and not np.allclose((dx, dy), grid.cell_size, rtol=1e-9, atol=0.0):
        raise InputError(
            f"cell_size: {(dx, dy)} contradicts the histograms' cell size {grid.cell_size}"
        )
    return dx, dy


def _euclidean(p: np.ndarray, q: np.ndarray, dx: float, dy: float) -> float:
    # Imported here: POT imports scikit-learn and scipy.stats (2 s), which drawing a heat map
    # or the city-block distance never need.
    import ot
    from scipy.spatial.distance import cdist

    diff = (p - q).ravel()
    sources, sinks = np.flatnonzero(diff > 0), np.flatnonzero(diff < 0)
    if sources.size == 0 or sinks.size == 0:
        return 0.0
    supply, demand = diff[sources], -diff[sinks]
    demand *= supply.sum() / demand.sum()  # remove the rounding left by the subtraction
    ny = p.shape[1]
    scale = np.array([dx, dy])
    source_xy = np.column_stack(np.divmod(sources, ny)) * scale
    sink_xy = np.column_stack(np.divmod(sinks, ny)) * scale
    cost_matrix = cdist(source_xy, sink_xy)
    max_iterations = 100 * sources.size * sinks.size + 1_000_000
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        cost, log = ot.emd2(supply, demand, cost_matrix, numItermax=max_iterations, log=True)
    messages = [str(w.message) for w in caught]
    if log["result_code"] != _POT_OPTIMAL or any("numItermax" in m for m in messages):
        raise EMDSolverError(
            f"POT's exact solver stopped without an optimum (status {log['result_code']}: "
            f"{log['warning'] or '; '.join(messages)}) on {sources.size} x {sinks.size} cells"
        )
    return float(cost)
