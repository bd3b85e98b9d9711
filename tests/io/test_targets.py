"""A task with three targets of its own names: described, validated, analysed and drawn."""

from __future__ import annotations

import math
import re
from dataclasses import replace
from pathlib import Path

import pytest

from papa_analysis.decisions import decision_table
from papa_analysis.errors import InputError
from papa_analysis.events import movement_segments
from papa_analysis.geometry import TaskGeometry
from papa_analysis.heatmaps import plot_heatmap, trajectory_histogram
from papa_analysis.importers.mapping import read_mapping
from papa_analysis.io import load_dataset, save_dataset, validate_dataset, validate_tables
from papa_analysis.report import build_report
from papa_analysis.report.study import STAGES
from tests.conftest import EXAMPLE

ROOT = Path(__file__).resolve().parents[2]
#: The example's three colours become three cubes at the same places.
CUBES = {"M": "cube_near_B", "G": "cube-mid", "R": "cube.3"}


@pytest.fixture(scope="module")
def three_cubes():
    ds = load_dataset(EXAMPLE)
    paper = ds.geometry
    geometry = replace(paper, targets={new: paper.target(old) for old, new in CUBES.items()})
    trials = ds.trials.assign(color=ds.trials["color"].map(CUBES))
    return replace(ds.with_tables(trials=trials), meta=replace(ds.meta, geometry=geometry))


def test_a_three_target_task_validates_and_its_decisions_use_its_targets(three_cubes, tmp_path):
    assert validate_tables(three_cubes) == []
    folder = save_dataset(three_cubes, tmp_path / "cubes")
    assert validate_dataset(folder) == []
    assert list(load_dataset(folder).geometry.targets) == list(CUBES.values())
    table = decision_table(three_cubes, "pickup")
    for color, x, y in table[["color", "target_x", "target_y"]].itertuples(index=False):
        assert (x, y) == three_cubes.geometry.target(color)
    assert set(table["color"]) == set(CUBES.values())


def test_a_trial_naming_a_target_the_geometry_lacks_is_an_error(three_cubes):
    trials = three_cubes.trials.assign(color=["M", *three_cubes.trials["color"][1:]])
    found = validate_tables(three_cubes.with_tables(trials=trials))
    assert [(p.table, p.column, p.rows, p.message) for p in found] == [
        (
            "trials",
            "color",
            (1,),
            "not one of the dataset's targets ['cube_near_B', 'cube-mid', 'cube.3'] "
            "(datapackage.json papa.geometry.targets; a mapping's [geometry] targets)",
        )
    ]


def test_target_names_and_places_are_checked():
    with pytest.raises(InputError, match=re.escape("target names must be letters, digits")):
        TaskGeometry(targets={"cube 1": (1.0, 0.2)})
    with pytest.raises(InputError, match="targets must name at least one target"):
        TaskGeometry(targets={})
    with pytest.raises(InputError, match=re.escape("[geometry]: TaskGeometry: target 'a' must")):
        TaskGeometry.from_dict({"targets": {"a": [1.0, math.inf]}}, where="map.toml: [geometry]")
    with pytest.raises(InputError, match=re.escape("unknown target 'M'; this geometry's targets")):
        TaskGeometry(targets={"a": (1.0, 0.2)}).target("M")


def test_figures_draw_the_datasets_own_three_targets(three_cubes, tmp_path):
    moves = movement_segments(three_cubes.frames, blocks=three_cubes.blocks)
    assert len(moves) > 0
    hist = trajectory_histogram(three_cubes.frames, geometry=three_cubes.geometry)
    drawn = plot_heatmap(hist, geometry=three_cubes.geometry)
    assert sorted(drawn.targets) == sorted(CUBES.values())
    stages = [s for s in STAGES if s.key == "task"]
    build_report(three_cubes, tmp_path / "report", stages, progress=False)
    places = (tmp_path / "report" / "tables" / "task_layout_places.csv").read_text()
    assert [f"target {c}" in places for c in CUBES.values()] == [True] * 3
    assert "target Y" not in places
    assert "the 3 target(s)" in (tmp_path / "report" / "report.md").read_text()


def test_a_mapping_describes_a_three_cube_task(tmp_path):
    text = (ROOT / "examples" / "mappings" / "unity.toml").read_text()
    text += (
        "\n[geometry]\ntargets = { cube1 = [1.5, 0.2], cube2 = [1.5, 0.45], cube3 = [1.5, 0.7] }\n"
    )
    path = tmp_path / "map.toml"
    path.write_text(text.replace("../../tests/", str(ROOT / "tests") + "/"))
    assert list(read_mapping(path).geometry.targets) == ["cube1", "cube2", "cube3"]
