"""Bootstrap confidence intervals that resample whole blocks or sessions.

Trials within a block are dependent (the decision state is carried from one to the next),
so a replicate draws blocks (or sessions) with replacement and keeps each drawn unit's
trials together and in order; its own state sequences start afresh in every unit, as they
do in the data. Each replicate is refitted from the full-data estimate; replicates whose
resampled data cannot determine the parameters (e.g. no pass drawn) are counted as failed
and left out of the intervals. Replicates run through :func:`papa_analysis.parallel.parallel_map`
with one random stream each (:func:`papa_analysis.parallel.spawn_seeds`), so the result does
not depend on the number of workers.

References
----------
Efron, B., & Tibshirani, R. J. (1993). An Introduction to the Bootstrap, chapter 13
(percentile intervals). Chapman & Hall.
Kunsch, H. R. (1989). The jackknife and the bootstrap for general stationary observations.
Annals of Statistics 17, 1217-1241 (resampling blocks of dependent data).
"""

from __future__ import annotations

import math
from typing import Any, Literal

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit._optimise import maximise
from papa_analysis.fit.likelihood import (
    Design,
    Parameterisation,
    check_identifiable,
    require_design,
    require_theta,
)
from papa_analysis.inputs import (
    RandomState,
    check_fraction,
    check_integer,
    require_columns,
    require_instance,
)
from papa_analysis.model.params import DecisionParams
from papa_analysis.parallel import parallel_map, spawn_seeds

Unit = Literal["block", "session"]
#: Replicates are sent to the workers in at most this many chunks (one progress step each).
MAX_CHUNKS: int = 20


def resample_units(design: Design, unit: str, rng: np.random.Generator) -> Design:
    """A bootstrap copy of ``design``: its blocks (or sessions) drawn with replacement.

    Parameters
    ----------
    design : Design
        The data, rows in sequence order (every unit is a run of whole sequences).
    unit : {"block", "session"}
        What is resampled.
    rng : numpy.random.Generator
        Random stream.

    Returns
    -------
    Design
        As many units as the original, each kept whole and in order; each unit begins new
        state sequences.

    Raises
    ------
    InputError
        If ``design`` is not a Design, ``rng`` not a Generator, or for another ``unit``.
    """
    require_design(design, "resample_units")
    require_instance(rng, "resample_units: rng", np.random.Generator, "a numpy Generator")
    codes = _unit_codes(design, unit)
    n_units = int(codes.max()) + 1
    rows_of = [np.flatnonzero(codes == u) for u in range(n_units)]
    drawn = rng.integers(0, n_units, n_units)
    rows = np.concatenate([rows_of[u] for u in drawn])
    first = np.concatenate([np.arange(len(rows_of[u])) == 0 for u in drawn])
    start = design.start[rows] | first
    return design.take(rows, start=start)


def _unit_codes(design: Design, unit: str) -> np.ndarray:
    if unit == "block":
        return design.unit_block
    if unit == "session":
        return design.unit_session
    raise InputError(f"resample: expected 'block' or 'session', got {unit!r}")


def _chunk(
    item: tuple[Design, Parameterisation, np.ndarray, DecisionParams, str, list[Any]],
) -> np.ndarray:
    design, model, theta, params, unit, seeds = item
    out = np.full((len(seeds), model.n_params + 1), np.nan)
    for k, seed in enumerate(seeds):
        sample = resample_units(design, unit, np.random.default_rng(seed))
        try:
            check_identifiable(sample)
        except NotIdentifiableError:
            continue
        best = maximise(model, sample, theta[None, :], params)
        out[k, :-1] = model.natural(best.theta)
        out[k, -1] = float(best.converged)
    return out


