"""One container per action of the cooking domain (motion/actions.py), each planned alone.

The slice-and-serve plan is realised on the real cucumber kitchen one step at a time: each
step's container is built with `build_action`/`build_plan` and planned from where the previous
step ended, so every action is checked on the situation it meets in a real plan. What it
yields must hold in the world (and survive the dense replay); where it cannot succeed, the
feedback must say which kind of failure, which arm and which objects.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from vilain_tamp.motion.actions import UnknownAction, build_action, build_plan
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.core import InterfaceState
from vilain_tamp.motion.feedback import motion_feedback
from vilain_tamp.motion.planning import plan_stages
from vilain_tamp.motion.validation import replay_solution
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import from_xyz_yaw, rot_x
from vilain_tamp.world.robots import GRIPPER_OPEN
from vilain_tamp.world.scene.examples import resolve_scene
from vilain_tamp.world.state import initial_state

DOWN = rot_x(math.pi)
PLAN = ["pick a_bot cucumber tray", "place a_bot cucumber cutting_board", "fixture a_bot cucumber cutting_board",
        "equip_tool b_bot knife knife_holder cucumber", "slice b_bot knife cucumber cutting_board",
        "clean_up a_bot cucumber", "serve_food a_bot cucumber cutting_board bowl"]


def ref(text: str, index: int = 1) -> StepRef:
    action, *args = text.split()
    return StepRef(index, action, tuple(args))


@pytest.fixture(scope="module")
def world():
    return MotionWorld(build_model(resolve_scene("slice_serve_cucumber")))


@pytest.fixture(scope="module")
def origin(world):
    return initial_state(world.model)


def realise(world, origin, step: StepRef, state):
    """Plan one step alone from `state`, as the TAMP layer plans a plan of one step."""
    root = build_plan([step], world, origin)
    result = plan_stages(root, InterfaceState(state), wall_clock_limit_s=20)
    feedback = None if result.success else motion_feedback(root, [step], result.budget_exhausted)
    return result, feedback


@pytest.fixture(scope="module")
def chain(world, origin):
    """action -> (step, the state it started from, its result), along the slice-and-serve plan."""
    done = {}
    state = origin
    for index, text in enumerate(PLAN, 1):
        step = ref(text, index)
        result, feedback = realise(world, origin, step, state)
        assert result.success, feedback and feedback.render()
        done[step.action] = (step, state, result)
        state = result.solution.state.world
    return done


def solved(world, chain, action):
    """The action's end state, after checking its segments: they are its own, and replay clean."""
    step, before, result = chain[action]
    segments = result.solution.segments
    assert segments and all(seg.stage_path[:2] == ("plan", f"{step.action}_{step.index}") for seg in segments)
    movers = {seg.robot for seg in segments if seg.waypoints}
    assert movers == {step.args[0]}  # only the step's arm moves
    other = next(r for r in world.model.robots if r != step.args[0])
    end = result.solution.state.world
    assert np.array_equal(end.joint_values(other), before.joint_values(other))
    report = replay_solution(world, before, list(segments), steps=[step])
    assert report.ok, [v.comment for v in report.violations]
    return end


def at_home(world, state, robot):
    return np.allclose(state.joint_values(robot), world.home(robot))


# ====================================================================== the containers
def test_every_domain_action_has_a_container_named_after_its_step(world):
    domain = load_domain()
    for index, action in enumerate(domain.actions, 1):
        arity = len(domain.action(action).params)
        step = StepRef(index, action, ("a_bot",) + ("x",) * (arity - 1))
        container = build_action(step, world)
        assert container.name == f"{action}_{index}" and container.step == step
        assert container.children, action
    with pytest.raises(UnknownAction):
        build_action(StepRef(1, "juggle", ("a_bot", "cucumber")), world)


# ====================================================================== each action, where it succeeds
def test_pick_holds_the_food_and_goes_home(world, chain):
    end = solved(world, chain, "pick")
    assert end.attached_to("cucumber") == "a_bot" and end.support_of("cucumber") is None
    assert end.gripper_opening("a_bot") < GRIPPER_OPEN and at_home(world, end, "a_bot")


def test_place_puts_the_food_inside_the_board(world, chain):
    end = solved(world, chain, "place")
    board = world.scene.location("cutting_board")
    assert end.attached_to("cucumber") is None and end.support_of("cucumber") == "cutting_board"
    assert board.contains_xy(*end.object_pose("cucumber")[:2, 3])
    assert end.gripper_opening("a_bot") == pytest.approx(GRIPPER_OPEN) and at_home(world, end, "a_bot")


