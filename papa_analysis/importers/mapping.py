"""Mapping files (TOML): how a lab's wide per-frame log becomes a papa-analysis dataset.

A mapping is data, never code: it is parsed with :mod:`tomllib` and every key is checked.
``docs/importing.md`` describes each section; ``examples/mappings/unity.toml`` is a
commented example. Every error names the mapping file, the section and the key.
"""

from __future__ import annotations

import difflib
import re
import tomllib
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, NoReturn

import numpy as np

from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.inputs import is_finite_number, is_integer
from papa_analysis.io.paths import as_path
from papa_analysis.schema import table_schema

#: Seconds per unit of the time column.
TIME_UNITS: dict[str, float] = {"s": 1.0, "ms": 1e-3}
#: Metres per unit of the logged coordinates.
LENGTH_UNITS: dict[str, float] = {"m": 1.0, "cm": 0.01, "mm": 0.001}
#: Ids a mapping must say how to find.
ID_FIELDS: tuple[str, ...] = ("session", "block", "trial", "actor_A", "actor_B", "condition")
#: Ids a mapping may leave out (a one-person task has no actor on side B).
OPTIONAL_IDS: frozenset[str] = frozenset({"actor_B"})
#: Log formats ``[file] format`` reads: delimited text, or a motion-capture export whose
#: reader (``importers.mocap``) names columns ``<marker>/X``, ``/Y``, ``/Z`` beside ``Time``.
FORMATS: tuple[str, ...] = ("csv", "motive", "vicon", "c3d")
#: What ``[time] duplicates`` does with a repeated time stamp within a trial.
DUPLICATE_POLICIES: tuple[str, ...] = ("error", "keep-first", "keep-last")
#: Ids that are integers (block and trial numbers).
INTEGER_IDS: frozenset[str] = frozenset({"block", "trial"})
#: Point names of the task (any other point is ``extra_<name>``).
KNOWN_POINTS: tuple[str, ...] = ("hand_A", "hand_B", "disc", "head_A", "head_B")
#: Trials columns read from the disc's track instead of a column.
FROM_DISC_TRACK: frozenset[str] = frozenset({"disc_x", "disc_y", "release_x", "release_y"})

SECTIONS = {
    "dataset": {"name", "nominal_rate_hz", "practice_blocks", "check_ranges"},
    "file": {"delimiter", "comment", "decimal", "format", "join"},
    "time": {"column", "unit", "rate_hz", "restarts", "duplicates"},
    "ids": set(ID_FIELDS),
    "points": None,
    "transform": {"units", "x", "y", "z", "origin", "scale", "logger_handedness"},
    "holder": {"column", "A", "B", "none"},
    "trials": None,
    "participants": {"file", "columns", "values", "length_unit"},
    "geometry": None,
}


def closest(name: str, candidates: list[str] | set[str] | tuple[str, ...]) -> str:
    """``" (closest: 'a', 'b')"`` for names like ``name`` among ``candidates``, else ``""``.

    Names equal but for case come first, then :func:`difflib.get_close_matches` (at most
    three in all).

    Examples
    --------
    >>> closest("HandA_X", ["Time", "HandA_x", "HandB_x"])
    " (closest: 'HandA_x', 'HandB_x')"
    """
    pool = [str(c) for c in candidates]
    same_case = [c for c in pool if c.lower() == name.lower()]
    fuzzy = difflib.get_close_matches(name, pool, n=3, cutoff=0.5)
    hits = list(dict.fromkeys([*same_case, *fuzzy]))[:3]
    return f" (closest: {', '.join(repr(h) for h in hits)})" if hits else ""


@dataclass(frozen=True)
class Source:
    """Where a value comes from: a column, a regular expression on the file name, a constant.

    Attributes
    ----------
    column : str or None
        Column of the log holding the value on every row.
    pattern : re.Pattern or None
        Searched in the log's file name (not its folder); its single group is the value.
    value : object
        A constant.
    offset : int
        Added to integer ids (for loggers that count blocks or trials from 0).
    where : str
        ``"[ids] session"``-style location in the mapping, for messages.
    """

    column: str | None = None
    pattern: re.Pattern[str] | None = None
    value: Any = None
    offset: int = 0
    where: str = ""

    def from_name(self, filename: str, mapping_path: Path) -> str:
        """The value the pattern captures in ``filename``."""
        assert self.pattern is not None
        hit = self.pattern.search(filename)
        if hit is None:
            raise InputError(
                f"{filename}: the file name does not match {self.where} filename pattern "
                f"{self.pattern.pattern!r} of mapping {mapping_path}"
            )
        return hit.group(1)


