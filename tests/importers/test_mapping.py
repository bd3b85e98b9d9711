"""Mapping files: parsing and every mapping error (papa_analysis.importers.mapping)."""

from __future__ import annotations

import copy
import tomllib
from pathlib import Path

import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.importers.mapping import Transform, parse_mapping, read_mapping

ROOT = Path(__file__).resolve().parents[2]
UNITY = ROOT / "examples" / "mappings" / "unity.toml"
BASE = tomllib.loads(UNITY.read_text())


def _parse(change):
    data = copy.deepcopy(BASE)
    change(data)
    return parse_mapping(data, Path("lab.toml"))


def test_the_example_mapping():
    m = read_mapping(UNITY)
    assert m.name == "unity-lab" and m.time_column == "Time" and m.time_unit == "s"
    assert [p.name for p in m.points] == ["hand_A", "hand_B", "disc"]
    assert m.ids["session"].pattern.search("pickplace_S07_2019.csv").group(1) == "S07"
    assert m.ids["trial"].offset == 1 and m.ids["condition"].value == "HHI"
    assert m.transform.axes == ((0, 1.0), (2, 1.0), (1, 1.0))
    assert m.holder.values == {"PlayerA": "A", "PlayerB": "B", "None": None, "": None}
    assert m.participants.path == UNITY.parent / "../../tests/importers/data/unity/participants.csv"
    assert m.participants.length_unit == "cm" and m.nominal_rate_hz == 70.0
    assert "Event" in m.columns() and m.numeric_columns()[0] == "Time"


