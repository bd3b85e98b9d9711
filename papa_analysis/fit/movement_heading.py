"""Equation (1)'s gains and the heading noise from one participant's paths.

The heading ``phi`` of a movement is the direction of the chord between two samples
(every :data:`STRIDE`-th sample, so that each chord spans a few model updates), its rate
and acceleration are finite differences of those chord headings, and the heading error
``e = wrap(phi - theta_g)`` is taken against the movement's goal. Equation (1) with
``K(d) = k_g (exp(-c1 d) + c2)`` is linear in ``b_g, k_g``:

``phi''_j = -b_g phi'_j - k_g (exp(-c1 d_j) + c2) e_j + noise``.

The noise (heading diffusion, a white noise in ``phi''``) enters the finite-difference
rate and error of the same window, so least squares is biased (towards zero, by half and
more). The fit is two-stage least squares with instruments from *before* the window —
the rate of the chord two before and the stiffness terms of the two chords before — which
the window's noise cannot reach. Only chords faster than :data:`MIN_SPEED_MPS` and farther
than :data:`MIN_DISTANCE_M` from the goal are used (the heading of a slow hand, and the
bearing of a goal a few centimetres away, are poorly determined); a caller whose goal is
known only to within a few millimetres asks for a larger distance per movement
(``min_distance`` of :func:`heading_stats`), since a misplaced goal turns the bearing by
its offset over the distance.

The heading diffusion ``D`` follows from the residual variance: a residual is a fixed
linear function of the noise in its window, so ``E[u^2] = kappa D^2``, where ``kappa``
depends on the gains, the update step and the sampling; :func:`noise_scale` computes it by
simulating equation (1) with ``D = 1`` at the participant's fitted gains, speed, sampling
interval and jitter, and passing the simulated path through the same estimator.

Per movement, the estimator needs only cross-products (:class:`HeadingStats`), so a
bootstrap replicate only sums them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Use every STRIDE-th sample: a chord then spans about two model updates.
STRIDE: int = 2
#: Chords slower than this (m/s) are left out.
MIN_SPEED_MPS: float = 0.2
#: Rows closer than this to the goal (m) are left out.
MIN_DISTANCE_M: float = 0.05
#: Instruments per row: rate two chords back, stiffness terms one and two chords back.
N_INSTRUMENTS: int = 3


@dataclass(frozen=True)
class HeadingStats:
    """Per-movement cross-products of the heading regression (rows = movements).

    With ``a`` the heading accelerations, ``X = [-phi', -K e]`` (``K`` without ``k_g``) the
    regressors and ``Z`` the instruments of a movement's rows:

    Attributes
    ----------
    zz : (n, 3, 3) array
        ``Z'Z``.
    zx : (n, 3, 2) array
        ``Z'X``.
    za : (n, 3) array
        ``Z'a``.
    xx : (n, 2, 2) array
        ``X'X``.
    xa : (n, 2) array
        ``X'a``.
    aa : (n,) array
        ``a'a``.
    rows : (n,) array
        Rows used.
    speed : (n,) array
        Median chord speed of the rows (m/s), for :func:`noise_scale`.
    stiffness : (n,) array
        Median ``exp(-c1 d) + c2`` of the rows.
    period : (n,) array
        Median chord duration (s).
    jitter : (n,) array
        Relative jitter ``j`` of the sampling intervals (taken as uniform on
        ``median x (1 +- j)``).
    """

    zz: np.ndarray
    zx: np.ndarray
    za: np.ndarray
    xx: np.ndarray
    xa: np.ndarray
    aa: np.ndarray
    rows: np.ndarray
    speed: np.ndarray
    stiffness: np.ndarray
    period: np.ndarray
    jitter: np.ndarray

    def take(self, rows: np.ndarray) -> HeadingStats:
        """The statistics of movements ``rows`` (a bootstrap draw)."""
        return HeadingStats(*(getattr(self, f)[rows] for f in self.__dataclass_fields__))


def heading_rows(
    t: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    goal: tuple[float, float],
    c1: float,
    c2: float,
    min_distance: float = MIN_DISTANCE_M,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Accelerations ``a``, regressors ``X``, instruments ``Z``, speeds and stiffness
    factors ``exp(-c1 d) + c2`` of the rows of one path.

    ``t, x, y`` are the samples of a movement (or of a simulated path); rows that fail the
    speed condition or lie closer than ``min_distance`` to the goal are left out.
    """
    t, x, y = t[::STRIDE], x[::STRIDE], y[::STRIDE]
    if t.size < 7:
        return np.empty(0), np.empty((0, 2)), np.empty((0, N_INSTRUMENTS)), *np.empty((2, 0))
    dt = np.diff(t)
    dx, dy = np.diff(x), np.diff(y)
    speed = np.hypot(dx, dy) / dt
    phi = np.unwrap(np.arctan2(dy, dx))
    mid = (t[1:] + t[:-1]) / 2.0
    mx, my = (x[1:] + x[:-1]) / 2.0, (y[1:] + y[:-1]) / 2.0
    d = np.hypot(goal[0] - mx, goal[1] - my)
    err = (phi - np.arctan2(goal[1] - my, goal[0] - mx) + np.pi) % (2.0 * np.pi) - np.pi
    factor = np.exp(-c1 * d) + c2
    stiff = factor * err
    j = np.arange(3, phi.size - 1)
    slope_after = (phi[j + 1] - phi[j]) / (mid[j + 1] - mid[j])
    slope_before = (phi[j] - phi[j - 1]) / (mid[j] - mid[j - 1])
    a = 2.0 * (slope_after - slope_before) / (mid[j + 1] - mid[j - 1])
    rate = (phi[j + 1] - phi[j - 1]) / (mid[j + 1] - mid[j - 1])
    lagged_rate = (phi[j - 2] - phi[j - 3]) / (mid[j - 2] - mid[j - 3])
    slowest = np.minimum.reduce([speed[j - 3], speed[j - 2], speed[j - 1], speed[j], speed[j + 1]])
    keep = (d[j] > min_distance) & (slowest > MIN_SPEED_MPS)
    xmat = np.column_stack([-rate, -stiff[j]])
    zmat = np.column_stack([lagged_rate, stiff[j - 2], stiff[j - 3]])
    return a[keep], xmat[keep], zmat[keep], speed[j][keep], factor[j][keep]


def heading_stats(
    t: list[np.ndarray],
    x: list[np.ndarray],
    y: list[np.ndarray],
    goals: np.ndarray,
    c1: float,
    c2: float,
    min_distance: np.ndarray | None = None,
) -> HeadingStats:
    """:class:`HeadingStats` of movements given by samples and goals ``(n, 2)``.

    ``min_distance`` (m, one per movement; default :data:`MIN_DISTANCE_M`) leaves out the
    rows closer than that to the goal.
    """
    n = len(t)
    zz, zx, za = np.zeros((n, 3, 3)), np.zeros((n, 3, 2)), np.zeros((n, 3))
    xx, xa, aa = np.zeros((n, 2, 2)), np.zeros((n, 2)), np.zeros(n)
    rows = np.zeros(n, dtype=np.int64)
    speed, stiffness = np.full(n, np.nan), np.full(n, np.nan)
    period, jitter = np.full(n, np.nan), np.full(n, np.nan)
    for k in range(n):
        # from the first moving sample: the first chord of a movement has no heading yet
        tt, xx_, yy = t[k][1:], x[k][1:], y[k][1:]
        near = MIN_DISTANCE_M if min_distance is None else float(min_distance[k])
        goal = (goals[k, 0], goals[k, 1])
        a, xm, zm, v, factor = heading_rows(tt, xx_, yy, goal, c1, c2, near)
        rows[k] = a.size
        if not a.size:
            continue
        zz[k], zx[k], za[k] = zm.T @ zm, zm.T @ xm, zm.T @ a
        xx[k], xa[k], aa[k] = xm.T @ xm, xm.T @ a, a @ a
        speed[k], stiffness[k] = np.median(v), np.median(factor)
        step = np.diff(tt)
        period[k] = np.median(step) * STRIDE
        # intervals uniform on median x (1 +- j) have an interquartile range of j x median
        q25, q50, q75 = np.quantile(step, [0.25, 0.5, 0.75])
        jitter[k] = (q75 - q25) / q50
    return HeadingStats(zz, zx, za, xx, xa, aa, rows, speed, stiffness, period, jitter)


@dataclass(frozen=True)
class HeadingFit:
    """Result of :func:`fit_heading` (continuous-time values, before any Euler correction)."""

    b_g: float
    k_g: float
    residual_var: float
    rows: int
    used: int


def fit_heading(stats: HeadingStats, used: np.ndarray) -> HeadingFit | None:
    """Pooled two-stage least squares over the ``used`` movements; None if undetermined."""
    used = used & (stats.rows > 0)
    n_rows = int(stats.rows[used].sum())
    if used.sum() < 3 or n_rows < 20:
        return None
    zz, zx, za = stats.zz[used].sum(0), stats.zx[used].sum(0), stats.za[used].sum(0)
    try:
        w = np.linalg.solve(zz, np.column_stack([zx, za]))
        lhs = zx.T @ w[:, :2]
        beta = np.linalg.solve(lhs, zx.T @ w[:, 2])
    except np.linalg.LinAlgError:
        return None
    if not (beta[0] > 0 and beta[1] > 0):
        return None
    xx, xa, aa = stats.xx[used].sum(0), stats.xa[used].sum(0), stats.aa[used].sum()
    ss = aa - 2.0 * beta @ xa + beta @ xx @ beta
    return HeadingFit(
        b_g=float(beta[0]),
        k_g=float(beta[1]),
        residual_var=float(ss / n_rows),
        rows=n_rows,
        used=int(used.sum()),
    )


def noise_scale(
    b_g: float,
    stiffness: float,
    speed: float,
    period: float,
    jitter: float,
    update_dt: float,
    *,
    duration_s: float = 120.0,
    random_state: int = 0,
) -> float:
    """``kappa``: the residual variance of the heading estimator per unit ``D^2``.

    Equation (1) linearised about a goal far ahead (bearing 0, stiffness ``stiffness``
    = ``K``, continuous-time ``b_g``), driven by white noise of unit intensity, is
    integrated with the simulator's semi-implicit Euler step ``update_dt`` (a fine 1 ms
    for continuous time), the hand moving at ``speed``; the path is sampled every
    ``period / STRIDE`` s with relative jitter ``jitter`` and goes through
    :func:`heading_rows` and the residual of the known gains.
    """
    rng = np.random.default_rng(random_state)
    dt0 = update_dt if update_dt > 0 else 1e-3
    # the simulator's gains whose Euler update behaves like these continuous-time ones
    euler = 1.0 + b_g * dt0 / 2.0
    b, k = b_g / euler, stiffness / euler
    n = int(duration_s / dt0)
    steps = dt0 * (1.0 + 0.1 * rng.uniform(-1.0, 1.0, n)) if update_dt > 0 else np.full(n, dt0)
    kicks = rng.standard_normal(n) * np.sqrt(steps)
    px, py, times = _path(steps, kicks, b, k, speed)
    sample = period / STRIDE
    log = np.cumsum(sample * (1.0 + jitter * rng.uniform(-1.0, 1.0, int(duration_s / sample))))
    log = log[log < times[-1]]
    lx, ly = np.interp(log, times, px), np.interp(log, times, py)
    # a goal far ahead along x: bearing ~0 everywhere; c1 = c2 = 0 makes the factor 1
    goal = (float(lx[-1]) + 1e6, 0.0)
    a, xm, *_ = heading_rows(log, lx, ly, goal, 0.0, 0.0)
    resid = a - xm @ np.array([b_g, stiffness])
    return float(np.mean(resid**2))


def _path(
    steps: np.ndarray, kicks: np.ndarray, b: float, k: float, speed: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions and times of a hand at constant speed whose heading follows equation (1)
    with the goal far ahead, by the simulator's semi-implicit Euler update."""
    n = steps.size
    phi = np.empty(n)
    p, dp = 0.0, 0.0
    for i in range(n):
        h = steps[i]
        dp = dp + kicks[i]  # the simulator kicks the rate, then takes the Euler step
        dp = dp + (-b * dp - k * p) * h
        p = p + dp * h
        phi[i] = p
    px = np.r_[0.0, np.cumsum(speed * np.cos(phi) * steps)]
    py = np.r_[0.0, np.cumsum(speed * np.sin(phi) * steps)]
    return px, py, np.r_[0.0, np.cumsum(steps)]
