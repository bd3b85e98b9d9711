"""The compiled per-update loop of one block: two actors, one disc, a logger.

Everything that happens per model update — both actors' decisions (100 Euler steps each),
their movements (equations 1-2), contacts, releases, placements, timeouts and the logger's
samples — runs inside :func:`run_block`, compiled by numba and cached on disk
(:func:`papa_analysis.jit.njit_cached`: a second run loads the machine code). No Python is
interpreted per update.

Control structure (paper, section 3.2 and Figure 6; design notes, section 5), per actor:

- disc on the table, free: integrate the pick-up decision (equations 5-6) from its current
  state; goal = the disc if ``x_pickup > 0`` else the rest position. A simulated human's
  drive also carries its perception noise and an urgency that grows while the disc lies
  untouched (so two actors who both hold back do not wait for ever);
- holding the disc it picked up: integrate the pass decision (equations 3-4); goal = a pass
  point near the coactor's rest hand if ``x_pass > 0`` else the target (the hand aims so that
  the disc, held at the offset where it was touched, lands there). A receiver carries the
  disc to its target (no back-and-forth passing was observed, paper section 2.1.3);
- otherwise (coactor holds it, no disc, or just released a pass): goal = the rest position.

Task mechanics: a pick-up is contact (hand within the geometry's contact distance of the
disc, hand at table level) of an actor reaching for the disc; only one holder at a time. A
pass is released by lifting the hand above ``lift_height_m`` at the pass point; the
released disc can then be picked up by either actor, but the passer first returns to rest
(``pass-to-rest``) before it decides on that disc again. A held disc whose path comes within
the arrival tolerance of its target is placed (even if its holder was heading elsewhere);
the next disc appears after the inter-trial delay, and the actors move from wherever they
are. A hand at a standstill has no heading: a movement from standstill starts aimed at its
goal (plus an aiming error for humans), so equation (1) shapes turns during movements. A
reaction delay holds an actor's previous goal after an event (disc appears, coactor picks up
or releases); the decision itself integrates throughout, so the delay postpones the
response, not the perception. A hand stops briefly as it picks a disc up (the disc attaches
on contact) and pauses after it places one. PAPA draws each pass point uniformly from the
pass set; a human releases around a preferred point of its own.

Decisions for both actors are computed from the state at time ``t`` before either moves, so
neither sees the other's future. Decision states persist across updates and trials
(hysteresis) and are reset to 0 at the start of a block.

Logging: the logger's clock runs at its own (jittered) rate; a sample's positions are
linearly interpolated between the two model updates that bracket its time, its holder is
the one of the earlier update. Samples before the first disc are not logged; the samples
from one disc's appearance to the next belong to that disc's trial.

The cache is keyed on this file and every module it imports (the model's equations are
compiled into this code), so an edit of :mod:`papa_analysis.model` recompiles the kernel.
"""

from __future__ import annotations

import math

import numpy as np

from papa_analysis.jit import njit_cached
from papa_analysis.model.decision import euler_decision
from papa_analysis.model.equations import (
    pass_drive,
    pickup_drive,
)
from papa_analysis.model.movement import movement_step
from papa_analysis.simulate.actors import ActorParams

