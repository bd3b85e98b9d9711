"""Studies whose actors share given decision parameters: the simulator behind agent-scale fits.

:func:`papa_analysis.fit.calibrate_agent_scale` needs ``simulate(truth, random_state)`` that
returns a study of the observed design in which every actor decides continuously with the
decision parameters ``truth`` (``sigma`` of equation 6, ``sigma_s`` and ``delta_s`` of
equation 4). :class:`DecisionStudy` is that simulator (the fit does not import the
simulator, DESIGN.md section 2): HHI pairs of simulated humans drawn from the population,
with the population's spread of the pass parameters removed so that ``truth`` is every
actor's own value.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

from papa_analysis.errors import InputError
from papa_analysis.inputs import RandomState, is_finite_number, is_integer, require_dataset
from papa_analysis.io.dataset import Dataset
from papa_analysis.simulate.study import StudyConfig, simulate_study

#: Decision parameters by the fits' names, and the DecisionParams field each sets.
DECISION_FIELDS: dict[str, str] = {
    "sigma": "sigma_pickup",
    "sigma_s": "sigma_s",
    "delta_s": "delta_s",
}


@dataclass(frozen=True)
class DecisionStudy:
    """Simulate HHI studies of one design with every actor's decision parameters given.

    Attributes
    ----------
    n_hhi : int
        HHI pairs per study.
    config : StudyConfig
        Protocol (blocks, trials, continuous decisions by default), geometry, PAPA (the
        centre of the population) and the population; its pass-parameter spread
        (``sigma_s_offset``, ``sigma_s_sd``, ``delta_s_cv``) is set to zero.

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol
    >>> sim = DecisionStudy(n_hhi=1, config=StudyConfig(protocol=Protocol(n_blocks=1, n_trials=3)))
    >>> len(sim({"sigma": 2.8}, 1).trials)
    3
    """

    n_hhi: int = 10
    config: StudyConfig = field(default_factory=StudyConfig)

    def __post_init__(self) -> None:
        if not (is_integer(self.n_hhi) and self.n_hhi >= 1):
            raise InputError(f"DecisionStudy: n_hhi must be an integer >= 1, got {self.n_hhi!r}")
        if not isinstance(self.config, StudyConfig):
            raise InputError(
                f"DecisionStudy: config must be a StudyConfig, got {type(self.config).__name__}"
            )

    def __call__(self, truth: Mapping[str, float], random_state: RandomState) -> Dataset:
        """One study whose actors decide with ``truth`` (other keys, e.g. kappa, ignored)."""
        if not isinstance(truth, Mapping):
            raise InputError(f"truth: expected a mapping, got {type(truth).__name__}")
        values = {}
        for name, value in truth.items():
            if name in DECISION_FIELDS:
                if not (is_finite_number(value) and value > 0):
                    raise InputError(f"truth: {name} must be a finite number > 0, got {value!r}")
                values[DECISION_FIELDS[name]] = float(value)
        papa = self.config.papa
        config = replace(
            self.config,
            papa=replace(papa, decision=replace(papa.decision, **values)),
            population=replace(
                self.config.population, sigma_s_offset=0.0, sigma_s_sd=0.0, delta_s_cv=0.0
            ),
        )
        return simulate_study(
            n_hhi=self.n_hhi,
            n_deception=0,
            n_informed=0,
            random_state=random_state,
            config=config,
            jobs=1,
        )

    @classmethod
    def like(cls, dataset: Any, config: StudyConfig | None = None) -> DecisionStudy:
        """The simulator of ``dataset``'s design: as many HHI pairs, blocks and trials.

        Parameters
        ----------
        dataset : papa_analysis.io.Dataset
            The observed study (its HHI sessions and experimental blocks).
        config : StudyConfig, optional
            Everything else (default :class:`StudyConfig`).

        Returns
        -------
        DecisionStudy

        Raises
        ------
        InputError
            If ``dataset`` is not a dataset or has no experimental HHI block.

        Examples
        --------
        >>> from papa_analysis.io import load_dataset
        >>> DecisionStudy.like(load_dataset("tests/data/example-dataset")).n_hhi
        1
        """
        require_dataset(dataset, "DecisionStudy.like: dataset")
        config = StudyConfig() if config is None else config
        actors = dataset.actors()
        blocks = actors[(actors["condition"] == "HHI") & (actors["phase"] == "experimental")]
        if blocks.empty:
            raise InputError(
                "DecisionStudy.like: the dataset has no experimental block of an HHI session; "
                "the agent-scale fit calibrates on simulated HHI pairs"
            )
        # dataset.actors() has a row per side of each block: one key per block
        keys = blocks[["session_id", "block"]].astype({"session_id": str}).drop_duplicates()
        trials = dataset.trials.astype({"session_id": str}).merge(keys, on=["session_id", "block"])
        per_block = trials.groupby(["session_id", "block"]).size()
        n_blocks = int(keys.groupby("session_id").size().median())
        protocol = replace(
            config.protocol, n_blocks=max(1, n_blocks), n_trials=max(1, int(per_block.median()))
        )
        return cls(
            n_hhi=int(keys["session_id"].nunique()), config=replace(config, protocol=protocol)
        )
