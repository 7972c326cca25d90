"""Executing verified plans in MuJoCo physics: the goal on the physical end state, replanning
when an object was moved, and violated effects as execution failures."""

from __future__ import annotations

import copy
import json
import math

import pytest

from tests.execution.conftest import look
from vilain_tamp.execution.disturb import Disturbances
from vilain_tamp.execution.executor import ExecutionSettings, Executor
from vilain_tamp.world.robots import FINGER_DEPTH, FINGER_THICKNESS, GRIPPER_OPEN


def _run(planned, **settings):
    return planned.executor.run(planned.result.plan, planned.result.trajectories, planned.goal,
                                ExecutionSettings(**settings))


def test_a_pick_and_place_plan_ends_with_its_goal_true_in_physics(pick_place):
    record = _run(pick_place)
    assert record.success, record.failures
    assert record.goal == [{"goal": "(At apple plate)", "holds": True, "observed": "the apple is on plate"}]
    assert record.executed_positions == [1, 2] and record.stopped_at is None and not record.replans
    # the grasp held by contact: both fingers on the apple, and only then the weld assist
    (grasp,) = record.grasps
    assert (grasp.robot, grasp.name, grasp.left_touch, grasp.right_touch, grasp.assist) == ("a_bot", "apple", True, True, True)
    # every observable effect of both actions was checked on the observed state and held
    assert record.effect_checks and all(check["holds"] for check in record.effect_checks)
    moves = [s for s in record.stages if s.kind == "move"]
    assert moves and max(s.tracking_error_rad for s in moves) < 0.01
    assert max(s.start_jump_rad for s in moves) < 0.01
    # the camera looked at the start and after each action; its estimates are within millimetres
    assert [o.label for o in record.observations] == ["start", "after step 1", "after step 2"]
    assert record.perception_error()["max_m"] < 0.003
    assert record.sim_time_s > 10.0


def test_the_camera_sees_the_apple_at_rest_on_the_plate(pick_place):
    """The verdict agrees with the last look: the apple centre over the plate, at its resting height."""
    record = _run(pick_place)
    plate = pick_place.scene.location("plate")
    sim_end = [o for o in record.observations if o.label == "after step 2"][0]
    apple = sim_end.estimates["apple"]
    assert plate.contains_xy(apple.xyz[0], apple.xyz[1])
    assert abs(apple.xyz[2] - (plate.surface_z + 0.0375)) < 0.005


def test_an_object_moved_between_two_actions_triggers_a_replan_that_succeeds(obstacle):
    """The tomato is pushed 3 cm after a_bot picked the apple and before b_bot clears the tomato:
    the rest of the (A) group is replanned from the observed state and the goal is reached."""
    record = _run(obstacle, disturb=Disturbances(move=0.03, move_at=2))
    (moved,) = [e for e in record.disturbance_events if e.kind == "move"]
    assert moved.name == "tomato" and moved.values["before_step"] == 2
    (replan,) = record.replans
    assert replan.before_position == 2 and replan.positions == [2, 3] and replan.success
    (deviation,) = replan.deviations
    assert deviation.name == "tomato" and 0.02 < deviation.distance_m < 0.04
    assert record.success, record.failures
    assert record.executed_positions == [1, 2, 3]
    assert all(g.assist and g.left_touch and g.right_touch for g in record.grasps)


