"""Movement kinematics: speed, subtask velocity profiles and their summaries (section 2.2.2)."""

from papa_analysis.kinematics.plots import plot_speed_profile
from papa_analysis.kinematics.profiles import (
    SegmentProfiles,
    group_profiles,
    participant_profiles,
    segment_profiles,
)
from papa_analysis.kinematics.speed import speed
from papa_analysis.kinematics.summary import (
    PAPER,
    distance_speed_correlation,
    peak_summary,
    subtask_table,
)

__all__ = [
    "PAPER",
    "SegmentProfiles",
    "distance_speed_correlation",
    "group_profiles",
    "participant_profiles",
    "peak_summary",
    "plot_speed_profile",
    "segment_profiles",
    "speed",
    "subtask_table",
]
