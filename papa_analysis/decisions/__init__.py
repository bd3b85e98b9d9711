"""Decision analyses: a Weka-faithful C4.5 tree, Weka-style cross-validation, the study's
attribute elimination, decision tables built from trials, and the decision model's
trial-by-trial prediction."""

from typing import TYPE_CHECKING

from papa_analysis.lazy import lazy_exports

# The exports; each module is imported when one of its names is first used (papa_analysis.lazy)
if TYPE_CHECKING:
    from papa_analysis.decisions.analysis import (
        DecisionTreeAnalysis,
        decision_tree_analysis,
        format_analysis,
    )
    from papa_analysis.decisions.c45 import C45Classifier
    from papa_analysis.decisions.crossval import CVResult, cross_validate_weka
    from papa_analysis.decisions.datasets import (
        candidate_attributes,
        decision_table,
        decision_tables,
        pass_decisions,
        pickup_decisions,
    )
    from papa_analysis.decisions.elimination import EliminationResult, eliminate_attributes
    from papa_analysis.decisions.model_prediction import (
        ModelPrediction,
        accuracy_summary,
        model_prediction,
        pair_accuracy,
        predict_passes,
        predict_pickups,
    )
    from papa_analysis.decisions.plot import plot_tree, tree_figure

__getattr__, __dir__, __all__ = lazy_exports(__name__, __file__)
