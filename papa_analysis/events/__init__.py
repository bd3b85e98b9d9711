"""Trial events, subtask segments, tracking gaps and movements, derived from frames.

- :func:`derive_events` / :func:`derive_trial_events`: pick-up, release, pass, receive,
  placement, drops and unfinished trials from frames alone (``pickups``);
  :func:`with_derived_events` puts them into a dataset's trials.
- :func:`compare_events`: per-trial agreement of derived with logged events (``compare``).
- :func:`subtask_segments`: each actor's movement cut into the paper's subtasks
  (``segments``).
- :func:`find_gaps`, :func:`interpolate_gaps`, :func:`flag_gap_trials`,
  :func:`exclude_gap_trials`: tracking drop-outs (``gaps``).
- :func:`movement_segments`: speed-based movements for logs without a disc or events
  (``movements``).

Every threshold comes from the dataset's geometry (:class:`EventThresholds`) and is
documented in ``docs/events.md``.
"""

from papa_analysis.events.compare import EventComparison, compare_events
from papa_analysis.events.gaps import (
    Exclusion,
    GapRepair,
    exclude_gap_trials,
    find_gaps,
    flag_gap_trials,
    interpolate_gaps,
)
from papa_analysis.events.movements import movement_segments, planar_speed, track_speed
from papa_analysis.events.pickups import (
    derive_events,
    derive_trial_events,
    event_columns,
    with_derived_events,
)
from papa_analysis.events.segments import SUBTASKS, SubtaskSegments, subtask_segments
from papa_analysis.events.thresholds import EventThresholds

__all__ = [
    "SUBTASKS",
    "EventComparison",
    "EventThresholds",
    "Exclusion",
    "GapRepair",
    "SubtaskSegments",
    "compare_events",
    "derive_events",
    "derive_trial_events",
    "event_columns",
    "exclude_gap_trials",
    "find_gaps",
    "flag_gap_trials",
    "interpolate_gaps",
    "movement_segments",
    "planar_speed",
    "subtask_segments",
    "track_speed",
    "with_derived_events",
]
