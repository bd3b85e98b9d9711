"""Analytic test movements: minimum-jerk reaches sampled on uneven timestamps."""

from __future__ import annotations

import numpy as np
import pandas as pd

PEAK_FACTOR = 1.875  # minimum-jerk peak speed / (L / T), reached at half the duration


def min_jerk_position(tau: np.ndarray) -> np.ndarray:
    """Fraction of the distance covered at fraction ``tau`` of a minimum-jerk movement."""
    return 10 * tau**3 - 15 * tau**4 + 6 * tau**5


def min_jerk_speed(tau: np.ndarray, length: float, duration: float) -> np.ndarray:
    """Speed of a minimum-jerk movement of ``length`` m in ``duration`` s."""
    return length / duration * 30 * tau**2 * (1 - tau) ** 2


def uneven_times(
    t0: float, duration: float, rate_hz: float, rng: np.random.Generator
) -> np.ndarray:
    """Samples from t0 to t0 + duration (both included), intervals jittered by +-40 %."""
    n = round(duration * rate_hz)
    steps = rng.uniform(0.6, 1.4, n)
    return t0 + np.concatenate([[0.0], np.cumsum(steps) / steps.sum() * duration])


def reach_frames(
    session: str,
    block: int,
    side: str,
    t: np.ndarray,
    start: tuple[float, float, float],
    end: tuple[float, float, float],
    trial: int = 1,
) -> pd.DataFrame:
    """Frames of ``hand_<side>`` moving from ``start`` to ``end`` over the span of ``t``."""
    tau = (t - t[0]) / (t[-1] - t[0])
    s = min_jerk_position(tau)[:, None]
    xyz = np.asarray(start) + s * (np.asarray(end) - np.asarray(start))
    return pd.DataFrame(
        {
            "session_id": session,
            "block": block,
            "trial": trial,
            "time": t,
            "point": f"hand_{side}",
            "x": xyz[:, 0],
            "y": xyz[:, 1],
            "z": xyz[:, 2],
            "holder": pd.NA,
        }
    )
