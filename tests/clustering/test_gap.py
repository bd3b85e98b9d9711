"""gap_statistic, max_se and choose_k against R cluster::clusGap / maxSE goldens."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from papa_analysis.clustering import RULES, choose_k, gap_statistic, max_se
from papa_analysis.clustering.gap import _reference_sets
from papa_analysis.errors import InputError, NotIdentifiableError

ORACLE = Path(__file__).parent / "oracle"
B = 500  # reference sets on both sides (R: --B 500)

# R 4.2.2, cluster 2.1.4: oracle/make_goldens.sh runs
#   set.seed(1); cluster::clusGap(x, kmeans, K.max, B = 500, d.power, spaceH0, nstart = 10)
RUNS = {
    "one_blob_pca_d2": ("one_blob.csv", {}),
    "one_blob_original_d2": ("one_blob.csv", {"reference": "original"}),
    "one_blob_pca_d1": ("one_blob.csv", {"d_power": 1}),
    "three_blobs_pca_d2": ("three_blobs.csv", {}),
    "three_blobs_original_d2": ("three_blobs.csv", {"reference": "original"}),
    "two_blobs_3d_pca_d2": ("two_blobs_3d.csv", {"k_max": 4}),
    "tiny_pca_d2": ("tiny.csv", {}),
}


def _oracle(name: str) -> dict[str, float]:
    text = (ORACLE / f"{name}.txt").read_text()
    return {m[1]: float(m[2]) for m in re.finditer(r"^(k[\w.]+)=(\S+)$", text, flags=re.M)}


def _ours(name: str, seed: int = 7) -> pd.DataFrame:
    csv, kwargs = RUNS[name]
    points = pd.read_csv(ORACLE / csv).to_numpy()
    return gap_statistic(points, n_refs=B, random_state=seed, **kwargs)


@pytest.fixture(scope="module")
def ours() -> dict[str, pd.DataFrame]:
    return {name: _ours(name) for name in RUNS}


@pytest.mark.parametrize("name", RUNS)
def test_log_w_matches_r(name, ours):
    r = _oracle(name)
    table = ours[name]
    # k = 1 is no clustering: exact. k >= 2: the same best k-means partition as R's
    # Hartigan-Wong with nstart = 10, so exact as well.
    for k, log_w in zip(table["k"], table["log_w"], strict=True):
        assert log_w == pytest.approx(r[f"k{k}_logW"], abs=1e-10), k


def test_log_w_is_log_wss_minus_log_2():
    points = pd.read_csv(ORACLE / "one_blob.csv").to_numpy()
    wss = ((points - points.mean(axis=0)) ** 2).sum()
    table = gap_statistic(points, k_max=1, n_refs=2, random_state=0)
    assert table["log_w"].iloc[0] == pytest.approx(np.log(wss) - np.log(2), abs=1e-12)


@pytest.mark.parametrize("name", RUNS)
def test_gap_and_se_within_monte_carlo_error(name, ours):
    r = _oracle(name)
    for row in ours[name].itertuples():
        r_sd = r[f"k{row.k}_SE.sim"] / np.sqrt(1 + 1 / B)
        # log W agrees, so gap_ours - gap_R = E.logW_ours - E.logW_R, two independent means of
        # B draws: SD sqrt(sd_R^2 / B + sd_ours^2 / B). 4 SDs: a false alarm ~ 6e-5 per value.
        tol = 4 * np.sqrt((r_sd**2 + row.sd_k**2) / B)
        assert row.gap == pytest.approx(r[f"k{row.k}_gap"], abs=tol), row.k
        # a sample SD of B draws has relative SD ~ 1 / sqrt(2 (B - 1)); two of them differ
        # by sqrt(2) times that
        assert row.s_k / r[f"k{row.k}_SE.sim"] == pytest.approx(1, abs=4 / np.sqrt(B - 1))
        assert row.s_k == pytest.approx(row.sd_k * np.sqrt(1 + 1 / B), rel=1e-12)


@pytest.mark.parametrize(
    ("name", "rules"),
    [
        ("three_blobs_pca_d2", RULES),
        ("three_blobs_original_d2", RULES),
        ("two_blobs_3d_pca_d2", RULES),
        ("tiny_pca_d2", RULES),
        # gaps at k = 1 and 2 differ by less than their Monte-Carlo error: only the SE rules
        # are determined
        ("one_blob_pca_d2", ("firstSEmax", "Tibs2001SEmax", "globalSEmax")),
    ],
)
def test_chosen_k_matches_r(name, rules, ours):
    r = _oracle(name)
    for rule in rules:
        assert choose_k(ours[name], rule) == r[f"k_{rule}"], rule


# R 4.2.2, cluster 2.1.4: maxSE(f, SE.f, method, SE.factor), oracle/make_goldens.sh
MAXSE = pd.read_csv(ORACLE / "maxse_goldens.csv")


@pytest.mark.parametrize(
    "row", list(MAXSE.itertuples(index=False)), ids=lambda r: f"{r[0]}-{r[3]}-{r[4]}"
)
def test_max_se_matches_r(row):
    f = [float(v) for v in row.f.split()]
    se = [float(v) for v in row.se.split()]
    assert max_se(f, se, row.method, row.se_factor) == row.k


def test_max_se_documentation_example():
    # cluster's ?clusGap example: "'firstmax' and 'globalmax' are always at 3 and 6"
    fk = [2, 3, 5, 4, 7, 8, 5, 4]
    sk = np.array([1, 1, 2, 1, 1, 3, 1, 1]) / 2
    for se_factor in (0.25, 1, 2, 4):
        assert max_se(fk, sk, "firstmax", se_factor) == 3
        assert max_se(fk, sk, "globalmax", se_factor) == 6
    assert len(MAXSE[MAXSE["case"] == "doc"]) == 25  # every method x SE.factor is in the goldens


def test_reproducible_and_generator_accepted():
    points = pd.read_csv(ORACLE / "tiny.csv").to_numpy()
    a = gap_statistic(points, n_refs=20, random_state=3)
    b = gap_statistic(points, n_refs=20, random_state=np.random.default_rng(3))
    pd.testing.assert_frame_equal(a, b)
    c = gap_statistic(points, n_refs=20, random_state=4)
    assert not np.allclose(a["expected_log_w"], c["expected_log_w"])


def test_output_columns_and_dataframe_input():
    frame = pd.read_csv(ORACLE / "one_blob.csv")
    table = gap_statistic(frame, n_refs=10, random_state=0)
    assert list(table.columns) == ["k", "log_w", "expected_log_w", "gap", "sd_k", "s_k", "note"]
    assert table["k"].tolist() == [1, 2, 3]
    assert (table["note"] == "").all()
    assert np.allclose(table["gap"], table["expected_log_w"] - table["log_w"])


def test_pca_reference_fills_the_principal_component_box():
    rng = np.random.default_rng(0)
    t = rng.uniform(-1, 1, 200)
    # a thin strip along the diagonal: the PCA box is thin, the original box is a square
    points = np.column_stack([t + rng.normal(0, 0.01, 200), t + rng.normal(0, 0.01, 200)])
    pca = _reference_sets(points, 50, "pca", rng).reshape(-1, 2)
    original = _reference_sets(points, 50, "original", rng).reshape(-1, 2)
    across = np.array([1, -1]) / np.sqrt(2)
    centred = points - points.mean(axis=0)
    spread = np.abs(centred @ across).max()
    assert np.abs((pca - points.mean(axis=0)) @ across).max() <= spread * 1.05
    assert np.abs((original - points.mean(axis=0)) @ across).max() > 10 * spread
    for column in range(2):
        low, high = points[:, column].min(), points[:, column].max()
        assert original[:, column].min() >= low
        assert original[:, column].max() <= high


def test_one_point_and_identical_points_give_undefined_rows():
    for points in ([[0.2, 0.5]], [[0.2, 0.5]] * 6):
        table = gap_statistic(points, n_refs=5, random_state=0)
        assert table[["log_w", "gap", "s_k"]].isna().all().all()
        assert table["note"].str.contains("distinct").all()
        with pytest.raises(NotIdentifiableError, match="no k has a defined gap"):
            choose_k(table)


def test_fewer_distinct_points_than_k():
    # 5 points at 2 locations: k = 1 defined; k = 2 puts each location in a cluster (W = 0)
    points = [[0, 0], [0, 0], [0, 0], [1, 1], [1, 1]]
    table = gap_statistic(points, n_refs=20, random_state=0)
    assert np.isfinite(table["gap"].iloc[0])
    assert table["gap"].iloc[1:].isna().all()
    assert "W_k = 0" in table["note"].iloc[1]
    assert "fewer distinct points (2) than clusters" in table["note"].iloc[2]
    assert choose_k(table, "firstmax") == 1
    # three distinct points: gaps for k = 1, 2 only
    table = gap_statistic([[0, 0], [1, 0], [0, 2]], n_refs=20, random_state=0)
    assert table["gap"].notna().tolist() == [True, True, False]


@pytest.mark.parametrize(
    ("points", "kwargs", "match"),
    [
        ([[0, 1], [np.nan, 2], [3, 4]], {}, r"missing or infinite values in rows \[1\]"),
        ([[0, 1], [np.inf, 2]], {}, r"rows \[1\]"),
        ([1.0, 2.0, 3.0], {}, r"reshape\(-1, 1\)"),
        (np.empty((0, 2)), {}, "n_points >= 1"),
        ([["a", "b"]], {}, "must be numeric"),
        ([[0, 1], [1, 0]], {"k_max": 0}, "k_max must be an integer >= 1"),
        ([[0, 1], [1, 0]], {"n_refs": 1}, "n_refs must be an integer >= 2"),
        ([[0, 1], [1, 0]], {"reference": "box"}, "reference must be one of"),
        ([[0, 1], [1, 0]], {"d_power": 0}, "d_power must be a positive number"),
        ([[0, 1], [1, 0]], {"n_init": 0}, "n_init must be an integer >= 1"),
    ],
)
def test_bad_input(points, kwargs, match):
    with pytest.raises(InputError, match=match):
        gap_statistic(points, **kwargs)


@pytest.mark.parametrize(
    ("args", "match"),
    [
        (([1, 2], [0.1]), "same length"),
        (([1, np.nan], [0.1, 0.1]), "finite"),
        (([1, 2], [0.1, -0.1]), "se must be >= 0"),
        (([1, 2], [0.1, 0.1], "firstSEmax", -1), "se_factor must be a number >= 0"),
        (([1, 2], [0.1, 0.1], "best"), "rule must be one of"),
    ],
)
def test_max_se_bad_input(args, match):
    with pytest.raises(InputError, match=match):
        max_se(*args)


def test_choose_k_bad_input():
    good = pd.DataFrame({"k": [1, 2], "gap": [0.1, 0.2], "s_k": [0.1, 0.1]})
    with pytest.raises(InputError, match="expected a pandas DataFrame"):
        choose_k(good.to_numpy())
    with pytest.raises(InputError, match=r"lacks column\(s\) \[.s_k.\]"):
        choose_k(good.drop(columns="s_k"))
    with pytest.raises(InputError, match="repeated k"):
        choose_k(pd.concat([good, good]))
    with pytest.raises(InputError, match=r"k = 1 \.\. m, got k = \[2\]"):
        choose_k(good.assign(gap=[np.nan, 0.2]))
    # the errors name choose_k's own arguments, not those of the max_se it calls
    with pytest.raises(InputError, match=r"^choose_k: rule must be one of .*, got 'largest'$"):
        choose_k(good, "largest")
    with pytest.raises(InputError, match=r"^choose_k: se_factor must be a number >= 0"):
        choose_k(good, "firstSEmax", -1)
