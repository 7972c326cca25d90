"""The phases actions are made of: grasping, placing, lifting, going home, and the scene edits
between them (paper IV-B: grasp generation, IK, trajectory planning and collision checking).

The cooking skills (motion/cooking_skills.py) are built from these, and so can a skill a user
declares: each function returns stages, named as MoveIt Task Constructor names them
(`grasp_<action>_<i>` is a SimpleGrasp, `place_<action>_<i>` a SimplePlace) so the feedback tree
reads like the paper's. Names are for people: each stage is also given its `Phase` here
(`in_phase`), and that is what every failure carries and what the search rules and the reviser
read.
"""

from __future__ import annotations

import math
from typing import Callable

import numpy as np

from vilain_tamp.contract.failures import Phase
from vilain_tamp.motion.containers import Fallbacks, Serial
from vilain_tamp.motion.core import FunctionStage, InterfaceState, Outcome, Stage
from vilain_tamp.motion.grasps import is_elongated
from vilain_tamp.motion.pose_sources import fit_check, grasp_source, place_source
from vilain_tamp.motion.stages import ComputeIK, GeneratePoses, ModifyScene, MoveCartesian, transit
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.world.robots import FINGER_DEPTH, GRIPPER_OPEN
from vilain_tamp.world.state import WorldState

__all__ = [
    "APPROACH", "LIFT", "RELEASE_GAP", "RETREAT", "allow_fingers", "chain", "close_and_attach", "finger_links",
    "forbid_fingers", "grasp_phase", "grip_width", "in_phase", "lift", "move_from_here", "open_by", "place_phase",
    "return_home", "stay", "to_target", "up_from_here",
]

APPROACH = 0.08  # m, pre-grasp distance along the approach axis
LIFT = 0.10  # m, straight up after a grasp
RETREAT = 0.10  # m, straight up after releasing
RELEASE_GAP = 0.02  # m, how much wider than the grip the fingers open to let go


# ------------------------------------------------------------------ scene edits
def finger_links(world: MotionWorld, robot: str) -> tuple[str, ...]:
    """The links of `robot`'s fingers (the bodies that may touch what it grasps)."""
    return world.model.gripper_links(robot)


def allow_fingers(world: MotionWorld, robot: str, obj: str) -> Callable[[WorldState], WorldState]:
    """A scene edit that lets `robot`'s fingers touch `obj` (while grasping or releasing it)."""
    def edit(state: WorldState) -> WorldState:
        for link in finger_links(world, robot):
            state = state.with_allowed(obj, link)
        return state
    return edit


def forbid_fingers(world: MotionWorld, robot: str, obj: str) -> Callable[[WorldState], WorldState]:
    """The edit that undoes `allow_fingers`."""
    def edit(state: WorldState) -> WorldState:
        for link in finger_links(world, robot):
            state = state.without_allowed(obj, link)
        return state
    return edit


def grip_width(world: MotionWorld, state: WorldState, obj: str, robot: str) -> float:
    """How far the fingers close on `obj` (2 mm of squeeze): its width across, or for a round item
    held off its middle the chord where the pads' inner edge meets it (the TCP's offset from the
    middle along its depth axis, less half the pads' depth; as `top_grasps` computes it)."""
    item = world.item_now(state, obj)
    across = min(item.size[0], item.size[1])
    if not is_elongated(item):
        tcp = state.tcp_pose(robot)
        offset = abs(float(np.dot(tcp[:3, 3] - np.asarray(item.pose.xyz), tcp[:3, 0])))
        inner = max(0.0, offset - FINGER_DEPTH / 2)
        across = 2 * math.sqrt(max((across / 2) ** 2 - inner ** 2, 0.0))
    return float(min(GRIPPER_OPEN, max(0.0, across - 0.002)))


def chain(*edits: Callable[[WorldState], WorldState]) -> Callable[[WorldState], WorldState]:
    """Several scene edits as one, applied in order."""
    def edit(state: WorldState) -> WorldState:
        for e in edits:
            state = e(state)
        return state
    return edit


# ------------------------------------------------------------------ building blocks
def in_phase(phase: Phase, *stages: Stage) -> list[Stage]:
    """The stages, each set to belong to `phase` of its action (with everything inside it)."""
    for stage in stages:
        stage.phase = phase
    return list(stages)


def stay(name: str = "stay") -> Stage:
    """A stage that passes the state on unchanged (the fallback of `return_home`)."""
    return FunctionStage(name, lambda stage, state, ctx: iter([Outcome(state)]), type_name="CurrentState")


def return_home(world: MotionWorld, robot: str) -> Stage:
    """Move `robot` home if a path exists, else stay: an arm parked at home blocks the least."""
    return in_phase(Phase.HOME, Fallbacks("return home", [transit("move home", world, robot, "home"),
                                                           stay("stay where it is")]))[0]


def move_from_here(world: MotionWorld, robot: str, offset: tuple[float, float, float]) -> Callable[[InterfaceState], np.ndarray]:
    """The target of a straight move by `offset` (metres, world frame) from the TCP's pose in the
    state, its orientation kept (for `MoveCartesian`)."""
    def target(state: InterfaceState) -> np.ndarray:
        T = world.kinematics(robot).fk(state.world.joint_values(robot)).copy()
        T[:3, 3] += np.asarray(offset, dtype=float)
        return T
    return target


