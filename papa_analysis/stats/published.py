"""Recompute the paper's reported statistics from its own printed numbers.

The reported results live in ``papa_analysis/data/published_results.json``, read by
:mod:`papa_analysis.paper_results` (each test with
where it is reported, its groups' M / SD / SE / N, F with df, p, Tukey p-values and Bayes
factors, all as printed). :func:`check_published` recomputes every figure that can be
recomputed from the others, the way statcheck checks a p-value against its test
statistic, but for whole tables:

- each SE against SD / sqrt(N); a pooled group's N, M and SD against its printed parts;
- the ANOVA's df against the group count and sizes, F against the group summaries, p
  against F and its df;
- each Tukey p against the group summaries (studentized range);
- the Bayes factor table against F (equal group sizes) and against the group summaries;
- the questionnaire's counts against the number of respondents.

Rounding rule (see :mod:`papa_analysis.stats.rounding`): a printed number stands for the
values within half a unit of its last digit, a printed bound for the values beyond it.
Recomputations from printed (rounded) inputs are carried out over the inputs' rounding
intervals, giving the exact range of the recomputed quantity; a figure agrees when that
range overlaps what the printed figure stands for. Where a group's SD and SE disagree, the
F and Tukey checks are repeated with SD = SE x sqrt(N), and the notes say which reading
reproduces the reported statistics; a Tukey p that matches another pair's reported p is
flagged as a likely swap.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from papa_analysis.errors import InputError
from papa_analysis.inputs import require_columns
from papa_analysis.paper_results import load_published
from papa_analysis.stats.anova import anova_from_summary, tukey_from_summary
from papa_analysis.stats.bayes import bayes_anova_from_summary
from papa_analysis.stats.intervals import ss_between_range, ss_within_range
from papa_analysis.stats.rounding import Printed, agrees, parse_printed

#: Columns of :func:`check_published`'s table.
CHECK_COLUMNS: tuple[str, ...] = (
    "test",
    "where",
    "quantity",
    "basis",
    "reported",
    "recomputed",
    "recomputed_low",
    "recomputed_high",
    "agrees",
    "note",
)


def _fmt(x: float) -> str:
    if not math.isfinite(x):
        return str(x)
    if x != 0 and abs(x) < 1e-3:
        return f"{x:.2g}"
    return f"{x:.4g}" if abs(x) < 1e4 else f"{x:.0f}"


@dataclass(frozen=True)
class _Group:
    name: str
    n: int
    mean: Printed
    sd: Printed | None
    se: Printed | None
    part_of: str | None
    note: str

    @classmethod
    def read(cls, raw: dict[str, Any]) -> _Group:
        opt = {k: parse_printed(raw[k]) if raw.get(k) is not None else None for k in ("sd", "se")}
        return cls(
            str(raw["name"]),
            int(raw["n"]),
            parse_printed(raw["mean"]),
            opt["sd"],
            opt["se"],
            raw.get("part_of"),
            str(raw.get("note", "")),
        )


@dataclass(frozen=True)
class _Summary:
    """Group summaries of one reading: point values and rounding bounds."""

    basis: str
    names: list[str]
    n: np.ndarray
    mean: np.ndarray
    mean_lo: np.ndarray
    mean_hi: np.ndarray
    sd: np.ndarray
    sd_lo: np.ndarray
    sd_hi: np.ndarray

    def table(self) -> pd.DataFrame:
        return pd.DataFrame({"group": self.names, "n": self.n, "mean": self.mean, "sd": self.sd})

    @property
    def balanced(self) -> bool:
        return bool(np.all(self.n == self.n[0]))

    def f_range(self) -> tuple[float, float]:
        ssb = ss_between_range(self.n, self.mean_lo, self.mean_hi)
        ssw = ss_within_range(self.n, self.sd_lo, self.sd_hi)
        df1, df2 = len(self.n) - 1, int(self.n.sum()) - len(self.n)
        return (ssb[0] / df1) / (ssw[1] / df2), (ssb[1] / df1) / (ssw[0] / df2)


def _summary(groups: list[_Group], basis: str, sd_from_se: frozenset[str]) -> _Summary:
    sd, sd_lo, sd_hi = [], [], []
    for g in groups:
        if g.name in sd_from_se and g.se is not None:
            root = math.sqrt(g.n)
            sd += [g.se.value * root]
            sd_lo += [g.se.low * root]
            sd_hi += [g.se.high * root]
        elif g.sd is not None:
            sd += [g.sd.value]
            sd_lo += [g.sd.low]
            sd_hi += [g.sd.high]
        else:
            raise InputError(f"published results: group {g.name!r} has no SD or SE")
    return _Summary(
        basis,
        [g.name for g in groups],
        np.array([g.n for g in groups]),
        np.array([g.mean.value for g in groups]),
        np.array([g.mean.low for g in groups]),
        np.array([g.mean.high for g in groups]),
        np.array(sd),
        np.array(sd_lo),
        np.array(sd_hi),
    )


class _Checks:
    """Collects check rows for one test."""

    def __init__(self, test: dict[str, Any]) -> None:
        self.test = test
        self.rows: list[dict[str, Any]] = []

    def add(
        self,
        quantity: str,
        basis: str,
        printed: Printed,
        value: float,
        low: float | None = None,
        high: float | None = None,
        *,
        where: str | None = None,
        note: str = "",
    ) -> dict[str, Any]:
        low = value if low is None else low
        high = value if high is None else high
        ok = agrees(printed, low, high)
        auto = ""
        if not ok:
            span = f" (range {_fmt(low)} to {_fmt(high)} over the inputs' rounding)"
            span = span if high > low else ""
            if printed.relation == "=":
                auto = (
                    f"reported {printed.text}, recomputed {_fmt(value)}{span}: off by "
                    f"{_fmt(abs(value - printed.value))}"
                )
            else:
                auto = f"reported {printed.text}, but the recomputed value is {_fmt(value)}{span}"
        row = {
            "test": self.test["id"],
            "where": where or self.test.get("where", ""),
            "quantity": quantity,
            "basis": basis,
            "reported": printed.text,
            "recomputed": float(value),
            "recomputed_low": float(low),
            "recomputed_high": float(high),
            "agrees": ok,
            "note": "; ".join(x for x in (auto, note) if x),
        }
        self.rows.append(row)
        return row


def _exact(n: int | float) -> Printed:
    return Printed(str(n), float(n), 0.0, "=")


def _check_se(c: _Checks, groups: list[_Group]) -> frozenset[str]:
    bad = set()
    for g in groups:
        if g.sd is None or g.se is None:
            continue
        root = math.sqrt(g.n)
        row = c.add(
            f"SE of {g.name}",
            f"printed SD / sqrt(N) (SD {g.sd.text}, N {g.n})",
            g.se,
            g.sd.value / root,
            g.sd.low / root,
            g.sd.high / root,
        )
        if not row["agrees"]:
            bad.add(g.name)
            row["note"] += (
                f"; the printed SE implies SD = SE x sqrt(N) = {_fmt(g.se.value * root)} "
                f"(printed SD {g.sd.text})"
            )
        row["note"] = "; ".join(x for x in (row["note"], g.note) if x)
    return frozenset(bad)


def _check_parts(c: _Checks, groups: list[_Group], parts: list[_Group]) -> None:
    for g in groups:
        own = [p for p in parts if p.part_of == g.name]
        if not own:
            continue
        names = ", ".join(p.name for p in own)
        s = _summary(own, "", frozenset())
        total = int(s.n.sum())
        c.add(f"N of {g.name}", f"sum of N of {names}", _exact(g.n), total)
        w = s.n / total
        c.add(
            f"M of {g.name}",
            f"N-weighted mean of printed M of {names}",
            g.mean,
            float(np.sum(w * s.mean)),
            float(np.sum(w * s.mean_lo)),
            float(np.sum(w * s.mean_hi)),
        )
        if g.sd is None:
            continue
        ssb = ss_between_range(s.n, s.mean_lo, s.mean_hi)
        ssw = ss_within_range(s.n, s.sd_lo, s.sd_hi)
        point = float(
            np.sum((s.n - 1) * s.sd**2) + np.sum(s.n * (s.mean - np.sum(w * s.mean)) ** 2)
        )
        c.add(
            f"SD of {g.name}",
            f"SD of the merged data of {names} (printed M, SD, N)",
            g.sd,
            math.sqrt(point / (total - 1)),
            math.sqrt((ssw[0] + ssb[0]) / (total - 1)),
            math.sqrt((ssw[1] + ssb[1]) / (total - 1)),
        )


def _check_df(c: _Checks, s: _Summary, aov: dict[str, Any]) -> None:
    k, total = len(s.n), int(s.n.sum())
    c.add("df between", "number of groups - 1", _exact(aov["df_between"]), k - 1)
    c.add("df within", "N - number of groups", _exact(aov["df_within"]), total - k)


def _f_label(aov: dict[str, Any]) -> str:
    return f"F({aov['df_between']}, {aov['df_within']})"


def _check_f(c: _Checks, s: _Summary, aov: dict[str, Any]) -> dict[str, Any]:
    point = float(anova_from_summary(s.table())["F"].iloc[0])
    lo, hi = s.f_range()
    return c.add(_f_label(aov), s.basis, parse_printed(aov["F"]), point, lo, hi)


def _check_p_of_f(c: _Checks, aov: dict[str, Any]) -> None:
    f = parse_printed(aov["F"])
    d1, d2 = aov["df_between"], aov["df_within"]
    c.add(
        "p of the ANOVA",
        f"upper tail of {_f_label(aov)} at the printed F = {f.text}",
        parse_printed(aov["p"]),
        float(stats.f.sf(f.value, d1, d2)),
        float(stats.f.sf(f.high, d1, d2)),
        float(stats.f.sf(f.low, d1, d2)),
    )


def _check_tukey(c: _Checks, s: _Summary, pairs: list[dict[str, Any]]) -> list[dict[str, Any]]:
    table = tukey_from_summary(s.table())
    k, df = len(s.n), int(s.n.sum()) - len(s.n)
    ssw = ss_within_range(s.n, s.sd_lo, s.sd_hi)
    idx = {name: i for i, name in enumerate(s.names)}
    out = []
    for pair in pairs:
        a, b = idx.get(pair["a"]), idx.get(pair["b"])
        if a is None or b is None:
            raise InputError(f"published results: Tukey pair {pair} names an unknown group")
        hit = table[
            ((table["group_a"] == pair["a"]) & (table["group_b"] == pair["b"]))
            | ((table["group_a"] == pair["b"]) & (table["group_b"] == pair["a"]))
        ]
        d = abs(s.mean[a] - s.mean[b])
        slack = (s.mean_hi[a] - s.mean_lo[a] + s.mean_hi[b] - s.mean_lo[b]) / 2
        harm = 1.0 / s.n[a] + 1.0 / s.n[b]
        q_hi = math.sqrt(2) * (d + slack) / math.sqrt(ssw[0] / df * harm)
        q_lo = math.sqrt(2) * max(d - slack, 0.0) / math.sqrt(ssw[1] / df * harm)
        row = c.add(
            f"Tukey p, {pair['a']} vs {pair['b']}",
            s.basis,
            parse_printed(pair["p"]),
            float(hit["p_tukey"].iloc[0]),
            float(stats.studentized_range.sf(q_hi, k, df)),
            float(stats.studentized_range.sf(q_lo, k, df)),
            where=pair.get("where"),
            note=str(pair.get("note", "")),
        )
        row["_q"] = float(hit["q"].iloc[0])
        if not row["agrees"]:
            _bonferroni_note(row, hit, (q_lo, q_hi), k, df)
        out.append(row)
    _flag_swaps(out)
    for row in out:
        q = row.pop("_q")
        if not row["agrees"]:
            row["note"] = row["note"].replace(
                f"recomputed {_fmt(row['recomputed'])}",
                f"recomputed {_fmt(row['recomputed'])} (q = {_fmt(q)}, df = {df})",
                1,
            )
    return out


def _bonferroni_note(
    row: dict[str, Any], hit: pd.DataFrame, q_range: tuple[float, float], k: int, df: int
) -> None:
    """Note when a Bonferroni-corrected pooled-SD t test reproduces a reported post hoc p."""
    m = k * (k - 1) / 2

    def p_bonf(q: float) -> float:
        return min(1.0, m * 2.0 * float(stats.t.sf(q / math.sqrt(2), df)))

    value = p_bonf(float(hit["q"].iloc[0]))
    if agrees(parse_printed(row["reported"]), p_bonf(q_range[1]), p_bonf(q_range[0])):
        row["note"] += (
            f"; a Bonferroni-corrected t test with the pooled SD ({int(m)} comparisons) gives "
            f"p = {_fmt(value)}, which agrees: this p may not come from Tukey's test"
        )


def _flag_swaps(rows: list[dict[str, Any]]) -> None:
    for i, x in enumerate(rows):
        for y in rows[i + 1 :]:
            if x["agrees"] or y["agrees"]:
                continue
            px, py = parse_printed(x["reported"]), parse_printed(y["reported"])
            if agrees(py, x["recomputed_low"], x["recomputed_high"]) and agrees(
                px, y["recomputed_low"], y["recomputed_high"]
            ):
                for r, other in ((x, y), (y, x)):
                    r["note"] += (
                        f"; it agrees with the p reported for {other['quantity'][9:]} "
                        f"({other['reported']}) and vice versa: the two p-values look swapped"
                    )


def _cross_note(printed: dict[str, Any], alt: dict[str, Any], bad: frozenset[str]) -> None:
    """Say which reading of a group's inconsistent SD/SE reproduces a reported statistic."""
    names = ", ".join(sorted(bad))
    if not printed["agrees"] and alt["agrees"]:
        printed["note"] += (
            f"; with SD = SE x sqrt(N) for {names} the recomputed value is "
            f"{_fmt(alt['recomputed'])}, which agrees: the printed SD of {names} is the "
            "inconsistent number"
        )
    elif printed["agrees"] and not alt["agrees"]:
        alt["note"] += (
            f"; the printed SD of {names} reproduces it: the SE is the inconsistent number"
        )


