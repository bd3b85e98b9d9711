"""Power by simulation: run a test on many simulated data sets per sample size.

A *replicate function* takes a sample size ``n`` and a random stream and returns an
:class:`Outcome`: whether the test found its effect, and the statistic it decided on.
:func:`simulated_power` runs ``replicates`` of them for every size through
:func:`papa_analysis.parallel.parallel_map`, so the sweep runs on the local process pool or on
a Dask cluster with the same result. Replicate ``r`` of size ``n`` draws from the stream
``SeedSequence(random_state, spawn_key=(n, r))``: it does not depend on the other sizes, on
the number of replicates nor on the number of workers, so adding replicates extends a curve.

Power is the share of replicates that rejected; its Monte-Carlo standard error is
``sqrt(power * (1 - power) / replicates)``. A replicate whose analysis cannot run (say a
simulated study without a single pass) counts as not rejecting, as a replication that cannot
run the test does not find the effect; such replicates are counted in ``n_failed``.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import (
    RandomState,
    check_integer,
    is_integer,
    require_columns,
    seed_sequence,
)
from papa_analysis.parallel import parallel_map

ALPHA: float = 0.05


@dataclass(frozen=True)
class Outcome:
    """What one simulated data set gave.

    Attributes
    ----------
    reject : bool
        The test found the effect (the decision the power counts).
    statistic : float
        The number it decided on (a p-value, a Bayes factor, ...); NaN when it failed.
    note : str
        Empty, or why the analysis could not run on this data set.
    """

    reject: bool
    statistic: float = float("nan")
    note: str = ""


@dataclass(frozen=True)
class PowerResult:
    """A power curve and the replicates behind it.

    Attributes
    ----------
    summary : pandas.DataFrame
        One row per size: ``n``, ``replicates``, ``rejections``, ``n_failed``, ``power``,
        ``mc_se`` (Monte-Carlo standard error of ``power``).
    replicates : pandas.DataFrame
        One row per replicate: ``n``, ``replicate``, ``reject``, ``statistic``, ``note``.
    """

    summary: pd.DataFrame
    replicates: pd.DataFrame


ReplicateFunction = Callable[[int, np.random.SeedSequence], Outcome]


def simulated_power(
    replicate: ReplicateFunction,
    sizes: Sequence[int],
    replicates: int,
    *,
    random_state: RandomState = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> PowerResult:
    """Power of a test at each sample size, by simulation.

    Parameters
    ----------
    replicate : callable
        ``replicate(n, random_state) -> Outcome``: simulate one data set of size ``n`` from
        the ``numpy.random.SeedSequence`` ``random_state`` and test it. A module-level function or a
        ``functools.partial`` of one (it is sent to worker processes).
    sizes : sequence of int
        Sample sizes (each >= 1, no repeats), in the order of the table.
    replicates : int
        Simulated data sets per size (>= 1).
    random_state : int, numpy.random.Generator, SeedSequence or None
        Root of every replicate's stream; ``None`` draws fresh entropy (not reproducible).
        Replicate ``r`` of size ``n`` draws from the root's child ``(n, r)``, so a run with
        more sizes or replicates extends a smaller one.
    jobs : int, optional
        Local worker processes (default 1: here; None: all cores).
    executor : dask.distributed.Client, optional
        Run the replicates there instead (:func:`papa_analysis.parallel.open_executor`).
    progress : bool
        Show a progress bar over the replicates.

    Returns
    -------
    PowerResult

    Raises
    ------
    InputError
        For a ``replicate`` that is not callable, an empty or invalid ``sizes``,
        ``replicates < 1`` or an invalid ``random_state``.

    Examples
    --------
    >>> from functools import partial
    >>> one = partial(normal_anova_replicate, means=(0.0, 0.0, 1.0))
    >>> res = simulated_power(one, [5, 10], 40, random_state=1, jobs=1)
    >>> res.summary[["n", "replicates"]].values.tolist()
    [[5, 40], [10, 40]]
    >>> bool(res.summary["power"].iloc[1] > res.summary["power"].iloc[0])
    True
    """
    if not callable(replicate):
        raise InputError(
            f"simulated_power: replicate must be a function (n, random_state) -> Outcome, "
            f"got {type(replicate).__name__}"
        )
    sizes = check_sizes(sizes)
    check_integer(replicates, "simulated_power: replicates", minimum=1)
    root = seed_sequence(random_state)
    work = [
        (replicate, n, r, np.random.SeedSequence(root.entropy, spawn_key=(*root.spawn_key, n, r)))
        for n in sizes
        for r in range(replicates)
    ]
    outcomes = parallel_map(
        _run,
        work,
        jobs=jobs,
        executor=executor,
        progress="power replicates" if progress else None,
    )
    rows = pd.DataFrame(
        {
            "n": [w[1] for w in work],
            "replicate": [w[2] for w in work],
            "reject": [o.reject for o in outcomes],
            "statistic": [o.statistic for o in outcomes],
            "note": pd.array([o.note for o in outcomes], dtype="string"),
        }
    )
    return PowerResult(summary=summarise(rows), replicates=rows)


def summarise(replicates: pd.DataFrame) -> pd.DataFrame:
    """Power and its Monte-Carlo standard error per size, from replicate rows.

    Parameters
    ----------
    replicates : pandas.DataFrame
        Columns ``n``, ``reject`` (bool) and ``note`` (non-empty for a failed replicate).

    Returns
    -------
    pandas.DataFrame
        ``n``, ``replicates``, ``rejections``, ``n_failed``, ``power``, ``mc_se``, sizes in
        order of first appearance.

    Examples
    --------
    >>> rows = pd.DataFrame({"n": [4, 4, 4, 4], "reject": [True, False, True, True],
    ...                      "note": ["", "", "", ""]})
    >>> summarise(rows)[["power", "mc_se"]].round(3).values.tolist()
    [[0.75, 0.217]]
    """
    require_columns(replicates, "summarise: replicates", ["n", "reject", "note"])
    if replicates.empty:
        raise InputError("summarise: replicates has no rows")
    grouped = replicates.groupby("n", sort=False)
    out = pd.DataFrame(
        {
            "replicates": grouped.size(),
            "rejections": grouped["reject"].sum().astype(int),
            "n_failed": grouped["note"].agg(lambda s: int((s.fillna("") != "").sum())),
        }
    ).reset_index()
    out["power"] = out["rejections"] / out["replicates"]
    out["mc_se"] = np.sqrt(out["power"] * (1 - out["power"]) / out["replicates"])
    return out


def check_sizes(sizes: Sequence[int]) -> list[int]:
    """Check a list of sample sizes (integers >= 1, no repeats) and return it as ints.

    Examples
    --------
    >>> check_sizes([4, 10])
    [4, 10]
    """
    values = list(sizes)
    if not values or not all(is_integer(n) and n >= 1 for n in values):
        raise InputError(f"power: sizes must be integers >= 1, got {values!r}")
    if len(set(values)) != len(values):
        raise InputError(f"power: sizes repeat: {values!r}")
    return [int(n) for n in values]


def normal_anova_replicate(
    n: int,
    random_state: np.random.SeedSequence,
    *,
    means: Sequence[float] = (0.0, 0.0, 0.5),
    sd: float = 1.0,
    alpha: float = ALPHA,
) -> Outcome:
    """One-way ANOVA on normal groups of ``n`` each: the engine's analytic check.

    Its power is known exactly (noncentral F with ``lambda = n * sum((mu_i - mu)^2) /
    sd^2``, as G*Power and ``statsmodels.stats.power.FTestAnovaPower`` compute it), so a
    simulated curve can be checked against it.

    Parameters
    ----------
    n : int
        Observations per group (>= 2).
    random_state : numpy.random.SeedSequence
        Random stream.
    means : sequence of float
        Group means (at least 2 groups).
    sd : float
        Common standard deviation.
    alpha : float
        Significance level.

    Returns
    -------
    Outcome
        ``reject`` when the ANOVA's p < ``alpha`` (``scipy.stats.f_oneway``, the same F test
        as :func:`papa_analysis.stats.anova` at a fraction of its cost); ``statistic`` is
        that p.

    Examples
    --------
    >>> normal_anova_replicate(50, np.random.SeedSequence(1), means=(0, 3)).reject
    True
    """
    from scipy.stats import f_oneway

    if not (is_integer(n) and n >= 2):
        raise InputError(f"normal_anova_replicate: n must be >= 2 per group, got {n!r}")
    if len(means) < 2:
        raise InputError(f"normal_anova_replicate: need >= 2 group means, got {list(means)}")
    rng = np.random.default_rng(random_state)
    samples = rng.normal(np.asarray(means, dtype=float)[:, None], sd, (len(means), n))
    p = float(f_oneway(*samples).pvalue)
    return Outcome(reject=p < alpha, statistic=p)


def _run(item: tuple[ReplicateFunction, int, int, np.random.SeedSequence]) -> Outcome:
    replicate, n, _, seed = item
    return replicate(n, seed)
