"""The hand's movement: one Euler update of equations (1) and (2), and a single reach.

The hand moves at speed ``v`` along heading ``phi``: ``p += v (cos phi, sin phi) dt``. The
update is semi-implicit Euler (rates first, then the states they drive), the order in which
a game-engine update applies them; the speed is a magnitude, so it is kept non-negative.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import pandas as pd
from numba.extending import register_jitable

from papa_analysis.errors import InputError
from papa_analysis.inputs import check_number, check_positive, require_instance
from papa_analysis.jit import python_only
from papa_analysis.model.equations import heading_acceleration, speed_acceleration
from papa_analysis.model.params import MovementParams

#: :func:`movement_step`'s argument check: runs when called from Python, not when compiled.
check_scalar = python_only(check_number)


@register_jitable
def movement_step(
    px: float,
    py: float,
    phi: float,
    dphi: float,
    v: float,
    dv: float,
    gx: float,
    gy: float,
    dt: float,
    v_max: float,
    k_v: float,
    b_v: float,
    k_g: float,
    b_g: float,
    c1: float,
    c2: float,
) -> tuple[float, float, float, float, float, float]:
    """Advance the hand by one Euler step of ``dt`` towards the goal ``(gx, gy)``.

    Scalar function (the simulator compiles it with numba; its argument checks run only
    when it is called from Python, see :func:`papa_analysis.jit.python_only`).

    Parameters
    ----------
    px, py : float
        Hand position (m).
    phi, dphi : float
        Heading (rad) and heading rate (rad/s).
    v, dv : float
        Speed (m/s) and its rate (m/s^2).
    gx, gy : float
        Goal position (m).
    dt : float
        Step (s).
    v_max, k_v, b_v, k_g, b_g, c1, c2 : float
        Gains of equations (1) and (2) (see :class:`MovementParams`).

    Returns
    -------
    tuple of float
        ``(px, py, phi, dphi, v, dv)`` after the step.

    Raises
    ------
    InputError
        When called from Python with an argument that is not a finite number.

    Examples
    --------
    >>> s = movement_step(0, 0, 0, 0, 0, 0, 1, 0, 0.0125, 3, 40, 10, 7.5, 3.25, 0.4, 0.4)
    >>> round(float(s[5]), 4)  # the speed's rate after one step
    0.9482
    """
    px = check_scalar(px, "movement_step: px")
    py = check_scalar(py, "movement_step: py")
    phi = check_scalar(phi, "movement_step: phi")
    dphi = check_scalar(dphi, "movement_step: dphi")
    v = check_scalar(v, "movement_step: v")
    dv = check_scalar(dv, "movement_step: dv")
    gx = check_scalar(gx, "movement_step: gx")
    gy = check_scalar(gy, "movement_step: gy")
    dt = check_scalar(dt, "movement_step: dt")
    v_max = check_scalar(v_max, "movement_step: v_max")
    k_v = check_scalar(k_v, "movement_step: k_v")
    b_v = check_scalar(b_v, "movement_step: b_v")
    k_g = check_scalar(k_g, "movement_step: k_g")
    b_g = check_scalar(b_g, "movement_step: b_g")
    c1 = check_scalar(c1, "movement_step: c1")
    c2 = check_scalar(c2, "movement_step: c2")
    ex = gx - px
    ey = gy - py
    d_g = math.hypot(ex, ey)
    theta_g = math.atan2(ey, ex)
    dphi = dphi + heading_acceleration(phi, dphi, theta_g, d_g, b_g, k_g, c1, c2) * dt
    phi = phi + dphi * dt
    dv = dv + speed_acceleration(v, dv, d_g, v_max, b_v, k_v) * dt
    v = v + dv * dt
    if v < 0.0:
        v = 0.0
        dv = 0.0
    px = px + v * math.cos(phi) * dt
    py = py + v * math.sin(phi) * dt
    return px, py, phi, dphi, v, dv


def simulate_reach(
    start: tuple[float, float],
    goal: tuple[float, float],
    params: MovementParams | None = None,
    *,
    rate_hz: float = 80.0,
    max_time_s: float = 10.0,
) -> pd.DataFrame:
    """Simulate one reach from rest at ``start`` to ``goal`` with the heading aimed at it.

    Parameters
    ----------
    start, goal : tuple of float
        ``(x, y)`` in metres.
    params : MovementParams, optional
        Gains; default :class:`MovementParams`.
    rate_hz : float
        Euler update rate (Hz).
    max_time_s : float
        Give up after this long (s).

    Returns
    -------
    pandas.DataFrame
        One row per update: ``time`` (s), ``x``, ``y`` (m), ``speed`` (m/s) and
        ``distance`` to the goal (m). The last row is the first within the arrival tolerance.

    Raises
    ------
    InputError
        If ``start`` or ``goal`` is not a pair of finite numbers, ``params`` not a
        MovementParams, ``rate_hz`` or ``max_time_s`` not positive, or the goal is not
        reached in time.

    Examples
    --------
    >>> r = simulate_reach((0.825, 0.15), (0.125, 0.445))
    >>> bool(1.0 < r["speed"].max() < 1.5)
    True
    """
    px, py = _point(start, "start")
    gx, gy = _point(goal, "goal")
    params = MovementParams() if params is None else params
    require_instance(params, "simulate_reach: params", MovementParams, "a MovementParams")
    rate_hz = check_positive(rate_hz, "simulate_reach: rate_hz")
    max_time_s = check_positive(max_time_s, "simulate_reach: max_time_s")
    dt = 1.0 / rate_hz
    phi, dphi, v, dv = math.atan2(gy - py, gx - px), 0.0, 0.0, 0.0
    rows = [(0.0, px, py, v, math.hypot(gx - px, gy - py))]
    n_max = int(max_time_s * rate_hz)
    p = params
    for k in range(1, n_max + 1):
        px, py, phi, dphi, v, dv = movement_step(
            px,
            py,
            phi,
            dphi,
            v,
            dv,
            gx,
            gy,
            dt,
            p.v_max_mps,
            p.k_v,
            p.b_v,
            p.k_g,
            p.b_g,
            p.c1,
            p.c2,
        )
        d = math.hypot(gx - px, gy - py)
        rows.append((k * dt, px, py, v, d))
        if d < p.arrival_tolerance_m:
            return pd.DataFrame(rows, columns=["time", "x", "y", "speed", "distance"])
    raise InputError(
        f"simulate_reach: the goal {goal} was not reached from {start} within {max_time_s} s "
        f"(closest {np.min([r[4] for r in rows]):.3f} m)"
    )


def _point(value: object, name: str) -> tuple[float, float]:
    """``value`` as a point ``(x, y)`` of finite floats, else InputError."""
    if isinstance(value, str) or not isinstance(value, Sequence | np.ndarray) or len(value) != 2:
        raise InputError(f"simulate_reach: {name} must be a pair (x, y) in metres, got {value!r}")
    x, y = value
    return check_number(x, f"simulate_reach: {name} x"), check_number(
        y, f"simulate_reach: {name} y"
    )
