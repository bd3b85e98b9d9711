"""Where pairs pass: k-means + gap statistic on release points per pair and passing side.

Paper section 2.2.1: the release (pass) locations of each pair were analysed separately for
each side of the table that passed, with the gap statistic over k = 1, 2, 3 and a reference
distribution uniform over the principal components of the pass locations; the k of the
largest gap was taken as the number of pass locations (Figure 4 shows the mean gap per k and
side), and the passes of each side were summarised by their mean location, next to the
receiving actor's resting hand.

A pass is a trial with ``passed`` true; its side is ``pickup_side`` (the first holder, who
released the disc) and its location ``(release_x, release_y)``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.clustering.gap import RULES, choose_k, gap_statistic
from papa_analysis.clustering.kmeans import check_n_init, kmeans
from papa_analysis.coverage import no_block, sessions_without_phase, warn_left_out
from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.geometry import SIDES, TaskGeometry
from papa_analysis.inputs import RandomState, is_integer, require_columns
from papa_analysis.parallel import parallel_map, spawn_seeds
from papa_analysis.schema import STUDY_PHASES

_TRIAL_COLUMNS = ("session_id", "block", "trial", "passed", "pickup_side", "release_x", "release_y")


@dataclass(frozen=True)
class PassClusters:
    """Result of :func:`pass_location_clusters`; every table is tidy.

    Attributes
    ----------
    gaps : pandas.DataFrame
        One row per analysed (session, side) and k: ``session_id, side, n_passes`` and the
        columns of :func:`~papa_analysis.clustering.gap_statistic` (``k, log_w,
        expected_log_w, gap, sd_k, s_k, note``).
    choice : pandas.DataFrame
        One row per (session, side) with at least one pass: ``session_id, side, n_passes``,
        the chosen k under every rule of :data:`~papa_analysis.clustering.RULES` as
        ``k_<rule>`` (nullable integers; missing when the group was not analysed or no gap
        was defined) and ``note`` (empty, or why k is missing).
    centres : pandas.DataFrame
        One row per cluster of each analysed group, at the k of the chosen ``rule``:
        ``session_id, side, k`` (clusters in this solution), ``cluster`` (1 .. k, largest
        first), ``x, y`` (cluster mean, table frame, m) and ``n`` (passes in the cluster).
    rule : str
        The rule whose k the centres use.
    min_passes : int
        Groups with fewer passes were not analysed.
    """

    gaps: pd.DataFrame
    choice: pd.DataFrame
    centres: pd.DataFrame
    rule: str
    min_passes: int


def pass_location_clusters(
    trials: pd.DataFrame,
    *,
    blocks: pd.DataFrame | None = None,
    min_passes: int | None = None,
    k_max: int = 3,
    n_refs: int = 100,
    reference: str = "pca",
    rule: str = "globalmax",
    n_init: int = 10,
    random_state: RandomState = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> PassClusters:
    """Gap statistic and cluster centres of the pass locations of every pair and side.

    Parameters
    ----------
    trials : pandas.DataFrame
        The trials table with (at least) ``session_id, block, trial, passed, pickup_side,
        release_x, release_y``. Passes (``passed`` true) need a side and a finite release
        point.
    blocks : pandas.DataFrame, optional
        The blocks table; when given only trials of ``experimental`` blocks are used (the
        paper analysed the experimental blocks; practice included instructed passes).
    min_passes : int, optional
        Smallest number of passes for a (session, side) to be analysed. Default
        ``k_max + 1``: the gap for k needs ``W_k > 0``, i.e. more than k distinct points, so
        this is the fewest passes for which every k = 1 .. k_max can have a gap. Smaller
        groups appear in ``choice`` with a note; raise it for more stable choices.
    k_max : int, default 3
        Largest k (the paper: 3).
    n_refs : int, default 100
        Reference sets per group.
    reference : {"pca", "original"}, default "pca"
        Reference box (the paper: principal components).
    rule : str, default "globalmax"
        Rule whose k the centres use (the paper: the largest gap).
    n_init : int, default 10
        k-means starts.
    random_state : int, numpy.random.Generator, SeedSequence or None
        Root seed; group i (in (session_id, side) order) gets child stream i of
        :func:`~papa_analysis.parallel.spawn_seeds`, so results do not depend on ``jobs``.
    jobs, executor, progress : optional
        As :func:`~papa_analysis.parallel.parallel_map`, over groups; ``progress`` shows a
        bar.

    Returns
    -------
    PassClusters
        Tables ``gaps``, ``choice`` and ``centres`` (see :class:`PassClusters`).

    Raises
    ------
    InputError
        If a column is missing, ``passed`` is not boolean, a pass lacks its side or release
        point, a trial's block is not in ``blocks``, or an argument is out of range.

    References
    ----------
    Tibshirani, R., Walther, G. and Hastie, T. (2001). Estimating the number of clusters in a
    data set via the gap statistic. J. R. Statist. Soc. B 63(2), 411–423.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> trials = pd.DataFrame({
    ...     "session_id": "S01", "block": 1, "trial": np.arange(1, 21), "passed": True,
    ...     "pickup_side": "A", "release_x": rng.normal(0.3, 0.03, 20),
    ...     "release_y": rng.normal(0.6, 0.03, 20)})
    >>> res = pass_location_clusters(trials, n_refs=20, random_state=1)
    >>> res.choice[["session_id", "side", "n_passes", "k_globalmax"]].to_string(index=False)
    'session_id side  n_passes  k_globalmax\\n       S01    A        20            1'
    """
    if rule not in RULES:
        raise InputError(f"pass_location_clusters: rule must be one of {list(RULES)}, got {rule!r}")
    if not (is_integer(k_max) and k_max >= 1):
        raise InputError(f"pass_location_clusters: k_max must be an integer >= 1, got {k_max!r}")
    check_n_init(n_init, "pass_location_clusters")
    if min_passes is None:
        min_passes = int(k_max) + 1
    if not (is_integer(min_passes) and min_passes >= 1):
        raise InputError(
            f"pass_location_clusters: min_passes must be an integer >= 1, got {min_passes!r}"
        )
    passes = _passes(trials, blocks, "pass_location_clusters")
    groups = [
        (str(sid), str(side), g[["x", "y"]].to_numpy())
        for (sid, side), g in passes.groupby(["session_id", "side"], sort=True)
    ]
    seeds = spawn_seeds(random_state, len(groups))
    work = [
        (pts, seed, k_max, n_refs, reference, n_init, rule)
        for (_, _, pts), seed in zip(groups, seeds, strict=True)
        if len(pts) >= min_passes
    ]
    results = iter(
        parallel_map(
            _analyse_group,
            work,
            jobs=jobs,
            executor=executor,
            progress="gap statistic of pass locations" if progress else None,
        )
    )
    gap_tables, choice_rows, centre_tables = [], [], []
    for sid, side, pts in groups:
        key = {"session_id": sid, "side": side, "n_passes": len(pts)}
        if len(pts) < min_passes:
            note = f"{len(pts)} pass(es): fewer than min_passes = {min_passes}; not analysed"
            choice_rows.append({**key, **dict.fromkeys(_k_columns()), "note": note})
            continue
        gaps, chosen, note, centres = next(results)
        gap_tables.append(gaps.assign(**key))
        choice_rows.append({**key, **{f"k_{r}": chosen[r] for r in RULES}, "note": note})
        if centres is not None:
            centre_tables.append(centres.assign(session_id=sid, side=side))
    return PassClusters(
        gaps=_frame(gap_tables, ["session_id", "side", "n_passes"], _GAP_COLUMNS),
        choice=_choice_frame(choice_rows),
        centres=_frame(centre_tables, ["session_id", "side"], _CENTRE_COLUMNS),
        rule=rule,
        min_passes=int(min_passes),
    )


def figure4_data(gaps: pd.DataFrame) -> pd.DataFrame:
    """Mean gap per k and passing side across pairs (the data of the paper's Figure 4).

    Parameters
    ----------
    gaps : pandas.DataFrame
        ``PassClusters.gaps`` (columns ``side``, ``k``, ``gap`` at least).

    Returns
    -------
    pandas.DataFrame
        One row per side and k: ``side, k, n_sessions`` (groups with a defined gap at this
        k), ``mean_gap``, ``sd_gap`` (``n - 1`` denominator; NaN for one session).

    Raises
    ------
    InputError
        If a column is missing.

    Examples
    --------
    >>> g = pd.DataFrame({"side": ["A"] * 4, "k": [1, 2, 1, 2], "gap": [0.5, 0.3, 0.7, 0.1]})
    >>> figure4_data(g)["mean_gap"].round(3).tolist()
    [0.6, 0.2]
    """
    require_columns(gaps, "figure4_data: gaps", ("side", "k", "gap"))
    defined = gaps[np.isfinite(gaps["gap"].astype(float))]
    out = (
        defined.groupby(["side", "k"], sort=True)["gap"]
        .agg(n_sessions="count", mean_gap="mean", sd_gap="std")
        .reset_index()
    )
    return out.astype({"n_sessions": "int64"})


def mean_pass_location(
    trials: pd.DataFrame, geometry: TaskGeometry, *, blocks: pd.DataFrame | None = None
) -> pd.DataFrame:
    """Mean pass location of each passing side, beside the receiving actor's resting hand.

    Parameters
    ----------
    trials : pandas.DataFrame
        As for :func:`pass_location_clusters`.
    geometry : TaskGeometry
        The dataset's geometry (``Dataset.geometry``), for the rest positions.
    blocks : pandas.DataFrame, optional
        When given, only experimental blocks are used.

    Returns
    -------
    pandas.DataFrame
        One row per side A, B (the passer's side):

        - ``side``, ``n_passes``, ``n_sessions`` (sessions in which this side passed).
        - ``x``, ``y`` : mean over all passes of the side (m).
        - ``session_mean_x``, ``session_mean_y`` : mean of the per-session means (each pair
          weighs the same; the paper does not say which of the two it reports).
        - ``receiver_side``, ``receiver_rest_x``, ``receiver_rest_y`` : the other side and
          its resting hand position.
        - ``distance_to_receiver_rest`` : from ``(x, y)`` to that rest position (m).

        A side without passes has ``n_passes = 0`` and NaN locations.

    Raises
    ------
    InputError
        As :func:`pass_location_clusters`, or if ``geometry`` is not a TaskGeometry.

    Examples
    --------
    >>> trials = pd.DataFrame({"session_id": ["S1", "S1"], "block": 1, "trial": [1, 2],
    ...     "passed": [True, False], "pickup_side": ["A", "B"],
    ...     "release_x": [0.3, np.nan], "release_y": [0.6, np.nan]})
    >>> mean_pass_location(trials, TaskGeometry())[["side", "n_passes", "x", "y"]]
      side  n_passes    x    y
    0    A         1  0.3  0.6
    1    B         0  NaN  NaN
    """
    if not isinstance(geometry, TaskGeometry):
        raise InputError(
            f"mean_pass_location: geometry must be a TaskGeometry (Dataset.geometry), "
            f"got {type(geometry).__name__}"
        )
    passes = _passes(trials, blocks, "mean_pass_location")
    rows = []
    for side in SIDES:
        mine = passes[passes["side"] == side]
        per_session = mine.groupby("session_id")[["x", "y"]].mean()
        receiver = SIDES[1 - SIDES.index(side)]
        rx, ry = geometry.rest(receiver)
        x, y = (mine["x"].mean(), mine["y"].mean()) if len(mine) else (np.nan, np.nan)
        rows.append(
            {
                "side": side,
                "n_passes": len(mine),
                "n_sessions": len(per_session),
                "x": x,
                "y": y,
                "session_mean_x": per_session["x"].mean() if len(mine) else np.nan,
                "session_mean_y": per_session["y"].mean() if len(mine) else np.nan,
                "receiver_side": receiver,
                "receiver_rest_x": rx,
                "receiver_rest_y": ry,
                "distance_to_receiver_rest": float(np.hypot(x - rx, y - ry)),
            }
        )
    return pd.DataFrame(rows)


_GAP_COLUMNS = ["k", "log_w", "expected_log_w", "gap", "sd_k", "s_k", "note"]
_CENTRE_COLUMNS = ["k", "cluster", "x", "y", "n"]


def _k_columns() -> list[str]:
    return [f"k_{r}" for r in RULES]


def _analyse_group(
    item: tuple[np.ndarray, np.random.SeedSequence, int, int, str, int, str],
) -> tuple[pd.DataFrame, dict[str, int | None], str, pd.DataFrame | None]:
    """Gap table, k per rule, a note and the centres at the k of ``rule`` for one group."""
    pts, seed, k_max, n_refs, reference, n_init, rule = item
    rng = np.random.default_rng(seed)
    gaps = gap_statistic(
        pts, k_max=k_max, n_refs=n_refs, reference=reference, n_init=n_init, random_state=rng
    )
    try:
        chosen: dict[str, int | None] = {r: choose_k(gaps, r) for r in RULES}
        note = ""
    except NotIdentifiableError as exc:
        chosen = dict.fromkeys(RULES)
        note = str(exc)
    k = chosen[rule]
    if k is None:
        return gaps, chosen, note, None
    fit = kmeans(pts, k, n_init=n_init, random_state=rng)
    counts = np.bincount(fit.labels[0], minlength=k)
    centres = fit.centres[0]
    order = np.lexsort((centres[:, 1], centres[:, 0], -counts))  # largest cluster first
    table = pd.DataFrame(
        {
            "k": k,
            "cluster": np.arange(1, k + 1),
            "x": centres[order, 0],
            "y": centres[order, 1],
            "n": counts[order],
        }
    )
    return gaps, chosen, note, table


def _passes(trials: pd.DataFrame, blocks: pd.DataFrame | None, where: str) -> pd.DataFrame:
    """Passes as ``session_id, block, trial, side, x, y``, after checking the inputs."""
    require_columns(trials, f"{where}: trials", _TRIAL_COLUMNS)
    passed = _as_bool(trials["passed"], f"{where}: trials")
    if blocks is not None:
        require_columns(blocks, f"{where}: blocks", ("session_id", "block", "phase"))
        keyed = trials[["session_id", "block"]].merge(
            blocks[["session_id", "block", "phase"]], on=["session_id", "block"], how="left"
        )
        unknown = keyed["phase"].isna().to_numpy()
        if unknown.any():
            bad = keyed.loc[unknown, ["session_id", "block"]].drop_duplicates().head(5)
            raise InputError(
                f"{where}: trials has (session_id, block) not in blocks: "
                f"{list(bad.itertuples(index=False, name=None))}"
            )
        missing = sessions_without_phase(blocks, STUDY_PHASES, among=trials["session_id"].unique())
        warn_left_out(where, "session", missing, no_block(STUDY_PHASES), stacklevel=4)
        passed &= keyed["phase"].isin(STUDY_PHASES).to_numpy()
    rows = trials.loc[passed]
    side = rows["pickup_side"]
    x = pd.to_numeric(rows["release_x"], errors="coerce").to_numpy(dtype=float)
    y = pd.to_numeric(rows["release_y"], errors="coerce").to_numpy(dtype=float)
    bad = ~side.isin(SIDES).to_numpy() | ~np.isfinite(x) | ~np.isfinite(y)
    if bad.any():
        offenders = rows.loc[bad, ["session_id", "block", "trial", "pickup_side"]].head(5)
        raise InputError(
            f"{where}: trials: {int(bad.sum())} passes (passed = true) lack pickup_side "
            f"(A/B) or a finite release_x/release_y, e.g. (session_id, block, trial, "
            f"pickup_side) = {list(offenders.itertuples(index=False, name=None))}"
        )
    return pd.DataFrame(
        {
            "session_id": rows["session_id"].astype(str).to_numpy(),
            "block": rows["block"].to_numpy(),
            "trial": rows["trial"].to_numpy(),
            "side": side.astype(str).to_numpy(),
            "x": x,
            "y": y,
        }
    )


def _as_bool(column: pd.Series, where: str) -> np.ndarray:
    """``passed`` as a numpy bool array (missing = not passed)."""
    try:
        values = pd.array(column, dtype="boolean")
    except (TypeError, ValueError):
        odd = column[~column.isin([True, False]) & column.notna()].unique()[:5]
        raise InputError(
            f"{where}: column 'passed' must be boolean (true/false/missing), got values {list(odd)}"
        ) from None
    return values.fillna(False).to_numpy(dtype=bool)


def _frame(tables: list[pd.DataFrame], keys: list[str], columns: list[str]) -> pd.DataFrame:
    if not tables:
        return pd.DataFrame(columns=keys + columns)
    return pd.concat(tables, ignore_index=True)[keys + columns]


def _choice_frame(rows: list[dict]) -> pd.DataFrame:
    columns = ["session_id", "side", "n_passes", *_k_columns(), "note"]
    out = pd.DataFrame(rows, columns=columns)
    return out.astype({c: "Int64" for c in _k_columns()})
