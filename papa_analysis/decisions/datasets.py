"""Decision datasets: one row per pick-up decision and one per pass decision.

The study analysed two decisions (paper, section 2.2.1): who picks up a disc that has just
appeared, and whether the actor who picked it up passes it or carries it to the target. Each
row holds every candidate attribute the study considered, measured at the moment the disc
appeared: each actor's hand distance to the pick-up location (and to the disc's target), the
disc and target locations, each actor's height, waist height and right-arm length (the reach
``R`` of equations 4 and 6), the resting-hand locations and their distances to the target,
and, for the pass decision, the previous pass decisions.

Columns ending in ``_A``/``_B`` describe the actor standing on that side in the trial's
block. The resting-hand location of a side is the geometry's (0.15 m from the actor's edge in
front of the right shoulder, paper section 2.2.1), the same on every trial. Hand positions at
disc appearance come from the frames: for each hand, interpolated linearly between the valid
samples on either side of the trial's ``appear_time`` within ``max_lag_s`` (the one sample
there is when only one side has one); otherwise the hand's attributes are missing.
When the trials carry no logged pick-up events, they are derived from the frames with
:func:`papa_analysis.events.with_derived_events`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Literal

import numpy as np
import pandas as pd

from papa_analysis.coverage import no_block, pair_blocks, sessions_without_phase, warn_left_out
from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.events import with_derived_events
from papa_analysis.geometry import SIDES
from papa_analysis.inputs import is_finite_number, require_columns, require_dataset
from papa_analysis.model.sequences import PASS, PICKUP, decision_kind

Decision = Literal["pickup", "pass"]

#: Key columns of both decision tables (identify the trial and who stood where).
KEY_COLUMNS: dict[str, str] = {
    "session_id": "session identifier",
    "block": "block number within the session",
    "trial": "trial number within the block",
    "condition": "the session's condition (HHI, HAI-deception, HAI-informed)",
    "actor_A": "participant_id of the actor on side A in this block",
    "actor_B": "participant_id of the actor on side B in this block",
    "kind_A": "kind (human or agent) of the actor on side A",
    "kind_B": "kind (human or agent) of the actor on side B",
    "color": "the disc's target, named as the geometry names it (the paper's: M, Y, G, B, R)",
}

_PER_SIDE: dict[str, str] = {
    "hand_disc_distance": (
        "distance of the actor's right hand to the disc (the pick-up location) when the disc "
        "appeared, m"
    ),
    "hand_target_distance": (
        "distance of the actor's right hand to the disc's target when the disc appeared, m"
    ),
    "height": "the actor's standing height, m",
    "waist_height": "the actor's waist height, m (missing when the participants table lacks it)",
    "arm_length": "the actor's right-arm length, the reach R of equations (4) and (6), m",
    "rest_x": "x of the side's resting-hand location (geometry), m",
    "rest_y": "y of the side's resting-hand location (geometry), m",
    "rest_target_distance": (
        "distance from the side's resting-hand location to the disc's target, m"
    ),
}

#: Candidate attributes of the pick-up decision (paper, section 2.2.1), with their meaning.
PICKUP_ATTRIBUTES: dict[str, str] = {
    **{
        f"{name}_{side}": f"{text} (side {side})"
        for name, text in _PER_SIDE.items()
        for side in SIDES
    },
    "disc_x": "disc appearance position along the table, m",
    "disc_y": "disc appearance position across the table, m",
    "target_x": "x of the disc's target, m",
    "target_y": "y of the disc's target, m",
}

#: Candidate attributes of the pass decision: the pick-up attributes plus these.
PASS_ATTRIBUTES: dict[str, str] = {
    **PICKUP_ATTRIBUTES,
    "holder_side": "side (A or B) of the actor who picked the disc up and makes the pass decision",
    "holder_rest_target_distance": (
        "distance from the holder's resting-hand location to the target, m"
    ),
    "previous_pass": (
        "the previous pass decision in the block ('yes'/'no'; missing on the block's first "
        "picked-up trial)"
    ),
    "holder_previous_pass": (
        "the holder's own previous pass decision in the block ('yes'/'no'; missing before "
        "the holder's first)"
    ),
}

#: Label and bookkeeping columns of the pick-up table.
PICKUP_LABELS: dict[str, str] = {
    "pickup_side": "label: side of the actor who first picked the disc up (missing: nobody did)",
    "picker_id": "participant_id of that actor (missing: nobody picked up)",
    "hands_known": "whether both hands' positions at disc appearance were found in the frames",
    **{
        f"hand_{axis}_{side}": (
            f"{axis} of side {side}'s right hand when the disc appeared, m (not a candidate "
            "attribute: the paper's candidates are the hand's distances, not its coordinates)"
        )
        for side in SIDES
        for axis in ("x", "y")
    },
}

#: Label and bookkeeping columns of the pass table.
PASS_LABELS: dict[str, str] = {
    "holder_id": "participant_id of the holder",
    "passed": "label: whether the holder released the disc and the coactor picked it up",
}


def candidate_attributes(decision: Decision) -> list[str]:
    """The candidate attribute columns of a decision table, in table order.

    Parameters
    ----------
    decision : {"pickup", "pass"}
        Which decision.

    Returns
    -------
    list of str
        Column names (see :data:`PICKUP_ATTRIBUTES` and :data:`PASS_ATTRIBUTES`).

    Raises
    ------
    InputError
        For another ``decision``.

    Examples
    --------
    >>> candidate_attributes("pickup")[:2]
    ['hand_disc_distance_A', 'hand_disc_distance_B']
    """
    return list(_attributes(decision))


def _attributes(decision: str) -> dict[str, str]:
    return _ATTRIBUTES[decision_kind(decision).name]


def pickup_decisions(
    dataset: Any,
    *,
    conditions: Sequence[str] | None = None,
    phases: Sequence[str] | None = ("experimental",),
    max_lag_s: float = 0.1,
) -> pd.DataFrame:
    """One row per trial: who picked the disc up, and every candidate attribute.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The study (frames are needed for the hand positions).
    conditions : sequence of str, optional
        Keep only sessions of these conditions (default: all).
    phases : sequence of str, optional
        Keep only blocks of these phases (default: the experimental blocks; None: all).
    max_lag_s : float
        Largest distance in time between ``appear_time`` and the hand sample used (s).

    Returns
    -------
    pandas.DataFrame
        Sorted by session, block and trial. Key columns (:data:`KEY_COLUMNS`):
        ``session_id, block, trial, condition, actor_A, actor_B, kind_A, kind_B, color``;
        labels (:data:`PICKUP_LABELS`): ``pickup_side`` (A/B, missing when nobody picked
        up), ``picker_id``, ``hands_known``, ``hand_x_*``, ``hand_y_*``; then the attributes of
        :data:`PICKUP_ATTRIBUTES`: for each side ``hand_disc_distance_*``,
        ``hand_target_distance_*``, ``height_*``,
        ``waist_height_*``, ``arm_length_*``, ``rest_x_*``, ``rest_y_*``,
        ``rest_target_distance_*`` (m), and ``disc_x, disc_y, target_x, target_y`` (m).

    Raises
    ------
    InputError
        If ``dataset`` is not a Dataset, ``max_lag_s`` is not positive, a table lacks a
        needed column, or the filters leave no trial.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> table = pickup_decisions(load_dataset("tests/data/example-dataset"))
    >>> table[["trial", "pickup_side"]].head(2).to_dict("list")
    {'trial': [1, 2], 'pickup_side': ['A', 'B']}
    """
    require_dataset(dataset, "pickup_decisions: dataset")
    return _pickup_rows(_trial_table(dataset, conditions, phases, max_lag_s))


def _pickup_rows(table: pd.DataFrame) -> pd.DataFrame:
    return table[list(KEY_COLUMNS) + list(PICKUP_LABELS) + list(PICKUP_ATTRIBUTES)].reset_index(
        drop=True
    )


def pass_decisions(
    dataset: Any,
    *,
    conditions: Sequence[str] | None = None,
    phases: Sequence[str] | None = ("experimental",),
    max_lag_s: float = 0.1,
) -> pd.DataFrame:
    """One row per picked-up trial: did the holder pass, and every candidate attribute.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The study.
    conditions, phases, max_lag_s
        As :func:`pickup_decisions`.

    Returns
    -------
    pandas.DataFrame
        Sorted by session, block and trial. The key columns of :data:`KEY_COLUMNS`; the
        labels of :data:`PASS_LABELS` (``holder_id``, ``passed``: bool); the attributes of
        :data:`PASS_ATTRIBUTES`: every pick-up attribute plus ``holder_side`` (A/B),
        ``holder_rest_target_distance`` (m), ``previous_pass`` and ``holder_previous_pass``
        (categorical ``no``/``yes``, missing when there is no earlier decision in the block).

    Raises
    ------
    InputError
        As :func:`pickup_decisions`, or if no trial was picked up.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> table = pass_decisions(load_dataset("tests/data/example-dataset"))
    >>> table[["trial", "holder_side", "passed"]].head(2).to_dict("list")
    {'trial': [1, 2], 'holder_side': ['A', 'B'], 'passed': [False, False]}
    """
    require_dataset(dataset, "pass_decisions: dataset")
    return _pass_rows(_trial_table(dataset, conditions, phases, max_lag_s))


def _pass_rows(table: pd.DataFrame) -> pd.DataFrame:
    table = table[table["pickup_side"].notna()].copy()
    if table.empty:
        raise InputError("trials: no trial was picked up (pickup_side is missing on every trial)")
    if table["passed"].isna().any():
        bad = table.loc[table["passed"].isna(), ["session_id", "block", "trial"]].head(5)
        raise InputError(
            "trials: column 'passed' is missing on picked-up trial(s) "
            f"{bad.to_dict('records')}; expected True or False"
        )
    holder_a = table["pickup_side"].eq("A").to_numpy()
    table["holder_side"] = table["pickup_side"].astype(object)
    table["holder_id"] = table["picker_id"]
    table["holder_rest_target_distance"] = np.where(
        holder_a, table["rest_target_distance_A"], table["rest_target_distance_B"]
    )
    table["passed"] = table["passed"].astype(bool)
    answer = pd.Series(np.where(table["passed"], "yes", "no"), index=table.index)
    block = [table["session_id"], table["block"]]
    table["previous_pass"] = answer.groupby(block).shift(1)
    table["holder_previous_pass"] = answer.groupby([*block, table["holder_id"]]).shift(1)
    for col in ("previous_pass", "holder_previous_pass"):
        table[col] = pd.Categorical(table[col], categories=["no", "yes"])
    return table[list(KEY_COLUMNS) + list(PASS_LABELS) + list(PASS_ATTRIBUTES)].reset_index(
        drop=True
    )


def decision_table(dataset: Any, decision: Decision, **options: Any) -> pd.DataFrame:
    """:func:`pickup_decisions` or :func:`pass_decisions`, by name.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The study.
    decision : {"pickup", "pass"}
        Which table.
    **options
        Passed on (``conditions``, ``phases``, ``max_lag_s``).

    Returns
    -------
    pandas.DataFrame
        The table.

    Raises
    ------
    InputError
        For another ``decision`` or as the builder raises.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> len(decision_table(load_dataset("tests/data/example-dataset"), "pickup")) > 0
    True
    """
    name = decision_kind(decision).name
    require_dataset(dataset, "decision_table: dataset")
    return decision_tables(dataset, [name], **options)[name]


def decision_tables(
    dataset: Any,
    decisions: Sequence[Decision] = ("pickup", "pass"),
    *,
    conditions: Sequence[str] | None = None,
    phases: Sequence[str] | None = ("experimental",),
    max_lag_s: float = 0.1,
) -> dict[str, pd.DataFrame]:
    """Several decisions' tables from one pass over the trials.

    The same tables as :func:`decision_table` gives one by one, at the cost of one: the
    trials, the actors and the hand positions at each disc's appearance are gathered once.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The study.
    decisions : sequence of {"pickup", "pass"}
        Which tables.
    conditions, phases, max_lag_s
        As :func:`pickup_decisions`.

    Returns
    -------
    dict of str to pandas.DataFrame
        Each decision's table (:func:`pickup_decisions`, :func:`pass_decisions`), by its
        name, in the order of ``decisions``.

    Raises
    ------
    InputError
        For an empty or unknown list of decisions, or as the builders raise.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> tables = decision_tables(load_dataset("tests/data/example-dataset"))
    >>> {name: len(table) for name, table in tables.items()}
    {'pickup': 12, 'pass': 12}
    """
    require_dataset(dataset, "decision_tables: dataset")
    if isinstance(decisions, str) or not isinstance(decisions, Sequence) or not decisions:
        raise InputError(
            f"decisions: expected a non-empty sequence of 'pickup'/'pass', got {decisions!r}"
        )
    names = [decision_kind(d).name for d in decisions]
    table = _trial_table(dataset, conditions, phases, max_lag_s)
    return {name: _ROWS[name](table) for name in names}


#: The rows each decision keeps of the trial table, and its candidate attributes, by name.
_ROWS: dict[str, Callable[[pd.DataFrame], pd.DataFrame]] = {
    PICKUP.name: _pickup_rows,
    PASS.name: _pass_rows,
}
_ATTRIBUTES: dict[str, dict[str, str]] = {
    PICKUP.name: PICKUP_ATTRIBUTES,
    PASS.name: PASS_ATTRIBUTES,
}


def _trial_table(
    dataset: Any, conditions: Sequence[str] | None, phases: Sequence[str] | None, max_lag_s: float
) -> pd.DataFrame:
    if not (is_finite_number(max_lag_s) and max_lag_s > 0):
        raise InputError(f"max_lag_s: expected a finite number > 0 (s), got {max_lag_s!r}")
    if isinstance(conditions, str) or isinstance(phases, str):
        raise InputError("conditions/phases: expected a sequence of names, got a single string")
    trials = dataset.trials
    require_columns(
        trials,
        "trials",
        ["session_id", "block", "trial", "color", "appear_time", "disc_x", "disc_y"],
    )
    actors = dataset.actors()
    if conditions is not None:
        actors = actors[actors["condition"].isin(list(conditions))]
    # a decision is one actor's choice given the coactor: a one-person session has none
    blocks = dataset.blocks
    pairs = pair_blocks(blocks[blocks["session_id"].isin(actors["session_id"])], "decision table")
    actors = actors[actors["session_id"].isin(pairs["session_id"])]
    if "pickup_side" not in trials.columns or trials["pickup_side"].isna().all():
        trials = with_derived_events(dataset).trials
    require_columns(trials, "trials", ["pickup_side", "passed"])
    missing = [] if phases is None else sessions_without_phase(actors, phases)
    if phases is not None:
        actors = actors[actors["phase"].isin(list(phases))]
    wide = _actors_wide(actors)
    table = trials.merge(wide, on=["session_id", "block"], how="inner")
    if table.empty:
        raise InputError(
            f"trials: no trial left after keeping conditions {conditions} and phases {phases}"
        )
    if missing:
        warn_left_out("decision table", "session", missing, no_block(phases), stacklevel=4)
    table = table.sort_values(["session_id", "block", "trial"], ignore_index=True)
    geometry = dataset.geometry
    colors = table["color"].astype(object)
    unknown = sorted(set(colors.dropna()) - set(geometry.targets))
    if unknown:
        raise InputError(
            f"trials: column 'color' names target(s) {unknown} the dataset's geometry does "
            f"not have (its targets: {list(geometry.targets)})"
        )
    target = np.array([geometry.target(c) for c in colors], dtype=float).reshape(-1, 2)
    table["target_x"], table["target_y"] = target[:, 0], target[:, 1]
    hands = _hands_at_appearance(dataset.frames, table, max_lag_s)
    disc_x, disc_y = table["disc_x"].to_numpy(dtype=float), table["disc_y"].to_numpy(dtype=float)
    for side in SIDES:
        hx, hy = hands[side]
        rx, ry = geometry.rest(side)
        table[f"hand_x_{side}"], table[f"hand_y_{side}"] = hx, hy
        table[f"hand_disc_distance_{side}"] = _distance(hx - disc_x, hy - disc_y)
        table[f"hand_target_distance_{side}"] = _distance(hx - target[:, 0], hy - target[:, 1])
        table[f"rest_x_{side}"], table[f"rest_y_{side}"] = rx, ry
        table[f"rest_target_distance_{side}"] = _distance(target[:, 0] - rx, target[:, 1] - ry)
    table["hands_known"] = table[["hand_x_A", "hand_x_B"]].notna().all(axis=1)
    side = table["pickup_side"].astype(object).where(table["pickup_side"].notna(), None)
    table["pickup_side"] = side
    table["picker_id"] = np.where(
        side == "A", table["actor_A"], np.where(side == "B", table["actor_B"], None)
    )
    table["picker_id"] = table["picker_id"].where(side.notna(), None)
    for col in ("condition", "actor_A", "actor_B", "kind_A", "kind_B", "color", "session_id"):
        table[col] = table[col].astype(object)
    return table


def require_measured(table: pd.DataFrame, names: Sequence[str], analysis: str) -> None:
    """Stop ``analysis`` when a decision table lacks a body measurement it needs.

    Parameters
    ----------
    table : pandas.DataFrame
        A decision table (``<name>_A``, ``<name>_B`` and, to name the participants,
        ``actor_A``, ``actor_B``).
    names : sequence of str
        The per-side measurements needed: ``"arm_length"`` (the reach R that normalises
        distances), ``"height"``.
    analysis : str
        What needs them, the error's first words.

    Raises
    ------
    NotIdentifiableError
        When a row lacks one: names the participants table's column and the participants.

    Examples
    --------
    >>> t = pd.DataFrame({"arm_length_A": [0.6], "arm_length_B": [None],
    ...                   "actor_A": ["P1"], "actor_B": ["P2"]})
    >>> require_measured(t, ["arm_length"], "the pass drive")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.NotIdentifiableError: the pass drive needs ... participant(s) P2
    """
    for name in names:
        who: set[str] = set()
        for side in SIDES:
            column = f"{name}_{side}"
            if column not in table.columns:
                continue
            lacking = table[column].isna().to_numpy()
            actor = f"actor_{side}"
            if actor in table.columns:
                who |= set(table.loc[lacking, actor].dropna().astype(str))
            elif lacking.any():
                who.add(f"side {side} (column {column})")
        if who:
            raise NotIdentifiableError(
                f"{analysis} needs participants.{name}_m: no value for participant(s) "
                + ", ".join(sorted(who)[:10])
            )


def _distance(dx: np.ndarray, dy: np.ndarray) -> np.ndarray:
    # Rounded to the nanometre: mirror-image geometry (side A's rest to a target and side
    # B's to its mirror) must give equal distances, not ones a rounding error apart, or a
    # tree would find a cut between them.
    return np.round(np.hypot(dx, dy), 9)


def _actors_wide(actors: pd.DataFrame) -> pd.DataFrame:
    """One row per session and block with each side's actor, kind and body dimensions."""
    cols = {
        "participant_id": "actor",
        "kind": "kind",
        "height_m": "height",
        "arm_length_m": "arm_length",
        "waist_height_m": "waist_height",
    }
    require_columns(actors, "participants", ["participant_id", "kind"])
    actors = actors.copy()
    for name in ("height_m", "arm_length_m", "waist_height_m"):
        if name not in actors.columns:  # not measured: the attributes are missing values
            actors[name] = np.nan
    missing = actors[actors["kind"].isna()]
    if not missing.empty:
        raise InputError(
            "blocks: actor(s) "
            f"{sorted(missing['participant_id'].astype(str).unique())} are not in the "
            "participants table"
        )
    parts = []
    for side in SIDES:
        part = actors[actors["side"] == side][["session_id", "block", "condition", *cols]]
        part = part.rename(columns={k: f"{v}_{side}" for k, v in cols.items()})
        parts.append(part.set_index(["session_id", "block", "condition"]))
    wide = parts[0].join(parts[1], how="inner").reset_index()
    for side in SIDES:
        for name in ("height", "arm_length", "waist_height"):
            wide[f"{name}_{side}"] = pd.to_numeric(wide[f"{name}_{side}"]).astype(float)
    return wide