def _bf_from_f(f: float, d1: int, d2: int, r: float) -> tuple[float, float]:
    t = bayes_anova_from_summary(f=f, df_between=d1, df_within=d2, r=r)
    return float(t["bf10"].iloc[1]), float(t["error_pct"].iloc[1])


def _check_bayes(c: _Checks, s: _Summary, aov: dict[str, Any], bayes: dict[str, Any]) -> None:
    r = float(bayes.get("r", 0.5))
    d1, d2 = aov["df_between"], aov["df_within"]
    f = parse_printed(aov["F"])
    where = bayes.get("where")
    bf, err = _bf_from_f(f.value, d1, d2, r)
    bf_lo, _ = _bf_from_f(max(f.low, 0.0), d1, d2, r)
    bf_hi, _ = _bf_from_f(f.high, d1, d2, r)
    from_f = f"printed {_f_label(aov)} = {f.text}, equal group sizes, r = {r:g}"
    effect = next(m for m in bayes["models"] if m["role"] == "effect")
    null = next(m for m in bayes["models"] if m["role"] == "null")

    t = bayes_anova_from_summary(s.table(), r=r)
    point = float(t["bf10"].iloc[1])
    if s.balanced:
        flo, fhi = s.f_range()
        lo, hi = _bf_from_f(flo, d1, d2, r)[0], _bf_from_f(fhi, d1, d2, r)[0]
        note = ""
    else:
        lo = hi = point
        note = "range over the inputs' rounding not computed for unequal group sizes"
    c.add(
        f"BF10, {effect['model']}",
        f"{s.basis}, r = {r:g}",
        parse_printed(effect["bf10"]),
        point,
        lo,
        hi,
        where=where,
        note=note,
    )
    values = {
        ("effect", "bf10"): (bf, bf_lo, bf_hi),
        ("effect", "bf_m"): (bf, bf_lo, bf_hi),
        ("null", "bf_m"): (1 / bf, 1 / bf_hi, 1 / bf_lo),
        ("effect", "posterior_prob"): tuple(b / (1 + b) for b in (bf, bf_lo, bf_hi)),
        ("null", "posterior_prob"): tuple(1 / (1 + b) for b in (bf, bf_hi, bf_lo)),
    }
    labels = {"bf10": "BF10", "bf_m": "BF_M", "posterior_prob": "P(M|data)", "prior_prob": "P(M)"}
    for model in (null, effect):
        role = model["role"]
        for key, label in labels.items():
            if key not in model:
                continue
            quantity = f"{label}, {model['model']}"
            printed = parse_printed(model[key])
            if key == "prior_prob":
                c.add(
                    quantity,
                    "equal prior probabilities of the two models",
                    printed,
                    0.5,
                    where=where,
                )
            elif role == "null" and key == "bf10":
                c.add(quantity, "the null model against itself", printed, 1.0, where=where)
            else:
                v, lo, hi = values[(role, key)]
                c.add(quantity, from_f, printed, v, lo, hi, where=where)
    if "error_pct" in effect:
        c.add(
            f"error %, {effect['model']}",
            f"{from_f}; QUADPACK estimate of the integral over g",
            parse_printed(effect["error_pct"]),
            err,
            where=where,
            note="a numerical-integration error estimate (as BayesFactor computes it), not a "
            "statistic of the data",
        )


