"""K-means (sum-of-squared-error) clustering, batched over many small point sets.

The gap statistic runs k-means on the observed points and on every reference set, each with
several starts. For the study's sizes (tens of points, k <= 3) a Python-level fit per set is
dominated by call overhead, so :func:`batch_kmeans` seeds every start of every set in one
array computation (k-means++), then runs each start's Lloyd iterations and single-point
transfers (Hartigan's rule, until no transfer lowers the SSE) as compiled loops.

Difference from R's ``kmeans`` (Hartigan–Wong, the algorithm ``cluster::clusGap`` calls):
the result of each start is, like Hartigan–Wong's, a partition that no single-point transfer
improves, but the starts (k-means++ here, random rows in R) and the path to it differ, so
when the data have several such local optima the two can end in different ones. With ten
starts both find the same best partition on the oracle data sets in the tests; a result can
differ only when the best of all starts is still a local optimum.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from papa_analysis.errors import InputError
from papa_analysis.inputs import RandomState, check_integer, check_random_state, is_integer
from papa_analysis.jit import njit_cached

#: Lloyd iterations before giving up on a start that still changes assignments.
MAX_ITER = 100


@dataclass(frozen=True)
class KMeansFit:
    """Best of several k-means starts for each of ``S`` point sets.

    Attributes
    ----------
    labels : numpy.ndarray of int, shape (S, n)
        Cluster index (0 .. k-1) of every point.
    centres : numpy.ndarray, shape (S, k, p)
        Cluster means.
    sse : numpy.ndarray, shape (S,)
        Within-cluster sum of squared Euclidean distances to the centres.
    """

    labels: npt.NDArray[np.intp]
    centres: npt.NDArray[np.float64]
    sse: npt.NDArray[np.float64]


def batch_kmeans(
    sets: npt.NDArray[np.float64], k: int, *, n_init: int, rng: np.random.Generator
) -> KMeansFit:
    """Fit k-means with ``n_init`` k-means++ starts to each point set at once.

    Parameters
    ----------
    sets : numpy.ndarray, shape (S, n, p)
        ``S`` point sets of ``n`` points in ``p`` dimensions (finite values; the caller checks).
    k : int
        Number of clusters, ``1 <= k <= n``. Each set needs at least ``k`` distinct points
        for every cluster to be non-empty; otherwise some clusters stay empty.
    n_init : int
        Starts per set; the start with the smallest SSE is kept.
    rng : numpy.random.Generator
        Source of the seeding draws.

    Returns
    -------
    KMeansFit
        The best start of each set.

    Raises
    ------
    InputError
        If ``k`` is not between 1 and ``n``.

    Examples
    --------
    >>> pts = np.array([[[0.0, 0.0], [0.0, 1.0], [10.0, 0.0], [10.0, 1.0]]])
    >>> fit = batch_kmeans(pts, 2, n_init=5, rng=np.random.default_rng(0))
    >>> float(fit.sse[0])
    1.0
    """
    n_sets, n, _ = sets.shape
    if not 1 <= k <= n:
        raise InputError(f"batch_kmeans: k must be between 1 and n = {n}, got {k}")
    # every start of every set is one row of the batch: set s, start r -> row s * n_init + r
    points = np.repeat(sets, n_init, axis=0)
    centres = _kmeanspp(points, k, rng)
    labels = np.empty(points.shape[:2], dtype=np.intp)
    _refine(np.ascontiguousarray(points), centres, labels, MAX_ITER)
    centres = _cluster_means(points, labels, k, fallback=centres)
    # SSE of the final assignment about its cluster means (what W_k is made of)
    sse = np.take_along_axis(_sq_dist(points, centres), labels[:, :, None], axis=2)
    sse = sse[:, :, 0].sum(axis=1).reshape(n_sets, n_init)
    best = sse.argmin(axis=1) + np.arange(n_sets) * n_init
    return KMeansFit(labels=labels[best], centres=centres[best], sse=sse.min(axis=1))


def kmeans(
    points: npt.ArrayLike,
    k: int,
    *,
    n_init: int = 10,
    random_state: RandomState = None,
) -> KMeansFit:
    """Fit k-means to one point set (best of ``n_init`` k-means++ starts).

    Parameters
    ----------
    points : array_like, shape (n, p)
        Finite coordinates.
    k : int
        Number of clusters, at most the number of distinct points.
    n_init : int, default 10
        Starts; the one with the smallest SSE is kept.
    random_state : int, numpy.random.Generator, SeedSequence or None
        Seed of the starts.

    Returns
    -------
    KMeansFit
        With ``S = 1``: ``labels[0]``, ``centres[0]``, ``sse[0]``.

    Raises
    ------
    InputError
        If ``points`` is not a finite 2-D array, or ``k`` is not between 1 and the number of
        distinct points, or ``n_init < 1``.

    Examples
    --------
    >>> fit = kmeans([[0, 0], [0, 1], [5, 0], [5, 1]], 2, random_state=1)
    >>> sorted(fit.centres[0][:, 0].tolist())
    [0.0, 5.0]
    """
    x = as_point_array(points, "kmeans: points")
    n_distinct = len(np.unique(x, axis=0))
    if not (is_integer(k) and 1 <= k <= n_distinct):
        raise InputError(
            f"kmeans: k must be an integer between 1 and the number of distinct points "
            f"({n_distinct}), got {k!r}"
        )
    check_n_init(n_init, "kmeans")
    return batch_kmeans(x[None], int(k), n_init=n_init, rng=check_random_state(random_state))


def as_point_array(points: npt.ArrayLike, what: str) -> npt.NDArray[np.float64]:
    """Check and convert a point set (shared by the clustering functions).

    Parameters
    ----------
    points : array_like, shape (n, p)
        Coordinates, one point per row.
    what : str
        Name of the argument, for messages (e.g. ``"gap_statistic: X"``).

    Returns
    -------
    numpy.ndarray, shape (n, p)
        Float copy (or view) of ``points``.

    Raises
    ------
    InputError
        If ``points`` is not numeric, not 2-D with n, p >= 1, or has NaN or infinite values.

    Examples
    --------
    >>> as_point_array([[0, 1], [2, 3]], "X").dtype
    dtype('float64')
    """
    try:
        x = np.asarray(points, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f"{what} must be numeric (n_points x n_dims): {exc}") from None
    if x.ndim != 2 or x.shape[0] < 1 or x.shape[1] < 1:
        hint = " (for one dimension use X.reshape(-1, 1))" if x.ndim == 1 else ""
        raise InputError(
            f"{what} must be a 2-D array of shape (n_points >= 1, n_dims >= 1); "
            f"got shape {x.shape}{hint}"
        )
    bad = np.flatnonzero(~np.isfinite(x).all(axis=1))
    if bad.size:
        raise InputError(
            f"{what} has missing or infinite values in rows {bad[:10].tolist()}"
            f"{' ...' if bad.size > 10 else ''} ({bad.size} rows); drop or impute them first"
        )
    return x


def check_n_init(n_init: int, where: str) -> None:
    """Check the number of k-means starts.

    Parameters
    ----------
    n_init : int
        Starts per fit.
    where : str
        Calling function, for the message.

    Raises
    ------
    InputError
        Unless ``n_init`` is an integer >= 1.

    Examples
    --------
    >>> check_n_init(10, "kmeans")
    """
    check_integer(n_init, f"{where}: n_init", minimum=1)


def _sq_dist(points: np.ndarray, centres: np.ndarray) -> np.ndarray:
    """Squared distances, shape (M, n, k), from points (M, n, p) to centres (M, k, p)."""
    out = np.zeros((points.shape[0], points.shape[1], centres.shape[1]))
    for d in range(points.shape[2]):  # p is small: avoids an (M, n, k, p) temporary
        out += (points[:, :, d, None] - centres[:, None, :, d]) ** 2
    return out


def _cluster_means(
    points: np.ndarray, labels: np.ndarray, k: int, *, fallback: np.ndarray
) -> np.ndarray:
    onehot = (labels[:, :, None] == np.arange(k)).astype(float)
    counts = onehot.sum(axis=1)
    sums = onehot.transpose(0, 2, 1) @ points
    # an emptied cluster keeps its previous centre; that start then simply loses on SSE
    with np.errstate(invalid="ignore", divide="ignore"):
        means = sums / counts[:, :, None]
    return np.where(counts[:, :, None] > 0, means, fallback)


@njit_cached
def _assign(x: np.ndarray, centres: np.ndarray, labels: np.ndarray) -> bool:
    """Nearest centre of every point (first on ties, as ``argmin``); True if any changed."""
    n, p = x.shape
    changed = False
    for i in range(n):
        best, best_d = 0, np.inf
        for b in range(centres.shape[0]):
            d = 0.0
            for j in range(p):
                d += (x[i, j] - centres[b, j]) ** 2
            if d < best_d:
                best, best_d = b, d
        if labels[i] != best:
            labels[i] = best
            changed = True
    return changed


@njit_cached
def _means(x: np.ndarray, labels: np.ndarray, out: np.ndarray, empty: float) -> np.ndarray:
    """Cluster means into ``out`` (k, p); a cluster without points keeps ``out`` when
    ``empty`` is NaN, else gets ``empty`` in every coordinate. Returns the counts."""
    k, p = out.shape
    counts = np.zeros(k)
    sums = np.zeros((k, p))
    for i in range(x.shape[0]):
        counts[labels[i]] += 1.0
        for j in range(p):
            sums[labels[i], j] += x[i, j]
    for b in range(k):
        for j in range(p):
            if counts[b] > 0:
                out[b, j] = sums[b, j] / counts[b]
            elif not np.isnan(empty):
                out[b, j] = empty
    return counts


@njit_cached
def _lloyd(x: np.ndarray, centres: np.ndarray, labels: np.ndarray, max_iter: int) -> None:
    """Lloyd iterations from ``centres`` (updated in place) until no assignment changes."""
    labels[:] = -1
    _assign(x, centres, labels)
    for _ in range(max_iter):
        # an emptied cluster keeps its previous centre; that start then simply loses on SSE
        _means(x, labels, centres, np.nan)
        if not _assign(x, centres, labels):
            break


@njit_cached
def _single_transfers(x: np.ndarray, labels: np.ndarray, k: int) -> None:
    """Move single points between clusters while a move lowers the SSE (Hartigan's rule).

    Moving point x from cluster a (n_a points) to b changes the SSE by
    ``n_b / (n_b + 1) |x - c_b|^2 - n_a / (n_a - 1) |x - c_a|^2``. Each round applies the
    single most improving move; a cluster is never emptied. The result is stable under
    single transfers, as a Hartigan–Wong optimum is (and hence under Lloyd steps too),
    which a Lloyd fixed point need not be.
    """
    n, p = x.shape
    centres = np.zeros((k, p))
    d2 = np.empty(k)
    tol = 0.0
    for step in range(50 * n):  # every move lowers the SSE strictly: the bound is never reached
        counts = _means(x, labels, centres, 0.0)
        best_gain, best_i, best_b = np.inf, 0, 0
        own_total = 0.0
        for i in range(n):
            for b in range(k):
                d = 0.0
                for j in range(p):
                    d += (x[i, j] - centres[b, j]) ** 2
                d2[b] = d
            a = labels[i]
            own_total += d2[a]
            n_own = counts[a]
            removal = n_own / (n_own - 1) * d2[a] if n_own > 1 else -np.inf
            for b in range(k):
                if b != a:
                    gain = counts[b] / (counts[b] + 1) * d2[b] - removal
                    if gain < best_gain:
                        best_gain, best_i, best_b = gain, i, b
        if step == 0:  # gains below rounding noise would never end
            tol = 1e-12 * own_total
        if not best_gain < -tol:
            break
        labels[best_i] = best_b


@njit_cached
def _refine(points: np.ndarray, centres: np.ndarray, labels: np.ndarray, max_iter: int) -> None:
    """Lloyd, then single transfers, for every row of the batch (``centres`` updated)."""
    for m in range(points.shape[0]):
        _lloyd(points[m], centres[m], labels[m], max_iter)
        _single_transfers(points[m], labels[m], centres.shape[1])


def _kmeanspp(points: np.ndarray, k: int, rng: np.random.Generator) -> np.ndarray:
    """k-means++ seeding (Arthur & Vassilvitskii 2007) for every row of the batch."""
    m, n, _ = points.shape
    rows = np.arange(m)
    chosen = [rng.integers(n, size=m)]
    d2 = ((points - points[rows, chosen[0]][:, None, :]) ** 2).sum(axis=2)
    for _ in range(1, k):
        cum = np.cumsum(d2, axis=1)
        u = rng.random(m) * cum[:, -1]
        # first index whose cumulative weight exceeds u: never a point of weight zero
        idx = np.minimum((cum <= u[:, None]).sum(axis=1), n - 1)
        chosen.append(idx)
        d2 = np.minimum(d2, ((points - points[rows, idx][:, None, :]) ** 2).sum(axis=2))
    return np.stack([points[rows, c] for c in chosen], axis=1)