def bootstrap_estimates(
    design: Design,
    model: Parameterisation,
    theta: np.ndarray,
    *,
    n_boot: int,
    unit: Unit = "block",
    params: DecisionParams | None = None,
    random_state: RandomState = 0,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> pd.DataFrame:
    """Refit ``n_boot`` block (or session) bootstrap replicates.

    Parameters
    ----------
    design : Design
        The data.
    model : Parameterisation
        What is fitted.
    theta : numpy.ndarray
        The full-data estimate (optimiser scale): every replicate's starting point.
    n_boot : int
        Number of replicates (>= 1).
    unit : {"block", "session"}
        What is resampled.
    params : DecisionParams, optional
        Euler steps and step size.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        Root of the replicates' random streams (:func:`papa_analysis.parallel.spawn_seeds`).
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`; ``progress`` shows a bar.

    Returns
    -------
    pandas.DataFrame
        One row per replicate and parameter: ``replicate`` (0-based), ``parameter``,
        ``estimate`` (natural scale; NaN when the replicate could not be fitted),
        ``converged`` (bool).

    Raises
    ------
    InputError
        If ``design`` or ``model`` is of the wrong type, ``theta`` does not hold one value
        per parameter, ``n_boot`` is not a positive integer, ``unit`` is unknown, or the
        design has a single unit (nothing to resample).
    """
    require_design(design, "bootstrap_estimates")
    theta = require_theta(theta, model, "bootstrap_estimates")
    n_boot = check_integer(n_boot, "bootstrap: n_boot", minimum=1)
    codes = _unit_codes(design, unit)
    if int(codes.max()) + 1 < 2:
        raise InputError(
            f"bootstrap: the data hold a single {unit}; resampling {unit}s needs at least two "
            "(resample blocks instead, or fit more data together)"
        )
    params = DecisionParams() if params is None else params
    seeds = spawn_seeds(random_state, int(n_boot))
    size = math.ceil(n_boot / min(MAX_CHUNKS, n_boot))
    chunks = [seeds[i : i + size] for i in range(0, n_boot, size)]
    items = [(design, model, theta, params, unit, chunk) for chunk in chunks]
    results = np.vstack(
        parallel_map(
            _chunk, items, jobs=jobs, executor=executor, progress="bootstrap" if progress else None
        )
    )
    n = results.shape[0]
    return pd.DataFrame(
        {
            "replicate": np.repeat(np.arange(n), model.n_params),
            "parameter": np.tile(np.array(model.names, dtype=object), n),
            "estimate": results[:, :-1].ravel(),
            "converged": np.repeat(results[:, -1] == 1.0, model.n_params),
        }
    )


def percentile_intervals(replicates: pd.DataFrame, level: float = 0.95) -> pd.DataFrame:
    """Percentile intervals and bootstrap standard errors from replicate estimates.

    Parameters
    ----------
    replicates : pandas.DataFrame
        From :func:`bootstrap_estimates`.
    level : float
        Coverage of the intervals.

    Returns
    -------
    pandas.DataFrame
        One row per parameter: ``parameter``, ``ci_low``, ``ci_high`` (the
        ``(1 - level) / 2`` and ``(1 + level) / 2`` quantiles), ``se`` (SD of the
        replicates), ``n_ok`` (replicates fitted), ``n_failed``.

    Raises
    ------
    InputError
        If ``level`` is not in (0, 1), or ``replicates`` is not a table with columns
        ``parameter`` and ``estimate``.

    Examples
    --------
    >>> r = pd.DataFrame({"parameter": ["s"] * 5, "estimate": [1.0, 2.0, 3.0, 4.0, np.nan]})
    >>> percentile_intervals(r, 0.5)[["ci_low", "ci_high"]].values.tolist()
    [[1.75, 3.25]]
    """
    level = check_fraction(level, "ci_level")
    require_columns(replicates, "percentile_intervals: replicates", ["parameter", "estimate"])
    rows = []
    for name, part in replicates.groupby("parameter", sort=False):
        values = part["estimate"].to_numpy(dtype=float)
        ok = values[np.isfinite(values)]
        if ok.size:
            low, high = np.quantile(ok, [(1 - level) / 2, (1 + level) / 2])
            se = float(ok.std(ddof=1)) if ok.size > 1 else math.nan
        else:
            low = high = se = math.nan
        rows.append((name, float(low), float(high), se, int(ok.size), int(values.size - ok.size)))
    return pd.DataFrame(rows, columns=["parameter", "ci_low", "ci_high", "se", "n_ok", "n_failed"])