# --- per-actor float state -------------------------------------------------------------
F_X, F_Y, F_Z, F_ZV = 0, 1, 2, 3
F_PHI, F_DPHI, F_V, F_DV = 4, 5, 6, 7
F_GX, F_GY, F_VMAX = 8, 9, 10
F_READY, F_BUSY = 11, 12
F_XPICK, F_XPASS = 13, 14
F_AIMX, F_AIMY, F_PASSX, F_PASSY, F_ETA = 15, 16, 17, 18, 19
N_FSTATE = 20
# --- per-actor integer state -----------------------------------------------------------
I_GOAL, I_MOVING, I_COMMITTED = 0, 1, 2
N_ISTATE = 3
# goals
G_REST, G_DISC, G_TARGET, G_PASS, G_HOLD = 0, 1, 2, 3, 4
# --- per-actor parameters --------------------------------------------------------------
P_VMAX, P_KV, P_BV, P_KG, P_BG, P_C1, P_C2, P_TOL = 0, 1, 2, 3, 4, 5, 6, 7
P_REACH, P_DELTA_P, P_SIGMA_P, P_SIGMA_S, P_DELTA_S, P_NSTEPS, P_STEP = 8, 9, 10, 11, 12, 13, 14
P_ETA_SD, P_ETA_TAU, P_HEAD_DIFF, P_HEAD0_SD, P_VMAX_CV, P_REST_SD = 15, 16, 17, 18, 19, 20
P_RT, P_RT_SD, P_PAUSE, P_REST_X, P_REST_Y, P_URGENCY = 21, 22, 23, 24, 25, 26
P_GRASP, P_PASS_SD, P_PASS_DX, P_PASS_DY, P_KAPPA = 27, 28, 29, 30, 31
N_PARAM = 32
# --- task scalars ----------------------------------------------------------------------
T_CONTACT, T_LIFT_H, T_LIFT_V, T_LIFT_PEAK, T_LIMIT = 0, 1, 2, 3, 4
T_DT, T_DT_JIT, T_LOG_DT, T_LOG_JIT, T_FIRST, T_MAX_TIME = 5, 6, 7, 8, 9, 10
T_MODE = 11  # 0: continuous decisions, 1: one decision per trial (papa_analysis.fit's model)
N_TASK = 12
# --- world state -----------------------------------------------------------------------
W_DX, W_DY, W_OX, W_OY, W_APPEAR, W_NEXT, W_FREE = 0, 1, 2, 3, 4, 5, 6
N_WORLD = 7
WI_STATE, WI_HOLDER, WI_TRIAL, WI_RELEASED, WI_FIRST = 0, 1, 2, 3, 4
WI_CHOSEN, WI_PASS_CHOICE = 5, 6  # per-trial mode: who goes for the disc; pass (1) or carry (0)
N_IWORLD = 7
D_ABSENT, D_FREE, D_HELD, D_DONE = 0, 1, 2, 3
# --- per-trial record ------------------------------------------------------------------
R_APPEAR, R_PICK_SIDE, R_PICK_T, R_PASSED = 0, 1, 2, 3
R_REL_T, R_REL_X, R_REL_Y, R_RECV_SIDE, R_RECV_T = 4, 5, 6, 7, 8
R_PLACE_SIDE, R_PLACE_T, R_OUTCOME = 9, 10, 11
N_RECORD = 12
# --- logged sample ---------------------------------------------------------------------
N_LOGPOS = 8  # hand_A x y z, hand_B x y z, disc x y
STATUS_OK, STATUS_OVERFLOW, STATUS_STALLED = 0, 1, 2


def actor_vector(actor: ActorParams, rest: tuple[float, float]) -> np.ndarray:
    """Pack an actor's parameters (standing at ``rest``) into the kernel's parameter row."""
    m, d, n = actor.movement, actor.decision, actor.noise
    row = np.empty(N_PARAM)
    row[P_VMAX], row[P_KV], row[P_BV] = m.v_max_mps, m.k_v, m.b_v
    row[P_KG], row[P_BG], row[P_C1], row[P_C2] = m.k_g, m.b_g, m.c1, m.c2
    row[P_TOL] = m.arrival_tolerance_m
    row[P_REACH], row[P_DELTA_P], row[P_SIGMA_P] = actor.reach_m, actor.pickup_delta, d.sigma_pickup
    row[P_SIGMA_S], row[P_DELTA_S] = d.sigma_s, d.delta_s
    row[P_NSTEPS], row[P_STEP] = d.n_steps, d.step
    row[P_ETA_SD], row[P_ETA_TAU] = n.drive_noise_sd, n.drive_noise_tau_s
    row[P_HEAD_DIFF], row[P_HEAD0_SD] = n.heading_diffusion, n.heading_start_sd_rad
    row[P_VMAX_CV], row[P_REST_SD] = n.vmax_cv, n.rest_aim_sd_m
    row[P_RT], row[P_RT_SD], row[P_PAUSE] = (
        actor.reaction_delay_s,
        n.reaction_delay_sd_s,
        actor.contact_pause_s,
    )
    row[P_REST_X], row[P_REST_Y] = rest
    row[P_URGENCY] = n.urgency_per_s
    row[P_GRASP] = actor.grasp_pause_s
    row[P_PASS_SD] = n.pass_scatter_m
    row[P_PASS_DX], row[P_PASS_DY] = actor.pass_offset_m
    row[P_KAPPA] = d.choice_slope
    return row


