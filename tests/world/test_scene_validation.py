"""Scene validation is complete (issue 13, item 1): no scene file, however broken, gives a traceback
or reaches the planner. Numbers out of float range, sizes MuJoCo refuses, bases in each other or in
the table, things standing in things, a home pose in collision: each is a SceneError (exit code 2
from the command line, one line) naming the JSON path of the value at fault and what was expected.
"""

from __future__ import annotations

import copy
import json
import math
import subprocess
import sys
from importlib import resources
from pathlib import Path
from typing import Any, Callable

import pytest
from jsonschema import Draft202012Validator

from vilain_tamp.cli import main
from vilain_tamp.world.scene import SceneError, checks as scene_checks, load, parse
from vilain_tamp.world.scene.fields import MIN_EXTENT

SCENE = resources.files("vilain_tamp").joinpath("data", "benchmark", "slice_food", "03", "scene.json")
PROBLEM = resources.files("vilain_tamp").joinpath("data", "benchmark", "slice_food", "03", "problem.pddl")
SCHEMA = Draft202012Validator(json.loads(resources.files("vilain_tamp").joinpath("data", "schemas", "scene.schema.json").read_text()))
HUGE = "1" + "0" * 400  # an integer literal a float cannot hold (10**400)
MANY = "7" * 5000  # past Python's 4300-digit limit for int(): json.loads itself fails on it


def _scene() -> dict[str, Any]:
    """The benchmark's slice_food 03: eggplant on the tray (items[0]), knife in its holder (items[1])."""
    return json.loads(SCENE.read_text(encoding="utf-8"))


def _reject(data: Any) -> SceneError:
    with pytest.raises(SceneError) as caught:
        parse(data, "bad.json")
    assert "\n" not in str(caught.value)
    return caught.value


def _cli(argv: list[str], capsys: pytest.CaptureFixture[str]) -> str:
    """Run the command, expect exit code 2 and one line on stderr; that line."""
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "Traceback" not in err[0], err
    return err[0]


def _render(path: Path, capsys: pytest.CaptureFixture[str]) -> str:
    return _cli(["render", str(path), "--out", str(path.with_suffix(".png"))], capsys)


def _with_number(tmp_path: Path, old: str, new: str) -> Path:
    """The scene file with one literal replaced, so the number reaches the reader as written."""
    text = SCENE.read_text(encoding="utf-8")
    assert text.count(old) == 1
    path = tmp_path / "bad.json"
    path.write_text(text.replace(old, new), encoding="utf-8")
    return path


# ------------------------------------------------------------------ numbers beyond float range
def test_a_size_beyond_float_range_is_an_error_not_an_overflow(tmp_path, capsys):
    path = _with_number(tmp_path, '"size": [0.19, 0.06, 0.06]', f'"size": [{HUGE}, 0.06, 0.06]')
    line = _render(path, capsys)
    assert "items[0].size: expected 3 positive numbers" in line and "an integer of 401 digits" in line


def test_a_yaw_beyond_float_range_is_an_error_not_an_overflow(tmp_path, capsys):
    path = _with_number(tmp_path, '"xyz": [0.16, 0.0, 0.8105], "yaw": 1.570796', f'"xyz": [0.16, 0.0, 0.8105], "yaw": {HUGE}')
    assert "items[0].pose.yaw: expected a finite number" in _render(path, capsys)


def test_a_python_int_beyond_float_range_is_an_error_in_a_dict_too():
    data = _scene()
    data["robots"][0]["base"]["yaw"] = 10**5000  # too long even to print
    error = _reject(data)
    assert error.path == "robots[0].base.yaw" and "expected a finite number" in str(error)


def test_an_integer_of_thousands_of_digits_is_a_scene_error_with_its_path(tmp_path, capsys):
    path = _with_number(tmp_path, '"size": [0.19, 0.06, 0.06]', f'"size": [{MANY}, 0.06, 0.06]')
    with pytest.raises(SceneError) as caught:
        load(path)
    assert caught.value.path == "items[0].size" and "an integer of 5000 digits" in str(caught.value)
    assert "items[0].size: expected 3 positive numbers" in _render(path, capsys)


