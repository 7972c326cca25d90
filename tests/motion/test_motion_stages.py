"""The standard stages (motion/stages.py), one at a time, on the real apple kitchen (MuJoCo, OMPL).

Each stage kind is run alone from a hand-made interface state: once where it can succeed (what
it yields must be true of the world) and once where it cannot (the failure record it keeps:
kind, robot, objects, colliding pairs). The obstacles are the scene's own: the apple on the
tray, the tray's wall, the table.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vilain_tamp.motion.core import BudgetExceeded, InterfaceState, SearchContext
from vilain_tamp.motion.grasps import approach_offset
from vilain_tamp.motion.planners import interpolate
from vilain_tamp.motion.pose_sources import grasp_source, place_source
from vilain_tamp.motion.stages import (
    CARTESIAN_STEP,
    ComputeIK,
    GeneratePoses,
    JointInterpolation,
    ModifyScene,
    MoveCartesian,
    RRTConnect,
    ViaHome,
    transit,
)
from vilain_tamp.world.pose import from_xyz_yaw, rot_x

DOWN = rot_x(math.pi)
ROBOT = "a_bot"
#: Two free top-down TCP positions of a_bot, low over the table: the straight joint line from
#: the first to the second sweeps the fingers through the apple (on the tray at (0.16, 0.06)).
LOW_LEFT, LOW_RIGHT = (-0.3, -0.2, 0.86), (0.3, 0.0, 0.86)
HIGH = (0.0, -0.2, 0.95)
IN_THE_TABLE = (0.0, -0.15, 0.70)




def ctx(seed: int = 0) -> SearchContext:
    return SearchContext.create(10.0, 10_000, seed)


def run(stage, state):
    return list(stage.expand(state, ctx()))


def top_down(world, xyz, yaw=0.0):
    solutions = world.kinematics(ROBOT).ik(from_xyz_yaw(xyz, yaw) @ DOWN, world.home(ROBOT))
    assert solutions, f"{ROBOT} cannot reach {xyz}"
    return np.array(solutions[0])


def free_densely(world, state, robot, path, max_travel=0.002):
    """No collision anywhere along `path`, checked at 2 mm (finer than the stages' 5 mm)."""
    steps = world.resolution(state, robot, max_travel)
    return all(world.is_free(state.with_joints(robot, q)) for a, b in zip(path, path[1:]) for q in interpolate(a, b, steps))


# ====================================================================== generators
def test_generate_poses_offers_every_grasp_best_first(world, start):
    stage = GeneratePoses("generate grasp pose", world, ROBOT, grasp_source("apple"), ("apple", "tray"))
    outcomes = run(stage, InterfaceState(start))
    expected = list(grasp_source("apple")(InterfaceState(start), world))
    assert len(outcomes) == len(expected) > 4 and not stage.failures
    costs = [o.cost for o in outcomes]
    assert costs == sorted(costs)
    for outcome, (tcp, label, _) in zip(outcomes, expected):
        assert np.array_equal(outcome.state.prop("target_tcp"), tcp) and outcome.state.prop("label") == label
        assert outcome.state.world is start and not outcome.segments  # a generator moves nothing
    assert stage.solutions == outcomes


def test_generate_poses_without_candidates_records_its_empty_kind(world, start):
    # the apple is not held, so there is nothing to place
    stage = GeneratePoses("generate place pose", world, ROBOT, place_source("apple", "plate"), ("apple", "plate"),
                          empty_kind="no_place_pose", type_name="GeneratePlacePose")
    assert run(stage, InterfaceState(start)) == []
    (failure,) = stage.failures
    assert failure.kind == "no_place_pose" and failure.robot == ROBOT and failure.objects == ("apple", "plate")
    assert failure.stage_type == "GeneratePlacePose" and failure.stage_path == ("generate place pose",)
    assert "apple plate" in failure.comment


# ====================================================================== IK
def _grasp_state(world, start):
    stage = GeneratePoses("generate grasp pose", world, ROBOT, grasp_source("apple"), ("apple", "tray"))
    return next(iter(stage.expand(InterfaceState(start), ctx()))).state


def _touch(world, obj):
    def edit(state):
        for link in world.model.gripper_links(ROBOT):
            state = state.with_allowed(obj, link)
        return state
    return edit


@pytest.mark.parametrize("world_z", [False, True])
def test_compute_ik_reaches_the_pose_and_a_free_approach(world, start, world_z):
    # a tilted grasp, so that backing off along the TCP's z and straight up differ
    state = next(o.state for o in GeneratePoses("generate grasp pose", world, ROBOT, grasp_source("apple"), ("apple",))
                 .expand(InterfaceState(start), ctx()) if "tilt 20 deg" in o.state.prop("label"))
    target = state.prop("target_tcp")
    stage = ComputeIK("compute ik", world, ROBOT, ("apple", "tray"), approach=0.08, edit=_touch(world, "apple"),
                      max_solutions=2, approach_world_z=world_z)
    outcomes = run(stage, state)
    assert 1 <= len(outcomes) <= 2
    kin = world.kinematics(ROBOT)
    up = target.copy()
    up[2, 3] += 0.08
    back = approach_offset(target, 0.08)
    assert np.linalg.norm(up[:3, 3] - back[:3, 3]) > 0.02
    for outcome in outcomes:
        goal_q, pre_q = outcome.state.prop("goal_q"), outcome.state.prop("pre_q")
        assert np.allclose(kin.fk(goal_q), target, atol=1e-6)
        assert np.allclose(kin.fk(pre_q), up if world_z else back, atol=1e-6)
        assert world.is_free(_touch(world, "apple")(start).with_joints(ROBOT, goal_q))  # fingers may touch the apple
        assert world.is_free(start.with_joints(ROBOT, pre_q))  # the approach pose touches nothing


def test_compute_ik_out_of_reach_is_no_ik(world, start):
    far = InterfaceState(start, {"target_tcp": from_xyz_yaw((1.5, 0.0, 0.9)) @ DOWN, "label": "beyond the plate"})
    stage = ComputeIK("compute ik", world, ROBOT, ("apple", "plate"))
    assert run(stage, far) == []
    (failure,) = stage.failures
    assert failure.kind == "no_ik" and failure.robot == ROBOT and failure.objects == ("apple", "plate")
    assert "beyond the plate" in failure.comment and failure.stage_type == "ComputeIK"


def test_compute_ik_inside_the_table_is_a_collision_per_branch(world, start):
    buried = InterfaceState(start, {"target_tcp": from_xyz_yaw(IN_THE_TABLE) @ DOWN, "label": "in the table"})
    stage = ComputeIK("compute ik", world, ROBOT, ("apple",))
    assert run(stage, buried) == []
    branches = world.kinematics(ROBOT).ik(buried.prop("target_tcp"), q_ref=start.joint_values(ROBOT))
    assert len(stage.failures) == len(branches) > 1  # every analytic branch was tried and collided
    for failure in stage.failures:
        assert failure.kind == "collision" and failure.robot == ROBOT
        assert any(ROBOT in a and b == "table" for a, b in failure.collisions)
        a, b = failure.collisions[0]
        assert failure.comment.startswith(f"Collision between '{a}' and '{b}'")


# ====================================================================== connectors
def _at(start, q, goal):
    return InterfaceState(start.with_joints(ROBOT, q), {"goal_q": goal})


def test_joint_interpolation_takes_the_straight_line_when_it_is_free(world, start):
    q0, q1 = top_down(world, HIGH), top_down(world, (0.1, -0.3, 1.0))
    (outcome,) = run(JointInterpolation("interpolate", world, ROBOT, "goal_q"), _at(start, q0, q1))
    (seg,) = outcome.segments
    assert seg.kind == "transit" and seg.robot == ROBOT and seg.stage_path == ("interpolate",)
    assert len(seg.waypoints) == 2 and np.allclose(seg.waypoints[0], q0) and np.allclose(seg.waypoints[1], q1)
    assert np.allclose(outcome.state.world.joint_values(ROBOT), q1)
    assert outcome.cost == pytest.approx(float(np.abs(q1 - q0).sum()))
    assert np.allclose(outcome.state.world.joint_values("b_bot"), start.joint_values("b_bot"))  # the other arm stays


def test_joint_interpolation_through_the_apple_is_a_collision(world, start):
    stage = JointInterpolation("interpolate", world, ROBOT, "goal_q")
    assert run(stage, _at(start, top_down(world, LOW_LEFT), top_down(world, LOW_RIGHT))) == []
    (failure,) = stage.failures
    assert failure.kind == "collision" and failure.robot == ROBOT
    assert failure.collisions and all("apple" in pair for pair in failure.collisions)
    assert "(on the straight joint path)" in failure.comment


def test_via_home_goes_around_the_apple(world, start):
    q0, q1 = top_down(world, LOW_LEFT), top_down(world, LOW_RIGHT)
    (outcome,) = run(ViaHome("via home", world, ROBOT, "goal_q"), _at(start, q0, q1))
    (seg,) = outcome.segments
    assert [list(q) for q in seg.waypoints] == [list(q0), list(world.home(ROBOT)), list(q1)]
    assert free_densely(world, start, ROBOT, seg.waypoints)


def test_via_home_to_a_colliding_goal_fails_with_its_pairs(world, start):
    stage = ViaHome("via home", world, ROBOT, "goal_q")
    assert run(stage, _at(start, top_down(world, HIGH), top_down(world, IN_THE_TABLE))) == []
    (failure,) = stage.failures
    assert failure.kind == "collision" and "(on the path through home)" in failure.comment
    assert failure.collisions and all(ROBOT in a or ROBOT in b for a, b in failure.collisions)


def test_rrt_connect_finds_a_free_path_deterministically(world, start):
    q0, q1 = top_down(world, LOW_LEFT), top_down(world, LOW_RIGHT)
    paths = []
    for _ in range(2):
        stage = RRTConnect("rrt connect", world, ROBOT, "goal_q", max_checks=40_000)
        (outcome,) = list(stage.expand(_at(start, q0, q1), ctx(seed=0)))
        (seg,) = outcome.segments
        paths.append(np.array(seg.waypoints))
    path = paths[0]
    assert np.allclose(path[0], q0) and np.allclose(path[-1], q1) and len(path) >= 3  # not the blocked line
    assert free_densely(world, start, ROBOT, list(path))
    assert paths[0].shape == paths[1].shape and np.array_equal(paths[0], paths[1])  # same seed, same path


def test_rrt_connect_fails_after_its_counted_checks_and_says_how_many(world, start):
    # OMPL checks the start, then its termination condition says the one check is spent
    stage = RRTConnect("rrt connect", world, ROBOT, "goal_q", max_checks=1)
    assert run(stage, _at(start, top_down(world, LOW_LEFT), top_down(world, LOW_RIGHT))) == []
    (failure,) = stage.failures
    assert failure.kind == "no_path" and failure.comment.endswith("within 1 validity check")


def test_rrt_connect_cut_short_by_the_search_budget_stops_the_search(world, start):
    """When the whole search's collision queries run out inside an RRT-Connect search, the search
    stops as out of budget: no `no_path` failure the budget made is recorded."""
    stage = RRTConnect("rrt connect", world, ROBOT, "goal_q")
    # the stage checks both ends itself (2 queries), which leaves OMPL one
    budgeted = SearchContext.create(10.0, 10_000, 0, max_queries=3, meter=world.queries)
    with pytest.raises(BudgetExceeded) as stopped:
        list(stage.expand(_at(start, top_down(world, LOW_LEFT), top_down(world, LOW_RIGHT)), budgeted))
    assert stopped.value.reason == "collision_queries" and stage.failures == []
    assert budgeted.queries_left() == 0


def test_rrt_connect_refuses_a_colliding_goal_before_searching(world, start):
    stage = RRTConnect("rrt connect", world, ROBOT, "goal_q")
    assert run(stage, _at(start, top_down(world, HIGH), top_down(world, IN_THE_TABLE))) == []
    (failure,) = stage.failures
    assert failure.kind == "collision" and "(at the goal of the transit)" in failure.comment
    assert failure.collisions == world.colliding_pairs(start.with_joints(ROBOT, top_down(world, IN_THE_TABLE)))


def test_rrt_connect_refuses_a_colliding_start_naming_the_pair(world, start):
    stage = RRTConnect("rrt connect", world, ROBOT, "goal_q", max_checks=5_000)
    assert run(stage, _at(start, top_down(world, IN_THE_TABLE), top_down(world, HIGH))) == []
    (failure,) = stage.failures
    assert failure.kind == "collision" and failure.robot == ROBOT and "(at the start of the transit)" in failure.comment
    assert failure.collisions == world.colliding_pairs(start.with_joints(ROBOT, top_down(world, IN_THE_TABLE)))


def test_transit_tries_the_cheap_planners_first_and_answers_once(world, start):
    free = transit("move", world, ROBOT, "goal_q")
    outcome = next(iter(free.expand(_at(start, top_down(world, HIGH), world.home(ROBOT)), ctx())))
    assert outcome.segments[0].stage_path == ("move", "move planners", "interpolate")
    calls = {stage.name: stage.calls for stage in free.walk()}
    assert calls["interpolate"] == 1 and calls["via home"] == 0 and calls["rrt connect"] == 0
    blocked = transit("move", world, ROBOT, "goal_q")
    outcome = next(iter(blocked.expand(_at(start, top_down(world, LOW_LEFT), top_down(world, LOW_RIGHT)), ctx())))
    assert outcome.segments[0].stage_path[-1] == "via home"
    by_name = {stage.name: stage for stage in blocked.walk()}
    assert [f.kind for f in by_name["interpolate"].failures] == ["collision"] and by_name["rrt connect"].calls == 0


def test_asking_a_transit_again_runs_no_further_planner(world, start):
    free = transit("move", world, ROBOT, "goal_q")
    assert len(run(free, _at(start, top_down(world, HIGH), world.home(ROBOT)))) == 1
    assert {stage.name: stage.calls for stage in free.walk()}["via home"] == 0


# ====================================================================== straight-line moves
def _relative(world, dxyz):
    def target(state):
        T = world.kinematics(ROBOT).fk(state.world.joint_values(ROBOT)).copy()
        T[:3, 3] += dxyz
        return T
    return target


def test_move_cartesian_keeps_the_tcp_on_the_line(world, start):
    state = InterfaceState(start.with_joints(ROBOT, top_down(world, HIGH)))
    (outcome,) = run(MoveCartesian("lift", world, ROBOT, _relative(world, (0.0, 0.0, 0.10)), ("apple",)), state)
    (seg,) = outcome.segments
    assert seg.kind == "cartesian" and 0.10 / CARTESIAN_STEP <= len(seg.waypoints) - 1 <= 0.10 / CARTESIAN_STEP + 1
    kin = world.kinematics(ROBOT)
    frames = [kin.fk(q) for q in seg.waypoints]
    first = frames[0]
    steps = [float(np.linalg.norm(b[:3, 3] - a[:3, 3])) for a, b in zip(frames, frames[1:])]
    assert max(steps) <= CARTESIAN_STEP + 1e-6 and max(steps) - min(steps) < 1e-6  # equal steps of at most 1 cm
    for T in frames:
        assert np.allclose(T[:2, 3], first[:2, 3], atol=1e-6) and np.allclose(T[:3, :3], first[:3, :3], atol=1e-6)
    assert frames[-1][2, 3] - first[2, 3] == pytest.approx(0.10, abs=1e-6)
    assert free_densely(world, start, ROBOT, seg.waypoints)


def test_move_cartesian_into_the_tray_stops_part_way_with_the_pair(world, start):
    state = InterfaceState(start.with_joints(ROBOT, top_down(world, HIGH)))
    stage = MoveCartesian("lower", world, ROBOT, _relative(world, (0.0, 0.0, -0.30)), ("apple",))
    assert run(stage, state) == []
    (failure,) = stage.failures
    assert failure.kind == "cartesian_incomplete" and failure.robot == ROBOT and failure.objects == ("apple",)
    assert 0.0 < failure.details["fraction"] < 1.0
    assert failure.collisions and all(a.startswith(ROBOT) for a, _ in failure.collisions)
    assert f"stopped at {100 * failure.details['fraction']:.0f}%" in failure.comment


def test_move_cartesian_beyond_reach_stops_without_a_collision(world, start):
    state = InterfaceState(start.with_joints(ROBOT, top_down(world, HIGH)))
    stage = MoveCartesian("reach out", world, ROBOT, _relative(world, (1.5, 0.0, 0.0)))
    assert run(stage, state) == []
    (failure,) = stage.failures
    assert failure.kind == "cartesian_incomplete" and failure.collisions == ()
    assert "no IK solution close to the previous configuration" in failure.comment
    assert 0.0 < failure.details["fraction"] < 1.0


# ====================================================================== scene changes
def _at_grasp(world, start):
    state = _grasp_state(world, start)
    ik = ComputeIK("compute ik", world, ROBOT, ("apple",), edit=_touch(world, "apple"))
    q = next(iter(ik.expand(state, ctx()))).state.prop("goal_q")
    return InterfaceState(start.with_joints(ROBOT, q))


def test_modify_scene_attach_then_detach_records_the_events(world, start):
    grasp = _at_grasp(world, start)
    touch = _touch(world, "apple")
    close = ModifyScene("close gripper and attach", lambda s: touch(s.with_gripper(ROBOT, 0.07).attach("apple", ROBOT)),
                        world, ROBOT, kind="gripper")
    (held,) = run(close, grasp)
    (seg,) = held.segments
    assert seg.kind == "gripper" and seg.robot == ROBOT and seg.waypoints == () and seg.comment == close.name
    assert [(e.kind, e.name) for e in seg.events] == [("gripper", ROBOT), ("attach", "apple")]
    assert ("a_bot_left_inner_finger", "apple") in seg.allowed
    assert held.state.world.attached_to("apple") == ROBOT
    release = ModifyScene("release", lambda s: s.detach("apple", on="tray"), world, ROBOT, kind="gripper")
    (free,) = run(release, held.state)
    assert [(e.kind, e.on) for e in free.segments[0].events] == [("detach", "tray")]
    assert free.state.world.attached_to("apple") is None and free.state.world.support_of("apple") == "tray"


def test_modify_scene_hold_down_fixtures_the_object(world, start):
    (outcome,) = run(ModifyScene("hold down", lambda s: s.hold_down("apple", ROBOT), world, ROBOT), _at_grasp(world, start))
    assert outcome.state.world.fixtured_by("apple") == ROBOT
    assert [(e.kind, e.robot) for e in outcome.segments[0].events] == [("hold", ROBOT)]


def test_modify_scene_that_contradicts_the_world_is_a_precondition(world, start):
    stage = ModifyScene("release object", lambda s: s.detach("apple", on="plate"), world, ROBOT, kind="gripper")
    assert run(stage, InterfaceState(start)) == []  # nothing is held
    (failure,) = stage.failures
    assert failure.kind == "precondition" and failure.robot == ROBOT
    assert failure.comment.startswith("cannot release object:") and "apple" in failure.comment


def test_modify_scene_closing_on_a_forbidden_contact_is_a_collision(world, start):
    # closing the fingers through the apple without allowing the contact
    stage = ModifyScene("close gripper", lambda s: s.with_gripper(ROBOT, 0.0), world, ROBOT, kind="gripper")
    assert run(stage, _at_grasp(world, start)) == []
    (failure,) = stage.failures
    assert failure.kind == "collision" and failure.comment.endswith("(after close gripper)")
    assert set(failure.collisions) == {("a_bot_left_inner_finger", "apple"), ("a_bot_right_inner_finger", "apple")}
