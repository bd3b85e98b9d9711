"""Each participant's movement parameters (equations 1-2), reaction delay and noise.

:func:`fit_movement` cuts every fitted hand's frames into movements from standstill to
standstill with a known goal (:mod:`papa_analysis.fit.movement_paths`) and estimates, per
participant, with percentile intervals from a bootstrap over movements:

- ``v_max_mps, k_v, b_v`` and ``vmax_cv``: equation (2), from the speed profiles
  (:mod:`papa_analysis.fit.movement_speed`);
- ``k_g, b_g`` and ``heading_diffusion``: equation (1), from the heading
  (:mod:`papa_analysis.fit.movement_heading`), on the movements to the disc and to a
  target (whose goals are known exactly) and on the parts of the other movements farther
  than :data:`ARRIVAL_MIN_DISTANCE_M` from their inferred goals; ``c1`` and ``c2`` are
  not identifiable beside ``k_g`` from the task's distances (over 0.05-1 m the factor
  ``exp(-c1 d) + c2`` is nearly linear in ``d``, and even its slope is not determined by a
  participant's movements) and are reported at the model's values, flagged
  ``fitted = False``;
- ``heading_start_sd_rad``: the aiming error at the start of movements to the disc that
  began while the hand stood still since the disc appeared (or was released);
- ``reaction_delay_s`` and ``reaction_delay_sd_s``: from the disc's appearance (or the
  coactor's release) to the onset of a still hand's movement to the disc, on the reaches
  whose hand was clearly nearer the disc than the coactor's (:data:`CLEAR_ADVANTAGE`);
- ``rest_aim_sd_m``: the scatter of where the hand returns to around its rest position.

``docs/fitting.md`` gives the estimators, their assumptions and a recovery table.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.coverage import warn_left_out
from papa_analysis.errors import InputError
from papa_analysis.fit.movement_heading import (
    MIN_DISTANCE_M,
    HeadingStats,
    fit_heading,
    heading_stats,
    noise_scale,
)
from papa_analysis.fit.movement_paths import Movements, hand_movements
from papa_analysis.fit.movement_speed import SpeedStats, fit_speed, speed_stats
from papa_analysis.inputs import (
    RandomState,
    check_fraction,
    check_integer,
    check_positive,
    require_dataset,
)
from papa_analysis.model.params import MovementParams
from papa_analysis.parallel import parallel_map, spawn_seeds
from papa_analysis.simulate.protocol import Protocol

#: The parameters :func:`fit_movement` reports, in its order: the fields of
#: :class:`~papa_analysis.model.params.MovementParams` (but the arrival tolerance), the
#: reaction delay and the fields of :class:`~papa_analysis.simulate.actors.NoiseParams`
#: that movements show.
#: The fitted gains of equations (1)-(2) (c1, c2 are :data:`FIXED`).
GAINS: tuple[str, ...] = ("v_max_mps", "k_v", "b_v", "k_g", "b_g")
#: The within-person noise amplitudes.
NOISE: tuple[str, ...] = (
    "heading_diffusion",
    "vmax_cv",
    "heading_start_sd_rad",
    "reaction_delay_sd_s",
    "rest_aim_sd_m",
)
PARAMETERS: tuple[str, ...] = (*GAINS, "c1", "c2", "reaction_delay_s", *NOISE)
#: Columns of :func:`fit_movement`'s table.
COLUMNS: tuple[str, ...] = (
    "participant_id",
    "parameter",
    "estimate",
    "ci_low",
    "ci_high",
    "n_segments",
    "n_boot",
    "fitted",
)
#: Fewest movements an estimate needs.
MIN_SEGMENTS: int = 10
#: A movement ending this close to its side's rest position returns to rest (m).
REST_RADIUS_M: float = 0.06
#: Heading rows of a movement to an ``"arrival"`` goal (rest, pass point) are used only
#: this far from it (m). Such a goal is placed from where the hand stopped and is off by
#: about 6 mm (up to 2 cm when the hand circled the goal before stopping); near the goal
#: that turns the bearing, and so the heading error, by tenths of a radian in the direction
#: the hand went, which biased ``b_g`` by about -11 % and ``k_g`` upwards. Beyond 0.5 m the
#: bearing error is below about 0.03 rad (``docs/fitting.md``).
ARRIVAL_MIN_DISTANCE_M: float = 0.5
#: Reaction delays are measured only on reaches to the disc whose hand was at least this
#: much nearer to it than the coactor's, in arm lengths (``d_c / R_c - d_i / R_i``). In a
#: close call the time from the event to the onset includes the decision's own time (the
#: PAPA drive ``2.8 (d_i / R_i - d_c / R_c)`` lies in or near the bistable band, and
#: drive noise and urgency decide when it tips), which made the delays' SD 18 % too large;
#: beyond 0.5 the drive is below -1.4, far past the band, and the delays are the reaction
#: alone (``docs/fitting.md``).
CLEAR_ADVANTAGE: float = 0.5
#: Delays farther than this many robust SDs from their median are left out.
OUTLIER_MADS: float = 4.0
#: Default bootstrap replicates.
N_BOOT: int = 200
#: The model's defaults, where the fit fixes a parameter it cannot separate.
DEFAULT = MovementParams()
#: Parameters reported at the model's value (``fitted`` False): the frames determine the
#: heading stiffness ``k_g (exp(-c1 d) + c2)`` over the task's distances, not the three
#: factors (``docs/fitting.md``).
FIXED: tuple[str, ...] = ("c1", "c2")


@dataclass(frozen=True)
class _Participant:
    """Everything the estimators need from one participant's movements.

    Each component has an ``*_owner`` array: the movement (0..n-1) each row comes from, so
    a bootstrap draw of movements selects the same movements for every parameter.
    """

    n: int
    speed: SpeedStats
    heading: HeadingStats
    delays: np.ndarray
    delay_owner: np.ndarray
    start_errors: np.ndarray
    start_owner: np.ndarray
    rest_offsets: np.ndarray
    rest_owner: np.ndarray


def fit_movement(
    dataset: Any,
    *,
    participants: list[str] | None = None,
    ci_level: float = 0.95,
    n_boot: int = N_BOOT,
    update_rate_hz: float | None = Protocol().update_rate_hz,
    random_state: RandomState = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> pd.DataFrame:
    """Fit each participant's movement gains, reaction delay and noise from their frames.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        Frames (``hand_A``, ``hand_B``, ``disc``), blocks, trials (logged events, else
        derived from the frames) and participants.
    participants : list of str, optional
        Whom to fit; default every human participant (agents are PAPA, fixed).
    ci_level : float
        Level of the percentile bootstrap intervals, in (0, 1).
    n_boot : int
        Bootstrap replicates (movements drawn with replacement within a participant);
        0 gives no intervals.
    update_rate_hz : float or None
        The gains are those of the simulator's semi-implicit Euler update at this rate
        (default the protocol's 80 Hz, PAPA's), so they can be put into
        :mod:`papa_analysis.simulate` unchanged; None gives the continuous-time gains of
        equations (1)-(2). See ``docs/fitting.md``.
    random_state : int, numpy.random.Generator, SeedSequence or None
        Bootstrap seed; participant ``k`` (in table order) uses child ``k`` of
        :func:`papa_analysis.parallel.spawn_seeds`, so the table does not depend on ``jobs``.
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over participants.

    Returns
    -------
    pandas.DataFrame
        One row per (participant, parameter) (:data:`COLUMNS`): ``estimate``, ``ci_low``,
        ``ci_high`` (NaN without replicates), ``n_segments`` (movements the estimate used),
        ``n_boot`` (replicates that gave a value) and ``fitted`` (False: a value the data
        cannot determine, reported at the model's default). ``parameter`` is one of
        :data:`PARAMETERS`. A parameter with fewer than :data:`MIN_SEGMENTS` usable
        movements is absent for that participant, with a
        :class:`~papa_analysis.errors.LeftOutWarning`.

    Raises
    ------
    InputError
        If ``dataset`` is not a Dataset, a participant is unknown or an option is out of
        range.

    Examples
    --------
    >>> from papa_analysis.simulate import StudyConfig, simulate_study
    >>> from papa_analysis.simulate.protocol import Protocol
    >>> ds = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=1,
    ...                     config=StudyConfig(protocol=Protocol(n_blocks=1, n_trials=40)))
    >>> fit = fit_movement(ds, n_boot=0)
    >>> sorted(fit["participant_id"].unique())
    ['hhi01-p1', 'hhi01-p2']
    """
    require_dataset(dataset, "fit_movement: dataset")
    people = _participants(dataset, participants)
    ci_level = check_fraction(ci_level, "fit_movement: ci_level")
    if not 0 < ci_level < 1:
        raise InputError(f"fit_movement: ci_level must be in (0, 1), got {ci_level!r}")
    n_boot = check_integer(n_boot, "fit_movement: n_boot", minimum=0)
    dt = (
        0.0
        if update_rate_hz is None
        else 1.0 / check_positive(update_rate_hz, "fit_movement: update_rate_hz")
    )
    moves = hand_movements(dataset, people, MovementParams().arrival_tolerance_m)
    arms = _arm_lengths(dataset)
    data = [_collect(moves, pid, dataset.geometry, arms, dt) for pid in people]
    seeds = spawn_seeds(random_state, len(people))
    work = [(d, n_boot, ci_level, s, dt) for d, s in zip(data, seeds, strict=True)]
    parts = parallel_map(
        _fit_one, work, jobs=jobs, executor=executor,
        progress="fitting movements" if progress else None,
    )  # fmt: skip
    rows = []
    missing: dict[str, list[str]] = {}
    for pid, part in zip(people, parts, strict=True):
        for name in PARAMETERS:
            if name in part:
                rows.append({"participant_id": pid, "parameter": name, **part[name]})
            else:
                missing.setdefault(name, []).append(pid)
    for name, pids in missing.items():
        warn_left_out(
            f"fit_movement ({name})",
            "participant",
            pids,
            f"fewer than {MIN_SEGMENTS} usable movements",
        )
    table = pd.DataFrame(rows, columns=list(COLUMNS))
    table["participant_id"] = table["participant_id"].astype("string")
    table["parameter"] = table["parameter"].astype("string")
    table["n_segments"] = table["n_segments"].astype("int64")
    table["n_boot"] = table["n_boot"].astype("int64")
    table["fitted"] = table["fitted"].astype(bool)
    return table


def _participants(dataset: Any, participants: list[str] | None) -> list[str]:
    table = dataset.participants
    known = table["participant_id"].astype("string").tolist()
    if participants is None:
        kind = table["kind"].astype("string")
        return [p for p, k in zip(known, kind, strict=True) if k == "human"]
    if isinstance(participants, str) or not isinstance(participants, list | tuple):
        raise InputError(
            f"fit_movement: participants must be a list of participant ids, got "
            f"{type(participants).__name__}"
        )
    unknown = [p for p in participants if p not in set(known)]
    if unknown:
        raise InputError(
            f"fit_movement: participants {unknown} are not in the participants table "
            f"(known: {known[:10]}{' ...' if len(known) > 10 else ''})"
        )
    return list(dict.fromkeys(str(p) for p in participants))


def _arm_lengths(dataset: Any) -> dict[str, float]:
    """Every participant's arm length (m)."""
    table = dataset.participants
    return dict(
        zip(
            table["participant_id"].astype("string").tolist(),
            table["arm_length_m"].to_numpy(dtype=float, na_value=np.nan),
            strict=True,
        )
    )


