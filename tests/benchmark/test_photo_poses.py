"""Boxes on an imported problem's photo, placed in this kitchen by the camera the importer fitted to
that photo: the authors' own boxes land each food on the location the importer put it on, near where
it put it; a malformed kept camera is named. The dataset is the fixture in the authors' layout."""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.benchmark.importer import import_dataset
from vilain_tamp.benchmark.photo_poses import camera_from_record, photo_positions

FIXTURE = Path(__file__).resolve().parent.parent / "fixtures" / "vilain_dataset"


@pytest.fixture(scope="module")
def imported(tmp_path_factory):
    out = tmp_path_factory.mktemp("imported")
    import_dataset(FIXTURE / "moving", out, render=False)
    return [p for p in list_problems("pick_and_place", out) if p.observation_camera]


def test_the_authors_boxes_land_where_the_importer_put_the_foods(imported):
    assert imported
    for problem in imported:
        meta = json.loads((problem.directory / "instruction.json").read_text())
        boxes = json.loads((FIXTURE / "moving" / meta["imported_from"]["bboxes"]).read_text())
        scene = problem.scene()
        found = photo_positions(camera_from_record(problem.observation_camera), scene, boxes)
        assert found
        for position in found:
            item = next(i for i in scene.items if i.name == position.name)
            assert position.location == item.on, position
            assert math.hypot(position.xy[0] - item.pose.xyz[0], position.xy[1] - item.pose.xyz[1]) < 0.03


def test_a_malformed_camera_is_named():
    with pytest.raises(ValueError, match="focal_px must be positive"):
        camera_from_record({"photo": [1280, 720], "height_m": 0.8, "pitch_deg": 30, "focal_px": -1, "places": {}})
    with pytest.raises(ValueError, match="photo must be"):
        camera_from_record({"photo": "big", "height_m": 0.8, "pitch_deg": 30, "focal_px": 900, "places": {}})
