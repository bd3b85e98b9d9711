"""The study's decision-tree analyses of the pick-up and pass decisions (section 2.2.1).

Procedure: C4.5 (Weka's J48) with a minimum node size of 50 and 10-fold cross-validation on
every candidate attribute of :mod:`papa_analysis.decisions.datasets`; an attribute is
excluded when the tree does not use it or when leaving it out changes the cross-validated
accuracy by less than 3 points (:func:`papa_analysis.decisions.elimination.eliminate_attributes`).
The result reports the final attributes, the tree, its cross-validated accuracy and every
elimination step, beside the paper's figures.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import pandas as pd

from papa_analysis.coverage import warn_left_out
from papa_analysis.decisions.datasets import (
    PASS_ATTRIBUTES,
    PICKUP_ATTRIBUTES,
    candidate_attributes,
    decision_table,
)
from papa_analysis.decisions.elimination import eliminate_attributes
from papa_analysis.errors import InputError
from papa_analysis.inputs import RandomState, require_instance
from papa_analysis.model.sequences import PASS, PICKUP, decision_kind
from papa_analysis.paper_results import finding, value


def paper_tree(decision: str) -> dict[str, Any]:
    """The paper's tree of ``decision`` (section 2.2.1): rows ``n``, cross-validated
    ``accuracy`` (a proportion) and the ``attributes`` its final tree used, from
    :mod:`papa_analysis.paper_results`.

    Examples
    --------
    >>> paper_tree("pass")["accuracy"]
    0.79
    """
    found = finding(f"{decision}_tree")
    return {
        "n": found["n"],
        "accuracy": value(found["accuracy_pct"]) / 100,
        "attributes": found["attributes"],
        "where": found["where"],
    }


#: Body-size attributes (per side), which need the participants' measurements.
BODY_SIZE = ("height", "arm_length")
#: Class labels of the pass tree.
PASS_LABELS: tuple[str, str] = ("no_pass", "pass")
#: The tree's class name of each choice of each decision (a pass's as in the Weka goldens).
CLASS_NAMES: dict[str, dict[object, str]] = {
    PICKUP.name: {choice: str(choice) for choice in PICKUP.choices},
    PASS.name: {True: PASS_LABELS[1], False: PASS_LABELS[0]},
}


@dataclass(frozen=True)
class DecisionTreeAnalysis:
    """Outcome of :func:`decision_tree_analysis`.

    Attributes
    ----------
    decision : {"pickup", "pass"}
        Which decision.
    n : int
        Rows analysed (decisions with a label).
    attributes : pandas.DataFrame
        The final attributes: ``attribute``, ``description``, ``used_by_tree`` (bool).
    tree_text : str
        The final tree in Weka's layout (empty when no attribute is kept).
    accuracy : float
        Cross-validated accuracy of the final tree (pooled over folds).
    steps : pandas.DataFrame
        Each elimination step, as
        :attr:`papa_analysis.decisions.elimination.EliminationResult.steps`: ``step``,
        ``attribute``, ``reason``, ``accuracy_with``, ``accuracy_without``, ``change``.
    tried : pandas.DataFrame
        Every removal tried, as
        :attr:`papa_analysis.decisions.elimination.EliminationResult.trials`.
    folds : pandas.DataFrame
        The final cross-validation's folds: ``fold``, ``n_train``, ``n_test``,
        ``n_correct``, ``accuracy`` (empty when no attribute is kept).
    summary : pandas.DataFrame
        ``quantity`` (``n``, ``accuracy``, ``attributes``), ``ours``, ``paper``.
    tree : C45Classifier or None
        The fitted final tree.
    """

    decision: str
    n: int
    attributes: pd.DataFrame
    tree_text: str
    accuracy: float
    steps: pd.DataFrame
    tried: pd.DataFrame
    folds: pd.DataFrame
    summary: pd.DataFrame
    tree: Any


def decision_tree_analysis(
    data: Any,
    decision: Literal["pickup", "pass"] = "pickup",
    *,
    min_num_obj: int = 50,
    n_folds: int = 10,
    random_state: RandomState = 1,
    threshold: float = 0.03,
    conditions: Sequence[str] | None = ("HHI",),
    attributes: Sequence[str] | None = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> DecisionTreeAnalysis:
    """Run the study's C4.5 analysis of one decision.

    Parameters
    ----------
    data : papa_analysis.io.Dataset or pandas.DataFrame
        A dataset, or a decision table from
        :func:`~papa_analysis.decisions.datasets.decision_table` for ``decision``.
    decision : {"pickup", "pass"}
        The pick-up decision (label: side that picked up) or the pass decision (label:
        ``pass`` / ``no_pass``).
    min_num_obj : int
        C4.5's minimum node size (J48 ``-M``; the study: 50).
    n_folds : int
        Cross-validation folds (the study: 10).
    random_state : int, numpy.random.Generator, SeedSequence or None, default 1
        Seed of the (Weka) fold assignment (Weka's default ``-s 1``).
    threshold : float
        Smallest change of CV accuracy that keeps an attribute (0.03 = 3 points).
    conditions : sequence of str, optional
        With a dataset: the conditions analysed (default HHI, the paper's data; None: all).
    attributes : sequence of str, optional
        Candidate attributes (default every candidate of the decision).
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over the removals tried in each
        round; ``progress`` shows a bar.

    Returns
    -------
    DecisionTreeAnalysis
        Final attributes, tree, accuracy, elimination steps and the paper's figures.

    Raises
    ------
    InputError
        For an unknown decision or attribute, a table without the needed columns, or no
        labelled decision.

    References
    ----------
    Quinlan, J. R. (1993). C4.5: Programs for Machine Learning. Morgan Kaufmann.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> result = decision_tree_analysis(ds, conditions=None, min_num_obj=2, n_folds=2)
    >>> result.n
    12
    """
    candidates = candidate_attributes(decision)
    table = (
        data
        if isinstance(data, pd.DataFrame)
        else decision_table(data, decision, conditions=conditions)
    )
    chosen = candidates if attributes is None else list(attributes)
    unknown = [a for a in chosen if a not in candidates]
    if unknown:
        raise InputError(
            f"attributes: {unknown} are not candidate attributes of the {decision} decision; "
            f"expected some of {candidates}"
        )
    missing = [c for c in chosen if c not in table.columns]
    if missing:
        raise InputError(f"data: the {decision} table lacks column(s) {missing}")
    chosen = _measured(table, decision, chosen)
    X, y = _rows(table, decision, chosen)
    result = eliminate_attributes(
        X,
        y,
        min_num_obj=min_num_obj,
        threshold=threshold,
        n_folds=n_folds,
        random_state=random_state,
        jobs=jobs,
        executor=executor,
        progress=progress,
    )
    described = {**PICKUP_ATTRIBUTES, **PASS_ATTRIBUTES}
    used = set() if result.tree is None else set(result.tree.used_features_)
    final = pd.DataFrame(
        {
            "attribute": result.features,
            "description": [described[a] for a in result.features],
            "used_by_tree": [a in used for a in result.features],
        }
    )
    folds = (
        result.cv.folds
        if result.cv is not None
        else pd.DataFrame(columns=["fold", "n_train", "n_test", "n_correct", "accuracy"])
    )
    paper = paper_tree(decision)
    summary = pd.DataFrame(
        {
            "quantity": ["n", "accuracy", "attributes"],
            "ours": [len(y), result.accuracy, ", ".join(result.features) or "(none)"],
            "paper": [paper["n"], paper["accuracy"], paper["attributes"]],
        }
    )
    return DecisionTreeAnalysis(
        decision=decision,
        n=len(y),
        attributes=final,
        tree_text="" if result.tree is None else result.tree.export_text(),
        accuracy=float(result.accuracy),
        steps=result.steps,
        tried=result.trials,
        folds=folds,
        summary=summary,
        tree=result.tree,
    )


def _measured(table: pd.DataFrame, decision: str, chosen: list[str]) -> list[str]:
    """``chosen`` without the body-size attributes no participant was measured for (a
    lab without height or arm length), saying which were left out."""
    unmeasured = [
        a
        for a in chosen
        if a.rsplit("_", 1)[0] in BODY_SIZE and table[a].isna().all() and len(table)
    ]
    columns = sorted({f"participants.{a.rsplit('_', 1)[0]}_m" for a in unmeasured})
    warn_left_out(
        f"{decision} tree",
        "attribute",
        unmeasured,
        f"no participant has {' or '.join(columns)}",
        stacklevel=4,
    )
    return [a for a in chosen if a not in unmeasured]


def _rows(table: pd.DataFrame, decision: str, chosen: list[str]) -> tuple[pd.DataFrame, np.ndarray]:
    """The labelled rows: attributes and class labels."""
    kind = decision_kind(decision)
    if kind.label not in table.columns:
        raise InputError(f"data: the {decision} table lacks its label column {kind.label!r}")
    keep = table[kind.label].notna().to_numpy()
    if not keep.any():
        raise InputError(f"data: no {decision} decision has a label")
    if "session_id" in table.columns:
        labelled = pd.Series(keep).groupby(table["session_id"].astype(str).to_numpy()).any()
        warn_left_out(
            f"{decision} tree",
            "session",
            labelled.index[~labelled.to_numpy()],
            f"no {decision} decision was made",
            stacklevel=4,
        )
    labels = table.loc[keep, kind.label]
    y = labels.astype(object).map(CLASS_NAMES[kind.name]).to_numpy(dtype=object)
    return table.loc[keep, chosen].reset_index(drop=True), y


def format_analysis(result: DecisionTreeAnalysis) -> str:
    """A plain-text report of an analysis: accuracy beside the paper's, attributes, tree.

    Parameters
    ----------
    result : DecisionTreeAnalysis
        From :func:`decision_tree_analysis`.

    Returns
    -------
    str
        Several lines of text.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> r = decision_tree_analysis(ds, conditions=None, min_num_obj=2, n_folds=2)
    >>> format_analysis(r).splitlines()[0]
    'pickup decision: 12 rows (paper 2998)'
    """
    require_instance(
        result, "format_analysis: result", DecisionTreeAnalysis, "a DecisionTreeAnalysis"
    )
    paper = paper_tree(result.decision)
    acc = "n/a" if math.isnan(result.accuracy) else f"{100 * result.accuracy:.1f} %"
    lines = [
        f"{result.decision} decision: {result.n} rows (paper {paper['n']})",
        f"cross-validated accuracy: {acc} (paper {100 * paper['accuracy']:.0f} %)",
        "attributes: " + (", ".join(result.attributes["attribute"]) or "(none)"),
        f"paper's attributes: {paper['attributes']}",
        "",
        result.tree_text or "(single leaf)",
    ]
    return "\n".join(lines)
