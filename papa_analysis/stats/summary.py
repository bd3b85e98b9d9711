"""Group summaries (N, mean, SD per group): the sufficient statistics of a one-way design.

Every test in :mod:`papa_analysis.stats` depends on the data only through each group's
size, mean and standard deviation, so raw data and published summaries go through the same
:class:`GroupSummary`. Input checks live here, once, for both routes.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import finite_column, require_columns, require_frame, rows_text

#: Columns of a summary table (besides the group label column).
SUMMARY_COLUMNS: tuple[str, ...] = ("n", "mean", "sd")


@dataclass(frozen=True)
class GroupSummary:
    """Size, mean and SD of each group of a one-way design.

    Attributes
    ----------
    factor : str
        Name of the grouping factor (the label column).
    labels : tuple
        Group labels, in test order.
    n : numpy.ndarray
        Group sizes (int, each >= 1).
    mean : numpy.ndarray
        Group means.
    sd : numpy.ndarray
        Group standard deviations (ddof = 1); NaN for a group of one, which contributes no
        within-group variance.

    Examples
    --------
    >>> s = GroupSummary.from_data(
    ...     pd.DataFrame({"g": list("aabbb"), "y": [1.0, 3.0, 2.0, 4.0, 6.0]}), "y", "g")
    >>> s.labels, s.n.tolist(), s.ss_within, s.df_within
    (('a', 'b'), [2, 3], 10.0, 3)
    """

    factor: str
    labels: tuple[Hashable, ...]
    n: np.ndarray
    mean: np.ndarray
    sd: np.ndarray

    @property
    def k(self) -> int:
        """Number of groups."""
        return len(self.labels)

    @property
    def n_total(self) -> int:
        """Total number of observations."""
        return int(self.n.sum())

    @property
    def grand_mean(self) -> float:
        """Mean of all observations."""
        return float(np.sum(self.n * self.mean) / self.n_total)

    @property
    def ss_between(self) -> float:
        """Between-group sum of squares."""
        return float(np.sum(self.n * (self.mean - self.grand_mean) ** 2))

    @property
    def ss_within(self) -> float:
        """Within-group (residual) sum of squares."""
        return float(np.sum(np.where(self.n > 1, (self.n - 1) * self.sd**2, 0.0)))

    @property
    def df_between(self) -> int:
        """Between-group degrees of freedom, k - 1."""
        return self.k - 1

    @property
    def df_within(self) -> int:
        """Within-group degrees of freedom, N - k."""
        return self.n_total - self.k

    @property
    def ms_within(self) -> float:
        """Residual mean square (pooled variance)."""
        return self.ss_within / self.df_within

    def require_testable(self, what: str) -> GroupSummary:
        """Return self, or raise :class:`InputError` if a one-way test cannot run.

        Parameters
        ----------
        what : str
            Name of the test, for the message.

        Returns
        -------
        GroupSummary
            ``self``, when there are at least two groups, a within-group degree of freedom
            and a non-zero within-group variance.

        Raises
        ------
        InputError
            Naming the groups and their sizes (or means) otherwise.

        Examples
        --------
        >>> one = GroupSummary("g", ("a",), np.array([3]), np.array([1.0]), np.array([1.0]))
        >>> try:
        ...     one.require_testable("anova")
        ... except InputError as exc:
        ...     print(str(exc)[:37])
        anova: needs at least 2 groups of 'g'
        """
        sizes = dict(zip(self.labels, self.n.tolist(), strict=True))
        if self.k < 2:
            raise InputError(
                f"{what}: needs at least 2 groups of {self.factor!r}, got {self.k} "
                f"({sizes}); a missing condition cannot be compared"
            )
        if self.df_within < 1:
            raise InputError(
                f"{what}: every group of {self.factor!r} has a single value ({sizes}); "
                "there is no within-group variance to test against"
            )
        if self.ss_within <= 0.0:
            raise InputError(
                f"{what}: every group of {self.factor!r} is constant (within-group variance "
                f"0; group means {dict(zip(self.labels, self.mean.tolist(), strict=True))}); "
                "F and the Bayes factor are undefined"
            )
        return self

    @classmethod
    def from_data(cls, data: pd.DataFrame, dv: str, between: str) -> GroupSummary:
        """Summarise raw data.

        Parameters
        ----------
        data : pandas.DataFrame
            One row per observation.
        dv : str
            Numeric column (no missing or infinite values).
        between : str
            Group labels; groups in category order (empty categories dropped), else in
            order of first appearance.

        Returns
        -------
        GroupSummary
            The groups present, their sizes, means and SDs.

        Raises
        ------
        InputError
            If ``data`` is not a DataFrame or is empty, a column is missing, ``dv`` is not
            numeric or has missing/infinite values, or ``between`` has missing labels.

        Examples
        --------
        >>> GroupSummary.from_data(pd.DataFrame({"g": ["x", "y"], "v": [1.0, 2.0]}), "v", "g").n
        array([1, 1])
        """
        data = require_frame(data, "data")
        require_columns(data, "data", [dv, between])
        if data.empty:
            raise InputError("data: the table is empty")
        values = finite_column(data, "data", dv)
        labels = data[between]
        if labels.isna().any():
            raise InputError(
                f"data: column {between!r} has missing group labels at "
                f"{rows_text(data.index[labels.isna().to_numpy()])}"
            )
        levels = [lv for lv in group_levels(labels) if (labels == lv).any()]
        codes = pd.Index(levels, dtype=object).get_indexer(labels.astype(object))
        n = np.bincount(codes, minlength=len(levels))
        mean = np.bincount(codes, weights=values, minlength=len(levels)) / n
        dev2 = np.bincount(codes, weights=(values - mean[codes]) ** 2, minlength=len(levels))
        with np.errstate(invalid="ignore", divide="ignore"):
            sd = np.where(n > 1, np.sqrt(dev2 / np.maximum(n - 1, 1)), np.nan)
        return cls(str(between), tuple(levels), n.astype(int), mean, sd)

    @classmethod
    def from_table(cls, summary: pd.DataFrame, group: str = "group") -> GroupSummary:
        """Read a summary table (e.g. published group statistics).

        Parameters
        ----------
        summary : pandas.DataFrame
            One row per group with the label column ``group`` and ``n``, ``mean``, ``sd``.
        group : str, default "group"
            Name of the label column (also the factor's name).

        Returns
        -------
        GroupSummary
            The groups in row order.

        Raises
        ------
        InputError
            If a column is missing, a label repeats, ``n`` is not a whole number >= 1,
            a mean is not finite, or an SD is negative, not finite for a group of two or
            more, or given for a group of one other than NaN or 0.

        Examples
        --------
        >>> t = pd.DataFrame({"group": ["a", "b"], "n": [10, 10], "mean": [1.0, 2.0],
        ...                   "sd": [1.0, 1.0]})
        >>> GroupSummary.from_table(t).ms_within
        1.0
        """
        summary = require_frame(summary, "summary")
        require_columns(summary, "summary", [group, *SUMMARY_COLUMNS])
        if summary.empty:
            raise InputError("summary: the table is empty")
        labels = summary[group]
        dup = labels.duplicated(keep=False).to_numpy()
        if dup.any():
            raise InputError(
                f"summary: group labels repeat in column {group!r}: "
                f"{sorted(map(str, labels[dup].unique()))}"
            )
        n = finite_column(summary, "summary", "n")
        bad_n = (n < 1) | (n != np.round(n))
        if bad_n.any():
            raise InputError(
                f"summary: column 'n' must hold whole numbers >= 1; got "
                f"{n[bad_n].tolist()} at {rows_text(summary.index[bad_n])}"
            )
        mean = finite_column(summary, "summary", "mean")
        sd = summary["sd"].to_numpy(dtype=float, na_value=np.nan)
        single = n == 1
        bad_sd = (~single & ~np.isfinite(sd)) | (sd < 0) | (single & (sd > 0))
        if bad_sd.any():
            raise InputError(
                "summary: column 'sd' must be a finite value >= 0 for groups of two or more "
                f"and NaN (or 0) for a group of one; got {sd[bad_sd].tolist()} at "
                f"{rows_text(summary.index[bad_sd])} (n = {n[bad_sd].astype(int).tolist()})"
            )
        return cls(
            str(group),
            tuple(labels.tolist()),
            n.astype(int),
            mean,
            np.where(single, np.nan, sd),
        )


def combine_groups(summary: pd.DataFrame, *, name: str = "combined") -> pd.DataFrame:
    """Pool several groups into one: its N, mean and SD as if the raw data were merged.

    Parameters
    ----------
    summary : pandas.DataFrame
        One row per group with columns ``group``, ``n``, ``mean``, ``sd``.
    name : str, default "combined"
        Label of the pooled group.

    Returns
    -------
    pandas.DataFrame
        One row: ``group`` (``name``), ``n`` (sum of the sizes), ``mean`` (size-weighted
        mean), ``sd`` (SD of the merged data, ddof = 1:
        sqrt((sum (n_i - 1) sd_i^2 + sum n_i (mean_i - mean)^2) / (N - 1))), ``se``
        (sd / sqrt(N)).

    Raises
    ------
    InputError
        As :meth:`GroupSummary.from_table`; also when the pooled data has a single value.

    Examples
    --------
    >>> parts = pd.DataFrame({"group": ["agent", "human"], "n": [10, 10],
    ...                       "mean": [28.0, 26.6], "sd": [3.2, 9.2]})
    >>> combine_groups(parts, name="HAI-deception").round(2)
               group   n  mean    sd    se
    0  HAI-deception  20  27.3  6.74  1.51
    """
    s = GroupSummary.from_table(summary, "group")
    if s.n_total < 2:
        raise InputError("summary: the pooled group has a single value; its SD is undefined")
    sd = float(np.sqrt((s.ss_within + s.ss_between) / (s.n_total - 1)))
    return pd.DataFrame(
        {
            "group": [name],
            "n": [s.n_total],
            "mean": [s.grand_mean],
            "sd": [sd],
            "se": [sd / np.sqrt(s.n_total)],
        }
    )


def group_levels(labels: pd.Series) -> list[Hashable]:
    """Group order: a categorical's categories, else order of first appearance."""
    if isinstance(labels.dtype, pd.CategoricalDtype):
        return list(labels.cat.categories)
    return list(pd.unique(labels))
