"""TAMP end to end on real Fast Downward, MuJoCo and OMPL: plans, dense collision checks, feedback."""

import numpy as np
import pytest

from vilain_tamp.motion.planners import interpolate
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.examples import example_problem_path
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.symbolic.problem import parse_problem, write_problem
from vilain_tamp.tamp.solve import TampBudget, realise_plan, solve
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.scene.examples import example_scene_path
from vilain_tamp.world.scene.io import load

DOMAIN = load_domain()


@pytest.fixture(scope="module")
def scene():
    return load(example_scene_path("slice_serve_cucumber"))


@pytest.fixture(scope="module")
def slice_serve(scene):
    text = example_problem_path("slice_and_serve").read_text()
    return solve(DOMAIN, text, scene, TampBudget(motion_time_s=30))


def test_slice_and_serve_solves_with_both_arms(slice_serve):
    assert slice_serve.success, slice_serve.feedback and slice_serve.feedback.render()
    plan = [str(s) for s in slice_serve.plan]
    assert any(s.startswith("(equip_tool b_bot knife") for s in plan)
    assert any(s.startswith("(fixture a_bot cucumber") for s in plan)
    assert plan[-1].startswith("(serve_food") and plan[-1].endswith("bowl)")
    movers = {seg.robot for seg in slice_serve.trajectories if seg.waypoints}
    assert movers == {"a_bot", "b_bot"}
    assert any(seg.kind == "skill" for seg in slice_serve.trajectories)
    assert slice_serve.stats.tp_attempts == 1 and slice_serve.stats.mp_attempts == 1


def test_trajectories_are_collision_free_when_densely_interpolated(slice_serve, scene):
    world = MotionWorld(build_model(scene))
    checked = 0
    for seg in slice_serve.trajectories:
        if not seg.waypoints:
            continue
        # re-check in a fresh checker on the scene the segment was planned in
        context = seg.context
        for a, b in zip(seg.waypoints, seg.waypoints[1:]):
            for q in interpolate(a, b, 0.005):
                state = context.with_joints(seg.robot, q)
                state = _rebind(state, world)
                assert world.is_free(state), (seg.stage_path, world.colliding_pairs(state))
                checked += 1
    assert checked > 500


def _rebind(state, world):
    """The same state on another compiled copy of the model (checks do not share MjData)."""
    from dataclasses import replace

    return replace(state, model=world.model, _cache={}) if state.model is not world.model else state


def test_a_bot_taking_the_knife_fails_with_reachability_feedback(scene):
    parsed = parse_problem(example_problem_path("slice_and_serve").read_text(), DOMAIN)
    problem = parsed.problem
    # forbid b_bot instead, so the planner must send a_bot for the knife
    init = {a for a in problem.init if a.predicate != "CanNotReach"} | {Atom("CanNotReach", ("b_bot", "knife", "knife_holder"))}
    problem = problem.with_init_removed(problem.init).with_init_added(init)
    result = solve(DOMAIN, write_problem(problem), scene, TampBudget(motion_time_s=20))
    assert not result.success
    fb = result.feedback
    assert fb.source == "motion" and fb.failed_action == "equip_tool"
    assert fb.robot == "a_bot" and fb.reason == "no_ik"
    assert "knife" in fb.objects and "knife_holder" in fb.objects
    assert "[FAILURE]" in fb.trace and "equip_tool a_bot knife knife_holder" in fb.trace
    assert "equip_tool_" in fb.summary and "ComputeIK" in fb.summary
    assert "a_bot" in fb.message and "knife" in fb.message and "reach" in fb.message
    # the search stopped at once: the knife never moved, so no earlier choice could help
    assert "cannot succeed whatever" in (fb.budget_exhausted or "")


def test_an_arm_cannot_take_what_the_other_arm_holds_down():
    # a_bot holds the apple down on the tray, then b_bot is sent to hold the same apple: the
    # step contradicts the world before any motion (it used to surface as an arm-arm collision)
    apple_scene = load(example_scene_path("pick_place_apple"))
    steps = [PlanStep("fixture", ("a_bot", "apple", "tray")), PlanStep("fixture", ("b_bot", "apple", "tray"))]
    result = realise_plan(steps, apple_scene, TampBudget(motion_time_s=20))
    assert not result.success
    fb = result.feedback
    assert fb.failed_step == 2 and fb.robot == "b_bot" and fb.reason == "state_mismatch"
    assert "held down by a_bot" in fb.message
    assert "cannot succeed whatever" in (fb.budget_exhausted or "")


def test_task_planner_failures_come_back_as_feedback(scene):
    bad = example_problem_path("slice_and_serve").read_text().replace("(HandEmpty a_bot)", "(HandEmtpy a_bot)")
    result = solve(DOMAIN, bad, scene)
    assert not result.success and result.feedback.source == "task_planner"
    assert result.feedback.kind == "invalid_problem"
    assert any(i.suggestion == "HandEmpty" for i in result.feedback.issues or ())
    unsolvable = solve(DOMAIN, example_problem_path("unsolvable").read_text(), scene)
    assert unsolvable.feedback.kind == "unsolvable" and unsolvable.stats.mp_attempts == 0


def test_plan_naming_an_object_the_scene_lacks_fails_in_grounding(scene):
    result = realise_plan([PlanStep("pick", ("a_bot", "tomato", "tray"))], scene)
    assert not result.success and result.feedback.kind == "unknown_object"
    assert result.feedback.objects == ("tomato",)


def test_same_inputs_same_plan(scene):
    text = example_problem_path("slice_and_serve").read_text()
    one = solve(DOMAIN, text, scene, TampBudget(seed=3))
    two = solve(DOMAIN, text, scene, TampBudget(seed=3))
    assert [str(s) for s in one.plan] == [str(s) for s in two.plan]
    assert len(one.trajectories) == len(two.trajectories)
    for x, y in zip(one.trajectories, two.trajectories):
        assert x.stage_path == y.stage_path
        assert np.allclose(np.array(x.waypoints), np.array(y.waypoints)) if x.waypoints else not y.waypoints
