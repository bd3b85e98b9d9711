"""The compiled sums round exactly as NumPy's, which keeps compiled trees equal to the NumPy
formulation's (C4.5 compares sums at a 1e-6 tolerance, so one ulp can flip a tie)."""

import numpy as np
import pytest

from papa_analysis.decisions._sums import column_sums, pairwise_sum, row_sums


def _values(rng: np.random.Generator, shape: tuple[int, ...]) -> np.ndarray:
    # magnitudes spread over seven decades, so a different order of additions rounds apart
    return rng.random(shape) * 10.0 ** rng.integers(-3, 4, shape)


@pytest.mark.parametrize("n", [*range(0, 140), 255, 256, 257, 1000, 3001])
def test_pairwise_sum_is_numpy_sum(n: int) -> None:
    rng = np.random.default_rng(n)
    for _ in range(5):
        a = _values(rng, (n,))
        assert pairwise_sum(a) == a.sum()


def test_a_left_to_right_loop_would_differ() -> None:
    # guards the test above: at these sizes the order of additions does show
    rng = np.random.default_rng(0)
    differs = 0
    for _ in range(50):
        a = _values(rng, (40,))
        total = 0.0
        for v in a:
            total += v
        differs += total != a.sum()
    assert differs > 0


@pytest.mark.parametrize("k", range(1, 12))
def test_axis_sums_are_numpy_axis_sums(k: int) -> None:
    rng = np.random.default_rng(k)
    for n_rows in range(1, 40):
        d = _values(rng, (n_rows, k))
        assert np.array_equal(column_sums(d), d.sum(axis=0))
        assert np.array_equal(row_sums(d), d.sum(axis=1))
