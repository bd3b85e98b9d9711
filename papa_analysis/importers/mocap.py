"""Readers for motion-capture exports: C3D, OptiTrack Motive CSV and Vicon Nexus CSV.

Each reader turns one export into a flat table the mapped import reads like any log:
``Frame``, ``Time`` (seconds from the file's first frame) and, for every marker or rigid
body, ``<name>/X``, ``<name>/Y``, ``<name>/Z`` in the file's own units and axes (the mapping's
``[transform]`` converts them). A sample the system lost (an empty cell, a C3D residual
below 0) is a missing value. ``[points.<name>] marker = "<name>"`` picks the three columns.
"""

from __future__ import annotations

import csv
import io
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError

#: Length unit names the exports use, as ``[transform] units``.
UNIT_NAMES = {
    "meters": "m",
    "m": "m",
    "centimeters": "cm",
    "cm": "cm",
    "millimeters": "mm",
    "mm": "mm",
}


def read_mocap(path: Path, fmt: str) -> tuple[pd.DataFrame, str | None]:
    """``(table, unit)`` of one export of format ``fmt`` (``"motive"``, ``"vicon"``, ``"c3d"``).

    ``unit`` is the length unit the file declares (``"m"``, ``"cm"``, ``"mm"``), None when it
    declares none.

    Examples
    --------
    >>> table, unit = read_mocap(Path("tests/importers/data/mocap/S02_B1_T01.c3d"), "c3d")
    >>> unit, list(table.columns[:3])
    ('mm', ['Frame', 'Time', 'RHandA/X'])
    """
    readers = {"motive": _read_motive, "vicon": _read_vicon, "c3d": _read_c3d}
    return readers[fmt](path)


def _table(frame: np.ndarray, rate: float, names: list[str], xyz: np.ndarray) -> pd.DataFrame:
    """The flat table: ``xyz`` is ``(frames, markers, 3)``."""
    columns: dict[str, np.ndarray] = {
        "Frame": frame.astype("float64"),
        "Time": (frame - frame[0]) / rate if frame.size else frame.astype("float64"),
    }
    for k, name in enumerate(names):
        for a, axis in enumerate("XYZ"):
            columns[f"{name}/{axis}"] = xyz[:, k, a].astype("float64")
    return pd.DataFrame(columns)


def _read_c3d(path: Path) -> tuple[pd.DataFrame, str | None]:
    import c3d

    try:
        with path.open("rb") as handle, warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the reader warns about files without analog data
            reader = c3d.Reader(handle)
            names = [str(n).strip() for n in reader.point_labels]
            rate = float(reader.point_rate)
            unit = reader.get("POINT:UNITS")
            unit_text = unit.string_value.strip().lower() if unit is not None else ""
            numbers, points = [], []
            for number, frame_points, _analog in reader.read_frames(copy=True):
                numbers.append(number)
                points.append(frame_points)
    except (OSError, ValueError, KeyError, AttributeError, TypeError, AssertionError) as exc:
        # the reader checks a file's layout with assert
        raise InputError(f"{path}: not a readable C3D file: {exc}") from None
    if not points:
        raise InputError(f"{path}: the C3D file holds no frames")
    data = np.stack(points).astype("float64")
    xyz = data[:, :, :3]
    xyz[data[:, :, 3] < 0] = np.nan  # residual -1: the point was not seen
    return _table(np.asarray(numbers, dtype="float64"), rate, names, xyz), UNIT_NAMES.get(unit_text)


def _rows(path: Path) -> list[list[str]]:
    try:
        text = path.read_text(encoding="utf-8-sig")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot be read: {exc}") from None
    return list(csv.reader(io.StringIO(text)))


def _numbers(path: Path, rows: list[list[str]], first_row: int, width: int) -> np.ndarray:
    """The data block as floats (empty cells missing); names the first cell that is no number."""
    body = [r + [""] * (width - len(r)) for r in rows]
    try:
        table = pd.DataFrame([r[:width] for r in body], dtype=str)
        return table.replace("", np.nan).astype("float64").to_numpy()
    except ValueError:
        for i, r in enumerate(body):
            for j, cell in enumerate(r[:width]):
                try:
                    float(cell or "nan")
                except ValueError:
                    raise InputError(
                        f"{path}: row {first_row + i}, column {j + 1} holds {cell!r}, not a number"
                    ) from None
        raise