def test_an_integer_of_thousands_of_digits_gives_no_traceback_from_the_command(tmp_path):
    path = _with_number(tmp_path, '"size": [0.19, 0.06, 0.06]', f'"size": [{MANY}, 0.06, 0.06]')
    run = subprocess.run([sys.executable, "-m", "vilain_tamp", "render", str(path), "--out", str(tmp_path / "x.png")],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr and len(run.stderr.strip().splitlines()) == 1
    assert "items[0].size: expected 3 positive numbers" in run.stderr


# ------------------------------------------------------------------ sizes MuJoCo refuses
def test_a_tiny_positive_size_is_refused_before_mujoco_refuses_it(tmp_path, capsys):
    data = _scene()
    data["items"][1]["parts"][0]["size"] = [1e-300, 0.0025, 0.032]
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    line = _render(path, capsys)
    assert f"items[1].parts[0].size: expected extents of at least {MIN_EXTENT} m" in line


@pytest.mark.parametrize("shape", ["box", "sphere", "ellipsoid", "cylinder", "capsule"])
def test_the_stated_minimum_size_compiles(shape):
    """An item of the minimum extent along every axis is accepted, and so MuJoCo compiled it (the
    reader builds the model for its last check); a hair less is refused."""
    data = _scene()
    data["items"].append({"name": "crumb", "kind": "food", "shape": shape, "size": [MIN_EXTENT] * 3,
                          "pose": {"xyz": [0.42, -0.22, 0.785 + MIN_EXTENT / 2]}, "on": "plate"})
    parse(data)
    data["items"][-1]["size"] = [MIN_EXTENT * 0.9] * 3
    assert _reject(data).path == "items[2].size"


#: (what, change, path the reader names, words of the message): sizes a part of the model needs
TOO_SMALL: list[tuple[str, Callable[[dict], None], str, str]] = [
    ("tray narrower than its walls", lambda d: d["locations"][0].update(size=[0.02, 0.4, 0.03]), "locations[0].size", "at least 0.025 m"),
    ("board narrower than its inset", lambda d: d["locations"][1].update(size=[0.2, 0.03, 0.02]), "locations[1].size", "at least 0.031 m"),
    ("holder no wider than its slot", lambda d: d["locations"][2].update(size=[0.006, 0.08, 0.06]), "locations[2].size", "at least 0.008 m"),
    ("holder lower than its slot's floor", lambda d: d["locations"][2].update(size=[0.1, 0.08, 0.01]), "locations[2].size[2]", "at least 0.013 m"),
    ("bowl narrower than its wall", lambda d: d["locations"][5].update(size=[0.016, 0.016, 0.06]), "locations[5].size", "at least 0.017 m"),
    ("table lower than its top", lambda d: d["fixtures"][0].update(size=[1.2, 0.9, 0.04], pose={"xyz": [0, 0, 0.02]}), "fixtures[0].size[2]", "at least 0.041 m"),
    ("base on the floor, no pedestal", lambda d: d["robots"][0]["base"].update(xyz=[0.0, -0.527, 0.0]), "robots[0].base.xyz[2]", "at least 0.001 m above the floor"),
]


@pytest.mark.parametrize("what, change, path, words", TOO_SMALL, ids=[case[0] for case in TOO_SMALL])
def test_sizes_every_part_of_the_model_needs_are_checked_by_reader_and_schema(what, change, path, words):
    data = _scene()
    change(data)
    error = _reject(data)
    assert error.path == path and words in str(error), str(error)
    assert list(SCHEMA.iter_errors(data)), f"{what}: the schema accepts what the reader rejects"


def test_the_model_constants_the_reader_mirrors_are_the_models():
    from vilain_tamp.world.model import build_model, locations as model_locations

    assert (scene_checks.HOLDER_SLOT, scene_checks.HOLDER_FLOOR) == (model_locations.HOLDER_SLOT, model_locations.HOLDER_FLOOR)
    scene = parse(_scene())
    mj = build_model(scene).mj
    table, board = (mj.body(name).id for name in ("table", "cutting_board"))
    top = [g for g in range(mj.ngeom) if mj.geom_bodyid[g] == table][0]
    assert math.isclose(2 * mj.geom_size[top][2], scene_checks.TABLE_TOP)
    face = [g for g in range(mj.ngeom) if mj.geom_bodyid[g] == board][1]  # the lighter top face
    assert math.isclose(mj.geom_size[face][0], scene.location("cutting_board").size[0] / 2 - scene_checks.BOARD_INSET)


# ------------------------------------------------------------------ robot bases
def test_identical_robot_bases_are_an_error(tmp_path, capsys):
    data = _scene()
    data["robots"][1]["base"] = copy.deepcopy(data["robots"][0]["base"])
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    line = _render(path, capsys)
    assert "robots[1].base.xyz: expected the base of robot 'b_bot' at least 0.15 m from robot 'a_bot'" in line
    assert "got 0.000 m" in line


def test_overlapping_robot_bases_are_an_error():
    data = _scene()
    data["robots"][1]["base"] = {"xyz": [0.1, -0.527, 0.75], "yaw": 1.570796}
    error = _reject(data)
    assert error.path == "robots[1].base.xyz" and "at least 0.15 m" in str(error) and "got 0.100 m" in str(error)


def test_a_robot_base_inside_the_table_is_an_error():
    data = _scene()
    data["robots"][1]["base"]["xyz"] = [0.0, 0.3, 0.75]
    error = _reject(data)
    assert error.path == "robots[1].base.xyz"
    assert "expected the base of robot 'b_bot'" in str(error) and "clear of fixture 'table', or on its top" in str(error)


def test_a_robot_base_below_the_floor_is_an_error():
    data = _scene()
    data["robots"][0]["base"]["xyz"] = [0.0, -0.527, -0.2]
    error = _reject(data)
    assert error.path == "robots[0].base.xyz[2]" and "above the floor" in str(error)


def test_a_robot_base_may_stand_on_a_stand():
    data = _scene()
    data["fixtures"].append({"name": "stand", "kind": "box", "size": [0.16, 0.16, 0.75], "pose": {"xyz": [0.0, 0.53, 0.375]}})
    data["robots"][1]["base"]["xyz"] = [0.0, 0.53, 0.75]
    assert parse(data).robot("b_bot").base.xyz == (0.0, 0.53, 0.75)
    data["robots"][1]["base"]["xyz"] = [0.0, 0.53, 0.6]  # sunk into its stand
    assert "clear of fixture 'stand', or on its top (z = 0.750" in str(_reject(data))


# ------------------------------------------------------------------ things standing in things
def test_a_fixture_engulfing_an_item_is_an_error():
    data = _scene()
    data["fixtures"].append({"name": "crate", "kind": "box", "size": [0.12, 0.12, 0.12], "pose": {"xyz": [-0.4, -0.25, 0.83]}})
    data["items"].append({"name": "apple", "kind": "food", "shape": "sphere", "size": [0.075, 0.075, 0.075],
                          "pose": {"xyz": [-0.4, -0.25, 0.8075]}, "on": "table"})
    error = _reject(data)
    assert error.path == "items[2]"
    assert "item 'apple' overlaps fixture 'crate'" in str(error) and "expected it clear of everything but its support 'table'" in str(error)


def test_a_knife_inside_a_bowl_it_is_not_on_is_an_error():
    data = _scene()
    knife = data["items"][1]
    knife.update(on="table", parts=[], pose={"xyz": [0.44, 0.0, 0.8]})  # in the bowl, standing on the table
    error = _reject(data)
    assert error.path == "items[1]" and "item 'knife' overlaps location 'bowl'" in str(error)
    assert "expected it clear of everything but its support 'table'" in str(error)


def test_two_overlapping_tables_are_an_error():
    data = _scene()
    data["fixtures"].append({"name": "table2", "kind": "table", "size": [1.2, 0.9, 0.77], "pose": {"xyz": [0.5, 0.0, 0.385]}})
    error = _reject(data)
    assert error.path == "fixtures[1]" and "fixture 'table2' overlaps fixture 'table'" in str(error)
    assert "expected fixtures apart" in str(error)


def test_locations_of_two_tables_may_not_overlap():
    data = _scene()
    data["fixtures"].append({"name": "table2", "kind": "table", "size": [0.6, 0.9, 0.77], "pose": {"xyz": [0.9, 0.0, 0.385]}})
    data["locations"].append({"name": "side", "kind": "region", "centre": [0.61, -0.22], "size": [0.3, 0.3, 0.02], "on": "table2"})
    error = _reject(data)
    assert error.path == "locations[6]" and "location 'side' overlaps location 'plate'" in str(error)


def test_a_fixture_below_the_floor_is_an_error():
    data = _scene()
    data["fixtures"].append({"name": "crate", "kind": "box", "size": [0.12, 0.12, 0.12], "pose": {"xyz": [1.0, 0.0, 0.03]}})
    error = _reject(data)
    assert error.path == "fixtures[1].pose.xyz[2]" and "at or above the floor" in str(error)


def test_an_item_in_its_trays_wall_is_an_error():
    """Only the compiled model sees the wall: the prisms let an item touch the tray it stands on."""
    data = _scene()
    data["items"][0].update(pose={"xyz": [0.14, 0.12, 0.8105], "yaw": 1.570796})  # its end in the tray's +y wall
    error = _reject(data)
    assert error.path == "items[0]" and "expected item 'eggplant' to touch only its support 'tray'" in str(error)
    assert "tray_wall" in str(error)


# ------------------------------------------------------------------ home poses
def test_a_home_pose_in_collision_is_exit_2_before_planning(tmp_path, capsys):
    data = _scene()
    data["robots"][0]["home"] = [math.pi, 0.6, 0.0, 0.0, 0.0, 0.0]  # the upper arm down through the table
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(data))
    line = _cli(["tamp", str(PROBLEM), "--scene", str(path)], capsys)
    assert "robots[0].home: expected a collision-free home pose for robot 'a_bot'" in line
    assert "a_bot_upper_arm_link touches table" in line


def test_the_default_home_pose_in_collision_names_the_robot():
    data = _scene()
    data["fixtures"].append({"name": "shelf", "kind": "box", "size": [0.3, 0.3, 0.1], "pose": {"xyz": [0.0, -0.35, 1.15]}})
    error = _reject(data)
    assert error.path == "robots[0].home" and "the default home pose" in str(error) and "shelf" in str(error)


def test_geometric_rules_are_the_readers_alone():
    """What relates records to each other the schema cannot say: it accepts these, the reader does not."""
    data = _scene()
    data["robots"][1]["base"] = copy.deepcopy(data["robots"][0]["base"])
    assert not list(SCHEMA.iter_errors(data))
    _reject(data)
