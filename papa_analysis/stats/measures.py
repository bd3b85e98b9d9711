"""The study's group comparisons: division of labour, pass percentages, EMD, questionnaire.

Each measure is computed at its unit of analysis (a pair, an actor, a trajectory unit),
aggregated to that unit explicitly, and only then tested. Only experimental blocks count
(``blocks.phase == "experimental"``); practice blocks are left out. Units whose measure is
undefined (e.g. an actor who never picked a disc up), empty conditions and unequal group
sizes are listed in the result's ``notes``, never dropped silently.
"""

from __future__ import annotations

from collections.abc import Hashable, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd

from papa_analysis.coverage import no_block, pair_blocks, sessions_without_phase, warn_left_out
from papa_analysis.errors import InputError, PapaError
from papa_analysis.inputs import require_columns, require_frame
from papa_analysis.schema import STUDY_CONDITIONS, STUDY_PHASES
from papa_analysis.stats.anova import anova, tukey
from papa_analysis.stats.bayes import bayes_anova
from papa_analysis.stats.describe import describe_groups

#: Answer scale of the study's exit questionnaire (Table 2), in the paper's column order.
STUDY_ANSWERS: tuple[str, ...] = ("Yes", "Maybe", "No")

_TESTS = {"anova": anova, "tukey": tukey, "bayes": bayes_anova}
_TEST_NAMES = {"anova": "ANOVA", "tukey": "Tukey HSD", "bayes": "Bayesian ANOVA"}


@dataclass(frozen=True)
class GroupComparison:
    """A measure at its unit of analysis and its comparison across groups.

    Attributes
    ----------
    measure : str
        Name of the measure.
    unit : str
        Unit of analysis (one row of ``values`` each): "pair", "actor", ...
    dv : str
        Column of ``values`` holding the measure.
    between : str
        Column of ``values`` holding the group.
    values : pandas.DataFrame
        One row per unit, including units whose measure is undefined (NaN, excluded from
        the tests and listed in ``notes``).
    groups : pandas.DataFrame
        :func:`~papa_analysis.stats.describe_groups` of the tested units; every expected
        group is listed, an empty one with n = 0.
    anova, tukey, bayes : pandas.DataFrame or None
        Outputs of :func:`~papa_analysis.stats.anova`, :func:`~papa_analysis.stats.tukey`,
        :func:`~papa_analysis.stats.bayes_anova`; None when not requested or not
        computable (the reason is in ``notes``).
    subgroups : pandas.DataFrame or None
        Descriptives by group and a second factor (e.g. condition x kind), when defined.
    notes : tuple of str
        Everything a reader must know: excluded units, empty groups, unequal sizes, tests
        that could not run and why.

    Examples
    --------
    >>> v = pd.DataFrame({"cond": list("aabb"), "y": [1.0, 2.0, 4.0, 6.0]})
    >>> res = compare_groups(v, "y", "cond", unit="pair", measure="demo", tests=["anova"])
    >>> res.unit, round(float(res.anova["F"].iloc[0]), 2), res.tukey is None
    ('pair', 9.8, True)
    """

    measure: str
    unit: str
    dv: str
    between: str
    values: pd.DataFrame
    groups: pd.DataFrame
    anova: pd.DataFrame | None
    tukey: pd.DataFrame | None
    bayes: pd.DataFrame | None
    subgroups: pd.DataFrame | None
    notes: tuple[str, ...]


