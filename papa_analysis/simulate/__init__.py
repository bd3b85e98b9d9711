"""Simulated studies: the PAPA model driving two actors through the study's protocol.

``simulate_study`` and ``simulate_session`` return :class:`papa_analysis.io.Dataset`
objects in exactly the recorded format (``meta.simulated`` is True);
``save_simulated_study`` writes the same study straight to a dataset folder, one session at
a time, so memory stays flat in the number of sessions. ``actors`` defines PAPA
and the simulated-human population, ``protocol`` the blocks, trials, timing and pass
points, ``kernel`` the compiled per-update loop, ``tables`` the conversion to tidy tables.
See ``docs/simulation.md`` for every default and its source.
"""

from papa_analysis.simulate.actors import ActorParams, HumanPopulation, NoiseParams, papa_actor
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

__all__ = [
    "CONDITIONS",
    "ActorParams",
    "HumanPopulation",
    "NoiseParams",
    "Protocol",
    "SavedStudy",
    "StudyConfig",
    "papa_actor",
    "pass_points",
    "save_simulated_study",
    "simulate_block",
    "simulate_session",
    "simulate_study",
    "trial_schedule",
]
