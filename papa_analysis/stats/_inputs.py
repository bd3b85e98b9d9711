"""Input checks shared by the statistics modules (messages name table, column and rows)."""

from __future__ import annotations

from collections.abc import Hashable, Sequence

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError


def rows_text(index: pd.Index, limit: int = 5) -> str:
    """Name the first ``limit`` rows of ``index`` for a message."""
    shown = ", ".join(repr(i) for i in index[:limit])
    more = f" and {len(index) - limit} more" if len(index) > limit else ""
    return f"row(s) {shown}{more}"


def require_frame(obj: object, name: str) -> pd.DataFrame:
    """Return ``obj`` if it is a DataFrame, else raise :class:`InputError` naming it."""
    if not isinstance(obj, pd.DataFrame):
        raise InputError(f"{name}: expected a pandas DataFrame, got {type(obj).__name__}")
    return obj


def require_columns(df: pd.DataFrame, name: str, columns: Sequence[str]) -> None:
    """Raise :class:`InputError` unless ``df`` has every column in ``columns``."""
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise InputError(
            f"{name}: missing column(s) {missing}; it has {list(map(str, df.columns))}"
        )


def finite_column(df: pd.DataFrame, name: str, column: str) -> np.ndarray:
    """Column ``column`` of table ``name`` as floats, every value finite, else InputError."""
    s = df[column]
    if not (pd.api.types.is_numeric_dtype(s) and not pd.api.types.is_bool_dtype(s)):
        raise InputError(
            f"{name}: column {column!r} must be numeric, got dtype {s.dtype} "
            f"(first value {s.iloc[0]!r})"
            if len(s)
            else f"{name}: column {column!r} must be numeric, got dtype {s.dtype}"
        )
    values = s.to_numpy(dtype=float, na_value=np.nan)
    bad = ~np.isfinite(values)
    if bad.any():
        raise InputError(
            f"{name}: column {column!r} has missing or infinite values at "
            f"{rows_text(df.index[bad])} (values {values[bad][:5].tolist()}); drop or fill them "
            "explicitly before testing"
        )
    return values


def group_levels(labels: pd.Series) -> list[Hashable]:
    """Group order: a categorical's categories, else order of first appearance."""
    if isinstance(labels.dtype, pd.CategoricalDtype):
        return list(labels.cat.categories)
    return list(pd.unique(labels))