def test_fixture_holds_the_food_down_and_stays(world, chain):
    end = solved(world, chain, "fixture")
    assert end.fixtured_by("cucumber") == "a_bot" and end.attached_to("cucumber") is None
    assert not at_home(world, end, "a_bot")  # the hand stays on the food
    _, before, _ = chain["fixture"]
    assert np.array_equal(end.object_pose("cucumber"), before.object_pose("cucumber"))  # held where it lay


def test_equip_tool_takes_the_knife_from_its_holder(world, chain):
    end = solved(world, chain, "equip_tool")
    assert end.attached_to("knife") == "b_bot" and at_home(world, end, "b_bot")


def test_unequip_tool_returns_the_knife_to_its_slot(world, chain, origin):
    _, _, equipped = chain["equip_tool"]
    holding = equipped.solution.state.world
    step = ref("unequip_tool b_bot knife knife_holder", 5)
    result, feedback = realise(world, origin, step, holding)
    assert result.success, feedback and feedback.render()
    end = result.solution.state.world
    assert end.attached_to("knife") is None and end.support_of("knife") == "knife_holder"
    assert np.allclose(end.object_pose("knife"), origin.object_pose("knife"), atol=1e-6)  # exactly where it came from
    assert replay_solution(world, holding, list(result.solution.segments), steps=[step]).ok


def test_slice_turns_the_food_into_slices_held_down(world, chain):
    end = solved(world, chain, "slice")
    slices = slices_name("cucumber")
    assert not end.is_present("cucumber") and end.is_present(slices)
    assert end.support_of(slices) == "cutting_board" and end.fixtured_by(slices) == "a_bot"
    _, _, result = chain["slice"]
    assert [seg.robot for seg in result.solution.segments if seg.kind == "skill"] == ["b_bot"]
    assert end.attached_to("knife") == "b_bot" and at_home(world, end, "b_bot")


def test_clean_up_lets_go_of_the_slices(world, chain):
    end = solved(world, chain, "clean_up")
    slices = slices_name("cucumber")
    assert end.fixtured_by(slices) is None and end.support_of(slices) == "cutting_board"
    assert end.gripper_opening("a_bot") == pytest.approx(GRIPPER_OPEN) and at_home(world, end, "a_bot")


def test_serve_food_moves_the_slices_into_the_bowl(world, chain):
    end = solved(world, chain, "serve_food")
    slices = slices_name("cucumber")
    assert end.support_of(slices) == "bowl" and end.attached_to(slices) is None
    assert world.scene.location("bowl").contains_xy(*end.object_pose(slices)[:2, 3])


# ====================================================================== each action, where it cannot
def failed(world, origin, text, state, index=1):
    result, feedback = realise(world, origin, ref(text, index), state)
    assert not result.success and result.solution is None
    assert feedback.failed_action == text.split()[0] and feedback.failed_step == index
    assert feedback.objects == tuple(text.split()[2:])
    return result, feedback


def test_pick_out_of_reach_is_no_ik_and_stops_the_search(world, origin):
    result, fb = failed(world, origin, "pick a_bot knife knife_holder", origin)
    assert fb.reason == "no_ik" and fb.robot == "a_bot"
    assert {f.kind for f in fb.failures} == {"no_ik"} and all(f.robot == "a_bot" for f in fb.failures)
    assert "cannot succeed whatever" in result.budget_exhausted  # the knife never moved: no earlier choice helps


def test_a_cucumber_longer_than_the_plate_is_placed_across_it(world, chain, origin):
    _, _, picked = chain["pick"]
    result, fb = realise(world, origin, ref("place a_bot cucumber plate"), picked.solution.state.world)
    assert result.success, fb and fb.render()
    end = result.solution.state.world
    assert end.support_of("cucumber") == "plate"


def test_place_where_the_food_comes_to_rest_nowhere_is_refused_before_any_motion(world, chain, origin):
    _, _, picked = chain["pick"]
    result, fb = failed(world, origin, "place a_bot cucumber bowl", picked.solution.state.world)
    assert fb.reason == "rests_on_rim" and fb.robot == "a_bot"
    (failure,) = fb.failures
    assert failure.objects == ("cucumber", "bowl") and failure.location == "bowl"
    assert failure.comment == "the cucumber rests on the rim of the bowl"
    assert failure.fit is not None and failure.fit.object_extent[0] == pytest.approx(0.21, abs=1e-3)
    assert "cannot succeed whatever" in result.budget_exhausted


