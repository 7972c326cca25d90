"""A world state written as a `WorldSnapshot` and read back with its model is the same state.

The state is the slicing kitchen part-way through a task: an arm moved, the cucumber held by one
arm, the board fixtured by the other, the slices present, an extra allowed pair. Through JSON
and back it has identical joints, gripper openings, poses, attachments (to the bit), the same
presence, supports, fixtures and allowed pairs, and the collision checker finds the same
colliding pairs in both. A snapshot of another kitchen is refused, naming what does not fit.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from vilain_tamp.contract.world_snapshot import WorldSnapshot
from vilain_tamp.world.state import WorldState

Q = np.array([0.31, -1.72, 1.93, -1.61, -1.52, 0.27])


@pytest.fixture()
def busy_state(cucumber_state):
    model = cucumber_state.model
    robots = model.robots
    state = cucumber_state.with_joints(robots[0], Q).with_gripper(robots[0], 0.031)
    state = state.attach("cucumber", robots[0])  # follows the moved arm now
    slices = next(n for n in model.objects if not state.is_present(n))  # the cucumber's slices, absent until cut
    state = state.add_object(slices, state.object_pose("knife") @ np.eye(4), on="cutting_board")
    state = state.hold_down(slices, robots[1])
    return state.with_allowed(robots[0], "table")


def _through_json(state: WorldState) -> WorldState:
    text = json.dumps(state.snapshot().to_dict())
    return WorldState.from_snapshot(WorldSnapshot.from_dict(json.loads(text)), state.model)


def test_a_state_through_a_snapshot_is_the_same_state(busy_state, cucumber_checker):
    again = _through_json(busy_state)
    assert set(again.joints) == set(busy_state.joints)
    for robot in busy_state.joints:
        assert np.array_equal(again.joint_values(robot), busy_state.joint_values(robot))
        assert again.gripper_opening(robot) == busy_state.gripper_opening(robot)
        assert np.array_equal(again.tcp_pose(robot), busy_state.tcp_pose(robot))
    assert set(again.poses) == set(busy_state.poses)
    for name in busy_state.present:
        assert np.array_equal(again.object_pose(name), busy_state.object_pose(name))
    assert {n: a.robot for n, a in again.attachments.items()} == {"cucumber": busy_state.model.robots[0]}
    assert np.array_equal(again.attachments["cucumber"].tcp_T_object, busy_state.attachments["cucumber"].tcp_T_object)
    assert again.present == busy_state.present and dict(again.supports) == dict(busy_state.supports)
    assert dict(again.fixtured) == dict(busy_state.fixtured) and again.allowed == busy_state.allowed
    assert np.array_equal(again.objects_qpos(), busy_state.objects_qpos())
    assert cucumber_checker.collisions(again) == cucumber_checker.collisions(busy_state)
    assert again.snapshot() == busy_state.snapshot()


def test_the_colliding_arm_collides_alike_after_the_round_trip(cucumber_state, cucumber_checker):
    robot = cucumber_state.model.robots[0]
    hitting = cucumber_state.with_joints(robot, [2.4419, -0.5, 2.0, 0.0, 0.0, 0.0])  # the forearm down through the table and tray
    pairs = cucumber_checker.collisions(hitting)
    assert pairs
    assert cucumber_checker.collisions(_through_json(hitting)) == pairs


def test_a_snapshot_of_another_kitchen_is_refused_saying_what_does_not_fit(busy_state, apple_model):
    snapshot = busy_state.snapshot()
    with pytest.raises(ValueError, match=r"moment: 'cucumber\w*' is not a movable object of this kitchen"):
        WorldState.from_snapshot(snapshot, apple_model)
    data = snapshot.to_dict()
    data["joints"]["c_bot"] = data["joints"][busy_state.model.robots[0]]
    with pytest.raises(ValueError, match=r"feedback\.moments\[0\]\.joints: expected the arms"):
        WorldState.from_snapshot(WorldSnapshot.from_dict(data), busy_state.model, "feedback.moments[0]")
    data = snapshot.to_dict()
    data["present"].remove("cucumber")
    with pytest.raises(ValueError, match="either posed or held, once"):
        WorldState.from_snapshot(WorldSnapshot.from_dict(data), busy_state.model)
