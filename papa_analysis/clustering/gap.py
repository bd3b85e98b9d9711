"""The gap statistic for the number of k-means clusters, as R ``cluster::clusGap`` computes it.

Definitions (Tibshirani, Walther & Hastie 2001; the conventions of ``clusGap`` 2.1.4):

* Dispersion ``W_k = 1/2 * sum_r D_r / n_r``, where cluster ``r`` has ``n_r`` points and
  ``D_r`` is the sum of ``d(i, j)^d_power`` over the *unordered* pairs ``i < j`` of the cluster
  (R's ``dist``). With ``d_power = 2``, ``D_r / n_r`` is the cluster's within sum of squares,
  so ``W_k = WSS_k / 2`` and ``log_w = log(WSS_k) - log 2``: half the paper's ``W_k`` (which
  sums ordered pairs). The constant cancels in the gap and its SD.
* ``k = 1`` is one cluster of all points (no clustering); ``k >= 2`` is k-means (see
  :mod:`papa_analysis.clustering.kmeans` for how it differs from R's Hartigan–Wong).
* Reference sets (``B = n_refs`` of them, ``n`` points each) are uniform over a box:
  ``"pca"`` (clusGap's ``spaceH0 = "scaledPCA"``): centre the data (no scaling), rotate onto
  the right singular vectors ``V``, take each rotated column's range, draw uniformly there,
  rotate back with ``V^T`` and add the mean; ``"original"``: the ranges of the raw columns.
* ``expected_log_w`` is the mean of the ``B`` reference ``log W_k``, ``sd_k`` their standard
  deviation (``n - 1`` denominator), ``gap = expected_log_w - log_w`` and
  ``s_k = sd_k * sqrt(1 + 1/B)`` (clusGap's ``SE.sim``).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import pandas as pd

from papa_analysis.clustering.kmeans import as_point_array, batch_kmeans, check_n_init
from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.inputs import (
    RandomState,
    check_integer,
    check_numbers,
    check_random_state,
    is_finite_number,
    require_columns,
)

REFERENCES: tuple[str, ...] = ("pca", "original")
#: The k-selection rules of R ``cluster::maxSE``.
RULES: tuple[str, ...] = ("globalmax", "firstmax", "Tibs2001SEmax", "firstSEmax", "globalSEmax")
#: Array elements (doubles) one vectorised step may hold; bounds memory for large inputs.
_CHUNK_ELEMENTS = 1 << 22


def gap_statistic(
    X: npt.ArrayLike,
    k_max: int = 3,
    n_refs: int = 100,
    reference: str = "pca",
    d_power: float = 2,
    n_init: int = 10,
    random_state: RandomState = None,
) -> pd.DataFrame:
    """Gap statistic for ``k = 1 .. k_max`` k-means clusters of the points ``X``.

    Parameters
    ----------
    X : array_like or pandas.DataFrame, shape (n, p)
        Points, one per row, finite coordinates (every column of a DataFrame is used).
    k_max : int, default 3
        Largest number of clusters, >= 1.
    n_refs : int, default 100
        Number ``B`` of uniform reference sets, >= 2.
    reference : {"pca", "original"}, default "pca"
        Box of the reference distribution: over the principal components of the centred
        data (clusGap ``spaceH0 = "scaledPCA"``) or over the original columns' ranges.
    d_power : float, default 2
        Power of the Euclidean distances summed into ``W_k``; 2 is the sum of squares of
        Tibshirani et al. (clusGap's default is 1).
    n_init : int, default 10
        k-means starts per fit (R: ``nstart``).
    random_state : int, numpy.random.Generator or None
        Seed of the reference sets and k-means starts.

    Returns
    -------
    pandas.DataFrame
        One row per ``k`` (1 .. k_max):

        - ``k`` : number of clusters.
        - ``log_w`` : natural log of the data's ``W_k`` (see the module notes: with
          ``d_power = 2`` it is ``log(WSS) - log 2``, as clusGap's ``logW``).
        - ``expected_log_w`` : mean reference ``log W_k`` (clusGap ``E.logW``).
        - ``gap`` : ``expected_log_w - log_w``.
        - ``sd_k`` : SD of the reference ``log W_k`` (``n - 1`` denominator).
        - ``s_k`` : ``sd_k * sqrt(1 + 1/n_refs)`` (clusGap ``SE.sim``).
        - ``note`` : empty, or why the row's numbers are NaN: a gap needs ``W_k > 0``, i.e.
          ``k`` below the number ``m`` of distinct points (``k = m`` puts every location in
          its own cluster, ``W_k = 0``; ``k > m`` cannot be formed). So one point or
          identical points give NaN for every ``k``, and ``n`` distinct points give gaps for
          ``k < n`` only.

    Raises
    ------
    InputError
        If ``X`` is not a 2-D numeric array with at least one row, has NaN or infinite
        values, or an argument is out of range.

    References
    ----------
    Tibshirani, R., Walther, G. and Hastie, T. (2001). Estimating the number of clusters in a
    data set via the gap statistic. J. R. Statist. Soc. B 63(2), 411–423.
    Maechler, M. et al. R package ``cluster``, function ``clusGap``.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> pts = np.vstack([rng.normal(0, 0.05, (20, 2)), rng.normal(1, 0.05, (20, 2))])
    >>> g = gap_statistic(pts, k_max=3, n_refs=50, random_state=1)
    >>> choose_k(g, "firstSEmax")
    2
    """
    x = as_point_array(X, "gap_statistic: X")
    check_integer(k_max, "gap_statistic: k_max", minimum=1)
    check_integer(n_refs, "gap_statistic: n_refs", minimum=2)
    check_n_init(n_init, "gap_statistic")
    if reference not in REFERENCES:
        raise InputError(
            f"gap_statistic: reference must be one of {list(REFERENCES)}, got {reference!r}"
        )
    if not (is_finite_number(d_power) and d_power > 0):
        raise InputError(f"gap_statistic: d_power must be a positive number, got {d_power!r}")
    rng = check_random_state(random_state)
    n_distinct = len(np.unique(x, axis=0))
    ks = np.arange(1, k_max + 1)
    defined = [int(k) for k in ks if k < n_distinct]

    log_w = np.full(k_max, np.nan)
    ref_log_w = np.full((n_refs, k_max), np.nan)
    for k in defined:
        log_w[k - 1] = np.log(_dispersion(x[None], k, d_power, n_init, rng)[0])
    if defined:
        refs = _reference_sets(x, n_refs, reference, rng)
        for k in defined:
            ref_log_w[:, k - 1] = np.log(_dispersion(refs, k, d_power, n_init, rng))

    with np.errstate(invalid="ignore"):
        expected = ref_log_w.mean(axis=0)
        sd = ref_log_w.std(axis=0, ddof=1)
    notes = [_undefined_note(int(k), n_distinct) for k in ks]
    return pd.DataFrame(
        {
            "k": ks,
            "log_w": log_w,
            "expected_log_w": expected,
            "gap": expected - log_w,
            "sd_k": sd,
            "s_k": sd * np.sqrt(1 + 1 / n_refs),
            "note": notes,
        }
    )


def max_se(
    f: npt.ArrayLike, se: npt.ArrayLike, rule: str = "firstSEmax", se_factor: float = 1
) -> int:
    """Position (1-based ``k``) of the maximum of ``f`` under a 1-SE rule, as R ``maxSE``.

    Parameters
    ----------
    f : array_like, length K >= 1
        Values (gaps) for k = 1 .. K.
    se : array_like, length K
        Their standard errors (``s_k``), >= 0.
    rule : str, default "firstSEmax"
        One of :data:`RULES` (R's ``method``), with ``s = se_factor * se``:

        - ``globalmax``: the first k of the largest ``f``.
        - ``firstmax``: the first local maximum, the smallest k with ``f[k+1] <= f[k]``
          (K when ``f`` only increases).
        - ``Tibs2001SEmax``: the smallest k with ``f[k] >= f[k+1] - s[k+1]`` (K if none).
        - ``firstSEmax``: the smallest k whose ``f[k] >= f[m] - s[m]``, m the firstmax k.
        - ``globalSEmax``: the same with m the globalmax k.
    se_factor : float, default 1
        Multiplier of ``se`` (the "f S.E." rule), >= 0.

    Returns
    -------
    int
        The chosen k (1 .. K).

    Raises
    ------
    InputError
        If the lengths differ, a value is not finite, ``se < 0``, ``se_factor < 0`` or the
        rule is unknown.

    References
    ----------
    Maechler, M. et al. R package ``cluster``, function ``maxSE``.

    Examples
    --------
    >>> fk = [2, 3, 5, 4, 7, 8, 5, 4]
    >>> sk = [0.5, 0.5, 1, 0.5, 0.5, 1.5, 0.5, 0.5]
    >>> max_se(fk, sk, "firstmax"), max_se(fk, sk, "globalmax"), max_se(fk, sk, "globalSEmax")
    (3, 6, 5)
    """
    fv = np.asarray(check_numbers(f, "max_se: f"))
    sv = np.asarray(check_numbers(se, "max_se: se"))
    if fv.ndim != 1 or fv.size < 1 or fv.shape != sv.shape:
        raise InputError(
            f"max_se: f and se must be 1-D of the same length >= 1, got shapes "
            f"{fv.shape} and {sv.shape}"
        )
    if not (np.isfinite(fv).all() and np.isfinite(sv).all()):
        raise InputError(f"max_se: f and se must be finite, got f={fv.tolist()}, se={sv.tolist()}")
    if (sv < 0).any():
        raise InputError(f"max_se: se must be >= 0, got {sv.tolist()}")
    _check_rule(rule, se_factor, "max_se")
    s = se_factor * sv
    n_k = fv.size
    if rule == "globalmax":
        return int(np.argmax(fv)) + 1
    if rule == "Tibs2001SEmax":
        ok = fv[:-1] >= fv[1:] - s[1:]
        return int(np.argmax(ok)) + 1 if ok.any() else n_k
    decreasing = np.diff(fv) <= 0
    first = int(np.argmax(decreasing)) + 1 if decreasing.any() else n_k
    if rule == "firstmax":
        return first
    peak = first if rule == "firstSEmax" else int(np.argmax(fv)) + 1
    within = fv[: peak - 1] >= fv[peak - 1] - s[peak - 1]
    return int(np.argmax(within)) + 1 if within.any() else peak


def choose_k(gaps: pd.DataFrame, rule: str = "globalmax", se_factor: float = 1) -> int:
    """Number of clusters chosen from one :func:`gap_statistic` table.

    Parameters
    ----------
    gaps : pandas.DataFrame
        Rows of one point set, with columns ``k``, ``gap`` and ``s_k``. Rows with an
        undefined (NaN) gap are left out; the rest must be ``k = 1 .. m``.
    rule : str, default "globalmax"
        One of :data:`RULES` (see :func:`max_se`); ``globalmax`` is the paper's "largest gap".
    se_factor : float, default 1
        Multiplier of ``s_k`` in the SE rules.

    Returns
    -------
    int
        The chosen ``k``.

    Raises
    ------
    InputError
        If ``rule`` is unknown, ``se_factor < 0``, columns are missing, ``k`` repeats, or the
        defined rows are not ``k = 1 .. m``.
    NotIdentifiableError
        If no row has a defined gap (e.g. one point, or all points identical).

    Examples
    --------
    >>> g = pd.DataFrame({"k": [1, 2, 3], "gap": [0.5, 0.9, 0.8], "s_k": [0.1, 0.1, 0.1]})
    >>> choose_k(g), choose_k(g, "Tibs2001SEmax")
    (2, 2)
    """
    _check_rule(rule, se_factor, "choose_k")
    require_columns(gaps, "choose_k: gaps (pass the output of gap_statistic)", ["k", "gap", "s_k"])
    if gaps["k"].duplicated().any():
        raise InputError(
            "choose_k: gaps has repeated k values; pass the rows of one point set "
            "(e.g. one group of a groupby)"
        )
    table = gaps.sort_values("k")
    defined = table[np.isfinite(table["gap"]) & np.isfinite(table["s_k"])]
    if defined.empty:
        notes = sorted(set(table.get("note", pd.Series(dtype=str)).dropna().astype(str)) - {""})
        raise NotIdentifiableError(
            "choose_k: no k has a defined gap" + (f" ({'; '.join(notes)})" if notes else "")
        )
    ks = defined["k"].to_numpy()
    if not np.array_equal(ks, np.arange(1, len(ks) + 1)):
        raise InputError(
            f"choose_k: the rows with a defined gap must be k = 1 .. m, got k = {ks.tolist()}"
        )
    return max_se(defined["gap"], defined["s_k"], rule, se_factor)


def _check_rule(rule: str, se_factor: float, where: str) -> None:
    """Refuse an unknown rule or a negative factor, naming the caller's own arguments."""
    if rule not in RULES:
        raise InputError(f"{where}: rule must be one of {list(RULES)}, got {rule!r}")
    if not (is_finite_number(se_factor) and se_factor >= 0):
        raise InputError(f"{where}: se_factor must be a number >= 0, got {se_factor!r}")


def _undefined_note(k: int, n_distinct: int) -> str:
    if k < n_distinct:
        return ""
    if k == n_distinct:
        return (
            f"W_k = 0: the points sit at {n_distinct} distinct location(s), one per cluster; "
            "the gap is undefined"
        )
    return f"fewer distinct points ({n_distinct}) than clusters"


def _reference_sets(
    x: np.ndarray, n_refs: int, reference: str, rng: np.random.Generator
) -> np.ndarray:
    """``n_refs`` uniform reference sets of ``len(x)`` points, shape (n_refs, n, p)."""
    centre = x.mean(axis=0)
    centred = x - centre
    if reference == "pca":
        rotation = np.linalg.svd(centred, full_matrices=False)[2].T  # p x min(n, p)
        frame = centred @ rotation
    else:
        frame = centred
    low, high = frame.min(axis=0), frame.max(axis=0)
    draws = low + (high - low) * rng.random((n_refs, *frame.shape))
    if reference == "pca":
        draws = draws @ rotation.T
    return draws + centre


def _dispersion(
    sets: np.ndarray, k: int, d_power: float, n_init: int, rng: np.random.Generator
) -> np.ndarray:
    """``W_k`` of each point set (shape (S, n, p)) after k-means, shape (S,)."""
    n_sets, n, p = sets.shape
    if k == 1:
        labels = np.zeros((n_sets, n), dtype=np.intp)
        wss = ((sets - sets.mean(axis=1, keepdims=True)) ** 2).sum(axis=(1, 2))
    else:
        per_set = n_init * n * k * p
        step = max(1, _CHUNK_ELEMENTS // per_set)
        fits = [
            batch_kmeans(sets[i : i + step], k, n_init=n_init, rng=rng)
            for i in range(0, n_sets, step)
        ]
        labels = np.concatenate([f.labels for f in fits])
        wss = np.concatenate([f.sse for f in fits])
    if d_power == 2:
        # sum_{i<j in r} d_ij^2 / n_r is cluster r's within sum of squares
        return 0.5 * wss
    return _pairwise_dispersion(sets, labels, k, d_power)


def _pairwise_dispersion(
    sets: np.ndarray, labels: np.ndarray, k: int, d_power: float
) -> np.ndarray:
    n_sets, n, _ = sets.shape
    step = max(1, _CHUNK_ELEMENTS // (n * n))
    out = np.empty(n_sets)
    for i in range(0, n_sets, step):
        pts, lab = sets[i : i + step], labels[i : i + step]
        sq = sum((pts[:, :, None, d] - pts[:, None, :, d]) ** 2 for d in range(pts.shape[2]))
        dpow = np.sqrt(sq) ** d_power
        onehot = (lab[:, :, None] == np.arange(k)).astype(float)
        # ordered pairs i != j of cluster r count each unordered pair twice
        pair_sums = 0.5 * ((dpow @ onehot) * onehot).sum(axis=1)
        counts = onehot.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            per_cluster = np.where(counts > 0, pair_sums / counts, 0.0)
        out[i : i + step] = 0.5 * per_cluster.sum(axis=1)
    return out