def compare_groups(
    values: pd.DataFrame,
    dv: str,
    between: str,
    *,
    unit: str,
    measure: str,
    unit_columns: Sequence[str] = (),
    levels: Sequence[Hashable] | None = None,
    tests: Sequence[str] = ("anova", "tukey", "bayes"),
    subgroups_by: str | None = None,
    r: float | str = 0.5,
) -> GroupComparison:
    """Test a per-unit measure across groups, reporting what was excluded and why.

    Parameters
    ----------
    values : pandas.DataFrame
        One row per unit of analysis; ``dv`` may be NaN where the measure is undefined.
    dv : str
        Numeric column with the measure.
    between : str
        Group column.
    unit : str
        Name of the unit of analysis, for the notes ("pair", "actor").
    measure : str
        Name of the measure.
    unit_columns : sequence of str, optional
        Columns identifying a unit, used to name excluded units in the notes.
    levels : sequence, optional
        Expected groups in test order (e.g. the three conditions); a missing one is
        reported. Default: the groups present, in category / first-appearance order.
    tests : sequence of {"anova", "tukey", "bayes"}
        Tests to run.
    subgroups_by : str, optional
        A second factor to describe within each group (``subgroups``).
    r : float or str, default 0.5
        Prior scale of the Bayesian ANOVA.

    Returns
    -------
    GroupComparison
        The values, the descriptives, the requested tests and the notes.

    Raises
    ------
    InputError
        If a column is missing, ``dv`` is not numeric, a test name is unknown, or a group
        label is not among ``levels``. A test that cannot run on the data (fewer than two
        non-empty groups, constant groups, ...) does not raise: it is None with the
        reason in ``notes``.

    Examples
    --------
    >>> v = pd.DataFrame({"cond": ["a", "a", "b", "b", "b"], "y": [1.0, 2.0, 2.0, 4.0, np.nan]})
    >>> import warnings
    >>> with warnings.catch_warnings():
    ...     warnings.simplefilter("ignore")
    ...     res = compare_groups(v, "y", "cond", unit="pair", measure="demo", tests=["anova"])
    >>> res.notes[0]
    'demo: 1 pair(s) left out (no value (NaN)): 4'
    """
    values = require_frame(values, "values")
    require_columns(values, "values", [dv, between, *unit_columns])
    unknown = sorted(set(tests) - set(_TESTS))
    if unknown:
        raise InputError(f"tests: unknown test(s) {unknown}; expected some of {sorted(_TESTS)}")
    if not pd.api.types.is_numeric_dtype(values[dv]):
        raise InputError(f"values: column {dv!r} must be numeric, got dtype {values[dv].dtype}")
    values = values.assign(**{between: _grouped(values[between], between, levels)})
    undefined = values[dv].isna().to_numpy() | values[between].isna().to_numpy()
    notes = _excluded_note(values, undefined, unit, measure, unit_columns)
    kept = values.loc[~undefined]
    groups = describe_groups(kept, dv, between)
    notes += _group_notes(groups, between, unit)
    results: dict[str, pd.DataFrame | None] = dict.fromkeys(_TESTS)
    for name in tests:
        try:
            kwargs = {"r": r} if name == "bayes" else {}
            results[name] = _TESTS[name](kept, dv, between, **kwargs)
        except PapaError as exc:
            notes.append(f"{_TEST_NAMES[name]} not computed: {exc}")
    subgroups = None
    if subgroups_by is not None:
        require_columns(values, "values", [subgroups_by])
        subgroups = describe_groups(kept, dv, [between, subgroups_by])
    return GroupComparison(
        measure=measure,
        unit=unit,
        dv=dv,
        between=between,
        values=values,
        groups=groups,
        anova=results["anova"],
        tukey=results["tukey"],
        bayes=results["bayes"],
        subgroups=subgroups,
        notes=tuple(notes),
    )


def _grouped(labels: pd.Series, between: str, levels: Sequence[Hashable] | None) -> pd.Categorical:
    """The group labels as a categorical over ``levels`` (default: the groups present)."""
    if levels is None:
        levels = (
            list(labels.cat.categories)
            if isinstance(labels.dtype, pd.CategoricalDtype)
            else list(pd.unique(labels.dropna()))
        )
    outside = sorted({str(x) for x in labels.dropna()} - {str(x) for x in levels})
    if outside:
        raise InputError(
            f"values: column {between!r} has group(s) {outside} outside the expected "
            f"{list(map(str, levels))}"
        )
    return pd.Categorical(labels, categories=list(levels))


