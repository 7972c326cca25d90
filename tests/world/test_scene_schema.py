"""The shipped JSON Schema of the scene format agrees with the reader, which is the truth.

Every example and benchmark scene validates; malformed scenes the reader rejects are rejected by
the schema too wherever a schema can say it (unknown keys, wrong types, missing fields, bad
enumerations, ranges); the keys the schema allows, and requires, per object are the ones the
reader does, found by probing the reader: one unknown key at a time (its error lists the keys it
accepts) and one key removed at a time (it says which are required). What only the reader can
check (names unique, shapes, support) is listed, so the docs stay honest about the schema's reach.
"""

from __future__ import annotations

import copy
import json
import re
from importlib import resources
from typing import Any, Callable

import pytest
from jsonschema import Draft202012Validator

from vilain_tamp.benchmark.dataset import TASKS, list_problems
from vilain_tamp.world.scene.examples import example_scene_path, list_example_scenes
from vilain_tamp.world.scene.io import to_dict
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import SceneError

SCHEMA = json.loads(resources.files("vilain_tamp").joinpath("data", "schemas", "scene.schema.json").read_text())
VALIDATOR = Draft202012Validator(SCHEMA)
PROBE = "zz_probe"

#: A scene that uses every key the format has, at every level (and parses).
FULL: dict[str, Any] = {
    "format": 1,
    "name": "full-scene.v1",
    "description": "every field of the format",
    "robots": [
        {"name": "a_bot", "model": "ur5e", "base": {"xyz": [0.0, -0.527, 0.75], "yaw": 1.570796},
         "home": [2.4419, -2.3025, 1.7942, -1.0625, -1.570796, -0.6997]},
        {"name": "b_bot", "base": {"xyz": [0.0, 0.525, 0.75], "yaw": -1.570796}},
    ],
    "fixtures": [
        {"name": "table", "kind": "table", "size": [1.2, 0.9, 0.77], "pose": {"xyz": [0.0, 0.0, 0.385], "yaw": 0.0},
         "rgba": [0.62, 0.62, 0.6, 1.0]},
        {"name": "crate", "kind": "box", "size": [0.12, 0.12, 0.1], "pose": {"xyz": [0.3, 0.3, 0.82]}},
    ],
    "locations": [
        {"name": "tray", "kind": "tray", "centre": [0.14, 0.0], "size": [0.28, 0.4, 0.03], "rgba": [0.1, 0.3, 0.6],
         "on": "table"},
        {"name": "crate_top", "kind": "region", "centre": [0.3, 0.3], "size": [0.1, 0.1, 0.005], "on": "crate"},
    ],
    "items": [
        {"name": "apple", "kind": "food", "shape": "sphere", "size": [0.075, 0.075, 0.075], "rgba": [0.66, 0.04, 0.09, 1.0],
         "pose": {"xyz": [0.16, 0.06, 0.8175], "yaw": 0.0}, "on": "tray",
         "parts": [{"shape": "cylinder", "size": [0.006, 0.006, 0.022], "offset": [0.0, 0.0, 0.044],
                    "rgba": [0.36, 0.22, 0.1, 1.0]}]},
    ],
}

#: Each object of the format: where one sits in FULL, and its definition in the schema.
OBJECTS = {
    "scene": ((), ""),
    "robot": (("robots", 0), "robot"),
    "robot base pose": (("robots", 0, "base"), "pose"),
    "fixture": (("fixtures", 0), "fixture"),
    "fixture pose": (("fixtures", 0, "pose"), "pose"),
    "location": (("locations", 0), "location"),
    "item": (("items", 0), "item"),
    "item pose": (("items", 0, "pose"), "pose"),
    "part": (("items", 0, "parts", 0), "part"),
}


def _schema_errors(data: Any) -> list[str]:
    return [f"{error.json_path}: {error.message}" for error in VALIDATOR.iter_errors(data)]


def _json_path(steps: tuple) -> str:
    """The reader's spelling of a path: items[0].pose.xyz."""
    out = ""
    for step in steps:
        out += f"[{step}]" if isinstance(step, int) else (f".{step}" if out else step)
    return out


def _at(data: Any, steps: tuple) -> Any:
    for step in steps:
        data = data[step]
    return data


