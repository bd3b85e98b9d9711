"""Shared fixtures."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

DATA = Path(__file__).parent / "data"


def pytest_configure(config: pytest.Config) -> None:
    # Test workers run side by side like a local pool's workers; the processes they start
    # (notebook kernels, commands, clusters) inherit the share through the environment.
    workers = os.environ.get("PYTEST_XDIST_WORKER_COUNT")
    if workers:
        from papa_analysis.parallel import share_cores

        share_cores(int(workers))


EXAMPLE = DATA / "example-dataset"


@pytest.fixture
def example_copy(tmp_path: Path) -> Path:
    """A writable copy of the committed CSV example dataset, without integrity records.

    Tests edit its files by hand to provoke one problem each; without the recorded sizes and
    hashes (``papa_files``) the edit itself is not reported too.
    """
    dest = tmp_path / "example-dataset"
    shutil.copytree(EXAMPLE, dest)
    descriptor = dest / "datapackage.json"
    package = json.loads(descriptor.read_text())
    for resource in package["resources"]:
        for key in ("papa_files", "bytes", "hash"):
            resource.pop(key, None)
    descriptor.write_text(json.dumps(package, indent=2) + "\n")
    return dest


def hands_only_dataset(folder: Path):
    """The committed Unity logs imported without their disc, trial events or holder.

    A hands-only log as another lab's tabletop task would give: frames of the two hands
    and nothing else (``tests/importers/data/unity``, ``examples/mappings/unity.toml``).
    """
    import re

    from papa_analysis.importers import import_wide

    root = Path(__file__).resolve().parents[1]
    for f in (root / "tests/importers/data/unity").iterdir():
        shutil.copy(f, folder / f.name)
    text = (root / "examples/mappings/unity.toml").read_text()
    text = text.replace("../../tests/importers/data/unity/participants.csv", "participants.csv")
    for section in (
        r"\[points\.disc\]\n(?:[a-z] = .*\n)+",
        r"\[holder\]\n(?:.*\n)+?\n",
        r"\[trials\.[a-z_]+\]\n(?:.*\n)+?\n",
    ):
        text = re.sub(section, "", text)
    (folder / "map.toml").write_text(text)
    return import_wide(sorted(folder.glob("pickplace_*.csv")), folder / "map.toml")