def initial_state(prm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Both actors at rest, no heading, undecided (``x = 0``): the state at a block's start."""
    fs = np.zeros((2, N_FSTATE))
    ist = np.zeros((2, N_ISTATE), dtype=np.int64)
    for i in range(2):
        fs[i, F_X] = fs[i, F_AIMX] = fs[i, F_GX] = prm[i, P_REST_X]
        fs[i, F_Y] = fs[i, F_AIMY] = fs[i, F_GY] = prm[i, P_REST_Y]
        fs[i, F_VMAX] = prm[i, P_VMAX]
    ist[:, I_GOAL] = G_REST
    return fs, ist


@njit_cached
def _normal(rng: np.random.Generator, sd: float) -> float:
    # PAPA's noise is zero: skip the draw so its stream is only used where it matters.
    if sd > 0.0:
        return sd * rng.standard_normal()
    return 0.0


@njit_cached
def _delay(i: int, prm: np.ndarray, rng: np.random.Generator) -> float:
    return max(0.0, prm[i, P_RT] + _normal(rng, prm[i, P_RT_SD]))


@njit_cached
def _perceive(i: int, dt: float, fs: np.ndarray, prm: np.ndarray, rng: np.random.Generator) -> None:
    """Advance actor ``i``'s drive noise, an Ornstein-Uhlenbeck process (exact update)."""
    sd = prm[i, P_ETA_SD]
    if sd > 0.0:
        keep = math.exp(-dt / prm[i, P_ETA_TAU])
        fs[i, F_ETA] = (
            keep * fs[i, F_ETA] + sd * math.sqrt(1.0 - keep * keep) * rng.standard_normal()
        )


@njit_cached
def _decide(
    i: int,
    t: float,
    fs: np.ndarray,
    ist: np.ndarray,
    prm: np.ndarray,
    w: np.ndarray,
    wi: np.ndarray,
    targets: np.ndarray,
    colors: np.ndarray,
    rng: np.random.Generator,
    task_mode: float,
) -> None:
    """Choose actor ``i``'s goal at time ``t``, integrating its active decision."""
    old = ist[i, I_GOAL]
    goal = old
    holder = wi[WI_HOLDER]
    state = wi[WI_STATE]
    n_steps = int(prm[i, P_NSTEPS])
    h = prm[i, P_STEP]
    eta = fs[i, F_ETA]
    per_trial = task_mode == 1.0
    if holder == i:
        if fs[i, F_ZV] > 0.0 or t < fs[i, F_BUSY]:
            goal = G_HOLD
        elif wi[WI_FIRST] != i:
            goal = G_TARGET
        else:
            k = colors[wi[WI_TRIAL]]
            d_gs = math.hypot(targets[k, 0] - prm[i, P_REST_X], targets[k, 1] - prm[i, P_REST_Y])
            alpha = pass_drive(d_gs, prm[i, P_REACH], prm[i, P_SIGMA_S], prm[i, P_DELTA_S])
            if per_trial:
                if wi[WI_PASS_CHOICE] < 0:  # once per trial, noise-free, choice drawn
                    x = euler_decision(fs[i, F_XPASS], alpha, n_steps, h)
                    fs[i, F_XPASS] = x
                    wi[WI_PASS_CHOICE] = 1 if rng.random() < _logistic(prm[i, P_KAPPA] * x) else 0
                goal = G_PASS if wi[WI_PASS_CHOICE] == 1 else G_TARGET
            else:
                x = euler_decision(fs[i, F_XPASS], alpha + eta, n_steps, h)
                fs[i, F_XPASS] = x
                goal = G_PASS if x > 0.0 else G_TARGET
    elif state == D_FREE and ist[i, I_COMMITTED] == 0 and per_trial:
        if t >= fs[i, F_READY]:
            goal = G_DISC if wi[WI_CHOSEN] == i else G_REST
    elif state == D_FREE and ist[i, I_COMMITTED] == 0:
        alpha = _pickup_alpha(i, fs, prm, w)
        urgency = prm[i, P_URGENCY] * (t - w[W_FREE])
        x = euler_decision(fs[i, F_XPICK], alpha + eta - urgency, n_steps, h)
        fs[i, F_XPICK] = x
        if t >= fs[i, F_READY]:
            goal = G_DISC if x > 0.0 else G_REST
    elif t >= fs[i, F_READY] or ist[i, I_COMMITTED] == 1 or old == G_HOLD:
        goal = G_REST
    if goal == G_REST and old != G_REST:
        fs[i, F_AIMX] = prm[i, P_REST_X] + _normal(rng, prm[i, P_REST_SD])
        fs[i, F_AIMY] = prm[i, P_REST_Y] + _normal(rng, prm[i, P_REST_SD])
    ist[i, I_GOAL] = goal
    if goal == G_REST:
        fs[i, F_GX], fs[i, F_GY] = fs[i, F_AIMX], fs[i, F_AIMY]
    elif goal == G_DISC:
        fs[i, F_GX], fs[i, F_GY] = w[W_DX], w[W_DY]
    elif goal == G_TARGET:
        k = colors[wi[WI_TRIAL]]
        fs[i, F_GX], fs[i, F_GY] = targets[k, 0] - w[W_OX], targets[k, 1] - w[W_OY]
    elif goal == G_PASS:
        fs[i, F_GX], fs[i, F_GY] = fs[i, F_PASSX] - w[W_OX], fs[i, F_PASSY] - w[W_OY]


@njit_cached
def _pickup_alpha(i: int, fs: np.ndarray, prm: np.ndarray, w: np.ndarray) -> float:
    """Actor ``i``'s pick-up drive (equation 6) from both hands' current distances to the disc."""
    c = 1 - i
    d_i = math.hypot(w[W_DX] - fs[i, F_X], w[W_DY] - fs[i, F_Y])
    d_c = math.hypot(w[W_DX] - fs[c, F_X], w[W_DY] - fs[c, F_Y])
    return pickup_drive(
        d_i,
        prm[i, P_REACH],
        prm[i, P_DELTA_P],
        d_c,
        prm[c, P_REACH],
        prm[c, P_DELTA_P],
        prm[i, P_SIGMA_P],
    )


@njit_cached
def _logistic(z: float) -> float:
    return 1.0 / (1.0 + math.exp(-z)) if z >= 0.0 else math.exp(z) / (1.0 + math.exp(z))


@njit_cached
def _choose_picker(fs: np.ndarray, prm: np.ndarray, w: np.ndarray, rng: np.random.Generator) -> int:
    """Per-trial mode: both pick-up states integrate once from the hands at the disc's
    appearance (equations 5-6), and side A goes with probability logistic(kappa x_A)."""
    for i in range(2):
        alpha = _pickup_alpha(i, fs, prm, w)
        fs[i, F_XPICK] = euler_decision(
            fs[i, F_XPICK], alpha, int(prm[i, P_NSTEPS]), prm[i, P_STEP]
        )
    return 0 if rng.random() < _logistic(prm[0, P_KAPPA] * fs[0, F_XPICK]) else 1


@njit_cached
def _move(
    i: int,
    dt: float,
    fs: np.ndarray,
    ist: np.ndarray,
    prm: np.ndarray,
    task: np.ndarray,
    rng: np.random.Generator,
) -> None:
    """Advance actor ``i``'s hand by ``dt`` towards its goal (equations 1-2) and its lift."""
    z = fs[i, F_Z] + fs[i, F_ZV] * dt
    if z >= task[T_LIFT_PEAK]:
        z = task[T_LIFT_PEAK]
        fs[i, F_ZV] = -task[T_LIFT_V]
    elif z <= 0.0:
        z = 0.0
        fs[i, F_ZV] = 0.0
    fs[i, F_Z] = z
    goal = ist[i, I_GOAL]
    if goal == G_HOLD:
        ist[i, I_MOVING] = 0
        fs[i, F_V] = fs[i, F_DV] = fs[i, F_DPHI] = 0.0
        return
    gx, gy = fs[i, F_GX], fs[i, F_GY]
    tol = task[T_CONTACT] if goal == G_DISC else prm[i, P_TOL]
    if ist[i, I_MOVING] == 0:
        if math.hypot(gx - fs[i, F_X], gy - fs[i, F_Y]) <= tol:
            return
        fs[i, F_PHI] = math.atan2(gy - fs[i, F_Y], gx - fs[i, F_X]) + _normal(
            rng, prm[i, P_HEAD0_SD]
        )
        fs[i, F_DPHI] = fs[i, F_V] = fs[i, F_DV] = 0.0
        cv = prm[i, P_VMAX_CV]
        factor = 1.0
        if cv > 0.0:
            s2 = math.log(1.0 + cv * cv)
            factor = math.exp(-s2 / 2.0 + math.sqrt(s2) * rng.standard_normal())
        fs[i, F_VMAX] = prm[i, P_VMAX] * factor
        ist[i, I_MOVING] = 1
    fs[i, F_DPHI] += _normal(rng, prm[i, P_HEAD_DIFF] * math.sqrt(dt))
    px, py, phi, dphi, v, dv = movement_step(
        fs[i, F_X],
        fs[i, F_Y],
        fs[i, F_PHI],
        fs[i, F_DPHI],
        fs[i, F_V],
        fs[i, F_DV],
        gx,
        gy,
        dt,
        fs[i, F_VMAX],
        prm[i, P_KV],
        prm[i, P_BV],
        prm[i, P_KG],
        prm[i, P_BG],
        prm[i, P_C1],
        prm[i, P_C2],
    )
    fs[i, F_X], fs[i, F_Y], fs[i, F_PHI], fs[i, F_DPHI], fs[i, F_V], fs[i, F_DV] = (
        px,
        py,
        phi,
        dphi,
        v,
        dv,
    )
    if math.hypot(gx - px, gy - py) <= tol:
        ist[i, I_MOVING] = 0
        fs[i, F_V] = fs[i, F_DV] = fs[i, F_DPHI] = 0.0


@njit_cached
def agent_update(
    i: int,
    t: float,
    dt: float,
    fs: np.ndarray,
    ist: np.ndarray,
    prm: np.ndarray,
    w: np.ndarray,
    wi: np.ndarray,
    targets: np.ndarray,
    colors: np.ndarray,
    task: np.ndarray,
    rng: np.random.Generator,
) -> None:
    """One agent-update: decide (up to 100 Euler steps of a decision) and move one step.

    :func:`run_block` runs the two halves for both actors in turn (both decide, then both
    move); this function is the unit the benchmark times.
    """
    _perceive(i, dt, fs, prm, rng)
    _decide(i, t, fs, ist, prm, w, wi, targets, colors, rng, task[T_MODE])
    _move(i, dt, fs, ist, prm, task, rng)


@njit_cached
def _pick_up(
    i: int,
    t: float,
    fs: np.ndarray,
    ist: np.ndarray,
    prm: np.ndarray,
    w: np.ndarray,
    wi: np.ndarray,
    pass_sets: np.ndarray,
    trials: np.ndarray,
    rng: np.random.Generator,
) -> None:
    c = 1 - i
    row = wi[WI_TRIAL]
    wi[WI_STATE] = D_HELD
    wi[WI_HOLDER] = i
    w[W_OX] = w[W_DX] - fs[i, F_X]
    w[W_OY] = w[W_DY] - fs[i, F_Y]
    fs[i, F_BUSY] = t + prm[i, P_GRASP]
    ist[i, I_MOVING] = 0
    fs[i, F_V] = fs[i, F_DV] = fs[i, F_DPHI] = 0.0
    n_points = pass_sets.shape[1]
    if prm[i, P_PASS_SD] > 0.0:
        # a human releases around a preferred point of its own near the set's centre
        cx, cy = pass_sets[c, :, 0].mean(), pass_sets[c, :, 1].mean()
        fs[i, F_PASSX] = cx + prm[i, P_PASS_DX] + rng.normal(0.0, prm[i, P_PASS_SD])
        fs[i, F_PASSY] = cy + prm[i, P_PASS_DY] + rng.normal(0.0, prm[i, P_PASS_SD])
    else:
        k = rng.integers(0, n_points)
        fs[i, F_PASSX], fs[i, F_PASSY] = pass_sets[c, k, 0], pass_sets[c, k, 1]
    ist[0, I_COMMITTED] = ist[1, I_COMMITTED] = 0
    if wi[WI_FIRST] < 0:
        wi[WI_FIRST] = i
        trials[row, R_PICK_SIDE] = i
        trials[row, R_PICK_T] = t
    elif wi[WI_RELEASED] == 1 and math.isnan(trials[row, R_RECV_T]):
        trials[row, R_RECV_SIDE] = i
        trials[row, R_RECV_T] = t
        trials[row, R_PASSED] = 1.0 if i != wi[WI_FIRST] else 0.0
    fs[c, F_READY] = t + _delay(c, prm, rng)


@njit_cached
def _closest_on_segment(
    x0: float, y0: float, x1: float, y1: float, px: float, py: float
) -> tuple[float, float]:
    """The point of the segment from ``(x0, y0)`` to ``(x1, y1)`` closest to ``p``."""
    dx, dy = x1 - x0, y1 - y0
    length2 = dx * dx + dy * dy
    u = 0.0 if length2 == 0.0 else min(1.0, max(0.0, ((px - x0) * dx + (py - y0) * dy) / length2))
    return x0 + u * dx, y0 + u * dy


@njit_cached
def _interact(
    t: float,
    fs: np.ndarray,
    ist: np.ndarray,
    prm: np.ndarray,
    w: np.ndarray,
    wi: np.ndarray,
    targets: np.ndarray,
    colors: np.ndarray,
    itis: np.ndarray,
    pass_sets: np.ndarray,
    task: np.ndarray,
    trials: np.ndarray,
    rng: np.random.Generator,
) -> None:
    """Contacts, releases, placements and timeouts at time ``t`` (after both moved)."""
    row = wi[WI_TRIAL]
    for i in range(2):
        if ist[i, I_COMMITTED] == 1 and ist[i, I_GOAL] == G_REST and ist[i, I_MOVING] == 0:
            ist[i, I_COMMITTED] = 0
    if wi[WI_STATE] == D_FREE:
        best = -1
        best_d = math.inf
        for i in range(2):
            if ist[i, I_GOAL] == G_DISC and fs[i, F_Z] < task[T_LIFT_H]:
                d = math.hypot(w[W_DX] - fs[i, F_X], w[W_DY] - fs[i, F_Y])
                if d <= task[T_CONTACT] and d < best_d:  # both in contact: the nearer wins
                    best, best_d = i, d
        if best >= 0:
            _pick_up(best, t, fs, ist, prm, w, wi, pass_sets, trials, rng)
    elif wi[WI_STATE] == D_HELD:
        i = wi[WI_HOLDER]
        x0, y0 = w[W_DX], w[W_DY]
        w[W_DX] = fs[i, F_X] + w[W_OX]
        w[W_DY] = fs[i, F_Y] + w[W_OY]
        goal = ist[i, I_GOAL]
        tol = prm[i, P_TOL]
        k = colors[row]
        # A disc that touches its target is placed, whatever the holder meant to do. The test
        # is on the path since the last update (the logger interpolates along it), so a fast
        # disc that crosses the target between two updates counts too; it stays where it
        # touched.
        cx, cy = _closest_on_segment(x0, y0, w[W_DX], w[W_DY], targets[k, 0], targets[k, 1])
        if math.hypot(cx - targets[k, 0], cy - targets[k, 1]) <= tol:
            w[W_DX], w[W_DY] = cx, cy
            trials[row, R_PLACE_SIDE] = i
            trials[row, R_PLACE_T] = t
            trials[row, R_OUTCOME] = 0.0
            wi[WI_STATE] = D_DONE
            wi[WI_HOLDER] = -1
            w[W_NEXT] = t + itis[row]
            fs[i, F_READY] = t + prm[i, P_PAUSE]
            ist[0, I_COMMITTED] = ist[1, I_COMMITTED] = 0
        elif (
            goal == G_PASS
            and ist[i, I_MOVING] == 0
            and fs[i, F_ZV] == 0.0
            and math.hypot(w[W_DX] - fs[i, F_PASSX], w[W_DY] - fs[i, F_PASSY]) <= tol
        ):
            fs[i, F_ZV] = task[T_LIFT_V]
            ist[i, I_GOAL] = G_HOLD
        elif fs[i, F_ZV] > 0.0 and fs[i, F_Z] >= task[T_LIFT_H]:
            wi[WI_STATE] = D_FREE
            wi[WI_HOLDER] = -1
            w[W_FREE] = t
            if wi[WI_RELEASED] == 0:
                wi[WI_RELEASED] = 1
                trials[row, R_REL_T] = t
                trials[row, R_REL_X] = w[W_DX]
                trials[row, R_REL_Y] = w[W_DY]
            ist[i, I_COMMITTED] = 1
            wi[WI_CHOSEN] = 1 - i  # per-trial mode: the receiver takes a released disc
            fs[1 - i, F_READY] = t + _delay(1 - i, prm, rng)
    if (wi[WI_STATE] == D_FREE or wi[WI_STATE] == D_HELD) and t - w[W_APPEAR] >= task[T_LIMIT]:
        trials[row, R_OUTCOME] = 1.0
        wi[WI_STATE] = D_DONE
        wi[WI_HOLDER] = -1
        w[W_NEXT] = t + itis[row]
        ist[0, I_COMMITTED] = ist[1, I_COMMITTED] = 0


@njit_cached
def run_block(
    prm: np.ndarray,
    targets: np.ndarray,
    pass_sets: np.ndarray,
    colors: np.ndarray,
    discs: np.ndarray,
    itis: np.ndarray,
    task: np.ndarray,
    fs: np.ndarray,
    ist: np.ndarray,
    rng: np.random.Generator,
    log_t: np.ndarray,
    log_trial: np.ndarray,
    log_pos: np.ndarray,
    log_holder: np.ndarray,
    trials: np.ndarray,
) -> tuple[int, int]:
    """Simulate one block; fill the log and trial arrays in place.

    Parameters
    ----------
    prm : (2, N_PARAM) float array
        Actor parameters by side (row 0 = side A), from :func:`actor_vector`.
    targets : (5, 2) float array
        Target centres by colour index.
    pass_sets : (2, n, 2) float array
        Candidate pass points for passes to side A (row 0) and to side B (row 1).
    colors, discs, itis : arrays
        Per trial: colour index, appearance position ``(x, y)``, delay after the trial (s).
    task : (N_TASK,) float array
        Task scalars (contact distance, lift, time limit, rates, jitters, first appearance).
    fs, ist : arrays
        Initial actor state (:func:`initial_state`); updated in place.
    rng : numpy.random.Generator
        The block's random stream.
    log_t, log_trial, log_pos, log_holder : arrays
        Output buffers for the logged samples (holder: -1 none, 0 A, 1 B).
    trials : (n_trials, N_RECORD) float array
        Output trial records, pre-filled with NaN.

    Returns
    -------
    tuple of int
        Number of logged samples and a status (0 ok, 1 log buffer full, 2 time ran out).
    """
    n_trials = colors.shape[0]
    cap = log_t.shape[0]
    w = np.zeros(N_WORLD)
    wi = np.zeros(N_IWORLD, dtype=np.int64)
    wi[WI_STATE] = D_ABSENT
    wi[WI_HOLDER] = -1
    wi[WI_TRIAL] = -1
    w[W_NEXT] = task[T_FIRST]
    prev = np.zeros(N_LOGPOS)
    n_log = 0
    next_log = math.inf
    t = 0.0
    while True:
        state = wi[WI_STATE]
        if (state in (D_ABSENT, D_DONE)) and t >= w[W_NEXT]:
            if wi[WI_TRIAL] + 1 >= n_trials:
                return n_log, STATUS_OK
            row = wi[WI_TRIAL] + 1
            wi[WI_TRIAL] = row
            wi[WI_STATE] = D_FREE
            wi[WI_RELEASED] = 0
            wi[WI_FIRST] = -1
            w[W_DX], w[W_DY] = discs[row, 0], discs[row, 1]
            w[W_APPEAR] = w[W_FREE] = t
            trials[row, R_APPEAR] = t
            trials[row, R_PASSED] = 0.0
            for i in range(2):
                fs[i, F_READY] = max(fs[i, F_READY], t + _delay(i, prm, rng))
            wi[WI_CHOSEN] = wi[WI_PASS_CHOICE] = -1
            if task[T_MODE] == 1.0:
                wi[WI_CHOSEN] = _choose_picker(fs, prm, w, rng)
            if row == 0:
                next_log = t
        if t > task[T_MAX_TIME]:
            return n_log, STATUS_STALLED
        prev[0], prev[1], prev[2] = fs[0, F_X], fs[0, F_Y], fs[0, F_Z]
        prev[3], prev[4], prev[5] = fs[1, F_X], fs[1, F_Y], fs[1, F_Z]
        prev[6], prev[7] = w[W_DX], w[W_DY]
        holder = wi[WI_HOLDER]
        jit = task[T_DT_JIT]
        dt = task[T_DT] * (1.0 + jit * rng.uniform(-1.0, 1.0)) if jit > 0.0 else task[T_DT]
        for i in range(2):
            _perceive(i, dt, fs, prm, rng)
            _decide(i, t, fs, ist, prm, w, wi, targets, colors, rng, task[T_MODE])
        for i in range(2):
            _move(i, dt, fs, ist, prm, task, rng)
        t_old = t
        t = t + dt
        if wi[WI_TRIAL] >= 0:
            _interact(t, fs, ist, prm, w, wi, targets, colors, itis, pass_sets, task, trials, rng)
        trial = wi[WI_TRIAL]
        while next_log <= t:
            if n_log >= cap:
                return n_log, STATUS_OVERFLOW
            a = (next_log - t_old) / dt
            b = 1.0 - a
            log_t[n_log] = next_log
            log_trial[n_log] = trial
            log_holder[n_log] = holder
            log_pos[n_log, 0] = b * prev[0] + a * fs[0, F_X]
            log_pos[n_log, 1] = b * prev[1] + a * fs[0, F_Y]
            log_pos[n_log, 2] = b * prev[2] + a * fs[0, F_Z]
            log_pos[n_log, 3] = b * prev[3] + a * fs[1, F_X]
            log_pos[n_log, 4] = b * prev[4] + a * fs[1, F_Y]
            log_pos[n_log, 5] = b * prev[5] + a * fs[1, F_Z]
            log_pos[n_log, 6] = b * prev[6] + a * w[W_DX]
            log_pos[n_log, 7] = b * prev[7] + a * w[W_DY]
            n_log += 1
            ljit = task[T_LOG_JIT]
            step = task[T_LOG_DT]
            next_log += step * (1.0 + ljit * rng.uniform(-1.0, 1.0)) if ljit > 0.0 else step
