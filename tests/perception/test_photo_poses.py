"""Boxes on an imported problem's photo, placed in this kitchen by the camera the import fitted to
that photo: the authors' own boxes land each food on the location the import put it on, near where
it put it; the kept camera is a value that writes back as it was read; a malformed one is named. The dataset is the fixture in the authors' layout."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest

from vilain_tamp.benchmark.dataset import list_problems, load_problem
from vilain_tamp.curation.importer.importer import import_dataset
from vilain_tamp.errors import InputError
from vilain_tamp.perception.photo_camera import PhotoCamera
from vilain_tamp.perception.photo_poses import photo_positions

FIXTURE = Path(__file__).resolve().parent.parent / "fixtures" / "vilain_dataset"


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    out = tmp_path_factory.mktemp("imported")
    import_dataset(FIXTURE / "moving", out, render=False)
    return [p for p in list_problems("pick_and_place", out) if p.observation_camera]


def test_the_authors_boxes_land_where_the_import_put_the_foods(imported):
    assert imported
    for problem in imported:
        meta = json.loads((problem.directory / "instruction.json").read_text())
        boxes = json.loads((FIXTURE / "moving" / meta["imported_from"]["bboxes"]).read_text())
        scene = problem.scene()
        found = photo_positions(problem.observation_camera, scene, boxes)
        assert found
        for position in found:
            item = next(i for i in scene.items if i.name == position.name)
            assert position.location == item.on and position.xy is not None, position
            assert math.hypot(position.xy[0] - item.pose.xyz[0], position.xy[1] - item.pose.xyz[1]) < 0.03


def test_a_problem_keeps_its_camera_as_a_value_that_writes_back_as_it_was_read(imported):
    camera = imported[0].observation_camera
    assert isinstance(camera, PhotoCamera) and imported[0].photo().camera is camera
    assert PhotoCamera.from_record(camera.to_record()) == camera


def test_a_malformed_camera_is_named():
    good = {"photo": [1280, 720], "position": [1.3, 0, 1.6], "rotation": [[0, 0, 1], [1, 0, 0], [0, 1, 0]],
            "focal_px": 900, "places": {}}
    assert PhotoCamera.from_record(good).focal_px == 900
    with pytest.raises(ValueError, match="focal_px must be positive"):
        PhotoCamera.from_record({**good, "focal_px": -1})
    with pytest.raises(ValueError, match="photo must be"):
        PhotoCamera.from_record({**good, "photo": "big"})
    with pytest.raises(ValueError, match="expected 3 numbers"):
        PhotoCamera.from_record({**good, "position": [1, 2]})


def test_a_problem_file_with_a_malformed_camera_is_an_input_error(imported, tmp_path):
    problem = imported[0]
    copy = tmp_path / problem.task / problem.directory.name
    shutil.copytree(problem.directory, copy)
    meta = json.loads((copy / "instruction.json").read_text())
    meta["observation_camera"]["focal_px"] = 0
    (copy / "instruction.json").write_text(json.dumps(meta))
    with pytest.raises(InputError, match="'observation_camera' is malformed: focal_px must be positive"):
        load_problem(problem.task, problem.number, tmp_path)
