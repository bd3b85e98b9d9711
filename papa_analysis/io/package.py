"""The dataset descriptor ``datapackage.json``: reading, checking and writing it."""

from __future__ import annotations

import glob
import json
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path
from typing import Any

import fastjsonschema

from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.io.dataset import DatasetMeta
from papa_analysis.io.integrity import FileRecord
from papa_analysis.io.problems import Problem
from papa_analysis.schema import OPTIONAL_TABLES, TABLES, dataset_profile, schema_version

DESCRIPTOR = "datapackage.json"
#: Frames are partitioned by session: ``frames/session_id=<id>.<ext>``.
PARTITION_RE = re.compile(r"session_id=([^/\\]+)\.(parquet|csv)$")


@dataclass(frozen=True)
class Resource:
    """One table of a dataset: its files, their format and what was recorded about each."""

    name: str
    paths: tuple[str, ...]
    format: str
    records: Mapping[str, FileRecord] = field(default_factory=dict)

    def session_of(self, rel: str) -> str | None:
        """The session a partition file holds, from its name (``None`` if not partitioned)."""
        m = PARTITION_RE.search(rel)
        return m.group(1) if m else None


@dataclass(frozen=True)
class Descriptor:
    """A parsed ``datapackage.json``."""

    meta: DatasetMeta
    resources: dict[str, Resource]


@cache
def _profile_check() -> Callable[[Any], Any]:
    # fastjsonschema turns the profile into Python code once per process (tens of ms), where
    # importing jsonschema takes seconds (README, Dependencies).
    return fastjsonschema.compile(dataset_profile())


def _profile_message(err: fastjsonschema.JsonSchemaValueException) -> str:
    """``at resources/0/format: value 'xlsx' must be one of [...]`` from fastjsonschema's error."""
    where = "/".join(str(p) for p in err.path[1:]) or "(top level)"
    rule = err.message.removeprefix(f"{err.name} ")
    value = "" if isinstance(err.value, dict | list) else f"value {err.value!r} "
    return f"at {where}: {value}{rule}"


def read_descriptor(folder: Path) -> tuple[Descriptor | None, list[Problem]]:
    """Parse and check ``folder/datapackage.json``; ``None`` when it cannot be used."""
    path = folder / DESCRIPTOR
    if not folder.is_dir():
        left = sorted(folder.parent.glob(f".{glob.escape(folder.name)}.papa-old-*"))
        hint = (
            f" (an interrupted save left the previous dataset at {left[-1]}; saving to "
            f"{folder} again puts it back first)"
            if left
            else ""
        )
        return None, [Problem("datapackage", str(folder), f"dataset folder does not exist{hint}")]
    if not path.is_file():
        return None, [
            Problem(
                "datapackage",
                DESCRIPTOR,
                "missing: a dataset folder needs a datapackage.json naming its tables",
            )
        ]
    try:
        raw = json.loads(path.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError) as exc:
        return None, [Problem("datapackage", DESCRIPTOR, f"not valid JSON: {exc}")]
    try:
        _profile_check()(raw)
    except fastjsonschema.JsonSchemaValueException as err:
        problem = Problem("datapackage", DESCRIPTOR, _profile_message(err))
        return None, explain_profile_problems(raw, [problem])
    papa = raw["papa"]
    if papa["schema_version"].split(".")[0] != schema_version().split(".")[0]:
        return None, [
            Problem(
                "datapackage",
                DESCRIPTOR,
                f"schema version {papa['schema_version']} is not readable by this "
                f"papa-analysis (schema {schema_version()})",
            )
        ]
    try:
        geometry = TaskGeometry.from_dict(papa["geometry"], where=f"{DESCRIPTOR} papa.geometry")
    except InputError as exc:
        return None, [Problem("datapackage", DESCRIPTOR, str(exc))]
    meta = DatasetMeta(
        name=raw["name"],
        geometry=geometry,
        nominal_rate_hz=float(papa["sampling"]["nominal_rate_hz"]),
        evenly_spaced=bool(papa["sampling"].get("evenly_spaced", False)),
        simulated=bool(papa["simulated"]),
        provenance=dict(papa.get("provenance", {})),
        schema_version=papa["schema_version"],
    )
    problems: list[Problem] = []
    resources: dict[str, Resource] = {}
    for res in raw["resources"]:
        name = res["name"]
        if name in resources:
            problems.append(Problem("datapackage", DESCRIPTOR, f"table {name!r} is listed twice"))
        paths = (res["path"],) if isinstance(res["path"], str) else tuple(res["path"])
        for rel in paths:
            if Path(rel).is_absolute() or ".." in Path(rel).parts:
                problems.append(
                    Problem(
                        "datapackage",
                        DESCRIPTOR,
                        f"table {name!r}: path {rel!r} must stay inside the folder",
                    )
                )
        records = {f["path"]: FileRecord.from_json(f) for f in res.get("papa_files", [])}
        resources[name] = Resource(name, paths, res["format"], records)
    problems += _missing_tables(raw)
    return (None if problems else Descriptor(meta, resources)), problems


def descriptor_json(
    meta: DatasetMeta, resources: dict[str, Resource], schemas: dict[str, dict[str, Any]]
) -> dict[str, Any]:
    """The ``datapackage.json`` content for a dataset (table schemas embedded inline)."""
    return {
        "name": meta.name,
        "profile": "papa-dataset",
        "resources": [_resource_json(r, schemas[r.name]) for r in resources.values()],
        "papa": meta.to_dict(),
    }


def _resource_json(resource: Resource, schema: dict[str, Any]) -> dict[str, Any]:
    one_file = len(resource.paths) == 1 and resource.name != "frames"
    out: dict[str, Any] = {
        "name": resource.name,
        "path": resource.paths[0] if one_file else list(resource.paths),
        "format": resource.format,
    }
    records = [resource.records[rel] for rel in resource.paths if rel in resource.records]
    if one_file and records:
        # Frictionless's own properties, for other tools; they cover single-file resources
        out["bytes"], out["hash"] = records[0].bytes, records[0].hash
    if records:
        out["papa_files"] = [
            resource.records[rel].to_json(rel) for rel in resource.paths if rel in resource.records
        ]
    out["schema"] = schema
    return out


def explain_profile_problems(raw: Any, problems: list[Problem]) -> list[Problem]:
    """Say which tables are missing rather than quoting the profile's ``minItems`` failure.

    A descriptor without a required table fails the profile's length rule for ``resources``
    with a dump of the whole array; the table's name is what a user needs.
    """
    missing = _missing_tables(raw)
    if not missing:
        return problems
    kept = [p for p in problems if not p.message.startswith("at resources: ")]
    return missing + kept


def _missing_tables(raw: Any) -> list[Problem]:
    resources = raw.get("resources") if isinstance(raw, dict) else None
    if not isinstance(resources, list):
        return []
    listed = {r.get("name") for r in resources if isinstance(r, dict)}
    return [
        Problem(name, DESCRIPTOR, f"table {name!r} is missing from datapackage.json")
        for name in TABLES
        if name not in listed and name not in OPTIONAL_TABLES
    ]
