"""HHI movement: an example pair's heat map (Figure 5 left), speed profiles (Figure 5 right),
peak-speed summaries and the 14-subtask table with the distance-speed correlation."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import NotIdentifiableError
from papa_analysis.events import movement_segments, subtask_segments
from papa_analysis.heatmaps import plot_heatmap, trajectory_histogram
from papa_analysis.io.dataset import Dataset
from papa_analysis.kinematics import (
    SegmentProfiles,
    distance_speed_correlation,
    group_profiles,
    peak_summary,
    plot_speed_profile,
    segment_profiles,
    subtask_table,
)
from papa_analysis.paper_results import finding
from papa_analysis.report.document import Comparison, Figure, Missing, Section, Table, Text
from papa_analysis.report.figures import MIN_UNITS
from papa_analysis.report.runner import Context, SessionWork, Stage
from papa_analysis.report.sections._common import (
    ALPHA,
    by_session,
    fmt_p,
    join_tables,
    new_axes,
    sessions_of,
    verdict,
)


def _session_movement(one: Dataset, ctx: Context) -> dict[str, Any]:
    """One HHI session's subtask segments and their speed profiles, and its heat map.

    Without a tracked disc, or when no subtask is found (no pick-up), the session's
    speed-segmented reaches instead, with the reason.
    """
    frames = one.frames
    hist = trajectory_histogram(frames, bins="figure5", geometry=one.geometry)
    try:
        segs = subtask_segments(one).segments
        why = None
        if segs.empty:
            # e.g. a tracked disc nobody was seen to pick up: the hands still moved
            why = (
                "the disc is tracked but no subtask segment was found in this session "
                "(trials without a pick-up: the note column of papa events --out says why)"
            )
    except NotIdentifiableError as exc:
        why = str(exc)
    if why is not None:
        moves = movement_segments(frames, blocks=one.blocks)
        moves = moves[moves["truncated"] == ""].assign(subtask="movement")
        profiles = segment_profiles(frames, moves) if len(moves) else None
        return {"histogram": hist, "why": why, "segments": moves, "profiles": profiles}
    return {
        "histogram": hist,
        "why": None,
        "segments": segs,
        "profiles": segment_profiles(frames, segs),
    }


MOVEMENT = SessionWork("movement", _session_movement, conditions=("HHI",))


def _joined_profiles(parts: list[SegmentProfiles]) -> SegmentProfiles:
    """The sessions' profiles as one, rows in session order and numbered again."""
    table = join_tables([p.segments for p in parts])
    table["segment"] = np.arange(len(table))
    profiles = np.concatenate([p.profiles for p in parts])
    return SegmentProfiles(segments=table, profiles=profiles, rel_time=parts[0].rel_time)


