"""The paper's headline tests as power-analysis replicates on simulated studies.

Each test simulates a study with ``n`` pairs (sessions) in every condition it needs, runs
the analysis the report runs on that study, and decides as the report's "paper vs this
dataset" verdict does (the division-of-labour test asks for evidence for the null,
``BF01 > 3``, as an equivalence claim needs):

========================  ==========================================================
``emd-pairs``             pair-level EMD ANOVA across the three conditions, and HHI
                          above both HAI conditions by Tukey HSD (Section 4.2.2)
``pass-informed``         passes per pick-up per actor, HAI-informed above HHI by Tukey
                          HSD after the one-way ANOVA (Section 4.2.1, Figure 7)
``division-equivalence``  division of labour equal across conditions: JZS Bayes factor
                          ``BF01 > 3`` (Section 4.2.1, Table 1)
``pickup-tree``           the HHI pick-up tree (C4.5, J48 -M 50, attribute elimination)
                          keeps a hand-to-disc distance and a body-size attribute
                          (Section 2.2.1)
========================  ==========================================================

The simulated population is a :class:`~papa_analysis.simulate.StudyConfig`: the default
one, or any other (a configuration whose ``population`` and ``papa`` hold calibrated actors
plugs in unchanged).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np

from papa_analysis.errors import InputError, PapaError
from papa_analysis.inputs import RandomState, check_integer
from papa_analysis.io.dataset import Dataset
from papa_analysis.power.engine import Outcome, PowerResult, simulated_power
from papa_analysis.schema import STUDY_CONDITIONS
from papa_analysis.simulate import StudyConfig, simulate_study

#: BF01 above which the division of labour counts as equal across conditions.
EQUIVALENCE_BF01: float = 3.0


def _emd_pairs(dataset: Dataset) -> Outcome:
    from papa_analysis.heatmaps import dataset_signatures, mean_emd_per_unit, pairwise_emd
    from papa_analysis.report.sections.hai import hhi_more_variable
    from papa_analysis.stats import emd_comparisons

    signatures = dataset_signatures(dataset, level="pair")
    pairs = pairwise_emd(signatures, within=("condition", "block"), jobs=1, progress=False)
    result = emd_comparisons(mean_emd_per_unit(pairs), group="condition")["emd"]
    if result.anova is None:
        return Outcome(False, note="; ".join(result.notes) or "no ANOVA")
    found, _ = hhi_more_variable(result, "pair")
    return Outcome(found, float(result.anova["p"].iloc[0]))


def _pass_informed(dataset: Dataset) -> Outcome:
    from papa_analysis.report.sections.hai import informed_pass_more
    from papa_analysis.stats import pass_percentages

    result = pass_percentages(
        dataset.trials, dataset.blocks, dataset.sessions, dataset.participants
    )
    if result.anova is None:
        return Outcome(False, note="; ".join(result.notes) or "no ANOVA")
    return Outcome(informed_pass_more(result), float(result.anova["p"].iloc[0]))


def _division_equivalence(dataset: Dataset) -> Outcome:
    from papa_analysis.stats import division_of_labour

    result = division_of_labour(dataset.trials, dataset.blocks, dataset.sessions)
    if result.bayes is None:
        return Outcome(False, note="; ".join(result.notes) or "no Bayes factor")
    bf01 = 1.0 / float(result.bayes["bf10"].iloc[1])
    return Outcome(bf01 > EQUIVALENCE_BF01, bf01)


def _pickup_tree(dataset: Dataset) -> Outcome:
    from papa_analysis.decisions import decision_tree_analysis
    from papa_analysis.report.sections.decisions import paper_pattern_kept

    result = decision_tree_analysis(dataset, "pickup", random_state=1, jobs=1)
    kept, _ = paper_pattern_kept("pickup", set(result.attributes["attribute"]))
    return Outcome(kept, float(result.accuracy))


@dataclass(frozen=True)
class StudyTest:
    """One headline test.

    Attributes
    ----------
    name : str
        Its command-line name.
    title : str
        What it tests, in words.
    statistic : str
        What :attr:`Outcome.statistic` holds for it.
    conditions : tuple of str
        Conditions simulated, ``n`` pairs each.
    analyse : callable
        ``analyse(dataset) -> Outcome``.
    """

    name: str
    title: str
    statistic: str
    conditions: tuple[str, ...]
    analyse: Callable[[Dataset], Outcome]


TESTS: dict[str, StudyTest] = {
    t.name: t
    for t in (
        StudyTest(
            "emd-pairs",
            "pair-level EMD: HHI more variable than both HAI conditions",
            "ANOVA p",
            STUDY_CONDITIONS,
            _emd_pairs,
        ),
        StudyTest(
            "pass-informed",
            "passes per pick-up: HAI-informed above HHI",
            "ANOVA p",
            STUDY_CONDITIONS,
            _pass_informed,
        ),
        StudyTest(
            "division-equivalence",
            "division of labour equal across conditions (BF01 > 3)",
            "BF01",
            STUDY_CONDITIONS,
            _division_equivalence,
        ),
        StudyTest(
            "pickup-tree",
            "HHI pick-up tree keeps hand-to-disc distance and body size",
            "CV accuracy",
            ("HHI",),
            _pickup_tree,
        ),
    )
}


def study_replicate(
    n: int,
    random_state: np.random.SeedSequence,
    test: str,
    *,
    config: StudyConfig | None = None,
) -> Outcome:
    """Simulate one study of ``n`` pairs per condition and run the test ``test`` on it.

    Parameters
    ----------
    n : int
        Pairs (sessions) per simulated condition.
    random_state : numpy.random.SeedSequence
        The study's random stream (the simulator's seed is its first 32-bit word).
    test : str
        A key of :data:`TESTS`.
    config : StudyConfig, optional
        Protocol, geometry and actors (default :class:`StudyConfig`).

    Returns
    -------
    Outcome
        A failed analysis (:class:`~papa_analysis.errors.PapaError`, e.g. a study without
        passes) is a non-rejection with the reason in ``note``.

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=20))
    >>> out = study_replicate(2, np.random.SeedSequence(1), test="division-equivalence",
    ...                       config=cfg)
    >>> isinstance(out.reject, bool)
    True
    """
    spec = _test(test)
    check_integer(n, "study_replicate: n", minimum=1)
    if not isinstance(random_state, np.random.SeedSequence):
        raise InputError(
            "study_replicate: random_state must be a numpy.random.SeedSequence, "
            f"got {type(random_state).__name__}"
        )
    counts = dict.fromkeys(STUDY_CONDITIONS, 0) | dict.fromkeys(spec.conditions, n)
    dataset = simulate_study(
        n_hhi=counts["HHI"],
        n_deception=counts["HAI-deception"],
        n_informed=counts["HAI-informed"],
        random_state=int(random_state.generate_state(1)[0]),
        config=config,
        jobs=1,
    )
    try:
        return spec.analyse(dataset)
    except PapaError as exc:
        return Outcome(False, note=str(exc))


def study_power(
    test: str,
    pairs: Sequence[int],
    replicates: int,
    *,
    config: StudyConfig | None = None,
    random_state: RandomState = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> PowerResult:
    """Power of one of the paper's headline tests for each number of pairs per condition.

    Parameters
    ----------
    test : str
        One of :data:`TESTS`: ``"emd-pairs"``, ``"pass-informed"``,
        ``"division-equivalence"``, ``"pickup-tree"``.
    pairs : sequence of int
        Pairs (sessions) per condition to try, e.g. ``[4, 6, 8, 10, 15, 20]`` (the paper
        ran 10).
    replicates : int
        Simulated studies per size.
    config : StudyConfig, optional
        The simulated population and protocol (default: the default population, the
        paper's 2 blocks of 150 trials).
    random_state : int, numpy.random.Generator, SeedSequence or None
        Root seed (see :func:`~papa_analysis.power.engine.simulated_power`).
    jobs, executor, progress
        As :func:`~papa_analysis.power.engine.simulated_power`.

    Returns
    -------
    PowerResult
        ``summary`` (power and Monte-Carlo SE per size, ``n`` = pairs per condition) and
        ``replicates`` (``statistic`` as :attr:`StudyTest.statistic`).

    Raises
    ------
    InputError
        For an unknown test or invalid sizes.

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=20))
    >>> res = study_power("division-equivalence", [2], 2, config=cfg, random_state=1, jobs=1)
    >>> res.summary[["n", "replicates"]].values.tolist()
    [[2, 2]]
    """
    _test(test)
    replicate = partial(study_replicate, test=test, config=config)
    return simulated_power(
        replicate,
        pairs,
        replicates,
        random_state=random_state,
        jobs=jobs,
        executor=executor,
        progress=progress,
    )


def _test(name: str) -> StudyTest:
    if not isinstance(name, str) or name not in TESTS:
        raise InputError(f"power: unknown test {name!r}; expected one of {list(TESTS)}")
    return TESTS[name]