@dataclass(frozen=True)
class PointColumns:
    """Logged columns of one tracked point (``z`` None for 2-D loggers).

    ``file`` (a regular expression on file names) says the point is logged in files of its
    own; ``occluded`` names a column and the text in it that marks a lost sample.
    """

    name: str
    x: str
    y: str
    z: str | None = None
    file: re.Pattern[str] | None = None
    occluded: tuple[str, tuple[str, ...]] | None = None

    @property
    def coordinates(self) -> list[str]:
        """The logged coordinate columns, x, y and (when logged) z."""
        return [c for c in (self.x, self.y, self.z) if c]


@dataclass(frozen=True)
class Transform:
    """Logger world frame to table frame: ``table[k] = sign_k * f * (logged[axis_k] - origin)``.

    ``f`` is the unit's size in metres times ``scale``; ``axes[k] = (axis_k, sign_k)`` says
    which logged axis (0 = x, 1 = y, 2 = z) and sign give table axis ``k``.

    Examples
    --------
    >>> t = Transform(axes=((0, 1.0), (2, 1.0), (1, 1.0)), origin=(0.0, 1.0, 0.0), units="cm")
    >>> t.apply(np.array([[10.0, 101.0, 20.0]])).round(6).tolist()
    [[0.1, 0.2, 1.0]]
    """

    axes: tuple[tuple[int, float], ...] = ((0, 1.0), (1, 1.0), (2, 1.0))
    origin: tuple[float, float, float] = (0.0, 0.0, 0.0)
    units: str = "m"
    scale: float = 1.0
    logger_handedness: str | None = None

    @property
    def handedness(self) -> str:
        """``"right"`` when the axes keep a frame's handedness, ``"left"`` when they mirror it.

        The table frame is right-handed, so a right-handed logger needs a mapping that keeps
        handedness and a left-handed one (Unity) a mapping that mirrors it.
        """
        matrix = np.zeros((3, 3))
        for k, (axis, sign) in enumerate(self.axes):
            matrix[k, axis] = sign
        return "right" if np.linalg.det(matrix) > 0 else "left"

    @property
    def factor(self) -> float:
        """Metres per logged unit (unit size times ``scale``)."""
        return LENGTH_UNITS[self.units] * self.scale

    def apply(self, logged: np.ndarray) -> np.ndarray:
        """Table coordinates of an ``(n, 3)`` array of logged coordinates."""
        out = np.empty_like(logged, dtype="float64")
        for k, (axis, sign) in enumerate(self.axes):
            out[:, k] = sign * self.factor * (logged[:, axis] - self.origin[axis])
        return out

    def invert(self, table: np.ndarray) -> np.ndarray:
        """Logged coordinates of an ``(n, 3)`` array of table coordinates."""
        out = np.empty_like(table, dtype="float64")
        for k, (axis, sign) in enumerate(self.axes):
            out[:, axis] = table[:, k] / (sign * self.factor) + self.origin[axis]
        return out


@dataclass(frozen=True)
class HolderColumn:
    """A per-frame column naming who holds the disc; ``values`` maps its text to A, B or None."""

    column: str
    values: dict[str, str | None]


@dataclass(frozen=True)
class TrialField:
    """How one trials column is found.

    ``column`` with ``when``: the time of the trial's first row where the column reads
    ``when`` (an event flag). ``column`` alone: the trial's one non-empty value (after
    ``map``, which translates logged text to the schema's values). ``value``: a constant.
    """

    name: str
    column: str | None = None
    when: str | None = None
    map: dict[str, Any] | None = None
    value: Any = None


@dataclass(frozen=True)
class ParticipantsFile:
    """The participants table: a CSV file, renamed and completed as the mapping says.

    Without a file (no ``[participants]`` section, or one without ``file``) the table is one
    row per actor named in the logs, with the mapping's ``values`` (``kind`` defaults to
    ``human``) and no body measurements; the analyses that need them say so.
    """

    path: Path | None
    columns: dict[str, str] = field(default_factory=dict)
    values: dict[str, Any] = field(default_factory=dict)
    length_unit: str = "m"


