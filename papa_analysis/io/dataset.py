"""The in-memory dataset: the tidy tables plus the metadata that travels with them."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import pandas as pd

from papa_analysis.geometry import TaskGeometry
from papa_analysis.schema import schema_version


@dataclass(frozen=True)
class DatasetMeta:
    """Metadata of a dataset, stored in the ``papa`` section of ``datapackage.json``.

    Attributes
    ----------
    name : str
        Dataset name (lower case, digits, ``.``, ``_``, ``-``); reports are written under it.
    geometry : TaskGeometry
        The task geometry the coordinates refer to; analyses read it from here.
    nominal_rate_hz : float
        The logger's nominal sampling rate. Timestamps are never assumed evenly spaced:
        analyses use the recorded times.
    evenly_spaced : bool
        Whether the logger claims evenly spaced samples (informative only).
    simulated : bool
        True for datasets produced by :mod:`papa_analysis.simulate`; reports say so.
    provenance : dict
        Free-form JSON-ready record of where the data came from (simulator version and seed,
        import mapping, ...).
    schema_version : str
        Version of ``data_schema/`` the tables follow.
    """

    name: str
    geometry: TaskGeometry = field(default_factory=TaskGeometry)
    nominal_rate_hz: float = 70.0
    evenly_spaced: bool = False
    simulated: bool = False
    provenance: dict[str, Any] = field(default_factory=dict)
    schema_version: str = field(default_factory=schema_version)

    def to_dict(self) -> dict[str, Any]:
        """The ``papa`` section of ``datapackage.json``."""
        return {
            "schema_version": self.schema_version,
            "geometry": self.geometry.to_dict(),
            "sampling": {
                "nominal_rate_hz": self.nominal_rate_hz,
                "evenly_spaced": self.evenly_spaced,
            },
            "simulated": self.simulated,
            "provenance": self.provenance,
        }


@dataclass(frozen=True)
class Dataset:
    """A study's tables (see ``data_schema/README.md``) and their metadata.

    Attributes
    ----------
    participants, sessions, blocks, trials, frames : pandas.DataFrame
        The tables, with the columns of their Table Schema.
    questionnaire : pandas.DataFrame or None
        Exit-questionnaire answers, when the dataset has them.
    meta : DatasetMeta
        Geometry, sampling, provenance.
    """

    participants: pd.DataFrame
    sessions: pd.DataFrame
    blocks: pd.DataFrame
    trials: pd.DataFrame
    frames: pd.DataFrame
    meta: DatasetMeta
    questionnaire: pd.DataFrame | None = None

    @property
    def geometry(self) -> TaskGeometry:
        """Shortcut for ``meta.geometry``."""
        return self.meta.geometry

    def tables(self) -> dict[str, pd.DataFrame]:
        """The tables present, by name, in schema order."""
        out = {
            "participants": self.participants,
            "sessions": self.sessions,
            "blocks": self.blocks,
            "trials": self.trials,
            "frames": self.frames,
        }
        if self.questionnaire is not None:
            out["questionnaire"] = self.questionnaire
        return out

    def with_tables(self, **tables: pd.DataFrame | None) -> Dataset:
        """A copy with some tables replaced (e.g. ``ds.with_tables(trials=derived)``)."""
        return replace(self, **tables)

    def actors(self) -> pd.DataFrame:
        """Who stood on which side in each block.

        Returns
        -------
        pandas.DataFrame
            One row per session, block and side with an actor (the empty side B of a
            one-person block has none): ``session_id, block, phase, side, participant_id,
            condition`` and the participant's columns (``kind``, ``height_m``,
            ``arm_length_m``, ...).
        """
        long = self.blocks.melt(
            id_vars=["session_id", "block", "phase"],
            value_vars=["actor_A", "actor_B"],
            var_name="side",
            value_name="participant_id",
        )
        long["side"] = long["side"].str.removeprefix("actor_")
        long = long[long["participant_id"].notna()]
        long = long.merge(self.sessions, on="session_id", how="left")
        long = long.merge(self.participants, on="participant_id", how="left")
        return long.sort_values(["session_id", "block", "side"], ignore_index=True)
