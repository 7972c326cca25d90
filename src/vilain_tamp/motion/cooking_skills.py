"""The cooking domain's eight actions, each declared once as a `SkillSpec`.

For every action: the stages of its container (paper IV-B: a serial container of grasp
generation, IK, trajectory planning and collision checking per symbolic action), what its
arguments must agree with in the world, the feedback phrase, the argument pairs a reach
failure implicates, and its execution class (paper V-D: slicing is the one environment-altering
learned skill; everything else is a trackable motion).
"""

from __future__ import annotations

import math

import numpy as np

from vilain_tamp.contract.failures import Phase
from vilain_tamp.contract.skills import ExecutionClass, Role
from vilain_tamp.motion.action_phases import (
    RETREAT,
    allow_fingers,
    chain,
    close_and_attach,
    forbid_fingers,
    grasp_phase,
    grip_width,
    in_phase,
    lift,
    place_phase,
    return_home,
    up_from_here,
)
from vilain_tamp.motion.arguments import Mismatch, first_of, fixtured_by_other, free_on, hand_empty, holds, where
from vilain_tamp.motion.containers import StepRef
from vilain_tamp.motion.core import Stage
from vilain_tamp.motion.pose_sources import slice_source
from vilain_tamp.motion.skill_spec import SkillSpec
from vilain_tamp.motion.skill_stages import ExecuteSkill, SkillPoses
from vilain_tamp.motion.stages import ModifyScene, MoveCartesian, transit
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.pose import rot_z
from vilain_tamp.world.robots import GRIPPER_OPEN
from vilain_tamp.world.state import WorldState

__all__ = ["COOKING_SKILLS"]


def _label(step: StepRef) -> str:
    return f"{step.action}_{step.index}"


