"""Checks across tables and fields: is every session complete, do the events make sense?

The schema checks look at one value or one key at a time; these look at how values relate.
Data that cannot be right (a trial whose events run backwards, an actor on both sides) is an
error; data that is odd but may be a study's design (a block without trials, a session
sampled at another rate) is a warning naming its check, which
``validate_dataset(silence=[...])`` and ``papa validate --silence CHECK`` drop.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace

import numpy as np
import pandas as pd

from papa_analysis.geometry import TaskGeometry
from papa_analysis.io.checks import Origin, close_matches
from papa_analysis.io.problems import Problem
from papa_analysis.io.recording import RECORDING_CHECKS, TRIAL_KEY, recording_findings
from papa_analysis.schema import STUDY_CONDITIONS

#: Warning checks a user may silence, and what each one flags.
PLAUSIBILITY_CHECKS: dict[str, str] = {
    "block-without-trials": "a block with no row in trials",
    "event-outside-frames": "an event time outside its trial's frame time range",
    "time-jump": "one gap between consecutive samples far longer than the sampling interval",
    "sampling-rate": "a session sampled at a rate far from the other sessions'",
    "condition-label": "a session whose condition is not one of the study's three",
    **RECORDING_CHECKS,
}
#: What to look at in the dataset, per recording check (the importer names mapping keys).
REMEDIES: dict[str, str] = {
    "hand-side": "are hand_A and hand_B swapped in frames.point, or blocks.actor_A and actor_B?",
    "hands-one-side": "frames.y must run from side A's edge to side B's",
    "rest-height": "frames.z must be the height above the table top, in metres",
    "rate-nominal": (
        "are frames.time in seconds, and is datapackage.json papa.sampling.nominal_rate_hz right?"
    ),
    "repeated-samples": (
        "a partner's hand replicated over the network at a lower rate than the log's?"
    ),
}
#: Event columns of trials in the order a trial's events happen.
EVENT_ORDER = ("appear_time", "pickup_time", "release_time", "receive_time", "place_time")
#: A session whose median rate differs from the dataset's median by more than this factor.
RATE_FACTOR = 1.5
#: An event may fall this many nominal sample intervals outside its trial's frames: events
#: happen between samples, and sample times jitter (the simulator's by a few percent).
EVENT_SLACK_SAMPLES = 2


def _keys(df: pd.DataFrame, cols: list[str]) -> pd.MultiIndex:
    return pd.MultiIndex.from_frame(df[cols].astype(object))


def check_completeness(
    tables: Mapping[str, pd.DataFrame], spans: pd.DataFrame, origins: Mapping[str, Origin]
) -> list[Problem]:
    """Sessions without blocks or frames, blocks without trials, trials without frames.

    ``spans`` has one row per ``(session_id, block, trial)`` that has frames.
    """
    sessions, blocks, trials = tables["sessions"], tables["blocks"], tables["trials"]
    problems: list[Problem | None] = []
    no_blocks = ~sessions["session_id"].isin(blocks["session_id"]).to_numpy()
    problems.append(
        origins["sessions"].locate(
            "sessions",
            "session_id",
            no_blocks,
            "session has no blocks: table 'blocks' must say who stood on which side",
            sessions["session_id"].to_numpy(),
        )
    )
    empty_block = ~_keys(blocks, ["session_id", "block"]).isin(
        _keys(trials, ["session_id", "block"])
    )
    problems.append(
        _warning(
            origins["blocks"].locate(
                "blocks",
                "session_id,block",
                empty_block,
                "block has no trials",
                blocks["session_id"].to_numpy(),
            ),
            "block-without-trials",
        )
    )
    with_frames = set(spans["session_id"].astype(str))
    no_frames = (
        sessions["session_id"].isin(trials["session_id"])
        & ~sessions["session_id"].astype(str).isin(with_frames)
    ).to_numpy()
    problems.append(
        origins["sessions"].locate(
            "sessions",
            "session_id",
            no_frames,
            "session has trials but no frames (a frames file missing from datapackage.json?)",
            sessions["session_id"].to_numpy(),
        )
    )
    in_framed_session = trials["session_id"].astype(str).isin(with_frames).to_numpy()
    trial_no_frames = in_framed_session & ~_keys(trials, TRIAL_KEY).isin(_keys(spans, TRIAL_KEY))
    problems.append(
        origins["trials"].locate(
            "trials",
            "session_id,block,trial",
            trial_no_frames,
            "trial has no frames",
            np.array(list(trials[TRIAL_KEY].itertuples(index=False, name=None)), dtype=object)
            if trial_no_frames.any()
            else None,
        )
    )
    return [p for p in problems if p is not None]


def check_trial_events(
    trials: pd.DataFrame, spans: pd.DataFrame, origin: Origin, nominal_rate_hz: float
) -> list[Problem]:
    """Events in order, inside the trial's frames, and a pass with its release and receipt."""
    problems: list[Problem | None] = []
    present = [c for c in EVENT_ORDER if c in trials.columns]
    latest = np.full(len(trials), -np.inf)
    latest_name = np.full(len(trials), "", dtype=object)
    for col in present:
        t = trials[col].to_numpy(dtype="float64", na_value=np.nan)
        early = np.isfinite(t) & (t < latest)
        if early.any():
            before = pd.unique(latest_name[early])
            problems.append(
                origin.locate(
                    "trials",
                    col,
                    early,
                    f"{col} is earlier than {', '.join(before)}: a trial's events happen in "
                    f"the order {' <= '.join(EVENT_ORDER)}",
                    t,
                )
            )
        later = np.isfinite(t) & ~early
        latest = np.where(later, t, latest)
        latest_name = np.where(later, col, latest_name)
    if "passed" in trials.columns:
        passed = trials["passed"].fillna(False).to_numpy(dtype=bool)
        for col in ("release_time", "receive_time"):
            if col not in trials.columns or trials[col].isna().all():
                continue  # a logger that does not record this event at all
            missing = passed & trials[col].isna().to_numpy()
            problems.append(
                origin.locate("trials", col, missing, f"passed is true but {col} is missing", None)
            )
    if present and len(spans):
        tol = EVENT_SLACK_SAMPLES / nominal_rate_hz
        problems += _outside_frames(trials, spans, origin, present, tol)
    return [p for p in problems if p is not None]