def test_without_adaptive_execution_a_moved_object_becomes_an_execution_failure(pick_place):
    """The apple is moved 12 cm before the pick and the plan is executed as verified: the open
    fingers come down about 3 cm clear of it and close on air. (A 4 cm move left a fingertip on
    the apple, which the descending finger knocked away: the same verdict, by a collision's
    chance. Every move from 10 to 14 cm misses the same way on MuJoCo 4.1.0 and 4.2.0.)"""
    record = _run(pick_place, adaptive=False, disturb=Disturbances(move=0.12, move_at=1))
    assert not record.success and not record.replans
    assert record.stopped_at == 1 and record.executed_positions == [1]
    # the cause: the apple lies clear of the open fingers around the planned grasp, untouched
    (moved,) = [e for e in record.disturbance_events if e.kind == "move"]
    assert moved.name == "apple" and math.hypot(*moved.values["offset_m"]) == pytest.approx(0.12, abs=1e-3)
    planned = pick_place.scene.item("apple").pose.xyz
    lying = look(record, "before step 1").estimates["apple"].xyz
    radius, reach = 0.0375, math.hypot(GRIPPER_OPEN / 2 + FINGER_THICKNESS, FINGER_DEPTH / 2)
    assert math.dist(lying[:2], planned[:2]) - radius - reach > 0.02
    assert pick_place.scene.location("tray").contains_xy(*lying[:2])
    (grasp,) = record.grasps
    assert not grasp.assist and not (grasp.left_touch or grasp.right_touch)
    assert math.dist(look(record, "after step 1").estimates["apple"].xyz, lying) < 0.002
    # the outcome: the pick's effects fail on the apple left on the tray
    failure = record.failures[0]
    assert (failure.kind, failure.reason, failure.action, failure.position) == (
        "execution_failure", "effect_violated", "(pick a_bot apple tray)", 1)
    assert failure.expected == "(Grasping a_bot apple)"
    assert failure.observed == "a_bot does not hold the apple"
    assert {f.expected for f in record.failures} >= {"(Grasping a_bot apple)", "(not (At apple tray))"}
    assert record.goal[0]["holds"] is False


def test_a_slipping_grasp_gets_no_assist_and_loses_the_object(pick_place):
    record = _run(pick_place, disturb=Disturbances(grasp_slip=1.0), seed=3)
    (grasp,) = record.grasps
    assert grasp.slip and not grasp.assist and grasp.left_touch and grasp.right_touch
    assert record.failures[0].expected == "(Grasping a_bot apple)" and record.stopped_at == 1


#: the execution record's wall-clock timings (execution/records.py): the machine's, not the seed's
WALL_CLOCK = {"wall_time_s": None, "time": None, "replans": "wall_s", "observations": "wall_s"}


def _without_wall_clock(data: dict) -> tuple[dict, dict]:
    """(the record without its timings, the timings), from `ExecutionRecord.to_dict()`."""
    data, timings = copy.deepcopy(data), {}
    for key, inner in WALL_CLOCK.items():
        if inner is None:
            timings[key] = data.pop(key)
        else:
            timings[key] = [item.pop(inner) for item in data[key]]
    return data, timings


def test_execution_is_deterministic_under_a_seed(pick_place):
    """Same seed, same environment: the same execution record, replan and noise draws included,
    but for the wall-clock timings, which sit under names of their own and hold nothing else. The
    executor is reused as a sweep reuses it, with a run between that halts with slippery pads."""
    executor = Executor(pick_place.scene, cache=pick_place.executor.cache)

    def execute(**settings):
        return executor.run(pick_place.result.plan, pick_place.result.trajectories, pick_place.goal,
                            ExecutionSettings(**settings)).to_dict()

    settings = dict(disturb=Disturbances(pose_noise=0.01, obs_noise=0.001, move=0.04, move_at=1), seed=7)
    first = execute(**settings)
    assert execute(disturb=Disturbances(grasp_slip=1.0), seed=3)["stopped_at"] == 1  # the gripper never reopened
    second = execute(**settings)
    assert first["success"] and first["replans"] and first["disturbance_events"] and first["observations"]
    (a, timings), (b, _) = _without_wall_clock(first), _without_wall_clock(second)
    assert json.dumps(a, sort_keys=True) == json.dumps(b, sort_keys=True)
    assert set(timings["time"]) == {"observe_s", "replan_s", "physics_s"}
    assert all(isinstance(t, float) and t >= 0 for t in
               [timings["wall_time_s"], *timings["time"].values(), *timings["replans"], *timings["observations"]])
