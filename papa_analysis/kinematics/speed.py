"""Speed from sampled positions on their real (unevenly spaced) timestamps.

Differentiation (one formula everywhere): the second-order finite difference for uneven
spacing, the derivative at ``t_i`` of the parabola through three neighbouring samples.
Inside a segment, with ``h1 = t_i - t_{i-1}`` and ``h2 = t_{i+1} - t_i``::

    f'(t_i) = -h2 / (h1 (h1 + h2)) f_{i-1} + (h2 - h1) / (h1 h2) f_i + h1 / (h2 (h1 + h2)) f_{i+1}

and at the first (last) sample the one-sided three-point formula of the same order on the
first (last) three samples. Both are exact for quadratic motion and equal
``numpy.gradient(f, t, edge_order=2)``. Speed is the Euclidean norm of the velocity.

Optional smoothing (``smooth=("savgol", window_s, polyorder)``) filters *positions* before
differentiating: Savitzky–Golay filters assume even spacing, so each segment is resampled by
linear interpolation onto an even grid at its median sampling interval, filtered there with a
window of ``window_s`` seconds (rounded to an odd number of grid samples; scipy's
``mode="interp"`` fits the edge windows), and the smoothed positions are read back at the
original timestamps, which the differentiation then uses.

Missing positions (NaN, a tracking drop-out): without smoothing, the speed is NaN at every
sample whose three-sample stencil touches a NaN; smoothing refuses NaN (interpolating across
a drop-out is a repair the caller must choose explicitly).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from scipy.signal import savgol_filter

from papa_analysis.differentiate import central_difference
from papa_analysis.errors import InputError
from papa_analysis.inputs import check_numbers, is_finite_number, is_integer

#: Smoothing specification: ``None`` or ``("savgol", window_s, polyorder)``.
Smooth = tuple[str, float, int] | None


def speed(t: npt.ArrayLike, xyz: npt.ArrayLike, *, smooth: Smooth = None) -> np.ndarray:
    """Speed (norm of the velocity) at every sample of one movement.

    Parameters
    ----------
    t : array_like, shape (n,)
        Sample times (s), finite and strictly increasing, n >= 3; need not be evenly spaced.
    xyz : array_like, shape (n,) or (n, d)
        Positions (m), one row per sample (e.g. x, y, z columns).
    smooth : None or ("savgol", window_s, polyorder)
        Savitzky–Golay smoothing of the positions first, with a window of ``window_s``
        seconds and polynomial order ``polyorder`` (see the module notes for how uneven
        sampling is handled). Default: no smoothing.

    Returns
    -------
    numpy.ndarray, shape (n,)
        Speed (m/s) at each sample; NaN where the stencil touches a missing position.

    Raises
    ------
    InputError
        If there are fewer than 3 samples, times are not finite and strictly increasing,
        shapes disagree, the smoothing spec is malformed, the segment is shorter than the
        smoothing window, or positions are missing while smoothing.

    Examples
    --------
    >>> t = np.array([0.0, 0.1, 0.25, 0.3])
    >>> speed(t, np.column_stack([2 * t, np.zeros(4)])).round(12).tolist()
    [2.0, 2.0, 2.0, 2.0]
    """
    tv = np.asarray(check_numbers(t, "speed: t"))
    fv = np.asarray(check_numbers(xyz, "speed: xyz"))
    if fv.ndim == 1:
        fv = fv[:, None]
    if tv.ndim != 1 or fv.ndim != 2 or len(fv) != len(tv):
        raise InputError(
            f"speed: t must be 1-D and xyz (n,) or (n, d) with the same n; got shapes "
            f"{tv.shape} and {np.shape(xyz)}"
        )
    if len(tv) < 3:
        raise InputError(
            f"speed: a segment needs at least 3 samples to differentiate, got {len(tv)}"
        )
    if not np.isfinite(tv).all():
        bad = np.flatnonzero(~np.isfinite(tv)).tolist()
        raise InputError(f"speed: t has non-finite values at indices {bad}")
    step = np.diff(tv)
    if (step <= 0).any():
        i = int(np.flatnonzero(step <= 0)[0])
        raise InputError(
            f"speed: t must be strictly increasing; t[{i}] = {float(tv[i])!r} is followed by "
            f"t[{i + 1}] = {float(tv[i + 1])!r}"
        )
    check_smooth(smooth)
    if smooth is not None:
        fv = smooth_positions(tv, fv, smooth)
    velocity = central_difference(tv, fv, np.array([0]), np.array([len(tv)]))
    return np.sqrt((velocity**2).sum(axis=1))


def check_smooth(smooth: Smooth) -> None:
    """Check a smoothing specification.

    Parameters
    ----------
    smooth : None or ("savgol", window_s, polyorder)
        As in :func:`speed`.

    Raises
    ------
    InputError
        Unless ``smooth`` is None or ``("savgol", window_s > 0, polyorder >= 0 integer)``.

    Examples
    --------
    >>> check_smooth(("savgol", 0.1, 2))
    """
    if smooth is None:
        return
    ok = (
        isinstance(smooth, tuple)
        and len(smooth) == 3
        and smooth[0] == "savgol"
        and is_finite_number(smooth[1])
        and np.isfinite(smooth[1])
        and smooth[1] > 0
        and is_integer(smooth[2])
        and smooth[2] >= 0
    )
    if not ok:
        raise InputError(
            f"smooth must be None or ('savgol', window_s > 0, polyorder >= 0 integer), "
            f"got {smooth!r}"
        )


def smooth_positions(t: np.ndarray, f: np.ndarray, smooth: tuple[str, float, int]) -> np.ndarray:
    """Savitzky–Golay-smoothed positions of one segment at its own timestamps.

    Parameters
    ----------
    t : numpy.ndarray, shape (n,)
        Strictly increasing times.
    f : numpy.ndarray, shape (n, d)
        Positions, no NaN.
    smooth : ("savgol", window_s, polyorder)
        As in :func:`speed`.

    Returns
    -------
    numpy.ndarray, shape (n, d)
        Smoothed positions.

    Raises
    ------
    InputError
        If ``f`` has NaN, the window covers no more samples than ``polyorder``, or the
        segment is shorter than the window.

    Examples
    --------
    >>> t = np.linspace(0, 1, 21)
    >>> line = np.column_stack([t, 2 * t])
    >>> bool(np.allclose(smooth_positions(t, line, ("savgol", 0.25, 2)), line))
    True
    """
    _, window_s, polyorder = smooth
    if np.isnan(f).any():
        raise InputError(
            "smoothing needs complete positions: the segment has missing (NaN) samples; "
            "interpolate the drop-out explicitly or differentiate without smoothing"
        )
    dt = float(np.median(np.diff(t)))
    n_grid = round((t[-1] - t[0]) / dt) + 1
    grid = np.linspace(t[0], t[-1], n_grid)
    step = (t[-1] - t[0]) / (n_grid - 1)
    window = round(window_s / step)
    window += 1 - window % 2  # savgol needs an odd window
    if window <= polyorder:
        raise InputError(
            f"smoothing window {window_s} s spans {window} sample(s) at the median interval "
            f"{dt:.4g} s; it must span more than polyorder = {polyorder}"
        )
    if window > n_grid:
        raise InputError(
            f"segment of {t[-1] - t[0]:.4g} s ({n_grid} resampled samples) is shorter than "
            f"the smoothing window ({window} samples = {window_s} s)"
        )
    even = np.column_stack([np.interp(grid, t, f[:, j]) for j in range(f.shape[1])])
    filtered = savgol_filter(even, window, polyorder, axis=0, mode="interp")
    return np.column_stack([np.interp(t, grid, filtered[:, j]) for j in range(f.shape[1])])