def _outside_frames(
    trials: pd.DataFrame, spans: pd.DataFrame, origin: Origin, cols: list[str], tol: float
) -> list[Problem | None]:
    framed = (
        trials[TRIAL_KEY]
        .astype(object)
        .merge(
            spans[[*TRIAL_KEY, "t_min", "t_max"]].astype({c: object for c in TRIAL_KEY}),
            on=TRIAL_KEY,
            how="left",
        )
    )
    lo = framed["t_min"].to_numpy(dtype="float64") - tol
    hi = framed["t_max"].to_numpy(dtype="float64") + tol
    out = []
    for col in cols:
        t = trials[col].to_numpy(dtype="float64", na_value=np.nan)
        outside = np.isfinite(t) & np.isfinite(lo) & ((t < lo) | (t > hi))
        out.append(
            _warning(
                origin.locate(
                    "trials",
                    col,
                    outside,
                    f"{col} lies outside the time range of the trial's frames",
                    t,
                ),
                "event-outside-frames",
            )
        )
    return out


def check_actors(blocks: pd.DataFrame, origin: Origin) -> list[Problem]:
    """The same participant on both sides of a block."""
    if not {"actor_A", "actor_B"} <= set(blocks.columns):
        return []
    same = (blocks["actor_A"].astype(object) == blocks["actor_B"].astype(object)).to_numpy()
    found = origin.locate(
        "blocks",
        "actor_A,actor_B",
        same & blocks["actor_A"].notna().to_numpy(),
        "the same participant stands on both sides of the block",
        blocks["actor_A"].to_numpy(),
    )
    return [] if found is None else [found]


