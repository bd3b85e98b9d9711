"""The study's protocol and task mechanics: blocks, trial schedules, timing, pass points.

Defaults follow the paper where it says (section 2.1.4: two practice blocks of 12 and 20
trials, then two experimental blocks of 150 trials, 30 per colour in random order, sides
switched between blocks; logging at 70 Hz; PAPA updated at about 80 Hz, section 3.2) and are
documented assumptions otherwise (see :data:`SOURCES` and ``docs/simulation.md``).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES, TARGET_COLORS, TaskGeometry
from papa_analysis.inputs import is_finite_number, is_integer, require_instance

SOURCES: dict[str, str] = {
    "n_blocks": "paper, section 2.1.4: two experimental blocks",
    "n_trials": "paper, section 2.1.4: 150 trials a block, 30 per colour, random order",
    "practice_trials": (
        "paper, section 2.1.4: practice 1 = 12 trials of a green disc at the centre of the "
        "appearance region; practice 2 = 20 trials, 4 per colour, random position"
    ),
    "update_rate_hz": "paper, section 3.2: PAPA's Euler integration ran at about 80 Hz",
    "update_jitter": (
        "assumption: a game-engine frame lasts its nominal period x (1 + U(-j, j)); the Euler "
        "step is the frame's duration (paper, section 3.2)"
    ),
    "log_rate_hz": "paper, section 2.1.2: task states and movements recorded at 70 Hz",
    "log_jitter": "assumption: uneven logger sampling, period x (1 + U(-j, j))",
    "first_appear_s": "assumption: first disc 1 s after the block starts",
    "iti_s": (
        "assumption, calibrated to the paper's 10-15 minute blocks (section 2.1.4): the next "
        "disc appears U(low, high) s after the previous one is placed"
    ),
    "time_limit_s": "assumption: a trial not finished in 20 s is logged as a timeout",
    "decision_mode": (
        "paper, section 3.2: the agent integrates its decision at every update "
        "('continuous'); 'per-trial' is the fit's own generative model, for recovery studies"
    ),
    "lift_speed_mps": "assumption: vertical hand speed of a release",
    "lift_peak_m": "assumption: the hand lifts this high when it releases a disc",
    "pass_region_size_m": "paper, section 3.2: a 15 cm x 15 cm pass region",
    "pass_region_gap_m": (
        "assumption: the region's corner nearest the receiver lies this far upstream (x) and "
        "towards the passer (y) from the receiver's rest hand (paper, section 2.2.1: passes "
        "cluster near the receiver's resting hand)"
    ),
    "pass_points_per_axis": (
        "assumption, our reading of 'a logarithmically distributed set of points' (paper, "
        "section 3.2): an n x n grid whose offsets from the corner are geometrically spaced "
        "from pass_offset_min_m to the region size, so points crowd towards the receiver"
    ),
}


#: How actors decide: "continuous" re-integrates the active decision at every model update
#: from the current hand positions (with the humans' drive noise), as the agent does;
#: "per-trial" integrates each decision once per trial (the pick-up at the disc's
#: appearance, the pass at the pick-up) and draws the choice with probability
#: logistic(choice_slope x), the generative model the fits in papa_analysis.fit assume.
DECISION_MODES: tuple[str, ...] = ("continuous", "per-trial")


@dataclass(frozen=True)
class Protocol:
    """Blocks, trials, timing and task mechanics of a simulated session.

    Attributes
    ----------
    n_blocks : int
        Experimental blocks; sides are switched between consecutive blocks.
    n_trials : int
        Trials per experimental block; colours are balanced (equal counts, any remainder
        spread over the first colours) and shuffled.
    practice : bool
        Prepend the paper's two practice blocks (phase ``practice``).
    practice_trials : tuple of int
        Trials of the two practice blocks.
    update_rate_hz, update_jitter : float
        Model update rate and relative jitter of each update's duration.
    log_rate_hz, log_jitter : float
        Logger sampling rate and relative jitter of each sampling interval.
    first_appear_s : float
        Block-clock time of the first disc.
    iti_s : tuple of float
        Range of the uniform delay between placement (or timeout) and the next disc (s).
    time_limit_s : float
        A trial still running this long after its disc appeared ends as ``timeout``.
    lift_speed_mps, lift_peak_m : float
        Vertical speed and peak height of the hand's lift that releases a disc.
    pass_region_size_m : float
        Side of the square pass region.
    pass_region_gap_m : tuple of float
        Offset of the region's corner from the receiver's rest hand: upstream along x and
        towards the passer along y (m).
    pass_points_per_axis : int
        Grid points per axis of the pass-point set.
    pass_offset_min_m : float
        Smallest offset of the geometric spacing (m).
    decision_mode : {"continuous", "per-trial"}
        How actors decide (see :data:`DECISION_MODES`); "continuous" is the agent of the
        paper and the default.

    Examples
    --------
    >>> Protocol().n_trials
    150
    >>> Protocol(n_trials=0)
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: Protocol: n_trials must be an integer >= 1, got 0
    """

    n_blocks: int = 2
    n_trials: int = 150
    practice: bool = False
    practice_trials: tuple[int, int] = (12, 20)
    update_rate_hz: float = 80.0
    update_jitter: float = 0.1
    log_rate_hz: float = 70.0
    log_jitter: float = 0.1
    first_appear_s: float = 1.0
    iti_s: tuple[float, float] = (0.7, 1.4)
    time_limit_s: float = 20.0
    lift_speed_mps: float = 0.5
    lift_peak_m: float = 0.08
    pass_region_size_m: float = 0.15
    pass_region_gap_m: tuple[float, float] = (0.04, 0.03)
    pass_points_per_axis: int = 8
    pass_offset_min_m: float = 0.01
    decision_mode: str = "continuous"

    def __post_init__(self) -> None:
        problems = []

        def need(name: str, ok: bool, expected: str, value: Any = None) -> None:
            if not ok:
                shown = getattr(self, name) if value is None else value
                problems.append(f"{name} must be {expected}, got {shown!r}")

        def pos(v: Any) -> bool:
            return is_finite_number(v) and v > 0

        need("n_blocks", is_integer(self.n_blocks) and self.n_blocks >= 1, "an integer >= 1")
        need("n_trials", is_integer(self.n_trials) and self.n_trials >= 1, "an integer >= 1")
        need(
            "practice_trials",
            len(self.practice_trials) == 2
            and all(is_integer(n) and n >= 1 for n in self.practice_trials),
            "two integers >= 1",
        )
        for name in ("update_rate_hz", "log_rate_hz", "time_limit_s", "lift_speed_mps"):
            need(name, pos(getattr(self, name)), "a finite number > 0")
        for name in ("pass_region_size_m", "pass_offset_min_m"):
            need(name, pos(getattr(self, name)), "a finite number > 0")
        for name in ("update_jitter", "log_jitter"):
            v = getattr(self, name)
            need(name, is_finite_number(v) and 0 <= v < 1, "in [0, 1)")
        need("first_appear_s", pos(self.first_appear_s), "a finite number > 0")
        low, high = self.iti_s
        need("iti_s", pos(low) and pos(high) and low <= high, "(low, high) with 0 < low <= high")
        need(
            "pass_points_per_axis",
            is_integer(self.pass_points_per_axis) and self.pass_points_per_axis >= 2,
            "an integer >= 2",
        )
        need("lift_peak_m", pos(self.lift_peak_m), "a finite number > 0")
        need(
            "decision_mode",
            self.decision_mode in DECISION_MODES,
            f"one of {list(DECISION_MODES)}",
            self.decision_mode,
        )
        gx, gy = self.pass_region_gap_m
        need("pass_region_gap_m", math.isfinite(gx) and math.isfinite(gy), "two finite numbers")
        if pos(self.pass_offset_min_m) and pos(self.pass_region_size_m):
            need(
                "pass_offset_min_m",
                self.pass_offset_min_m < self.pass_region_size_m,
                f"smaller than pass_region_size_m ({self.pass_region_size_m})",
            )
        if problems:
            raise InputError("Protocol: " + "; ".join(problems))

    def check_geometry(self, geometry: TaskGeometry) -> None:
        """Raise :class:`InputError` if the protocol cannot work with ``geometry``.

        The release lift must reach above the geometry's release height.
        """
        if not self.lift_peak_m > geometry.lift_height_m:
            raise InputError(
                f"Protocol: lift_peak_m ({self.lift_peak_m}) must exceed the geometry's "
                f"lift_height_m ({geometry.lift_height_m}), or no disc is ever released"
            )

    def blocks(self) -> pd.DataFrame:
        """The session's blocks in order.

        Returns
        -------
        pandas.DataFrame
            ``block`` (from 1), ``phase`` (practice/experimental), ``n_trials``, ``layout``
            (``centre-green`` for the first practice block, else ``random``) and ``swap``
            (True when the actors stand on the sides opposite to the first block: experimental
            blocks alternate; practice blocks use the first experimental block's sides).

        Examples
        --------
        >>> Protocol(practice=True).blocks()["phase"].tolist()
        ['practice', 'practice', 'experimental', 'experimental']
        """
        rows = []
        if self.practice:
            rows.append(("practice", self.practice_trials[0], "centre-green", False))
            rows.append(("practice", self.practice_trials[1], "random", False))
        for k in range(self.n_blocks):
            rows.append(("experimental", self.n_trials, "random", k % 2 == 1))
        out = pd.DataFrame(rows, columns=["phase", "n_trials", "layout", "swap"])
        out.insert(0, "block", np.arange(1, len(out) + 1))
        return out

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (tuples become lists)."""
        return {k: list(v) if isinstance(v, tuple) else v for k, v in asdict(self).items()}


def trial_schedule(
    rng: np.random.Generator, geometry: TaskGeometry, protocol: Protocol, n_trials: int, layout: str
) -> pd.DataFrame:
    """Draw a block's discs: colour, appearance position and the delay after each trial.

    Parameters
    ----------
    rng : numpy.random.Generator
        Random stream.
    geometry : TaskGeometry
        Appearance box and targets.
    protocol : Protocol
        Supplies the inter-trial delay range.
    n_trials : int
        Trials in the block.
    layout : {"random", "centre-green"}
        ``random``: balanced shuffled colours, positions uniform in the appearance box;
        ``centre-green``: every disc green at the box's centre (the first practice block).

    Returns
    -------
    pandas.DataFrame
        ``trial`` (from 1), ``color``, ``disc_x``, ``disc_y`` (m) and ``iti_s``, the delay
        between this trial's end and the next disc (s).

    Raises
    ------
    InputError
        For an unknown layout or ``n_trials < 1``.

    Examples
    --------
    >>> s = trial_schedule(np.random.default_rng(0), TaskGeometry(), Protocol(), 10, "random")
    >>> s["color"].value_counts().tolist()
    [2, 2, 2, 2, 2]
    """
    if not (is_integer(n_trials) and n_trials >= 1):
        raise InputError(f"trial_schedule: n_trials must be an integer >= 1, got {n_trials!r}")
    (x0, x1), (y0, y1) = geometry.appearance_x_m, geometry.appearance_y_m
    if layout == "random":
        colors = np.asarray(TARGET_COLORS)[rng.permutation(np.resize(np.arange(5), n_trials))]
        disc_x = rng.uniform(x0, x1, n_trials)
        disc_y = rng.uniform(y0, y1, n_trials)
    elif layout == "centre-green":
        colors = np.full(n_trials, "G")
        disc_x = np.full(n_trials, (x0 + x1) / 2)
        disc_y = np.full(n_trials, (y0 + y1) / 2)
    else:
        raise InputError(
            f"trial_schedule: unknown layout {layout!r}; expected 'random' or 'centre-green'"
        )
    iti = rng.uniform(protocol.iti_s[0], protocol.iti_s[1], n_trials)
    return pd.DataFrame(
        {
            "trial": np.arange(1, n_trials + 1),
            "color": colors,
            "disc_x": disc_x,
            "disc_y": disc_y,
            "iti_s": iti,
        }
    )


def pass_points(geometry: TaskGeometry, receiver: str, protocol: Protocol) -> np.ndarray:
    """The set of candidate pass points for passes *to* the actor on side ``receiver``.

    The set fills a ``pass_region_size_m`` square whose corner nearest the receiver's rest
    hand sits ``pass_region_gap_m`` upstream (towards the disc-appearance end) and towards the
    passer. Along each axis the offsets from that corner are geometrically spaced
    (``numpy.geomspace(pass_offset_min_m, pass_region_size_m, n)``), so the points crowd
    towards the receiver's hand and thin out away from it: our reading of the paper's
    "logarithmically distributed set of points". A pass draws one point uniformly from the set.

    Parameters
    ----------
    geometry : TaskGeometry
        Rest positions.
    receiver : {"A", "B"}
        Side of the receiving actor.
    protocol : Protocol
        Region size, gap and spacing.

    Returns
    -------
    numpy.ndarray
        Shape ``(n * n, 2)``: the points' ``(x, y)`` in metres.

    Raises
    ------
    InputError
        For a ``geometry`` or ``protocol`` of the wrong type, or an unknown ``receiver``.

    Examples
    --------
    >>> pts = pass_points(TaskGeometry(), "B", Protocol())
    >>> pts.shape
    (64, 2)
    >>> bool(pts[:, 1].max() < TaskGeometry().rest_B_m[1])  # on the passer's side of B's hand
    True
    """
    require_instance(geometry, "pass_points: geometry", TaskGeometry, "a TaskGeometry")
    if receiver not in SIDES:
        raise InputError(f"pass_points: receiver: expected one of {list(SIDES)}, got {receiver!r}")
    require_instance(protocol, "pass_points: protocol", Protocol, "a Protocol")
    rx, ry = geometry.rest(receiver)
    toward_passer = -1.0 if receiver == "B" else 1.0
    gap_x, gap_y = protocol.pass_region_gap_m
    offsets = np.geomspace(
        protocol.pass_offset_min_m, protocol.pass_region_size_m, protocol.pass_points_per_axis
    )
    ox, oy = np.meshgrid(offsets, offsets, indexing="ij")
    xs = rx - gap_x - ox.ravel()
    ys = ry + toward_passer * (gap_y + oy.ravel())
    return np.column_stack([xs, ys])