def _check_questionnaire(c: _Checks, test: dict[str, Any]) -> None:
    respondents = int(test["respondents"])
    answers = ", ".join(test["answers"])
    for q in test["questions"]:
        c.add(
            f"respondents, '{q['label']}'",
            f"sum of the printed counts ({answers}); reported: the condition's participants",
            _exact(respondents),
            float(sum(q["counts"])),
            note=str(test.get("respondents_source", "")) if sum(q["counts"]) != respondents else "",
        )


def _check_test(test: dict[str, Any]) -> list[dict[str, Any]]:
    c = _Checks(test)
    if "questions" in test:
        _check_questionnaire(c, test)
        return c.rows
    groups = [_Group.read(g) for g in test["groups"]]
    parts = [_Group.read(g) for g in test.get("subgroups", [])]
    bad = _check_se(c, groups + parts)
    _check_parts(c, groups, parts)
    printed = _summary(groups, "printed M, SD, N", frozenset())
    readings = [printed]
    bad_here = bad & {g.name for g in groups}
    if bad_here:
        names = ", ".join(sorted(bad_here))
        readings.append(_summary(groups, f"printed M, N; SD = SE x sqrt(N) for {names}", bad_here))
    aov = test.get("anova")
    if aov is not None:
        _check_df(c, printed, aov)
        f_rows = [_check_f(c, s, aov) for s in readings]
        _check_p_of_f(c, aov)
        if len(f_rows) == 2:
            _cross_note(f_rows[0], f_rows[1], bad_here)
    if test.get("tukey"):
        tukey_rows = [_check_tukey(c, s, test["tukey"]) for s in readings]
        if len(tukey_rows) == 2:
            for x, y in zip(*tukey_rows, strict=True):
                _cross_note(x, y, bad_here)
    if test.get("bayes") is not None and aov is not None:
        _check_bayes(c, printed, aov, test["bayes"])
    return c.rows


