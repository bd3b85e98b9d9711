"""Trajectory-like hand positions and histograms, for tests and benchmarks of the heat maps.

Not a model of the task (that is :mod:`papa_analysis.simulate`): hands move along bent,
minimum-jerk paths between the rest positions, the disc-appearance box, pass points near the
coactor's rest and the targets, and wait at rest with a little jitter. This gives histograms
with the structure of real signatures (dense rest blobs, thin curved bands, target spots)
without running the simulator.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from papa_analysis.geometry import TaskGeometry
from papa_analysis.heatmaps.histogram import Histogram2D, trajectory_histogram
from papa_analysis.inputs import RandomState, check_random_state


def _reach(rng: np.random.Generator, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """Samples of one bent, minimum-jerk movement from ``start`` to ``end``."""
    n = int(rng.integers(40, 100))
    t = np.linspace(0.0, 1.0, n)
    s = 10 * t**3 - 15 * t**4 + 6 * t**5
    step = end - start
    normal = np.array([-step[1], step[0]])
    bend = rng.normal(0.0, 0.05)
    path = start + s[:, None] * step + (4 * s * (1 - s) * bend)[:, None] * normal
    return path + rng.normal(0.0, 0.002, path.shape)


def synthetic_hand_positions(
    random_state: RandomState = None,
    *,
    n_trials: int = 150,
    pass_rate: float = 0.3,
    geometry: TaskGeometry | None = None,
) -> np.ndarray:
    """``(x, y)`` samples of both hands over one block of trajectory-like trials.

    Parameters
    ----------
    random_state : int, numpy.random.Generator, SeedSequence or None
        Seed or generator; the same seed gives the same positions.
    n_trials : int, default 150
        Trials in the block.
    pass_rate : float, default 0.3
        Probability that the picker passes the disc instead of placing it.
    geometry : TaskGeometry, optional
        Table, appearance box, targets and rests; default :class:`TaskGeometry()`.

    Returns
    -------
    numpy.ndarray
        Shape ``(n_samples, 2)``, metres.

    Examples
    --------
    >>> synthetic_hand_positions(1, n_trials=2).shape[1]
    2
    """
    rng = check_random_state(random_state)
    g = geometry or TaskGeometry()
    rest = {side: np.array(g.rest(side)) for side in ("A", "B")}
    targets = [np.array(xy) for xy in g.targets.values()]
    paths = []
    for _ in range(n_trials):
        disc = np.array([rng.uniform(*g.appearance_x_m), rng.uniform(*g.appearance_y_m)])
        target = targets[rng.integers(len(targets))]
        picker, other = ("A", "B") if rng.random() < 0.5 else ("B", "A")
        paths.append(_reach(rng, rest[picker], disc))
        if rng.random() < pass_rate:
            hand_off = np.array([rng.uniform(0.2, 0.4), rest[other][1] + rng.normal(0.0, 0.05)])
            legs = [(disc, hand_off), (hand_off, rest[picker]), (rest[other], hand_off)]
            legs += [(hand_off, target), (target, rest[other])]
        else:
            legs = [(disc, target), (target, rest[picker])]
        paths.extend(_reach(rng, a, b) for a, b in legs)
        for side in ("A", "B"):
            waiting = int(rng.integers(50, 150))
            paths.append(rest[side] + rng.normal(0.0, 0.01, (waiting, 2)))
    return np.vstack(paths)


def synthetic_histogram(
    random_state: RandomState = None,
    bins: tuple[int, int] | str = "signature",
    *,
    n_trials: int = 150,
    pass_rate: float = 0.3,
    geometry: TaskGeometry | None = None,
) -> Histogram2D:
    """Histogram of :func:`synthetic_hand_positions` on the grid ``bins`` over the table.

    Examples
    --------
    >>> synthetic_histogram(1, (10, 8), n_trials=3).shape
    (10, 8)
    """
    positions = synthetic_hand_positions(
        random_state, n_trials=n_trials, pass_rate=pass_rate, geometry=geometry
    )
    frames = pd.DataFrame({"point": "synthetic", "x": positions[:, 0], "y": positions[:, 1]})
    return trajectory_histogram(frames, bins, geometry=geometry, points=("synthetic",))
