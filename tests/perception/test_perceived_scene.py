"""Perceived poses: a wrong box for the food becomes a motion failure that says where it was
thought to be; the right box plans as on the truth. Also the `run --poses perceived` command."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from vilain_tamp.benchmark.dataset import list_problems
from vilain_tamp.contract.feedback import FeedbackSource
from vilain_tamp.perception.camera_geometry import CameraGeometry
from vilain_tamp.perception.perceived_scene import PERCEIVE_SIZE, noisy_boxes, perceive
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.tamp.solve import TampBudget, solve
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.io import load

DOMAIN = load_domain()


@pytest.fixture(scope="module")
def problem():
    chosen = next(p for p in list_problems("pick_and_place") if p.number == 1)
    scene = load(chosen.scene_path)
    boxes = [(label, box) for label, box in json.loads(chosen.boxes_path.read_text())]
    return chosen, scene, build_model(scene), boxes


def _solve(problem, boxes):
    chosen, scene, model, _ = problem
    perceived = perceive(scene, boxes, model=model)
    result = solve(DOMAIN, chosen.problem_path.read_text(), perceived.scene, TampBudget(motion_time_s=20),
                   perceived=perceived.sentences())
    return perceived, result


def test_the_benchmark_boxes_perceive_the_apple_where_it_is_and_plan(problem):
    _, scene, _, boxes = problem
    perceived, result = _solve(problem, boxes)
    apple = perceived.poses["apple"]
    assert apple.support == "tray" and apple.error_m < 0.02
    assert perceived.scene.item("knife").pose == scene.item("knife").pose  # snapped into its holder's slot
    assert result.success, result.feedback and result.feedback.render()


def test_a_box_shifted_onto_the_plate_fails_at_the_motion_level_naming_the_perceived_position(problem):
    _, scene, model, boxes = problem
    geometry = CameraGeometry.of(model, PERCEIVE_SIZE)
    u, v = geometry.pixel(np.array([*scene.location("plate").centre, 0.8]))
    xmin, ymin, xmax, ymax = dict(boxes)["apple"]
    w, h = xmax - xmin, ymax - ymin
    shifted = [(label, [u - w / 2, v - h / 2, u + w / 2, v + h / 2] if label == "apple" else box)
               for label, box in boxes]
    perceived, result = _solve(problem, shifted)
    apple = perceived.poses["apple"]
    assert apple.support == "plate" and apple.error_m > 0.2
    assert not result.success
    feedback = result.feedback
    assert feedback.source == FeedbackSource.MOTION
    x, y, _ = apple.xyz
    where = f"the apple was perceived at ({x:.3f}, {y:.3f}) on plate"
    assert where in feedback.message and dict(feedback.perceived)["apple"] == where
    assert scene.item("apple").on == "tray"  # the true scene is untouched


def test_box_noise_is_seeded_keeps_sizes_and_stays_in_the_image():
    boxes = [("apple", [0.5, 0.6, 0.55, 0.7]), ("tray", [0.0, 0.0, 0.2, 0.2])]
    a = noisy_boxes(boxes, ["apple"], 0.3, seed=4)
    assert a == noisy_boxes(boxes, ["apple"], 0.3, seed=4)
    assert a[1] == ("tray", [0.0, 0.0, 0.2, 0.2])
    xmin, ymin, xmax, ymax = a[0][1]
    assert 0 <= xmin and xmax <= 1 and 0 <= ymin and ymax <= 1
    assert xmax - xmin == pytest.approx(0.05) and ymax - ymin == pytest.approx(0.1)


def test_run_with_perceived_poses_succeeds_on_pick_and_place_1(tmp_path):
    done = subprocess.run([sys.executable, "-m", "vilain_tamp", "run", "--task", "pick_and_place", "--problem", "1",
                           "--poses", "perceived", "--out", str(tmp_path)], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    record = json.loads((tmp_path / "episode.json").read_text())
    poses = {p["name"]: p for p in record["attempts"][0]["stats"]["perceived_poses"]}
    assert poses["apple"]["support"] == "tray"


def test_box_noise_needs_perceived_poses():
    done = subprocess.run([sys.executable, "-m", "vilain_tamp", "run", "--task", "pick_and_place", "--problem", "1",
                           "--box-noise", "0.05"], capture_output=True, text=True, timeout=120)
    assert done.returncode == 2 and "--poses perceived" in done.stderr


def test_a_box_over_nothing_leaves_the_item_out_of_the_planning_scene_and_says_so(problem):
    """A box off the table (no location, no fixture under what it shows) places the item nowhere:
    it is left out of the planning scene, so a plan that needs it fails in grounding, by name."""
    _, scene, model, boxes = problem
    geometry = CameraGeometry.of(model, PERCEIVE_SIZE)
    u, v = geometry.pixel(np.array([-1.3, 0.7, 0.0]))  # the floor, beside the table
    width, height = PERCEIVE_SIZE
    far = (u / width - 0.01, v / height - 0.01, u / width + 0.01, v / height + 0.01)
    moved = [(label, far if label == "apple" else box) for label, box in boxes]
    perceived = perceive(scene, moved, model=model)
    assert "apple" not in perceived.scene.item_names
    assert perceived.poses["apple"].support == "nothing" and "left out of the planning scene" in perceived.poses["apple"].note