@dataclass(frozen=True)
class Mapping:
    """A parsed, checked mapping file (see ``docs/importing.md``)."""

    path: Path
    name: str
    time_column: str | None
    time_unit: str
    ids: dict[str, Source]
    points: tuple[PointColumns, ...]
    transform: Transform
    participants: ParticipantsFile
    trial_fields: tuple[TrialField, ...] = ()
    holder: HolderColumn | None = None
    delimiter: str = ","
    comment: str | None = None
    practice_blocks: tuple[int, ...] = ()
    nominal_rate_hz: float | None = None
    geometry: TaskGeometry = field(default_factory=TaskGeometry)
    check_ranges: bool = True
    decimal: str = "."
    format: str = "csv"
    join: str = "row"
    rate_hz: float | None = None
    restarts: bool = False
    duplicates: str = "error"

    def own_points(self) -> tuple[PointColumns, ...]:
        """Points logged in files of their own (``[points.<name>] file``)."""
        return tuple(p for p in self.points if p.file is not None)

    def primary_pattern(self) -> re.Pattern[str] | None:
        """The ``file`` pattern of the files holding ids and time; None: files no point claims.

        When every point has files of its own, the first point's files are the primary ones
        (with every point whose pattern is the same).
        """
        if all(p.file is not None for p in self.points):
            return self.points[0].file
        return None

    def columns(self, points: Sequence[PointColumns] | None = None) -> list[str]:
        """Every column a primary file is read for (all points' by default), in mapping order."""
        chosen = self.points if points is None else points
        cols = [self.time_column] if self.time_column else []
        cols += [s.column for s in self.ids.values() if s.column]
        for p in chosen:
            cols += p.coordinates + ([p.occluded[0]] if p.occluded else [])
        if self.holder:
            cols.append(self.holder.column)
        cols += [f.column for f in self.trial_fields if f.column]
        return list(dict.fromkeys(cols))

    def numeric_columns(self) -> list[str]:
        """Columns read as numbers: time and coordinates."""
        cols = [self.time_column] if self.time_column else []
        for p in self.points:
            cols += p.coordinates
        return list(dict.fromkeys(cols))

    def where(self, column: str) -> str:
        """Which mapping key names ``column`` (for error messages)."""
        if column == self.time_column:
            return "[time] column"
        for name, s in self.ids.items():
            if s.column == column:
                return f"[ids] {name}"
        for p in self.points:
            for axis in ("x", "y", "z"):
                if getattr(p, axis) == column:
                    return f"[points.{p.name}] {axis}"
            if p.occluded and p.occluded[0] == column:
                return f"[points.{p.name}] occluded"
        if self.holder and self.holder.column == column:
            return "[holder] column"
        for f in self.trial_fields:
            if f.column == column:
                return f"[trials.{f.name}] column"
        return "the mapping"


def read_mapping(path: str | Path) -> Mapping:
    """Read and check a TOML mapping file.

    Parameters
    ----------
    path : str or Path
        The mapping file. Relative paths inside it (the participants file) are relative to
        its folder.

    Returns
    -------
    Mapping

    Raises
    ------
    InputError
        If the file cannot be read or parsed, a section or key is unknown (closest names
        are listed), a required key is missing, a value has the wrong type, a regular
        expression is invalid or does not have exactly one group, or the axis transform is
        not a signed permutation.

    Examples
    --------
    >>> m = read_mapping("examples/mappings/unity.toml")
    >>> m.time_column, m.transform.units, [p.name for p in m.points]
    ('Time', 'm', ['hand_A', 'hand_B', 'disc'])
    """
    p = as_path(path, "mapping file")
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise InputError(f"mapping file {p} does not exist") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"mapping file {p} cannot be read: {exc}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise InputError(f"mapping file {p} is not valid TOML: {exc}") from None
    return parse_mapping(data, p)


