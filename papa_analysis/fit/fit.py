"""Fit the decision model's parameters to observed pick-up and pass decisions.

:func:`fit_pickup` estimates sigma (and the delta scaling) of the pick-up drive (6) and
:func:`fit_pass` sigma_s and delta_s of the pass drive (4), each with the slope kappa of
the choice probability, by maximum likelihood (:mod:`papa_analysis.fit.likelihood`). The
decision state is carried from trial to trial exactly as in
:mod:`papa_analysis.decisions.model_prediction`. Fits are pooled, per pair (session) or
per participant; intervals are Wald intervals from the observed information or, with
``bootstrap=N``, percentile intervals over block (or session) bootstrap replicates; the
accuracy of the sign rule is reported on the fitted data and cross-validated on held-out
blocks. A parameter on a bound or not determined by the data raises a :class:`FitWarning`;
data that cannot determine the drive at all raise
:class:`~papa_analysis.errors.NotIdentifiableError`. See ``docs/fitting.md``.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import pandas as pd
from scipy.stats import norm
from tqdm.auto import tqdm

from papa_analysis.decisions.datasets import decision_table
from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit._optimise import maximise, starting_points, wald
from papa_analysis.fit.bootstrap import bootstrap_estimates, percentile_intervals
from papa_analysis.fit.likelihood import (
    DELTA_MODES,
    Design,
    Parameterisation,
    check_identifiable,
    choice_probability,
    decision_design,
    log_likelihood_and_gradient,
    parameterisation,
)
from papa_analysis.inputs import RandomState, check_fraction, check_integer
from papa_analysis.model.params import DecisionParams
from papa_analysis.model.sequences import PASS, PICKUP, decision_kind, integrate_sequences
from papa_analysis.parallel import spawn_seeds

By = Literal["pooled", "pair", "participant"]
BY_OPTIONS: tuple[str, ...] = ("pooled", "pair", "participant")
RESAMPLE_OPTIONS: tuple[str, ...] = ("block", "session")

ESTIMATE_COLUMNS: tuple[str, ...] = (
    "group",
    "parameter",
    "estimate",
    "se",
    "ci_low",
    "ci_high",
    "ci_method",
    "lower_bound",
    "upper_bound",
    "at_bound",
    "identifiable",
    "fixed",
)
SUMMARY_COLUMNS: tuple[str, ...] = (
    "group",
    "n_decisions",
    "n_blocks",
    "n_sessions",
    "log_likelihood",
    "n_parameters",
    "aic",
    "accuracy",
    "cv_accuracy",
    "cv_decisions",
    "converged",
    "note",
)


class FitWarning(UserWarning):
    """A fitted parameter sits on a bound, is not determined by the data, or a group was skipped."""


@dataclass(frozen=True)
class FitResult:
    """Outcome of :func:`fit_pickup` or :func:`fit_pass`.

    Attributes
    ----------
    decision : {"pickup", "pass"}
        Which decision was fitted.
    by : {"pooled", "pair", "participant"}
        How the data were grouped (one fit per group).
    delta : str or None
        The pick-up's delta parameterisation (None for the pass).
    estimates : pandas.DataFrame
        One row per group and parameter: ``group``; ``parameter`` (``sigma``, ``gamma``,
        ``delta[<actor>]``, ``kappa`` for the pick-up; ``sigma_s``, ``delta_s``, ``kappa``
        for the pass); ``estimate`` (natural scale); ``se`` (Wald: delta method; bootstrap:
        SD of the replicates); ``ci_low``, ``ci_high`` (the ``ci_level`` interval);
        ``ci_method`` (``wald`` or ``bootstrap-block`` / ``bootstrap-session``);
        ``lower_bound``, ``upper_bound`` (the search bounds, natural scale); ``at_bound``,
        ``identifiable``, ``fixed`` (bool; ``fixed`` marks the per-actor reference delta).
        Skipped groups have NaN estimates.
    summary : pandas.DataFrame
        One row per group: ``group``, ``n_decisions`` (scored decisions with a known drive),
        ``n_blocks``, ``n_sessions``, ``log_likelihood``, ``n_parameters``, ``aic``,
        ``accuracy`` (share predicted right by the sign of the state), ``cv_accuracy``
        (the same on held-out blocks, pooled over folds), ``cv_decisions``, ``converged``,
        ``note`` (why a group was skipped, else empty).
    predictions : pandas.DataFrame
        One row per group and decision: ``group, session_id, block, trial``, ``observed``
        (pick-up: side A/B; pass: bool), ``alpha`` (the drive: side A's pick-up drive, or
        the holder's pass drive), ``x`` (the state after the trial), ``p_act`` (the model's
        probability that side A picks up / the holder passes), ``predicted`` (by the sign of
        ``x``), ``correct``.
    cv : pandas.DataFrame
        One row per group and fold: ``group``, ``fold``, ``n_train_blocks``,
        ``n_test_blocks``, ``n_test``, ``n_correct``, ``accuracy``, ``log_likelihood``
        (held-out), ``note``.
    bootstrap : pandas.DataFrame
        Replicate estimates: ``group``, ``replicate``, ``parameter``, ``estimate``,
        ``converged`` (empty without bootstrap).
    warnings : tuple of str
        Every warning issued.
    scale : {"trial", "agent"}
        ``trial``: the maximum-likelihood fit of one decision per trial
        (:func:`fit_pickup`, :func:`fit_pass`); ``agent``: the parameters of the continuous
        decision process (:func:`papa_analysis.fit.agent_scale.fit_agent_scale`).
    """

    decision: str
    by: str
    delta: str | None
    estimates: pd.DataFrame
    summary: pd.DataFrame
    predictions: pd.DataFrame
    cv: pd.DataFrame
    bootstrap: pd.DataFrame
    warnings: tuple[str, ...]
    scale: str = "trial"

    def table(self) -> pd.DataFrame:
        """Estimates joined with their group's summary (what ``papa fit --out`` writes).

        Returns
        -------
        pandas.DataFrame
            ``group``, ``decision``, ``by``, ``delta``, ``scale``, the other columns of
            :attr:`estimates`, then the summary's. A skipped group has one row with missing
            estimates and its ``note``.
        """
        out = self.summary.merge(self.estimates, on="group", how="left")
        out = out[list(ESTIMATE_COLUMNS) + [c for c in SUMMARY_COLUMNS if c != "group"]]
        out.insert(1, "decision", self.decision)
        out.insert(2, "by", self.by)
        out.insert(3, "delta", self.delta or "")
        out.insert(4, "scale", self.scale)
        return out


def fit_pickup(
    data: Any,
    *,
    by: By = "pooled",
    delta: str = "height",
    bootstrap: int = 0,
    resample: str = "block",
    ci_level: float = 0.95,
    cv_folds: int = 5,
    n_starts: int = 6,
    reference_actor: str | None = None,
    conditions: Sequence[str] | None = None,
    params: DecisionParams | None = None,
    random_state: RandomState = 0,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> FitResult:
    """Estimate sigma and delta of the pick-up drive (6) on the trial level.

    One decision per trial: the state integrates one model update from the hands at the
    disc's appearance. These are not the parameters of an agent that re-decides at every
    update; for those see :func:`papa_analysis.fit.agent_scale.fit_agent_scale`
    (``docs/fitting.md``).

    Parameters
    ----------
    data : papa_analysis.io.Dataset or pandas.DataFrame
        A dataset, or a table from :func:`papa_analysis.decisions.datasets.pickup_decisions`.
    by : {"pooled", "pair", "participant"}
        One fit for all data, one per session, or one per participant (on the trials the
        participant took part in; the state and choice are side A's, the likelihood is the
        same from either side).
    delta : {"height", "exponent", "per-actor"}
        ``delta = (h / h_ref) ** gamma`` with gamma fixed at
        ``params.pickup_height_exponent`` (1 by default: ``h / h_ref``, only sigma free, as
        the paper); the same with gamma free; or one delta per actor, ``reference_actor``'s
        fixed at its height scaling.
    bootstrap : int
        Bootstrap replicates for percentile intervals (0: Wald intervals).
    resample : {"block", "session"}
        Bootstrap unit.
    ci_level : float
        Coverage of the intervals.
    cv_folds : int
        Folds of held-out-block cross-validation (capped at the number of blocks; 0 or 1:
        none).
    n_starts : int
        Optimiser runs: one from a neutral default, the others from the best of 64
        Latin-hypercube candidates.
    reference_actor : str, optional
        Per-actor mode: the actor whose delta is fixed (default: the participant itself
        with ``by="participant"``, else the first actor in sorted order).
    conditions : sequence of str, optional
        With a dataset: the conditions fitted (default all).
    params : DecisionParams, optional
        Euler steps and step size (100 and 0.01), the reference height ``h_ref`` and the
        fixed height exponent gamma.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        Seeds the starting points, the folds and the bootstrap (one stream per group,
        :func:`papa_analysis.parallel.spawn_seeds`).
    jobs, executor : optional
        Workers for the bootstrap (:func:`papa_analysis.parallel.parallel_map`).
    progress : bool, default False
        Show progress bars over groups and bootstrap replicates.

    Returns
    -------
    FitResult
        Estimates with intervals, fit summary, per-trial predictions, CV folds, replicates.

    Raises
    ------
    InputError
        For an invalid option or table.
    NotIdentifiableError
        If the (pooled) data, or every group, cannot determine the drive: e.g. one actor
        picked up every disc.

    Warns
    -----
    FitWarning
        When a parameter is at a bound or not identifiable, a fit did not converge, or a
        group was skipped.

    References
    ----------
    The paper's section 3.1 (equation 6, sigma = 2.8).

    Examples
    --------
    >>> from papa_analysis.fit.recovery import synthetic_decisions
    >>> table = synthetic_decisions("pickup", {"sigma": 2.8, "kappa": 8.0}, n_sessions=2)
    >>> result = fit_pickup(table, cv_folds=0)
    >>> result.estimates[["parameter", "estimate"]].round(1).values.tolist()
    [['sigma', 2.9], ['kappa', 6.7]]
    """
    if delta not in DELTA_MODES:
        raise InputError(f"delta: expected one of {list(DELTA_MODES)}, got {delta!r}")
    return _fit(
        _options(PICKUP.name, delta, reference_actor, locals()), data, conditions, random_state
    )


def fit_pass(
    data: Any,
    *,
    by: By = "pooled",
    bootstrap: int = 0,
    resample: str = "block",
    ci_level: float = 0.95,
    cv_folds: int = 5,
    n_starts: int = 6,
    conditions: Sequence[str] | None = None,
    params: DecisionParams | None = None,
    random_state: RandomState = 0,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> FitResult:
    """Estimate sigma_s and delta_s of the pass drive (4) on the trial level.

    One decision per trial, as :func:`fit_pickup`; the agent's own scale is
    :func:`papa_analysis.fit.agent_scale.fit_agent_scale`.

    Parameters
    ----------
    data : papa_analysis.io.Dataset or pandas.DataFrame
        A dataset, or a table from :func:`papa_analysis.decisions.datasets.pass_decisions`.
    by : {"pooled", "pair", "participant"}
        One fit for all data, per session, or per participant (the decisions the
        participant made as the holder).
    bootstrap, resample, ci_level, cv_folds, n_starts, conditions, params, random_state
        As :func:`fit_pickup`.
    jobs, executor, progress
        As :func:`fit_pickup`.

    Returns
    -------
    FitResult
        As :func:`fit_pickup`, with parameters ``sigma_s``, ``delta_s``, ``kappa``.

    Raises
    ------
    InputError
        For an invalid option or table.
    NotIdentifiableError
        If the (pooled) data, or every group, hold no pass at all (or only passes).

    Warns
    -----
    FitWarning
        As :func:`fit_pickup`.

    References
    ----------
    Lamb, M., et al. (2017). To pass or not to pass. Frontiers in Psychology 8, 1061
    (equation 4).

    Examples
    --------
    >>> from papa_analysis.fit.recovery import synthetic_decisions
    >>> truth = {"sigma_s": 1.45, "delta_s": 4.0, "kappa": 8.0}
    >>> result = fit_pass(synthetic_decisions("pass", truth, n_sessions=2), cv_folds=0)
    >>> result.estimates[["parameter", "estimate"]].round(2).values.tolist()
    [['sigma_s', 1.45], ['delta_s', 3.93], ['kappa', 6.99]]
    """
    return _fit(_options(PASS.name, None, None, locals()), data, conditions, random_state)


#: The maximum-likelihood fit of each decision, by name.
FITS: dict[str, Callable[..., FitResult]] = {PICKUP.name: fit_pickup, PASS.name: fit_pass}


def _groups(table: pd.DataFrame, decision: str, by: str) -> list[tuple[str, pd.DataFrame]]:
    if by == "pooled":
        return [("all", table)]
    if by == "pair":
        sessions = table["session_id"].astype(str)
        return [(s, table[sessions == s]) for s in sorted(sessions.unique())]
    actor = decision_kind(decision).actor
    if actor is not None:  # the participant's own decisions
        deciders = table[actor].astype(str)
        return [(p, table[deciders == p]) for p in sorted(deciders.unique())]
    # one state for the pair: a participant's fit takes every trial it stood in
    a, b = table["actor_A"].astype(str), table["actor_B"].astype(str)
    return [(p, table[(a == p) | (b == p)]) for p in sorted(set(a) | set(b))]


#: The options fit_pickup and fit_pass share, passed to _Options by name.
_SHARED_OPTIONS = (
    "by",
    "bootstrap",
    "resample",
    "ci_level",
    "cv_folds",
    "n_starts",
    "jobs",
    "executor",
    "progress",
)


def _options(
    decision: str, delta: str | None, reference_actor: str | None, given: dict[str, Any]
) -> _Options:
    """The :class:`_Options` of one fit from its function's arguments (``locals()``)."""
    params = given["params"]
    return _Options(
        decision=decision,
        delta=delta,
        reference_actor=reference_actor,
        params=DecisionParams() if params is None else params,
        **{name: given[name] for name in _SHARED_OPTIONS},
    )