# ------------------------------------------------------------------ taking and putting down
def _pick(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, obj, loc = step.args
    objects = (obj, loc)
    stages = grasp_phase(_label(step), world, robot, obj, objects) + [close_and_attach(world, robot, obj)]
    return stages + lift(world, robot, obj, loc, objects) + [return_home(world, robot)]


def _place(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, obj, loc = step.args
    return place_phase(_label(step), world, robot, obj, loc, (obj, loc)) + [return_home(world, robot)]


def _equip_tool(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, tool, holder, _food = step.args
    objects = (tool, holder)
    stages = grasp_phase(_label(step), world, robot, tool, objects, offsets=(0.0, 0.2, -0.2))
    return stages + [close_and_attach(world, robot, tool)] + lift(world, robot, tool, holder, objects) + [return_home(world, robot)]


def _unequip_tool(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, tool, holder = step.args
    scene = world.scene
    slot = scene.item(tool).pose.matrix() if scene.has(tool) and scene.item(tool).on == holder else None
    return place_phase(_label(step), world, robot, tool, holder, (tool, holder), exact_pose=slot) + [return_home(world, robot)]


def _take_check(step: StepRef, state: WorldState) -> Mismatch | None:
    robot, obj, loc = step.args[:3]
    return first_of(lambda: free_on(state, obj, loc, robot), lambda: hand_empty(state, robot))


def _holds_check(step: StepRef, state: WorldState) -> Mismatch | None:
    return holds(state, step.args[0], step.args[1])


# ------------------------------------------------------------------ slicing with two arms
def _fixture(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, food, ws = step.args
    stages = grasp_phase(_label(step), world, robot, food, (food, ws), offsets=(0.3, -0.3, 0.2, -0.2), near_side=True)

    def hold(state: WorldState) -> WorldState:
        state = allow_fingers(world, robot, food)(state.with_gripper(robot, grip_width(world, state, food, robot)))
        return state.hold_down(food, robot)

    return stages + in_phase(Phase.GRIP, ModifyScene("close gripper (hold down)", hold, world, robot, kind="gripper"))


def _slice(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, tool, food, ws = step.args
    objects = (food, ws)
    cutting = chain(lambda s: s.with_allowed(tool, food), lambda s: s.with_allowed(tool, ws))

    def into_slices(state: WorldState) -> WorldState:
        pose = state.object_pose(food)
        slices = slices_name(food)
        thickness = world.model.objects[slices].size[2]
        T = np.eye(4)
        T[:3, :3] = rot_z(math.atan2(pose[1, 0], pose[0, 0]))[:3, :3]
        T[:3, 3] = (pose[0, 3], pose[1, 3], world.support_surface(state, food) + thickness / 2 + 0.001)
        support = state.support_of(food) or ws
        holder = state.fixtured_by(food)
        state = state.remove_object(food).add_object(slices, T, on=support)
        if holder is not None:  # the fixturing arm now holds the slices down until clean_up
            state = state.hold_down(slices, holder)
        state = state.with_allowed(tool, slices)
        for other in world.model.robots:
            if other != robot:
                state = allow_fingers(world, other, slices)(state)
        return state

    forget = chain(lambda s: s.without_allowed(tool, food), lambda s: s.without_allowed(tool, ws),
                   lambda s: s.without_allowed(tool, slices_name(food)))
    return in_phase(
        Phase.SKILL,
        SkillPoses(f"slice poses {_label(step)}", world, robot, slice_source(robot, tool, food), objects, edit=cutting),
        transit("move to skill start", world, robot, "goal_q"),
        ExecuteSkill("slice (learned skill)", world, robot, edit=cutting),
        ModifyScene("food becomes slices", into_slices, world, robot),
    ) + in_phase(
        Phase.RETREAT,
        MoveCartesian("retreat", world, robot, up_from_here(world, robot, RETREAT), objects),
        ModifyScene("forget cutting contact", forget, world, robot),
    ) + [return_home(world, robot)]


def _clean_up(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, food = step.args
    held = slices_name(food)

    def release(state: WorldState) -> WorldState:
        return state.release_hold(held).release_hold(food).with_gripper(robot, GRIPPER_OPEN)

    def forget(state: WorldState) -> WorldState:
        return forbid_fingers(world, robot, held if state.is_present(held) else food)(state)

    return in_phase(Phase.RELEASE, ModifyScene("open gripper", release, world, robot, kind="gripper")) + in_phase(
        Phase.RETREAT,
        MoveCartesian("retreat", world, robot, up_from_here(world, robot, RETREAT), (food,)),
        ModifyScene("forget contact", forget, world, robot),
    ) + [return_home(world, robot)]


def _slice_check(step: StepRef, state: WorldState) -> Mismatch | None:
    robot, tool, food, ws = step.args
    return first_of(lambda: holds(state, robot, tool), lambda: fixtured_by_other(state, robot, food, ws))


def _clean_up_check(step: StepRef, state: WorldState) -> Mismatch | None:
    robot, food = step.args
    if any(state.fixtured_by(name) == robot for name in (food, slices_name(food))):
        return None
    actual = where(state, slices_name(food) if state.is_present(slices_name(food)) else food)
    return Mismatch(food, f"fixtured by {robot}", actual, f"{robot} does not hold the {food} down: it is {actual}")


# ------------------------------------------------------------------ serving
def _serve_food(step: StepRef, world: MotionWorld) -> list[Stage]:
    robot, food, src, dst = step.args
    slices = slices_name(food)
    stages = grasp_phase(_label(step), world, robot, slices, (food, src), offsets=(0.0,))
    stages += [close_and_attach(world, robot, slices)] + lift(world, robot, slices, src, (food, src))
    return stages + place_phase(_label(step), world, robot, slices, dst, (food, dst)) + [return_home(world, robot)]


def _serve_check(step: StepRef, state: WorldState) -> Mismatch | None:
    robot, food, src, _dst = step.args
    slices = slices_name(food)
    if not state.is_present(slices):
        return Mismatch(food, "sliced", where(state, food), f"the {food} has not been sliced: it is {where(state, food)}")
    return first_of(lambda: free_on(state, slices, src, robot), lambda: hand_empty(state, robot))


#: serve_food grasps at its source and places at its destination: which to blame first depends
#: on the half of the action that failed (interpreter/rules/revision/reach.py)
_SERVE_GRASP_FIRST = ((1, 2), (1, 3))
_SERVE_PLACE_FIRST = ((1, 3), (1, 2))

COOKING_SKILLS: tuple[SkillSpec, ...] = (
    SkillSpec("pick", ("robot", "object", "location"), _pick, "pick the {1} from the {2}", type_name="Pick",
              implicated=((1, 2),), check_arguments=_take_check, grasps=1),
    SkillSpec("place", ("robot", "object", "location"), _place, "place the {1} at the {2}", type_name="Place",
              implicated=((1, 2),), check_arguments=_holds_check),
    SkillSpec("equip_tool", ("robot", "tool", "holder", "food"), _equip_tool, "equip the {1} from the {2}",
              type_name="Pick", implicated=((1, 2),), check_arguments=_take_check, grasps=1),
    SkillSpec("unequip_tool", ("robot", "tool", "holder"), _unequip_tool, "return the {1} to the {2}",
              type_name="Place", implicated=((1, 2),), check_arguments=_holds_check),
    SkillSpec("fixture", ("robot", "food", "workspace"), _fixture, "fixture the {1} on the {2}", type_name="Fixture",
              implicated=((1, 2),), check_arguments=_take_check, role=Role.HOLD),
    SkillSpec("slice", ("robot", "tool", "food", "workspace"), _slice, "slice the {2} on the {3} with the {1}",
              execution=ExecutionClass.SKILL, type_name="Slice", implicated=((2, 3),), check_arguments=_slice_check,
              cuts=(1, 2), cut_on=3, role=Role.CUT),
    SkillSpec("clean_up", ("robot", "food"), _clean_up, "release the {1}", type_name="CleanUp",
              check_arguments=_clean_up_check),
    SkillSpec("serve_food", ("robot", "food", "from", "to"), _serve_food, "serve the {1} from the {2} to the {3}",
              type_name="ServeFood", implicated=_SERVE_PLACE_FIRST, check_arguments=_serve_check,
              implicated_by_phase={Phase.GRASP: _SERVE_GRASP_FIRST, Phase.PLACE: _SERVE_PLACE_FIRST},
              places_after_grasp=True),
)
