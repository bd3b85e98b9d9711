"""Equation (2)'s gains from one participant's speed profiles: V_max, k_v, b_v, vmax_cv.

Equation (2), ``v'' = -b_v v' - k_v (v - V_j (1 - exp(-d)))`` with ``V_j`` the movement's own
``V_max`` (the simulator draws it per movement), has no noise term: the speed is a
deterministic function of the distance to the goal. Integrated three times from the first
moving sample ``t_1`` it needs no derivative of the positions at all:

``sigma(t) = alpha_j tau + beta_j tau^2 / 2 - b_v Sigma_1(t) - k_v Sigma_2(t) + a_j U_3(t)``

with ``tau = t - t_1``, ``sigma`` the path length since ``t_1``, ``Sigma_1, Sigma_2`` its first
and second time integrals, ``U_3`` the third integral of ``1 - exp(-d)`` and ``a_j = k_v V_j``;
``alpha_j, beta_j`` carry the unknown speed and acceleration at ``t_1``. Per movement,
``alpha_j, beta_j, a_j`` are nuisance (projected out, Frisch-Waugh); ``b_v, k_v`` are shared by
the participant's movements, a pooled least-squares fit. A movement whose goal changed on
the way (an actor who hesitated) does not follow equation (2) with the final goal: the fit
starts from the median of per-movement fits and repeatedly leaves out the movements whose
residual exceeds :data:`TRIM` times the median residual.

Everything a fit needs from a movement is a few small arrays (:class:`SpeedStats`), so a
bootstrap replicate only sums them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.integrate import cumulative_trapezoid

#: Movements with a residual above this multiple of the median residual are left out.
TRIM: float = 3.0
#: Rounds of refitting and leaving out.
ROUNDS: int = 4


@dataclass(frozen=True)
class SpeedStats:
    """Per-movement sufficient statistics of the speed fit (rows = movements).

    Attributes
    ----------
    gram : (n, 3, 3) array
        Gram matrix of ``[sigma, Sigma_1, Sigma_2]`` after projecting out the nuisance.
    amp : (n, 3) array
        The nuisance fit's coefficient of ``U_3`` per unit of ``sigma, Sigma_1, Sigma_2``:
        ``a_j = amp . (1, b_v, k_v)``.
    free : (n, 2) array
        ``(b_v, k_v)`` fitted to each movement alone (the robust start).
    scale : (n,) array
        Path length times the square root of the sample count (residual scale).
    """

    gram: np.ndarray
    amp: np.ndarray
    free: np.ndarray
    scale: np.ndarray

    def take(self, rows: np.ndarray) -> SpeedStats:
        """The statistics of movements ``rows`` (a bootstrap draw)."""
        return SpeedStats(self.gram[rows], self.amp[rows], self.free[rows], self.scale[rows])


def speed_stats(
    t: list[np.ndarray],
    x: list[np.ndarray],
    y: list[np.ndarray],
    goals: np.ndarray,
    lead: float = 0.0,
) -> SpeedStats:
    """:class:`SpeedStats` of movements given by samples and goals ``(n, 2)``.

    Each movement's first sample is its last still one; the integration starts at the
    next, the first that moved. Its last sample is the first still one: the hand stopped
    somewhere in the interval before it, abruptly, not by equation (2), so that interval is
    left out. ``lead`` (s) takes the drive ``1 - exp(-d)`` that much later than the speed:
    in the simulator's semi-implicit Euler step of ``h`` the speed of ``[t_n - h, t_n]``
    (centred at ``t_n - h/2``) changes by a second difference driven by the distance at
    ``t_n``, so in continuous time the drive leads the speed by ``h/2``
    (``docs/fitting.md``); 0 for continuous-time gains.
    """
    n = len(t)
    gram, amp = np.zeros((n, 3, 3)), np.zeros((n, 3))
    # a movement too short to fit keeps free = NaN (never used) and a unit scale
    free, scale = np.full((n, 2), np.nan), np.ones(n)
    for j in range(n):
        tt, xx, yy = t[j][1:-1], x[j][1:-1], y[j][1:-1]
        if tt.size < 6:
            continue
        sigma = np.r_[0.0, np.cumsum(np.hypot(np.diff(xx), np.diff(yy)))]
        d = np.hypot(goals[j, 0] - xx, goals[j, 1] - yy)
        if lead > 0:
            d = np.interp(tt + lead, tt, d)
        s1 = cumulative_trapezoid(sigma, tt, initial=0.0)
        s2 = cumulative_trapezoid(s1, tt, initial=0.0)
        u3 = 1.0 - np.exp(-d)
        for _ in range(3):
            u3 = cumulative_trapezoid(u3, tt, initial=0.0)
        tau = tt - tt[0]
        nuisance = np.column_stack([tau, tau * tau / 2.0, u3])
        q, _ = np.linalg.qr(nuisance)
        cols = np.column_stack([sigma, s1, s2])
        resid = cols - q @ (q.T @ cols)
        gram[j] = resid.T @ resid
        amp[j] = np.linalg.lstsq(nuisance, cols, rcond=None)[0][2]
        alone = np.linalg.lstsq(np.column_stack([nuisance, -s1, -s2]), sigma, rcond=None)[0]
        free[j] = alone[3:5]
        scale[j] = sigma[-1] * np.sqrt(sigma.size)
    return SpeedStats(gram=gram, amp=amp, free=free, scale=scale)


@dataclass(frozen=True)
class SpeedFit:
    """Result of :func:`fit_speed` (continuous-time gains, before any Euler correction)."""

    b_v: float
    k_v: float
    v_max: float
    vmax_cv: float
    used: np.ndarray


def fit_speed(stats: SpeedStats) -> SpeedFit | None:
    """Pooled, trimmed least-squares fit of ``b_v, k_v``, then ``V_max`` and its CV.

    ``V_max`` and ``vmax_cv`` come from the per-movement ``V_j = a_j / k_v``, taken as
    log-normal (as the simulator draws them): ``log V_j`` has median ``m`` and robust SD
    ``s`` (1.4826 MAD), ``V_max = exp(m + s^2 / 2)`` (the mean) and
    ``vmax_cv = sqrt(exp(s^2) - 1)``. Returns None when fewer than 3 movements are usable.
    """
    ok = np.isfinite(stats.free).all(axis=1)
    if ok.sum() < 3:
        return None
    theta = np.median(stats.free[ok], axis=0)
    used = ok
    for _ in range(ROUNDS):
        resid = _residuals(stats, theta)
        used = ok & (resid <= TRIM * np.median(resid[ok]))
        if used.sum() < 3:
            return None
        theta = _pooled(stats, used)
    b_v, k_v = (float(v) for v in theta)
    if not (b_v > 0 and k_v > 0):
        return None
    v_j = stats.amp[used] @ np.array([1.0, b_v, k_v]) / k_v
    v_j = v_j[v_j > 0]
    if v_j.size < 3:
        return None
    logs = np.log(v_j)
    m = float(np.median(logs))
    s = 1.4826 * float(np.median(np.abs(logs - m)))
    return SpeedFit(
        b_v=b_v,
        k_v=k_v,
        v_max=float(np.exp(m + s * s / 2.0)),
        vmax_cv=float(np.sqrt(np.expm1(s * s))),
        used=used,
    )


def _pooled(stats: SpeedStats, used: np.ndarray) -> np.ndarray:
    """Least squares of ``sigma`` on ``(-Sigma_1, -Sigma_2)`` over the ``used`` movements."""
    g = stats.gram[used].sum(axis=0)
    # sigma = -b Sigma_1 - k Sigma_2: normal equations in (b, k)
    return np.linalg.solve(g[1:, 1:], -g[1:, 0])


def _residuals(stats: SpeedStats, theta: np.ndarray) -> np.ndarray:
    """Each movement's RMS residual at ``(b_v, k_v) = theta``, per unit of its scale."""
    w = np.array([1.0, theta[0], theta[1]])
    ss = np.einsum("i,nij,j->n", w, stats.gram, w)
    return np.sqrt(np.maximum(ss, 0.0)) / stats.scale
