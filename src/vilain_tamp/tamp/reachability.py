"""Which robot can reach which item at which location: the true `CanNotReach` facts.

Each robot is tried on each item at each location it could stand on (tools only in holders,
foods everywhere else): the item is put there alone (other items removed, so occupancy is
not mistaken for reach), and the robot must have a grasp with a collision-free IK solution
at the grasp and at its approach pose. The grasps are the motion level's own, so what this
says is what the task constructor will find.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable

import numpy as np

from vilain_tamp.motion.action_phases import APPROACH, allow_fingers
from vilain_tamp.motion.grasps import FINGERTIP_CLEARANCE, SCOOP_CLEARANCE, approach_offset, top_grasps
from vilain_tamp.motion.pose_sources import ROUND_TURNS
from vilain_tamp.motion.room import footprint_at, outline_height
from vilain_tamp.motion.world_view import MotionWorld
from vilain_tamp.symbolic.logic import Atom, Literal
from vilain_tamp.symbolic.problem.value import Problem
from vilain_tamp.tamp.facts import scene_facts, scene_objects
from vilain_tamp.world.model.names import slices_name
from vilain_tamp.world.scene.types import Item, Location, Scene
from vilain_tamp.world.state import WorldState, initial_state


@dataclass(frozen=True)
class ReachCheck:
    robot: str
    item: str
    location: str
    reachable: bool
    reason: str  # "grasp found", "no IK solution", "every IK solution collides: a - b", ...


def candidate_locations(scene: Scene, item: Item) -> list[Location]:
    holders = [loc for loc in scene.locations if loc.kind == "holder"]
    others = [loc for loc in scene.locations if loc.kind != "holder"]
    return holders if item.kind == "tool" else others


def _alone_at(world: MotionWorld, state: WorldState, item: Item, location: Location) -> WorldState:
    for other in list(state.present):
        if other != item.name and state.attached_to(other) is None and world.model.objects.get(other) is not None:
            state = state.remove_object(other)
    if item.on == location.name:
        return state
    zmin, _ = item.z_range()
    T = item.pose.matrix()
    T[0, 3], T[1, 3] = location.centre
    T[2, 3] = location.surface_z + (item.pose.xyz[2] - zmin) + 0.002
    return state.with_object_pose(item.name, T, on=location.name)


def _fits(world: MotionWorld, state: WorldState, name: str, location: Location) -> bool:
    placed = world.item_now(state, name)
    z = outline_height(placed, location.surface_z)
    return any(location.fits(footprint_at(placed, placed.pose.xyz, dyaw), z=z) for dyaw in ROUND_TURNS)


def _slices_at(world: MotionWorld, state: WorldState, food: str, location: Location) -> WorldState:
    """`state` with the food replaced by its slices at the location's centre."""
    slices = slices_name(food)
    T = np.eye(4)
    T[0, 3], T[1, 3] = location.centre
    T[2, 3] = location.surface_z + world.model.objects[slices].size[2] / 2 + 0.002
    return state.remove_object(food).add_object(slices, T, on=location.name)


def check_reach(world: MotionWorld, start: WorldState, robot: str, item: Item, location: Location) -> ReachCheck:
    """Can `robot` grasp `item` if it stood at `location`?

    A food too big for the location (a cucumber and a small bowl) can only be there as its
    slices, so its reach is checked with the slices; that it does not fit whole is the motion
    level's `does_not_fit`, not a matter of reach.
    """
    state = _alone_at(world, start, item, location)
    name = item.name
    if item.kind == "food" and slices_name(name) in world.model.objects and not _fits(world, state, name, location):
        state = _slices_at(world, state, name, location)
        name = slices_name(name)
    kin = world.kinematics(robot)
    touch = allow_fingers(world, robot, name)(state)
    placed = world.item_now(state, name)
    collided: tuple[str, str] | None = None
    any_ik = False
    clearance = SCOOP_CLEARANCE if name != item.name else FINGERTIP_CLEARANCE  # slices are scooped
    for cand in top_grasps(placed, np.asarray(placed.pose.xyz), location.surface_z, clearance=clearance):
        for q in kin.ik(cand.tcp, q_ref=world.home(robot)):
            any_ik = True
            pairs = world.colliding_pairs(touch.with_joints(robot, q))
            if pairs:
                collided = collided or pairs[0]
                continue
            pre = kin.ik(approach_offset(cand.tcp, APPROACH), q_ref=q)
            if pre and world.is_free(state.with_joints(robot, pre[0])):
                return ReachCheck(robot, item.name, location.name, True, "grasp found")
    if not any_ik:
        return ReachCheck(robot, item.name, location.name, False, "no IK solution for any grasp")
    why = f"every IK solution collides ({collided[0]} - {collided[1]})" if collided else "no free approach"
    return ReachCheck(robot, item.name, location.name, False, why)


def reachability(scene: Scene, world: MotionWorld | None = None, robots: tuple[str, ...] | None = None) -> list[ReachCheck]:
    """Every (robot, item, location) check of the scene, in a fixed order."""
    from vilain_tamp.world.model.kitchen import build_model

    world = world or MotionWorld(build_model(scene))
    start = initial_state(world.model, scene)
    checks = []
    for robot in scene.robot_names:
        if robots is not None and robot not in robots:
            continue
        for item in scene.items:
            for location in candidate_locations(scene, item):
                checks.append(check_reach(world, start, robot, item, location))
    return checks


def cannot_reach_facts(checks: list[ReachCheck]) -> set[Atom]:
    """The `CanNotReach(robot, item, location)` facts of the checks that found no reach."""
    return {Atom("CanNotReach", (c.robot, c.item, c.location)) for c in checks if not c.reachable}


def ground_truth_problem(
    scene: Scene,
    goal: Iterable[Literal],
    *,
    name: str,
    robots: tuple[str, ...] | None = None,
    world: MotionWorld | None = None,
) -> Problem:
    """The full problem a scene implies for a goal, with the true CanNotReach facts: what builds
    the benchmark's ground truths, and what the rules interpreter would know if it were told the
    geometry (it is not: it learns CanNotReach from feedback)."""
    objects = scene_objects(scene, robots)
    init = scene_facts(scene, robots) | cannot_reach_facts(reachability(scene, world, robots))
    return Problem(name=name, domain_name="cooking", objects=objects, init=frozenset(init), goal=tuple(goal))
