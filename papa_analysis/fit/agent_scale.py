"""Decision parameters on the agent's own scale, by indirect inference.

The trial-level fits (:func:`~papa_analysis.fit.fit_pickup`, :func:`~papa_analysis.fit.fit_pass`)
integrate one model update per trial; an agent deciding continuously re-integrates at every
update (about 80 Hz) with noisy drives, so the trial-level parameters are not the ones that
make PAPA behave like the data. Here the estimate is the parameter value that, put into the
simulator's continuous decision process, reproduces the data's *auxiliary statistics*:

- pick-up: a logistic regression of the choice (side A picks up) on the drive covariate
  ``Delta = delta_A d_A / R_A - delta_B d_B / R_B`` from the hands' distances to the disc
  0.35 s and 0.5 s after it appeared (:data:`PICKUP_DELAYS_S`) and on the previous pick-up
  of the block (+1 side A, -1 side B, 0 none); the statistics are ``log(-b_Delta)`` at
  either delay: how steeply the choice follows the hands, which grows with sigma (the
  drive noise is a fixed share of ``sigma Delta``);
- pass: the same regression of the holder's choice on ``d_gs / R_s`` and on its previous
  pass decision; the statistics are the *threshold* ``-b_0 / b_v`` (where the holder passes
  half the time: ``sigma_s``), the hysteresis width ``b_prev / b_v`` (``~ 1 / delta_s``)
  and ``log b_v`` (the drive noise is a fixed share of ``delta_s (sigma_s - v)``, so the
  choice steepens with ``delta_s``).

:func:`calibrate_agent_scale` simulates studies of the data's design on a grid of parameter
values (any ``simulate(truth, random_state)`` returning a dataset, e.g.
:class:`papa_analysis.simulate.decision_studies.DecisionStudy`; this module does not import
the simulator) and computes the statistics of each. :func:`fit_agent_scale` fits a
quadratic response surface (the *binding function*) from parameters to statistics, inverts
it at the data's statistics and gives delta-method intervals from the statistics' spread
over simulated studies at fixed parameters. ``docs/fitting.md`` has the equations and the
assumptions.

References
----------
Gourieroux, C., Monfort, A., & Renault, E. (1993). Indirect inference. Journal of Applied
Econometrics 8, S85-S118.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy import optimize
from scipy.stats import t as student_t

from papa_analysis.decisions.datasets import decision_table, hand_keys
from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit.fit import ESTIMATE_COLUMNS, SUMMARY_COLUMNS, FitResult
from papa_analysis.fit.likelihood import Design, decision_design
from papa_analysis.geometry import SIDES
from papa_analysis.inputs import (
    RandomState,
    check_fraction,
    check_integer,
    require_columns,
    require_dataset,
    require_instance,
)
from papa_analysis.model.params import DecisionParams
from papa_analysis.model.sequences import PASS, PICKUP, DecisionKind, decision_kind
from papa_analysis.parallel import parallel_map, spawn_seeds

#: Which agent-scale parameters are estimated on a log scale (the binding's coordinates).
LOG_SCALE: dict[str, bool] = {"sigma": True, "sigma_s": False, "delta_s": True}
#: Default calibration grids: they bracket the paper's sigma = 2.8 and the package's pass
#: parameters (sigma_s = 1.42, delta_s = 4) with room either way.
DEFAULT_GRIDS: dict[str, tuple[dict[str, float], ...]] = {
    PICKUP.name: tuple({"sigma": s} for s in (1.5, 2.1, 3.0, 4.2, 6.0)),
    PASS.name: tuple(
        {"sigma_s": s, "delta_s": d} for s in (1.3, 1.45, 1.6) for d in (2.0, 4.0, 8.0)
    ),
}
#: Ridge penalty of the auxiliary logistic regression (keeps it finite when the choices are
#: separated by the covariates, as nearly deterministic hysteresis makes them).
RIDGE: float = 1e-2


def _previous_choice(design: Design) -> np.ndarray:
    """+1 where the sequence's previous decision acted, -1 where it did not, 0 if none."""
    previous = np.r_[np.nan, design.y[:-1]]
    previous[design.start] = np.nan
    return np.where(previous == 1.0, 1.0, np.where(previous == 0.0, -1.0, 0.0))


