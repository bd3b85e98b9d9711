"""Problems found in a dataset, and the error that lists them."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from papa_analysis.errors import PapaError

#: How many offending row numbers a message shows before summarising the rest as a count.
SHOW_ROWS = 5


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a dataset.

    Attributes
    ----------
    table : str
        Table name (``participants``, ``frames``, ...), or ``datapackage`` for the descriptor.
    file : str
        File the problem was found in, relative to the dataset folder ("" when in memory).
    message : str
        What is wrong and what was expected.
    column : str or None
        Column concerned, if any.
    rows : tuple of int
        The first few offending data rows, numbered from 1 within ``file``.
    n_rows : int
        How many rows are affected in total.
    value : str or None
        ``repr`` of the first offending value.
    severity : {"error", "warning"}
        Errors make a dataset invalid; warnings are reported and the data kept.
    check : str or None
        Name of the plausibility check that raised a warning (``time-jump``, ...), which
        ``validate_dataset(silence=...)`` and ``papa validate --silence`` accept.
    """

    table: str
    file: str
    message: str
    column: str | None = None
    rows: tuple[int, ...] = ()
    n_rows: int = 0
    value: str | None = None
    severity: Literal["error", "warning"] = "error"
    check: str | None = None

    def __str__(self) -> str:
        where = f"{self.file or '<memory>'} [{self.table}]"
        if self.column is not None:
            where += f" column {self.column!r}"
        if self.rows:
            shown = ", ".join(str(r) for r in self.rows)
            more = self.n_rows - len(self.rows)
            where += f", row{'s' if self.n_rows > 1 else ''} {shown}"
            if more > 0:
                where += f" (+{more} more)"
        value = f": value {self.value}" if self.value is not None else ""
        return f"{self.severity}: {where}{value} — {self.message}"


def row_problem(
    table: str,
    file: str,
    column: str | None,
    bad: np.ndarray,
    values: Sequence[Any] | np.ndarray | None,
    message: str,
    *,
    row_offset: int = 0,
    severity: Literal["error", "warning"] = "error",
) -> Problem | None:
    """Build a :class:`Problem` from a boolean mask of bad rows (``None`` if none are bad).

    ``row_offset`` is added to the 0-based positions to give 1-based file row numbers.
    """
    positions = np.flatnonzero(bad)
    if positions.size == 0:
        return None
    first = positions[:SHOW_ROWS]
    value = None
    if values is not None:
        value = repr(_plain(values[int(positions[0])]))
    return Problem(
        table=table,
        file=file,
        message=message,
        column=column,
        rows=tuple(int(p) + 1 + row_offset for p in first),
        n_rows=int(positions.size),
        value=value,
        severity=severity,
    )


def _plain(value: Any) -> Any:
    """numpy scalars print as np.float64(…) under numpy 2; show the plain value."""
    return value.item() if isinstance(value, np.generic) else value


class DatasetError(PapaError):
    """A dataset failed validation; ``problems`` lists everything found."""

    def __init__(self, path: str, problems: Sequence[Problem]) -> None:
        self.path = path
        self.problems = list(problems)
        errors = [p for p in self.problems if p.severity == "error"]
        lines = [f"dataset {path} is invalid: {len(errors)} problem(s)"]
        lines += [f"  {p}" for p in self.problems]
        super().__init__("\n".join(lines))


class DatasetWarning(UserWarning):
    """Something in a dataset is unusual but was kept (e.g. an unknown extra column)."""