def _definition(name: str) -> dict:
    return SCHEMA if not name else SCHEMA["$defs"][name]


def _reader_error(data: Any) -> SceneError:
    with pytest.raises(SceneError) as caught:
        parse(data, "probe")
    return caught.value


# ------------------------------------------------------------------------------ valid scenes
def test_the_schema_is_a_valid_2020_12_schema() -> None:
    Draft202012Validator.check_schema(SCHEMA)
    assert SCHEMA["$schema"] == "https://json-schema.org/draft/2020-12/schema"


@pytest.mark.parametrize("name", list_example_scenes())
def test_every_example_scene_validates(name: str) -> None:
    data = json.loads(example_scene_path(name).read_text(encoding="utf-8"))
    assert _schema_errors(data) == []
    assert _schema_errors(to_dict(parse(data))) == []  # and what `save` writes of it


def test_every_benchmark_scene_validates() -> None:
    problems = list_problems()
    assert {p.task for p in problems} == set(TASKS)
    failing = {p.id: _schema_errors(json.loads(p.scene_path.read_text(encoding="utf-8"))) for p in problems}
    assert not {key: errors for key, errors in failing.items() if errors}


def test_the_full_scene_parses_and_uses_every_key_the_schema_allows() -> None:
    parse(copy.deepcopy(FULL))
    assert _schema_errors(FULL) == []
    for label, (steps, definition) in OBJECTS.items():
        unused = set(_definition(definition)["properties"]) - set(_at(FULL, steps))
        assert not unused, f"FULL does not use the {label} keys {sorted(unused)}"


# ------------------------------------------------------------------------------ the same keys
@pytest.mark.parametrize("label", list(OBJECTS))
def test_schema_and_reader_allow_and_require_the_same_keys(label: str) -> None:
    steps, definition = OBJECTS[label]
    schema_object = _definition(definition)
    assert schema_object["additionalProperties"] is False

    probed = copy.deepcopy(FULL)
    _at(probed, steps)[PROBE] = 1
    error = _reader_error(probed)
    assert error.path == _json_path(steps + (PROBE,)), str(error)
    listed = re.search(r"expected one of ([a-z_, ]+)\)", str(error))
    assert listed, f"the reader's message no longer lists the keys it accepts: {error}"
    assert set(schema_object["properties"]) == set(listed.group(1).split(", ")), label
    assert _schema_errors(probed), f"the schema accepts an unknown {label} key"

    required_by_reader = set()
    for key in list(_at(FULL, steps)):
        cut = copy.deepcopy(FULL)
        del _at(cut, steps)[key]
        try:
            parse(cut, "probe")
        except SceneError as error:
            if error.path == _json_path(steps + (key,)) and "missing required field" in str(error):
                required_by_reader.add(key)
        if key in required_by_reader:
            assert _schema_errors(cut), f"the schema accepts a {label} without {key}"
    assert set(schema_object.get("required", [])) == required_by_reader, label


# ------------------------------------------------------------------------------ malformed scenes
def _base() -> dict:
    return copy.deepcopy(FULL)


def _set(steps: tuple, value: Any) -> Callable[[dict], None]:
    def change(data: dict) -> None:
        _at(data, steps[:-1])[steps[-1]] = value
    return change


def _drop(steps: tuple) -> Callable[[dict], None]:
    def change(data: dict) -> None:
        del _at(data, steps[:-1])[steps[-1]]
    return change