def _positions(values: pd.Series, index: pd.Index) -> np.ndarray:
    """Position of each value in ``index`` (-1 if absent), cheap for categorical columns."""
    if isinstance(values.dtype, pd.CategoricalDtype):
        lookup = np.append(index.get_indexer(values.cat.categories.astype(str)), -1)
        return lookup[values.cat.codes.to_numpy()]
    return index.get_indexer(values.astype(str))


def hand_keys(table: pd.DataFrame, frames: pd.DataFrame) -> tuple[np.ndarray, ...]:
    """Integer keys joining decision rows to the frames of their hands.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows with ``session_id`` and ``block``.
    frames : pandas.DataFrame
        Frames with ``session_id``, ``block`` and ``point``.

    Returns
    -------
    row_block, frame_block, frame_side : numpy.ndarray
        One integer per (session, block), for each row and each frame (-1: a session
        ``table`` does not have), and each frame's hand (0 ``hand_A``, 1 ``hand_B``, -1
        another point). Joining on strings costs more, over every frame, than the rest.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["S1", "S1"], "block": [1, 2]})
    >>> f = pd.DataFrame({"session_id": ["S1", "S9"], "block": [2, 1],
    ...                   "point": ["hand_B", "disc"]})
    >>> [k.tolist() for k in hand_keys(t, f)]
    [[1, 2], [2, -1], [1, -1]]
    """
    sessions = pd.Index(pd.unique(table["session_id"].astype(str)))
    n_blocks = int(max(table["block"].max(), frames["block"].max() if len(frames) else 0)) + 1
    row_block = sessions.get_indexer(table["session_id"].astype(str)) * n_blocks + table[
        "block"
    ].to_numpy(dtype=np.int64)
    session = _positions(frames["session_id"], sessions)
    frame_block = np.where(
        session >= 0, session * n_blocks + frames["block"].to_numpy(dtype=np.int64), -1
    )
    side = _positions(frames["point"], pd.Index([f"hand_{side}" for side in SIDES]))
    return row_block, frame_block, side


