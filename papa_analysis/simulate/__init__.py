"""Simulated studies: the PAPA model driving two actors through the study's protocol.

``simulate_study`` and ``simulate_session`` return :class:`papa_analysis.io.Dataset`
objects in exactly the recorded format (``meta.simulated`` is True);
``save_simulated_study`` writes the same study straight to a dataset folder, one session at
a time, so memory stays flat in the number of sessions. ``actors`` defines PAPA
and the simulated-human population, ``protocol`` the blocks, trials, timing and pass
points, ``kernel`` the compiled per-update loop, ``tables`` the conversion to tidy tables;
``actors_file`` reads and writes actors files (every participant's parameters, TOML) and
``twins`` simulates a study's own design with each participant's twin.
See ``docs/simulation.md`` for every default and its source.
"""

from papa_analysis.simulate.actors import ActorParams, HumanPopulation, NoiseParams, papa_actor
from papa_analysis.simulate.actors_file import (
    Actors,
    FittedPopulation,
    actor_from_dict,
    population_of,
    read_actors,
    write_actors,
)
from papa_analysis.simulate.protocol import Protocol, pass_points, trial_schedule
from papa_analysis.simulate.study import (
    CONDITIONS,
    SavedStudy,
    StudyConfig,
    save_simulated_study,
    simulate_block,
    simulate_session,
    simulate_study,
)
from papa_analysis.simulate.twins import (
    StudyDesign,
    save_twin_studies,
    simulate_twins,
    study_design,
)

__all__ = [
    "CONDITIONS",
    "ActorParams",
    "Actors",
    "FittedPopulation",
    "HumanPopulation",
    "NoiseParams",
    "Protocol",
    "SavedStudy",
    "StudyConfig",
    "StudyDesign",
    "actor_from_dict",
    "papa_actor",
    "pass_points",
    "population_of",
    "read_actors",
    "save_simulated_study",
    "save_twin_studies",
    "simulate_block",
    "simulate_session",
    "simulate_study",
    "simulate_twins",
    "study_design",
    "trial_schedule",
    "write_actors",
]