def _collect(
    moves: Movements, pid: str, geometry: Any, arms: dict[str, float], dt: float = 0.0
) -> _Participant:
    """One participant's estimator inputs from their movements (``dt``: the Euler step
    whose gains are wanted, 0 for continuous time)."""
    table = moves.table
    rows = np.flatnonzero((table["participant_id"] == pid).to_numpy())
    mine = table.iloc[rows]
    t, x, y = ([moves.samples(int(r))[k] for r in rows] for k in range(3))
    kind = mine["goal_kind"].to_numpy()
    goals = mine[["goal_x", "goal_y"]].to_numpy(dtype=float)
    owner = np.arange(rows.size)
    speed = speed_stats(t, x, y, goals, lead=dt / 2.0)
    to_disc = kind == "disc"
    closest = np.where(kind == "arrival", ARRIVAL_MIN_DISTANCE_M, MIN_DISTANCE_M)
    heading = heading_stats(t, x, y, goals, DEFAULT.c1, DEFAULT.c2, closest)
    event = mine["event_time"].to_numpy(dtype=float)
    # a reach that started while the hand had stood still since the disc appeared (or was
    # released) aimed at the disc from its start; another reach to the disc may have begun
    # as a movement elsewhere (its aim against the disc then overstated the aiming error by
    # about 6 %)
    triggered = to_disc & np.isfinite(event)
    timed = triggered & (_advantage(mine, x, y, arms) >= CLEAR_ADVANTAGE)
    delays = np.array([_onset(t[j], x[j], y[j]) for j in np.flatnonzero(timed)]) - event[timed]
    start_errors = np.array(
        [_start_error(x[j], y[j], *goals[j]) for j in np.flatnonzero(triggered)]
    )
    rest = np.array([geometry.rest(s) for s in mine["side"]], dtype=float).reshape(-1, 2)
    near = (kind == "arrival") & (np.hypot(*(goals - rest).T) <= REST_RADIUS_M)
    offsets = np.empty((0, 2))
    rest_owner = np.empty(0, dtype=np.int64)
    if near.any():
        # centre each side's rest aims on their median: the rest position a hand returns to
        # is the participant's own, not necessarily the geometry's
        off = goals[near] - rest[near]
        sides = mine["side"].to_numpy()[near]
        for side in np.unique(sides):
            here = sides == side
            off[here] -= np.median(off[here], axis=0)
        offsets, rest_owner = off, owner[near]
    return _Participant(
        n=rows.size,
        speed=speed,
        heading=heading,
        delays=delays,
        delay_owner=owner[timed],
        start_errors=start_errors,
        start_owner=owner[triggered],
        rest_offsets=offsets,
        rest_owner=rest_owner,
    )