def _hands_at_appearance(
    frames: pd.DataFrame, table: pd.DataFrame, max_lag_s: float
) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Each side's hand ``(x, y)`` at each row's ``appear_time``: interpolated between the
    samples on either side within ``max_lag_s``, else the one sample there is."""
    require_columns(frames, "frames", ["session_id", "block", "point", "time", "x", "y"])
    row_block, key, point = hand_keys(table, frames)
    left = pd.DataFrame(
        {
            "key": row_block,
            "time": table["appear_time"].to_numpy(dtype=float),
            "row": np.arange(len(table)),
        }
    ).sort_values("time", kind="stable")
    x_all = frames["x"].to_numpy(dtype=float)
    y_all = frames["y"].to_numpy(dtype=float)
    time = frames["time"].to_numpy(dtype=float)
    out: dict[str, tuple[np.ndarray, np.ndarray]] = {}
    for code, side in enumerate(SIDES):
        keep = (point == code) & (key >= 0) & np.isfinite(x_all) & np.isfinite(y_all)
        right = pd.DataFrame(
            {"key": key[keep], "time": time[keep], "x": x_all[keep], "y": y_all[keep]}
        ).sort_values("time", kind="stable")
        right = right.assign(t_sample=right["time"])
        before, after = (
            pd.merge_asof(
                left, right, on="time", by="key", direction=d, tolerance=float(max_lag_s)
            ).sort_values("row")
            for d in ("backward", "forward")
        )
        # Linear interpolation between the samples that bracket the appearance: the logger's
        # clock is not the model's, and the nearest sample alone can be a frame away.
        t = before["time"].to_numpy()
        t0, t1 = before["t_sample"].to_numpy(), after["t_sample"].to_numpy()
        span = t1 - t0
        with np.errstate(invalid="ignore", divide="ignore"):
            u = np.where(span > 0, (t - t0) / span, 0.0)
        xy = []
        for c in ("x", "y"):
            a, b = before[c].to_numpy(dtype=float), after[c].to_numpy(dtype=float)
            both = np.isfinite(a) & np.isfinite(b)
            xy.append(np.where(both, a + u * (b - a), np.where(np.isfinite(a), a, b)))
        out[side] = (xy[0], xy[1])
    return out
