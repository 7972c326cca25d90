"""Sizes from the authors' boxes, their photo, and foods laid out side by side (`dataset import`).

The boxes are made from this kitchen's own camera (tests/support/authors_layout.py: our front
camera's projection of known sizes, or its rendering), so every estimate has a known answer.
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest

from tests.support.authors_layout import kitchen_boxes, write_boxes, write_photo
from vilain_tamp.benchmark.catalogue import FOODS, LOCATION_SIZES
from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.curation.importer.importer import import_dataset
from vilain_tamp.curation.importer.layout import FileRefused
from vilain_tamp.curation.importer.pddl import translate_problem
from vilain_tamp.curation.importer.photo import photo_size
from vilain_tamp.curation.importer.scene import Box, build_scene
from vilain_tamp.curation.importer.sizes import GRIP_WIDTH, estimate_food, fit_camera, our_camera
from vilain_tamp.errors import InputError
from vilain_tamp.symbolic.domain import load_domain

FIXTURE = Path(__file__).resolve().parents[2] / "fixtures" / "vilain_dataset"
DOMAIN = load_domain()
PLATES = {"plate": (0.42, -0.22), "plate2": (0.42, 0.22), "bowl": (0.44, 0.0)}
#: foods of known sizes (name, catalogue food, factor, location, xy, yaw)
FOODS_SHOWN = [("cucumber", "cucumber", 1.2, "tray", (0.13, -0.06), 1.2), ("carrot", "carrot", 0.9, "tray", (0.18, 0.1), 0.3),
               ("tomato", "tomato", 1.0, "tray", (0.06, 0.05), 0.0), ("apple", "apple", 1.0, "plate", (0.42, -0.22), 0.0)]


def _boxes(entries: list[list]) -> dict[str, Box]:
    return {name: Box(*coords) for name, coords in entries}


@pytest.mark.parametrize("photo", [(1280, 720), (1920, 1080)])
def test_the_camera_and_every_size_come_back_from_our_own_projection(photo):
    boxes = _boxes(kitchen_boxes(PLATES, FOODS_SHOWN, photo))
    fit = fit_camera({n: b for n, b in boxes.items() if n not in {f[0] for f in FOODS_SHOWN}}, photo)
    ours = our_camera(photo)
    assert fit.height_m == pytest.approx(ours.position[2] - 0.77, rel=0.01)
    assert math.radians(fit.pitch_deg) == pytest.approx(math.atan2(0.67, 1.32), abs=0.01)
    assert fit.focal_px == pytest.approx(ours.focal, rel=0.01)
    assert fit.references == ("tray", "cutting_board", "knife_holder") and fit.left_out == ()
    plate, bowl = LOCATION_SIZES["plate"][0], LOCATION_SIZES["bowl"][0]  # the kitchen the photo is rendered from
    assert fit.diameters == pytest.approx({"plate": plate, "plate2": plate, "bowl": bowl}, rel=0.01)
    for name, food, factor, on, xy, _ in FOODS_SHOWN:
        estimate = estimate_food(fit, name, food, on, boxes[name])
        assert estimate.factor == pytest.approx(factor, rel=0.03), name
        assert estimate.measure == ("length" if food in ("cucumber", "carrot") else "diameter")
        assert estimate.estimate_m == pytest.approx(factor * max(FOODS[food][1][:2]), rel=0.03)
        assert estimate.xy == pytest.approx(xy, abs=0.01) and estimate.applied, estimate.note
        assert estimate.references == fit.references and estimate.scale_px_per_m > 0


def test_sizes_come_back_from_the_rendered_camera_image():
    from vilain_tamp.benchmark.catalogue import food_item, scene_dict, surface_of
    from vilain_tamp.world.camera import RenderingUnavailable, render
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.scene.reader import parse
    from vilain_tamp.world.state import initial_state

    scene = scene_dict("sizes", "", PLATES, [])
    for _name, food, factor, on, xy, yaw in FOODS_SHOWN:
        entry = food_item(food, on, xy, yaw, tuple(v * factor for v in FOODS[food][1]))
        entry["pose"]["xyz"][2] = round(surface_of(on) + entry["size"][2] / 2 + 0.0005, 4)
        scene["items"].insert(0, entry)
    parsed = parse(scene, "sizes")
    model = build_model(parsed)
    try:
        frame = render(model, initial_state(model, parsed))
    except RenderingUnavailable as error:
        pytest.skip(str(error))
    boxes = {name: Box(*box) for name, box in frame.boxes}
    fit = fit_camera({n: b for n, b in boxes.items() if n not in {f[0] for f in FOODS_SHOWN}}, frame.size)
    assert fit.diameters["plate"] == pytest.approx(0.2, rel=0.03) and fit.diameters["bowl"] == pytest.approx(0.16, rel=0.05)
    for name, food, factor, on, _, _ in FOODS_SHOWN:  # silhouettes as the renderer draws them
        assert estimate_food(fit, name, food, on, boxes[name]).factor == pytest.approx(factor, rel=0.05), name


def test_a_reference_that_disagrees_is_left_out():
    entries = kitchen_boxes(PLATES, FOODS_SHOWN[:1])
    boxes = _boxes(entries)
    holder = boxes["knife_holder"]  # a holder one and a half times ours
    cx, bottom = (holder.xmin + holder.xmax) / 2, holder.ymax
    half, height = 0.75 * (holder.xmax - holder.xmin), 1.5 * (holder.ymax - holder.ymin)
    boxes["knife_holder"] = Box(cx - half, bottom - height, cx + half, bottom)
    fit = fit_camera({n: b for n, b in boxes.items() if n != "cucumber"}, (1280, 720))
    assert fit.left_out == ("knife_holder",) and fit.references == ("tray", "cutting_board")
    assert fit.factors["knife_holder"] > 1.25
    assert estimate_food(fit, "cucumber", "cucumber", "tray", boxes["cucumber"]).factor == pytest.approx(1.2, rel=0.04)


def test_estimates_the_kitchen_cannot_use_are_reported_not_applied():
    from vilain_tamp.motion.grasps import _WIDTH_MARGIN
    from vilain_tamp.world.robots import GRIPPER_OPEN

    assert GRIP_WIDTH == pytest.approx(GRIPPER_OPEN - _WIDTH_MARGIN)  # the motion level's limit, kept equal
    foods = [("apple", "apple", 1.2, "tray", (0.1, 0.0), 0.0), ("carrot", "carrot", 1.0, "cutting_board", (-0.12, 0.0), 1.57)]
    boxes = _boxes(kitchen_boxes(PLATES, foods))
    fit = fit_camera({n: b for n, b in boxes.items() if n not in ("apple", "carrot")}, (1280, 720))
    wide = estimate_food(fit, "apple", "apple", "tray", boxes["apple"])
    assert wide.estimate_m == pytest.approx(0.09, rel=0.03) and not wide.applied
    assert "wider than this kitchen's gripper takes" in wide.note
    board = estimate_food(fit, "carrot", "carrot", "cutting_board", boxes["carrot"])
    assert board.factor == pytest.approx(1.0, rel=0.03) and not board.applied and "cutting board" in board.note
    assert fit_camera({"plate": boxes["plate"]}, (1280, 720)) is None  # no fixed object: nothing to measure with


PROBLEM = """(define (problem p) (:domain cooking)
  (:objects a_bot b_bot - Robot {foods} - PhysicalObject knife - Tool tray plate cutting_board knife_holder - Location)
  (:init (Robot a_bot) (Robot b_bot) (HandEmpty a_bot) (HandEmpty b_bot) (At knife knife_holder) {at})
  (:goal (and {goal})))"""


def test_two_long_foods_share_a_plate_side_by_side_overhanging_its_rim():
    text = PROBLEM.format(foods="cucumber eggplant", at="(At cucumber plate) (At eggplant plate)", goal="(At cucumber tray)")
    translation = translate_problem(text, "t/problems/problem1.pddl", DOMAIN)
    scene, changes = build_scene(translation, {}, "two", {"cucumber": 1.25, "eggplant": 1.3})
    cucumber, eggplant = scene.item("cucumber"), scene.item("eggplant")
    assert cucumber.size[0] == pytest.approx(0.2625) and eggplant.size[0] == pytest.approx(0.247)
    assert cucumber.on == eggplant.on == "plate"
    assert all("overhangs the plate's rim" in c.why for c in changes)  # both longer than the 0.2 m plate
    a, b = cucumber.footprint(), eggplant.footprint()
    assert a[2] <= b[0] or b[2] <= a[0] or a[3] <= b[1] or b[3] <= a[1]


def _authors_folder(root: Path, photo: tuple[int, int], suffix: str = ".jpg") -> Path:
    """A task folder in the authors' layout whose boxes are our camera's at `photo` (a JPEG by default)."""
    folder = root / "object_collision-dual"
    text = PROBLEM.format(foods="cucumber apple", at="(At cucumber tray) (At apple plate) (isNotFree plate)",
                          goal="(At cucumber plate)")
    (folder / "problems").mkdir(parents=True)
    (folder / "problems" / "problem1.pddl").write_text(text)
    (folder / "instructions").mkdir()
    (folder / "instructions" / "problem1.txt").write_text("Put the cucumber on the plate.\n")
    write_boxes(folder / "bboxes" / "fixed_objects.json", kitchen_boxes({}, [], photo))
    write_boxes(folder / "bboxes" / "problem1.json", kitchen_boxes({"plate": PLATES["plate"]}, [
        ("cucumber", "cucumber", 1.25, "tray", (0.14, 0.02), 1.5708), ("apple", "apple", 1.0, "plate", (0.43, -0.2), 0.0)],
        photo, fixed=False))
    write_photo(folder / "observations" / f"problem1{suffix}", photo, "JPEG" if suffix == ".jpg" else "PNG")
    return folder


def test_the_import_sizes_foods_from_the_photo_and_keeps_it(tmp_path: Path):
    _authors_folder(tmp_path / "data", (1920, 1080))
    report = import_dataset(tmp_path / "data", tmp_path / "out", render=False)
    (entry,) = report.to_dict()["problems"]
    problem = load_problem("pick_obstacle_dual", 1, tmp_path / "out")
    assert problem.scene().item("cucumber").size[0] == pytest.approx(0.2625, rel=0.03)  # 1.25 x the catalogue's
    assert problem.scene().item("apple").pose.xyz[:2] == pytest.approx((0.43, -0.2), abs=0.01)
    assert problem.observation == "observation.jpg" and problem.observation_path.read_bytes() == (
        tmp_path / "data" / "object_collision-dual" / "observations" / "problem1.jpg").read_bytes()
    meta = json.loads((problem.directory / "instruction.json").read_text())
    assert meta["observation_size"] == [1920, 1080]
    estimates = {e["food"]: e for e in entry["size_estimates"]}
    assert estimates["cucumber"]["measure"] == "length" and estimates["cucumber"]["applied"]
    assert estimates["cucumber"]["references"] == ["tray", "cutting_board", "knife_holder"]
    assert entry["camera"]["photo"] == [1920, 1080] and entry["camera"]["diameters_m"]["plate"] == pytest.approx(LOCATION_SIZES["plate"][0], rel=0.02)
    assert [e["id"] for e in report.to_dict()["size_estimates"]] == ["pick_obstacle_dual/01"] * 2


def test_a_photo_that_is_not_what_it_says_is_a_warning_and_is_not_kept(tmp_path: Path):
    folder = _authors_folder(tmp_path / "data", (1280, 720), ".png")
    photo = folder / "observations" / "problem1.png"
    assert photo_size(tmp_path / "data", "object_collision-dual/observations/problem1.png") == (1280, 720)
    jpeg = photo.with_suffix(".jpg")
    write_photo(jpeg, (640, 480), "JPEG")
    assert photo_size(tmp_path / "data", "object_collision-dual/observations/problem1.jpg") == (640, 480)
    shutil.move(jpeg, photo)  # a JPEG named .png
    with pytest.raises(FileRefused, match="its name says PNG, but it is a JPEG"):
        photo_size(tmp_path / "data", "object_collision-dual/observations/problem1.png")
    report = import_dataset(tmp_path / "data", tmp_path / "out", render=False)
    (entry,) = report.to_dict()["problems"]
    kinds = [(w["file"], w["kind"]) for w in entry["warnings"]]
    assert ("object_collision-dual/observations/problem1.png", "bad_photo") in kinds
    assert ("object_collision-dual/problems/problem1.pddl", "no_photo") in kinds  # 16:9 assumed, and it is
    assert load_problem("pick_obstacle_dual", 1, tmp_path / "out").observation == ""
    photo.write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    with pytest.raises(FileRefused, match="without its IHDR chunk"):
        photo_size(tmp_path / "data", "object_collision-dual/observations/problem1.png")


def test_the_benchmark_reader_refuses_files_outside_the_problem(tmp_path: Path):
    out = tmp_path / "out"
    import_dataset(FIXTURE / "object_collision-dual", out, render=False)
    path = out / "pick_obstacle_dual" / "01" / "instruction.json"
    meta = json.loads(path.read_text())
    for bad, message in (("../../import_report.json", "must name a file of the problem's folder"),
                         ("missing.png", "which is not a file")):
        path.write_text(json.dumps({**meta, "observation": bad}))
        with pytest.raises(InputError, match=message):
            load_problem("pick_obstacle_dual", 1, out)
    path.write_text(json.dumps({**meta, "recorded_failures": [{"problem": "recorded_failures/01.pddl", "lacks": "x"}]}))
    with pytest.raises(InputError, match="'recorded_failures\\[0\\].lacks' must be a list of strings"):
        load_problem("pick_obstacle_dual", 1, out)
    path.write_text(json.dumps(meta))
    assert load_problem("pick_obstacle_dual", 1, out).recorded_failures[0].lacks == ("(isNotFree plate)",)


def test_our_camera_is_the_kitchen_models_camera():
    import numpy as np

    from vilain_tamp.benchmark.catalogue import scene_dict
    from vilain_tamp.perception.camera_geometry import CameraGeometry
    from vilain_tamp.world.model.kitchen import build_model
    from vilain_tamp.world.scene.reader import parse

    model = build_model(parse(scene_dict("empty", "", {}, []), "empty"))
    built, ours = CameraGeometry.of(model, (1920, 1080)), our_camera((1920, 1080))
    assert np.allclose(built.position, ours.position) and np.allclose(built.rotation, ours.rotation, atol=1e-6)
    assert built.focal == pytest.approx(ours.focal)
    points = np.array([[0.14, 0.0, 0.78], [-0.3, 0.35, 0.8], [0.42, -0.22, 0.785]])
    projected = built.project(points) / [1920, 1080]
    assert np.allclose(projected, [built.pixel(p) for p in points])
    assert built.project(np.array([[3.0, 0.0, 1.6]])) is None  # behind the camera
