"""Verification that can be trusted: the five wrong plans the motion level used to accept.

Each test rebuilds one case from the verification issue on real MuJoCo, OMPL and Fast Downward
and checks that it now fails with the right failure kind and a message that says why.
"""

import itertools
from dataclasses import replace

import numpy as np
import pytest

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.contract.measures import StateMismatch
from vilain_tamp.motion.core import InterfaceState, SearchContext
from vilain_tamp.motion.planners import first_invalid
from vilain_tamp.motion.stages import ModifyScene
from vilain_tamp.motion.validation import replay_solution
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.domain import load_domain
from vilain_tamp.symbolic.logic import Atom
from vilain_tamp.symbolic.plans import PlanStep
from vilain_tamp.symbolic.problem import write_problem
from vilain_tamp.tamp.solve import KitchenCache, TampBudget, realise_plan, solve
from vilain_tamp.world.events import apply_events
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.pose import from_rotation
from vilain_tamp.world.scene.types import Fixture, Pose
from vilain_tamp.world.state import initial_state

DOMAIN = load_domain()
BUDGET = TampBudget(motion_time_s=20)


def test_a_carrot_rests_on_the_rim_of_the_small_bowl():
    scene = load_problem("slice_food", 2).scene()  # a 17 cm carrot on the tray, a 16 cm bowl
    steps = [PlanStep("pick", ("a_bot", "carrot", "tray")), PlanStep("place", ("a_bot", "carrot", "bowl"))]
    result = realise_plan(steps, scene, BUDGET)
    assert not result.success
    fb = result.feedback
    assert fb.failed_step == 2 and fb.reason == "rests_on_rim"
    assert "the carrot rests on the rim of the bowl; another location must be used" in fb.message
    record = next(f for f in fb.failures if f.kind == "rests_on_rim")
    assert record.fit is not None and record.fit.object_extent[0] == pytest.approx(0.17, abs=1e-3)
    # the size cannot change with earlier choices: the search stops at once
    assert "cannot succeed whatever" in (fb.budget_exhausted or "")


def _knife_in_hand():
    """b_bot holding the knife at home, as a real equip_tool leaves it (segments replayed)."""
    scene = load_problem("slice_food", 1).scene()
    cache = KitchenCache()
    equip = realise_plan([PlanStep("equip_tool", ("b_bot", "knife", "knife_holder", "cucumber"))], scene, BUDGET,
                         cache=cache)
    assert equip.success, equip.feedback and equip.feedback.render()
    return scene, equip.trajectories


def _blade_corner_step(world: MotionWorld, state):
    """A joint step of at most 0.03 rad per joint (one check interval under the old rule) that
    moves a corner of the blade farthest across the blade's plane; returns q0, q1 and the
    corner's world position halfway."""
    m = world.model.mj
    blade = max(world.model.geoms_of("knife"), key=lambda g: m.geom_size[g][0] / max(m.geom_size[g][1], 1e-9))
    half = m.geom_size[blade]

    def corners(q):
        d = world.checker.load(state.with_joints("b_bot", q))
        R, c = d.geom_xmat[blade].reshape(3, 3), d.geom_xpos[blade]
        return np.array([c + R @ (np.array(s) * half) for s in itertools.product((-1, 1), repeat=3)]), R[:, 1]

    q0 = np.array(state.joint_values("b_bot"))
    best = None
    for signs in itertools.product((-1.0, 1.0), repeat=6):
        q1 = q0 + 0.0299 * np.array(signs)
        a, normal = corners(q0)
        b, _ = corners(q1)
        across = np.abs((b - a) @ normal)
        k = int(np.argmax(across))
        if best is None or across[k] > best[0]:
            best = (across[k], q1, k)
    across, q1, k = best
    mid, _ = corners((q0 + q1) / 2)
    inward = mid.mean(axis=0) - mid[k]  # 2 mm into the blade, so the blade crosses the cube's middle
    point = mid[k] + 0.002 * inward / np.linalg.norm(inward)
    return q0, q1, point, across


def test_a_6mm_obstacle_between_two_former_check_points_is_found():
    scene, segments = _knife_in_hand()
    world = MotionWorld(build_model(scene))
    state = replay_solution(world, initial_state(world.model, scene), segments).end
    q0, q1, point, across = _blade_corner_step(world, state)
    assert across > 0.02  # the blade moves more than 2 cm across its plane in one former step
    cube = Fixture("crumb", "box", (0.006, 0.006, 0.006), Pose(tuple(float(v) for v in point), 0.0), (0.9, 0.1, 0.1, 1.0))
    scene2 = replace(scene, fixtures=scene.fixtures + (cube,))
    world2 = MotionWorld(build_model(scene2))
    state2 = initial_state(world2.model, scene2)
    for seg in segments:  # the same grasp of the knife in the model with the cube
        state2 = apply_events(state2, seg.events)
        if seg.waypoints:
            state2 = state2.with_joints(seg.robot, seg.waypoints[-1])
    assert world2.is_free(state2.with_joints("b_bot", q0)) and world2.is_free(state2.with_joints("b_bot", q1))
    # the former rule (0.03 rad of the largest joint move) checked only the two ends
    assert first_invalid([q0, q1], world2.validity(state2, "b_bot"), 0.03) is None
    hit = world2.first_collision(state2, "b_bot", [q0, q1])
    assert hit is not None
    assert any("crumb" in pair and "knife" in pair for pair in hit[1]), hit[1]