def _read_motive(path: Path) -> tuple[pd.DataFrame, str | None]:
    rows = _rows(path)
    if not rows or not rows[0] or rows[0][0] != "Format Version":
        raise InputError(
            f"{path}: not an OptiTrack Motive CSV export (its first cell is not 'Format "
            'Version\'); for a plain CSV set [file] format = "csv"'
        )
    meta = dict(zip(rows[0][0::2], rows[0][1::2], strict=False))
    try:
        axis_row = next(i for i, r in enumerate(rows) if r and r[0] == "Frame")
    except StopIteration:
        raise InputError(f"{path}: the Motive header has no 'Frame' row") from None
    labelled = {r[1]: r for r in rows[1:axis_row] if len(r) > 1 and r[1] in ("Type", "Name")}
    if "Name" not in labelled:
        raise InputError(f"{path}: the Motive header has no 'Name' row")
    names, kinds, axes = labelled["Name"], rows[axis_row - 1], rows[axis_row]
    chosen: dict[str, dict[str, int]] = {}
    for j, axis in enumerate(axes):
        if j < 2 or axis not in ("X", "Y", "Z") or j >= len(kinds) or kinds[j] != "Position":
            continue
        chosen.setdefault(names[j], {}).setdefault(axis, j)
    marker_names = [n for n, cols in chosen.items() if len(cols) == 3]
    data = _numbers(path, rows[axis_row + 1 :], axis_row + 2, len(axes))
    data = data[~np.isnan(data[:, 0])]
    xyz = np.stack(
        [np.column_stack([data[:, chosen[n][a]] for a in "XYZ"]) for n in marker_names], axis=1
    )
    rate = float(meta.get("Export Frame Rate") or meta.get("Capture Frame Rate") or "nan")
    if not np.isfinite(rate) or rate <= 0:
        raise InputError(f"{path}: the Motive header gives no 'Export Frame Rate'")
    table = _table(data[:, 0], rate, marker_names, xyz)
    table["Time"] = data[:, 1]  # Motive logs each frame's own time
    return table, UNIT_NAMES.get(meta.get("Length Units", "").strip().lower())


def _read_vicon(path: Path) -> tuple[pd.DataFrame, str | None]:
    rows = _rows(path)
    try:
        start = next(i for i, r in enumerate(rows) if r and r[0].strip() == "Trajectories")
    except StopIteration:
        raise InputError(
            f"{path}: no 'Trajectories' section: not a Vicon Nexus CSV export of marker "
            "trajectories"
        ) from None
    try:
        rate = float(rows[start + 1][0])
        labels, axes, units = rows[start + 2], rows[start + 3], rows[start + 4]
    except (IndexError, ValueError):
        raise InputError(
            f"{path}: the Trajectories header must be: the rate, the marker names, "
            "'Frame,Sub Frame,X,Y,Z,...', the units"
        ) from None
    if axes[:2] != ["Frame", "Sub Frame"]:
        raise InputError(
            f"{path}: row {start + 4} must start with 'Frame,Sub Frame', got {axes[:2]}"
        )
    names, current = [], ""
    for j in range(2, len(axes)):
        current = labels[j].strip() if j < len(labels) and labels[j].strip() else current
        names.append(current)
    end = next(
        (i for i in range(start + 5, len(rows)) if not rows[i] or not rows[i][0].strip()),
        len(rows),
    )
    data = _numbers(path, rows[start + 5 : end], start + 6, len(axes))
    marker_names = list(dict.fromkeys(names))
    xyz = np.stack(
        [
            np.column_stack([data[:, 2 + names.index(n) + a] for a in range(3)])
            for n in marker_names
        ],
        axis=1,
    )
    unit = units[2].strip().lower() if len(units) > 2 else ""
    return _table(data[:, 0], rate, marker_names, xyz), UNIT_NAMES.get(unit)