def _advantage(
    mine: pd.DataFrame, x: list[np.ndarray], y: list[np.ndarray], arms: dict[str, float]
) -> np.ndarray:
    """How much nearer, in arm lengths, each movement's hand was to its goal than the
    coactor's hand at the triggering event: ``d_c / R_c - d_i / R_i`` (+inf without a
    tracked coactor hand: nobody to compete with)."""
    own = np.array([arms.get(str(pid), np.nan) for pid in mine["participant_id"]])
    other = np.array([arms.get(str(pid), np.nan) for pid in mine["coactor_id"]])
    goals = mine[["goal_x", "goal_y"]].to_numpy(dtype=float)
    # the hand stood still from the event to the movement's first sample
    first = np.array([(xs[0], ys[0]) for xs, ys in zip(x, y, strict=True)]).reshape(-1, 2)
    start = np.hypot(*(goals - first).T)
    coactor = mine["coactor_distance"].to_numpy(dtype=float)
    return np.where(np.isfinite(coactor), coactor / other - start / own, np.inf)


def _onset(t: np.ndarray, x: np.ndarray, y: np.ndarray) -> float:
    """Movement onset: the path length grows as ``(t - t0)^3`` from rest (equation 2 starts
    with zero speed and acceleration), so its cube root over the first moving samples is a
    line that crosses zero at ``t0``."""
    s = np.r_[0.0, np.cumsum(np.hypot(np.diff(x[:4]), np.diff(y[:4])))]
    slope, intercept = np.polyfit(t[1:4], np.cbrt(s[1:4]), 1)
    t0 = -intercept / slope if slope > 0 else t[0]
    return float(min(max(t0, t[0]), t[1]))


