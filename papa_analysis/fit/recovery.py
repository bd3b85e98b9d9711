"""Parameter recovery: simulate decisions with known parameters, fit, report bias and coverage.

:func:`parameter_recovery` takes any simulator ``simulate(truth, random_state) -> data`` (a decision
table or a dataset), so it can check the estimator on choices drawn from the fitted model
itself (:class:`ModelSimulator`, on synthetic covariates or on the covariates of a real or
simulated study) or on whole simulated studies (a function around
:func:`papa_analysis.simulate.simulate_study`, as ``benchmarks/bench_fit.py`` does; this
module does not import the simulator). For every true parameter set and replicate it
records the estimate and whether its interval covers the truth; the summary gives the
median estimate, bias, relative bias, RMSE and coverage per parameter.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit.fit import FITS, FitWarning
from papa_analysis.fit.likelihood import (
    Design,
    Parameterisation,
    choice_probability,
    decision_design,
    parameterisation,
)
from papa_analysis.geometry import TARGET_COLORS, TaskGeometry
from papa_analysis.inputs import (
    RandomState,
    check_integer,
    check_random_state,
    require_columns,
    require_instance,
)
from papa_analysis.model.params import DecisionParams
from papa_analysis.model.sequences import PASS, PICKUP, decision_kind, integrate_sequences
from papa_analysis.parallel import parallel_map, spawn_seeds
from papa_analysis.plotting import Plot, axes_or_new


def theta_from(truth: Mapping[str, float], model: Parameterisation) -> np.ndarray:
    """Natural-scale parameter values to the optimiser's ``theta``.

    Parameters
    ----------
    truth : mapping
        Values by parameter name (every free parameter of ``model``, ``kappa`` included).
    model : Parameterisation
        The parameterisation.

    Returns
    -------
    numpy.ndarray
        ``theta``.

    Raises
    ------
    InputError
        If a parameter is missing or a scale parameter is not positive.
    """
    missing = [n for n in model.names if n not in truth]
    if missing:
        raise InputError(f"truth: missing value(s) for {missing}; expected {list(model.names)}")
    values = np.array([float(truth[n]) for n in model.names])
    log = np.asarray(model.log_scale)
    if np.any(values[log] <= 0) or not np.all(np.isfinite(values)):
        raise InputError(f"truth: scale parameters must be finite and > 0, got {dict(truth)}")
    return np.where(log, np.log(np.where(log, values, 1.0)), values)


def simulate_choices(
    table: pd.DataFrame,
    decision: str,
    truth: Mapping[str, float],
    *,
    delta: str = "height",
    params: DecisionParams | None = None,
    random_state: RandomState = 0,
) -> pd.DataFrame:
    """Replace a decision table's choices by draws from the model with parameters ``truth``.

    The covariates (hand distances, heights, arm lengths, targets) and the trial structure
    stay; the state is carried as in the fit and each choice is drawn with probability
    ``1 / (1 + exp(-kappa x))``.

    Parameters
    ----------
    table : pandas.DataFrame
        A pick-up or pass decision table.
    decision : {"pickup", "pass"}
        Which decision.
    truth : mapping
        Parameter values by name (see :func:`theta_from`).
    delta : str
        Pick-up delta parameterisation.
    params : DecisionParams, optional
        Euler steps, step size, reference height.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        Random state (:func:`papa_analysis.inputs.check_random_state`).

    Returns
    -------
    pandas.DataFrame
        The table in sequence order with ``pickup_side`` (A/B; still missing where nobody
        picked up) or ``passed`` drawn.

    Raises
    ------
    InputError
        For an unknown decision or incomplete ``truth``.

    Examples
    --------
    >>> truth = {"sigma_s": 1.45, "delta_s": 4.0, "kappa": 8.0}
    >>> t = synthetic_decisions("pass", truth, n_sessions=2)
    >>> sorted(simulate_choices(t, "pass", truth)["passed"].unique())
    [np.False_, np.True_]
    """
    params = DecisionParams() if params is None else params
    kind = decision_kind(decision)
    design = decision_design(table, kind, params)
    model = parameterisation(design, delta)
    theta = theta_from(truth, model)
    x = integrate_sequences(
        model.alpha(theta, design), design.start, n_steps=params.n_steps, step=params.step
    )
    p = choice_probability(math.exp(theta[-1]) * x)
    act = check_random_state(random_state).random(design.n) < p
    out = _in_design_order(table, design)
    # a trial nobody picked up stays without a choice
    out[kind.label] = kind.labels(act, out[kind.label].notna().to_numpy()).array
    return out


def _in_design_order(table: pd.DataFrame, design: Design) -> pd.DataFrame:
    keyed = table.reset_index(drop=True)
    index = pd.MultiIndex.from_frame(
        keyed[["session_id", "block", "trial"]].astype({"session_id": str})
    )
    wanted = pd.MultiIndex.from_frame(design.keys.astype({"session_id": str}))
    return keyed.iloc[index.get_indexer(wanted)].reset_index(drop=True)


def synthetic_decisions(
    decision: str,
    truth: Mapping[str, float],
    *,
    n_sessions: int = 10,
    n_blocks: int = 2,
    n_trials: int = 150,
    delta: str = "height",
    params: DecisionParams | None = None,
    random_state: RandomState = 0,
) -> pd.DataFrame:
    """A decision table with synthetic covariates and choices drawn from the model.

    Each session has two participants (heights normal 1.70 +- 0.08 m, arm length 0.332 x
    height) who switch sides between blocks. Pick-up: each hand's distance to the disc is
    uniform in 0.6-1.5 m. Pass: targets are drawn uniformly, the holder's side at random,
    and the rest-to-target distance comes from the default :class:`TaskGeometry`.

    Parameters
    ----------
    decision : {"pickup", "pass"}
        Which table.
    truth : mapping
        Parameter values (see :func:`theta_from`).
    n_sessions, n_blocks, n_trials : int
        Size of the synthetic study.
    delta : str
        Pick-up delta parameterisation of ``truth``.
    params : DecisionParams, optional
        Euler steps, step size, reference height.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        Random state (:func:`papa_analysis.inputs.check_random_state`).

    Returns
    -------
    pandas.DataFrame
        The columns the fit needs: ``session_id, block, trial, actor_A, actor_B`` and, for
        the pick-up, ``pickup_side``, ``hand_disc_distance_*``, ``arm_length_*``,
        ``height_*``; for the pass, ``holder_id, holder_side, passed,
        holder_rest_target_distance, arm_length_*``.

    Raises
    ------
    InputError
        For an unknown decision, a size below 1 or incomplete ``truth``.

    Examples
    --------
    >>> t = synthetic_decisions("pickup", {"sigma": 2.8, "kappa": 8.0}, n_sessions=1)
    >>> len(t), sorted(t["pickup_side"].unique())
    (300, ['A', 'B'])
    """
    for name, value in (("n_sessions", n_sessions), ("n_blocks", n_blocks), ("n_trials", n_trials)):
        check_integer(value, name, minimum=1)
    decision = decision_kind(decision).name
    cov_seed, choice_seed = spawn_seeds(random_state, 2)
    rng = np.random.default_rng(cov_seed)
    heights = rng.normal(1.70, 0.08, (n_sessions, 2)).round(4)
    rows = []
    for s in range(n_sessions):
        ids = (f"s{s + 1:02d}-p1", f"s{s + 1:02d}-p2")
        for b in range(1, n_blocks + 1):
            order = (0, 1) if b % 2 else (1, 0)
            for t in range(1, n_trials + 1):
                rows.append(
                    (
                        f"s{s + 1:02d}",
                        b,
                        t,
                        ids[order[0]],
                        ids[order[1]],
                        heights[s, order[0]],
                        heights[s, order[1]],
                    )
                )
    table = pd.DataFrame(
        rows, columns=["session_id", "block", "trial", "actor_A", "actor_B", "height_A", "height_B"]
    )
    for side in ("A", "B"):
        table[f"arm_length_{side}"] = (0.332 * table[f"height_{side}"]).round(4)
    _SYNTHETIC_COVARIATES[decision](table, rng)
    return simulate_choices(
        table, decision, truth, delta=delta, params=params, random_state=choice_seed
    )


def _pickup_covariates(table: pd.DataFrame, rng: np.random.Generator) -> None:
    n = len(table)
    table["hand_disc_distance_A"] = rng.uniform(0.6, 1.5, n)
    table["hand_disc_distance_B"] = rng.uniform(0.6, 1.5, n)
    table["pickup_side"] = "A"


def _pass_covariates(table: pd.DataFrame, rng: np.random.Generator) -> None:
    n = len(table)
    geometry = TaskGeometry()
    side = np.where(rng.random(n) < 0.5, "A", "B")
    colors = np.asarray(TARGET_COLORS)[rng.integers(0, 5, n)]
    table["holder_side"] = side
    table["holder_id"] = np.where(side == "A", table["actor_A"], table["actor_B"])
    table["holder_rest_target_distance"] = [
        round(geometry.rest_distance_to_target(sd, c), 9)
        for sd, c in zip(side, colors, strict=True)
    ]
    table["passed"] = False


#: Each decision's synthetic covariates (and a placeholder choice), added to a trial table.
_SYNTHETIC_COVARIATES: dict[str, Callable[[pd.DataFrame, np.random.Generator], None]] = {
    PICKUP.name: _pickup_covariates,
    PASS.name: _pass_covariates,
}


@dataclass(frozen=True)
class ModelSimulator:
    """A simulator for :func:`parameter_recovery` that draws choices from the model itself.

    Attributes
    ----------
    decision : {"pickup", "pass"}
        Which decision.
    table : pandas.DataFrame, optional
        Covariates to keep (e.g. the decision table of a simulated or recorded study);
        default: :func:`synthetic_decisions` with ``size``.
    delta : str
        Pick-up delta parameterisation of the truths.
    size : dict
        ``n_sessions``, ``n_blocks``, ``n_trials`` of the synthetic covariates.
    params : DecisionParams
        Euler steps, step size, reference height.

    Examples
    --------
    >>> sim = ModelSimulator("pickup", size={"n_sessions": 1})
    >>> len(sim({"sigma": 2.8, "kappa": 8.0}, 1))
    300
    """

    decision: str
    table: pd.DataFrame | None = None
    delta: str = "height"
    size: dict[str, int] = field(default_factory=dict)
    params: DecisionParams = field(default_factory=DecisionParams)

    def __call__(self, truth: Mapping[str, float], random_state: RandomState) -> pd.DataFrame:
        """Draw one data set with parameters ``truth`` from ``random_state``."""
        if self.table is None:
            return synthetic_decisions(
                self.decision,
                truth,
                delta=self.delta,
                params=self.params,
                random_state=random_state,
                **self.size,
            )
        return simulate_choices(
            self.table,
            self.decision,
            truth,
            delta=self.delta,
            params=self.params,
            random_state=random_state,
        )


@dataclass(frozen=True)
class RecoveryResult:
    """Outcome of :func:`parameter_recovery`.

    Attributes
    ----------
    replicates : pandas.DataFrame
        One row per truth, replicate and parameter: ``truth_id``, ``replicate``,
        ``parameter``, ``true``, ``estimate``, ``ci_low``, ``ci_high``, ``covered`` (bool;
        False when no interval), ``at_bound``, ``identifiable``, ``n_warnings``, ``error``
        (the NotIdentifiableError message when the replicate could not be fitted, else
        empty).
    summary : pandas.DataFrame
        One row per truth and parameter: ``truth_id``, ``parameter``, ``true``, ``n``
        (replicates fitted), ``median``, ``mean``, ``bias`` (median - true),
        ``relative_bias`` (bias / true), ``rmse``, ``coverage`` (share of fitted replicates
        whose interval covers the truth), ``median_ci_width``, ``n_at_bound``, ``n_failed``.
    truths : pandas.DataFrame
        The true parameter sets, one row per ``truth_id``.
    """

    replicates: pd.DataFrame
    summary: pd.DataFrame
    truths: pd.DataFrame


def _replicate(
    item: tuple[int, int, dict[str, float], Any, str, dict[str, Any], Any],
) -> list[tuple]:
    truth_id, rep, truth, simulate, decision, fit_options, seed = item
    sim_seed, fit_seed = seed.spawn(2)
    data = simulate(truth, sim_seed)
    fit = FITS[decision]
    names = [n for n in truth]
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", FitWarning)
            result = fit(data, random_state=np.random.default_rng(fit_seed), jobs=1, **fit_options)
    except NotIdentifiableError as exc:
        return [
            (
                truth_id,
                rep,
                n,
                truth[n],
                math.nan,
                math.nan,
                math.nan,
                False,
                False,
                False,
                0,
                str(exc),
            )
            for n in names
        ]
    est = result.estimates.set_index("parameter")
    n_warn = sum(issubclass(w.category, FitWarning) for w in caught)
    rows = []
    for n in names:
        if n not in est.index:
            raise InputError(
                f"truth: {n!r} is not a parameter of the fit; it has {list(est.index)}"
            )
        r = est.loc[n]
        covered = (
            bool(r["ci_low"] <= truth[n] <= r["ci_high"]) if np.isfinite(r["ci_low"]) else False
        )
        rows.append(
            (
                truth_id,
                rep,
                n,
                truth[n],
                float(r["estimate"]),
                float(r["ci_low"]),
                float(r["ci_high"]),
                covered,
                bool(r["at_bound"]),
                bool(r["identifiable"]),
                n_warn,
                "",
            )
        )
    return rows


#: The columns of :attr:`RecoveryResult.replicates`, in order.
_REPLICATE_COLUMNS = (
    "truth_id",
    "replicate",
    "parameter",
    "true",
    "estimate",
    "ci_low",
    "ci_high",
    "covered",
    "at_bound",
    "identifiable",
    "n_warnings",
    "error",
)
#: Those :func:`recovery_summary` reads.
_SUMMARISED_COLUMNS = tuple(
    c for c in _REPLICATE_COLUMNS if c not in ("replicate", "identifiable", "n_warnings", "error")
)


def parameter_recovery(
    simulate: Callable[[Mapping[str, float], Any], Any],
    truths: pd.DataFrame | Sequence[Mapping[str, float]],
    *,
    decision: str = "pickup",
    n_replicates: int = 20,
    fit_options: Mapping[str, Any] | None = None,
    random_state: RandomState = 0,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> RecoveryResult:
    """Simulate with known parameters, fit, and summarise bias and interval coverage.

    Parameters
    ----------
    simulate : callable
        ``simulate(truth, random_state)`` returns a decision table or a dataset for the
        parameter values ``truth`` (a dict) drawn from ``random_state`` (a SeedSequence,
        the replicate's own stream). Must be
        picklable (a module-level function or a :class:`ModelSimulator`) when ``jobs > 1``.
    truths : DataFrame or sequence of mappings
        The true parameter sets, one per row; columns are parameter names of the fit
        (``kappa`` included when ``simulate`` needs it; only the fit's parameters named here
        are scored).
    decision : {"pickup", "pass"}
        Which fit (:func:`~papa_analysis.fit.fit.fit_pickup` or
        :func:`~papa_analysis.fit.fit.fit_pass`, pooled).
    n_replicates : int
        Replicates per truth.
    fit_options : mapping, optional
        Passed to the fit (e.g. ``delta``, ``bootstrap``, ``cv_folds``; ``by`` must stay
        pooled).
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        Root of the replicates' random streams (:func:`papa_analysis.parallel.spawn_seeds`).
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over replicates; ``progress`` shows
        a bar.

    Returns
    -------
    RecoveryResult
        Per-replicate and summary tables.

    Raises
    ------
    InputError
        For a ``simulate`` that is not callable, no truths (or not a table or sequence of
        mappings), an invalid count or a ``by`` other than pooled.

    Examples
    --------
    >>> sim = ModelSimulator("pickup", size={"n_sessions": 2})
    >>> res = parameter_recovery(sim, [{"sigma": 2.8, "kappa": 8.0}], n_replicates=2,
    ...                          fit_options={"cv_folds": 0, "n_starts": 1})
    >>> res.summary["parameter"].tolist()
    ['sigma', 'kappa']
    """
    if not callable(simulate):
        raise InputError(
            "simulate: expected a callable simulate(truth, random_state), e.g. a "
            f"ModelSimulator, got {type(simulate).__name__}"
        )
    if not isinstance(truths, pd.DataFrame) and not (
        isinstance(truths, Sequence) and all(isinstance(t, Mapping) for t in truths)
    ):
        raise InputError(
            "truths: expected a DataFrame or a sequence of mappings (parameter -> value), "
            f"got {type(truths).__name__}"
        )
    truth_table = pd.DataFrame(
        list(truths) if not isinstance(truths, pd.DataFrame) else truths
    ).reset_index(drop=True)
    if truth_table.empty or truth_table.shape[1] == 0:
        raise InputError("truths: expected at least one parameter set")
    check_integer(n_replicates, "n_replicates", minimum=1)
    options = dict(fit_options or {})
    if options.get("by", "pooled") != "pooled":
        raise InputError(f"fit_options: recovery fits are pooled, got by={options['by']!r}")
    reserved = sorted({"jobs", "random_state", "executor"} & set(options))
    if reserved:
        raise InputError(
            f"fit_options: {reserved} are set by parameter_recovery (one seed and one process "
            "per replicate); remove them"
        )
    decision = decision_kind(decision).name
    seeds = spawn_seeds(random_state, len(truth_table) * n_replicates)
    items = [
        (
            i,
            r,
            {k: float(v) for k, v in truth_table.iloc[i].items()},
            simulate,
            decision,
            options,
            seeds[i * n_replicates + r],
        )
        for i in range(len(truth_table))
        for r in range(n_replicates)
    ]
    rows = [
        row
        for part in parallel_map(
            _replicate,
            items,
            jobs=jobs,
            executor=executor,
            progress="parameter recovery" if progress else None,
        )
        for row in part
    ]
    replicates = pd.DataFrame(rows, columns=list(_REPLICATE_COLUMNS))
    truth_table.insert(0, "truth_id", np.arange(len(truth_table)))
    return RecoveryResult(replicates, recovery_summary(replicates), truth_table)


def recovery_summary(replicates: pd.DataFrame) -> pd.DataFrame:
    """Bias, RMSE and coverage per truth and parameter (see :class:`RecoveryResult`).

    Parameters
    ----------
    replicates : pandas.DataFrame
        :attr:`RecoveryResult.replicates`.

    Returns
    -------
    pandas.DataFrame
        :attr:`RecoveryResult.summary`.

    Raises
    ------
    InputError
        If ``replicates`` is not a table with the columns of
        :attr:`RecoveryResult.replicates` used here.

    Examples
    --------
    >>> r = pd.DataFrame({"truth_id": [0, 0], "parameter": ["s", "s"], "true": [2.0, 2.0],
    ...     "estimate": [1.9, 2.3], "ci_low": [1.5, 2.1], "ci_high": [2.5, 2.5],
    ...     "covered": [True, False], "at_bound": [False, False]})
    >>> recovery_summary(r)[["median", "coverage"]].round(2).values.tolist()
    [[2.1, 0.5]]
    """
    require_columns(replicates, "recovery_summary: replicates", _SUMMARISED_COLUMNS)
    out = []
    for (tid, name), part in replicates.groupby(["truth_id", "parameter"], sort=False):
        ok = part[np.isfinite(part["estimate"].to_numpy(dtype=float))]
        true = float(part["true"].iloc[0])
        est = ok["estimate"].to_numpy(dtype=float)
        median = float(np.median(est)) if est.size else math.nan
        out.append(
            {
                "truth_id": tid,
                "parameter": name,
                "true": true,
                "n": int(est.size),
                "median": median,
                "mean": float(est.mean()) if est.size else math.nan,
                "bias": median - true,
                "relative_bias": (median - true) / true if true else math.nan,
                "rmse": float(np.sqrt(np.mean((est - true) ** 2))) if est.size else math.nan,
                "coverage": float(ok["covered"].mean()) if est.size else math.nan,
                "median_ci_width": float(np.nanmedian(ok["ci_high"] - ok["ci_low"]))
                if est.size
                else math.nan,
                "n_at_bound": int(ok["at_bound"].sum()),
                "n_failed": int(len(part) - est.size),
            }
        )
    return pd.DataFrame(out)


def plot_recovery(result: RecoveryResult, parameter: str = "sigma", *, ax: Any = None) -> Plot:
    """Plot estimates (with intervals) against true values for one parameter.

    Parameters
    ----------
    result : RecoveryResult
        From :func:`parameter_recovery`.
    parameter : str
        Which parameter.
    ax : matplotlib Axes, optional
        Where to draw (default: a new figure's axes).

    Returns
    -------
    Plot
        The axes, and the points drawn: ``true``, ``jitter`` (horizontal offset),
        ``estimate``, ``ci_low``, ``ci_high``, ``covered``.

    Raises
    ------
    InputError
        If ``result`` is not a RecoveryResult or has no replicate of ``parameter``.

    Examples
    --------
    >>> r = RecoveryResult(pd.DataFrame({"parameter": ["s"], "true": [1.0], "estimate": [1.1],
    ...     "ci_low": [0.9], "ci_high": [1.3], "covered": [True]}), pd.DataFrame(), pd.DataFrame())
    >>> plot_recovery(r, "s").data["estimate"].tolist()
    [1.1]
    """
    require_instance(result, "plot_recovery: result", RecoveryResult, "a RecoveryResult")
    part = result.replicates[result.replicates["parameter"] == parameter]
    if part.empty:
        raise InputError(
            f"parameter: no replicate of {parameter!r}; the result has "
            f"{sorted(result.replicates['parameter'].unique())}"
        )
    ax = axes_or_new(ax)
    trues = np.sort(part["true"].unique())
    spacing = float(np.min(np.diff(trues))) if trues.size > 1 else max(abs(float(trues[0])), 1.0)
    rank = part.groupby("true").cumcount().to_numpy()
    count = part.groupby("true")["true"].transform("size").to_numpy()
    jitter = (rank - (count - 1) / 2) / np.maximum(count, 1) * 0.3 * spacing
    data = pd.DataFrame(
        {
            "true": part["true"].to_numpy(float),
            "jitter": jitter,
            "estimate": part["estimate"].to_numpy(float),
            "ci_low": part["ci_low"].to_numpy(float),
            "ci_high": part["ci_high"].to_numpy(float),
            "covered": part["covered"].to_numpy(bool),
        }
    )
    x = data["true"] + data["jitter"]
    for covered, color in ((True, "tab:blue"), (False, "tab:red")):
        sel = data["covered"] == covered
        ax.errorbar(
            x[sel],
            data["estimate"][sel],
            yerr=[
                data["estimate"][sel] - data["ci_low"][sel],
                data["ci_high"][sel] - data["estimate"][sel],
            ],
            fmt="o",
            ms=3,
            lw=0.8,
            color=color,
            label="interval covers the truth" if covered else "interval misses the truth",
        )
    lims = [float(trues.min() - spacing / 2), float(trues.max() + spacing / 2)]
    ax.plot(lims, lims, "k--", lw=0.8, label="estimate = truth")
    ax.set_xlabel(f"true {parameter}")
    ax.set_ylabel(f"estimated {parameter}")
    ax.legend(fontsize="small")
    return Plot(ax, data)
