"""The motion level writes failures in symbols: each stage's phase, what colliding bodies are.

The reviser and the search rules decide on these (`Failure.phase`, `Failure.parts`,
`Failure.location`), so here they are checked against the stage tree the cooking skills build
and the bodies of a real kitchen model.
"""

from __future__ import annotations

import numpy as np

from vilain_tamp.benchmark.dataset import load_problem
from vilain_tamp.contract import Part, Phase
from vilain_tamp.motion.actions import build_plan
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.core import InterfaceState
from vilain_tamp.motion.stages import JointInterpolation
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model.kitchen import build_model
from vilain_tamp.world.state import initial_state

SERVE = StepRef(1, "serve_food", ("b_bot", "cucumber", "cutting_board", "bowl"))


def _kitchen() -> MotionWorld:
    return MotionWorld(build_model(load_problem("slice_and_serve", 1).scene()))


def test_every_stage_of_serving_has_the_phase_of_its_half() -> None:
    world = _kitchen()
    (action,) = build_plan([SERVE], world, initial_state(world.model, world.scene)).children
    top = {stage.name: stage.action_phase for stage in action.children}
    assert top["check arguments"] is Phase.CHECK and top["check fit"] is Phase.CHECK
    assert top["grasp_serve_food_1"] is Phase.GRASP and top["place_serve_food_1"] is Phase.PLACE
    assert (top["move to pre-grasp"], top["approach object"]) == (Phase.APPROACH, Phase.APPROACH)
    assert (top["close gripper and attach"], top["lift object"]) == (Phase.GRIP, Phase.LIFT)
    assert (top["move to pre-place"], top["lower object"], top["release object"]) == (Phase.LOWER,) * 2 + (Phase.RELEASE,)
    assert (top["retreat"], top["return home"]) == (Phase.RETREAT, Phase.HOME)
    # a stage deep inside takes the phase of the part of the action it is in
    assert all(stage.action_phase is top[child.name] for child in action.children for stage in child.walk())
    halves = {phase.half for phase in top.values()}
    assert halves == {Phase.GRASP, Phase.PLACE, None}


def test_the_world_names_a_colliding_body_in_symbols() -> None:
    world = _kitchen()
    assert world.part("a_bot_wrist_3_link") == Part(robot="a_bot")
    assert world.part("bowl_wall") == Part(location="bowl", wall=True)
    assert world.part("bowl") == Part(location="bowl")
    assert world.part("cucumber_slices") == Part(item="cucumber")
    assert world.part("knife") == Part(item="knife")
    assert world.part("table") == Part()


def test_a_collision_failure_carries_its_parts_and_the_wall_s_location() -> None:
    """A straight joint path into the bowl's wall: the failure names the arm and the bowl's wall."""
    world = _kitchen()
    state = initial_state(world.model, world.scene)
    stage = JointInterpolation("interpolate", world, "a_bot", "goal_q")
    stage.phase = Phase.LOWER
    hit = None
    for q in world.kinematics("a_bot").ik(_above(world, "bowl"), q_ref=state.joint_values("a_bot")):
        pairs = world.colliding_pairs(state.with_joints("a_bot", q))
        if any(world.part(body).wall for pair in pairs for body in pair):
            hit = q
            break
    assert hit is not None
    list(stage._expand(InterfaceState(state, {"goal_q": hit}), None))
    (failure,) = stage.failures
    assert failure.phase is Phase.LOWER and failure.config is not None and len(failure.config) == 6
    assert failure.parts == world.parts(failure.collisions[0])
    assert failure.location == "bowl"


def _above(world: MotionWorld, location: str) -> np.ndarray:
    """A TCP pose pointing down, its fingers at the height of the location's rim."""
    loc = world.scene.location(location)
    tcp = np.diag([1.0, -1.0, -1.0, 1.0])
    tcp[:3, 3] = (loc.centre[0] + loc.size[0] / 2, loc.centre[1], loc.surface_z + 0.02)
    return tcp


def test_every_segment_says_which_plan_step_it_realises() -> None:
    """`Segment.step`, set by the action container, and kept when a solution is read back."""
    from vilain_tamp.pipeline.solution import read_solution, solution_document
    from vilain_tamp.symbolic.plans import PlanStep
    from vilain_tamp.tamp.solve import KitchenCache, realise_plan
    from vilain_tamp.world.scene.examples import resolve_scene

    scene, cache = resolve_scene("pick_place_apple"), KitchenCache()
    plan = [PlanStep("pick", ("a_bot", "apple", "tray")), PlanStep("place", ("a_bot", "apple", "plate"))]
    result = realise_plan(plan, scene, cache=cache)
    assert result.success
    steps = [segment.step for segment in result.trajectories]
    assert steps == sorted(steps) and set(steps) == {1, 2}
    document = solution_document(result.plan, result.trajectories, cache.world(scene).model)
    again = read_solution(document)
    assert [segment.step for segment in again.segments] == steps
