"""BIDS motion (BIDS 1.9): export a dataset's frames, and read them back exactly.

One recording per session and block: ``sub-<session>/motion/sub-<session>_task-<task>_
tracksys-<tracksys>_run-<block>_motion.tsv`` (no header row; one column per channel),
``..._channels.tsv`` (``name, component, type, tracked_point, units`` and a description)
and ``..._motion.json`` (``TaskName``, ``TrackingSystemName``, ``SamplingFrequency``, ...).
Sample times are the ``LATENCY`` channel (seconds on the block's clock, which starts at
the recording's onset), so uneven sampling survives; the trial number and who holds the
disc are ``MISC`` channels. Values are written with Python's shortest round-trip float
representation, so import returns the frames exactly. The other tables travel beside the
recordings in ``papa/`` (listed in ``.bidsignore``).
"""

from __future__ import annotations

import json
import re
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.csv as pacsv

from papa_analysis import __version__
from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.importers.mapping import LENGTH_UNITS, closest
from papa_analysis.inputs import is_finite_number
from papa_analysis.io.checks import coerce_table
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.paths import as_path
from papa_analysis.io.problems import DatasetError
from papa_analysis.schema import TABLES, table_schema

BIDS_VERSION = "1.9.0"
CHANNEL_COLUMNS = ("name", "component", "type", "tracked_point", "units")
HOLDER_CODE = {"A": 1, "B": 2}
NA = "n/a"
_LABEL = re.compile(r"^[A-Za-z0-9]+$")
_ENTITY = re.compile(r"(?:^|_)([a-z]+)-([A-Za-z0-9]+)")
#: Length units a BIDS channel may use ("vm" = virtual metres of a VR scene).
BIDS_LENGTH_UNITS = {**LENGTH_UNITS, "vm": 1.0}


def bids_label(value: str) -> str:
    """A BIDS entity label for ``value``: its letters and digits only.

    Examples
    --------
    >>> bids_label("hhi_01")
    'hhi01'
    """
    label = re.sub(r"[^A-Za-z0-9]", "", str(value))
    if not label:
        raise InputError(f"{value!r} has no letter or digit to make a BIDS label from")
    return label