@dataclass(frozen=True)
class _Options:
    """Every option of one fit but its random state, checked once when built."""

    decision: str
    by: str
    delta: str | None
    bootstrap: int
    resample: str
    ci_level: float
    cv_folds: int
    n_starts: int
    reference_actor: str | None
    params: DecisionParams
    jobs: int | None
    executor: Any
    progress: bool

    def __post_init__(self) -> None:
        if self.by not in BY_OPTIONS:
            raise InputError(f"by: expected one of {list(BY_OPTIONS)}, got {self.by!r}")
        if self.resample not in RESAMPLE_OPTIONS:
            raise InputError(
                f"resample: expected one of {list(RESAMPLE_OPTIONS)}, got {self.resample!r}"
            )
        # frozen: the checked, normalised values replace the given ones
        set_ = object.__setattr__
        set_(self, "ci_level", check_fraction(self.ci_level, "ci_level"))
        set_(self, "bootstrap", check_integer(self.bootstrap, "bootstrap", minimum=0))
        set_(self, "cv_folds", check_integer(self.cv_folds, "cv_folds", minimum=0))
        set_(self, "n_starts", check_integer(self.n_starts, "n_starts", minimum=1))


def _fit(
    options: _Options, data: Any, conditions: Sequence[str] | None, random_state: RandomState
) -> FitResult:
    decision, by = options.decision, options.by
    table = (
        data
        if isinstance(data, pd.DataFrame)
        else decision_table(data, decision, conditions=conditions)
    )
    if not isinstance(table, pd.DataFrame) or table.empty:
        raise InputError(f"data: expected a non-empty {decision} decision table or a dataset")
    groups = _groups(table, decision, by)
    seeds = spawn_seeds(random_state, len(groups))
    parts: list[_GroupFit] = []
    failures: list[str] = []
    bar = tqdm(
        groups,
        desc=f"fitting {decision}",
        disable=not options.progress or len(groups) < 2,
        leave=False,
    )
    for (name, sub), seed in zip(bar, seeds, strict=True):
        try:
            parts.append(_fit_group(name, sub, seed, options))
        except NotIdentifiableError as exc:
            if by == "pooled":
                raise
            failures.append(str(exc))
            parts.append(_skipped(name, sub, decision, str(exc)))
    if len(failures) == len(groups):
        raise NotIdentifiableError(
            f"no group of the {by} {decision} fit could be fitted: " + " | ".join(failures[:5])
        )
    messages = [m for part in parts for m in part.messages]
    for message in messages:
        warnings.warn(message, FitWarning, stacklevel=3)
    return FitResult(
        decision=decision,
        by=by,
        delta=options.delta,
        estimates=pd.concat([p.estimates for p in parts], ignore_index=True),
        summary=pd.DataFrame([p.summary for p in parts], columns=list(SUMMARY_COLUMNS)),
        predictions=pd.concat([p.predictions for p in parts], ignore_index=True),
        cv=pd.concat([p.cv for p in parts], ignore_index=True),
        bootstrap=pd.concat([p.bootstrap for p in parts], ignore_index=True),
        warnings=tuple(messages),
    )


