"""Exact min-cost flow on the 4-neighbour grid graph (the EMD with city-block ground distance).

The earth mover's distance between two histograms on a regular grid with city-block (L1)
ground distance equals the minimum cost of a flow on the grid graph whose arcs join
4-neighbours, cost the cell width (along x) or height (along y), and have no capacity
(Ling & Okada, 2007). This module solves that sparse problem with a primal network simplex:

* the basis is a spanning tree of the grid graph; a node's parent is one of its four
  neighbours, so the tree needs only parent pointers (children are the neighbours whose parent
  is the node) and every arc is named by (node, direction);
* strongly feasible trees and Cunningham's leaving-arc rule prevent cycling on degenerate
  pivots; entering arcs are chosen by block search (the most negative reduced cost in blocks of
  sqrt(number of arcs) / 2 arcs, which measured faster than sqrt and 2 sqrt);
* the starting tree comes from the optimal tree one level coarser (2 x 2 cells merged): the
  coarse tree's edges become one fine edge across each block boundary, the cells in a block
  are joined inside it. The coarsest level starts from a comb (every row along x, one column
  along y). This multiscale start cuts the number of pivots several-fold.

Optimality is certified at the end of every level: potentials are recomputed from the tree
from scratch and every arc's reduced cost is checked; the cost is recomputed from the final
basis, so rounding from the incremental updates does not accumulate into the result.
"""

from __future__ import annotations

import numpy as np

from papa_analysis.jit import njit_cached


class EMDSolverError(RuntimeError):
    """An exact transport solver stopped without a certified optimum."""


#: Status codes returned by :func:`_network_simplex`.
OK, PIVOT_LIMIT, BROKEN_TREE = 0, 1, 2

#: Grids with at most this many cells are solved directly, from a comb.
_COARSEST_CELLS = 64


@njit_cached(inline="always")
def _neighbour(k: int, d: int, nx: int, ny: int) -> int:
    """Node next to ``k`` in direction ``d`` (0: +x, 1: -x, 2: +y, 3: -y), -1 off the grid."""
    ix = k // ny
    iy = k - ix * ny
    if d == 0:
        return k + ny if ix + 1 < nx else -1
    if d == 1:
        return k - ny if ix > 0 else -1
    if d == 2:
        return k + 1 if iy + 1 < ny else -1
    return k - 1 if iy > 0 else -1


@njit_cached
def _neighbour_table(nx: int, ny: int) -> np.ndarray:
    """``table[4 * k + d]`` is :func:`_neighbour` ``(k, d)``: no division in the hot loops."""
    table = np.empty(4 * nx * ny, np.int64)
    for k in range(nx * ny):
        for d in range(4):
            table[4 * k + d] = _neighbour(k, d, nx, ny)
    return table


@njit_cached
def _add_edge(mask: np.ndarray, k: int, d: int, nx: int, ny: int) -> None:
    mask[k] |= 1 << d
    mask[_neighbour(k, d, nx, ny)] |= 1 << (d ^ 1)


@njit_cached
def _comb_tree(nx: int, ny: int) -> np.ndarray:
    """Edge mask of a comb: every row along x, joined by the middle column along y."""
    mask = np.zeros(nx * ny, np.uint8)
    middle = nx // 2
    for ix in range(nx):
        for iy in range(ny):
            k = ix * ny + iy
            if ix + 1 < nx:
                _add_edge(mask, k, 0, nx, ny)
            if ix == middle and iy + 1 < ny:
                _add_edge(mask, k, 2, nx, ny)
    return mask


@njit_cached
def _refined_tree(coarse_parent: np.ndarray, cny: int, nx: int, ny: int) -> np.ndarray:
    """Edge mask of a fine spanning tree that follows a tree on the 2 x 2-coarsened grid."""
    mask = np.zeros(nx * ny, np.uint8)
    for ix in range(nx):
        for iy in range(ny):
            # inside a block: odd rows hang on the cell below, odd columns on the cell left
            if iy % 2 == 1:
                _add_edge(mask, ix * ny + iy, 3, nx, ny)
            elif ix % 2 == 1:
                _add_edge(mask, ix * ny + iy, 1, nx, ny)
    for c in range(coarse_parent.size):
        p = coarse_parent[c]
        if p < 0:
            continue
        low = min(c, p)
        cx = low // cny
        cy = low - cx * cny
        if abs(p - c) == cny:  # neighbours along x
            _add_edge(mask, (2 * cx + 1) * ny + 2 * cy, 0, nx, ny)
        else:
            _add_edge(mask, (2 * cx) * ny + 2 * cy + 1, 2, nx, ny)
    return mask


