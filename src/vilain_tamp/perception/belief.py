"""World states for planning and judging, built from what execution can sense.

`observed_state` is what the executor believes after a look: the plan's expected state for its
symbolic structure (who should hold what, what exists, the contacts the plan allows), corrected
by measurement: joint angles from the encoders, free objects' poses from the camera estimates,
grasps from touch (both fingers on the object) or, for an object the plan has in a hand, from its
staying where that grasp keeps it (a knife the cut tilted off the pads still moves with the hand),
supports from geometry. It is the start state a
replan gets and the state an action's effects are checked on.

`physical_state` is the same construction from the simulator's true poses and contacts, for
judging the goal on the physical end state. The simulation is met through `Sensors`
(perception/senses.py), which the executor's simulator is.
"""

from __future__ import annotations

import math
from typing import Callable, Mapping

import numpy as np

from vilain_tamp.perception.pose_reading import PoseReading
from vilain_tamp.perception.senses import Sensors
from vilain_tamp.world.pose import inverse
from vilain_tamp.world.scene.types import Scene
from vilain_tamp.world.state import WorldState

__all__ = ["observed_state", "physical_state", "support_by_geometry", "support_by_contact", "holder_by_touch",
           "kept_in_hand", "KEEP_SUPPORT_WITHIN", "IN_HAND_WITHIN", "IN_HAND_ANGLE"]

#: an estimate this close (m) to where the plan expects the object keeps the expected support
KEEP_SUPPORT_WITHIN = 0.02
#: a held object this close (m, rad) to where its grasp keeps it relative to the TCP is still held
IN_HAND_WITHIN = 0.01
IN_HAND_ANGLE = 0.3
_ABOVE = 0.03  # how far above a location's rim an object's centre may be and still stand in it


def holder_by_touch(sim: Sensors, name: str) -> str | None:
    """The robot both of whose fingers touch `name` (a grasp or a fixture hold), else None."""
    for robot in sim.robots:
        if all(sim.finger_contacts(robot, name)):
            return robot
    return None


def kept_in_hand(expected: WorldState, sim: Sensors, name: str, robot: str) -> bool:
    """Whether `name`, which the plan has `robot` hold, still sits where that grasp keeps it
    relative to the TCP (it moved with the hand), though the fingers may have lost touch."""
    attachment = expected.attachments.get(name)
    if attachment is None or attachment.robot != robot:
        return False
    relative = inverse(sim.tcp_pose(robot)) @ sim.object_pose(name)
    offset = relative @ inverse(np.asarray(attachment.tcp_T_object))
    cos = (float(np.trace(offset[:3, :3])) - 1.0) / 2.0
    angle = math.acos(min(1.0, max(-1.0, cos)))
    return float(np.linalg.norm(offset[:3, 3])) <= IN_HAND_WITHIN and angle <= IN_HAND_ANGLE


def support_by_geometry(scene: Scene, pose: np.ndarray) -> str | None:
    """The location whose footprint holds the object's centre at a height it can stand at
    (between its floor and a little above its rim); the table if none; None if in the air."""
    x, y, z = (float(v) for v in pose[:3, 3])
    best = None
    for loc in scene.locations:
        if loc.contains_xy(x, y) and loc.base_z - 0.005 <= z <= loc.top_z + _ABOVE + 0.05:
            if best is None or loc.base_z > best.base_z:
                best = loc
    if best is not None:
        return best.name
    for fixture in scene.fixtures:
        if fixture.contains_xy(x, y) and fixture.top_z - 0.005 <= z <= fixture.top_z + 0.15:
            return fixture.name
    return None


def support_by_contact(sim: Sensors, name: str) -> str | None:
    """What the object physically rests on: the location (else fixture) its geoms touch."""
    kitchen = sim.kitchen
    locations = set(loc.name for loc in kitchen.scene.locations)
    fixtures = set(f.name for f in kitchen.scene.fixtures)
    owners = {kitchen.owner(kitchen.body_name(int(kitchen.geom_body[g]))) for g in sim.touching(name)}
    for group in (locations, fixtures):
        found = sorted(owners & group)
        if found:
            return found[0]
    return None


def _regrasp(state: WorldState, name: str, robot: str, world_pose: np.ndarray) -> WorldState:
    """`state` with `name` held by `robot` at `world_pose` (the measured in-hand pose)."""
    if state.attached_to(name) is not None:
        state = state.detach(name, on=None)
    state = state.with_object_pose(name, world_pose, on=None)
    return state.attach(name, robot)


def _build(expected: WorldState, sim: Sensors, poses: Mapping[str, np.ndarray],
           support_of: Callable[[str, np.ndarray], str | None]) -> WorldState:
    state = expected
    for robot in sim.robots:
        state = state.with_joints(robot, sim.joints(robot))
    present = sim.present()
    for name in sorted(set(expected.present) - present):
        state = state.remove_object(name)
    for name in sorted(present):
        holder = holder_by_touch(sim, name)
        believed = expected.attached_to(name) if name in expected.present else None
        if believed is not None and (holder == believed or (holder is None and kept_in_hand(expected, sim, name, believed))):
            state = _regrasp(state, name, believed, sim.object_pose(name))
            continue
        pose = poses.get(name)
        if pose is None:
            pose = expected.object_pose(name) if name in expected.present else sim.object_pose(name)
        on = support_of(name, pose)
        if name not in state.present:
            state = state.add_object(name, pose, on=on)
            continue
        if state.attached_to(name) is not None:
            state = state.detach(name, on=on)
        state = state.with_object_pose(name, pose, on=on)
    return state


def observed_state(expected: WorldState, sim: Sensors, observation: PoseReading) -> WorldState:
    """The executor's belief after `observation` (see the module docstring). Objects the camera
    did not see keep the pose the plan expects."""
    scene = expected.model.scene
    poses = {name: est.pose() for name, est in observation.estimates.items()}

    def support_of(name: str, pose: np.ndarray) -> str | None:
        if name in expected.present and expected.attached_to(name) is None:
            if np.linalg.norm(expected.object_pose(name)[:3, 3] - pose[:3, 3]) <= KEEP_SUPPORT_WITHIN:
                return expected.support_of(name)
        return support_by_geometry(scene, pose)

    for name, pose in list(poses.items()):
        poses[name] = _rest_height(expected, name, pose, support_of(name, pose))
    return _build(expected, sim, poses, support_of)


def _rest_height(expected: WorldState, name: str, pose: np.ndarray, support: str | None) -> np.ndarray:
    """An estimate set down at the height it rests at: the plan's height if it still stands on the
    support the plan expects (a flat surface keeps it), else on the new location's surface. The
    camera's height error is thereby never a penetration the planner would call a collision."""
    pose = np.array(pose, float)
    if support is None:
        return pose
    if name in expected.present and expected.attached_to(name) is None and expected.support_of(name) == support:
        pose[2, 3] = expected.object_pose(name)[2, 3]
        return pose
    scene = expected.model.scene
    if support in scene.location_names:
        obj = expected.model.objects[name]
        if obj.kind == "slices":
            half = obj.size[2] / 2
        else:
            item = scene.item(name)
            half = float(item.pose.xyz[2] - item.z_range()[0])
        pose[2, 3] = scene.location(support).surface_z + half + 0.0005
    return pose


def physical_state(expected: WorldState, sim: Sensors) -> WorldState:
    """The simulator's true state in the planner's terms (true poses, supports by contact)."""
    poses = {name: sim.object_pose(name) for name in sim.present()}
    return _build(expected, sim, poses, lambda name, pose: support_by_contact(sim, name))
