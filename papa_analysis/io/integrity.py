"""Whether a dataset folder's files are the ones its descriptor describes.

``save_dataset`` records, for every file, its row count, size in bytes and SHA-256 (the
Frictionless ``bytes`` and ``hash`` properties, per file under ``papa_files`` because frames
span many files). A file cut off mid-line, or edited after it was written, then fails
validation instead of loading with rows silently lost. Files the descriptor does not list are
reported, and a symbolic link leading out of the folder is refused: a dataset is read only
from inside its own folder.
"""

from __future__ import annotations

import hashlib
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from papa_analysis.io.problems import Problem

HASH_PREFIX = "sha256:"
_CHUNK = 1 << 20


@dataclass(frozen=True)
class FileRecord:
    """What ``datapackage.json`` records about one file (each part may be absent)."""

    rows: int | None = None
    bytes: int | None = None
    hash: str | None = None

    @classmethod
    def from_json(cls, raw: dict[str, Any]) -> FileRecord:
        """Parse one entry of a resource's ``papa_files``."""
        return cls(raw.get("rows"), raw.get("bytes"), raw.get("hash"))

    @classmethod
    def of_file(cls, path: Path, rows: int) -> FileRecord:
        """Record ``path`` as just written, holding ``rows`` data rows."""
        return cls(rows, path.stat().st_size, sha256_of(path))

    def to_json(self, rel: str) -> dict[str, Any]:
        """The ``papa_files`` entry for the file at ``rel``."""
        return {"path": rel, "rows": self.rows, "bytes": self.bytes, "hash": self.hash}


def sha256_of(path: Path) -> str:
    """``"sha256:<hex>"`` of a file's content, read in chunks (memory stays small)."""
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        while chunk := fh.read(_CHUNK):
            digest.update(chunk)
    return HASH_PREFIX + digest.hexdigest()


def escapes(folder: Path, path: Path) -> bool:
    """Whether ``path`` (possibly through symbolic links) resolves outside ``folder``."""
    return not path.resolve().is_relative_to(folder.resolve())


def check_file(
    folder: Path, rel: str, table: str, record: FileRecord | None, *, fast: bool
) -> list[Problem]:
    """Problems of the file itself, found before reading it: a link out, size, hash.

    ``fast`` skips the hash (the size is always compared: it costs one ``stat``).
    """
    path = folder / rel
    if escapes(folder, path):
        return [
            Problem(
                table,
                rel,
                f"symbolic link to {path.resolve()}, outside the dataset folder: a dataset is "
                "read only from its own folder (copy the file in instead of linking it)",
            )
        ]
    if record is None or not path.is_file():
        return []
    size = path.stat().st_size
    if record.bytes is not None and size != record.bytes:
        return [
            Problem(
                table,
                rel,
                f"file has {size:,} bytes but datapackage.json records {record.bytes:,}: it was "
                "cut off or changed after it was written",
            )
        ]
    if not fast and record.hash is not None and sha256_of(path) != record.hash:
        return [
            Problem(
                table,
                rel,
                "file content differs from the SHA-256 datapackage.json records: it was changed "
                "after it was written (re-save the dataset if the change is intended)",
            )
        ]
    return []


def check_rows(table: str, rel: str, record: FileRecord | None, n_rows: int) -> list[Problem]:
    """A problem when the file holds another number of rows than recorded."""
    if record is None or record.rows is None or record.rows == n_rows:
        return []
    return [
        Problem(
            table,
            rel,
            f"file holds {n_rows:,} rows but datapackage.json records {record.rows:,}: rows "
            "were lost or added after it was written",
        )
    ]


def unlisted_files(folder: Path, listed: Iterable[str]) -> list[Problem]:
    """A warning for each file in ``folder`` that the descriptor does not list.

    Hidden files (``.DS_Store``, editor backups) are skipped; a symbolic link that leads out
    of the folder is an error wherever it is.
    """
    known = {Path(rel).as_posix() for rel in listed}
    problems = []
    for path in sorted(folder.rglob("*")):
        rel = path.relative_to(folder).as_posix()
        if any(part.startswith(".") for part in Path(rel).parts):
            continue
        if path.is_symlink() and escapes(folder, path) and rel not in known:
            problems.append(
                Problem(
                    "datapackage",
                    rel,
                    f"symbolic link to {path.resolve()}, outside the dataset folder",
                )
            )
        elif path.is_file() and rel not in known:
            problems.append(
                Problem(
                    "datapackage",
                    rel,
                    "file is not listed in datapackage.json, so no table reads it (a table "
                    "file left out of the descriptor, or a stray file?)",
                    severity="warning",
                )
            )
    return problems
