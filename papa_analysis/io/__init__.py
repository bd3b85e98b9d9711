"""Datasets on disk: load, validate and save them (see ``data_schema/README.md``)."""

from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.load import iter_sessions, load_dataset, validate_dataset, validate_tables
from papa_analysis.io.problems import DatasetError, DatasetWarning, Problem
from papa_analysis.io.save import save_dataset

__all__ = [
    "Dataset",
    "DatasetError",
    "DatasetMeta",
    "DatasetWarning",
    "Problem",
    "iter_sessions",
    "load_dataset",
    "save_dataset",
    "validate_dataset",
    "validate_tables",
]
