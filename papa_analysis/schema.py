"""Read the Table Schema files in ``data_schema/``, the single source of truth for the tables.

Nothing else in the package lists a table's columns by hand: column names, types, units,
constraints and keys all come from here.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any

from papa_analysis.errors import PapaError

SCHEMA_DIR = Path(__file__).resolve().parent.parent / "data_schema"

#: Tables in dependency order (a table's foreign keys point only to tables before it).
TABLES: tuple[str, ...] = (
    "participants",
    "sessions",
    "blocks",
    "trials",
    "frames",
    "questionnaire",
)
#: The conditions the study's own analyses compare (sessions.condition may hold any label;
#: the comparisons of the paper's design leave sessions of other labels out, and say so).
STUDY_CONDITIONS: tuple[str, ...] = ("HHI", "HAI-deception", "HAI-informed")
#: The block phases the study's analyses use (the paper analyses no practice block).
STUDY_PHASES: tuple[str, ...] = ("experimental",)
#: Tables a dataset may omit.
OPTIONAL_TABLES: frozenset[str] = frozenset({"questionnaire"})


@dataclass(frozen=True)
class FieldSpec:
    """One column of a table, as its Table Schema describes it."""

    name: str
    type: str
    description: str
    required: bool = False
    unique: bool = False
    unit: str | None = None
    enum: tuple[Any, ...] | None = None
    minimum: float | None = None
    maximum: float | None = None
    pattern: str | None = None
    max_length: int | None = None
    role: str | None = None


@dataclass(frozen=True)
class ForeignKey:
    """``fields`` of this table must appear as ``ref_fields`` of table ``resource``."""

    fields: tuple[str, ...]
    resource: str
    ref_fields: tuple[str, ...]


@dataclass(frozen=True)
class TableSchema:
    """A table's schema: its fields, primary key, foreign keys and missing-value markers."""

    name: str
    title: str
    description: str
    fields: tuple[FieldSpec, ...]
    primary_key: tuple[str, ...]
    foreign_keys: tuple[ForeignKey, ...]
    missing_values: tuple[str, ...]

    @property
    def field_names(self) -> tuple[str, ...]:
        """Column names in schema order."""
        return tuple(f.name for f in self.fields)

    @property
    def required(self) -> tuple[str, ...]:
        """Columns that must be present and never missing."""
        return tuple(f.name for f in self.fields if f.required)

    def field(self, name: str) -> FieldSpec:
        """The field called ``name``."""
        for f in self.fields:
            if f.name == name:
                return f
        raise KeyError(f"table {self.name!r} has no field {name!r}")

    def to_json(self) -> dict[str, Any]:
        """The schema file's content, for embedding in a ``datapackage.json``."""
        return _read_json(f"{self.name}.json")


def _read_json(filename: str) -> dict[str, Any]:
    path = SCHEMA_DIR / filename
    try:
        return json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise PapaError(
            f"schema file {path} is missing: papa-analysis must run from its source tree "
            "(install it with 'make install')"
        ) from None


@cache
def table_schema(name: str) -> TableSchema:
    """Return the schema of table ``name`` (one of :data:`TABLES`)."""
    if name not in TABLES:
        raise KeyError(f"unknown table {name!r}; expected one of {list(TABLES)}")
    raw = _read_json(f"{name}.json")
    specs = []
    for f in raw["fields"]:
        c = f.get("constraints", {})
        specs.append(
            FieldSpec(
                name=f["name"],
                type=f["type"],
                description=f.get("description", ""),
                required=bool(c.get("required", False)),
                unique=bool(c.get("unique", False)),
                unit=f.get("unit"),
                enum=tuple(c["enum"]) if "enum" in c else None,
                minimum=c.get("minimum"),
                maximum=c.get("maximum"),
                pattern=c.get("pattern"),
                max_length=c.get("maxLength"),
                role=f.get("role"),
            )
        )
    fks = tuple(
        ForeignKey(
            fields=tuple(fk["fields"]),
            resource=fk["reference"]["resource"],
            ref_fields=tuple(fk["reference"]["fields"]),
        )
        for fk in raw.get("foreignKeys", [])
    )
    return TableSchema(
        name=name,
        title=raw.get("title", name),
        description=raw.get("description", ""),
        fields=tuple(specs),
        primary_key=tuple(raw.get("primaryKey", [])),
        foreign_keys=fks,
        missing_values=tuple(raw.get("missingValues", [""])),
    )


@cache
def dataset_profile() -> dict[str, Any]:
    """The JSON Schema that a dataset's ``datapackage.json`` must satisfy."""
    return _read_json("dataset-profile.json")


def schema_version() -> str:
    """Version of the data schema this package reads and writes."""
    return str(dataset_profile()["x-papa-schema-version"])
