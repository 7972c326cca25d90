"""The learned-skill stages (motion/skill_stages.py) on the real cucumber kitchen.

The slice's start state is reached by really planning the steps before it (a_bot puts the
cucumber on the board and holds it down, b_bot takes the knife); then `SkillPoses` and
`ExecuteSkill` run alone from it: with the slice's own pose source where a cut is possible, and
with poses that are out of reach, end in the table, or meet the arm holding the food.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vilain_tamp.motion.actions import build_plan
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.core import InterfaceState, SearchContext
from vilain_tamp.motion.planning import plan_stages
from vilain_tamp.motion.pose_sources import slice_source
from vilain_tamp.motion.skill_stages import ExecuteSkill, SkillPoses
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.pose import from_xyz_yaw, rot_x
from vilain_tamp.world.scene.examples import resolve_scene
from vilain_tamp.world.state import initial_state

ROBOT, HOLDER = "b_bot", "a_bot"
OBJECTS = ("cucumber", "cutting_board")


@pytest.fixture(scope="module")
def world():
    return MotionWorld(build_model(resolve_scene("slice_serve_cucumber")))


def _planned(world, texts):
    start = initial_state(world.model)
    steps = [StepRef(i, text.split()[0], tuple(text.split()[1:])) for i, text in enumerate(texts, 1)]
    result = plan_stages(build_plan(steps, world, start), InterfaceState(start), wall_clock_limit_s=20)
    assert result.success, texts
    return result.solution.state.world


@pytest.fixture(scope="module")
def ready(world):
    """The cucumber held down on the board by a_bot, the knife in b_bot's hand."""
    return _planned(world, ["pick a_bot cucumber tray", "place a_bot cucumber cutting_board",
                            "fixture a_bot cucumber cutting_board", "equip_tool b_bot knife knife_holder cucumber"])


def cutting(state):
    """The knife may touch the food and the board while it cuts (what the slice allows)."""
    return state.with_allowed("knife", "cucumber").with_allowed("knife", "cutting_board")


def ctx() -> SearchContext:
    return SearchContext.create(10.0, 10_000, 0)


def run(stage, state):
    return list(stage.expand(state, ctx()))


def poses(*pairs):
    """A pose source giving fixed (start, end, label) triples."""
    return lambda state, world: iter(pairs)


# ====================================================================== SkillPoses
def test_skill_poses_from_the_slice_source_start_above_and_end_below(world, ready):
    stage = SkillPoses("slice poses", world, ROBOT, slice_source(ROBOT, "knife", "cucumber"), OBJECTS, edit=cutting,
                       max_solutions=2)
    outcomes = run(stage, InterfaceState(ready))
    assert len(outcomes) == 2
    kin = world.kinematics(ROBOT)
    top = ready.object_pose("cucumber")[2, 3]
    for outcome in outcomes:
        q_start, q_end = outcome.state.prop("goal_q"), outcome.state.prop("skill_end_q")
        start, end = kin.fk(q_start), kin.fk(q_end)
        assert np.allclose(start[:2, 3], end[:2, 3], atol=1e-6) and start[2, 3] > end[2, 3] + 0.03  # straight down
        assert start[2, 3] > top  # the blade starts above the food
        assert world.is_free(ready.with_joints(ROBOT, q_start))  # the start configuration touches nothing
        assert outcome.state.prop("label").startswith("cut at") and not outcome.segments
        assert outcome.state.world is ready  # poses only: the arm has not moved
    assert outcomes[0].state.prop("label") != outcomes[1].state.prop("label")


def test_skill_poses_without_a_knife_in_hand_have_no_start_pose(world):
    stage = SkillPoses("slice poses", world, ROBOT, slice_source(ROBOT, "knife", "cucumber"), OBJECTS)
    assert run(stage, InterfaceState(initial_state(world.model))) == []
    (failure,) = stage.failures
    assert failure.kind == "skill_pose_infeasible" and failure.robot == ROBOT and failure.objects == OBJECTS
    assert failure.comment == "no start pose for the skill" and failure.stage_type == "SkillPoses"