def check_recording(
    frames: pd.DataFrame, geometry: TaskGeometry, nominal_rate_hz: float, file: str
) -> list[Problem]:
    """The recording findings of :mod:`papa_analysis.io.recording` on a dataset's frames
    (one file of them), as warnings naming the sessions."""
    if frames.empty or not {"point", "time", "x", "y", "z"} <= set(frames.columns):
        return []
    frames = frames.sort_values([*TRIAL_KEY, "point", "time"], kind="stable")
    labels = frames[TRIAL_KEY].drop_duplicates()
    labels = labels.assign(label="session " + labels["session_id"].astype(str))
    found = recording_findings(frames, labels, geometry, nominal_rate_hz, REMEDIES)
    return [Problem("frames", file, f.message, severity="warning", check=f.check) for f in found]


def check_side_b(frames: pd.DataFrame, blocks: pd.DataFrame, origin: Origin) -> list[Problem]:
    """Side B's hand tracked in a block with nobody on side B (a one-person block)."""
    if not {"actor_B", "session_id", "block"} <= set(blocks.columns) or frames.empty:
        return []
    alone = blocks.loc[blocks["actor_B"].isna(), ["session_id", "block"]]
    if alone.empty:
        return []
    hand_b = (frames["point"].astype(object) == "hand_B").to_numpy()
    in_alone = _keys(frames, ["session_id", "block"]).isin(_keys(alone, ["session_id", "block"]))
    found = origin.locate(
        "frames",
        "point",
        hand_b & in_alone,
        "hand_B is tracked in a block with no actor on side B (blocks.actor_B is empty): "
        "name the block's actor_B, or leave the point out",
        frames["point"].to_numpy(),
    )
    return [] if found is None else [found]


def check_targets(trials: pd.DataFrame, geometry: TaskGeometry, origin: Origin) -> list[Problem]:
    """Trials whose target (``color``) is not one of the dataset's geometry's targets."""
    if "color" not in trials.columns:
        return []
    names = trials["color"].astype(object)
    unknown = (names.notna() & ~names.isin(list(geometry.targets))).to_numpy()
    found = origin.locate(
        "trials",
        "color",
        unknown,
        f"not one of the dataset's targets {list(geometry.targets)} (datapackage.json "
        "papa.geometry.targets; a mapping's [geometry] targets)",
        names.to_numpy(),
    )
    return [] if found is None else [found]


def check_conditions(sessions: pd.DataFrame, origin: Origin) -> list[Problem]:
    """Sessions whose condition is another label than the study's (a typo, or a new design).

    Any label is valid; the warning says which sessions the study's comparisons will leave
    out and, for a label close to one of the study's, which was probably meant.
    """
    if "condition" not in sessions.columns:
        return []
    labels = sessions["condition"].astype(object)
    other = (labels.notna() & ~labels.isin(STUDY_CONDITIONS)).to_numpy()
    problems = []
    for label in sorted(set(labels[other].astype(str))):
        hint = close_matches(label, STUDY_CONDITIONS)
        found = origin.locate(
            "sessions",
            "condition",
            (labels.astype(str) == label).to_numpy() & other,
            f"condition {label!r} is not one of the study's ({', '.join(STUDY_CONDITIONS)})"
            f"{hint}; the comparisons of the study's conditions leave these sessions out",
            labels.to_numpy(),
        )
        problems.append(_warning(found, "condition-label"))
    return [p for p in problems if p is not None]


def check_rates(rates: pd.DataFrame) -> list[Problem]:
    """Sessions whose measured sampling rate is far from the other sessions' median.

    ``rates`` has ``file, session_id, rate_hz``, one row per frames file.
    """
    rates = rates[np.isfinite(rates["rate_hz"])].reset_index(drop=True)
    if len(rates) < 2:
        return []
    values = rates["rate_hz"].to_numpy()
    problems = []
    for i, r in enumerate(rates.itertuples()):
        others = float(np.median(np.delete(values, i)))
        if others / RATE_FACTOR <= r.rate_hz <= others * RATE_FACTOR:
            continue
        problems.append(
            Problem(
                "frames",
                r.file,
                f"session {r.session_id} is sampled at {r.rate_hz:.3g} Hz, far from the "
                f"other sessions' median of {others:.3g} Hz",
                "time",
                severity="warning",
                check="sampling-rate",
            )
        )
    return problems


def _warning(problem: Problem | None, check: str) -> Problem | None:
    return None if problem is None else replace(problem, severity="warning", check=check)