@njit_cached
def _edge_cost(k: int, p: int, ny: int, dx: float, dy: float) -> float:
    return dx if abs(p - k) == ny else dy


@njit_cached
def _preorder(parent: np.ndarray, root: int, table: np.ndarray, order: np.ndarray) -> int:
    """Fill ``order`` with the tree's nodes, parents before children; return how many."""
    order[0] = root
    head, tail = 0, 1
    while head < tail:
        k = order[head]
        head += 1
        for d in range(4):
            j = table[4 * k + d]
            if j >= 0 and parent[j] == k:
                order[tail] = j
                tail += 1
    return tail


@njit_cached
def _tree_flows(
    supply: np.ndarray, parent: np.ndarray, order: np.ndarray, ny: int, dx: float, dy: float
) -> tuple[np.ndarray, float]:
    """Signed flow up each tree arc (the supply below it) and the cost of the tree solution."""
    below = supply.copy()
    cost = 0.0
    for i in range(supply.size - 1, 0, -1):
        k = order[i]
        below[parent[k]] += below[k]
        cost += abs(below[k]) * _edge_cost(k, parent[k], ny, dx, dy)
    return below, cost


@njit_cached
def _potentials(
    parent: np.ndarray,
    order: np.ndarray,
    up: np.ndarray,
    ny: int,
    dx: float,
    dy: float,
    pi: np.ndarray,
    depth: np.ndarray,
) -> None:
    """Potentials making every tree arc's reduced cost ``cost + pi[tail] - pi[head]`` zero.

    The tree arc at node ``k`` joins ``k`` and ``parent[k]``; ``up[k]`` says it points to the
    parent. Orientation, not the sign of a recomputed flow, decides: a zero flow may differ
    from zero by rounding, and flipping its arc would break strong feasibility.
    """
    pi[order[0]] = 0.0
    depth[order[0]] = 0
    for i in range(1, order.size):
        k = order[i]
        p = parent[k]
        c = _edge_cost(k, p, ny, dx, dy)
        pi[k] = pi[p] - c if up[k] else pi[p] + c
        depth[k] = depth[p] + 1