def build(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Movement analyses on the HHI sessions, as in the paper's section 2.2.2."""
    hhi = sessions_of(dataset, "HHI")
    if not hhi:
        raise NotIdentifiableError("the dataset has no HHI sessions")
    results = ctx.session_results(MOVEMENT)
    example = hhi[0]
    hist = dict(results)[example]["histogram"]
    parts = by_session(results)
    why = [p["why"] for p in parts if p["why"]]
    if why:
        if len(why) < len(parts):
            raise NotIdentifiableError(
                f"{len(why)} of the {len(parts)} HHI sessions have no subtask segments "
                f"({why[0]}), the others do: the movements cannot be compared"
            )
        _movements_only(parts, hist, example, dataset, section, why[0])
        return
    segs = join_tables([p["segments"] for p in parts])
    profiles = _joined_profiles([p["profiles"] for p in parts])
    fig, (left, right) = new_axes(2)
    plot_heatmap(hist, ax=left, geometry=dataset.geometry, title=f"pair {example}")
    group = group_profiles(profiles)
    drawn = plot_speed_profile(
        meaningful_band(group[group["subtask"] == "pickup-to-target"]), ax=right
    )
    peaks = peak_summary(profiles)
    table = subtask_table(profiles)
    corr = distance_speed_correlation(table)
    section.add(
        Text(
            f"Subtask movements of the {len(hhi)} HHI pairs: {len(segs)} segments. Speed is "
            "the central difference of position on the recorded time stamps, each segment "
            "normalised to 512 samples; profiles are averaged per participant, then across "
            "participants with a t-based 95 % confidence band."
        ),
        Figure(
            "fig5_heatmap_and_profile",
            fig,
            f"Left: hand positions of pair {example} on the 125 x 108 grid, 64-level colour "
            "map (cf. Figure 5 left). Right: mean pick-up-to-target speed across "
            "participants with 95 % band (cf. Figure 5 right).",
        ),
        Table(
            "speed_profile_pickup_to_target", drawn.data, "The profile drawn, per normalised time."
        ),
        Table(
            "peak_speed_summary",
            peaks,
            "Peak speed and its relative time, ours beside the paper's.",
        ),
        Table("subtask_table", table, "The 14 subtask types (7 subtasks x 2 sides)."),
        Table(
            "distance_peak_speed_correlation",
            corr,
            "Pearson correlation of mean straight-line distance and mean peak speed across "
            "subtask types.",
        ),
    )
    stat = peaks.set_index("statistic")["value"]
    r, p = float(corr["r"].iloc[0]), float(corr["p"].iloc[0])
    peak_time = float(stat["peak_time_mean"])
    speed, timing = finding("peak_speed"), finding("peak_time")
    correlation = finding("distance_speed_correlation")
    section.comparisons += [
        Comparison(
            "mean peak speed of subtask movements (m/s)",
            speed["where"],
            speed["mean_m_s"],
            f"{stat['peak_speed_mean']:.3f}",
            verdict(1.0 <= stat["peak_speed_mean"] <= 1.45),
            "same when within the calibration band 1.0-1.45 m/s",
        ),
        Comparison(
            "relative time of peak speed (mean)",
            timing["where"],
            f"{timing['mean_pct']} % (SD {timing['sd_pct']} %)",
            f"{100 * peak_time:.0f} % (SD {100 * stat['peak_time_sd']:.0f} %)",
            verdict(0.4 <= peak_time <= 0.7),
            "bell-shaped profiles peaking mid-movement (40-70 %)",
        ),
        Comparison(
            "distance vs peak speed across subtask types",
            correlation["where"],
            f"r({correlation['df']}) = {correlation['r']}, p {correlation['p']}",
            f"r({int(corr['n_types'].iloc[0])}) = {r:.2f}, {fmt_p(p)}",
            verdict(r > 0 and p < ALPHA),
            "same sign and significance at .05",
        ),
    ]


def _movements_only(
    parts: list[dict[str, Any]],
    hist: Any,
    example: str,
    dataset: Dataset,
    section: Section,
    why: str,
) -> None:
    """Without a tracked disc there are no subtasks: profile every speed-segmented reach."""
    moves = join_tables([p["segments"] for p in parts])
    if moves.empty:
        raise NotIdentifiableError("no complete hand movement was found in the HHI frames")
    profiles = _joined_profiles([p["profiles"] for p in parts if p["profiles"] is not None])
    fig, (left, right) = new_axes(2)
    plot_heatmap(hist, ax=left, geometry=dataset.geometry, title=f"pair {example}")
    drawn = plot_speed_profile(meaningful_band(group_profiles(profiles)), ax=right)
    section.add(
        Missing("the subtask segments, the 14-subtask table and its correlation", why),
        Text(
            f"Instead, {len(moves)} hand movements segmented from speed alone "
            "(papa_analysis.events.movement_segments; onset and offset at 5 % of each "
            "movement's peak speed), profiled the same way."
        ),
        Figure(
            "fig5_heatmap_and_profile",
            fig,
            f"Left: hand positions of pair {example}. Right: mean speed profile of all "
            "complete movements with 95 % band.",
        ),
        Table("speed_profile_movements", drawn.data, "The profile drawn, per normalised time."),
        Table("peak_speed_summary", peak_summary(profiles), "Peak speed and its relative time."),
    )


def meaningful_band(group: pd.DataFrame) -> pd.DataFrame:
    """The group profile with its band removed where fewer than :data:`MIN_UNITS`
    participants give it, with a warning the report lists: a t interval over one or two
    people spans the whole plot and means nothing."""
    few = group["n_participants"] < MIN_UNITS
    if few.any():
        n = int(group.loc[few, "n_participants"].min())
        warnings.warn(
            f"speed-profile 95 % band over only {n} participant(s) (fewer than {MIN_UNITS}): "
            "the band is not drawn and the mean profile describes these people only",
            UserWarning,
            stacklevel=2,
        )
    return group.assign(ci_low=group["ci_low"].mask(few), ci_high=group["ci_high"].mask(few))


STAGES = [
    Stage("movement", "Movement (HHI)", "Section 2.2.2, Figure 5", build, sessions=(MOVEMENT,))
]
