"""One-way ANOVA and Tukey HSD, from raw data (via pingouin) or from group summaries.

The raw-data functions call :func:`pingouin.anova` and :func:`pingouin.pairwise_tukey` and
reshape their output; the ``*_from_summary`` functions recompute the same tables from each
group's N, mean and SD (the F test and Tukey's test depend on the data only through them),
so published results can be recomputed and the two routes cross-check each other.
"""

from __future__ import annotations

import warnings
from functools import cache

import numpy as np
import pandas as pd
import pingouin as pg
from scipy import stats

from papa_analysis.stats.summary import GroupSummary

#: Family-wise confidence level of the Tukey intervals.
TUKEY_CONFIDENCE = 0.95


@cache
def _tukey_q_crit(k: int, df: int) -> float:
    # the quantile is a slow root-finding over a double integral: worth remembering
    return float(stats.studentized_range.ppf(TUKEY_CONFIDENCE, k, df))


def _tukey_table(
    s: GroupSummary,
    a: np.ndarray,
    b: np.ndarray,
    diff: np.ndarray,
    se: np.ndarray,
    q: np.ndarray,
    p: np.ndarray,
) -> pd.DataFrame:
    """The documented Tukey table of the group pairs ``(a[i], b[i])``."""
    half = _tukey_q_crit(s.k, s.df_within) * se / np.sqrt(2.0)
    return pd.DataFrame(
        {
            "group_a": np.array(s.labels, dtype=object)[a],
            "group_b": np.array(s.labels, dtype=object)[b],
            "mean_a": s.mean[a],
            "mean_b": s.mean[b],
            "n_a": s.n[a],
            "n_b": s.n[b],
            "diff": diff,
            "se": se,
            "q": q,
            "df": s.df_within,
            "p_tukey": p,
            "ci_low": diff - half,
            "ci_high": diff + half,
            "hedges_g": _hedges(s, a, b),
        }
    )


def _anova_table(s: GroupSummary) -> pd.DataFrame:
    ss_b, ss_w = s.ss_between, s.ss_within
    ms_b, ms_w = ss_b / s.df_between, ss_w / s.df_within
    f = ms_b / ms_w
    return pd.DataFrame(
        {
            "source": [s.factor],
            "df_between": [s.df_between],
            "df_within": [s.df_within],
            "ss_between": [ss_b],
            "ss_within": [ss_w],
            "ms_between": [ms_b],
            "ms_within": [ms_w],
            "F": [f],
            "p": [float(stats.f.sf(f, s.df_between, s.df_within))],
            "eta_sq": [ss_b / (ss_b + ss_w)],
            "n_total": [s.n_total],
            "n_groups": [s.k],
        }
    )


