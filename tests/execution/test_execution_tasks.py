"""One verified plan of each slicing task executed in MuJoCo physics, judged on the physical end
state: slice_food/01 (the cucumber cut on the board) and slice_and_serve/01 (cut, then served into
the bowl), and a slicing displacement that puts the slices clear of the open gripper, which
open-loop execution cannot absorb but adaptive execution replans around (slice_and_serve/02).
(Pick and place is in test_execution_physics.py.)"""

from __future__ import annotations

import math

import numpy as np
import pytest

from tests.execution.conftest import _planned, look
from vilain_tamp.execution.disturb import Disturbances
from vilain_tamp.execution.executor import ExecutionSettings
from vilain_tamp.world.model.items import slices_size
from vilain_tamp.world.robots import FINGER_DEPTH, FINGER_THICKNESS, GRIPPER_OPEN


@pytest.fixture(scope="module")
def slice_food():
    """slice_food/01: a_bot picks, places and fixtures the cucumber; b_bot takes the knife and cuts."""
    return _planned("slice_food", 1)


@pytest.fixture(scope="module")
def slice_and_serve():
    """slice_and_serve/01: slice_food/01's plan, then a_bot lets go and serves the slices into the bowl."""
    return _planned("slice_and_serve", 1)


@pytest.fixture(scope="module")
def carrot():
    """slice_and_serve/02: the carrot cut on the board (a_bot fixtures, b_bot cuts), served on the plate."""
    return _planned("slice_and_serve", 2)


def _run(planned, **settings):
    return planned.executor.run(planned.result.plan, planned.result.trajectories, planned.goal,
                                ExecutionSettings(**settings))


def _last_look(record):
    return record.observations[-1]




def test_a_slicing_plan_leaves_the_cucumber_cut_on_the_board(slice_food):
    record = _run(slice_food)
    assert record.success, record.failures
    assert record.goal == [{"goal": "(isSliced cucumber)", "holds": True, "observed": "it does"}]
    assert record.executed_positions == [1, 2, 3, 4, 5] and not record.replans
    # the cucumber was grasped, held down and the knife taken, each by both fingers before the assist
    assert [(g.robot, g.name, g.event) for g in record.grasps] == [
        ("a_bot", "cucumber", "attach"), ("a_bot", "cucumber", "hold"), ("b_bot", "knife", "attach")]
    assert all(g.left_touch and g.right_touch and g.assist for g in record.grasps)
    assert record.effect_checks and all(check["holds"] for check in record.effect_checks)
    # the skill reached its end pose; the camera's last look finds slices on the board, no cucumber
    assert "skill" in {s.kind for s in record.stages}
    seen = _last_look(record).estimates
    assert "cucumber" not in seen and "cucumber_slices" in seen
    board = slice_food.scene.location("cutting_board")
    assert board.contains_xy(*seen["cucumber_slices"].xyz[:2])


def test_a_slice_and_serve_plan_ends_with_the_slices_in_the_bowl(slice_and_serve):
    record = _run(slice_and_serve)
    assert record.success, record.failures
    assert [g["goal"] for g in record.goal] == ["(isSliced cucumber)", "(Served cucumber bowl)"]
    assert all(g["holds"] is True for g in record.goal)
    assert record.executed_positions == list(range(1, 8)) and not record.replans
    assert ("a_bot", "cucumber_slices", "attach") in [(g.robot, g.name, g.event) for g in record.grasps]
    assert all(check["holds"] for check in record.effect_checks)
    bowl = slice_and_serve.scene.location("bowl")
    assert bowl.contains_xy(*_last_look(record).estimates["cucumber_slices"].xyz[:2])


#: seed 2 draws the push nearly along +y: across the carrot's row of slices, the axis the serving grasp closes on
PUSH_SEED, PUSH = 2, 0.10