def parse_mapping(data: dict[str, Any], path: Path) -> Mapping:
    """Check a mapping already parsed from TOML.

    Parameters
    ----------
    data : dict
        The parsed TOML document.
    path : Path
        Where it came from: named in every error, and the folder relative paths start from.

    Returns
    -------
    Mapping

    Raises
    ------
    InputError
        As :func:`read_mapping`.

    Examples
    --------
    >>> import tomllib
    >>> text = open("examples/mappings/unity.toml").read()
    >>> parse_mapping(tomllib.loads(text), Path("unity.toml")).ids["block"].column
    'Block'
    """
    ctx = _Context(path)
    ctx.keys(data, set(SECTIONS), "the top level")
    dataset = ctx.section(data, "dataset", required=True)
    file = ctx.section(data, "file")
    fmt = _choice(ctx, file, "format", "[file]", FORMATS)
    time = ctx.section(data, "time")
    transform = _transform(ctx, ctx.section(data, "transform"))
    name = ctx.string(dataset, "name", "[dataset]", required=True)
    rate = dataset.get("nominal_rate_hz")
    if rate is not None and not (is_finite_number(rate) and rate > 0):
        ctx.fail(f"[dataset] nominal_rate_hz must be a positive number, got {rate!r}")
    practice = dataset.get("practice_blocks", [])
    if not (isinstance(practice, list) and all(is_integer(b) and b >= 1 for b in practice)):
        ctx.fail(f"[dataset] practice_blocks must be a list of block numbers, got {practice!r}")
    check = dataset.get("check_ranges", True)
    if not isinstance(check, bool):
        ctx.fail(f"[dataset] check_ranges must be true or false, got {check!r}")
    unit = ctx.string(time, "unit", "[time]") or "s"
    if unit not in TIME_UNITS:
        ctx.fail(
            f"[time] unit must be one of {sorted(TIME_UNITS)}, got {unit!r}"
            f"{closest(unit, TIME_UNITS)}"
        )
    time_rate = time.get("rate_hz")
    if time_rate is not None and not (is_finite_number(time_rate) and time_rate > 0):
        ctx.fail(f"[time] rate_hz must be a positive number, got {time_rate!r}")
    time_column = ctx.string(time, "column", "[time]")
    if time_column is None and time_rate is None:
        if fmt == "csv":
            ctx.fail(
                "[time] needs column (the time stamp column) or rate_hz (for a log without "
                "one: time = row / rate)"
            )
        time_column = "Time"  # the motion-capture readers give every file a Time column
    restarts = time.get("restarts", False)
    if restarts not in (False, "trial"):
        ctx.fail(
            f'[time] restarts must be "trial" (a clock that restarts every trial), got {restarts!r}'
        )
    delimiter = ctx.string(file, "delimiter", "[file]") or ","
    if len(delimiter) != 1:
        ctx.fail(f"[file] delimiter must be one character, got {delimiter!r}")
    comment = ctx.string(file, "comment", "[file]")
    if comment is not None and len(comment) != 1:
        ctx.fail(f"[file] comment must be one character, got {comment!r}")
    decimal = ctx.string(file, "decimal", "[file]") or "."
    if decimal not in (".", ","):
        ctx.fail(f'[file] decimal must be "." or ",", got {decimal!r}')
    if decimal == delimiter:
        ctx.fail(
            f"[file] decimal and delimiter are both {decimal!r}: a log with decimal commas "
            'separates its fields with ";" or a tab (set [file] delimiter = ";")'
        )
    geometry = TaskGeometry()
    if "geometry" in data:
        geometry = TaskGeometry.from_dict(data["geometry"], where=f"{path}: [geometry]")
    return Mapping(
        path=path,
        name=name,
        time_column=time_column,
        time_unit=unit,
        ids=_ids(ctx, ctx.section(data, "ids", required=True)),
        points=_points(ctx, ctx.section(data, "points", required=True), fmt),
        transform=transform,
        participants=_participants(ctx, ctx.section(data, "participants")),
        trial_fields=_trial_fields(ctx, ctx.section(data, "trials")),
        holder=_holder(ctx, data.get("holder")),
        delimiter=delimiter,
        comment=comment,
        practice_blocks=tuple(int(b) for b in practice),
        nominal_rate_hz=float(rate) if rate is not None else None,
        geometry=geometry,
        check_ranges=check,
        decimal=decimal,
        format=fmt,
        join=_choice(ctx, file, "join", "[file]", ("row", "time")),
        rate_hz=float(time_rate) if time_rate is not None else None,
        restarts=restarts == "trial",
        duplicates=_choice(ctx, time, "duplicates", "[time]", DUPLICATE_POLICIES),
    )


