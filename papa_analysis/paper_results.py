"""The paper's published numbers: one file, read and formatted here for every user.

``papa_analysis/data/published_results.json`` holds every number the paper reports that the
project compares with, each as the text printed (so its rounding is known) and with where it
is reported: ``tests`` (group summaries, ANOVA, Tukey and Bayes tables, recomputed by
:func:`papa_analysis.stats.published.check_published`) and ``findings`` (the decision trees,
pass clusters, movement kinematics, the model's prediction and its critical drive). The
report's "paper vs this dataset" table, the decision analyses' summaries and ``papa
check-published`` all format from here, so no published number is typed twice.
"""

from __future__ import annotations

import json
from decimal import Decimal
from functools import cache
from importlib import resources
from typing import Any

from papa_analysis.errors import InputError

#: File name of the reported results inside the package's data directory.
DATA_FILE = "published_results.json"


@cache
def _text() -> str:
    return resources.files("papa_analysis").joinpath("data", DATA_FILE).read_text("utf-8")


def load_published() -> dict[str, Any]:
    """The paper's reported results, as stored in the package (a fresh copy each call).

    Returns
    -------
    dict
        The parsed ``published_results.json``: ``source`` (the article), ``conventions``,
        ``tests`` (a list; each with ``id``, ``title``, ``where``, ``unit``, and as
        reported ``groups``, ``subgroups``, ``anova``, ``tukey``, ``bayes``, ``questions``
        and ``notes``) and ``findings`` (a list; each with ``id``, ``title``, ``where`` and
        its printed values).

    Examples
    --------
    >>> [t["id"] for t in load_published()["tests"]][:2]
    ['division_of_labour', 'pass_percentages']
    """
    return json.loads(_text())


def _by_id(kind: str, key: str) -> dict[str, Any]:
    entries = load_published()[kind]
    for entry in entries:
        if entry["id"] == key:
            return entry
    raise InputError(
        f"no published {kind[:-1]} {key!r}; expected one of {[e['id'] for e in entries]}"
    )


def published_test(test_id: str) -> dict[str, Any]:
    """One reported test (groups, ANOVA, Tukey, Bayes factors) by its id.

    Examples
    --------
    >>> published_test("emd_pairs")["anova"]["F"]
    '11.512'
    """
    return _by_id("tests", test_id)


def finding(finding_id: str) -> dict[str, Any]:
    """One reported finding besides the tests (trees, clusters, kinematics, model), by id.

    Examples
    --------
    >>> finding("peak_speed")["mean_m_s"]
    '1.231'
    """
    return _by_id("findings", finding_id)


def value(printed: str | int | float) -> float:
    """The number a printed value stands for (a bound ``"< 0.001"`` gives its limit).

    Examples
    --------
    >>> value("86"), value("< 0.001"), value(14)
    (86.0, 0.001, 14.0)
    """
    return float(str(printed).lstrip("<>= ")) if isinstance(printed, str) else float(printed)


def proportion(printed_pct: str) -> float:
    """A printed percentage as a proportion, without binary rounding (``"96.7"`` -> 0.967).

    Examples
    --------
    >>> proportion("96.7"), proportion("86")
    (0.967, 0.86)
    """
    return float(Decimal(printed_pct.strip()) / 100)


def printed_group(test_id: str, group: str) -> str:
    """``"M = 10.9, SD = 12.7, N = 10"``: one group of a test, as the paper prints it.

    Examples
    --------
    >>> printed_group("pass_percentages", "HHI")
    'M = 24.4, SD = 18.0, N = 20'
    """
    test = published_test(test_id)
    rows = test["groups"] + test.get("subgroups", [])
    for row in rows:
        if row["name"] == group:
            return f"M = {row['mean']}, SD = {row['sd']}, N = {row['n']}"
    raise InputError(f"{test_id}: no group {group!r}; expected one of {[r['name'] for r in rows]}")


def printed_anova(test_id: str) -> str:
    """``"F(2, 27) = 0.43, p = .65"``: a test's ANOVA, as printed.

    Examples
    --------
    >>> printed_anova("emd_individuals")
    'F(2, 57) = 15.908, p < .001'
    """
    aov = published_test(test_id)["anova"]
    p = aov["p"]
    relation = "" if p[0] in "<>" else "= "
    return f"F({aov['df_between']}, {aov['df_within']}) = {aov['F']}, p {relation}{p}"


def printed_tukey(test_id: str, a: str, b: str) -> str:
    """The printed Tukey p of groups ``a`` and ``b`` (either order), e.g. ``"< 0.05"``.

    Examples
    --------
    >>> printed_tukey("pass_percentages", "HHI", "HAI-informed")
    '< 0.05'
    """
    for row in published_test(test_id).get("tukey", []):
        if {row["a"], row["b"]} == {a, b}:
            return row["p"]
    raise InputError(f"{test_id}: no published Tukey contrast of {a!r} and {b!r}")


def printed_bf10(test_id: str) -> str:
    """The printed Bayes factor of the effect model against the null, e.g. ``"0.281"``.

    Examples
    --------
    >>> printed_bf10("division_of_labour")
    '0.281'
    """
    models = published_test(test_id)["bayes"]["models"]
    return next(m["bf10"] for m in models if m["role"] == "effect")