@dataclass(frozen=True)
class _GroupFit:
    estimates: pd.DataFrame
    summary: dict[str, Any]
    predictions: pd.DataFrame
    cv: pd.DataFrame
    bootstrap: pd.DataFrame
    messages: list[str]


def _fit_group(
    name: str, sub: pd.DataFrame, seed: np.random.SeedSequence, options: _Options
) -> _GroupFit:
    design = decision_design(sub, options.decision, options.params)
    single = check_identifiable(design, name)
    reference = options.reference_actor
    if reference is None and options.by == "participant" and options.delta == "per-actor":
        reference = name
    model = parameterisation(design, options.delta, reference_actor=reference)
    start_seed, cv_seed, boot_seed = seed.spawn(3)
    rng = np.random.default_rng(start_seed)
    best = maximise(
        model,
        design,
        starting_points(model, design, options.n_starts, rng, options.params),
        options.params,
    )
    unc = wald(best.theta, model, design, options.params)
    estimates = _estimate_table(
        name, model, design, best.theta, unc.se, unc.at_bound, unc.identifiable, options.ci_level
    )
    boot = pd.DataFrame(columns=["group", "replicate", "parameter", "estimate", "converged"])
    if options.bootstrap:
        boot = bootstrap_estimates(
            design,
            model,
            best.theta,
            n_boot=options.bootstrap,
            unit=options.resample,
            params=options.params,
            random_state=boot_seed,
            jobs=options.jobs,
            executor=options.executor,
            progress=options.progress,
        )
        boot.insert(0, "group", name)
        intervals = percentile_intervals(boot, options.ci_level).set_index("parameter")
        free = estimates["parameter"].isin(intervals.index)
        for col in ("ci_low", "ci_high", "se"):
            estimates.loc[free, col] = (
                estimates.loc[free, "parameter"].map(intervals[col]).to_numpy()
            )
        estimates.loc[free, "ci_method"] = f"bootstrap-{options.resample}"
    predictions, accuracy, n_known = _predictions(name, sub, design, model, best.theta, options)
    cv = _cross_validate(name, design, model, best.theta, options, np.random.default_rng(cv_seed))
    cv_n = int(cv["n_test"].sum()) if len(cv) else 0
    cv_k = float(cv["n_correct"].sum()) if len(cv) else math.nan
    summary = {
        "group": name,
        "n_decisions": n_known,
        "n_blocks": int(design.unit_block.max()) + 1,
        "n_sessions": int(design.unit_session.max()) + 1,
        "log_likelihood": best.log_likelihood,
        "n_parameters": model.n_params,
        "aic": 2 * model.n_params - 2 * best.log_likelihood,
        "accuracy": accuracy,
        "cv_accuracy": cv_k / cv_n if cv_n else math.nan,
        "cv_decisions": cv_n,
        "converged": best.converged,
        "note": "",
    }
    messages = _diagnose(name, options.decision, estimates, best.converged, single)
    return _GroupFit(estimates, summary, predictions, cv, boot, messages)