def test_equip_tool_with_the_arm_that_cannot_reach_the_holder(world, origin):
    _, fb = failed(world, origin, "equip_tool a_bot knife knife_holder cucumber", origin)
    assert fb.reason == "no_ik" and fb.robot == "a_bot" and "reach the knife" in fb.message


def test_unequip_tool_into_a_blocked_slot_collides_with_what_blocks_it(world, chain, origin):
    _, _, equipped = chain["equip_tool"]
    holding = equipped.solution.state.world
    slot = origin.object_pose("knife")
    T = np.array(holding.object_pose("cucumber"))
    T[:3, 3] = (slot[0, 3], slot[1, 3], world.scene.location("knife_holder").surface_z + 0.0235)
    blocked = holding.with_object_pose("cucumber", T, on="knife_holder")  # the cucumber lies on the slot
    assert world.is_free(blocked)
    _, fb = failed(world, origin, "unequip_tool b_bot knife knife_holder", blocked)
    assert fb.reason == "collision" and fb.robot == "b_bot"
    assert "cucumber" in fb.collision and any(body.startswith("b_bot") for body in fb.collision)


def _free_b_bot_at(world, state, xyz, yaw=0.0):
    for q in world.kinematics("b_bot").ik(from_xyz_yaw(xyz, yaw) @ DOWN, world.home("b_bot")):
        moved = state.with_joints("b_bot", q)
        if world.is_free(moved):
            return moved
    raise AssertionError(f"b_bot has no free configuration at {xyz}")


def test_fixture_under_the_other_arm_collides_with_it(world, chain, origin):
    _, placed, _ = chain["fixture"]
    food = placed.object_pose("cucumber")[:3, 3]
    blocked = _free_b_bot_at(world, placed, food + (0.0, 0.0, 0.05), yaw=math.pi / 2)  # b_bot's hand over the food
    _, fb = failed(world, origin, "fixture a_bot cucumber cutting_board", blocked)
    assert fb.reason == "collision" and fb.robot == "a_bot"
    a, b = fb.collision
    assert a.startswith("a_bot") and b.startswith("b_bot")


def test_slice_of_a_food_held_on_the_tray_meets_the_holding_arm(world, origin):
    state = origin
    for index, text in enumerate(["fixture a_bot cucumber tray", "equip_tool b_bot knife knife_holder cucumber"], 1):
        result, _ = realise(world, origin, ref(text, index), state)
        state = result.solution.state.world
    _, fb = failed(world, origin, "slice b_bot knife cucumber tray", state, index=3)
    assert fb.reason == "skill_pose_infeasible" and fb.robot == "b_bot"
    assert any(body.startswith("a_bot") for body in fb.collision)
    assert "learned skill" in fb.message


def test_clean_up_under_the_other_arm_cannot_retreat(world, chain, origin):
    _, held, _ = chain["equip_tool"]  # a_bot holds the whole cucumber down, b_bot is at home
    tcp = held.tcp_pose("a_bot")[:3, 3]
    blocked = _free_b_bot_at(world, held, tcp + (-0.06, 0.052, 0.166), yaw=2.778)  # b_bot's hand above a_bot's
    _, fb = failed(world, origin, "clean_up a_bot cucumber", blocked)
    assert fb.reason == "cartesian_incomplete" and fb.robot == "a_bot"
    assert fb.collision[0].startswith("a_bot") and fb.collision[1].startswith("b_bot")
    assert "straight-line motion of a_bot" in fb.message


def test_serve_food_into_the_knife_holder_is_refused_by_physics_at_once(world, chain, origin):
    _, sliced, _ = chain["serve_food"]
    result, fb = failed(world, origin, "serve_food a_bot cucumber cutting_board knife_holder", sliced)
    # the slices would lie on the holder's walls, which carry only the knife in their slot
    assert fb.reason == "rests_on_rim" and fb.robot == "a_bot"
    assert "the cucumber slices rest on the rim of the knife_holder" in fb.message
    assert "cannot succeed whatever" in result.budget_exhausted
