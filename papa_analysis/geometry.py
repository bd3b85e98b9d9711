"""The task's geometry: table, disc-appearance region, targets, rest positions, radii.

Coordinates are the *table frame* (metres): origin at the corner of the table at the
disc-appearance end on side A's edge, ``x`` along the table's length towards the targets,
``y`` across its width from side A's edge towards side B's edge, ``z`` up from the table top.

Every default carries its source. The paper gives the table size, that discs appear near the
left end within the middle third of the width, the five targets across the right end with G in
the middle, and rest positions 0.15 m from each actor's edge in front of the right shoulder with
the right hands equidistant from the appearance region and the targets. The exact appearance
box, target coordinates and radii are not published; the values below are assumptions chosen
so that these constraints hold (see ``SOURCES``).
"""

from __future__ import annotations

import re
from dataclasses import asdict, dataclass, field, fields
from typing import Any

import numpy as np

from papa_analysis.errors import InputError
from papa_analysis.inputs import is_finite_number

#: The paper's five targets, named by the colour of their discs (the default geometry's).
TARGET_COLORS: tuple[str, ...] = ("M", "Y", "G", "B", "R")
#: What a target's name may be: a task of any number of targets names each one.
TARGET_NAME = re.compile(r"^[A-Za-z0-9][A-Za-z0-9_.-]{0,31}$")
SIDES: tuple[str, ...] = ("A", "B")

SOURCES: dict[str, str] = {
    "table_length_m": "paper, section 2.1.2: table 1.65 m x 0.89 m",
    "table_width_m": "paper, section 2.1.2: table 1.65 m x 0.89 m",
    "appearance_x_m": "assumption: near the left end of the table (paper, Figure 3)",
    "appearance_y_m": "paper, section 2.1.3: the middle third of the table's width",
    "targets": (
        "assumption: five targets across the right end, G in the middle, M nearest side B "
        "(paper, Figure 3); 0.15 m apart at x = 1.50 m"
    ),
    "rest_A_m": (
        "paper, section 2.2.1: 0.15 m from the actor's table edge; x = mid-length so the hand "
        "is equidistant from appearance region and targets (section 2.1.2)"
    ),
    "rest_B_m": "as rest_A_m, on side B's edge",
    "disc_radius_m": "assumption",
    "hand_radius_m": "assumption (the avatar's hand is a sphere; paper, section 2.1.2)",
    "contact_tolerance_m": "assumption: a pick-up is contact of hand sphere and disc",
    "lift_height_m": "assumption: a release is the hand lifted this far above the table",
}


