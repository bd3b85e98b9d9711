"""Pairwise EMD within groups and the per-unit means (the paper's pair and individual levels)."""

from __future__ import annotations

from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.heatmaps.emd import emd
from papa_analysis.heatmaps.histogram import grid_edges
from papa_analysis.heatmaps.pairwise import mean_emd_per_unit, pairwise_emd
from papa_analysis.heatmaps.signatures import Signatures
from papa_analysis.heatmaps.synthetic import synthetic_histogram

EDGES = grid_edges((6, 5), extent=(0.0, 0.6, 0.0, 1.0))  # cells 0.1 m along x, 0.2 m along y


def point_masses(cells: list[tuple[int, int]], index: pd.DataFrame) -> Signatures:
    counts = np.zeros((len(cells), 6, 5), np.int64)
    for k, (i, j) in enumerate(cells):
        counts[k, i, j] = 3
    return Signatures(index, counts, *EDGES)


def test_pairs_are_formed_within_groups_only():
    index = pd.DataFrame(
        {
            "unit": ["S1", "S2", "S3", "S1", "S2", "S3", "S4"],
            "condition": ["HHI", "HHI", "HAI", "HHI", "HHI", "HAI", "HAI"],
            "block": [1, 1, 1, 2, 2, 2, 2],
        }
    )
    cells = [(0, 0), (2, 0), (5, 4), (0, 1), (0, 3), (1, 1), (3, 1)]
    pairs = pairwise_emd(point_masses(cells, index), jobs=1, progress=False)
    # hand-computed city-block distances: |di| 0.1 m + |dj| 0.2 m
    expected = pd.DataFrame(
        {
            "condition": ["HAI", "HHI", "HHI"],
            "block": [2, 1, 2],
            "unit_i": ["S3", "S1", "S1"],
            "unit_j": ["S4", "S2", "S2"],
            "emd": [0.2, 0.2, 0.4],
        }
    )
    pd.testing.assert_frame_equal(pairs, expected, check_dtype=False, atol=1e-12)


def test_pairwise_matches_direct_emd_and_runs_in_parallel():
    hists = [synthetic_histogram(seed, (20, 16), n_trials=15) for seed in range(8)]
    index = pd.DataFrame(
        {
            "unit": [f"U{i % 4}" for i in range(8)],
            "agent_group": "human in HHI",
            "block": [1] * 4 + [2] * 4,
        }
    )
    s = Signatures(index, np.stack([h.counts for h in hists]), hists[0].x_edges, hists[0].y_edges)
    serial = pairwise_emd(s, within=("agent_group", "block"), jobs=1, progress=False)
    assert len(serial) == 12
    for row in serial.itertuples():
        i = int(row.unit_i[1]) + 4 * (row.block - 1)
        j = int(row.unit_j[1]) + 4 * (row.block - 1)
        assert row.emd == pytest.approx(emd(hists[i], hists[j]), rel=1e-12)
    in_processes = pairwise_emd(s, within=("agent_group", "block"), jobs=2, progress=False)
    with ThreadPoolExecutor(2) as pool:
        on_executor = pairwise_emd(s, within=["agent_group", "block"], executor=pool)
    pd.testing.assert_frame_equal(serial, in_processes)
    pd.testing.assert_frame_equal(serial, on_executor)
    euclidean = pairwise_emd(s, within=("agent_group", "block"), ground="euclidean", jobs=1)
    assert (euclidean["emd"] <= serial["emd"] + 1e-12).all()