def up_from_here(world: MotionWorld, robot: str, height: float) -> Callable[[InterfaceState], np.ndarray]:
    """The target of a straight move `height` metres up from the TCP's pose in the state."""
    return move_from_here(world, robot, (0.0, 0.0, height))


def to_target(state: InterfaceState) -> np.ndarray:
    """The TCP target a pose generator left in the state (`target_tcp`)."""
    target: np.ndarray = state.prop("target_tcp")
    return target


def grasp_phase(name: str, world: MotionWorld, robot: str, obj: str, objects: tuple[str, ...],
                 offsets: tuple[float, ...] = (0.0, 0.25, -0.25), near_side: bool = False) -> list[Stage]:
    """Choose a grasp, reach its pre-grasp and approach it (fingers may touch the object)."""
    touch = allow_fingers(world, robot, obj)
    # a fixture (near_side) holds a round food on a chord off its middle; a pick takes it across the middle
    source = grasp_source(obj, offsets, near=robot if near_side else None,
                          chords=tuple(abs(o) for o in offsets if o) if near_side else (0.0,))
    return in_phase(Phase.GRASP, Serial(f"grasp_{name}", [
        GeneratePoses("generate grasp pose", world, robot, source, objects, type_name="GenerateGraspPose"),
        ComputeIK("compute ik", world, robot, objects, approach=APPROACH, edit=touch),
    ], type_name="SimpleGrasp")) + in_phase(
        Phase.APPROACH,
        transit("move to pre-grasp", world, robot, "pre_q"),
        MoveCartesian("approach object", world, robot, to_target, objects, edit=touch),
    )


def place_phase(name: str, world: MotionWorld, robot: str, obj: str, location: str, objects: tuple[str, ...],
                 exact_pose: np.ndarray | None = None) -> list[Stage]:
    """Choose a place pose, reach the pose above it, lower, release, retreat."""
    touch_support = lambda s: s.with_allowed(obj, location)  # noqa: E731
    # the fingers open only RELEASE_GAP wider than the grip (inside a bowl a full opening would
    # sweep them into its wall), and open fully once the retreat has lifted them clear
    release = chain(lambda s: s.detach(obj, on=location), open_by(robot, RELEASE_GAP), allow_fingers(world, robot, obj))
    fits = [] if exact_pose is not None else in_phase(Phase.CHECK, fit_check(world, obj, location))
    return fits + in_phase(Phase.PLACE, Serial(f"place_{name}", [
        GeneratePoses("generate place pose", world, robot, place_source(obj, location, exact_pose), objects,
                      empty_kind="no_place_pose", type_name="GeneratePlacePose"),
        ComputeIK("compute ik", world, robot, objects, approach=APPROACH, edit=touch_support, approach_world_z=True),
    ], type_name="SimplePlace")) + in_phase(
        Phase.LOWER,
        transit("move to pre-place", world, robot, "pre_q"),
        MoveCartesian("lower object", world, robot, to_target, objects, edit=touch_support),
    ) + in_phase(Phase.RELEASE, ModifyScene("release object", release, world, robot, kind="gripper")) + in_phase(
        Phase.RETREAT,
        MoveCartesian("retreat", world, robot, up_from_here(world, robot, RETREAT), objects),
        ModifyScene("open gripper", lambda s: s.with_gripper(robot, GRIPPER_OPEN), world, robot, kind="gripper"),
        ModifyScene("forget contact", chain(forbid_fingers(world, robot, obj), lambda s: s.without_allowed(obj, location)), world, robot),
    )


def open_by(robot: str, gap: float) -> Callable[[WorldState], WorldState]:
    """A scene edit that opens `robot`'s fingers `gap` metres wider (at most fully open)."""
    def edit(state: WorldState) -> WorldState:
        return state.with_gripper(robot, min(GRIPPER_OPEN, state.gripper_opening(robot) + gap))
    return edit


def close_and_attach(world: MotionWorld, robot: str, obj: str) -> Stage:
    """Close the fingers on `obj` and carry it from now on."""
    def edit(state: WorldState) -> WorldState:
        return forbid_fingers(world, robot, obj)(state.with_gripper(robot, grip_width(world, state, obj, robot)).attach(obj, robot))
    return in_phase(Phase.GRIP, ModifyScene("close gripper and attach", edit, world, robot, kind="gripper"))[0]


def lift(world: MotionWorld, robot: str, obj: str, support: str, objects: tuple[str, ...]) -> list[Stage]:
    """Lift what was just grasped straight up off its support."""
    return in_phase(
        Phase.LIFT,
        ModifyScene("allow support contact", lambda s: s.with_allowed(obj, support), world, robot),
        MoveCartesian("lift object", world, robot, up_from_here(world, robot, LIFT), objects),
        ModifyScene("forget support contact", lambda s: s.without_allowed(obj, support), world, robot),
    )