@dataclass(frozen=True)
class TaskGeometry:
    """Geometry of the pick-and-place table, in the table frame (metres).

    Attributes
    ----------
    table_length_m, table_width_m : float
        Table size (x and y extent).
    appearance_x_m, appearance_y_m : tuple of float
        ``(low, high)`` ranges of the disc-appearance box.
    targets : dict
        Target centre ``(x, y)`` per target name; the paper's five are named by their
        discs' colours M, Y, G, B, R (the default). A task may have any number of targets
        with any names (letters, digits, ``_.-``, up to 32 characters); ``trials.color``
        then holds these names.
    rest_A_m, rest_B_m : tuple of float
        Resting right-hand position ``(x, y)`` of the actor on side A and B.
    disc_radius_m, hand_radius_m : float
        Radius of the disc and of the hand sphere.
    contact_tolerance_m : float
        Extra distance beyond touching (hand radius + disc radius) that still counts as contact.
    lift_height_m : float
        Height of the hand above the table beyond which a held disc is released.

    Examples
    --------
    >>> g = TaskGeometry()
    >>> g.target("G")
    (1.5, 0.445)
    >>> round(g.rest_distance_to_target("A", "M"), 3)
    0.9
    """

    table_length_m: float = 1.65
    table_width_m: float = 0.89
    appearance_x_m: tuple[float, float] = (0.05, 0.20)
    appearance_y_m: tuple[float, float] = (0.297, 0.593)
    targets: dict[str, tuple[float, float]] = field(
        default_factory=lambda: {
            "M": (1.50, 0.745),
            "Y": (1.50, 0.595),
            "G": (1.50, 0.445),
            "B": (1.50, 0.295),
            "R": (1.50, 0.145),
        }
    )
    rest_A_m: tuple[float, float] = (0.825, 0.15)
    rest_B_m: tuple[float, float] = (0.825, 0.74)
    disc_radius_m: float = 0.04
    hand_radius_m: float = 0.03
    contact_tolerance_m: float = 0.005
    lift_height_m: float = 0.05

    def __post_init__(self) -> None:
        problems = []
        for name in ("table_length_m", "table_width_m", "disc_radius_m", "hand_radius_m"):
            value = getattr(self, name)
            if not (is_finite_number(value) and value > 0):
                problems.append(f"{name} must be a positive number, got {value!r}")
        for name in ("appearance_x_m", "appearance_y_m"):
            low, high = getattr(self, name)
            if not low < high:
                problems.append(f"{name} must be (low, high) with low < high, got {(low, high)}")
        problems += _target_problems(self.targets)
        if problems:
            raise InputError("TaskGeometry: " + "; ".join(problems))

    @property
    def contact_distance_m(self) -> float:
        """Hand-centre to disc-centre distance at which the hand touches the disc."""
        return self.hand_radius_m + self.disc_radius_m + self.contact_tolerance_m

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(x_min, x_max, y_min, y_max)`` of the table top."""
        return (0.0, self.table_length_m, 0.0, self.table_width_m)

    def target(self, color: str) -> tuple[float, float]:
        """Centre of the target named ``color`` (the default's: M, Y, G, B, R)."""
        try:
            return self.targets[color]
        except (KeyError, TypeError):
            raise InputError(
                f"unknown target {color!r}; this geometry's targets are {list(self.targets)}"
            ) from None

    def rest(self, side: str) -> tuple[float, float]:
        """Resting hand position of the actor on ``side`` (A or B)."""
        if side == "A":
            return self.rest_A_m
        if side == "B":
            return self.rest_B_m
        raise InputError(f"unknown side {side!r}; expected 'A' or 'B'")

    def rest_distance_to_target(self, side: str, color: str) -> float:
        """Distance from the resting hand of ``side`` to the target of ``color`` (m)."""
        (rx, ry), (tx, ty) = self.rest(side), self.target(color)
        return float(np.hypot(tx - rx, ty - ry))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (tuples become lists), as stored in ``datapackage.json``."""
        out = asdict(self)
        return {k: _listify(v) for k, v in out.items()}

    @classmethod
    def from_dict(cls, data: dict[str, Any], *, where: str = "geometry") -> TaskGeometry:
        """Build from a dictionary as written by :meth:`to_dict`; unknown keys are an error."""
        if not isinstance(data, dict):
            raise InputError(f"{where}: expected an object, got {type(data).__name__}")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise InputError(f"{where}: unknown keys {unknown}; expected some of {sorted(known)}")
        kwargs: dict[str, Any] = {}
        try:
            for key, value in data.items():
                if key == "targets":
                    kwargs[key] = {str(c): (float(p[0]), float(p[1])) for c, p in value.items()}
                elif isinstance(value, list):
                    kwargs[key] = tuple(float(v) for v in value)
                else:
                    kwargs[key] = float(value)
        except (TypeError, ValueError, AttributeError, IndexError) as exc:
            raise InputError(f"{where}: malformed value for {key!r}: {exc}") from None
        try:
            return cls(**kwargs)
        except InputError as exc:
            raise InputError(f"{where}: {exc}") from None


def _target_problems(targets: object) -> list[str]:
    if not isinstance(targets, dict) or not targets:
        return [f"targets must name at least one target's (x, y), got {targets!r}"]
    problems = []
    bad = [name for name in targets if not (isinstance(name, str) and TARGET_NAME.match(name))]
    if bad:
        problems.append(
            f"target names must be letters, digits and _.- (up to 32 characters), got {bad}"
        )
    for name, place in targets.items():
        if not (isinstance(place, tuple) and len(place) == 2 and all(map(is_finite_number, place))):
            problems.append(f"target {name!r} must be (x, y) in metres, got {place!r}")
    return problems


def _listify(value: Any) -> Any:
    if isinstance(value, tuple):
        return [_listify(v) for v in value]
    if isinstance(value, dict):
        return {k: _listify(v) for k, v in value.items()}
    return value