def test_mean_per_unit_averages_partners_then_blocks():
    pairs = pd.DataFrame(
        {
            "condition": ["HHI"] * 4 + ["HAI"],
            "block": [1, 1, 1, 2, 1],
            "unit_i": ["S1", "S1", "S2", "S1", "S5"],
            "unit_j": ["S2", "S3", "S3", "S2", "S6"],
            "emd": [1.0, 2.0, 3.0, 5.0, 4.0],
        }
    )
    means = mean_emd_per_unit(pairs)
    # hand-computed: S1 block 1 (1 + 2) / 2 = 1.5, block 2 5 -> 3.25; S2 (2 + 5) / 2 = 3.5
    expected = pd.DataFrame(
        {
            "condition": ["HAI", "HAI", "HHI", "HHI", "HHI"],
            "unit": ["S5", "S6", "S1", "S2", "S3"],
            "emd": [4.0, 4.0, 3.25, 3.5, 2.5],
            "n_blocks": [1, 1, 2, 2, 1],
            "n_comparisons": [1, 1, 3, 3, 2],
        }
    )
    pd.testing.assert_frame_equal(means, expected, check_dtype=False)


def test_pairwise_then_means_on_pair_level_signatures():
    index = pd.DataFrame(
        {"unit": ["S1", "S2", "S3"] * 2, "condition": "HHI", "block": [1, 1, 1, 2, 2, 2]}
    )
    cells = [(0, 0), (1, 0), (3, 0), (0, 0), (0, 1), (0, 2)]
    means = mean_emd_per_unit(pairwise_emd(point_masses(cells, index), jobs=1, progress=False))
    # block 1: S1-S2 0.1, S1-S3 0.3, S2-S3 0.2; block 2: 0.2, 0.4, 0.2
    assert means["emd"].tolist() == pytest.approx([0.25, 0.175, 0.275])


@pytest.mark.parametrize(
    ("change", "message"),
    [
        (lambda i: i.drop(columns="block"), r"lacks column\(s\) \['block'\]"),
        (
            lambda i: i.assign(condition=[None, "HHI", "HHI"]),
            r"'condition' is missing in rows \[0\]",
        ),
        (lambda i: i.assign(unit=["S1", "S1", "S3"]), "unit 'S1' appears more than once"),
    ],
)
def test_bad_signature_index_raises_input_error(change, message):
    index = pd.DataFrame({"unit": ["S1", "S2", "S3"], "condition": "HHI", "block": 1})
    s = point_masses([(0, 0), (1, 1), (2, 2)], change(index))
    with pytest.raises(InputError, match=message):
        pairwise_emd(s, jobs=1, progress=False)


def test_empty_signature_and_bad_arguments_raise_input_error():
    index = pd.DataFrame({"unit": ["S1", "S2"], "condition": "HHI", "block": 1})
    counts = np.zeros((2, 6, 5), np.int64)
    counts[0, 0, 0] = 1
    s = Signatures(index, counts, *EDGES)
    with pytest.raises(InputError, match=r"unit 'S2' .*condition='HHI', block=1.*empty"):
        pairwise_emd(s, jobs=1, progress=False)
    with pytest.raises(InputError, match="ground: expected one of"):
        pairwise_emd(s, ground="manhattan")
    with pytest.raises(InputError, match="expected a Signatures object"):
        pairwise_emd(counts)


def test_no_pair_to_compare_is_not_identifiable():
    index = pd.DataFrame({"unit": ["S1", "S2"], "condition": ["HHI", "HAI"], "block": 1})
    s = point_masses([(0, 0), (1, 1)], index)
    with pytest.raises(NotIdentifiableError, match="no group of"):
        pairwise_emd(s, jobs=1, progress=False)


def test_bad_pairs_table_raises_input_error():
    pairs = pd.DataFrame(
        {"condition": "HHI", "block": 1, "unit_i": ["S1"], "unit_j": ["S2"], "emd": [np.nan]}
    )
    with pytest.raises(InputError, match="'emd' must hold finite numbers; row 0"):
        mean_emd_per_unit(pairs)
    with pytest.raises(InputError, match=r"lacks column\(s\) \['block'\]"):
        mean_emd_per_unit(pairs.drop(columns="block"))
    with pytest.raises(InputError, match=r"'condition' is missing in rows \[0\]"):
        mean_emd_per_unit(pairs.assign(condition=None, emd=1.0))