def export_bids(
    dataset: Dataset,
    path: str | Path,
    *,
    task: str = "pickandplace",
    tracksys: str = "papa",
    overwrite: bool = False,
) -> Path:
    """Write ``dataset`` as a BIDS motion dataset (see the module docstring).

    Parameters
    ----------
    dataset : Dataset
        The dataset. Within each block every point must be sampled at the same times (one
        row per sample for all channels), and times must increase across the block's
        trials (the block clock).
    path : str or Path
        Folder to create. Output is written to a temporary folder beside it and moved into
        place when complete.
    task, tracksys : str
        BIDS ``task`` and ``tracksys`` labels (letters and digits).
    overwrite : bool
        Replace an existing folder.

    Returns
    -------
    Path
        The folder written.

    Raises
    ------
    InputError
        If a label is not alphanumeric, two sessions share a BIDS label, the folder exists
        and ``overwrite`` is false, or a block's points are not sampled together.

    Examples
    --------
    >>> import tempfile
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> out = export_bids(ds, tempfile.mkdtemp() + "/bids")
    >>> sorted(p.name.split("_")[-1] for p in (out / "sub-S01" / "motion").iterdir())[:3]
    ['channels.tsv', 'channels.tsv', 'motion.json']
    """
    for name, label in (("task", task), ("tracksys", tracksys)):
        if not _LABEL.match(label):
            raise InputError(f"export_bids: {name} must be letters and digits, got {label!r}")
    if not isinstance(dataset, Dataset):
        raise InputError(f"export_bids: expected a Dataset, got {type(dataset).__name__}")
    target = as_path(path, "BIDS folder")
    if target.exists() and not overwrite:
        raise InputError(f"export_bids: {target} exists; pass overwrite=True to replace it")
    labels = _session_labels(dataset.sessions)
    recordings = list(_recordings(dataset.frames))
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}-", dir=target.parent))
    try:
        _write_description(tmp, dataset)
        for (session, block), frames in recordings:
            _write_recording(tmp, labels[session], session, block, frames, dataset, task, tracksys)
        _write_tables(tmp, dataset, labels)
        if target.exists():
            shutil.rmtree(target)
        tmp.rename(target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return target


def _session_labels(sessions: pd.DataFrame) -> dict[str, str]:
    labels: dict[str, str] = {}
    for session in sessions["session_id"].astype(str):
        label = bids_label(session)
        clash = [s for s, lab in labels.items() if lab == label]
        if clash:
            raise InputError(
                f"export_bids: sessions {clash[0]!r} and {session!r} both become BIDS "
                f"subject label {label!r} (BIDS labels are letters and digits only)"
            )
        labels[session] = label
    return labels


def _recordings(frames: pd.DataFrame):
    """Yield ((session, block), wide frames) per block: one row per sample, points side by side."""
    f = frames.assign(
        session_id=frames["session_id"].astype(str), point=frames["point"].astype(str)
    )
    for (session, block), part in f.groupby(["session_id", "block"], sort=True):
        part = part.sort_values(["point", "trial", "time"], kind="stable")
        points = sorted(part["point"].unique())
        first = part[part["point"] == points[0]]
        base_t, base_trial = first["time"].to_numpy(), first["trial"].to_numpy()
        for point in points[1:]:
            other = part[part["point"] == point]
            if not (
                len(other) == len(first)
                and np.array_equal(other["time"].to_numpy(), base_t)
                and np.array_equal(other["trial"].to_numpy(), base_trial)
            ):
                raise InputError(
                    f"export_bids: session {session!r} block {block}: point {point!r} is not "
                    f"sampled at the same times as {points[0]!r}; a BIDS motion file has one "
                    "row per sample for every channel"
                )
        if not np.all(np.diff(base_t) > 0):
            raise InputError(
                f"export_bids: session {session!r} block {block}: times do not increase "
                "across the block's trials; the LATENCY channel needs one clock per block"
            )
        yield (session, int(block)), {p: part[part["point"] == p] for p in points}


def _write_description(root: Path, dataset: Dataset) -> None:
    description = {
        "Name": dataset.meta.name,
        "BIDSVersion": BIDS_VERSION,
        "DatasetType": "raw",
        "GeneratedBy": [{"Name": "papa-analysis", "Version": __version__}],
    }
    (root / "dataset_description.json").write_text(json.dumps(description, indent=2) + "\n")
    (root / ".bidsignore").write_text("papa/\n")
    (root / "README").write_text(
        f"{dataset.meta.name}: two-person pick-and-place recordings exported by "
        "papa-analysis.\nOne subject per session (a pair of actors), one run per block; "
        "positions in metres in the table frame (see papa/meta.json for the geometry).\n"
    )


def _write_recording(
    root: Path,
    label: str,
    session: str,
    block: int,
    points: dict[str, pd.DataFrame],
    dataset: Dataset,
    task: str,
    tracksys: str,
) -> None:
    folder = root / f"sub-{label}" / "motion"
    folder.mkdir(parents=True, exist_ok=True)
    stem = f"sub-{label}_task-{task}_tracksys-{tracksys}_run-{block}"
    first = next(iter(points.values()))
    columns: dict[str, Any] = {
        "latency": first["time"].to_numpy(dtype="float64"),
        "trial": first["trial"].to_numpy(dtype="int64"),
    }
    channels = [
        ("latency", NA, "LATENCY", NA, "s", "sample time on the block's clock"),
        ("trial", NA, "MISC", NA, NA, "trial number within the block"),
    ]
    for point, part in points.items():
        for axis in ("x", "y", "z"):
            values = (
                part[axis].to_numpy(dtype="float64", na_value=np.nan)
                if axis in part.columns
                else np.full(len(part), np.nan)
            )
            columns[f"{point}_{axis}"] = values
            channels.append((f"{point}_{axis}", axis, "POS", point, "m", "table frame"))
    for point, part in points.items():
        if "holder" not in part.columns or not part["holder"].notna().any():
            continue
        codes = part["holder"].astype(object).map(HOLDER_CODE)
        columns[f"{point}_holder"] = pd.array(codes, dtype="Int64").to_numpy(
            dtype="float64", na_value=np.nan
        )
        channels.append(
            (
                f"{point}_holder",
                NA,
                "MISC",
                point,
                NA,
                "side holding the disc at this sample: 1 = A, 2 = B, n/a = nobody",
            )
        )
    # Arrow formats doubles with the shortest text that reads back to the same value
    table = pa.table({k: pa.array(v, from_pandas=True) for k, v in columns.items()})
    pacsv.write_csv(
        table,
        folder / f"{stem}_motion.tsv",
        pacsv.WriteOptions(
            include_header=False, delimiter="\t", null_string=NA, quoting_style="none"
        ),
    )
    pd.DataFrame(channels, columns=[*CHANNEL_COLUMNS, "description"]).to_csv(
        folder / f"{stem}_channels.tsv", sep="\t", index=False
    )
    times = columns["latency"]
    duration = float(times[-1] - times[0]) if times.size else 0.0
    kinds = [c[2] for c in channels]
    sidecar = {
        "TaskName": task,
        "TrackingSystemName": tracksys,
        "SamplingFrequency": dataset.meta.nominal_rate_hz,
        "SamplingFrequencyEffective": (times.size - 1) / duration if duration > 0 else NA,
        "RecordingDuration": duration,
        "MotionChannelCount": len(channels),
        "POSChannelCount": kinds.count("POS"),
        "MISCChannelCount": kinds.count("MISC"),
        "LATENCYChannelCount": kinds.count("LATENCY"),
        "TrackedPointsCount": len(points),
        "MissingValues": NA,
        "PapaAnalysis": {"session_id": session, "block": block},
    }
    (folder / f"{stem}_motion.json").write_text(json.dumps(sidecar, indent=2) + "\n")


def _write_tables(root: Path, dataset: Dataset, labels: dict[str, str]) -> None:
    sessions = dataset.sessions.astype({"session_id": str})
    pd.DataFrame(
        {
            "participant_id": [f"sub-{labels[s]}" for s in sessions["session_id"]],
            "session_id": sessions["session_id"],
            "condition": sessions["condition"].astype(str),
        }
    ).to_csv(root / "participants.tsv", sep="\t", index=False)
    papa = root / "papa"
    papa.mkdir()
    for name, table in dataset.tables().items():
        if name != "frames":
            table.to_csv(papa / f"{name}.tsv", sep="\t", index=False, na_rep=NA)
    meta = {"name": dataset.meta.name, **dataset.meta.to_dict()}
    (papa / "meta.json").write_text(json.dumps(meta, indent=2) + "\n")


def read_bids_frames(path: str | Path, *, points: dict[str, str] | None = None) -> pd.DataFrame:
    """Read every ``*_motion.tsv`` under ``path`` into a frames table.

    Parameters
    ----------
    path : str or Path
        A BIDS dataset folder (searched recursively).
    points : dict, optional
        ``tracked_point`` in the channels file -> frames point name (``hand_A``, ``disc``,
        ``extra_<name>``, ...). When given, only these tracked points are read; by default
        every POS tracked point must already be a valid point name.

    Returns
    -------
    pandas.DataFrame
        Frames table: ``session_id`` (the sidecar's ``PapaAnalysis.session_id``, else the
        ``sub`` label, with ``-<ses>`` when a session entity is present), ``block`` (the
        sidecar's, else the ``run`` index, else 1), ``trial`` (the ``trial`` MISC channel,
        else 1), ``time`` (the ``LATENCY`` channel, else sample index / SamplingFrequency),
        ``point``, ``x, y, z`` in metres (converted from the channel units) and ``holder``.

    Raises
    ------
    InputError
        If a sidecar or channels file is missing or malformed, a channels file lacks a
        required column, the data's column count differs from the channels, or a tracked
        point has no valid name.

    Examples
    --------
    >>> import tempfile
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> frames = read_bids_frames(export_bids(ds, tempfile.mkdtemp() + "/bids"))
    >>> len(frames) == len(ds.frames)
    True
    """
    root = as_path(path, "BIDS folder")
    if not root.is_dir():
        raise InputError(f"BIDS folder {root} does not exist")
    files = sorted(root.rglob("*_motion.tsv"))
    if not files:
        raise InputError(f"{root}: no *_motion.tsv file found")
    parts = [_read_recording(f, points) for f in files]
    return pd.concat(parts, ignore_index=True)


def _companion(motion: Path, suffix: str) -> Path:
    other = motion.with_name(motion.name.removesuffix("_motion.tsv") + suffix)
    if not other.is_file():
        raise InputError(f"{motion}: its {suffix.lstrip('_')} file {other.name} is missing")
    return other


def _read_recording(motion: Path, points: dict[str, str] | None) -> pd.DataFrame:
    """The frames of one BIDS motion recording: its sidecar, channels and samples."""
    sidecar_path = _companion(motion, "_motion.json")
    try:
        sidecar = json.loads(sidecar_path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise InputError(f"{sidecar_path}: not valid JSON: {exc}") from None
    channels_path = _companion(motion, "_channels.tsv")
    channels = _read_channels(channels_path)
    data = _read_samples(motion, channels, channels_path)
    session, block = _session_and_block(motion, sidecar)
    n = len(data)
    keys = {
        "session_id": session,
        "block": block,
        "trial": (
            data["trial"].to_numpy().astype("int64")
            if "trial" in data.columns
            else np.ones(n, dtype="int64")
        ),
        "time": _sample_times(data, channels, sidecar, sidecar_path),
    }
    pos = channels[channels["type"].str.upper() == "POS"]
    out = []
    for tracked, group in pos.groupby("tracked_point", sort=False):
        name = _point_name(tracked, points, channels_path)
        if name is not None:
            xyz = _positions(group, data, channels_path)
            holder = _holder(data, f"{tracked}_holder")
            out.append(pd.DataFrame({**keys, "point": name, **xyz, "holder": holder}))
    if not out:
        raise InputError(f"{channels_path}: no POS channel of a selected tracked point")
    return pd.concat(out, ignore_index=True)


def _read_channels(channels_path: Path) -> pd.DataFrame:
    channels = pd.read_csv(channels_path, sep="\t", dtype=str, keep_default_na=False)
    missing = [c for c in CHANNEL_COLUMNS if c not in channels.columns]
    if missing:
        found = [str(c) for c in channels.columns]
        hints = "".join(closest(m, found) for m in missing)
        raise InputError(
            f"{channels_path}: lacks the required column(s) {missing}{hints}; it has {found}"
        )
    return channels


def _read_samples(motion: Path, channels: pd.DataFrame, channels_path: Path) -> pd.DataFrame:
    data = pd.read_csv(
        motion,
        sep="\t",
        header=None,
        na_values=[NA],
        keep_default_na=False,
        dtype="float64",
    )
    if data.shape[1] != len(channels):
        raise InputError(
            f"{motion}: {data.shape[1]} data columns but {channels_path.name} describes "
            f"{len(channels)} channels (a motion file has no header row, one column per channel)"
        )
    data.columns = channels["name"].tolist()
    return data


def _session_and_block(motion: Path, sidecar: dict[str, Any]) -> tuple[str, int]:
    """Session and block from the sidecar's PapaAnalysis entry, else the file name's
    ``sub``/``ses``/``run`` entities."""
    entities = dict(_ENTITY.findall(motion.name))
    papa = sidecar.get("PapaAnalysis", {})
    session = papa.get("session_id") or (
        entities.get("sub", "") + (f"-{entities['ses']}" if "ses" in entities else "")
    )
    return session, int(papa.get("block") or entities.get("run", 1))


def _sample_times(
    data: pd.DataFrame, channels: pd.DataFrame, sidecar: dict[str, Any], sidecar_path: Path
) -> np.ndarray:
    """The LATENCY channel, or sample number / SamplingFrequency when there is none."""
    latency = channels.loc[channels["type"].str.upper() == "LATENCY", "name"].tolist()
    if latency:
        return data[latency[0]].to_numpy()
    rate = sidecar.get("SamplingFrequency")
    if not (is_finite_number(rate) and rate > 0):
        raise InputError(
            f"{sidecar_path}: SamplingFrequency must be a positive number when there is "
            f"no LATENCY channel, got {rate!r}"
        )
    return np.arange(len(data)) / float(rate)


def _positions(
    group: pd.DataFrame, data: pd.DataFrame, channels_path: Path
) -> dict[str, np.ndarray]:
    """x, y, z of one tracked point in metres (NaN for an axis it has no channel for)."""
    xyz = {}
    for axis in ("x", "y", "z"):
        row = group[group["component"] == axis]
        if row.empty:
            xyz[axis] = np.full(len(data), np.nan)
            continue
        unit = row["units"].iloc[0]
        if unit not in BIDS_LENGTH_UNITS:
            raise InputError(
                f"{channels_path}: channel {row['name'].iloc[0]!r} has units {unit!r}; "
                f"expected one of {sorted(BIDS_LENGTH_UNITS)}"
            )
        xyz[axis] = data[row["name"].iloc[0]].to_numpy() * BIDS_LENGTH_UNITS[unit]
    return xyz


def _holder(data: pd.DataFrame, column: str) -> np.ndarray:
    """Who holds the disc per sample (codes 1 = A, 2 = B), None where unknown or absent."""
    holder = np.full(len(data), None, dtype=object)
    if column in data.columns:
        codes = data[column].to_numpy()
        holder[codes == 1] = "A"
        holder[codes == 2] = "B"
    return holder


def _point_name(tracked: str, points: dict[str, str] | None, where: Path) -> str | None:
    pattern = re.compile(table_schema("frames").field("point").pattern or ".*")
    if points is not None:
        if tracked not in points:
            return None
        name = points[tracked]
    else:
        name = tracked
    if not pattern.fullmatch(name):
        raise InputError(
            f"{where}: tracked point {tracked!r} maps to {name!r}, not a frames point name "
            "(hand_A, hand_B, disc, head_A, head_B, extra_<name>); pass points={...}"
        )
    return name


def import_bids(path: str | Path) -> Dataset:
    """Read a BIDS motion dataset written by :func:`export_bids` back into a Dataset.

    Parameters
    ----------
    path : str or Path
        The BIDS folder; it must hold the ``papa/`` tables that :func:`export_bids` writes.
        For other BIDS motion data, read the frames with :func:`read_bids_frames` and build
        the other tables.

    Returns
    -------
    Dataset

    Raises
    ------
    InputError
        If ``papa/`` is missing or a file is malformed.
    DatasetError
        If a table does not satisfy its schema.

    Examples
    --------
    >>> import tempfile
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> back = import_bids(export_bids(ds, tempfile.mkdtemp() + "/bids"))
    >>> back.meta.name, len(back.trials)
    ('example-dataset', 12)
    """
    root = as_path(path, "BIDS folder")
    papa = root / "papa"
    if not (papa / "meta.json").is_file():
        raise InputError(
            f"{root}: no papa/meta.json, so this is not a papa-analysis BIDS export; read "
            "its frames with read_bids_frames(path, points=...) and build the other tables"
        )
    meta = _read_meta(papa / "meta.json")
    tables: dict[str, pd.DataFrame] = {}
    problems = []
    for name in TABLES:
        file = papa / f"{name}.tsv"
        if name == "frames" or not file.is_file():
            continue
        raw = pd.read_csv(file, sep="\t", dtype=str, keep_default_na=False)
        raw = raw.replace(NA, "")
        typed, found = coerce_table(raw, table_schema(name), f"papa/{file.name}")
        problems += found
        tables[name] = typed
    if any(p.severity == "error" for p in problems):
        raise DatasetError(str(root), problems)
    absent = [t for t in ("participants", "sessions", "blocks", "trials") if t not in tables]
    if absent:
        raise InputError(f"{root}: papa/ lacks the table(s) {absent}")
    return Dataset(
        participants=tables["participants"],
        sessions=tables["sessions"],
        blocks=tables["blocks"],
        trials=tables["trials"],
        frames=read_bids_frames(root),
        questionnaire=tables.get("questionnaire"),
        meta=meta,
    )


def _read_meta(path: Path) -> DatasetMeta:
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
        return DatasetMeta(
            name=str(raw["name"]),
            geometry=TaskGeometry.from_dict(raw["geometry"], where=f"{path} geometry"),
            nominal_rate_hz=float(raw["sampling"]["nominal_rate_hz"]),
            evenly_spaced=bool(raw["sampling"].get("evenly_spaced", False)),
            simulated=bool(raw["simulated"]),
            provenance=dict(raw.get("provenance", {})),
            schema_version=str(raw["schema_version"]),
        )
    except (UnicodeDecodeError, json.JSONDecodeError, KeyError, TypeError, ValueError) as exc:
        raise InputError(f"{path}: malformed papa metadata: {exc!r}") from None