def test_transform_round_trip_and_units():
    t = Transform(axes=((2, -1.0), (0, 1.0), (1, 1.0)), origin=(10.0, 20.0, 30.0), units="mm")
    logged = np.array([[110.0, 25.0, 20.0], [10.0, 20.0, 30.0]])
    table = t.apply(logged)
    # hand-computed: table x = -(z - 30) mm, y = (x - 10) mm, z = (y - 20) mm
    np.testing.assert_allclose(table, [[0.01, 0.1, 0.005], [0.0, 0.0, 0.0]])
    np.testing.assert_allclose(t.invert(table), logged)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        (lambda d: d.update(extra={}), r"unknown key 'extra' in the top level"),
        (
            lambda d: d.update(point={}),
            r"unknown key 'point' in the top level \(closest: 'points'\)",
        ),
        (lambda d: d.pop("time"), r"\[time\] needs column \(the time stamp column\) or rate_hz"),
        (lambda d: d["time"].pop("column"), r"\[time\] needs column .* or rate_hz"),
        (
            lambda d: d["time"].update(colum="T"),
            r"unknown key 'colum' in \[time\] \(closest: 'column'\)",
        ),
        (lambda d: d["time"].update(unit="sec"), r"\[time\] unit must be one of \['ms', 's'\]"),
        (lambda d: d["dataset"].pop("name"), r"\[dataset\] name is missing"),
        (lambda d: d["dataset"].update(nominal_rate_hz=-5), "nominal_rate_hz must be a positive"),
        (lambda d: d["dataset"].update(practice_blocks=[0]), "practice_blocks must be a list"),
        (lambda d: d["file"].update(delimiter=";;"), "delimiter must be one character"),
        (lambda d: d["ids"].pop("trial"), r"\[ids\] lacks \['trial'\]"),
        (
            lambda d: d["ids"].update(session={"filename": "([a-z]+"}),
            r"\[ids\] session filename '\(\[a-z\]\+' is not a valid regular expression",
        ),
        (
            lambda d: d["ids"].update(session={"filename": "pickplace_"}),
            "must have exactly one group .* it has 0",
        ),
        (
            lambda d: d["ids"].update(session={"filename": "(a)(b)"}),
            "must have exactly one group .* it has 2",
        ),
        (
            lambda d: d["ids"].update(block={"column": "Block", "value": 1}),
            r"\[ids\] block needs exactly one of column, filename, value",
        ),
        (
            lambda d: d["ids"].update(block={"value": "one"}),
            r"\[ids\] block value must be an integer",
        ),
        (lambda d: d["ids"].update(block="Block"), r"\[ids\] block must be a table"),
        (lambda d: d["ids"].update(actor_A={"column": "A", "offset": 1}), "unknown key 'offset'"),
        (
            lambda d: d["points"].update(hand_C={"x": "a", "y": "b"}),
            r"'hand_C' is not a tracked point name.*closest",
        ),
        (lambda d: d["points"]["disc"].pop("x"), r"\[points.disc\] x is missing"),
        (lambda d: d["transform"].update(units="inch"), r"\[transform\] units must be one of"),
        (lambda d: d["transform"].update(units="cms"), r"closest: 'cm'"),
        (lambda d: d["transform"].update(y="up"), r"\[transform\] y must name the logged axis"),
        (lambda d: d["transform"].update(y="+x"), "use each logged axis once"),
        (lambda d: d["transform"].update(origin=[0, 1]), "origin must be three numbers"),
        (lambda d: d["transform"].update(scale=0), "scale must be a positive number"),
        (lambda d: d["holder"].pop("B"), r"\[holder\] B is missing"),
        (
            lambda d: d["holder"].update(B="PlayerA"),
            "value 'PlayerA' is given for more than one side",
        ),
        (
            lambda d: d["trials"].update(colour={"column": "C"}),
            r"'colour' is not a trials column.*closest: 'color'",
        ),
        (
            lambda d: d["trials"].update(disc_x={"column": "X"}),
            "positions are read from the disc's track",
        ),
        (lambda d: d["trials"]["outcome"].update(when="Place"), "'outcome' is not a time"),
        (lambda d: d["trials"]["color"].update(value="G"), "needs exactly one of column and value"),
        (lambda d: d["trials"]["color"].update(map="M"), "map must be a table"),
        (
            lambda d: d["participants"].pop("file"),
            r"\[participants\] columns name a file's columns: give the file too",
        ),
        (
            lambda d: d["participants"]["columns"].update(height="H"),
            r"unknown key 'height'.*closest: 'height_m'",
        ),
        (lambda d: d["participants"].update(length_unit="ft"), "length_unit must be one of"),
        (lambda d: d.update(geometry={"table_length": 2}), r"lab.toml: \[geometry\]: unknown keys"),
        (lambda d: d["file"].update(format="trc"), r"\[file\] format must be one of \['csv'"),
        (
            lambda d: d["file"].update(join="index"),
            r"\[file\] join must be one of \['row', 'time'\]",
        ),
        (lambda d: d["file"].update(decimal=";"), r'\[file\] decimal must be "." or ","'),
        (
            lambda d: d["file"].update(decimal=","),
            r'decimal and delimiter are both \',\': .*set \[file\] delimiter = ";"',
        ),
        (lambda d: d["time"].update(rate_hz=0), r"\[time\] rate_hz must be a positive number"),
        (lambda d: d["time"].update(restarts="block"), r'\[time\] restarts must be "trial"'),
        (
            lambda d: d["time"].update(duplicates="first"),
            r"\[time\] duplicates must be one of \['error', 'keep-first', 'keep-last'\]",
        ),
        (
            lambda d: d["transform"].update(logger_handedness="up"),
            r'logger_handedness must be "left" \(Unity\) or "right"',
        ),
        (
            lambda d: d["points"]["disc"].update(marker="Disc"),
            r"\[points.disc\] marker names a marker or rigid body of a motion-capture export",
        ),
        (
            lambda d: d["points"]["disc"].update(occluded="Lost"),
            r"\[points.disc\] occluded must be a table \{ column = ",
        ),
        (lambda d: d["points"]["disc"].update(file="(["), r"not a valid regular expression"),
    ],
)
def test_mapping_errors_name_the_file_and_key(change, match):
    with pytest.raises(InputError, match=match) as info:
        _parse(change)
    assert "lab.toml" in str(info.value)


def test_unreadable_mapping_files(tmp_path):
    with pytest.raises(InputError, match=r"mapping file .*nope.toml does not exist"):
        read_mapping(tmp_path / "nope.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text("[time\ncolumn = 'x'\n")
    with pytest.raises(InputError, match=r"bad.toml is not valid TOML"):
        read_mapping(bad)


def test_new_keys_of_a_mapping():
    m = read_mapping(ROOT / "examples" / "mappings" / "optical.toml")
    assert m.time_column is None and m.rate_hz == 120 and m.restarts and m.join == "row"
    assert [p.file.pattern for p in m.points] == ["_P1RHand", "_P2RHand", "_Disc"]
    assert m.points[0].occluded == ("Occluded", ("1",))
    assert m.primary_pattern() is m.points[0].file
    m = read_mapping(ROOT / "examples" / "mappings" / "vicon.toml")
    assert m.format == "vicon" and m.time_column == "Time"
    assert m.points[0].coordinates == ["Sub1:RFIN/X", "Sub1:RFIN/Y", "Sub1:RFIN/Z"]
    # Unity swaps y and z (mirrors); the optical mapping keeps the axes
    assert read_mapping(UNITY).transform.handedness == "left"
    assert read_mapping(ROOT / "examples" / "mappings" / "optical.toml").transform.handedness == (
        "right"
    )
    assert "actor_B" not in read_mapping(ROOT / "examples" / "mappings" / "reach.toml").ids