#: (what is wrong, the change, the path the reader names)
MALFORMED: list[tuple[str, Callable[[dict], None], str]] = [
    # unknown keys
    ("unknown top-level key", _set(("colour",), "red"), "colour"),
    ("unknown robot key", _set(("robots", 1, "payload"), 5), "robots[1].payload"),
    ("unknown fixture key", _set(("fixtures", 1, "mass"), 3), "fixtures[1].mass"),
    ("unknown location key", _set(("locations", 1, "yaw"), 0.5), "locations[1].yaw"),
    ("unknown item key", _set(("items", 0, "mass"), 0.1), "items[0].mass"),
    ("unknown part key", _set(("items", 0, "parts", 0, "yaw"), 0), "items[0].parts[0].yaw"),
    ("unknown pose key", _set(("items", 0, "pose", "roll"), 0), "items[0].pose.roll"),
    # wrong types
    ("name a list", _set(("name",), ["x"]), "name"),
    ("name a number", _set(("name",), 7), "name"),
    ("description a number", _set(("description",), 7), "description"),
    ("robots an object", _set(("robots",), {"name": "a_bot"}), "robots"),
    ("items not a list", _set(("items",), "apple"), "items"),
    ("parts not a list", _set(("items", 0, "parts"), {}), "items[0].parts"),
    ("size a string", _set(("items", 0, "size"), "big"), "items[0].size"),
    ("size of two numbers", _set(("locations", 0, "size"), [0.28, 0.4]), "locations[0].size"),
    ("size with a boolean", _set(("items", 0, "size"), [0.075, True, 0.075]), "items[0].size"),
    ("rgba of two numbers", _set(("items", 0, "rgba"), [1, 0]), "items[0].rgba"),
    ("rgba of five numbers", _set(("fixtures", 0, "rgba"), [1, 0, 0, 1, 1]), "fixtures[0].rgba"),
    ("yaw a string", _set(("robots", 0, "base", "yaw"), "0"), "robots[0].base.yaw"),
    ("xyz with a string", _set(("items", 0, "pose", "xyz"), [0.16, "a", 0.8]), "items[0].pose.xyz"),
    ("centre of one number", _set(("locations", 0, "centre"), [0.14]), "locations[0].centre"),
    ("home of five angles", _set(("robots", 0, "home"), [0, 0, 0, 0, 0]), "robots[0].home"),
    ("kind a boolean", _set(("items", 0, "kind"), True), "items[0].kind"),
    ("on a number", _set(("items", 0, "on"), 3), "items[0].on"),
    ("pose a list", _set(("fixtures", 1, "pose"), [0.3, 0.25, 0.82]), "fixtures[1].pose"),
    # missing required fields
    ("no scene name", _drop(("name",)), "name"),
    ("robot without base", _drop(("robots", 1, "base")), "robots[1].base"),
    ("fixture without pose", _drop(("fixtures", 1, "pose")), "fixtures[1].pose"),
    ("location without size", _drop(("locations", 1, "size")), "locations[1].size"),
    ("item without on", _drop(("items", 0, "on")), "items[0].on"),
    ("part without offset", _drop(("items", 0, "parts", 0, "offset")), "items[0].parts[0].offset"),
    ("pose without xyz", _drop(("items", 0, "pose", "xyz")), "items[0].pose.xyz"),
    # bad enumerations
    ("format 2", _set(("format",), 2), "format"),
    ("format true", _set(("format",), True), "format"),
    ("robot model ur10e", _set(("robots", 0, "model"), "ur10e"), "robots[0].model"),
    ("fixture kind wall", _set(("fixtures", 1, "kind"), "wall"), "fixtures[1].kind"),
    ("location kind shelf", _set(("locations", 1, "kind"), "shelf"), "locations[1].kind"),
    ("item kind drink", _set(("items", 0, "kind"), "drink"), "items[0].kind"),
    ("item shape cone", _set(("items", 0, "shape"), "cone"), "items[0].shape"),
    ("part shape mesh", _set(("items", 0, "parts", 0, "shape"), "mesh"), "items[0].parts[0].shape"),
    # names and ranges
    ("scene name with a space", _set(("name",), "my scene"), "name"),
    ("upper-case item name", _set(("items", 0, "name"), "Apple"), "items[0].name"),
    ("name of 49 characters", _set(("items", 0, "name"), "a" * 49), "items[0].name"),
    ("reserved name floor", _set(("locations", 1, "name"), "floor"), "locations[1].name"),
    ("reserved suffix _wall", _set(("locations", 1, "name"), "crate_wall"), "locations[1].name"),
    ("reserved suffix _slices", _set(("items", 0, "name"), "apple_slices"), "items[0].name"),
    ("description too long", _set(("description",), "x" * 2001), "description"),
    ("no robots", _set(("robots",), []), "robots"),
    ("five robots", lambda d: d["robots"].extend(
        {"name": f"arm{k}", "base": {"xyz": [0.5, 0.4 * k - 0.4, 0.75]}} for k in range(3)), "robots"),
    ("nine parts", lambda d: d["items"][0]["parts"].extend(
        copy.deepcopy(d["items"][0]["parts"]) * 8), "items[0].parts"),
    ("negative size", _set(("fixtures", 1, "size"), [0.12, -0.12, 0.1]), "fixtures[1].size"),
    ("zero size", _set(("items", 0, "parts", 0, "size"), [0.006, 0.006, 0]), "items[0].parts[0].size"),
    ("size over 5 m", _set(("fixtures", 0, "size"), [6.0, 0.9, 0.77]), "fixtures[0].size"),
    ("rgba over 1", _set(("locations", 0, "rgba"), [1.5, 0.3, 0.6]), "locations[0].rgba"),
    ("yaw over 4 pi", _set(("items", 0, "pose", "yaw"), 13.0), "items[0].pose.yaw"),
    ("xyz over 10 m", _set(("robots", 1, "base", "xyz"), [0.0, 11.0, 0.75]), "robots[1].base.xyz"),
    ("centre over 10 m", _set(("locations", 1, "centre"), [0.3, -10.5]), "locations[1].centre"),
    ("offset over 1 m", _set(("items", 0, "parts", 0, "offset"), [0.0, 0.0, 1.5]), "items[0].parts[0].offset"),
    ("joint angle over 2 pi", _set(("robots", 0, "home"), [7.0, 0, 0, 0, 0, 0]), "robots[0].home"),
    ("elbow angle over pi", _set(("robots", 0, "home"), [0, 0, 3.3, 0, 0, 0]), "robots[0].home[2]"),
    ("tray no taller than its floor", _set(("locations", 0, "size"), [0.28, 0.4, 0.012]), "locations[0].size[2]"),
]