def _choice(
    ctx: _Context, table: dict[str, Any], key: str, where: str, allowed: tuple[str, ...]
) -> str:
    """``table[key]``, one of ``allowed``; the first is the default."""
    value = table.get(key, allowed[0])
    if value not in allowed:
        ctx.fail(
            f"{where} {key} must be one of {list(allowed)}, got {value!r}"
            f"{closest(str(value), allowed)}"
        )
    return value


class _Context:
    """Error helpers that prefix every message with the mapping file."""

    def __init__(self, path: Path) -> None:
        self.path = path

    def fail(self, message: str) -> NoReturn:
        raise InputError(f"mapping {self.path}: {message}")

    def keys(self, table: dict[str, Any], allowed: set[str], where: str) -> None:
        for key in table:
            if key not in allowed:
                self.fail(
                    f"unknown key {key!r} in {where}{closest(key, allowed)}; "
                    f"expected some of {sorted(allowed)}"
                )

    def section(self, data: dict[str, Any], name: str, required: bool = False) -> dict[str, Any]:
        if name not in data:
            if required:
                self.fail(f"section [{name}] is missing")
            return {}
        table = data[name]
        if not isinstance(table, dict):
            self.fail(f"[{name}] must be a table (a [{name}] section), got {table!r}")
        allowed = SECTIONS[name]
        if allowed is not None:
            self.keys(table, allowed, f"[{name}]")
        return table

    def string(
        self, table: dict[str, Any], key: str, where: str, required: bool = False
    ) -> str | None:
        if key not in table:
            if required:
                self.fail(f"{where} {key} is missing")
            return None
        value = table[key]
        if not isinstance(value, str) or not value:
            self.fail(f"{where} {key} must be a non-empty string, got {value!r}")
        return value


def _pattern(ctx: _Context, text: Any, where: str, groups: int = 1) -> re.Pattern[str]:
    if not isinstance(text, str):
        ctx.fail(f"{where} filename must be a regular expression string, got {text!r}")
    try:
        compiled = re.compile(text)
    except re.error as exc:
        ctx.fail(f"{where} filename {text!r} is not a valid regular expression: {exc}")
    if groups == 0:
        return compiled
    if compiled.groups != 1:
        ctx.fail(
            f"{where} filename {text!r} must have exactly one group (...) around the value, "
            f"it has {compiled.groups}"
        )
    return compiled


def _source(ctx: _Context, spec: Any, where: str, integer: bool) -> Source:
    if not isinstance(spec, dict):
        ctx.fail(
            f'{where} must be a table such as {{ column = "..." }}, '
            f'{{ filename = "regex" }} or {{ value = ... }}, got {spec!r}'
        )
    allowed = {"column", "filename", "value"} | ({"offset"} if integer else set())
    ctx.keys(spec, allowed, where)
    given = [k for k in ("column", "filename", "value") if k in spec]
    if len(given) != 1:
        ctx.fail(f"{where} needs exactly one of column, filename, value; got {given or 'none'}")
    offset = spec.get("offset", 0)
    if not is_integer(offset):
        ctx.fail(f"{where} offset must be an integer, got {offset!r}")
    kind = given[0]
    if kind == "column":
        column = spec["column"]
        if not isinstance(column, str) or not column:
            ctx.fail(f"{where} column must be a non-empty string, got {column!r}")
        return Source(column=column, offset=offset, where=where)
    if kind == "filename":
        return Source(pattern=_pattern(ctx, spec["filename"], where), offset=offset, where=where)
    value = spec["value"]
    if integer and not is_integer(value):
        ctx.fail(f"{where} value must be an integer, got {value!r}")
    if not integer and not isinstance(value, str):
        ctx.fail(f"{where} value must be a string, got {value!r}")
    return Source(value=value, offset=offset, where=where)


def _ids(ctx: _Context, table: dict[str, Any]) -> dict[str, Source]:
    missing = [k for k in ID_FIELDS if k not in table and k not in OPTIONAL_IDS]
    if missing:
        ctx.fail(f"[ids] lacks {missing}; each needs a column, a filename pattern or a value")
    return {
        k: _source(ctx, table[k], f"[ids] {k}", k in INTEGER_IDS) for k in ID_FIELDS if k in table
    }


