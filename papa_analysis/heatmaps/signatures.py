"""Trajectory signatures: one low-resolution heat map per pair or per actor and block."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.coverage import no_block, pair_blocks, sessions_without_phase, warn_left_out
from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES, TaskGeometry
from papa_analysis.heatmaps.histogram import (
    Histogram2D,
    bin_positions,
    grid_edges,
    position_rows,
)
from papa_analysis.inputs import require_columns, require_dataset
from papa_analysis.io.dataset import Dataset

LEVELS: tuple[str, ...] = ("pair", "actor")

_BLOCK_KEYS = ("session_id", "block")


@dataclass(frozen=True, eq=False)
class Signatures:
    """A stack of histograms on one grid, with a tidy table saying whose each one is.

    Attributes
    ----------
    index : pandas.DataFrame
        One row per histogram, in stack order (see :func:`signatures` for the columns).
    counts : numpy.ndarray
        Read-only ``int64`` array of shape ``(n, nx, ny)``; ``counts[i]`` belongs to
        ``index.iloc[i]``.
    x_edges, y_edges : numpy.ndarray
        Cell edges along x and y shared by every histogram, m.

    Examples
    --------
    >>> from papa_analysis.heatmaps.histogram import grid_edges
    >>> x, y = grid_edges((2, 3))
    >>> s = Signatures(pd.DataFrame({"unit": ["S1"]}), np.ones((1, 2, 3), np.int64), x, y)
    >>> len(s), s.histogram(0).n_counted
    (1, 6)
    """

    index: pd.DataFrame
    counts: np.ndarray
    x_edges: np.ndarray
    y_edges: np.ndarray

    def __post_init__(self) -> None:
        counts = np.asarray(self.counts)
        if counts.ndim != 3 or counts.shape[0] != len(self.index):
            raise InputError(
                f"Signatures: counts must have shape (len(index), nx, ny) = "
                f"({len(self.index)}, nx, ny), got {counts.shape}"
            )
        # validates the grid once, through the histogram's own checks
        Histogram2D(np.zeros(counts.shape[1:], np.int64), self.x_edges, self.y_edges)
        counts = counts.copy()
        counts.setflags(write=False)
        object.__setattr__(self, "counts", counts)
        object.__setattr__(self, "index", self.index.reset_index(drop=True))
        for name in ("x_edges", "y_edges"):
            edges = np.array(getattr(self, name), dtype=np.float64)
            edges.setflags(write=False)
            object.__setattr__(self, name, edges)

    def __len__(self) -> int:
        return int(self.counts.shape[0])

    def without_empty(self) -> Signatures:
        """These signatures less those that counted no sample, with a warning naming them.

        An actor whose hand was never tracked in a block (every sample missing or off the
        table) has an empty signature, which no EMD can compare; leave it out this way
        rather than losing the whole comparison.

        Returns
        -------
        Signatures
            The non-empty ones, in the same order (``self`` when none is empty).

        Warns
        -----
        LeftOutWarning
            Naming each unit and block left out.

        Examples
        --------
        >>> import warnings
        >>> from papa_analysis.heatmaps.histogram import grid_edges
        >>> x, y = grid_edges((2, 2))
        >>> counts = np.array([np.ones((2, 2)), np.zeros((2, 2))], np.int64)
        >>> s = Signatures(pd.DataFrame({"unit": ["S1", "S2"], "block": 1}), counts, x, y)
        >>> with warnings.catch_warnings():
        ...     warnings.simplefilter("ignore")
        ...     kept = s.without_empty()
        >>> kept.index["unit"].tolist()
        ['S1']
        """
        empty = self.counts.sum(axis=(1, 2)) == 0
        if not empty.any():
            return self
        gone = self.index.loc[empty]
        names = gone["unit"].astype(str)
        if "block" in gone:
            names = names + " block " + gone["block"].astype(str)
        warn_left_out("signatures", "unit", names, "no sample counted", stacklevel=3)
        return Signatures(self.index.loc[~empty], self.counts[~empty], self.x_edges, self.y_edges)

    @property
    def cell_size(self) -> tuple[float, float]:
        """``(dx, dy)`` of the grid, m."""
        return self.histogram(0).cell_size if len(self) else (np.nan, np.nan)

    def histogram(self, i: int) -> Histogram2D:
        """The ``i``-th signature as a :class:`Histogram2D` (e.g. to plot it)."""
        row = self.index.iloc[i]
        return Histogram2D(
            self.counts[i],
            self.x_edges,
            self.y_edges,
            points=tuple(str(row["points"]).split("+")) if "points" in row else (),
            n_nan=int(row.get("n_nan", 0)),
            n_outside=int(row.get("n_outside", 0)),
        )


def signatures(
    frames: pd.DataFrame,
    blocks: pd.DataFrame,
    *,
    level: str = "pair",
    bins: tuple[int, int] | str = "signature",
    extent: Sequence[float] | None = None,
    geometry: TaskGeometry | None = None,
    sessions: pd.DataFrame | None = None,
    participants: pd.DataFrame | None = None,
    phases: Sequence[str] | None = ("experimental",),
) -> Signatures:
    """Trajectory histograms ("signatures") per pair or per actor, one per block.

    A pair's signature counts both actors' hand positions (points ``hand_A`` and ``hand_B``)
    in a block; an actor's counts the hand of the side that actor stood on in that block
    (``blocks.actor_A`` / ``actor_B``), so it follows the actor when sides switch. A
    one-person session (``actor_B`` empty) has actor signatures but no pair signature: the
    pair level leaves it out, saying so.

    Parameters
    ----------
    frames : pandas.DataFrame
        Frames table (``session_id, block, point, x, y`` used).
    blocks : pandas.DataFrame
        Blocks table: which blocks to build signatures for, and who stood where.
    level : {"pair", "actor"}, default "pair"
        One signature per session and block, or per actor and block.
    bins : (int, int) or str, default "signature"
        Grid, as in :func:`~papa_analysis.heatmaps.histogram.trajectory_histogram`
        (``"signature"`` is the paper's 50 x 62).
    extent : (x_min, x_max, y_min, y_max), optional
        Region the grid covers, m; default the table top of ``geometry``.
    geometry : TaskGeometry, optional
        Task geometry for the default extent.
    sessions : pandas.DataFrame, optional
        Sessions table; adds ``condition``.
    participants : pandas.DataFrame, optional
        Participants table; adds ``kind`` at actor level.
    phases : sequence of str or None, default ("experimental",)
        Keep blocks of these phases (the paper uses the experimental blocks); None keeps all.

    Returns
    -------
    Signatures
        The stack and its ``index``, one row per signature in stack order:

        - ``session_id``, ``block``, ``phase``: the block (from ``blocks``).
        - ``level``: ``"pair"`` or ``"actor"``.
        - ``unit``: whose signature it is, stable across blocks: the session id for a pair,
          ``"<session_id>/<participant_id>"`` for an actor (a PAPA instance is the agent of
          one session).
        - ``side``, ``participant_id`` (actor level): where the actor stood in that block.
        - ``points``: the tracked points counted, joined by ``+``.
        - ``condition`` (with ``sessions``): the session's condition.
        - ``kind`` (actor level, with ``participants``): ``human`` or ``agent``.
        - ``agent_group`` (actor level, with both): ``"<kind> in HHI"`` or ``"<kind> in HAI"``
          (the paper's individual-level groups: humans in HHI, humans in HAI, PAPA in HAI).
        - ``n_counted``: samples counted; ``n_nan``: samples with a missing coordinate;
          ``n_outside``: samples outside the extent (neither is counted).

    Raises
    ------
    InputError
        If a table lacks a needed column, has duplicate keys, ``level`` is unknown, or no
        block is left after the ``phases`` filter.

    References
    ----------
    Lamb, M. et al. (2019). A hierarchical behavioral dynamic approach for naturally adaptive
    human-agent pick-and-place interactions. Complexity. Section 4.2.2.

    Examples
    --------
    >>> blocks = pd.DataFrame({"session_id": ["S1"], "block": [1], "phase": ["experimental"],
    ...                        "actor_A": ["P1"], "actor_B": ["P2"]})
    >>> frames = pd.DataFrame({"session_id": "S1", "block": 1, "point": ["hand_A", "hand_B"],
    ...                        "x": [0.5, 1.0], "y": [0.1, 0.8]})
    >>> s = signatures(frames, blocks, level="actor")
    >>> s.index[["unit", "side", "n_counted"]].to_numpy().tolist()
    [['S1/P1', 'A', 1], ['S1/P2', 'B', 1]]
    """
    if level not in LEVELS:
        raise InputError(f"level: expected one of {list(LEVELS)}, got {level!r}")
    x_edges, y_edges = grid_edges(bins, extent, geometry)
    units = _units(blocks, level, phases)
    units = _add_descriptions(units, level, sessions, participants)

    point_keys = [*_BLOCK_KEYS] if level == "pair" else [*_BLOCK_KEYS, "point"]
    rows = position_rows(frames, ("hand_A", "hand_B"), tuple(_BLOCK_KEYS))
    if level == "pair":
        lookup = pd.MultiIndex.from_frame(units[list(_BLOCK_KEYS)])
    else:
        lookup = pd.MultiIndex.from_frame(units[list(_BLOCK_KEYS)].assign(point=units["points"]))
    unit = lookup.get_indexer(pd.MultiIndex.from_frame(rows[point_keys]))
    cell, missing, outside = bin_positions(
        rows["x"].to_numpy(np.float64, na_value=np.nan),
        rows["y"].to_numpy(np.float64, na_value=np.nan),
        x_edges,
        y_edges,
    )
    n_units, n_cells = len(units), (x_edges.size - 1) * (y_edges.size - 1)
    kept = (unit >= 0) & (cell >= 0)
    counts = np.bincount(unit[kept] * n_cells + cell[kept], minlength=n_units * n_cells)
    counts = counts.reshape(n_units, x_edges.size - 1, y_edges.size - 1).astype(np.int64)
    units["n_counted"] = counts.sum(axis=(1, 2))
    units["n_nan"] = np.bincount(unit[(unit >= 0) & missing], minlength=n_units)
    units["n_outside"] = np.bincount(unit[(unit >= 0) & outside], minlength=n_units)
    return Signatures(units, counts, x_edges, y_edges)


def dataset_signatures(
    dataset: Dataset,
    *,
    level: str = "pair",
    bins: tuple[int, int] | str = "signature",
    extent: Sequence[float] | None = None,
    phases: Sequence[str] | None = ("experimental",),
) -> Signatures:
    """:func:`signatures` of a :class:`~papa_analysis.io.dataset.Dataset`.

    Uses its frames, blocks, sessions (for ``condition``), participants (for ``kind`` and
    ``agent_group``) and geometry (for the default extent); see :func:`signatures` for the
    parameters and the returned columns.

    Examples
    --------
    >>> from papa_analysis.io.dataset import DatasetMeta
    >>> t = pd.DataFrame
    >>> ds = Dataset(
    ...     participants=t({"participant_id": ["P1", "P2"], "kind": ["human", "agent"]}),
    ...     sessions=t({"session_id": ["S1"], "condition": ["HAI-informed"]}),
    ...     blocks=t({"session_id": ["S1"], "block": [1], "phase": ["experimental"],
    ...               "actor_A": ["P1"], "actor_B": ["P2"]}),
    ...     trials=t(), meta=DatasetMeta(name="tiny"),
    ...     frames=t({"session_id": "S1", "block": 1, "point": ["hand_A", "hand_B"],
    ...               "x": [0.5, 1.0], "y": [0.1, 0.8]}))
    >>> dataset_signatures(ds, level="actor").index["agent_group"].tolist()
    ['human in HAI', 'agent in HAI']
    """
    require_dataset(dataset, "dataset_signatures: dataset")
    return signatures(
        dataset.frames,
        dataset.blocks,
        level=level,
        bins=bins,
        extent=extent,
        geometry=dataset.geometry,
        sessions=dataset.sessions,
        participants=dataset.participants,
        phases=phases,
    )


def _unique(table: pd.DataFrame, name: str, keys: list[str]) -> None:
    duplicated = table.duplicated(keys, keep=False)
    if duplicated.any():
        rows = table.index[duplicated].tolist()[:5]
        raise InputError(f"{name}: duplicate {keys} in rows {rows}; each must appear once")


def _units(blocks: pd.DataFrame, level: str, phases: Sequence[str] | None) -> pd.DataFrame:
    """One row per signature: the blocks, or their actors (one row per side)."""
    require_columns(blocks, "blocks", [*_BLOCK_KEYS, "phase", "actor_A", "actor_B"])
    _unique(blocks, "blocks", list(_BLOCK_KEYS))
    if phases is not None:
        phases = [phases] if isinstance(phases, str) else list(phases)
        missing = sessions_without_phase(blocks, phases)
        blocks = blocks.loc[blocks["phase"].isin(phases)]
        if blocks.empty:
            raise InputError(f"blocks: no block has phase in {phases}")
        warn_left_out("signatures", "session", missing, no_block(phases), stacklevel=4)
    blocks = blocks.sort_values(list(_BLOCK_KEYS)).reset_index(drop=True)
    if level == "pair":
        blocks = pair_blocks(blocks, "pair signatures")
        units = blocks[[*_BLOCK_KEYS, "phase"]].copy()
        units["level"] = "pair"
        units["unit"] = units["session_id"].astype(str)
        units["points"] = "hand_A+hand_B"
        return units
    per_side = []
    for side in SIDES:
        part = blocks[[*_BLOCK_KEYS, "phase"]].copy()
        part["side"] = side
        part["participant_id"] = blocks[f"actor_{side}"]
        per_side.append(part)
    units = pd.concat(per_side, ignore_index=True).sort_values([*_BLOCK_KEYS, "side"])
    # the empty side of a one-person block is no actor, so no unit
    units = units[units["participant_id"].notna()].reset_index(drop=True)
    units.insert(3, "level", "actor")
    units.insert(4, "unit", units["session_id"].astype(str) + "/" + units["participant_id"])
    units["points"] = "hand_" + units["side"]
    return units


def _add_descriptions(
    units: pd.DataFrame,
    level: str,
    sessions: pd.DataFrame | None,
    participants: pd.DataFrame | None,
) -> pd.DataFrame:
    """Add the session's condition and the actor's kind and agent-type group."""
    if sessions is not None:
        require_columns(sessions, "sessions", ["session_id", "condition"])
        _unique(sessions, "sessions", ["session_id"])
        units = units.merge(sessions[["session_id", "condition"]], on="session_id", how="left")
    if level == "actor" and participants is not None:
        require_columns(participants, "participants", ["participant_id", "kind"])
        _unique(participants, "participants", ["participant_id"])
        units = units.merge(
            participants[["participant_id", "kind"]], on="participant_id", how="left"
        )
        if "condition" in units:
            setting = np.where(units["condition"] == "HHI", "HHI", "HAI")
            units["agent_group"] = units["kind"].astype(str) + " in " + setting
            unknown = units["condition"].isna() | units["kind"].isna()
            units.loc[unknown, "agent_group"] = pd.NA
    return units