def test_a_collision_caused_by_a_scene_change_is_reported_at_that_stage():
    # a_bot's open gripper straddles the tray's wall; closing it drives the fingers into the wall
    scene = load_problem("pick_and_place", 1).scene()
    world = MotionWorld(build_model(scene))
    state = initial_state(world.model, scene)
    tray = scene.location("tray")
    x = tray.centre[0] + tray.size[0] / 2 - 0.006  # the middle of the far wall (12 mm thick)
    tcp = from_rotation(np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]), (x, 0.0, tray.top_z + 0.004))
    q = next(q for q in world.kinematics("a_bot").ik(tcp, q_ref=world.home("a_bot"))
             if world.is_free(state.with_joints("a_bot", q)))
    open_state = state.with_joints("a_bot", q)
    close = ModifyScene("close gripper", lambda s: s.with_gripper("a_bot", 0.0), world, "a_bot", kind="gripper")
    outcomes = list(close.expand(InterfaceState(open_state), SearchContext.create(5.0, 100, 0)))
    assert outcomes == []
    failure = close.failures[0]
    assert failure.kind == "collision" and failure.stage_path == ("close gripper",)
    assert any("tray_wall" in pair and any(p.startswith("a_bot_") and "finger" in p for p in pair)
               for pair in failure.collisions), failure.collisions
    assert "after close gripper" in failure.comment


def test_a_pick_from_where_the_object_is_not_is_a_state_mismatch():
    # the revised problem says the cucumber is on the tray; it lies on the cutting board
    bench = load_problem("slice_food", 5)
    scene = bench.scene()
    problem = bench.ground_truth(DOMAIN)
    wrong = problem.with_init_removed({Atom("At", ("cucumber", "cutting_board")), Atom("isNotFree", ("cutting_board",))})
    wrong = wrong.with_init_added({Atom("At", ("cucumber", "tray")), Atom("isNotFree", ("tray",))})
    result = realise_plan([PlanStep("pick", ("a_bot", "cucumber", "tray"))], scene, BUDGET)
    assert not result.success
    fb = result.feedback
    assert fb.reason == "state_mismatch" and fb.failed_step == 1
    assert "the cucumber is on cutting_board, not on tray" in fb.message
    record = next(f for f in fb.failures if f.kind == "state_mismatch")
    assert record.mismatch == StateMismatch("cucumber", "on tray", "on cutting_board", expected_on="tray",
                                            actual_on="cutting_board")
    # through solve(): a plan from the contradicting problem is refused the same way
    solved = solve(DOMAIN, write_problem(wrong), scene, BUDGET)
    assert not solved.success
    assert solved.feedback.reason == "state_mismatch"
    assert "on cutting_board, not on tray" in solved.feedback.message


def test_an_arm_cannot_pick_the_carrot_the_other_arm_holds_down():
    scene = load_problem("slice_food", 2).scene()
    steps = [PlanStep("pick", ("a_bot", "carrot", "tray")), PlanStep("place", ("a_bot", "carrot", "cutting_board")),
             PlanStep("fixture", ("a_bot", "carrot", "cutting_board")),
             PlanStep("pick", ("b_bot", "carrot", "cutting_board"))]
    result = realise_plan(steps, scene, BUDGET)
    assert not result.success
    fb = result.feedback
    assert fb.failed_step == 4 and fb.reason == "state_mismatch" and fb.robot == "b_bot"
    assert "held down by a_bot" in fb.message


def test_a_round_item_fits_a_round_location_by_its_radius_not_its_box():
    from vilain_tamp.motion.room import footprint_at

    scene = load_problem("pick_and_place", 2).scene()  # a tomato and the bowl
    tomato, bowl = scene.item("tomato"), scene.location("bowl")
    outline = footprint_at(tomato, (*bowl.centre, 0.8), 0.0)
    radius = np.hypot(*(outline - np.asarray(bowl.centre)).T)
    assert np.allclose(radius, tomato.size[0] / 2)  # a circle, not the box's corners
    assert bowl.fits(outline)


def test_a_location_named_as_the_object_is_not_called_missing():
    scene = load_problem("pick_and_place", 1).scene()
    result = realise_plan([PlanStep("pick", ("a_bot", "tray", "apple"))], scene, BUDGET)
    fb = result.feedback
    assert fb.reason == "state_mismatch" and "the tray is not a movable object" in fb.message
    record = next(f for f in fb.failures if f.kind == "state_mismatch")
    assert record.mismatch is not None and record.mismatch.present