def _excluded_note(
    values: pd.DataFrame,
    undefined: np.ndarray,
    unit: str,
    measure: str,
    unit_columns: Sequence[str],
) -> list[str]:
    """The note (and warning) naming the units left out: their measure or group is missing."""
    if not undefined.any():
        return []
    who = (
        values.loc[undefined, list(unit_columns)].astype(str).agg("/".join, axis=1).tolist()
        if unit_columns
        else values.index[undefined].tolist()
    )
    message = warn_left_out(measure, unit, who, "no value (NaN)", stacklevel=4)
    return [] if message is None else [message]


def _group_notes(groups: pd.DataFrame, between: str, unit: str) -> list[str]:
    """Notes on empty groups, unequal sizes and single-unit groups."""
    notes = []
    empty = groups.loc[groups["n"] == 0, between].astype(str).tolist()
    if empty:
        notes.append(f"no {unit} in group(s) {empty}: they are left out of the tests")
    present = groups.loc[groups["n"] > 0]
    if present["n"].nunique() > 1:
        sizes = ", ".join(f"{g} {n}" for g, n in zip(present[between], present["n"], strict=True))
        notes.append(f"unequal group sizes ({unit}s per group: {sizes})")
    singles = present.loc[present["n"] == 1, between].astype(str).tolist()
    if singles:
        notes.append(f"group(s) {singles} have a single {unit}: their SD is undefined")
    return notes


def _study_conditions_only(values: pd.DataFrame, measure: str) -> tuple[pd.DataFrame, list[str]]:
    """The rows of the study's conditions, and the note (and warning) on the other labels'
    sessions, which a comparison of the study's conditions leaves out."""
    other = (~values["condition"].isin(STUDY_CONDITIONS) & values["condition"].notna()).to_numpy()
    labels = sorted(set(values.loc[other, "condition"].astype(str)))
    message = warn_left_out(
        measure,
        "session",
        sorted(set(values.loc[other, "session_id"].astype(str))),
        f"condition {', '.join(map(repr, labels))} is not one of the study's "
        f"{', '.join(STUDY_CONDITIONS)}",
        stacklevel=4,
    )
    return values.loc[~other].reset_index(drop=True), [] if message is None else [message]


