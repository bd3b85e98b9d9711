"""Descriptive statistics per group, as the paper reports them (M, SD, SE, N)."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import finite_column, require_columns, require_frame


def describe_groups(data: pd.DataFrame, dv: str, between: str | Sequence[str]) -> pd.DataFrame:
    """N, mean, standard deviation and standard error of ``dv`` in each group.

    Parameters
    ----------
    data : pandas.DataFrame
        One row per unit of analysis (pair, actor, ...).
    dv : str
        Numeric column to describe; missing or infinite values are an error (drop them
        explicitly first, so that what is excluded is visible).
    between : str or sequence of str
        Grouping column(s). With one categorical column every category is listed, an
        empty one with ``n = 0`` (a missing condition is reported, not hidden). Groups are
        in category order, else in order of first appearance.

    Returns
    -------
    pandas.DataFrame
        One row per group: the ``between`` column(s); ``n`` (number of rows); ``mean``;
        ``sd`` (sample standard deviation, ddof = 1; NaN for a group of one, whose spread
        is undefined, and for an empty group); ``se`` (standard error of the mean,
        sd / sqrt(n); NaN where sd is).

    Raises
    ------
    InputError
        If ``data`` is not a DataFrame, a column is missing, ``dv`` is not numeric or has
        missing/infinite values, or a ``between`` column has missing labels.

    Examples
    --------
    >>> df = pd.DataFrame({"condition": ["A", "A", "B", "B"], "y": [1.0, 3.0, 2.0, 2.0]})
    >>> describe_groups(df, "y", "condition")
      condition  n  mean        sd   se
    0         A  2   2.0  1.414214  1.0
    1         B  2   2.0  0.000000  0.0
    """
    data = require_frame(data, "data")
    factors = [between] if isinstance(between, str) else list(between)
    if not factors:
        raise InputError("describe_groups: 'between' names no column")
    require_columns(data, "data", [dv, *factors])
    finite_column(data, "data", dv)
    for f in factors:
        missing = data[f].isna().to_numpy()
        if missing.any():
            raise InputError(
                f"data: column {f!r} has missing group labels at rows "
                f"{data.index[missing][:5].tolist()}"
            )
    keys = [
        data[f]
        if isinstance(data[f].dtype, pd.CategoricalDtype)
        else pd.Categorical(data[f], categories=pd.unique(data[f]))
        for f in factors
    ]
    grouped = data[dv].astype(float).groupby(keys, observed=len(factors) > 1, sort=True)
    out = grouped.agg(n="count", mean="mean", sd="std").reset_index()
    out.columns = [*factors, "n", "mean", "sd"]
    out["n"] = out["n"].astype(int)
    with np.errstate(invalid="ignore", divide="ignore"):
        out["se"] = out["sd"] / np.sqrt(out["n"].where(out["n"] > 0))
    return out