@pytest.mark.parametrize("what, change, path", MALFORMED, ids=[case[0] for case in MALFORMED])
def test_malformed_scenes_are_rejected_by_reader_and_schema(what: str, change: Callable[[dict], None],
                                                            path: str) -> None:
    data = _base()
    change(data)
    error = _reader_error(data)
    assert error.path == path, f"{what}: the reader names {error.path!r}: {error}"
    assert _schema_errors(data), f"{what}: the schema accepts what the reader rejects ({error})"


#: What the reader rejects and no JSON Schema can express (fields related to each other).
READER_ONLY: list[tuple[str, Callable[[dict], None]]] = [
    ("duplicate names", _set(("locations", 1, "name"), "tray")),
    ("robot names clashing as link prefixes", _set(("robots", 1, "name"), "a_bot_two")),
    ("sphere with unequal extents", _set(("items", 0, "size"), [0.075, 0.07, 0.075])),
    ("cylinder without two equal extents", _set(("items", 0, "parts", 0, "size"), [0.006, 0.007, 0.022])),
    ("plate that is not round", lambda d: d["locations"].append(
        {"name": "plate", "kind": "plate", "centre": [0.42, -0.22], "size": [0.2, 0.25, 0.015]})),
    ("location on a missing fixture", _set(("locations", 1, "on"), "shelf")),
    ("location centre off its fixture", _set(("locations", 1, "centre"), [0.0, 0.0])),
    ("item on a missing location", _set(("items", 0, "on"), "plate")),
    ("food floating above its support", _set(("items", 0, "pose", "xyz"), [0.16, 0.06, 0.9])),
    ("food outside its support", _set(("items", 0, "pose", "xyz"), [0.4, 0.06, 0.8175])),
    ("overlapping locations", lambda d: d["locations"].append(
        {"name": "board", "kind": "board", "centre": [0.2, 0.0], "size": [0.2, 0.3, 0.02]})),
    ("overlapping items", lambda d: d["items"].append(
        dict(copy.deepcopy(d["items"][0]), name="apple2", parts=[]))),
]


@pytest.mark.parametrize("what, change", READER_ONLY, ids=[case[0] for case in READER_ONLY])
def test_rules_only_the_reader_checks(what: str, change: Callable[[dict], None]) -> None:
    data = _base()
    change(data)
    _reader_error(data)
    assert _schema_errors(data) == [], f"{what}: the schema now checks this; move it to MALFORMED and the docs"


def test_a_name_with_a_trailing_newline_is_rejected_by_both() -> None:
    data = _base()
    data["items"][0]["name"] = "apple\n"
    assert _schema_errors(data)
    _reader_error(data)
