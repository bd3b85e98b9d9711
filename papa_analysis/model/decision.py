"""Action selection: the bistable decision system ``x' = -alpha + x - x^3`` (equations 3, 5).

At every model update the agent integrates the decision from its *current* state for 100
Euler steps of 0.01 (paper, section 3.2), so a decision persists until the drive ``alpha``
moves past the critical value: hysteresis. The system is the gradient flow of
``V(x) = alpha x - x^2/2 + x^4/4``; it has two stable fixed points for
``|alpha| < 2 / (3 sqrt 3) ~ 0.385`` (the paper quotes about 0.35) and one otherwise.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from numba.extending import register_jitable
from numpy.typing import ArrayLike

from papa_analysis.errors import InputError
from papa_analysis.inputs import check_numbers, is_integer, require_columns

#: The saddle-node value of ``|alpha|``: ``2 / (3 sqrt 3)``.
CRITICAL_ALPHA: float = 2.0 / (3.0 * math.sqrt(3.0))


def critical_alpha() -> float:
    """The drive beyond which the decision system has a single stable state.

    Returns
    -------
    float
        ``2 / (3 sqrt 3)``, about 0.3849.

    Examples
    --------
    >>> round(critical_alpha(), 4)
    0.3849
    """
    return CRITICAL_ALPHA


@register_jitable
def euler_decision(x: ArrayLike, alpha: ArrayLike, n_steps: int, step: float) -> ArrayLike:
    """``n_steps`` Euler steps of ``x' = -alpha + x - x^3`` from ``x`` (no input checks).

    The unchecked kernel behind :func:`integrate_decision`; the simulator compiles it.
    Works on floats and, elementwise, on arrays.
    """
    # x + step * decision_rate(x, alpha), regrouped as ((1 + step) x - step alpha)
    # - (step x) x^2: the same Euler step with a shorter chain of dependent operations
    # (about 1.5 times faster compiled; equal to rounding, see the tests).
    grow = 1.0 + step
    push = step * alpha
    for _ in range(n_steps):
        x = (grow * x - push) - (step * x) * (x * x)
    return x


def integrate_decision(
    x0: ArrayLike, alpha: ArrayLike, *, n_steps: int = 100, step: float = 0.01
) -> np.ndarray:
    """Integrate the decision system from ``x0`` under a constant drive ``alpha``.

    Parameters
    ----------
    x0 : float or array
        Current decision state(s).
    alpha : float or array
        Drive(s), broadcast against ``x0``.
    n_steps : int
        Euler steps (the paper: 100).
    step : float
        Step size (the paper: 0.01).

    Returns
    -------
    numpy.ndarray
        The state(s) after ``n_steps`` steps.

    Raises
    ------
    InputError
        If ``n_steps`` is negative, ``step`` is not positive, or an input is not finite.

    Examples
    --------
    >>> float(integrate_decision(0.0, -0.5)) > 0  # a negative drive makes x positive: act
    True
    """
    if not is_integer(n_steps) or n_steps < 0:
        raise InputError(f"integrate_decision: n_steps must be an integer >= 0, got {n_steps!r}")
    if not (math.isfinite(step) and step > 0):
        raise InputError(f"integrate_decision: step must be > 0, got {step!r}")
    x = np.asarray(check_numbers(x0, "integrate_decision: x0", finite=True))
    a = np.asarray(check_numbers(alpha, "integrate_decision: alpha", finite=True))
    x, a = np.broadcast_arrays(x, a)
    return np.asarray(euler_decision(x.astype(float), a, int(n_steps), float(step)))


def potential(x: ArrayLike, alpha: ArrayLike) -> ArrayLike:
    """The decision potential ``V(x) = alpha x - x^2/2 + x^4/4`` (so ``x' = -V'(x)``).

    Parameters
    ----------
    x, alpha : float or array
        State and drive (broadcast).

    Returns
    -------
    float or array
        ``V(x)``.

    Examples
    --------
    >>> potential(1.0, 0.0)
    -0.25
    """
    x = check_numbers(x, "potential: x")
    alpha = check_numbers(alpha, "potential: alpha")
    return alpha * x - x * x / 2.0 + x**4 / 4.0


def fixed_points(alpha: ArrayLike) -> pd.DataFrame:
    """Fixed points of ``x' = -alpha + x - x^3`` and their stability.

    Parameters
    ----------
    alpha : float or array
        Drive value(s).

    Returns
    -------
    pandas.DataFrame
        One row per (alpha, fixed point): ``alpha``; ``x``, the real root of
        ``x^3 - x + alpha = 0``; ``slope``, ``1 - 3 x^2`` (the linearised rate); ``stable``,
        True when ``slope < 0``. Sorted by alpha then x. At ``|alpha| = 2/(3 sqrt 3)`` the
        double root is reported once with slope 0 (not stable).

    Raises
    ------
    InputError
        If an alpha is not finite.

    Examples
    --------
    >>> fixed_points(0.0)["x"].round(6).tolist()
    [-1.0, 0.0, 1.0]
    >>> fixed_points(0.5)["stable"].tolist()
    [True]
    """
    alphas = np.atleast_1d(check_numbers(alpha, "fixed_points: alpha", finite=True))
    rows = []
    for a in alphas:
        for x in _real_roots(float(a)):
            slope = 1.0 - 3.0 * x * x
            rows.append((a, x, slope, slope < -1e-9))
    return pd.DataFrame(rows, columns=["alpha", "x", "slope", "stable"])


def _real_roots(alpha: float) -> list[float]:
    # x^3 - x + alpha = 0 in closed form: three real roots inside the bistable range
    # (trigonometric form), one outside (Cardano), a double root at the boundary.
    disc = 4.0 - 27.0 * alpha * alpha
    if abs(disc) <= 1e-12:
        double = math.copysign(1.0 / math.sqrt(3.0), alpha)
        return sorted([-2.0 * double, double])
    if disc > 0:
        r = 2.0 / math.sqrt(3.0)
        phi = math.acos(-alpha * 3.0 * math.sqrt(3.0) / 2.0) / 3.0
        return sorted(r * math.cos(phi - 2.0 * math.pi * k / 3.0) for k in range(3))
    s = math.sqrt(alpha * alpha / 4.0 - 1.0 / 27.0)
    return [float(np.cbrt(-alpha / 2.0 + s) + np.cbrt(-alpha / 2.0 - s))]


def hysteresis_sweep(
    alphas: ArrayLike,
    *,
    x0: float = 0.0,
    n_steps: int = 100,
    step: float = 0.01,
    updates_per_alpha: int = 1,
) -> pd.DataFrame:
    """Sweep the drive through ``alphas``, integrating from the current state each time.

    This is what an agent does when a task parameter changes slowly: at each value of
    alpha it runs ``updates_per_alpha`` model updates of ``n_steps`` Euler steps, starting
    from where the previous value left the state.

    Parameters
    ----------
    alphas : array
        The drive values, in sweep order (e.g. up then down).
    x0 : float
        Initial state.
    n_steps, step : int, float
        Euler steps per update and step size.
    updates_per_alpha : int
        Updates at each alpha value.

    Returns
    -------
    pandas.DataFrame
        One row per alpha value: ``index`` (sweep position), ``alpha``, ``x`` (state after the
        updates) and ``act`` (``x > 0``).

    Raises
    ------
    InputError
        If ``alphas`` is empty or not finite, or a count is not positive.

    Examples
    --------
    >>> up = np.linspace(-0.6, 0.6, 49)
    >>> sweep = hysteresis_sweep(np.concatenate([up, up[::-1]]), x0=1.0, updates_per_alpha=20)
    >>> switch_points(sweep)["alpha"].round(3).tolist()  # just past +-0.385 each way
    [0.4, -0.4]
    """
    a = np.ravel(check_numbers(alphas, "hysteresis_sweep: alphas", finite=True))
    if not is_integer(updates_per_alpha) or updates_per_alpha < 1:
        raise InputError(
            "hysteresis_sweep: updates_per_alpha must be an integer >= 1, "
            f"got {updates_per_alpha!r}"
        )
    if not math.isfinite(x0):
        raise InputError(f"hysteresis_sweep: x0 must be finite, got {x0!r}")
    x = float(x0)
    states = np.empty(a.size)
    for k, alpha in enumerate(a):
        for _ in range(updates_per_alpha):
            x = float(integrate_decision(x, alpha, n_steps=n_steps, step=step))
        states[k] = x
    return pd.DataFrame({"index": np.arange(a.size), "alpha": a, "x": states, "act": states > 0})


def switch_points(sweep: pd.DataFrame) -> pd.DataFrame:
    """Where a sweep's decision changed sign.

    Parameters
    ----------
    sweep : pandas.DataFrame
        Output of :func:`hysteresis_sweep` (columns ``index, alpha, act``).

    Returns
    -------
    pandas.DataFrame
        One row per switch: ``index`` and ``alpha`` of the first value with the new decision,
        and ``act``, the new decision.

    Raises
    ------
    InputError
        If a needed column is missing.

    Examples
    --------
    >>> s = pd.DataFrame({"index": [0, 1, 2], "alpha": [0.1, 0.5, 0.1],
    ...                   "act": [True, False, False]})
    >>> switch_points(s)["alpha"].tolist()
    [0.5]
    """
    require_columns(sweep, "switch_points: sweep", ["index", "alpha", "act"])
    act = sweep["act"].to_numpy(dtype=bool)
    changed = np.flatnonzero(act[1:] != act[:-1]) + 1
    return sweep.iloc[changed][["index", "alpha", "act"]].reset_index(drop=True)
