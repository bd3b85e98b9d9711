"""Where a hand leaves or reaches its rest position around trial events (compiled).

Called once per subtask end for every trial of a study (tens of thousands of calls), each
on a window of one hand's samples between two events. ``time`` is strictly increasing,
``rest`` flags the samples at rest and ``speed`` is the planar speed (NaN at drop-outs).
Both functions return a sample index, or -1 when the hand was not at rest in the window.
"""

from __future__ import annotations

import numpy as np

from papa_analysis.jit import njit_cached


@njit_cached
def _fastest_stretch(speed: np.ndarray, lo: int, hi: int, fraction: float) -> tuple[int, int]:
    """First and last sample of the run, with speed at least ``fraction`` x its peak, around
    the fastest sample of ``speed[lo:hi]`` (the first one at a tie); (-1, -1) when that
    window holds no finite speed. NaN ends a run (a drop-out ends a movement)."""
    finite = False
    for j in range(lo, hi):
        if np.isfinite(speed[j]):
            finite = True
            break
    if not finite:
        return -1, -1
    peak, best = -1, -np.inf
    for j in range(lo, hi):
        if speed[j] > best or (peak < 0 and speed[j] == best):
            peak, best = j, speed[j]
    threshold = fraction * speed[peak]
    start, end = peak, peak
    while start > 0 and speed[start - 1] >= threshold:
        start -= 1
    while end + 1 < speed.size and speed[end + 1] >= threshold:
        end += 1
    return start, end


@njit_cached
def departure_index(
    time: np.ndarray,
    rest: np.ndarray,
    speed: np.ndarray,
    after: float,
    before: float,
    fraction: float,
) -> int:
    """Onset of the movement that left rest for an event at ``before``.

    The hand's last at-rest sample in ``(after, before]`` marks the departure; the start is
    the onset of the fastest movement between it and ``before``, not earlier than
    ``after`` nor than the start of that stay at rest (the departure sample itself when
    there is no finite speed).
    """
    r = -1
    for j in range(time.size):
        if rest[j] and time[j] > after and time[j] <= before:
            r = j
    if r < 0:
        return -1
    hi = np.searchsorted(time, before, side="right")
    start = _fastest_stretch(speed, r, hi, fraction)[0]
    if start < 0:
        return r
    lo = 0
    for j in range(r, -1, -1):
        if not rest[j]:
            lo = j + 1
            break
    lo = max(np.searchsorted(time, after, side="right"), lo)
    return max(start, lo)


@njit_cached
def arrival_index(
    time: np.ndarray,
    rest: np.ndarray,
    speed: np.ndarray,
    after: float,
    before: float,
    fraction: float,
) -> int:
    """End of the movement that reached rest after an event at ``after``.

    The first at-rest sample in ``(after, before)`` marks the arrival; the end is the
    offset of the fastest movement between ``after`` and it, not later than ``before``
    nor than the end of that stay at rest (the arrival sample itself when there is no
    finite speed).
    """
    a = -1
    for j in range(time.size):
        if rest[j] and time[j] > after and time[j] < before:
            a = j
            break
    if a < 0:
        return -1
    lo = np.searchsorted(time, after, side="left")
    end = _fastest_stretch(speed, lo, a + 1, fraction)[1]
    if end < 0:
        return a
    hi = time.size
    for j in range(a, time.size):
        if not rest[j]:
            hi = j
            break
    hi = min(np.searchsorted(time, before, side="left"), hi) - 1
    return min(end, hi)