def _points(ctx: _Context, table: dict[str, Any], fmt: str) -> tuple[PointColumns, ...]:
    pattern = re.compile(table_schema("frames").field("point").pattern or ".*")
    out = []
    for name, spec in table.items():
        where = f"[points.{name}]"
        if not pattern.fullmatch(name):
            ctx.fail(
                f"{where}: {name!r} is not a tracked point name; use hand_A, hand_B, "
                f"disc, head_A, head_B or extra_<name>{closest(name, KNOWN_POINTS)}"
            )
        if not isinstance(spec, dict):
            ctx.fail(f"{where} must be a table with x, y (and z) column names")
        ctx.keys(spec, {"x", "y", "z", "marker", "file", "occluded"}, where)
        marker = ctx.string(spec, "marker", where)
        if marker is not None:
            if fmt == "csv" or {"x", "y", "z"} & set(spec):
                ctx.fail(
                    f"{where} marker names a marker or rigid body of a motion-capture export "
                    '([file] format = "motive", "vicon" or "c3d"), instead of x, y, z columns'
                )
            cols = {axis: f"{marker}/{axis.upper()}" for axis in ("x", "y", "z")}
        else:
            cols = {a: ctx.string(spec, a, where, required=a != "z") for a in ("x", "y", "z")}
        file = _pattern(ctx, spec["file"], where, groups=0) if "file" in spec else None
        out.append(
            PointColumns(name, cols["x"], cols["y"], cols["z"], file, _occluded(ctx, spec, where))
        )
    if not out:
        ctx.fail("[points] names no tracked point")
    return tuple(out)


def _occluded(
    ctx: _Context, spec: dict[str, Any], where: str
) -> tuple[str, tuple[str, ...]] | None:
    """``occluded = { column = "...", when = ["1", ...] }``: the flag column and its values."""
    if "occluded" not in spec:
        return None
    flag = spec["occluded"]
    if not (isinstance(flag, dict) and set(flag) == {"column", "when"}):
        ctx.fail(
            f'{where} occluded must be a table {{ column = "...", when = "..." }} (the flag '
            f"column and the text, or list of texts, that marks a lost sample), got {flag!r}"
        )
    column = ctx.string(flag, "column", f"{where} occluded", required=True)
    assert column is not None
    return column, tuple(_side_values(ctx, flag["when"], f"{where} occluded when"))


_AXIS = re.compile(r"^([+-]?)([xyz])$")


def _transform(ctx: _Context, table: dict[str, Any]) -> Transform:
    units = ctx.string(table, "units", "[transform]") or "m"
    if units not in LENGTH_UNITS:
        ctx.fail(
            f"[transform] units must be one of {sorted(LENGTH_UNITS)}, got {units!r}"
            f"{closest(units, LENGTH_UNITS)}"
        )
    axes = []
    for axis in ("x", "y", "z"):
        spec = table.get(axis, f"+{axis}")
        hit = _AXIS.match(spec) if isinstance(spec, str) else None
        if hit is None:
            ctx.fail(
                f"[transform] {axis} must name the logged axis that becomes table {axis}, "
                f"with an optional sign: one of +x, -x, +y, -y, +z, -z; got {spec!r}"
            )
        axes.append(("xyz".index(hit.group(2)), -1.0 if hit.group(1) == "-" else 1.0))
    used = [a for a, _ in axes]
    if len(set(used)) != 3:
        ctx.fail(
            "[transform] x, y, z must use each logged axis once (a signed permutation), got "
            + ", ".join(str(table.get(a, f"+{a}")) for a in "xyz")
        )
    origin = table.get("origin", [0.0, 0.0, 0.0])
    if not (
        isinstance(origin, list) and len(origin) == 3 and all(is_finite_number(v) for v in origin)
    ):
        ctx.fail(
            "[transform] origin must be three numbers: the table-frame origin in logged "
            f"coordinates and units, got {origin!r}"
        )
    scale = table.get("scale", 1.0)
    if not (is_finite_number(scale) and scale > 0):
        ctx.fail(f"[transform] scale must be a positive number, got {scale!r}")
    handedness = table.get("logger_handedness")
    if handedness not in (None, "left", "right"):
        ctx.fail(
            f'[transform] logger_handedness must be "left" (Unity) or "right" (most motion '
            f"capture), got {handedness!r}"
        )
    return Transform(
        axes=tuple(axes),
        origin=tuple(float(v) for v in origin),
        units=units,
        scale=float(scale),
        logger_handedness=handedness,
    )