def _regression(
    y: np.ndarray,
    covariate: np.ndarray,
    history: np.ndarray,
    what: str,
    groups: np.ndarray | None = None,
) -> tuple[float, float, float]:
    """``(intercept, slope, history)`` of the auxiliary logistic regression.

    With ``groups`` (an integer per row), each group has its own intercept and the
    intercept returned is their mean; groups whose scored choices are all alike carry no
    information on the slopes (their intercept would be infinite) and are left out.
    """
    rows = np.isfinite(y) & np.isfinite(covariate)
    if groups is not None:
        scored = groups[rows]
        n_groups = int(scored.max()) + 1 if scored.size else 0
        acted = np.bincount(scored, weights=y[rows], minlength=n_groups)
        counts = np.bincount(scored, minlength=n_groups)
        varied = (acted > 0) & (acted < counts)
        rows &= np.isin(groups, np.flatnonzero(varied))
    if rows.sum() < 3 or y[rows].min() == y[rows].max():
        raise NotIdentifiableError(
            f"auxiliary_statistics: the {what} decisions do not vary ({int(rows.sum())} "
            "scored, all alike), so they show no dependence on the drive"
        )
    if groups is None:
        intercepts = np.ones((rows.sum(), 1))
    else:
        _, codes = np.unique(groups[rows], return_inverse=True)
        intercepts = np.eye(codes.max() + 1)[codes]
    x = np.column_stack([intercepts, covariate[rows], history[rows]])
    b = _logistic_regression(x, y[rows], RIDGE * math.sqrt(rows.sum()), intercepts.shape[1])
    return float(b[:-2].mean()), float(b[-2]), float(b[-1])


def _hand_distances(
    dataset: Any, table: pd.DataFrame, delays_s: Sequence[float]
) -> list[dict[str, np.ndarray]]:
    """Each side's hand-to-disc distance at each of ``delays_s`` after each row's disc
    appeared (one dict per delay; NaN outside the block's recorded times)."""
    trials = dataset.trials
    require_columns(trials, "trials", ["session_id", "block", "trial", "appear_time"])
    key = ["session_id", "block", "trial"]
    appear = (
        table[key]
        .astype({"session_id": str})
        .merge(trials[[*key, "appear_time"]].astype({"session_id": str}), on=key, how="left")
        ["appear_time"].to_numpy(float)
    )  # fmt: skip
    frames = dataset.frames
    require_columns(frames, "frames", ["session_id", "block", "point", "time", "x", "y"])
    row_block, frame_block, point = hand_keys(table, frames)
    x, y, t = (frames[c].to_numpy(float) for c in ("x", "y", "time"))
    disc_x, disc_y = table["disc_x"].to_numpy(float), table["disc_y"].to_numpy(float)
    out = [{side: np.full(len(table), np.nan) for side in SIDES} for _ in delays_s]
    for code, side in enumerate(SIDES):
        keep = np.flatnonzero(
            (point == code) & (frame_block >= 0) & np.isfinite(x) & np.isfinite(y)
        )
        keep = keep[np.lexsort((t[keep], frame_block[keep]))]  # by block, then time (stable)
        blocks = frame_block[keep]
        for block in np.unique(row_block):
            lo, hi = np.searchsorted(blocks, [block, block + 1])
            if lo == hi:
                continue
            rows = np.flatnonzero(row_block == block)
            track = keep[lo:hi]
            for by_side, delay in zip(out, delays_s, strict=True):
                at = appear[rows] + delay
                hx = np.interp(at, t[track], x[track], left=np.nan, right=np.nan)
                hy = np.interp(at, t[track], y[track], left=np.nan, right=np.nan)
                by_side[side][rows] = np.hypot(hx - disc_x[rows], hy - disc_y[rows])
    return out