def _estimate_table(
    name: str,
    model: Parameterisation,
    design: Design,
    theta: np.ndarray,
    se_theta: np.ndarray,
    at_bound: np.ndarray,
    identifiable: np.ndarray,
    level: float,
) -> pd.DataFrame:
    z = float(norm.ppf((1 + level) / 2))
    log = np.asarray(model.log_scale)
    value = model.natural(theta)
    low, high = model.natural(theta - z * se_theta), model.natural(theta + z * se_theta)
    bounds = np.array(model.bounds)
    table = pd.DataFrame(
        {
            "group": name,
            "parameter": list(model.names),
            "estimate": value,
            "se": np.where(log, value * se_theta, se_theta),
            "ci_low": low,
            "ci_high": high,
            "ci_method": "wald",
            "lower_bound": model.natural(bounds[:, 0]),
            "upper_bound": model.natural(bounds[:, 1]),
            "at_bound": at_bound,
            "identifiable": identifiable,
            "fixed": False,
        }
    )
    if model.reference >= 0:
        ref = pd.DataFrame(
            [
                {
                    "group": name,
                    "parameter": f"delta[{design.actors[model.reference]}]",
                    "estimate": model.reference_delta,
                    "se": math.nan,
                    "ci_low": math.nan,
                    "ci_high": math.nan,
                    "ci_method": "fixed",
                    "lower_bound": math.nan,
                    "upper_bound": math.nan,
                    "at_bound": False,
                    "identifiable": True,
                    "fixed": True,
                }
            ]
        )
        table = pd.concat([table.iloc[:1], ref, table.iloc[1:]], ignore_index=True)
    return table[list(ESTIMATE_COLUMNS)]