def test_skill_start_out_of_reach(world, ready):
    far = from_xyz_yaw((1.5, 0.6, 0.9)) @ rot_x(math.pi)
    stage = SkillPoses("slice poses", world, ROBOT, poses((far, far, "beyond the bowl")), OBJECTS)
    assert run(stage, InterfaceState(ready)) == []
    (failure,) = stage.failures
    assert failure.kind == "skill_pose_infeasible" and failure.comment == f"start pose out of reach of {ROBOT} (beyond the bowl)"
    assert failure.objects == OBJECTS and failure.collisions == ()


def _a_start(world, ready):
    stage = SkillPoses("slice poses", world, ROBOT, slice_source(ROBOT, "knife", "cucumber"), OBJECTS, edit=cutting)
    return world.kinematics(ROBOT).fk(run(stage, InterfaceState(ready))[0].state.prop("goal_q"))


def test_skill_end_out_of_reach(world, ready):
    start = _a_start(world, ready)
    end = start.copy()
    end[0, 3] += 1.0
    stage = SkillPoses("slice poses", world, ROBOT, poses((start, end, "a metre long cut")), OBJECTS, edit=cutting)
    assert run(stage, InterfaceState(ready)) == []
    kinds = {f.kind for f in stage.failures}
    assert kinds == {"skill_pose_infeasible"}
    assert any(f.comment == f"end pose out of reach of {ROBOT} (a metre long cut)" for f in stage.failures)


def test_skill_motion_into_the_table_names_the_knife_and_the_table(world, ready):
    start = _a_start(world, ready)
    end = start.copy()
    end[2, 3] -= 0.15  # through the board into the table
    stage = SkillPoses("slice poses", world, ROBOT, poses((start, end, "too deep")), OBJECTS, edit=cutting)
    assert run(stage, InterfaceState(ready)) == []
    motions = [f for f in stage.failures if f.comment.startswith("skill motion:")]
    assert motions and all(f.collisions == (("knife", "table"),) for f in motions)
    assert all(f.comment.endswith("(too deep)") for f in motions)


def test_every_cut_on_the_tray_meets_the_arm_holding_the_food(world):
    # held down on the tray, the cucumber lies where b_bot's arm must cross a_bot's to cut it
    held = _planned(world, ["fixture a_bot cucumber tray", "equip_tool b_bot knife knife_holder cucumber"])
    stage = SkillPoses("slice poses", world, ROBOT, slice_source(ROBOT, "knife", "cucumber"), ("cucumber", "tray"),
                       edit=cutting)
    assert run(stage, InterfaceState(held)) == []
    assert stage.failures and {f.kind for f in stage.failures} == {"skill_pose_infeasible"}
    assert all(f.robot == ROBOT for f in stage.failures)
    assert any(body.startswith(HOLDER) for f in stage.failures for pair in f.collisions for body in pair)


# ====================================================================== ExecuteSkill
def _at_skill_start(world, ready):
    stage = SkillPoses("slice poses", world, ROBOT, slice_source(ROBOT, "knife", "cucumber"), OBJECTS, edit=cutting)
    chosen = run(stage, InterfaceState(ready))[0].state
    return chosen.with_world(ready.with_joints(ROBOT, chosen.prop("goal_q")))


def test_execute_skill_moves_to_the_skill_end_with_the_cutting_contacts(world, ready):
    state = _at_skill_start(world, ready)
    (outcome,) = run(ExecuteSkill("slice (learned skill)", world, ROBOT, edit=cutting), state)
    (seg,) = outcome.segments
    assert seg.kind == "skill" and seg.robot == ROBOT and len(seg.waypoints) == 2
    assert np.allclose(seg.waypoints[0], state.prop("goal_q")) and np.allclose(seg.waypoints[1], state.prop("skill_end_q"))
    assert ("cucumber", "knife") in seg.allowed and ("cutting_board", "knife") in seg.allowed
    assert np.allclose(outcome.state.world.joint_values(ROBOT), state.prop("skill_end_q"))
    assert outcome.state.world.joint_values(HOLDER).tolist() == ready.joint_values(HOLDER).tolist()


def test_execute_skill_without_the_cutting_contacts_collides_with_the_food(world, ready):
    stage = ExecuteSkill("slice (learned skill)", world, ROBOT)
    assert run(stage, _at_skill_start(world, ready)) == []
    (failure,) = stage.failures
    assert failure.kind == "collision" and failure.robot == ROBOT and failure.stage_type == "LearnedSkill"
    assert failure.collisions == (("cucumber", "knife"),) and failure.comment.endswith("(during the skill)")