def _start_error(x: np.ndarray, y: np.ndarray, gx: float, gy: float) -> float:
    """Initial heading (first two sampling intervals) minus the bearing of the goal."""
    heading = np.arctan2(y[2] - y[0], x[2] - x[0])
    bearing = np.arctan2(gy - y[0], gx - x[0])
    return float((heading - bearing + np.pi) % (2.0 * np.pi) - np.pi)


def _estimates(
    d: _Participant, counts: np.ndarray, dt: float, kappa: float | None
) -> dict[str, tuple[float, int]]:
    """Every estimable parameter ``name -> (value, movements used)`` for movements drawn
    ``counts`` times each (all ones: the data), and the heading residual's ``kappa`` (None:
    compute it, for the full data)."""
    out: dict[str, tuple[float, int]] = {}
    rows = np.repeat(np.arange(d.n), counts)
    fit = fit_speed(d.speed.take(rows)) if rows.size >= MIN_SEGMENTS else None
    if fit is not None:
        used = int(fit.used.sum())
        if used >= MIN_SEGMENTS:
            euler = 1.0 + fit.b_v * dt / 2.0
            out["v_max_mps"] = (fit.v_max, used)
            out["k_v"] = (fit.k_v / euler, used)
            out["b_v"] = (fit.b_v / euler, used)
            out["vmax_cv"] = (fit.vmax_cv, used)
        # equation (1) is fitted on the movements that follow equation (2) to their goal
        out.update(_heading(d.heading.take(rows), fit.used, dt, kappa))
    delays = d.delays[_rows(d.delay_owner, counts)]
    if delays.size >= MIN_SEGMENTS:
        # clear-cut reaches only (see CLEAR_ADVANTAGE): the delays are then close to normal,
        # so mean and SD, with gross outliers (a missed onset) left out
        mid = np.median(delays)
        spread = 1.4826 * np.median(np.abs(delays - mid))
        kept = delays[np.abs(delays - mid) <= OUTLIER_MADS * spread] if spread > 0 else delays
        out["reaction_delay_s"] = (float(np.mean(kept)), delays.size)
        out["reaction_delay_sd_s"] = (float(np.std(kept, ddof=1)), delays.size)
    errors = d.start_errors[_rows(d.start_owner, counts)]
    if errors.size >= MIN_SEGMENTS:
        out["heading_start_sd_rad"] = (float(1.4826 * np.median(np.abs(errors))), errors.size)
    offsets = d.rest_offsets[_rows(d.rest_owner, counts)]
    if len(offsets) >= MIN_SEGMENTS:
        out["rest_aim_sd_m"] = (float(1.4826 * np.median(np.abs(offsets))), len(offsets))
    return out


