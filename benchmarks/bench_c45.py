"""Fit time of C45Classifier (Weka J48 semantics) beside scikit-learn's CART.

Baseline: ``sklearn.tree.DecisionTreeClassifier(criterion="entropy", min_samples_leaf=2)``
on the same generated data (10 numeric features, 3 classes, label noise), measured in the
same run. The best of a few repeats is printed for each, with the ratio.

Run: .venv/bin/python benchmarks/bench_c45.py
"""

from __future__ import annotations

import time

import numpy as np
from sklearn.tree import DecisionTreeClassifier

from papa_analysis.decisions import C45Classifier


def make_data(n_rows: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    X = rng.normal(size=(n_rows, 10)).round(3)
    score = X[:, 0] + 0.5 * X[:, 1] - 0.8 * X[:, 2] * (X[:, 3] > 0) + rng.normal(0, 0.7, n_rows)
    y = np.digitize(score, [-0.7, 0.7])
    return X, y


def best_time(fit, repeats: int) -> float:
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        fit()
        times.append(time.perf_counter() - start)
    return min(times)


def main() -> None:
    print(
        f"{'rows':>8} {'C45Classifier (s)':>18} {'sklearn CART (s)':>17} {'ratio':>7} {'leaves':>7}"
    )
    for n_rows, repeats in [(3_000, 3), (100_000, 1)]:
        X, y = make_data(n_rows)
        ours = C45Classifier()
        cart = DecisionTreeClassifier(criterion="entropy", min_samples_leaf=2, random_state=0)
        t_ours = best_time(lambda: ours.fit(X, y), repeats)  # noqa: B023
        t_cart = best_time(lambda: cart.fit(X, y), repeats)  # noqa: B023
        print(
            f"{n_rows:>8} {t_ours:>18.3f} {t_cart:>17.3f} {t_ours / t_cart:>7.1f} "
            f"{ours.n_leaves_:>7}"
        )


if __name__ == "__main__":
    main()
