"""Decision analyses: a Weka-faithful C4.5 tree, Weka-style cross-validation, and the
study's attribute elimination."""

from papa_analysis.decisions.c45 import C45Classifier
from papa_analysis.decisions.crossval import CVResult, cross_validate_weka
from papa_analysis.decisions.elimination import EliminationResult, eliminate_attributes

__all__ = [
    "C45Classifier",
    "CVResult",
    "EliminationResult",
    "cross_validate_weka",
    "eliminate_attributes",
]
