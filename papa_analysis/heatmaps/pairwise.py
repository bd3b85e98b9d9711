"""Earth mover's distances between every two signatures of a group, and their per-unit means.

The paper's two measures of trajectory similarity (section 4.2.2) are built from these:

* pair level: each pair's signature against every other pair's of the same condition, per
  experimental block (``within=("condition", "block")`` on pair-level signatures);
* individual level: each actor's against every other actor's of the same agent-type group
  (humans in HHI, humans in HAI, PAPA instances in HAI), per block
  (``within=("agent_group", "block")`` on actor-level signatures);

then :func:`mean_emd_per_unit` averages each unit's distances to the others in its group and
the blocks, giving one value per pair or actor for the one-way ANOVA.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from concurrent.futures import Executor
from dataclasses import dataclass
from itertools import combinations
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.heatmaps.emd import GROUNDS, emd_unit_mass, unit_mass
from papa_analysis.heatmaps.signatures import Signatures
from papa_analysis.inputs import require_columns
from papa_analysis.parallel import default_jobs, parallel_map

#: Pairs per parallel task: large enough to hide the cost of shipping a task.
_MAX_PAIRS_PER_TASK = 64


@dataclass(frozen=True)
class _PairTask:
    """Histograms (unit mass) and the pairs of them, by position, whose EMD to compute."""

    histograms: np.ndarray
    pairs: np.ndarray
    cell_size: tuple[float, float]
    ground: str


def _solve(task: _PairTask) -> np.ndarray:
    dx, dy = task.cell_size
    return np.array(
        [
            emd_unit_mass(task.histograms[i], task.histograms[j], dx, dy, task.ground)
            for i, j in task.pairs
        ]
    )


def pairwise_emd(
    signatures: Signatures,
    *,
    within: Sequence[str] = ("condition", "block"),
    ground: str = "cityblock",
    jobs: int | None = 1,
    executor: Executor | Any | None = None,
    progress: bool = False,
) -> pd.DataFrame:
    """EMD between every two signatures that share the values of the ``within`` columns.

    Parameters
    ----------
    signatures : Signatures
        Signatures on one grid, e.g. from
        :func:`~papa_analysis.heatmaps.signatures.dataset_signatures`; their index must have
        the columns ``unit`` and ``within``, and no unit may appear twice in a group.
    within : sequence of str, default ("condition", "block")
        Index columns defining the groups: ``("condition", "block")`` for the paper's
        pair-level comparison, ``("agent_group", "block", "side")`` for the individual
        level, as the report and the README do: only actors standing on the same side of
        the table in the same block are compared (in HHI half of a block's humans stand on
        each side while every HAI human starts on side A, so comparing across sides would
        make HHI look variable by design alone).
    ground : {"cityblock", "euclidean"}, default "cityblock"
        Ground distance (see :func:`~papa_analysis.heatmaps.emd.emd`).
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over chunks of pairs; ``progress``
        shows a bar.

    Returns
    -------
    pandas.DataFrame
        One row per pair of units in a group, sorted by group, with columns:

        - the ``within`` columns: the group;
        - ``unit_i``, ``unit_j``: the two units, ``unit_i < unit_j`` (the same order in
          every block);
        - ``emd``: their earth mover's distance, m (unit masses).

    Raises
    ------
    InputError
        If a column is missing, a group value is missing, a unit repeats within a group, a
        signature is empty, or ``ground`` is unknown.
    NotIdentifiableError
        If no group has two units (there is no pair to compare).

    References
    ----------
    Lamb, M. et al. (2019). A hierarchical behavioral dynamic approach for naturally adaptive
    human-agent pick-and-place interactions. Complexity. Section 4.2.2.

    Examples
    --------
    >>> from papa_analysis.heatmaps.histogram import grid_edges
    >>> counts = np.zeros((3, 4, 4), np.int64)
    >>> counts[0, 0, 0] = counts[1, 3, 0] = counts[2, 0, 2] = 1
    >>> index = pd.DataFrame({"unit": ["S1", "S2", "S3"], "condition": "HHI", "block": 1})
    >>> s = Signatures(index, counts, *grid_edges((4, 4), extent=(0, 4, 0, 4)))
    >>> pairwise_emd(s)[["unit_i", "unit_j", "emd"]]
      unit_i unit_j  emd
    0     S1     S2  3.0
    1     S1     S3  2.0
    2     S2     S3  5.0
    """
    if not isinstance(signatures, Signatures):
        raise InputError(
            f"signatures: expected a Signatures object, got {type(signatures).__name__}"
        )
    if ground not in GROUNDS:
        raise InputError(f"ground: expected one of {list(GROUNDS)}, got {ground!r}")
    within = [within] if isinstance(within, str) else list(within)
    index = signatures.index
    _check_groups(index, "signatures.index", within, ["unit"])
    repeated = index.duplicated([*within, "unit"], keep=False)
    if repeated.any():
        raise InputError(
            f"signatures.index: unit {index.loc[repeated, 'unit'].iloc[0]!r} appears more than "
            f"once in a group of {within} (rows {index.index[repeated].tolist()[:5]})"
        )
    histograms = np.empty(signatures.counts.shape, dtype=np.float64)
    for i in range(len(signatures)):
        try:
            histograms[i] = unit_mass(signatures.counts[i], "counts")
        except InputError as exc:
            raise InputError(
                f"signatures: the signature of unit {index['unit'].iloc[i]!r} "
                f"({_describe(index.iloc[i], within)}) cannot be compared: {exc}"
            ) from None

    groups, tasks = [], []
    for key, members in index.groupby(within, sort=True).groups.items():
        positions = index.index.get_indexer(members)
        positions = positions[np.argsort(index["unit"].to_numpy()[positions], kind="stable")]
        pairs = np.array(list(combinations(range(positions.size), 2)), dtype=np.int64)
        if pairs.size == 0:
            continue
        key = key if isinstance(key, tuple) else (key,)
        groups.append((key, positions, pairs))
    if not groups:
        raise NotIdentifiableError(f"pairwise_emd: no group of {within} has two units")
    n_pairs = sum(len(p) for _, _, p in groups)
    n_workers = default_jobs() if jobs is None else max(jobs, 1)
    # a few tasks per worker balance the load; small tasks would cost more to ship than solve
    per_task = max(1, min(_MAX_PAIRS_PER_TASK, math.ceil(n_pairs / (4 * n_workers))))
    for _, positions, pairs in groups:
        for start in range(0, len(pairs), per_task):
            chunk = pairs[start : start + per_task]
            used = np.unique(chunk)
            tasks.append(
                _PairTask(
                    histograms[positions[used]],
                    np.searchsorted(used, chunk),
                    signatures.cell_size,
                    ground,
                )
            )
    results = parallel_map(
        _solve, tasks, jobs=jobs, executor=executor, progress="pairwise EMD" if progress else None
    )
    values = iter(results)
    tables = []
    for key, positions, pairs in groups:
        table = pd.DataFrame(dict(zip(within, key, strict=True)), index=range(len(pairs)))
        table["unit_i"] = index["unit"].to_numpy()[positions[pairs[:, 0]]]
        table["unit_j"] = index["unit"].to_numpy()[positions[pairs[:, 1]]]
        table["emd"] = np.concatenate(
            [next(values) for _ in range(math.ceil(len(pairs) / per_task))]
        )
        tables.append(table)
    return pd.concat(tables, ignore_index=True)


def mean_emd_per_unit(pairs: pd.DataFrame, *, across: str = "block") -> pd.DataFrame:
    """Mean EMD of each unit to the others of its group, averaged over ``across``.

    For every value of ``across`` (a block), a unit's distances to every other unit of its
    group are averaged; these per-block means are then averaged with equal weight. The group
    is given by every column of ``pairs`` other than ``unit_i``, ``unit_j``, ``emd`` and
    ``across`` (for :func:`pairwise_emd` output: its ``within`` columns without the block).

    Parameters
    ----------
    pairs : pandas.DataFrame
        Output of :func:`pairwise_emd`.
    across : str, default "block"
        Column averaged over last.

    Returns
    -------
    pandas.DataFrame
        One row per unit and group, sorted, with columns:

        - the group columns (e.g. ``condition`` or ``agent_group``);
        - ``unit``: the pair or actor;
        - ``emd``: mean over ``across`` of the unit's mean EMD to the others, m;
        - ``n_blocks``: values of ``across`` the unit was compared in;
        - ``n_comparisons``: pairs the unit took part in, over all blocks.

    Raises
    ------
    InputError
        If a column is missing, a group value is missing or an EMD is not a finite number.

    References
    ----------
    Lamb, M. et al. (2019). A hierarchical behavioral dynamic approach for naturally adaptive
    human-agent pick-and-place interactions. Complexity. Section 4.2.2.

    Examples
    --------
    >>> pairs = pd.DataFrame({"condition": "HHI", "block": [1, 1, 1, 2],
    ...                       "unit_i": ["S1", "S1", "S2", "S1"],
    ...                       "unit_j": ["S2", "S3", "S3", "S2"],
    ...                       "emd": [1.0, 2.0, 3.0, 5.0]})
    >>> mean_emd_per_unit(pairs)
      condition unit   emd  n_blocks  n_comparisons
    0       HHI   S1  3.25         2              3
    1       HHI   S2  3.50         2              3
    2       HHI   S3  2.50         1              2
    """
    if not isinstance(pairs, pd.DataFrame):
        raise InputError(f"pairs: expected a pandas DataFrame, got {type(pairs).__name__}")
    core = ["unit_i", "unit_j", "emd"]
    group = [c for c in pairs.columns if c not in (*core, across)]
    _check_groups(pairs, "pairs", [*group, across], core)
    emd_values = pd.to_numeric(pairs["emd"], errors="coerce")
    bad = ~np.isfinite(emd_values.to_numpy(dtype=np.float64, na_value=np.nan))
    if bad.any():
        raise InputError(
            f"pairs: column 'emd' must hold finite numbers; row {pairs.index[bad][0]!r} has "
            f"{pairs['emd'][bad].iloc[0]!r}"
        )
    keys = [*group, across]
    long = pd.concat(
        [
            pairs[keys].assign(unit=pairs[side].to_numpy(), emd=emd_values.to_numpy())
            for side in ("unit_i", "unit_j")
        ],
        ignore_index=True,
    )
    per_block = long.groupby([*keys, "unit"], sort=True).agg(emd=("emd", "mean"), n=("emd", "size"))
    per_unit = per_block.groupby([*group, "unit"], sort=True).agg(
        emd=("emd", "mean"), n_blocks=("n", "size"), n_comparisons=("n", "sum")
    )
    return per_unit.reset_index()


def _check_groups(table: pd.DataFrame, name: str, keys: list[str], other: list[str]) -> None:
    require_columns(table, name, [*keys, *other])
    for column in keys:
        empty = table[column].isna()
        if empty.any():
            raise InputError(
                f"{name}: column {column!r} is missing in rows {table.index[empty].tolist()[:5]}"
                "; every row needs a group"
            )


def _describe(row: pd.Series, columns: Sequence[str]) -> str:
    values = (row[c].item() if isinstance(row[c], np.generic) else row[c] for c in columns)
    return ", ".join(f"{c}={v!r}" for c, v in zip(columns, values, strict=True))