def _decisions(
    dataset: Any, kind: DecisionKind, conditions: Sequence[str] | None, params: DecisionParams
) -> tuple[pd.DataFrame, Design]:
    table = decision_table(dataset, kind.name, conditions=conditions)
    return table, decision_design(table, kind, params)


def _pickup_statistics(
    dataset: Any, conditions: Sequence[str] | None, params: DecisionParams
) -> dict[str, float]:
    table, design = _decisions(dataset, PICKUP, conditions, params)
    # the design's rows are in sequence order: the table's rows in the same order
    order = table.astype({"session_id": str}).sort_values(
        ["session_id", "block", "trial"], kind="stable"
    )
    history = _previous_choice(design)
    delta = {s: params.pickup_delta(order[f"height_{s}"].to_numpy(float)) for s in SIDES}
    out = {}
    for delay, d in zip(
        PICKUP_DELAYS_S, _hand_distances(dataset, order, PICKUP_DELAYS_S), strict=True
    ):
        drive = delta["A"] * d["A"] / order["arm_length_A"].to_numpy(float) - delta["B"] * d[
            "B"
        ] / order["arm_length_B"].to_numpy(float)
        _, slope, _ = _regression(design.y, drive, history, "pick-up")
        out[f"log_distance_slope_{round(1000 * delay)}ms"] = math.log(max(-slope, 1e-6))
    return out


def _pass_statistics(
    dataset: Any, conditions: Sequence[str] | None, params: DecisionParams
) -> dict[str, float]:
    _, design = _decisions(dataset, PASS, conditions, params)
    # One intercept per holder's sequence (a person in a block): people's thresholds
    # differ, and pooled over them a person's own tendency would read as hysteresis (who
    # passes often passed last time too) and flatten the slope.
    intercept, slope, history = _regression(
        design.y, design.v, _previous_choice(design), "pass", np.cumsum(design.start) - 1
    )
    return {
        "threshold": -intercept / slope,
        "hysteresis_width": history / abs(slope),
        "log_distance_slope": math.log(max(slope, 1e-6)),
    }


#: Delays after a disc's appearance at which the pick-up statistics read the hands (s):
#: the actors' mean reaction delay, and early in the reach.
PICKUP_DELAYS_S: tuple[float, ...] = (0.35, 0.5)

_STATISTICS: dict[str, Callable[[Any, Sequence[str] | None, DecisionParams], dict[str, float]]] = {
    PICKUP.name: _pickup_statistics,
    PASS.name: _pass_statistics,
}


def _logistic_regression(
    x: np.ndarray, y: np.ndarray, ridge: float, n_intercepts: int = 1
) -> np.ndarray:
    """Coefficients of ``logit P(y = 1) = x b`` by Newton's method; the first
    ``n_intercepts`` columns are intercepts, the slopes after them ridge-penalised."""
    b = np.zeros(x.shape[1])
    penalty = np.full(x.shape[1], ridge)
    penalty[:n_intercepts] = 0.0
    for _ in range(100):
        p = 1.0 / (1.0 + np.exp(-(x @ b)))
        gradient = x.T @ (y - p) - penalty * b
        hessian = (x * (p * (1 - p))[:, None]).T @ x + np.diag(penalty)
        change = np.linalg.solve(hessian, gradient)
        b = b + change
        if np.max(np.abs(change)) < 1e-10:
            break
    return b