def _clearance_of_the_open_fingers(planned_xyz, estimate, size) -> float:
    """How far (m) the slices' footprint lies outside the circle the open fingers (GRIPPER_OPEN
    apart, FINGER_THICKNESS thick, FINGER_DEPTH deep) sweep about the planned grasp, whatever the
    gripper's yaw; negative: a fingertip could come down on them."""
    d = np.asarray(estimate.xyz[:2]) - np.asarray(planned_xyz[:2])
    c, s = math.cos(estimate.yaw), math.sin(estimate.yaw)
    local = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
    outside = np.maximum(np.abs(local) - np.asarray(size[:2]) / 2, 0.0)
    return float(np.linalg.norm(outside) - math.hypot(GRIPPER_OPEN / 2 + FINGER_THICKNESS, FINGER_DEPTH / 2))


def test_slices_pushed_clear_of_the_open_fingers_are_served_adaptively_but_not_open_loop(carrot):
    """The cut pushes the carrot's slices (a row 7.0 x 3.4 cm) 10 cm across the row. Open loop,
    a_bot's open fingers come down about 3 cm beside them and close on air, and the serving fails
    on its effects; adaptive, the serving group is replanned from the observed slices and succeeds.
    Margins (MuJoCo 4.1.0 and 4.2.0 alike): every push from 8 to 12 cm, with seeds 2 and 5, ends
    the same way. A 4 cm push left a fingertip on the slices' rim, where the outcome turned on the
    contact solver (4.1.0: the fingers missed; 4.2.0: they pinched the rim and served the slices)."""
    shift = Disturbances(slice_shift=PUSH)
    open_loop = _run(carrot, adaptive=False, seed=PUSH_SEED, disturb=shift)
    adaptive = _run(carrot, seed=PUSH_SEED, disturb=shift)
    # the same seed drew the same push in both modes, nearly across the row
    shifts = [[e.values["offset_m"] for e in r.disturbance_events if e.kind == "slice_shift"]
              for r in (open_loop, adaptive)]
    assert shifts[0] == shifts[1] and len(shifts[0]) == 1
    ((dx, dy),) = shifts[0]
    assert abs(dy) > 0.095 and abs(dx) < 0.01
    (replan,) = adaptive.replans
    (deviation,) = replan.deviations
    assert deviation.name == "carrot_slices" and 0.095 < deviation.distance_m < 0.105
    # the cause: the slices lie clear of the open fingers, still on the board, and the grasp touched nothing
    lying = look(open_loop, "after step 6").estimates["carrot_slices"]
    size = slices_size(carrot.scene.item("carrot"))
    assert _clearance_of_the_open_fingers(deviation.expected, lying, size) > 0.02
    assert carrot.scene.location("cutting_board").contains_xy(*lying.xyz[:2])
    (serving,) = [g for g in open_loop.grasps if g.name == "carrot_slices"]
    assert (serving.position, serving.left_touch, serving.right_touch, serving.assist) == (7, False, False, False)
    after = look(open_loop, "after step 7").estimates["carrot_slices"]
    assert np.linalg.norm(np.subtract(after.xyz, lying.xyz)) < 0.005  # nothing moved them
    # the outcome: the serving's effects and the goal fail on the slices left on the board
    assert not open_loop.success and open_loop.stopped_at == 7 and not open_loop.replans
    failure = open_loop.failures[0]
    assert (failure.reason, failure.expected, failure.observed) == (
        "effect_violated", "(Served carrot plate)", "the carrot's slices are on cutting_board")
    assert {g["goal"]: g["holds"] for g in open_loop.goal} == {"(isSliced carrot)": True,
                                                               "(Served carrot plate)": False}
    # adaptive: the serving group replanned from the observed slices, grasped by both fingers, served
    assert adaptive.success, adaptive.failures
    assert replan.success and replan.before_position == 6 and replan.positions == [6, 7]
    (served,) = [g for g in adaptive.grasps if g.name == "carrot_slices"]
    assert served.left_touch and served.right_touch and served.assist
    on_the_plate = look(adaptive, "after step 7").estimates["carrot_slices"].xyz
    assert carrot.scene.location("plate").contains_xy(*on_the_plate[:2])