@njit_cached
def _network_simplex(
    supply: np.ndarray, mask: np.ndarray, nx: int, ny: int, dx: float, dy: float, max_pivots: int
) -> tuple[float, np.ndarray, int]:
    """Minimum-cost flow for ``supply`` (sums to 0) starting from the tree in ``mask``.

    Returns the optimal cost, the optimal tree as parent pointers and a status code.
    """
    n = nx * ny
    table = _neighbour_table(nx, ny)
    root = (nx // 2) * ny + ny // 2
    parent = np.full(n, -2, np.int64)
    parent[root] = -1
    order = np.empty(n, np.int64)
    order[0] = root
    head, tail = 0, 1
    while head < tail:
        k = order[head]
        head += 1
        for d in range(4):
            if mask[k] & (1 << d):
                j = table[4 * k + d]
                if parent[j] == -2:
                    parent[j] = k
                    order[tail] = j
                    tail += 1
    if tail != n:
        return np.nan, parent, BROKEN_TREE
    below, _ = _tree_flows(supply, parent, order, ny, dx, dy)
    # zero flows point away from the root: the starting tree is strongly feasible
    up = (below > 0).astype(np.uint8)
    flow = np.abs(below)
    pi = np.zeros(n, np.float64)
    depth = np.zeros(n, np.int64)
    _potentials(parent, order, up, ny, dx, dy, pi, depth)
    stack = np.empty(n, np.int64)
    eps = 1e-11 * min(dx, dy)
    n_arcs = 4 * n
    block = max(16, int(0.5 * np.sqrt(n_arcs)))
    start = 0
    pivots = 0
    while True:
        while True:
            # block search: the most negative reduced cost within the first block that has one
            best, u, v = -eps, -1, -1
            seen = 0
            for t in range(n_arcs):
                a = start + t
                if a >= n_arcs:
                    a -= n_arcs
                j = table[a]
                if j >= 0:
                    k = a >> 2
                    rc = (dx if a & 3 < 2 else dy) + pi[k] - pi[j]
                    if rc < best:
                        best, u, v = rc, k, j
                seen += 1
                if seen == block:
                    if u >= 0:
                        start = a + 1 if a + 1 < n_arcs else 0
                        break
                    seen = 0
            if u < 0:
                break
            if pivots >= max_pivots:
                return np.nan, parent, PIVOT_LIMIT
            pivots += 1
            # the cycle: entering arc u -> v, tree path v -> join -> u
            a, b = u, v
            while a != b:
                if depth[a] >= depth[b]:
                    a = parent[a]
                else:
                    b = parent[b]
            join = a
            # Cunningham: the last blocking arc met when walking the cycle from the join in
            # the direction of the entering arc (join -> u, u -> v, v -> join)
            delta, leave, on_v_side = np.inf, -1, False
            w = u
            while w != join:
                if up[w] and flow[w] < delta:
                    delta, leave = flow[w], w
                w = parent[w]
            w = v
            while w != join:
                if not up[w] and flow[w] <= delta:
                    delta, leave, on_v_side = flow[w], w, True
                w = parent[w]
            if leave < 0:
                return np.nan, parent, BROKEN_TREE
            if delta > 0:
                w = u
                while w != join:
                    flow[w] += -delta if up[w] else delta
                    w = parent[w]
                w = v
                while w != join:
                    flow[w] += delta if up[w] else -delta
                    w = parent[w]
            # re-hang the subtree cut off by the leaving arc on the entering arc, reversing
            # the tree path from its new root to the leaving arc
            if on_v_side:
                prev, cur, new_up, shift = u, v, 0, best
            else:
                prev, cur, new_up, shift = v, u, 1, -best
            sub = cur
            new_flow = delta
            while True:
                nxt, old_up, old_flow = parent[cur], up[cur], flow[cur]
                parent[cur], up[cur], flow[cur] = prev, new_up, new_flow
                if cur == leave:
                    break
                new_up, new_flow = 1 - old_up, old_flow
                prev, cur = cur, nxt
            stack[0] = sub
            top = 1
            while top > 0:
                top -= 1
                k = stack[top]
                pi[k] += shift
                depth[k] = depth[parent[k]] + 1
                for d in range(4):
                    j = table[4 * k + d]
                    if j >= 0 and parent[j] == k:
                        stack[top] = j
                        top += 1
        # certify with potentials recomputed from scratch; continue if rounding hid an arc
        if _preorder(parent, root, table, order) != n:
            return np.nan, parent, BROKEN_TREE
        _potentials(parent, order, up, ny, dx, dy, pi, depth)
        optimal = True
        for a in range(n_arcs):
            j = table[a]
            if j >= 0 and (dx if a & 3 < 2 else dy) + pi[a >> 2] - pi[j] < -eps:
                optimal = False
                break
        if optimal:
            return _tree_flows(supply, parent, order, ny, dx, dy)[1], parent, OK


def _coarsen(supply: np.ndarray) -> np.ndarray:
    """Sum 2 x 2 blocks of cells (a last odd row or column forms blocks of its own)."""
    nx, ny = supply.shape
    padded = np.pad(supply, ((0, nx % 2), (0, ny % 2)))
    return padded.reshape(padded.shape[0] // 2, 2, padded.shape[1] // 2, 2).sum(axis=(1, 3))


def grid_l1_transport(supply: np.ndarray, dx: float, dy: float) -> float:
    """Minimum cost of moving ``supply`` (> 0 sources, < 0 sinks) to zero on the grid.

    Parameters
    ----------
    supply : numpy.ndarray
        Net mass per cell, shape ``(nx, ny)``, summing to zero.
    dx, dy : float
        Cost of moving one unit of mass one cell along x and along y.

    Returns
    -------
    float
        The optimal cost.

    Raises
    ------
    EMDSolverError
        If the solver stops without a certified optimum (a defect, never expected).
    """
    levels = [np.ascontiguousarray(supply, dtype=np.float64)]
    while levels[-1].size > _COARSEST_CELLS:
        levels.append(_coarsen(levels[-1]))
    coarsest = levels[-1]
    mask = _comb_tree(*coarsest.shape)
    cost = 0.0
    for depth in range(len(levels) - 1, -1, -1):
        level = levels[depth]
        nx, ny = level.shape
        scale = float(2**depth)
        cost, parent, status = _network_simplex(
            level.ravel(), mask, nx, ny, dx * scale, dy * scale, 1000 * level.size + 100_000
        )
        if status != OK:
            raise EMDSolverError(
                f"grid min-cost flow failed on a {nx} x {ny} level (status {status}); "
                "please report this with the two histograms"
            )
        if depth:
            mask = _refined_tree(parent, ny, *levels[depth - 1].shape)
    return float(cost)
