"""Scene events (world/events.py): diffs of real world states replay to the same states."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from vilain_tamp.world.events import EVENT_KINDS, SceneEvent, apply_events, diff_states
from vilain_tamp.world.model import build_model, slices_name
from vilain_tamp.world.pose import from_xyz_yaw, rot_x
from vilain_tamp.world.robots import GRIPPER_OPEN
from vilain_tamp.world.scene import resolve_scene
from vilain_tamp.world.state import initial_state

DOWN = rot_x(math.pi)


@pytest.fixture(scope="module")
def model():
    return build_model(resolve_scene("slice_serve_cucumber"))


@pytest.fixture()
def start(model):
    return initial_state(model)


def _top_down(model, robot, xyz, yaw=0.0):
    solutions = model.kinematics(robot).ik(from_xyz_yaw(xyz, yaw) @ DOWN, model.home(robot))
    assert solutions, f"{robot} cannot reach {xyz}"
    return solutions[0]


def assert_same_scene(got, want):
    """Everything events are responsible for: attachments, supports, presence, holds, grippers, poses."""
    assert got.present == want.present
    assert dict(got.supports) == dict(want.supports)
    assert dict(got.fixtured) == dict(want.fixtured)
    assert {n: a.robot for n, a in got.attachments.items()} == {n: a.robot for n, a in want.attachments.items()}
    for name in want.attachments:
        assert np.allclose(got.attachments[name].tcp_T_object, want.attachments[name].tcp_T_object, atol=1e-6), name
    assert set(got.grippers) == set(want.grippers)
    for robot in want.grippers:
        assert got.grippers[robot] == pytest.approx(want.grippers[robot], abs=1e-9)
    for name in want.present:
        assert np.allclose(got.object_pose(name), want.object_pose(name), atol=1e-6), name
    # the held/free split must agree too (a held object has no free pose)
    assert set(got.poses) == set(want.poses)


def _scenario(model, start):
    """A slicing episode as a list of (kind, before, after): 'scene' changes and arm 'motion's."""
    board = model.scene.location("cutting_board")
    steps = []
    state = start

    def motion(robot, q):
        nonlocal state
        after = state.with_joints(robot, q)
        steps.append(("motion", state, after))
        state = after

    def change(after):
        nonlocal state
        steps.append(("scene", state, after))
        state = after

    cucumber = start.object_pose("cucumber")
    motion("a_bot", _top_down(model, "a_bot", cucumber[:3, 3], yaw=math.pi / 2))
    change(state.with_gripper("a_bot", 0.04).attach("cucumber", "a_bot"))  # close and grasp
    knife = start.object_pose("knife")
    motion("b_bot", _top_down(model, "b_bot", knife[:3, 3] + [0, 0, 0.05], yaw=math.pi / 2))
    change(state.with_gripper("b_bot", 0.02).attach("knife", "b_bot"))
    on_board = (board.centre[0], board.centre[1], board.surface_z + 0.0225)  # the grasp was at the centre
    motion("a_bot", _top_down(model, "a_bot", on_board, yaw=math.pi / 2))
    change(state.detach("cucumber", on="cutting_board").with_gripper("a_bot", GRIPPER_OPEN))  # open and release
    change(state.with_gripper("a_bot", 0.05).hold_down("cucumber", "a_bot"))  # press it down
    slices_pose = state.object_pose("cucumber").copy()
    slices_pose[2, 3] = board.surface_z + 0.004
    # the knife cuts: the food vanishes (its hold goes with it), the slices appear and are held
    change(state.remove_object("cucumber").add_object(slices_name("cucumber"), slices_pose, on="cutting_board")
           .hold_down(slices_name("cucumber"), "a_bot"))
    motion("b_bot", model.home("b_bot"))
    change(state.release_hold(slices_name("cucumber")).with_gripper("a_bot", GRIPPER_OPEN))
    change(state.detach("knife", on="knife_holder"))
    return steps


def test_each_scene_change_round_trips(model, start):
    kinds_seen = set()
    for kind, before, after in _scenario(model, start):
        events = diff_states(before, after)
        if kind == "motion":
            assert events == ()  # moving an arm is not a scene event
            continue
        assert events, "a scene change must produce events"
        kinds_seen |= {e.kind for e in events}
        assert_same_scene(apply_events(before, events), after)
    assert kinds_seen == set(EVENT_KINDS)


def test_replaying_the_whole_episode_from_the_start(model, start):
    """Like the dense replay: joints from the motions, everything else from the events only."""
    replay = start
    for kind, before, after in _scenario(model, start):
        if kind == "motion":
            for robot in model.robots:
                replay = replay.with_joints(robot, after.joint_values(robot))
        else:
            replay = apply_events(replay, diff_states(before, after))
        assert_same_scene(replay, after)
    assert replay.is_present("cucumber_slices") and not replay.is_present("cucumber")
    assert replay.support_of("knife") == "knife_holder" and dict(replay.fixtured) == {}


def test_event_order_and_content(model, start):
    """Releases come before detaches, removals before appearances, attaches before holds."""
    held = start.attach("cucumber", "a_bot").hold_down("knife", "b_bot")
    after = held.detach("cucumber", on="tray").release_hold("knife").attach("knife", "b_bot").with_gripper("b_bot", 0.02)
    events = diff_states(held, after)
    assert [e.kind for e in events] == ["gripper", "release", "detach", "attach"]
    assert events[0] == SceneEvent("gripper", "b_bot", opening=0.02)
    assert events[2].on == "tray" and events[3].robot == "b_bot"
    assert_same_scene(apply_events(held, events), after)
    assert diff_states(start, start) == ()


def test_events_serialise_to_json_and_back(model, start):
    replay = start
    for kind, before, after in _scenario(model, start):
        if kind == "motion":
            for robot in model.robots:
                replay = replay.with_joints(robot, after.joint_values(robot))
            continue
        events = diff_states(before, after)
        text = json.dumps([e.to_dict() for e in events])
        loaded = []
        for data in json.loads(text):
            assert set(data) <= {"kind", "name", "robot", "on", "opening", "pose"}
            assert data["kind"] in EVENT_KINDS
            if "pose" in data:
                assert len(data["pose"]) == 16
                data["pose"] = tuple(data["pose"])
            loaded.append(SceneEvent(**data))
        replay = apply_events(replay, loaded)
        assert_same_scene(replay, after)
    for event in (SceneEvent("gripper", "a_bot", opening=np.float64(0.04)), SceneEvent("release", "knife")):
        json.dumps(event.to_dict())
        assert event.text()


def test_events_that_do_not_fit_raise(model, start):
    with pytest.raises(ValueError):
        apply_events(start, [SceneEvent("detach", "cucumber", on="tray")])  # not held
    with pytest.raises(KeyError):
        apply_events(start, [SceneEvent("vanish", "cucumber_slices")])  # not present
    with pytest.raises(KeyError):
        apply_events(start, [SceneEvent("attach", "cucumber", robot="c_bot")])  # no such robot
    with pytest.raises(ValueError):
        apply_events(start, [SceneEvent("appear", "cucumber")])  # already present (and no pose)
    with pytest.raises(ValueError):
        apply_events(start, [SceneEvent("teleport", "cucumber")])
    held = start.attach("cucumber", "a_bot")
    with pytest.raises(ValueError):
        apply_events(held, [SceneEvent("hold", "cucumber", robot="b_bot")])  # held objects cannot be fixtured
    with pytest.raises(ValueError):
        apply_events(held, [SceneEvent("attach", "cucumber", robot="a_bot")])  # already held
    # a failed replay leaves the input untouched (states are values)
    assert start.attached_to("cucumber") is None and held.attached_to("cucumber") == "a_bot"


def test_hand_over_round_trips(model, start):
    a_holds = start.attach("cucumber", "a_bot")
    b_holds = a_holds.detach("cucumber").attach("cucumber", "b_bot")
    assert_same_scene(apply_events(a_holds, diff_states(a_holds, b_holds)), b_holds)
