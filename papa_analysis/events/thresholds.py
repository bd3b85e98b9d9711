"""The distances that turn positions into events, all taken from the task geometry."""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from typing import Any

from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.inputs import is_finite_number


@dataclass(frozen=True)
class EventThresholds:
    """Distances used to derive events from frames (metres); see ``docs/events.md``.

    Attributes
    ----------
    contact_distance_m : float
        A hand touches the disc when its centre is at most this far from the disc's centre
        (3-D when both heights are known, else in the table plane). Default
        ``geometry.contact_distance_m`` (hand radius + disc radius + contact tolerance).
    lift_height_m : float
        A hand higher than this above the table neither picks up nor keeps holding the disc
        (the task's release gesture). Default ``geometry.lift_height_m``.
    move_threshold_m : float
        A touch is a pick-up only once the disc has moved this far with the hand. Default
        ``geometry.contact_tolerance_m``.
    still_tolerance_m : float
        The disc is still (lying where it was) while it stays this close to one position;
        pick-up is the last still sample before it moves, a release without a lift the
        first sample from which it stays still. Default ``0.2 * geometry.contact_tolerance_m``.
    place_radius_m : float
        The disc is placed when its centre comes this close to its target's centre (table
        plane). Default ``0.5 * geometry.disc_radius_m`` (2 cm with the default geometry):
        the disc then covers the target centre with most of its area. The geometry has no
        target size; 2 cm is also the arrival tolerance of the simulator's movement model.
    rest_radius_m : float
        A hand is at its rest position when within this distance of it (table plane).
        Default ``geometry.contact_distance_m``, the distance that counts as touching.

    Examples
    --------
    >>> t = EventThresholds.from_geometry(TaskGeometry())
    >>> round(t.contact_distance_m, 3), t.lift_height_m
    (0.075, 0.05)
    >>> EventThresholds.from_geometry(TaskGeometry(), place_radius_m=0.02).place_radius_m
    0.02
    """

    contact_distance_m: float
    lift_height_m: float
    move_threshold_m: float
    still_tolerance_m: float
    place_radius_m: float
    rest_radius_m: float

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if not (is_finite_number(value) and value > 0):
                raise InputError(
                    f"EventThresholds: {f.name} must be a positive number of metres, got {value!r}"
                )

    @classmethod
    def from_geometry(cls, geometry: TaskGeometry, **overrides: Any) -> EventThresholds:
        """Thresholds from ``geometry``, with any field replaced by a keyword of its name.

        Parameters
        ----------
        geometry : TaskGeometry
            The dataset's geometry (``dataset.geometry``).
        **overrides : float
            Field values to use instead of the geometry-derived defaults.

        Returns
        -------
        EventThresholds

        Raises
        ------
        InputError
            If an override names no field or a value is not a positive number.
        """
        if not isinstance(geometry, TaskGeometry):
            raise InputError(f"geometry must be a TaskGeometry, got {type(geometry).__name__}")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(overrides) - known)
        if unknown:
            raise InputError(
                f"EventThresholds: unknown threshold(s) {unknown}; expected some of {sorted(known)}"
            )
        base = cls(
            contact_distance_m=geometry.contact_distance_m,
            lift_height_m=geometry.lift_height_m,
            move_threshold_m=geometry.contact_tolerance_m,
            still_tolerance_m=0.2 * geometry.contact_tolerance_m,
            place_radius_m=0.5 * geometry.disc_radius_m,
            rest_radius_m=geometry.contact_distance_m,
        )
        return replace(base, **overrides)