def auxiliary_statistics(
    data: Any,
    decision: str | DecisionKind = "pickup",
    *,
    conditions: Sequence[str] | None = ("HHI",),
    params: DecisionParams | None = None,
) -> pd.Series:
    """The statistics the agent-scale fit matches between the data and simulated studies.

    Parameters
    ----------
    data : papa_analysis.io.Dataset
        A study (the pick-up statistics read its frames).
    decision : {"pickup", "pass"}
        Which decision.
    conditions : sequence of str, optional
        The conditions used (default HHI, the pairs the calibration simulates).
    params : DecisionParams, optional
        The pick-up's height scaling ``delta = (h / h_ref) ** gamma``.

    Returns
    -------
    pandas.Series
        Pick-up: ``log_distance_slope_<ms>ms``, the log of how steeply the choice follows
        the drive covariate at each of :data:`PICKUP_DELAYS_S`; pass: ``threshold``,
        ``hysteresis_width`` and ``log_distance_slope``.

    Raises
    ------
    InputError
        For invalid data or options.
    NotIdentifiableError
        If the decisions do not vary (the regression has nothing to fit).

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> stats = auxiliary_statistics(load_dataset("tests/data/example-dataset"), conditions=None)
    >>> stats.index.tolist()
    ['log_distance_slope_350ms', 'log_distance_slope_500ms']
    """
    kind = decision_kind(decision)
    require_dataset(data, "auxiliary_statistics: data")
    params = DecisionParams() if params is None else params
    require_instance(params, "params", DecisionParams, "a DecisionParams")
    return pd.Series(_STATISTICS[kind.name](data, conditions, params), name=kind.name)


@dataclass(frozen=True)
class AgentCalibration:
    """Simulated studies on a parameter grid and their auxiliary statistics.

    Attributes
    ----------
    decision : {"pickup", "pass"}
        Which decision.
    runs : pandas.DataFrame
        One row per simulated study: ``point`` (grid point), ``replicate``, the true
        parameters (``sigma``; or ``sigma_s``, ``delta_s``), the statistics of
        :func:`auxiliary_statistics` and ``error`` (why a study gave no statistics, else
        empty).
    params : DecisionParams
        The height scaling used for the pick-up statistic (also used on the data).
    """

    decision: str
    runs: pd.DataFrame
    params: DecisionParams

    @property
    def parameters(self) -> tuple[str, ...]:
        """The agent-scale parameters."""
        return decision_kind(self.decision).parameters

    @property
    def statistics(self) -> tuple[str, ...]:
        """The auxiliary statistics' names."""
        return tuple(
            c
            for c in self.runs.columns
            if c not in (*self.parameters, "point", "replicate", "error")
        )


def _calibration_run(item: tuple[Any, ...]) -> dict[str, Any]:
    point, replicate, truth, simulate, decision, params, seed = item
    row: dict[str, Any] = {"point": point, "replicate": replicate, **truth, "error": ""}
    try:
        stats = auxiliary_statistics(simulate(truth, seed), decision, params=params)
        row.update(stats.to_dict())
    except NotIdentifiableError as exc:
        row["error"] = str(exc)
    return row