def check_published(results: dict[str, Any] | None = None) -> pd.DataFrame:
    """Recompute every reported statistic of the paper and say whether it agrees.

    Parameters
    ----------
    results : dict, optional
        Reported results in the layout of :func:`load_published` (default: the paper's).

    Returns
    -------
    pandas.DataFrame
        One row per checked figure: ``test`` (the result's id); ``where`` (section, table
        or figure reporting it); ``quantity`` (what is checked, e.g. "F(2, 27)",
        "SE of HHI", "Tukey p, HHI vs HAI-deception"); ``basis`` (the printed numbers it
        is recomputed from); ``reported`` (the figure as printed); ``recomputed`` (value
        at the printed inputs); ``recomputed_low``, ``recomputed_high`` (its exact range
        over the inputs' rounding intervals); ``agrees`` (bool: the range overlaps
        what the printed figure stands for); ``note``
        (for a disagreement: which numbers disagree and by how much, and any reading of
        the paper that explains it).

    Raises
    ------
    InputError
        If ``results`` is malformed (an unknown group in a Tukey pair, a group without SD).

    Examples
    --------
    >>> table = check_published()
    >>> row = table[(table["test"] == "division_of_labour") & (table["quantity"] == "F(2, 27)")]
    >>> bool(row["agrees"].iloc[0]), round(float(row["recomputed"].iloc[0]), 3)
    (True, 0.427)
    """
    if results is None:
        return _paper_check().copy()
    return _check(results)


