"""Plausibility of a mapped import: warnings for data that parse but look wrongly mapped.

These run on the frames in the table frame, after the mapping's transform. None of them is
an error, since each can be a lab's real design, but each names every file it concerns:

- a transform whose handedness does not match ``[transform] logger_handedness`` (a
  mirror-image mapping);
- the recording findings of :mod:`papa_analysis.io.recording` (hands on the wrong side or
  both on one, resting off the table top, a rate off the nominal or changing within a
  trial, network-replicated samples), named by log file with the mapping key to fix;
  ``papa validate`` phrases the same findings with the dataset's trials.
"""

from __future__ import annotations

import pandas as pd

from papa_analysis.importers.mapping import Mapping
from papa_analysis.io.recording import TRIAL_KEY, recording_findings

#: What to look at in the mapping, per recording check.
REMEDIES: dict[str, str] = {
    "hand-side": "are the hands' columns, the actors or [transform] y swapped?",
    "hands-one-side": (
        "check [transform] y and origin (table y runs from side A's edge to side B's)"
    ),
    "rest-height": "is [transform] origin on the table top and table z the logger's up axis?",
    "rate-nominal": "check [time] unit or rate_hz and [dataset] nominal_rate_hz",
    "repeated-samples": (
        "a partner's hand replicated over the network at a lower rate than the log's?"
    ),
}


class ImportCheckWarning(UserWarning):
    """A mapped import parsed, but something in it looks wrongly mapped or recorded."""


def mapping_warnings(
    frames: pd.DataFrame,
    trial_files: pd.DataFrame,
    m: Mapping,
    nominal_rate_hz: float,
) -> list[str]:
    """Every plausibility warning of an import's frames (see the module docstring).

    Parameters
    ----------
    frames : pandas.DataFrame
        The imported frames, table frame, sorted by trial, point and time.
    trial_files : pandas.DataFrame
        ``session_id, block, trial, _file``: each trial's primary file.
    m : Mapping
        The mapping (its geometry, transform and time settings).
    nominal_rate_hz : float
        The rate the dataset declares.

    Returns
    -------
    list of str
        One message per finding, naming the files concerned.

    Examples
    --------
    >>> from pathlib import Path
    >>> from papa_analysis.importers import import_wide
    >>> logs = sorted(Path("tests/importers/data/unity").glob("pickplace_*.csv"))
    >>> import_wide(logs, "examples/mappings/unity.toml").meta.provenance.get("warnings", [])
    []
    """
    labels = trial_files.rename(columns={"_file": "label"}).drop_duplicates(TRIAL_KEY)
    # times made from [time] rate_hz are regular by construction: no rate to check
    rate = nominal_rate_hz if m.time_column is not None else None
    found = recording_findings(frames, labels, m.geometry, rate, REMEDIES)
    return _handedness(m) + [f.message for f in found]


def _handedness(m: Mapping) -> list[str]:
    t = m.transform
    if t.logger_handedness is None or t.handedness == t.logger_handedness:
        return []
    axes = ", ".join(
        f"{k} = {'-' if sign < 0 else '+'}{'xyz'[axis]}"
        for k, (axis, sign) in zip("xyz", t.axes, strict=True)
    )
    does = "keeps" if t.handedness == "right" else "mirrors"
    return [
        f"mapping {m.path}: [transform] ({axes}) {does} handedness, but the logger is "
        f"{t.logger_handedness}-handed, so the table comes out mirror-imaged (sides or the "
        "targets' order reversed): swap two axes or flip one axis's sign"
    ]