def _side_values(ctx: _Context, spec: Any, where: str) -> list[str]:
    values = spec if isinstance(spec, list) else [spec]
    if not all(isinstance(v, str) for v in values):
        ctx.fail(f"{where} must be a string or a list of strings, got {spec!r}")
    return values


def _holder(ctx: _Context, table: Any) -> HolderColumn | None:
    if table is None:
        return None
    if not isinstance(table, dict):
        ctx.fail(f"[holder] must be a table, got {table!r}")
    ctx.keys(table, SECTIONS["holder"] or set(), "[holder]")
    column = ctx.string(table, "column", "[holder]", required=True)
    values: dict[str, str | None] = {}
    for key, meaning in (("A", "A"), ("B", "B"), ("none", None)):
        default = [""] if key == "none" else None
        if key not in table and default is None:
            ctx.fail(f"[holder] {key} is missing: which logged value(s) mean side {key}")
        for v in _side_values(ctx, table.get(key, default), f"[holder] {key}"):
            if v in values and values[v] != meaning:
                ctx.fail(f"[holder] value {v!r} is given for more than one side")
            values[v] = meaning
    values.setdefault("", None)
    assert column is not None
    return HolderColumn(column, values)


def _trial_fields(ctx: _Context, table: dict[str, Any]) -> tuple[TrialField, ...]:
    schema = table_schema("trials")
    allowed = [f for f in schema.field_names if f not in schema.primary_key]
    allowed = [f for f in allowed if f not in FROM_DISC_TRACK]
    out = []
    for name, spec in table.items():
        where = f"[trials.{name}]"
        if name not in allowed:
            extra = " (positions are read from the disc's track)" if name in FROM_DISC_TRACK else ""
            ctx.fail(
                f"{where}: {name!r} is not a trials column the mapping can set{extra}"
                f"{closest(name, allowed)}; expected some of {allowed}"
            )
        if not isinstance(spec, dict):
            ctx.fail(f'{where} must be a table such as {{ column = "..." }}')
        ctx.keys(spec, {"column", "when", "map", "value"}, where)
        if ("column" in spec) == ("value" in spec):
            ctx.fail(f"{where} needs exactly one of column and value")
        when = spec.get("when")
        if when is not None:
            if not isinstance(when, str):
                ctx.fail(f"{where} when must be the logged text that flags the event")
            if schema.field(name).unit != "s":
                ctx.fail(f"{where} when= flags an event time; {name!r} is not a time")
        mapping = spec.get("map")
        if mapping is not None and not isinstance(mapping, dict):
            ctx.fail(f"{where} map must be a table of logged text = schema value")
        column = spec.get("column")
        if column is not None and (not isinstance(column, str) or not column):
            ctx.fail(f"{where} column must be a non-empty string, got {column!r}")
        out.append(TrialField(name, column, when, mapping, spec.get("value")))
    return tuple(out)


def _participants(ctx: _Context, table: dict[str, Any]) -> ParticipantsFile:
    file = ctx.string(table, "file", "[participants]")
    columns = table.get("columns", {})
    values = table.get("values", {})
    fields = table_schema("participants").field_names
    for key, spec in (("columns", columns), ("values", values)):
        if not isinstance(spec, dict):
            ctx.fail(f"[participants] {key} must be a table of participants column = ...")
        ctx.keys(spec, set(fields), f"[participants.{key}]")
    if not all(isinstance(v, str) for v in columns.values()):
        ctx.fail("[participants.columns] values must be the file's column names (strings)")
    unit = ctx.string(table, "length_unit", "[participants]") or "m"
    if unit not in LENGTH_UNITS:
        ctx.fail(f"[participants] length_unit must be one of {sorted(LENGTH_UNITS)}, got {unit!r}")
    if file is None:
        if columns:
            ctx.fail("[participants] columns name a file's columns: give the file too")
        return ParticipantsFile(None, {}, {"kind": "human", **values}, unit)
    path = Path(file)
    if not path.is_absolute():
        path = ctx.path.parent / path
    return ParticipantsFile(path, dict(columns), dict(values), unit)
