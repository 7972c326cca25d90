"""Argument grounding (motion/arguments.py): a step's symbolic claims checked against real states."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import vilain_tamp
from vilain_tamp.motion.arguments import Mismatch, where
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.skills import check_step
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.scene.io import load
from vilain_tamp.world.state import initial_state

SLICE_SCENE = Path(vilain_tamp.__file__).parent / "data" / "benchmark" / "slice_food" / "01" / "scene.json"


@pytest.fixture(scope="module")
def scene():
    return load(SLICE_SCENE)


@pytest.fixture(scope="module")
def cache():
    return KitchenCache()


@pytest.fixture(scope="module")
def model(scene, cache):
    return cache.world(scene).model


@pytest.fixture()
def start(model, scene):
    return initial_state(model, scene)


def step(text: str) -> StepRef:
    action, *args = text.split()
    return StepRef(1, action, tuple(args))


def on_board(state, name="cucumber"):
    """`name` moved onto the cutting board (pose and support)."""
    board = state.model.scene.location("cutting_board")
    pose = np.array(state.object_pose(name))
    pose[:2, 3] = board.centre
    pose[2, 3] = board.surface_z + 0.0225
    return state.with_object_pose(name, pose, on="cutting_board")


def test_matching_steps_pass(start):
    assert check_step(step("pick a_bot cucumber tray"), start) is None
    assert check_step(step("equip_tool b_bot knife knife_holder cucumber"), start) is None
    held = start.attach("cucumber", "a_bot")
    assert check_step(step("place a_bot cucumber cutting_board"), held) is None
    board = on_board(start)
    assert check_step(step("fixture a_bot cucumber cutting_board"), board) is None
    ready = board.hold_down("cucumber", "a_bot").attach("knife", "b_bot")
    assert check_step(step("slice b_bot knife cucumber cutting_board"), ready) is None
    assert check_step(step("unequip_tool b_bot knife knife_holder"), ready) is None
    assert check_step(step("clean_up a_bot cucumber"), ready) is None


def test_pick_from_the_wrong_location(start):
    state = on_board(start)
    found = check_step(step("pick a_bot cucumber tray"), state)
    assert isinstance(found, Mismatch)
    assert "on cutting_board, not on tray" in found.sentence
    assert found.obj == "cucumber" and found.expected == "on tray" and found.actual == "on cutting_board"
    assert found.record().to_details() == {"object": "cucumber", "expected": "on tray", "actual": "on cutting_board",
                                           "expected_on": "tray", "actual_on": "cutting_board"}
    assert check_step(step("pick a_bot cucumber cutting_board"), state) is None


def test_taking_what_the_other_arm_holds_down(start):
    held_down = on_board(start).hold_down("cucumber", "a_bot")
    found = check_step(step("pick b_bot cucumber cutting_board"), held_down)
    assert found is not None and "held down by a_bot" in found.sentence
    assert found.actual == "fixtured by a_bot"
    found = check_step(step("fixture b_bot cucumber cutting_board"), held_down)
    assert found is not None and "held down by a_bot" in found.sentence


def test_taking_what_an_arm_holds(start):
    held = start.attach("cucumber", "a_bot")
    found = check_step(step("pick b_bot cucumber tray"), held)
    assert found is not None and "held by a_bot" in found.sentence and found.actual == "held by a_bot"


def test_pick_with_a_busy_hand(start):
    busy = start.attach("knife", "a_bot")
    found = check_step(step("pick a_bot cucumber tray"), busy)
    assert found is not None and found.obj == "a_bot" and "knife" in found.sentence
    fixturing = on_board(start).hold_down("cucumber", "b_bot")
    found = check_step(step("equip_tool b_bot knife knife_holder cucumber"), fixturing)
    assert found is not None and "cucumber" in found.sentence and "not empty" in found.sentence


def test_place_without_holding(start):
    found = check_step(step("place a_bot cucumber plate"), start)
    assert found is not None
    assert found.expected == "held by a_bot" and found.actual == "on tray"
    assert "a_bot does not hold the cucumber" in found.sentence
    # held, but by the other arm
    found = check_step(step("place a_bot cucumber plate"), start.attach("cucumber", "b_bot"))
    assert found is not None and "held by b_bot" in found.sentence


def test_slice_without_the_knife(start):
    fixed = on_board(start).hold_down("cucumber", "a_bot")
    found = check_step(step("slice b_bot knife cucumber cutting_board"), fixed)
    assert found is not None and found.obj == "knife"
    assert "b_bot does not hold the knife" in found.sentence and "on knife_holder" in found.sentence


def test_slice_without_the_food_held_down(start):
    armed = on_board(start).attach("knife", "b_bot")
    found = check_step(step("slice b_bot knife cucumber cutting_board"), armed)
    assert found is not None and found.obj == "cucumber"
    assert "no arm holds it down" in found.sentence
    # food not even on the workspace
    found = check_step(step("slice b_bot knife cucumber cutting_board"), start.attach("knife", "b_bot"))
    assert found is not None and "on tray, not on cutting_board" in found.sentence


def test_slice_with_the_food_held_down_by_the_slicing_arm(start):
    # (the state is inconsistent on purpose: b_bot both holds the knife and fixtures the food)
    state = on_board(start).attach("knife", "b_bot").hold_down("cucumber", "b_bot")
    found = check_step(step("slice b_bot knife cucumber cutting_board"), state)
    assert found is not None and "b_bot itself holds the cucumber down" in found.sentence


def test_serve_before_slicing_and_after(start):
    found = check_step(step("serve_food a_bot cucumber cutting_board bowl"), on_board(start))
    assert found is not None and "has not been sliced" in found.sentence
    pose = np.array(on_board(start).object_pose("cucumber"))
    sliced = on_board(start).remove_object("cucumber").add_object(slices_name("cucumber"), pose, on="cutting_board")
    assert check_step(step("serve_food a_bot cucumber cutting_board bowl"), sliced) is None
    found = check_step(step("serve_food a_bot cucumber tray bowl"), sliced)
    assert found is not None and "on cutting_board, not on tray" in found.sentence


def test_clean_up_without_holding_down(start):
    found = check_step(step("clean_up a_bot cucumber"), on_board(start))
    assert found is not None and "a_bot does not hold the cucumber down" in found.sentence


def test_where_in_words(start):
    assert where(start, "cucumber") == "on tray"
    assert where(start.attach("cucumber", "b_bot"), "cucumber") == "held by b_bot"
    assert where(start, "cucumber_slices") == "not in the scene"
    assert where(start.hold_down("cucumber", "a_bot"), "cucumber") == "on tray, fixtured by a_bot"


def test_the_check_stage_fails_the_plan_before_any_motion(scene, cache, model):
    """realise_plan on a plan whose first step contradicts the scene: state_mismatch at step 1."""
    steps = [PlanStep("fixture", ("a_bot", "cucumber", "cutting_board"))]
    result = realise_plan(steps, scene, TampBudget(motion_time_s=10), cache=cache)
    assert not result.success
    fb = result.feedback
    assert fb.reason == "state_mismatch" and fb.failed_step == 1 and fb.robot == "a_bot"
    assert "on tray, not on cutting_board" in fb.message
    # from a start state where the cucumber is on the board, a pick from the tray fails the same way
    start = on_board(initial_state(model, scene))
    result = realise_plan([PlanStep("pick", ("a_bot", "cucumber", "tray"))], scene, TampBudget(motion_time_s=10),
                          start=start, cache=cache)
    assert not result.success and result.feedback.reason == "state_mismatch"
    assert "on cutting_board, not on tray" in result.feedback.message