def _heading(
    stats: HeadingStats, used: np.ndarray, dt: float, kappa: float | None
) -> dict[str, tuple[float, int]]:
    """``k_g, b_g`` (and ``c1, c2`` at the model's values), ``heading_diffusion`` and, under
    ``"_kappa"``, the noise scale used."""
    fit = fit_heading(stats, used)
    if fit is None or fit.used < MIN_SEGMENTS:
        return {}
    euler = 1.0 + fit.b_g * dt / 2.0
    if kappa is None:
        here = used & (stats.rows > 0)
        kappa = noise_scale(
            fit.b_g,
            fit.k_g * float(np.median(stats.stiffness[here])),
            float(np.median(stats.speed[here])),
            float(np.median(stats.period[here])),
            float(np.median(stats.jitter[here])),
            dt,
        )
    return {
        "k_g": (fit.k_g / euler, fit.used),
        "b_g": (fit.b_g / euler, fit.used),
        "c1": (DEFAULT.c1, 0),
        "c2": (DEFAULT.c2, 0),
        "heading_diffusion": (float(np.sqrt(fit.residual_var / kappa)), fit.used),
        "_kappa": (kappa, 0),
    }


def _rows(owner: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Rows of a component whose movements were drawn, each repeated as often as drawn."""
    return np.repeat(np.arange(owner.size), counts[owner])


def _fit_one(
    item: tuple[_Participant, int, float, np.random.SeedSequence, float],
) -> dict[str, dict[str, Any]]:
    d, n_boot, level, seed, dt = item
    full = _estimates(d, np.ones(d.n, dtype=np.int64), dt, None)
    # the noise scale depends on the gains only weakly: replicates reuse the data's
    kappa = full.pop("_kappa", (None, 0))[0]
    rng = np.random.default_rng(seed)
    draws: dict[str, list[float]] = {name: [] for name in full}
    for _ in range(n_boot if d.n else 0):
        counts = np.bincount(rng.integers(0, d.n, d.n), minlength=d.n)
        for name, (value, _used) in _estimates(d, counts, dt, kappa).items():
            if name in draws:
                draws[name].append(value)
    alpha = (1.0 - level) / 2.0
    out = {}
    for name, (value, used) in full.items():
        if name in FIXED:
            out[name] = {"estimate": value, "ci_low": np.nan, "ci_high": np.nan,
                         "n_segments": 0, "n_boot": 0, "fitted": False}  # fmt: skip
            continue
        reps = np.asarray(draws[name])
        low, high = np.quantile(reps, [alpha, 1 - alpha]) if reps.size else (np.nan, np.nan)
        out[name] = {
            "estimate": value,
            "ci_low": float(low),
            "ci_high": float(high),
            "n_segments": used,
            "n_boot": reps.size,
            "fitted": True,
        }
    return out
