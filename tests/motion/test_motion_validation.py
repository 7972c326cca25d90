"""Dense re-validation of solutions (motion/validation.py), and the wall bodies it relies on."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from vilain_tamp.motion.core import Segment
from vilain_tamp.motion.planners import first_invalid
from vilain_tamp.motion.validation import inadmissible_contact, replay_solution
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan
from vilain_tamp.world.collision import CollisionChecker
from vilain_tamp.world.events import SceneEvent
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.model.names import wall_name
from vilain_tamp.world.pose import from_xyz_yaw, rot_x
from vilain_tamp.world.scene.examples import example_scene_path, resolve_scene
from vilain_tamp.world.scene.io import load
from vilain_tamp.world.scene.reader import parse
from vilain_tamp.world.scene.types import SceneError
from vilain_tamp.world.state import initial_state

DOWN = rot_x(math.pi)


# ====================================================================== replaying a real solution
@pytest.fixture(scope="module")
def apple_scene():
    return load(example_scene_path("pick_place_apple"))


@pytest.fixture(scope="module")
def solved(apple_scene):
    """A verified pick-and-place, with the MotionWorld it was planned in."""
    cache = KitchenCache()
    steps = [PlanStep("pick", ("a_bot", "apple", "tray")), PlanStep("place", ("a_bot", "apple", "plate"))]
    result = realise_plan(steps, apple_scene, TampBudget(motion_time_s=20), cache=cache)
    assert result.success, result.feedback and result.feedback.render()
    return cache.world(apple_scene), result


@pytest.fixture()
def start(solved, apple_scene):
    world, _ = solved
    return initial_state(world.model, apple_scene)


def _top_down(model, robot, xyz, yaw=0.0):
    solutions = model.kinematics(robot).ik(from_xyz_yaw(xyz, yaw) @ DOWN, model.home(robot))
    assert solutions, f"{robot} cannot reach {xyz}"
    return solutions[0]


def _index(segments, kind, *, contains=""):
    for i, seg in enumerate(segments):
        if seg.kind == kind and contains in "/".join(seg.stage_path):
            return i
    raise AssertionError(f"no {kind} segment {contains!r}")


def test_realised_solution_replays_clean(solved, start):
    world, result = solved
    segments = result.trajectories
    report = replay_solution(world, start, segments)
    assert report.ok, [v.comment for v in report.violations]
    moving = [s for s in segments if s.waypoints]
    assert report.covered > sum(len(s.waypoints) for s in moving)  # denser than the waypoints
    end = report.end
    assert end.support_of("apple") == "plate" and end.attached_to("apple") is None
    last = [s for s in segments if s.robot == "a_bot" and s.waypoints][-1]
    assert np.allclose(end.joint_values("a_bot"), last.waypoints[-1])
    # the replay re-derived the apple's place from the events, not from the planner's states
    assert np.allclose(end.object_pose("apple")[:2, 3], world.scene.location("plate").centre, atol=0.03)


def test_replay_density_follows_max_travel_and_angle_step(solved, start):
    world, result = solved
    base = replay_solution(world, start, result.trajectories)
    fine = replay_solution(world, start, result.trajectories, max_travel=world.max_travel / 2)
    assert fine.ok and 1.6 * base.covered < fine.covered < 2.4 * base.covered
    angular = replay_solution(world, start, result.trajectories, angle_step=math.radians(0.1))
    assert angular.ok and angular.covered > base.covered
    # a clearance lets most configurations go unqueried; every one is still covered
    assert base.checks < base.covered and fine.checks < fine.covered


def test_waypoint_through_the_table_is_a_violation(solved, start):
    world, result = solved
    segments = list(result.trajectories)
    i = _index(segments, "transit")
    seg = segments[i]
    q_table = _top_down(world.model, seg.robot, (0.0, -0.15, 0.70))  # TCP 7 cm below the table top
    assert not world.is_free(start.with_joints(seg.robot, q_table))
    segments[i] = replace(seg, waypoints=(seg.waypoints[0], q_table, seg.waypoints[-1]))
    report = replay_solution(world, start, segments)
    assert not report.ok
    hits = [v for v in report.violations if v.collisions]
    assert hits and all(v.kind == "validation" for v in report.violations)
    assert hits[0].robot == seg.robot and hits[0].stage_path == seg.stage_path
    assert hits[0].details["segment"] == i and "dense replay" in hits[0].comment
    assert all(a.startswith(seg.robot) or b.startswith(seg.robot) for a, b in hits[0].collisions)


def test_thin_wall_between_free_waypoints_is_found(solved, start):
    """Both waypoints are free; only the configurations between them cross the tray wall."""
    world, _ = solved
    model = world.model
    outside = _top_down(model, "a_bot", (0.14, -0.27, 0.80))
    inside = _top_down(model, "a_bot", (0.14, -0.11, 0.80))  # finger tips below the 3 cm wall's top
    state = start.with_joints("a_bot", outside)
    assert world.is_free(state) and world.is_free(start.with_joints("a_bot", inside))
    # checking only the waypoints sees nothing
    assert first_invalid([outside, inside], world.validity(start, "a_bot"), lambda a, b: 1) is None
    segment = Segment(("plan", "test", "sweep over the wall"), "transit", "a_bot", (outside, inside))
    report = replay_solution(world, state, [segment])
    assert not report.ok and report.violations[0].kind == "validation"
    assert any("tray_wall" in pair for pair in report.violations[0].collisions)


def test_dropping_the_first_segment_breaks_continuity(solved, start):
    world, result = solved
    report = replay_solution(world, start, list(result.trajectories[1:]))
    assert not report.ok
    jumps = [v for v in report.violations if "away from where" in v.comment]
    assert jumps and jumps[0].kind == "validation" and jumps[0].details["jump"] > 0.01
    assert jumps[0].details["segment"] == 0


def test_allowing_the_wall_is_a_violation(solved, start):
    world, result = solved
    segments = list(result.trajectories)
    i = _index(segments, "cartesian", contains="lift")
    segments[i] = replace(segments[i], allowed=segments[i].allowed + (("apple", wall_name("tray")),))
    report = replay_solution(world, start, segments)
    assert not report.ok
    bad = [v for v in report.violations if "inadmissible" in v.comment]
    assert len(bad) == 1 and bad[0].kind == "validation" and bad[0].details["segment"] == i
    assert "tray_wall" in bad[0].comment


def test_events_that_do_not_fit_stop_the_replay(solved, start):
    """Without the grasp event, the later release finds nothing held."""
    world, result = solved
    segments = list(result.trajectories)
    i = _index(segments, "gripper", contains="attach")
    assert any(e.kind == "attach" for e in segments[i].events)
    segments[i] = replace(segments[i], events=tuple(e for e in segments[i].events if e.kind != "attach"))
    report = replay_solution(world, start, segments)
    assert not report.ok and report.end is None
    assert any("does not fit" in v.comment for v in report.violations)
    assert all(v.kind == "validation" for v in report.violations)


def test_scene_change_into_collision_is_a_violation(solved, start):
    world, _ = solved
    tray = world.scene.location("tray")
    pose = from_xyz_yaw((tray.centre[0], tray.centre[1] - tray.size[1] / 2, tray.surface_z + 0.004), 0.0)
    appear = SceneEvent("appear", "apple_slices", on="tray", pose=tuple(pose.reshape(-1)))  # across the wall
    report = replay_solution(world, start, [Segment(("plan", "slice"), "scene", None, events=(appear,))])
    assert not report.ok
    assert "after the scene change" in report.violations[0].comment
    assert (wall_name("tray"), "apple_slices") in report.violations[0].collisions or (
        "apple_slices", wall_name("tray")) in report.violations[0].collisions


def test_motion_without_a_robot_is_a_violation(solved, start):
    world, _ = solved
    q = start.joint_values("a_bot")
    report = replay_solution(world, start, [Segment(("plan", "x"), "transit", None, (q, q))])
    assert not report.ok and "without a robot" in report.violations[0].comment


# ====================================================================== admissible contacts
@pytest.fixture(scope="module")
def kitchen():
    return MotionWorld(build_model(resolve_scene("slice_serve_cucumber")))


@pytest.mark.parametrize("pair", [
    ("cucumber", "bowl_wall"), ("bowl_wall", "cucumber"), ("cucumber", "tray_wall"), ("knife", "knife_holder_wall"),
    ("cucumber", "a_bot_upper_arm_link"), ("knife", "b_bot_wrist_3_link"), ("cucumber", "a_bot_base_link"),
    ("a_bot_forearm_link", "b_bot_wrist_1_link"), ("tray", "table"),
    ("cucumber", "knife_holder_wall"),
])
def test_inadmissible_contacts_are_refused(kitchen, pair):
    why = inadmissible_contact(kitchen, pair)
    assert isinstance(why, str) and why


def test_walls_are_refused_with_a_reason(kitchen):
    assert "wall" in inadmissible_contact(kitchen, ("cucumber", "bowl_wall"))


def test_two_foods_may_not_touch():
    world = MotionWorld(build_model(resolve_scene("serve_carrot_tomato")))
    assert inadmissible_contact(world, ("carrot", "tomato")) is not None
    assert inadmissible_contact(world, ("knife", "tomato")) is None


@pytest.mark.parametrize("pair", [
    ("cucumber", "tray"), ("tray", "cucumber"), ("cucumber", "cutting_board"), ("cucumber", "bowl"),
    ("knife", "knife_holder"), ("cucumber", "table"),
    ("cucumber", "a_bot_gripper_base_link"), ("cucumber", "a_bot_left_inner_finger"), ("b_bot_right_inner_finger", "knife"),
    ("knife", "cucumber"), ("cucumber", "knife"), ("knife", "cucumber_slices"),
])
def test_admissible_contacts_pass(kitchen, pair):
    assert inadmissible_contact(kitchen, pair) is None


def test_a_robot_name_does_not_smuggle_in_arm_links(kitchen):
    model = kitchen.model
    assert "a_bot_upper_arm_link" in model.expand("a_bot")  # what the pair would allow in the replay
    assert inadmissible_contact(kitchen, ("cucumber", "a_bot")) is not None


# ====================================================================== wall bodies
def test_bowl_walls_are_their_own_body(kitchen):
    model = kitchen.model
    for loc in ("bowl", "tray", "knife_holder"):
        wall = wall_name(loc)
        assert model.has_body(wall) and model.geoms_of(wall)
        assert model.owner(wall) == loc and model.part_of[wall] == loc
        assert model.mj.body_parentid[model.body_id(wall)] == model.body_id(loc)
        assert model.body_label[model.body_id(wall)] == model.body_label[model.body_id(loc)]  # one segment
        assert model.geoms_of(loc)  # the support surface stays on the location's body
    assert not model.has_body("cutting_board_wall") and not model.has_body("plate_wall")
    assert set(model.part_of) == {"bowl_wall", "tray_wall", "knife_holder_wall"}


def test_an_object_in_the_bowl_wall_collides_even_when_the_bowl_is_allowed(kitchen):
    model = kitchen.model
    checker = CollisionChecker(model)
    bowl = model.scene.location("bowl")
    radius, height = bowl.size[0] / 2, bowl.size[2]
    # the cucumber (a 21 cm capsule, 4.5 cm thick) lies along x across the bowl's +x wall, mid-height
    pose = from_xyz_yaw((bowl.centre[0] + radius * 0.85, bowl.centre[1], bowl.base_z + height / 2), 0.0)
    state = initial_state(model).with_object_pose("cucumber", pose, on="bowl").with_allowed("cucumber", "bowl")
    pairs = {(c.body_a, c.body_b) for c in checker.collisions(state)}
    assert ("bowl_wall", "cucumber") in pairs
    assert not checker.is_collision_free(state)
    assert ("bowl", "cucumber") not in pairs
    # the same object standing on the bowl's floor, clear of the wall, is fine
    slices = model.objects["cucumber_slices"]
    inside = from_xyz_yaw((bowl.centre[0], bowl.centre[1], bowl.surface_z + slices.size[2] / 2 + 1e-4), 0.0)
    served = initial_state(model).add_object("cucumber_slices", inside, on="bowl")
    assert checker.collisions(served) == []


def test_names_ending_in_wall_or_slices_are_reserved():
    data = json.loads(example_scene_path("pick_place_apple").read_text())
    parse(data)  # the scene as shipped is fine
    for bad in ("plate_wall", "apple_slices"):
        broken = {**data, "locations": [dict(loc) for loc in data["locations"]]}
        assert broken["locations"][-1]["name"] == "plate"
        broken["locations"][-1]["name"] = bad
        with pytest.raises(SceneError, match="reserved"):
            parse(broken)


def _steps(result):
    from vilain_tamp.motion.containers import StepRef

    return [StepRef(i + 1, s.action, s.args) for i, s in enumerate(result.plan)]


@pytest.mark.parametrize("pair, why", [
    (("apple", "cutting_board"), "neither stands there nor does"),  # a support the step never names
    (("apple", "b_bot_left_inner_finger"), "b_bot neither acts"),  # the other arm's finger
])
def test_contacts_are_judged_against_their_step(solved, start, pair, why):
    world, result = solved
    segments = list(result.trajectories)
    i = _index(segments, "cartesian", contains="lift")
    assert replay_solution(world, start, segments, steps=_steps(result)).ok
    segments[i] = replace(segments[i], allowed=segments[i].allowed + (pair,))
    # judged by kind only, the pair passes; judged against 'pick a_bot apple tray', it does not
    assert not any("inadmissible" in v.comment for v in replay_solution(world, start, segments).violations)
    report = replay_solution(world, start, segments, steps=_steps(result))
    bad = [v for v in report.violations if "inadmissible" in v.comment]
    assert len(bad) == 1 and why in bad[0].comment and bad[0].details["segment"] == i


def test_a_dropped_release_is_found_by_comparing_worlds(solved, start):
    world, result = solved
    segments = list(result.trajectories)
    i = next(k for k, seg in enumerate(segments) if any(e.kind == "detach" for e in seg.events))
    segments[i] = replace(segments[i], events=tuple(e for e in segments[i].events if e.kind != "detach"))
    report = replay_solution(world, start, segments)
    assert any("differs from the planner's" in v.comment and "who holds what" in v.comment for v in report.violations)


def test_a_solution_read_back_from_its_record_replays_the_same(solved, start):
    world, result = solved
    text = json.dumps([seg.to_dict() for seg in result.trajectories])
    again = [Segment.from_dict(item) for item in json.loads(text)]
    assert [s.events for s in again] == [s.events for s in result.trajectories]
    report = replay_solution(world, start, again, steps=_steps(result))  # no planner context needed
    assert report.ok, [v.comment for v in report.violations]


@pytest.mark.parametrize("bad", [
    {"stage": "plan/pick_1", "kind": "transit", "robot": "a_bot", "waypoints": [[0, 0, 0]]},
    {"stage": "plan/pick_1", "kind": "gripper", "events": [{"kind": "explode", "name": "apple"}]},
    {"stage": "plan/pick_1", "kind": "gripper", "events": [{"kind": "appear", "name": "apple", "pose": [1, 2]}]},
    {"kind": "transit"},
])
def test_malformed_segments_are_refused_with_a_reason(bad):
    with pytest.raises(ValueError):
        Segment.from_dict(bad)