def _predictions(
    name: str,
    sub: pd.DataFrame,
    design: Design,
    model: Parameterisation,
    theta: np.ndarray,
    options: _Options,
) -> tuple[pd.DataFrame, float, int]:
    _, _, x = log_likelihood_and_gradient(theta, model, design, options.params)
    alpha = model.alpha(theta, design)
    kappa = math.exp(theta[-1])
    known = design.scored
    act = x > 0
    kind = decision_kind(options.decision)
    observed = kind.labels(design.y == 1.0, np.isfinite(design.y))
    predicted = kind.labels(act, np.isfinite(alpha))
    correct = pd.Series((act == (design.y == 1.0)), dtype="boolean").where(known, pd.NA)
    out = design.keys.copy()
    out.insert(0, "group", name)
    out["observed"] = observed.array
    out["alpha"] = alpha
    out["x"] = x
    out["p_act"] = choice_probability(kappa * x)
    out["predicted"] = predicted.array
    out["correct"] = correct.array
    n_known = int(known.sum())
    accuracy = float(correct[known].astype(bool).mean()) if n_known else math.nan
    return out, accuracy, n_known


def _cross_validate(
    name: str,
    design: Design,
    model: Parameterisation,
    theta: np.ndarray,
    options: _Options,
    rng: np.random.Generator,
) -> pd.DataFrame:
    columns = [
        "group",
        "fold",
        "n_train_blocks",
        "n_test_blocks",
        "n_test",
        "n_correct",
        "accuracy",
        "log_likelihood",
        "note",
    ]
    n_units = int(design.unit_block.max()) + 1
    k = min(options.cv_folds, n_units)
    if k < 2:
        return pd.DataFrame(columns=columns)
    fold_of = np.empty(n_units, dtype=np.int64)
    fold_of[rng.permutation(n_units)] = np.arange(n_units) % k
    row_fold = fold_of[design.unit_block]
    rows = []
    for fold in range(k):
        train = design.take(np.flatnonzero(row_fold != fold))
        test = design.take(np.flatnonzero(row_fold == fold))
        n_train_blocks = int(np.unique(train.unit_block).size)
        n_test_blocks = int(np.unique(test.unit_block).size)
        try:
            check_identifiable(train, f"{name} without fold {fold}")
        except NotIdentifiableError as exc:
            rows.append(
                (name, fold, n_train_blocks, n_test_blocks, 0, 0, math.nan, math.nan, str(exc))
            )
            continue
        starts = np.vstack([theta, starting_points(model, train, 1, rng, options.params)])
        fitted = maximise(model, train, starts, options.params).theta
        alpha = model.alpha(fitted, test)
        x = integrate_sequences(
            alpha, test.start, n_steps=options.params.n_steps, step=options.params.step
        )
        known = test.scored
        y = test.y[known]
        z = math.exp(fitted[-1]) * x[known]
        ll = float(np.sum(-np.logaddexp(0.0, np.where(y == 1.0, -z, z))))
        n_correct = int(((x[known] > 0) == (y == 1.0)).sum())
        n_test = int(known.sum())
        rows.append(
            (
                name,
                fold,
                n_train_blocks,
                n_test_blocks,
                n_test,
                n_correct,
                n_correct / n_test if n_test else math.nan,
                ll,
                "",
            )
        )
    return pd.DataFrame(rows, columns=columns)