@functools.cache
def _paper_check() -> pd.DataFrame:
    # The paper's numbers never change and the interval search takes seconds; every report
    # in a process (a test session, a notebook) needs the same table.
    return _check(load_published())


def _check(results: dict[str, Any]) -> pd.DataFrame:
    rows = [row for test in results["tests"] for row in _check_test(test)]
    return pd.DataFrame(rows, columns=list(CHECK_COLUMNS)).astype({"agrees": bool})


def format_check(table: pd.DataFrame, results: dict[str, Any] | None = None) -> str:
    """Text report of :func:`check_published`: the table, each disagreement, reading notes.

    Parameters
    ----------
    table : pandas.DataFrame
        Output of :func:`check_published`.
    results : dict, optional
        The reported results checked (default: the paper's), for the title and the notes.

    Returns
    -------
    str
        A plain-text report ending with a newline.

    Raises
    ------
    InputError
        If ``table`` is not a table with the columns of :func:`check_published`.

    Examples
    --------
    >>> text = format_check(check_published())
    >>> "Disagreements" in text
    True
    """
    require_columns(table, "format_check: table", CHECK_COLUMNS)
    results = load_published() if results is None else results
    shown = table.assign(
        no=range(1, len(table) + 1),
        recomputed=[
            _fmt(v) if lo == hi else f"{_fmt(v)} [{_fmt(lo)}, {_fmt(hi)}]"
            for v, lo, hi in zip(
                table["recomputed"], table["recomputed_low"], table["recomputed_high"], strict=True
            )
        ],
        agrees=["yes" if a else "NO" for a in table["agrees"]],
    )
    lines = [
        f"Check of the published statistics: {results['source']['title']}",
        "Rule: a figure agrees when its recomputed value (range over the rounding of the printed",
        "inputs) lies within half a unit of its last printed digit; '< x' means below x.",
        "",
        shown[["no", "test", "quantity", "reported", "recomputed", "agrees", "basis"]].to_string(
            index=False
        ),
        "",
    ]
    bad = shown[shown["agrees"] == "NO"]
    lines.append(f"Disagreements: {len(bad)} of {len(table)} checks")
    for _, row in bad.iterrows():
        lines.append(f"  [{row['no']}] {row['test']}: {row['quantity']} -- {row['where']}")
        lines.append(f"       {row['note']}")
    extra = [(t["id"], n) for t in results["tests"] for n in t.get("notes", [])]
    other = shown[(shown["agrees"] != "NO") & (shown["note"] != "")]
    if len(other) or extra:
        lines += ["", "Other notes:"]
        lines += [f"  [{r['no']}] {r['quantity']}: {r['note']}" for _, r in other.iterrows()]
        lines += [f"  {test}: {note}" for test, note in extra]
    return "\n".join(lines) + "\n"