def _hedges(s: GroupSummary, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    na, nb = s.n[a], s.n[b]
    ss = np.where(na > 1, (na - 1) * s.sd[a] ** 2, 0.0) + np.where(
        nb > 1, (nb - 1) * s.sd[b] ** 2, 0.0
    )
    dof = na + nb - 2
    with np.errstate(invalid="ignore", divide="ignore"):
        d = (s.mean[a] - s.mean[b]) / np.sqrt(np.where(dof > 0, ss / np.maximum(dof, 1), np.nan))
    return d * (1.0 - 3.0 / (4.0 * (na + nb) - 9.0))


def _ordered(data: pd.DataFrame, dv: str, between: str, s: GroupSummary) -> pd.DataFrame:
    """The two columns pingouin needs, the factor made categorical in test order."""
    return pd.DataFrame(
        {
            dv: data[dv].astype(float).to_numpy(),
            between: pd.Categorical(data[between].astype(object), categories=list(s.labels)),
        }
    )


def _pingouin(func: str, **kwargs: object) -> pd.DataFrame:
    # pingouin 0.7 still passes inplace= to pandas 3 (a deprecation warning, not a fault), and
    # its effect size divides by zero for a group of one (we compute hedges_g ourselves)
    with warnings.catch_warnings(), np.errstate(invalid="ignore", divide="ignore"):
        warnings.filterwarnings("ignore", module=r"pingouin\.")
        return getattr(pg, func)(**kwargs)


def anova(data: pd.DataFrame, dv: str, between: str) -> pd.DataFrame:
    """Classical one-way between-subjects ANOVA (via :func:`pingouin.anova`).

    Parameters
    ----------
    data : pandas.DataFrame
        One row per unit of analysis; aggregate to the unit first.
    dv : str
        Numeric dependent-variable column (no missing values).
    between : str
        Group column. Groups are tested in category order, else order of first appearance.

    Returns
    -------
    pandas.DataFrame
        One row: ``source`` (the factor's name); ``df_between`` (k - 1); ``df_within``
        (N - k); ``ss_between``, ``ss_within`` (sums of squares); ``ms_between``,
        ``ms_within`` (mean squares); ``F`` (ms_between / ms_within); ``p`` (upper tail of
        F(df_between, df_within)); ``eta_sq`` (ss_between / (ss_between + ss_within),
        equal to partial eta squared in a one-way design); ``n_total`` (N); ``n_groups``
        (k).

    Raises
    ------
    InputError
        If a column is missing or not numeric, values are missing or infinite, there are
        fewer than two groups, every group has a single value, or every group is constant
        (zero within-group variance: F is undefined).

    Examples
    --------
    >>> df = pd.DataFrame({"g": list("aaabbbccc"), "y": [1, 2, 3, 2, 3, 4, 5, 6, 7.0]})
    >>> anova(df, "y", "g")[["df_between", "df_within", "F"]]
       df_between  df_within     F
    0           2          6  13.0
    """
    s = GroupSummary.from_data(data, dv, between).require_testable("anova")
    aov = _pingouin(
        "anova", data=_ordered(data, dv, between, s), dv=dv, between=between, detailed=True
    )
    effect, within = aov.iloc[0], aov.iloc[1]
    return pd.DataFrame(
        {
            "source": [s.factor],
            "df_between": [int(effect["DF"])],
            "df_within": [int(within["DF"])],
            "ss_between": [float(effect["SS"])],
            "ss_within": [float(within["SS"])],
            "ms_between": [float(effect["MS"])],
            "ms_within": [float(within["MS"])],
            "F": [float(effect["F"])],
            "p": [float(effect["p_unc"])],
            "eta_sq": [float(effect["np2"])],
            "n_total": [s.n_total],
            "n_groups": [s.k],
        }
    )


def anova_from_summary(summary: pd.DataFrame, *, group: str = "group") -> pd.DataFrame:
    """One-way ANOVA recomputed from each group's N, mean and SD.

    Parameters
    ----------
    summary : pandas.DataFrame
        One row per group with the label column ``group`` and ``n``, ``mean``, ``sd``
        (the output of :func:`~papa_analysis.stats.describe_groups` fits, with
        ``group=`` its factor name). A group of one has SD NaN.
    group : str, default "group"
        Name of the label column.

    Returns
    -------
    pandas.DataFrame
        One row with the columns of :func:`anova`.

    Raises
    ------
    InputError
        If the summary is invalid (see :meth:`GroupSummary.from_table`), there are fewer than
        two groups, every group has a single value, or every group is constant.

    Examples
    --------
    >>> s = pd.DataFrame({"group": ["HHI", "HAI-deception", "HAI-informed"],
    ...                   "n": [10, 10, 10], "mean": [10.9, 6.7, 9.1], "sd": [12.7, 3.7, 11.7]})
    >>> round(float(anova_from_summary(s)["F"].iloc[0]), 3)
    0.427
    """
    return _anova_table(GroupSummary.from_table(summary, group).require_testable("anova"))


def tukey(data: pd.DataFrame, dv: str, between: str) -> pd.DataFrame:
    """Tukey HSD (Tukey-Kramer for unequal sizes) for every pair of groups.

    Computed with :func:`pingouin.pairwise_tukey`; the 95 % intervals use
    :func:`scipy.stats.studentized_range` as R's ``TukeyHSD`` does.

    Parameters
    ----------
    data : pandas.DataFrame
        One row per unit of analysis.
    dv : str
        Numeric dependent-variable column (no missing values).
    between : str
        Group column (category order, else order of first appearance).

    Returns
    -------
    pandas.DataFrame
        One row per pair of groups (in group order): ``group_a``, ``group_b``; ``mean_a``,
        ``mean_b``; ``n_a``, ``n_b``; ``diff`` (mean_a - mean_b); ``se`` (standard error of
        the difference, sqrt(ms_within (1/n_a + 1/n_b))); ``q`` (studentized range
        statistic, sqrt(2) |diff| / se); ``df`` (N - k); ``p_tukey`` (Tukey-Kramer p-value,
        upper tail of the studentized range with k groups and df degrees of freedom);
        ``ci_low``, ``ci_high`` (95 % family-wise interval of diff, as R's ``TukeyHSD``);
        ``hedges_g`` (diff over the two groups' pooled SD, times the small-sample
        correction 1 - 3 / (4 (n_a + n_b) - 9); NaN when both groups have one value).

    Raises
    ------
    InputError
        If a column is missing or not numeric, values are missing or infinite, there are
        fewer than two groups, every group has a single value, or every group is constant
        (zero within-group variance: F is undefined).

    Examples
    --------
    >>> df = pd.DataFrame({"g": list("aaabbbccc"), "y": [1, 2, 3, 2, 3, 4, 5, 6, 7.0]})
    >>> tukey(df, "y", "g")[["group_a", "group_b", "diff"]]
      group_a group_b  diff
    0       a       b  -1.0
    1       a       c  -4.0
    2       b       c  -3.0
    """
    s = GroupSummary.from_data(data, dv, between).require_testable("tukey")
    pw = _pingouin("pairwise_tukey", data=_ordered(data, dv, between, s), dv=dv, between=between)
    index = {lab: i for i, lab in enumerate(s.labels)}
    a = np.array([index[x] for x in pw["A"]])
    b = np.array([index[x] for x in pw["B"]])
    return _tukey_table(
        s,
        a,
        b,
        diff=pw["diff"].to_numpy(dtype=float),
        se=pw["se"].to_numpy(dtype=float),
        q=np.sqrt(2.0) * np.abs(pw["T"].to_numpy(dtype=float)),
        p=pw["p_tukey"].to_numpy(dtype=float),
    )


def tukey_from_summary(summary: pd.DataFrame, *, group: str = "group") -> pd.DataFrame:
    """Tukey HSD recomputed from each group's N, mean and SD.

    Parameters
    ----------
    summary : pandas.DataFrame
        One row per group with the label column ``group`` and ``n``, ``mean``, ``sd``.
    group : str, default "group"
        Name of the label column.

    Returns
    -------
    pandas.DataFrame
        The columns of :func:`tukey`, one row per pair of groups in group order.

    Raises
    ------
    InputError
        If the summary is invalid (see :meth:`GroupSummary.from_table`), there are fewer than
        two groups, every group has a single value, or every group is constant.

    Examples
    --------
    >>> s = pd.DataFrame({"group": ["a", "b", "c"], "n": [3, 3, 3],
    ...                   "mean": [2.0, 3.0, 6.0], "sd": [1.0, 1.0, 1.0]})
    >>> tukey_from_summary(s)["p_tukey"].round(4).tolist()
    [0.4827, 0.0065, 0.0242]
    """
    s = GroupSummary.from_table(summary, group).require_testable("tukey")
    a, b = np.triu_indices(s.k, k=1)
    se = np.sqrt(s.ms_within * (1.0 / s.n[a] + 1.0 / s.n[b]))
    diff = s.mean[a] - s.mean[b]
    q = np.sqrt(2.0) * np.abs(diff) / se
    p = np.clip(stats.studentized_range.sf(q, s.k, s.df_within), 0.0, 1.0)
    return _tukey_table(s, a, b, diff=diff, se=se, q=q, p=p)