def _experimental_pickups(
    trials: pd.DataFrame, blocks: pd.DataFrame, analysis: str, extra: Sequence[str] = ()
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Experimental trials of two-actor sessions with the actor who first picked the disc
    up, and their blocks (one-person sessions are left out, saying so)."""
    trials = require_frame(trials, "trials")
    blocks = require_frame(blocks, "blocks")
    keys = ["session_id", "block"]
    require_columns(blocks, "blocks", [*keys, "phase", "actor_A", "actor_B"])
    require_columns(trials, "trials", [*keys, "trial"])
    if "pickup_side" not in trials.columns:
        raise InputError(
            "trials: no 'pickup_side' column; derive the trial events from the frames first "
            "(papa_analysis.events)"
        )
    require_columns(trials, "trials", list(extra))
    known = pd.MultiIndex.from_frame(blocks[keys])
    orphan = ~pd.MultiIndex.from_frame(trials[keys]).isin(known)
    if orphan.any():
        bad = trials.loc[orphan, keys].drop_duplicates().head(5).to_dict("records")
        raise InputError(f"trials: (session_id, block) not in blocks: {bad}")
    exp = blocks.loc[blocks["phase"] == "experimental", [*keys, "actor_A", "actor_B"]]
    exp = pair_blocks(exp, analysis)
    t = trials.merge(exp, on=keys, how="inner")
    side = t["pickup_side"]
    bad_side = side.notna() & ~side.isin(["A", "B"])
    if bad_side.any():
        raise InputError(
            f"trials: 'pickup_side' must be 'A', 'B' or missing; got "
            f"{sorted(map(str, side[bad_side].unique()))}"
        )
    t["pickup_actor"] = t["actor_A"].where(side == "A", t["actor_B"].where(side == "B"))
    return t, exp


def _session_actors(exp: pd.DataFrame) -> pd.DataFrame:
    """Each session's two actors: actor_1 on side A, actor_2 on side B of its first block."""
    first = exp.sort_values(["session_id", "block"]).groupby("session_id", sort=False).first()
    every = pd.concat(
        [
            exp[["session_id", "actor_A"]].set_axis(["session_id", "p"], axis=1),
            exp[["session_id", "actor_B"]].set_axis(["session_id", "p"], axis=1),
        ]
    )
    counts = every.drop_duplicates().groupby("session_id")["p"].nunique()
    bad = counts[counts != 2]
    if len(bad):
        raise InputError(
            "blocks: a session must have exactly two actors over its experimental blocks; "
            f"actors per session: {bad.to_dict()}"
        )
    return (
        first[["actor_A", "actor_B"]]
        .rename(columns={"actor_A": "actor_1", "actor_B": "actor_2"})
        .reset_index()
    )


def _with_condition(df: pd.DataFrame, sessions: pd.DataFrame) -> pd.DataFrame:
    sessions = require_frame(sessions, "sessions")
    require_columns(sessions, "sessions", ["session_id", "condition"])
    unknown = sorted(set(df["session_id"]) - set(sessions["session_id"]))
    if unknown:
        raise InputError(f"blocks: session(s) {unknown[:5]} not in the sessions table")
    return df.merge(sessions[["session_id", "condition"]], on="session_id", how="left")


def _sessions_without_blocks(
    sessions: pd.DataFrame, blocks: pd.DataFrame, measure: str
) -> list[str]:
    """The note (and warning) naming the sessions that have no experimental block."""
    missing = sessions_without_phase(blocks, STUDY_PHASES, among=sessions["session_id"])
    message = warn_left_out(measure, "session", missing, no_block(STUDY_PHASES), stacklevel=4)
    return [] if message is None else [message]


def _add_notes(res: GroupComparison, notes: Sequence[str]) -> GroupComparison:
    return replace(res, notes=(*notes, *res.notes))


def division_of_labour(
    trials: pd.DataFrame, blocks: pd.DataFrame, sessions: pd.DataFrame, *, r: float | str = 0.5
) -> GroupComparison:
    """Division of labour per pair: |share of pick-ups initiated by one actor - the other's|.

    Unit of analysis: the pair (a session). For each session, over its experimental
    blocks, every trial with a recorded first pick-up is attributed to the actor standing
    on ``pickup_side`` in that block (sides switch between blocks, so sides are mapped to
    actors through ``blocks``); each actor's share is its count over the session's
    pick-ups, in percent, and the measure is the absolute difference of the two shares
    (percentage points; 0 = equal division, 100 = one actor did every pick-up). Trials
    without a pick-up are left out of the shares (counted in ``n_trials`` only). The pairs
    are compared across the three conditions with a one-way ANOVA and the JZS Bayesian
    ANOVA (the paper's Table 1 layout).

    Parameters
    ----------
    trials : pandas.DataFrame
        The trials table with ``pickup_side`` (logged or derived by
        :mod:`papa_analysis.events`).
    blocks : pandas.DataFrame
        The blocks table (``phase``, ``actor_A``, ``actor_B``).
    sessions : pandas.DataFrame
        The sessions table (``condition``).
    r : float or str, default 0.5
        Prior scale of the Bayesian ANOVA.

    Returns
    -------
    GroupComparison
        ``values``: one row per pair with ``session_id``, ``actor_1`` (side A in the
        session's first experimental block), ``actor_2``, ``n_trials`` (experimental
        trials), ``n_pickups`` (trials with a pick-up), ``pct_1``, ``pct_2`` (each actor's
        share of the pick-ups, %), ``division_of_labour`` (|pct_1 - pct_2|, percentage
        points; NaN without pick-ups), ``condition``. ``anova`` and ``bayes`` compare the
        conditions; ``tukey`` is None (the paper reports none for this measure).

    Raises
    ------
    InputError
        If a table or column is missing, ``pickup_side`` has values other than A/B, a
        trial's block is unknown, a session is missing from ``sessions``, or a session
        does not have exactly two actors.

    Examples
    --------
    >>> blocks = pd.DataFrame({"session_id": ["s1", "s1"], "block": [1, 2],
    ...     "phase": ["experimental"] * 2, "actor_A": ["h1", "h2"], "actor_B": ["h2", "h1"]})
    >>> trials = pd.DataFrame({"session_id": ["s1"] * 4, "block": [1, 1, 2, 2],
    ...     "trial": [1, 2, 1, 2], "pickup_side": ["A", "A", "B", None]})
    >>> sessions = pd.DataFrame({"session_id": ["s1"], "condition": ["HHI"]})
    >>> division_of_labour(trials, blocks, sessions).values[["pct_1", "division_of_labour"]]
       pct_1  division_of_labour
    0  100.0               100.0
    """
    t, exp = _experimental_pickups(trials, blocks, "division of labour")
    pairs = _session_actors(exp)
    counts = (
        t.groupby(["session_id", "pickup_actor"]).size().rename("n").reset_index()
        if len(t)
        else pd.DataFrame(columns=["session_id", "pickup_actor", "n"])
    )
    n_trials = t.groupby("session_id").size()
    n_pick = t.loc[t["pickup_actor"].notna()].groupby("session_id").size()
    pairs["n_trials"] = pairs["session_id"].map(n_trials).fillna(0).astype(int)
    pairs["n_pickups"] = pairs["session_id"].map(n_pick).fillna(0).astype(int)
    lookup = counts.set_index(["session_id", "pickup_actor"])["n"]
    for i in (1, 2):
        idx = pd.MultiIndex.from_arrays([pairs["session_id"], pairs[f"actor_{i}"]])
        own = lookup.reindex(idx).fillna(0).to_numpy(dtype=float)
        with np.errstate(invalid="ignore", divide="ignore"):
            pairs[f"pct_{i}"] = np.where(
                pairs["n_pickups"] > 0, 100.0 * own / pairs["n_pickups"], np.nan
            )
    pairs["division_of_labour"] = (pairs["pct_1"] - pairs["pct_2"]).abs()
    pairs, other = _study_conditions_only(_with_condition(pairs, sessions), "division of labour")
    res = compare_groups(
        pairs,
        "division_of_labour",
        "condition",
        unit="pair",
        measure="division of labour",
        unit_columns=["session_id"],
        levels=STUDY_CONDITIONS,
        tests=("anova", "bayes"),
        r=r,
    )
    return _add_notes(
        res, [*_sessions_without_blocks(sessions, blocks, "division of labour"), *other]
    )


def pass_percentages(
    trials: pd.DataFrame,
    blocks: pd.DataFrame,
    sessions: pd.DataFrame,
    participants: pd.DataFrame,
) -> GroupComparison:
    """Passes per pick-up of each actor, compared across conditions (the data of Figure 7).

    Unit of analysis: the actor within a session (a human, or one PAPA instance: the agent
    paired with one participant). Over the experimental blocks, an actor's pick-ups are
    the trials in which it first picked the disc up, its passes those of them with
    ``passed`` true; the measure is passes / pick-ups in percent. Trials with a pick-up but
    an unknown ``passed`` are left out of that actor's denominator and counted in
    ``n_unknown``. Groups are the conditions (in the paper 20 actors each: the HHI humans;
    humans and agents of HAI-deception; of HAI-informed), compared by one-way ANOVA and
    Tukey HSD; ``subgroups`` describes agents and humans within each condition.

    Parameters
    ----------
    trials : pandas.DataFrame
        Trials with ``pickup_side`` and ``passed``.
    blocks : pandas.DataFrame
        The blocks table.
    sessions : pandas.DataFrame
        The sessions table.
    participants : pandas.DataFrame
        The participants table (``kind``: human | agent).

    Returns
    -------
    GroupComparison
        ``values``: one row per actor and session with ``session_id``, ``participant_id``,
        ``kind``, ``n_pickups``, ``n_passes``, ``n_unknown``, ``pass_pct`` (100 x n_passes
        / (n_pickups - n_unknown); NaN without known pick-ups), ``condition``. ``anova``
        and ``tukey`` compare conditions; ``subgroups`` is condition x kind.

    Raises
    ------
    InputError
        As :func:`division_of_labour`; also if ``passed`` is missing or not boolean, or an
        actor is missing from ``participants``.

    Examples
    --------
    >>> blocks = pd.DataFrame({"session_id": ["s1"], "block": [1], "phase": ["experimental"],
    ...                        "actor_A": ["h1"], "actor_B": ["papa1"]})
    >>> trials = pd.DataFrame({"session_id": ["s1"] * 3, "block": [1] * 3,
    ...     "trial": [1, 2, 3], "pickup_side": ["A", "A", "B"], "passed": [True, False, False]})
    >>> sessions = pd.DataFrame({"session_id": ["s1"], "condition": ["HAI-informed"]})
    >>> participants = pd.DataFrame({"participant_id": ["h1", "papa1"],
    ...                              "kind": ["human", "agent"]})
    >>> res = pass_percentages(trials, blocks, sessions, participants)
    >>> res.values[["participant_id", "pass_pct"]]
      participant_id  pass_pct
    0             h1      50.0
    1          papa1       0.0
    """
    t, exp = _experimental_pickups(trials, blocks, "pass percentages", extra=["passed"])
    participants = require_frame(participants, "participants")
    require_columns(participants, "participants", ["participant_id", "kind"])
    try:
        passed = t["passed"].astype("boolean")
    except (TypeError, ValueError):
        raise InputError(
            "trials: column 'passed' must be boolean (true/false/missing); got values "
            f"{sorted(map(str, t['passed'].dropna().unique()))[:5]}"
        ) from None
    t = t.assign(passed=passed)
    pairs = _session_actors(exp)
    actors = pd.concat(
        [
            pairs[["session_id", "actor_1"]].set_axis(["session_id", "participant_id"], axis=1),
            pairs[["session_id", "actor_2"]].set_axis(["session_id", "participant_id"], axis=1),
        ]
    ).sort_values("session_id", kind="stable", ignore_index=True)
    picked = t.loc[t["pickup_actor"].notna()].rename(columns={"pickup_actor": "participant_id"})
    agg = picked.groupby(["session_id", "participant_id"]).agg(
        n_pickups=("trial", "size"),
        n_passes=("passed", lambda s: int(s.fillna(False).sum())),
        n_unknown=("passed", lambda s: int(s.isna().sum())),
    )
    out = actors.merge(agg.reset_index(), on=["session_id", "participant_id"], how="left")
    for c in ("n_pickups", "n_passes", "n_unknown"):
        out[c] = out[c].fillna(0).astype(int)
    known = out["n_pickups"] - out["n_unknown"]
    with np.errstate(invalid="ignore", divide="ignore"):
        out["pass_pct"] = np.where(known > 0, 100.0 * out["n_passes"] / known.clip(lower=1), np.nan)
    missing = sorted(set(out["participant_id"]) - set(participants["participant_id"]))
    if missing:
        raise InputError(f"blocks: actor(s) {missing[:5]} not in the participants table")
    out = out.merge(participants[["participant_id", "kind"]], on="participant_id", how="left")
    out = _with_condition(
        out[
            [
                "session_id",
                "participant_id",
                "kind",
                "n_pickups",
                "n_passes",
                "n_unknown",
                "pass_pct",
            ]
        ],
        sessions,
    )
    out, other = _study_conditions_only(out, "pass percentage")
    notes = [*_sessions_without_blocks(sessions, blocks, "pass percentage"), *other]
    unknown = int(out["n_unknown"].sum())
    if unknown:
        notes.append(
            f"{unknown} pick-up(s) with unknown 'passed' left out of their actor's denominator"
        )
    res = compare_groups(
        out,
        "pass_pct",
        "condition",
        unit="actor",
        measure="pass percentage",
        unit_columns=["session_id", "participant_id"],
        levels=STUDY_CONDITIONS,
        tests=("anova", "tukey"),
        subgroups_by="kind",
    )
    return _add_notes(res, notes)


#: Group columns :func:`emd_comparisons` looks for, in order, when none is named: a generic
#: ``group``, and those of :func:`papa_analysis.heatmaps.pairwise.mean_emd_per_unit`.
EMD_GROUP_COLUMNS: tuple[str, ...] = ("group", "condition", "agent_group")


def emd_comparisons(
    per_unit_emd: pd.DataFrame, *, group: str | None = None
) -> dict[str, GroupComparison]:
    """Compare mean earth mover's distances across groups, at pair or individual level.

    Unit of analysis: the ``unit`` column (a pair at pair level; a human or a PAPA
    instance at individual level). Rows are first averaged per unit (e.g. over blocks), so
    each unit counts once; then groups are compared with one-way ANOVA and Tukey HSD (in
    the paper: pair level across the three conditions, F(2, 27); individual level across
    HHI humans, HAI humans and PAPA instances, F(2, 57)).

    Parameters
    ----------
    per_unit_emd : pandas.DataFrame
        Tidy table with ``unit``, a group column, ``emd`` (NaN allowed: left out of the
        unit's mean; a unit with no value is excluded and noted) and optionally ``level``
        (e.g. "pair", "individual"), each level compared separately. Groups are in
        category order, else order of first appearance. The output of
        :func:`papa_analysis.heatmaps.pairwise.mean_emd_per_unit` fits as it is.
    group : str, optional
        The group column; default the first of :data:`EMD_GROUP_COLUMNS` present.

    Returns
    -------
    dict of str to GroupComparison
        One comparison per ``level`` (key "emd" when there is no ``level`` column), whose
        ``values`` has ``unit``, the group column, ``emd`` (mean over the unit's rows),
        ``n_values`` (rows averaged).

    Raises
    ------
    InputError
        If a column is missing (or no group column is found), ``emd`` is not numeric, or a
        unit appears in two groups of the same level.

    Examples
    --------
    >>> emd = pd.DataFrame({"unit": ["p1", "p1", "p2", "p3", "p4"],
    ...                     "group": ["HHI", "HHI", "HHI", "HAI", "HAI"],
    ...                     "emd": [300.0, 320.0, 290.0, 250.0, 240.0]})
    >>> emd_comparisons(emd)["emd"].values
      unit group    emd  n_values
    0   p1   HHI  310.0         2
    1   p2   HHI  290.0         1
    2   p3   HAI  250.0         1
    3   p4   HAI  240.0         1
    """
    df = require_frame(per_unit_emd, "per_unit_emd")
    if group is None:
        group = next((c for c in EMD_GROUP_COLUMNS if c in df.columns), None)
        if group is None:
            raise InputError(
                f"per_unit_emd: no group column (looked for {list(EMD_GROUP_COLUMNS)}); it has "
                f"{list(map(str, df.columns))}; name it with group="
            )
    require_columns(df, "per_unit_emd", ["unit", group, "emd"])
    if not pd.api.types.is_numeric_dtype(df["emd"]):
        raise InputError(f"per_unit_emd: column 'emd' must be numeric, got {df['emd'].dtype}")
    has_level = "level" in df.columns
    df = df if has_level else df.assign(level="emd")
    levels = (
        list(df[group].cat.categories)
        if isinstance(df[group].dtype, pd.CategoricalDtype)
        else list(pd.unique(df[group].dropna()))
    )
    out: dict[str, GroupComparison] = {}
    for level, part in df.groupby("level", sort=False):
        groups_per_unit = part.groupby("unit")[group].nunique()
        clash = groups_per_unit[groups_per_unit > 1].index.tolist()
        if clash:
            raise InputError(
                f"per_unit_emd: unit(s) {clash[:5]} appear in more than one group at level "
                f"{level!r}"
            )
        values = (
            part.groupby(["unit"], sort=False)
            .agg(**{group: (group, "first")}, emd=("emd", "mean"), n_values=("emd", "count"))
            .reset_index()
        )
        used = [g for g in levels if (values[group] == g).any()]
        out[str(level)] = compare_groups(
            values,
            "emd",
            group,
            unit=f"{level} unit" if has_level else "unit",
            measure="EMD",
            unit_columns=["unit"],
            levels=used,
            tests=("anova", "tukey"),
        )
    return out


def questionnaire_counts(questionnaire: pd.DataFrame | None) -> pd.DataFrame:
    """Counts of each answer to each exit question (the paper's Table 2).

    Unit of analysis: the respondent's answer to a question (one row of the table).

    Parameters
    ----------
    questionnaire : pandas.DataFrame or None
        The questionnaire table (``participant_id``, ``question``, ``answer``); None when
        the dataset has none.

    Returns
    -------
    pandas.DataFrame
        One row per question and answer: ``question`` (in order of first appearance),
        ``answer`` (the study's Yes, Maybe, No first, then any other answer given),
        ``count`` (respondents giving it; 0 included), ``n_respondents`` (respondents
        answering the question). ``pivot(index="question", columns="answer",
        values="count")`` gives Table 2's layout.

    Raises
    ------
    InputError
        If the dataset has no questionnaire, a column is missing, an answer or question is
        missing, or a participant answers a question twice.

    Examples
    --------
    >>> q = pd.DataFrame({"session_id": ["s1", "s2"], "participant_id": ["h1", "h2"],
    ...                   "question": ["Q1", "Q1"], "answer": ["Yes", "No"]})
    >>> questionnaire_counts(q)
      question answer  count  n_respondents
    0       Q1    Yes      1              2
    1       Q1  Maybe      0              2
    2       Q1     No      1              2
    """
    if questionnaire is None:
        raise InputError("questionnaire: the dataset has no exit questionnaire")
    q = require_frame(questionnaire, "questionnaire")
    require_columns(q, "questionnaire", ["participant_id", "question", "answer"])
    for c in ("question", "answer"):
        if q[c].isna().any():
            raise InputError(
                f"questionnaire: column {c!r} is missing at rows "
                f"{q.index[q[c].isna().to_numpy()][:5].tolist()}"
            )
    dup = q.duplicated(["participant_id", "question"], keep=False)
    if dup.any():
        twice = q.loc[dup, ["participant_id", "question"]].drop_duplicates().head(5)
        raise InputError(
            f"questionnaire: participant(s) answer a question twice: {twice.to_dict('records')}"
        )
    answers = [*STUDY_ANSWERS, *[a for a in pd.unique(q["answer"]) if a not in STUDY_ANSWERS]]
    questions = list(pd.unique(q["question"]))
    counts = pd.crosstab(q["question"], q["answer"]).reindex(
        index=questions, columns=answers, fill_value=0
    )
    out = counts.stack().rename("count").reset_index()
    out.columns = ["question", "answer", "count"]
    out["count"] = out["count"].astype(int)
    out["n_respondents"] = out["question"].map(q.groupby("question").size()).astype(int)
    return out