def calibrate_agent_scale(
    simulate: Callable[[Mapping[str, float], Any], Any],
    grid: pd.DataFrame | Sequence[Mapping[str, float]] | None = None,
    *,
    decision: str = "pickup",
    n_replicates: int = 3,
    params: DecisionParams | None = None,
    random_state: RandomState = 0,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> AgentCalibration:
    """Simulate studies on a grid of agent-scale parameters and compute their statistics.

    Parameters
    ----------
    simulate : callable
        ``simulate(truth, random_state)`` returns a dataset of the observed design whose
        actors decide continuously with the parameters ``truth``, e.g.
        :class:`papa_analysis.simulate.decision_studies.DecisionStudy` (``.like(data)``);
        picklable when ``jobs > 1``.
    grid : DataFrame or sequence of mappings, optional
        The grid: one row per point with the decision's parameters (pick-up ``sigma``,
        at least 3 distinct values; pass ``sigma_s`` and ``delta_s``, at least 6 distinct
        points, e.g. a 3 x 3 grid), bracketing the expected estimate; default
        :data:`DEFAULT_GRIDS`.
    decision : {"pickup", "pass"}
        Which decision.
    n_replicates : int
        Studies simulated per grid point.
    params : DecisionParams, optional
        The pick-up statistic's height scaling (gamma): the simulated actors' own (the
        simulated humans use ``pickup_height_exponent=0``).
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        One stream per study (:func:`papa_analysis.parallel.spawn_seeds`).
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over studies.

    Returns
    -------
    AgentCalibration

    Raises
    ------
    InputError
        If ``simulate`` is not callable, the grid lacks a parameter or has too few points.

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol, StudyConfig
    >>> from papa_analysis.simulate.decision_studies import DecisionStudy
    >>> sim = DecisionStudy(1, StudyConfig(protocol=Protocol(n_blocks=1, n_trials=30)))
    >>> cal = calibrate_agent_scale(sim, [{"sigma": s} for s in (2.0, 3.0, 4.0)],
    ...                             n_replicates=1)
    >>> cal.runs["sigma"].tolist()
    [2.0, 3.0, 4.0]
    """
    if not callable(simulate):
        raise InputError(
            "simulate: expected a callable simulate(truth, random_state) returning a dataset, "
            f"got {type(simulate).__name__}"
        )
    kind = decision_kind(decision)
    points = _grid(DEFAULT_GRIDS[kind.name] if grid is None else grid, kind)
    n_replicates = check_integer(n_replicates, "n_replicates", minimum=1)
    params = DecisionParams() if params is None else params
    require_instance(params, "params", DecisionParams, "a DecisionParams")
    seeds = spawn_seeds(random_state, len(points) * n_replicates)
    items = [
        (i, r, points[i], simulate, kind.name, params, seeds[i * n_replicates + r])
        for i in range(len(points))
        for r in range(n_replicates)
    ]
    rows = parallel_map(
        _calibration_run,
        items,
        jobs=jobs,
        executor=executor,
        progress="agent-scale calibration" if progress else None,
    )
    return AgentCalibration(kind.name, pd.DataFrame(rows), params)


def _grid(grid: Any, kind: DecisionKind) -> list[dict[str, float]]:
    if isinstance(grid, pd.DataFrame):
        records = grid.to_dict("records")
    elif isinstance(grid, Sequence) and all(isinstance(g, Mapping) for g in grid):
        records = [dict(g) for g in grid]
    else:
        raise InputError(
            f"grid: expected a DataFrame or a sequence of mappings, got {type(grid).__name__}"
        )
    points = []
    for record in records:
        missing = [p for p in kind.parameters if p not in record]
        if missing:
            raise InputError(f"grid: a point lacks {missing}; expected {list(kind.parameters)}")
        values = {p: float(record[p]) for p in kind.parameters}
        if not all(math.isfinite(v) and v > 0 for v in values.values()):
            raise InputError(f"grid: parameters must be finite and > 0, got {values}")
        points.append(values)
    distinct = len({tuple(p.values()) for p in points})
    if distinct < _n_terms(len(kind.parameters)):
        raise InputError(
            f"grid: {distinct} distinct point(s); the {kind.name} binding function (a "
            f"quadratic in {len(kind.parameters)} parameter(s)) needs at least "
            f"{_n_terms(len(kind.parameters))}"
        )
    return points


def _n_terms(p: int) -> int:
    return 1 + p + p * (p + 1) // 2


def _terms(phi: np.ndarray) -> np.ndarray:
    """Quadratic response-surface terms of each row of ``phi``: 1, phi_j, phi_j phi_k."""
    phi = np.atleast_2d(phi)
    p = phi.shape[1]
    cols = [np.ones(len(phi))] + [phi[:, j] for j in range(p)]
    cols += [phi[:, j] * phi[:, k] for j in range(p) for k in range(j, p)]
    return np.column_stack(cols)


def _terms_jacobian(phi: np.ndarray) -> np.ndarray:
    """``d terms / d phi`` at one point: shape (n_terms, p)."""
    p = phi.size
    rows = [np.zeros(p)] + [np.eye(p)[j] for j in range(p)]
    for j in range(p):
        for k in range(j, p):
            d = np.zeros(p)
            d[j] += phi[k]
            d[k] += phi[j]
            rows.append(d)
    return np.vstack(rows)


def _to_phi(values: np.ndarray, names: Sequence[str]) -> np.ndarray:
    log = np.array([LOG_SCALE[n] for n in names])
    return np.where(log, np.log(np.where(log, values, 1.0)), values)


def _from_phi(phi: np.ndarray, names: Sequence[str]) -> np.ndarray:
    log = np.array([LOG_SCALE[n] for n in names])
    with np.errstate(over="ignore"):
        return np.where(log, np.exp(phi), phi)


def fit_agent_scale(
    data: Any,
    calibration: AgentCalibration,
    *,
    conditions: Sequence[str] | None = ("HHI",),
    ci_level: float = 0.95,
) -> FitResult:
    """Estimate the decision's parameters on the agent's scale (indirect inference).

    Parameters
    ----------
    data : papa_analysis.io.Dataset or pandas.DataFrame
        The observed study, or its decision table.
    calibration : AgentCalibration
        From :func:`calibrate_agent_scale` with a simulator of this design.
    conditions : sequence of str, optional
        With a dataset: the conditions used (default HHI, as the calibration simulates).
    ci_level : float
        Coverage of the intervals.

    Returns
    -------
    FitResult
        ``scale="agent"``, pooled: ``estimates`` has one row per agent-scale parameter
        (``ci_method`` ``indirect-inference``; ``lower_bound``/``upper_bound`` the grid's
        range, ``at_bound`` True when the estimate lies outside it);
        ``summary`` the number of decisions, the statistics' misfit (``log_likelihood``:
        minus half the squared standardised distance between the data's statistics and the
        binding function at the estimate) and a ``note``; ``bootstrap`` holds the data's
        statistics (``parameter`` = statistic).

    Raises
    ------
    InputError
        For an invalid calibration, data or level.
    NotIdentifiableError
        If the calibration has too few usable studies or its statistics do not change
        with the parameters (the binding function cannot be inverted).

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol, StudyConfig
    >>> from papa_analysis.simulate.decision_studies import DecisionStudy
    >>> sim = DecisionStudy(1, StudyConfig(protocol=Protocol(n_blocks=1, n_trials=30)))
    >>> cal = calibrate_agent_scale(sim, [{"sigma": s} for s in (2.0, 3.0, 4.0)],
    ...                             n_replicates=2)
    >>> fit = fit_agent_scale(sim({"sigma": 3.0}, 7), cal)
    >>> fit.scale, fit.estimates["parameter"].tolist()
    ('agent', ['sigma'])
    """
    require_instance(calibration, "calibration", AgentCalibration, "an AgentCalibration")
    level = check_fraction(ci_level, "ci_level")
    kind = decision_kind(calibration.decision)
    names, stats = calibration.parameters, calibration.statistics
    observed = auxiliary_statistics(data, kind, conditions=conditions, params=calibration.params)[
        list(stats)
    ].to_numpy(float)
    runs = calibration.runs.dropna(subset=list(stats))
    runs = runs[np.all(np.isfinite(runs[list(stats)].to_numpy(float)), axis=1)]
    n_terms = _n_terms(len(names))
    if len(runs) < n_terms + 2 or runs["point"].nunique() < n_terms:
        raise NotIdentifiableError(
            f"fit_agent_scale: {len(runs)} usable simulated studies on "
            f"{runs['point'].nunique()} grid points; the binding function needs at least "
            f"{n_terms} points and {n_terms + 2} studies"
        )
    phi = _to_phi(runs[list(names)].to_numpy(float), names)
    s = runs[list(stats)].to_numpy(float)
    x = _terms(phi)
    coef, *_ = np.linalg.lstsq(x, s, rcond=None)
    resid = s - x @ coef
    cov_s = resid.T @ resid / max(len(runs) - n_terms, 1)
    w = np.linalg.inv(cov_s)

    def misfit(p: np.ndarray) -> np.ndarray:
        r = _terms(p[None, :])[0] @ coef - observed
        return np.linalg.cholesky(w).T @ r

    # start from the grid point whose fitted statistics lie nearest the data's
    grid_phi = np.unique(phi, axis=0)
    start = grid_phi[np.argmin([np.sum(misfit(g) ** 2) for g in grid_phi])]
    solved = optimize.least_squares(misfit, start, method="lm")
    estimate = solved.x
    jac = (_terms_jacobian(estimate).T @ coef).T  # d stats / d phi
    if np.linalg.cond(jac) > 1e8:
        raise NotIdentifiableError(
            f"fit_agent_scale: the {kind.name} statistics {list(stats)} do not change with "
            f"{list(names)} near the estimate; widen the calibration grid"
        )
    x0 = _terms(estimate[None, :])[0]
    leverage = float(x0 @ np.linalg.pinv(x.T @ x) @ x0)
    # the weighted (optimal) estimator's covariance; J^-1 Sigma J^-T when exactly identified
    cov_phi = (1.0 + leverage) * np.linalg.inv(jac.T @ w @ jac)
    se_phi = np.sqrt(np.clip(np.diag(cov_phi), 0.0, None))
    # Sigma is estimated from the calibration's residuals: Student's t with their degrees
    # of freedom, not the normal quantile
    z = float(student_t.ppf((1 + level) / 2, max(len(runs) - n_terms, 1)))
    value = _from_phi(estimate, names)
    low, high = _from_phi(estimate - z * se_phi, names), _from_phi(estimate + z * se_phi, names)
    lo_grid, hi_grid = runs[list(names)].min().to_numpy(), runs[list(names)].max().to_numpy()
    outside = (value < lo_grid) | (value > hi_grid)
    log = np.array([LOG_SCALE[n] for n in names])
    estimates = pd.DataFrame(
        {
            "group": "all",
            "parameter": list(names),
            "estimate": value,
            "se": np.where(log, value * se_phi, se_phi),
            "ci_low": low,
            "ci_high": high,
            "ci_method": "indirect-inference",
            "lower_bound": lo_grid,
            "upper_bound": hi_grid,
            "at_bound": outside,
            "identifiable": np.isfinite(se_phi),
            "fixed": False,
        }
    )[list(ESTIMATE_COLUMNS)]
    messages = [
        f"{kind.name} agent-scale fit: {n} = {v:.4g} lies outside the calibration grid "
        f"[{lo:.4g}, {hi:.4g}]; the binding function is extrapolated (recalibrate around it)"
        for n, v, lo, hi, out in zip(names, value, lo_grid, hi_grid, outside, strict=True)
        if out
    ]
    table = decision_table(data, kind.name, conditions=conditions)
    summary = dict.fromkeys(SUMMARY_COLUMNS, math.nan)
    summary.update(
        group="all",
        n_decisions=int(table[kind.label].notna().sum()),
        n_blocks=int(table[["session_id", "block"]].drop_duplicates().shape[0]),
        n_sessions=int(table["session_id"].nunique()),
        log_likelihood=-0.5 * float(np.sum(solved.fun**2)),
        n_parameters=len(names),
        converged=bool(solved.success),
        note=f"indirect inference on {len(runs)} simulated studies",
    )
    statistics = pd.DataFrame(
        {
            "group": "all",
            "replicate": -1,
            "parameter": list(stats),
            "estimate": observed,
            "converged": True,
        }
    )
    return FitResult(
        decision=kind.name,
        by="pooled",
        delta="height" if kind.height_scaled else None,
        estimates=estimates,
        summary=pd.DataFrame([summary], columns=list(SUMMARY_COLUMNS)),
        predictions=pd.DataFrame(),
        cv=pd.DataFrame(),
        bootstrap=statistics,
        warnings=tuple(messages),
        scale="agent",
    )
