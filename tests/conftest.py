"""Shared fixtures."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")
os.environ.setdefault(
    "NUMBA_CACHE_DIR", str(Path(__file__).resolve().parent.parent / ".cache" / "numba")
)

DATA = Path(__file__).parent / "data"
EXAMPLE = DATA / "example-dataset"


@pytest.fixture
def example_copy(tmp_path: Path) -> Path:
    """A writable copy of the committed CSV example dataset."""
    dest = tmp_path / "example-dataset"
    shutil.copytree(EXAMPLE, dest)
    return dest