def _diagnose(
    name: str, decision: str, estimates: pd.DataFrame, converged: bool, single: list[str]
) -> list[str]:
    messages = []
    free = estimates[~estimates["fixed"]]
    for row in free.itertuples(index=False):
        if row.at_bound:
            messages.append(
                f"{decision} fit, group {name!r}: {row.parameter} = {row.estimate:.4g} sits on a "
                "bound "
                f"of its search range [{row.lower_bound:.4g}, {row.upper_bound:.4g}]; the data do "
                "not pin it down (its interval is not reported)"
            )
        elif not row.identifiable:
            messages.append(
                f"{decision} fit, group {name!r}: {row.parameter} is not identifiable from these "
                f"data (the likelihood is nearly flat in it: 95 % interval "
                f"[{row.ci_low:.4g}, {row.ci_high:.4g}])"
            )
    if not converged:
        messages.append(f"{decision} fit, group {name!r}: the optimiser did not report convergence")
    if single:
        shown = ", ".join(single[:5]) + (" ..." if len(single) > 5 else "")
        messages.append(
            f"{decision} fit, group {name!r}: in session(s) {shown} one actor picked up every "
            "disc; they inform the fit only through the hysteresis"
        )
    return messages


def _skipped(name: str, sub: pd.DataFrame, decision: str, note: str) -> _GroupFit:
    summary = dict.fromkeys(SUMMARY_COLUMNS, math.nan)
    summary.update(
        group=name,
        n_decisions=0,
        n_blocks=sub[["session_id", "block"]].drop_duplicates().shape[0],
        n_sessions=sub["session_id"].nunique(),
        n_parameters=0,
        converged=False,
        note=note,
    )
    estimates = pd.DataFrame(columns=list(ESTIMATE_COLUMNS))
    return _GroupFit(
        estimates=estimates,
        summary=summary,
        predictions=pd.DataFrame(),
        cv=pd.DataFrame(),
        bootstrap=pd.DataFrame(),
        messages=[f"{decision} fit, group {name!r} skipped: {note}"],
    )
