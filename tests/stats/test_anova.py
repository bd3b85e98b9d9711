"""One-way ANOVA and Tukey HSD against R, scipy and statsmodels."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats
from statsmodels.stats.multicomp import pairwise_tukeyhsd

from papa_analysis.errors import InputError
from papa_analysis.stats import (
    anova,
    anova_from_summary,
    describe_groups,
    tukey,
    tukey_from_summary,
)
from tests.stats.conftest import read_groups, read_oracle

ORACLE_SETS = ["plantgrowth", "unbalanced3", "unbalanced4"]


@pytest.mark.parametrize("name", ORACLE_SETS)
def test_anova_matches_r_aov(name):
    # R 4.2.2: summary(aov(value ~ group)) via oracles/anovabf (tests/stats/oracle/*.out.txt)
    r = read_oracle(name)
    out = anova(read_groups(name), "value", "group").iloc[0]
    assert out["df_between"] == r["df1"] and out["df_within"] == r["df2"]
    assert out["F"] == pytest.approx(r["F"], rel=1e-12)
    assert out["p"] == pytest.approx(r["p"], rel=1e-9)
    assert out["ss_between"] == pytest.approx(r["SS_between"], rel=1e-12)
    assert out["ss_within"] == pytest.approx(r["SS_within"], rel=1e-12)
    assert out["eta_sq"] == pytest.approx(r["eta_sq"], rel=1e-12)


def test_plantgrowth_printed_values(plantgrowth):
    # R 4.2.2 print(summary(aov(weight ~ group, PlantGrowth))): F 4.846, Pr(>F) 0.0159
    out = anova(plantgrowth, "value", "group").iloc[0]
    assert round(out["F"], 3) == 4.846 and round(out["p"], 4) == 0.0159


@pytest.mark.parametrize("name", [*ORACLE_SETS, "groupofone"])
def test_anova_matches_scipy_f_oneway(name):
    d = read_groups(name)
    ref = stats.f_oneway(*[g["value"].to_numpy() for _, g in d.groupby("group", sort=False)])
    out = anova(d, "value", "group").iloc[0]
    assert out["F"] == pytest.approx(ref.statistic, rel=1e-12)
    assert out["p"] == pytest.approx(ref.pvalue, rel=1e-9)


@pytest.mark.parametrize("name", [*ORACLE_SETS, "groupofone"])
def test_tukey_matches_r_tukeyhsd(name):
    # R 4.2.2: TukeyHSD(aov(value ~ group)); R labels "b-a" = mean(b) - mean(a)
    r = read_oracle(name)
    out = tukey(read_groups(name), "value", "group")
    assert len(out) == sum(1 for k in r if k.endswith("]_p"))
    for row in out.itertuples():
        key = f"tukey[{row.group_b}-{row.group_a}]"
        assert -row.diff == pytest.approx(r[f"{key}_diff"], rel=1e-12, abs=1e-14)
        assert row.p_tukey == pytest.approx(r[f"{key}_p"], abs=1e-7)
        if f"{key}_lwr" in r:
            # R's qtukey is the less accurate quantile here: in R 4.2.2,
            # ptukey(qtukey(0.95, 3, 22), 3, 22) - 0.95 = -1.5e-8 (scipy's: -5e-13)
            assert -row.ci_high == pytest.approx(r[f"{key}_lwr"], rel=5e-7)
            assert -row.ci_low == pytest.approx(r[f"{key}_upr"], rel=5e-7)


def test_tukey_plantgrowth_printed_p(plantgrowth):
    # R 4.2.2 TukeyHSD print: p adj trt1-ctrl 0.3908711, trt2-ctrl 0.1979960, trt2-trt1 0.0120064
    out = tukey(plantgrowth, "value", "group")
    assert out["p_tukey"].round(7).tolist() == [0.3908711, 0.1979960, 0.0120064]


@pytest.mark.parametrize("name", ORACLE_SETS)
def test_tukey_matches_statsmodels(name):
    d = read_groups(name)
    ref = pairwise_tukeyhsd(d["value"], d["group"])
    out = tukey(d, "value", "group")
    by_pair = {
        frozenset((a, b)): p
        for a, b, p in zip(out["group_a"], out["group_b"], out["p_tukey"], strict=True)
    }
    for a, b, p in zip(
        ref.groupsunique[ref._multicomp.pairindices[0]],
        ref.groupsunique[ref._multicomp.pairindices[1]],
        ref.pvalues,
        strict=True,
    ):
        assert by_pair[frozenset((a, b))] == pytest.approx(p, abs=1e-6)


@pytest.mark.parametrize("name", [*ORACLE_SETS, "groupofone"])
def test_from_summary_equals_raw(name):
    d = read_groups(name)
    summary = describe_groups(d, "value", "group")
    pd.testing.assert_frame_equal(
        anova_from_summary(summary, group="group"), anova(d, "value", "group"), rtol=1e-10
    )
    pd.testing.assert_frame_equal(
        tukey_from_summary(summary, group="group"), tukey(d, "value", "group"), rtol=1e-9
    )


def test_group_order_follows_categories(plantgrowth):
    d = plantgrowth.assign(
        group=pd.Categorical(plantgrowth["group"], categories=["trt2", "ctrl", "trt1", "none"])
    )
    out = tukey(d, "value", "group")
    assert out[["group_a", "group_b"]].values.tolist() == [
        ["trt2", "ctrl"],
        ["trt2", "trt1"],
        ["ctrl", "trt1"],
    ]
    assert anova(d, "value", "group")["n_groups"].iloc[0] == 3


def test_hedges_g_matches_pingouin_definition():
    rng = np.random.default_rng(5)
    a, b = rng.normal(0, 1, 8), rng.normal(1, 2, 5)
    d = pd.DataFrame({"g": ["a"] * 8 + ["b"] * 5, "y": np.r_[a, b]})
    sp = np.sqrt((7 * a.var(ddof=1) + 4 * b.var(ddof=1)) / 11)
    expected = (a.mean() - b.mean()) / sp * (1 - 3 / (4 * 13 - 9))
    assert tukey(d, "y", "g")["hedges_g"].iloc[0] == pytest.approx(expected, rel=1e-12)


def _df(groups, values):
    return pd.DataFrame({"g": groups, "y": values})


@pytest.mark.parametrize("func", [anova, tukey])
def test_bad_inputs(func):
    with pytest.raises(InputError, match="data: expected a pandas DataFrame"):
        func([1, 2], "y", "g")
    with pytest.raises(InputError, match=r"lacks column\(s\) \['y'\]"):
        func(pd.DataFrame({"g": ["a"]}), "y", "g")
    with pytest.raises(InputError, match="must be numeric"):
        func(_df(["a", "b"], ["x", "y"]), "y", "g")
    with pytest.raises(InputError, match=r"missing or infinite values at row\(s\) 1"):
        func(_df(["a", "a", "b", "b"], [1.0, np.nan, 2.0, 3.0]), "y", "g")
    with pytest.raises(InputError, match="missing group labels"):
        func(_df(["a", None, "b", "b"], [1.0, 2.0, 2.0, 3.0]), "y", "g")
    with pytest.raises(InputError, match=r"needs at least 2 groups .* a missing condition"):
        func(_df(["a", "a"], [1.0, 2.0]), "y", "g")
    with pytest.raises(InputError, match="every group of 'g' has a single value"):
        func(_df(["a", "b", "c"], [1.0, 2.0, 3.0]), "y", "g")
    with pytest.raises(InputError, match="every group of 'g' is constant"):
        func(_df(["a", "a", "b", "b"], [1.0, 1.0, 2.0, 2.0]), "y", "g")
    with pytest.raises(InputError, match="the table is empty"):
        func(_df([], []).astype({"y": float}), "y", "g")


def test_one_constant_group_is_fine():
    out = anova(_df(["a", "a", "b", "b"], [1.0, 1.0, 2.0, 4.0]), "y", "g")
    assert np.isfinite(out["F"].iloc[0])


@pytest.mark.parametrize("func", [anova_from_summary, tukey_from_summary])
def test_bad_summaries(func):
    good = {"group": ["a", "b"], "n": [3, 3], "mean": [1.0, 2.0], "sd": [1.0, 1.0]}
    with pytest.raises(InputError, match=r"summary lacks column\(s\) \['sd'\]"):
        func(pd.DataFrame(good).drop(columns="sd"))
    with pytest.raises(InputError, match=r"whole numbers >= 1; got \[2.5\]"):
        func(pd.DataFrame({**good, "n": [3, 2.5]}))
    with pytest.raises(InputError, match="group labels repeat"):
        func(pd.DataFrame({**good, "group": ["a", "a"]}))
    with pytest.raises(InputError, match="'sd' must be a finite value >= 0"):
        func(pd.DataFrame({**good, "sd": [1.0, -1.0]}))
    with pytest.raises(InputError, match="'sd' must be a finite value >= 0"):
        func(pd.DataFrame({**good, "sd": [1.0, np.nan]}))
    with pytest.raises(InputError, match="every group of 'group' is constant"):
        func(pd.DataFrame({**good, "sd": [0.0, 0.0]}))
    with pytest.raises(InputError, match="every group of 'group' has a single value"):
        func(pd.DataFrame({**good, "n": [1, 1], "sd": [np.nan, np.nan]}))


def test_summary_group_of_one_takes_nan_sd():
    s = pd.DataFrame({"group": ["a", "b"], "n": [1, 4], "mean": [1.0, 2.0], "sd": [np.nan, 1.0]})
    assert anova_from_summary(s)["df_within"].iloc[0] == 3
