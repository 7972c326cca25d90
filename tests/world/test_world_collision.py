"""Planning scene: named collision pairs, the allowed-collision matrix, attach/detach, distances."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vilain_tamp.world.collision import AllowedCollisionMatrix, CollisionChecker, CollisionPair
from vilain_tamp.world.model import build_model, slices_name
from vilain_tamp.world.pose import from_xyz_yaw, rot_x, translation
from vilain_tamp.world.scene import list_example_scenes, resolve_scene
from vilain_tamp.world.state import initial_state

DOWN = rot_x(math.pi)


def _top_down(model, robot, xyz, q_ref=None, yaw=0.0):
    solutions = model.kinematics(robot).ik(from_xyz_yaw(xyz, yaw) @ DOWN, model.home(robot) if q_ref is None else q_ref)
    assert solutions, f"{robot} cannot reach {xyz}"
    return solutions[0]


@pytest.mark.parametrize("name", list_example_scenes())
def test_initial_states_are_collision_free(name):
    model = build_model(resolve_scene(name))
    checker = CollisionChecker(model)
    state = initial_state(model)
    assert checker.collisions(state) == []
    assert checker.is_collision_free(state)


def test_inter_arm_collision_names_both_links(apple_model, apple_checker, apple_state):
    target = [0.10, 0.0, 1.0]
    state = apple_state.with_joints("a_bot", _top_down(apple_model, "a_bot", target)).with_joints(
        "b_bot", _top_down(apple_model, "b_bot", target)
    )
    assert not apple_checker.is_collision_free(state)
    pairs = apple_checker.collisions(state)
    assert all(isinstance(p, CollisionPair) and p.penetration > 0 for p in pairs)
    assert pairs == sorted(pairs)
    names = {(p.body_a, p.body_b) for p in pairs}
    assert ("a_bot_gripper_base_link", "b_bot_gripper_base_link") in names
    assert all(a.startswith("a_bot_") and b.startswith("b_bot_") for a, b in names)
    # the same query restricted to one robot's bodies
    assert apple_checker.collisions(state, involving="a_bot") == pairs
    assert apple_checker.collisions(state, involving="apple") == []


def test_upper_arm_against_other_wrist(apple_model, apple_checker, apple_state):
    """a_bot reaches across the table; b_bot's wrist is driven into a_bot's upper arm."""
    q_a = _top_down(apple_model, "a_bot", [0.0, 0.25, 0.85])
    frames = apple_model.kinematics("a_bot").link_frames(q_a)
    # middle of the upper-arm tube: between the shoulder and elbow frames, 0.138 m along joint 2's axis
    middle = (frames[1][:3, 3] + frames[2][:3, 3]) / 2 + 0.138 * frames[1][:3, 2]
    q_b = _top_down(apple_model, "b_bot", middle - [0.0, 0.0, 0.28])  # TCP below: the wrist meets the arm
    state = apple_state.with_joints("a_bot", q_a).with_joints("b_bot", q_b)
    pairs = {(p.body_a, p.body_b) for p in apple_checker.collisions(state)}
    assert ("a_bot_upper_arm_link", "b_bot_wrist_2_link") in pairs
    # a_bot alone in that pose is fine: only the other arm is in the way
    assert apple_checker.is_collision_free(apple_state.with_joints("a_bot", q_a))


def test_finger_food_collision_and_grasp(apple_model, apple_checker, apple_state):
    apple = apple_state.object_pose("apple")
    q = _top_down(apple_model, "a_bot", apple[:3, 3])
    closed = apple_state.with_joints("a_bot", q).with_gripper("a_bot", 0.04)  # apple is 0.075 wide
    pairs = apple_checker.collisions(closed)
    assert [(p.body_a, p.body_b) for p in pairs] == [
        ("a_bot_left_inner_finger", "apple"),
        ("a_bot_right_inner_finger", "apple"),
    ]
    assert pairs[0].penetration == pytest.approx((0.075 - 0.04) / 2, abs=1e-6)
    # open gripper around the apple: free; grasped (attached): the fingers may touch it
    assert apple_checker.is_collision_free(apple_state.with_joints("a_bot", q))
    held = closed.attach("apple", "a_bot")
    assert apple_checker.is_collision_free(held)
    assert held.attached_to("apple") == "a_bot" and held.held_by("a_bot") == ("apple",)


def test_attached_object_follows_the_arm_and_detaches_in_place(apple_model, apple_checker, apple_state):
    apple0 = apple_state.object_pose("apple")
    q = _top_down(apple_model, "a_bot", apple0[:3, 3])
    held = apple_state.with_joints("a_bot", q).with_gripper("a_bot", 0.074).attach("apple", "a_bot")
    assert np.allclose(held.object_pose("apple"), apple0, atol=1e-12)
    plate = apple_model.scene.location("plate")
    above_plate = [plate.centre[0], plate.centre[1], 1.0]
    moved = held.with_joints("a_bot", _top_down(apple_model, "a_bot", above_plate, q))
    pose = moved.object_pose("apple")
    assert np.allclose(pose[:3, 3], above_plate, atol=1e-9)
    data = apple_checker.load(moved)
    assert np.allclose(data.xpos[apple_model.body_id("apple")], pose[:3, 3], atol=1e-9)
    assert np.allclose(data.xmat[apple_model.body_id("apple")].reshape(3, 3), pose[:3, :3], atol=1e-9)
    assert apple_checker.is_collision_free(moved)
    # released: keeps its world pose; the arm moving away leaves it there
    released = moved.detach("apple")
    assert released.attached_to("apple") is None
    assert np.allclose(released.object_pose("apple"), pose)
    away = released.with_joints("a_bot", apple_model.home("a_bot"))
    assert np.allclose(away.object_pose("apple"), pose)
    # the original state is untouched
    assert np.allclose(apple_state.object_pose("apple"), apple0)
    assert apple_state.attached_to("apple") is None


def test_items_may_touch_what_they_stand_on_only(apple_model, apple_checker, apple_state):
    apple = apple_state.object_pose("apple")
    sunk = apple_state.with_object_pose("apple", translation([0, 0, -0.004]) @ apple)
    assert apple_checker.is_collision_free(sunk)  # into the tray it stands on
    plate = apple_model.scene.location("plate")
    on_plate = from_xyz_yaw([plate.centre[0], plate.centre[1], plate.surface_z + 0.0375 - 0.004])
    wrong = apple_state.with_object_pose("apple", on_plate)  # support still says "tray"
    assert [(p.body_a, p.body_b) for p in apple_checker.collisions(wrong)] == [("apple", "plate")]
    placed = apple_state.with_object_pose("apple", on_plate, on="plate")
    assert apple_checker.is_collision_free(placed)
    assert placed.objects_on("plate") == ("apple",) and placed.objects_on("tray") == ()


def test_extra_allowed_pairs_and_acm(apple_model, apple_checker, apple_state):
    apple = apple_state.object_pose("apple")
    q = _top_down(apple_model, "a_bot", apple[:3, 3])
    closed = apple_state.with_joints("a_bot", q).with_gripper("a_bot", 0.04)
    allowed = closed.with_allowed("a_bot_gripper", "apple")
    assert apple_checker.is_collision_free(allowed)
    assert not apple_checker.is_collision_free(allowed.without_allowed("a_bot_gripper", "apple"))
    one_finger = closed.with_allowed("a_bot_left_inner_finger", "apple")
    assert [(p.body_a, p.body_b) for p in apple_checker.collisions(one_finger)] == [("a_bot_right_inner_finger", "apple")]
    # a checker built with a custom matrix
    acm = AllowedCollisionMatrix.defaults(apple_model).allow("a_bot", "apple")
    assert acm.is_allowed("apple", "a_bot") and ("a_bot", "apple") in acm
    assert CollisionChecker(apple_model, acm).is_collision_free(closed)
    defaults = AllowedCollisionMatrix.defaults(apple_model)
    assert defaults.is_allowed("a_bot_upper_arm_link", "a_bot_shoulder_link")
    assert defaults.is_allowed("b_bot_left_inner_finger", "b_bot_gripper_base_link")
    assert defaults.is_allowed("apple", "apple_slices")
    assert not defaults.is_allowed("a_bot_upper_arm_link", "b_bot_upper_arm_link")
    assert defaults.is_allowed("tray", "table") and defaults.is_allowed("table", "a_bot_base_link")
    in_state = AllowedCollisionMatrix.for_state(closed.attach("apple", "a_bot"))
    assert in_state.is_allowed("apple", "a_bot_left_inner_finger") and in_state.is_allowed("apple", "a_bot_gripper_base_link")
    assert not in_state.is_allowed("apple", "tray")  # held: no longer standing on the tray
    assert AllowedCollisionMatrix.for_state(apple_state).is_allowed("apple", "tray")
    assert ("knife", "knife_holder") in AllowedCollisionMatrix.for_state(apple_state).pairs()


def test_slices_appear_only_when_added(cucumber_model, cucumber_checker, cucumber_state):
    name = slices_name("cucumber")
    assert name in cucumber_model.objects and not cucumber_state.is_present(name)
    with pytest.raises(KeyError):
        cucumber_state.object_pose(name)
    board = cucumber_model.scene.location("cutting_board")
    pose = from_xyz_yaw([board.centre[0], board.centre[1], board.surface_z + 0.004])
    sliced = cucumber_state.add_object(name, pose, on="cutting_board")
    assert sliced.is_present(name) and cucumber_checker.is_collision_free(sliced)
    data = cucumber_checker.load(sliced)
    assert np.allclose(data.xpos[cucumber_model.body_id(name)], pose[:3, 3])
    # overlapping the cucumber it came from is allowed; overlapping the knife is not
    assert cucumber_checker.is_collision_free(sliced.with_object_pose(name, cucumber_state.object_pose("cucumber")))
    knife = cucumber_state.object_pose("knife")
    assert ("cucumber_slices", "knife") in {
        (p.body_a, p.body_b) for p in cucumber_checker.collisions(sliced.with_object_pose(name, knife))
    }
    gone = sliced.remove_object("cucumber")
    assert not gone.is_present("cucumber") and cucumber_checker.is_collision_free(gone)
    with pytest.raises(KeyError):
        gone.remove_object("cucumber")
    with pytest.raises(ValueError):
        sliced.add_object(name, pose)


def test_knife_attaches_to_b_bot(cucumber_model, cucumber_checker, cucumber_state):
    knife = cucumber_state.object_pose("knife")
    handle = knife[:3, 3]
    q = _top_down(cucumber_model, "b_bot", handle, yaw=0.0)  # fingers close across the handle (world x)
    grasp = cucumber_state.with_joints("b_bot", q).with_gripper("b_bot", 0.018)
    pairs = {(p.body_a, p.body_b) for p in cucumber_checker.collisions(grasp)}
    assert pairs == {("b_bot_left_inner_finger", "knife"), ("b_bot_right_inner_finger", "knife")}
    held = grasp.attach("knife", "b_bot")
    assert cucumber_checker.is_collision_free(held)
    lifted = held.with_joints("b_bot", _top_down(cucumber_model, "b_bot", handle + [0.0, -0.25, 0.25], q))
    assert cucumber_checker.collisions(lifted) == []
    assert lifted.object_pose("knife")[2, 3] == pytest.approx(handle[2] + 0.25)


def test_distance_between_named_bodies(apple_model, apple_checker, apple_state):
    d_arms = apple_checker.distance(apple_state, "a_bot", "b_bot")
    assert 0.1 < d_arms < 1.5
    apple = apple_model.scene.item("apple")
    plate = apple_model.scene.location("plate")
    gap = math.hypot(apple.pose.xyz[0] - plate.centre[0], apple.pose.xyz[1] - plate.centre[1]) - 0.0375 - 0.10
    assert apple_checker.distance(apple_state, "apple", "plate") == pytest.approx(gap, abs=0.03)
    q = _top_down(apple_model, "a_bot", apple.pose.xyz)
    closed = apple_state.with_joints("a_bot", q).with_gripper("a_bot", 0.04)
    assert apple_checker.distance(closed, "a_bot_left_inner_finger", "apple") == pytest.approx(-0.0175, abs=1e-4)


def test_kinematics_only_matches_full_forward(apple_model, apple_checker, apple_state):
    rng = np.random.default_rng(5)
    data = mujoco.MjData(apple_model.mj)
    for _ in range(40):
        state = apple_state
        for robot in apple_model.robots:
            state = state.with_joints(robot, rng.uniform(-math.pi, math.pi, 6))
        fast = apple_checker.load(state)
        mujoco.mj_collision(apple_model.mj, fast)
        fast_pairs = sorted(tuple(sorted(c)) for c in np.array(fast.contact.geom))
        data.qpos[:] = fast.qpos
        mujoco.mj_forward(apple_model.mj, data)
        full_pairs = sorted(tuple(sorted(c)) for c in np.array(data.contact.geom))
        assert fast_pairs == full_pairs
        assert apple_checker.is_collision_free(state) == (apple_checker.collisions(state) == [])


def test_state_edits_validate_and_share(apple_model, apple_state):
    moved = apple_state.with_joints("a_bot", np.zeros(6))
    assert moved.poses is apple_state.poses and moved.present is apple_state.present
    assert np.array_equal(apple_state.joint_values("a_bot"), apple_model.home("a_bot"))
    with pytest.raises(ValueError):
        moved.joint_values("a_bot")[0] = 1.0  # read-only
    with pytest.raises(ValueError):
        apple_state.with_joints("a_bot", [0.0] * 5)
    with pytest.raises(ValueError):
        apple_state.with_gripper("a_bot", 0.2)
    with pytest.raises(KeyError):
        apple_state.with_joints("c_bot", np.zeros(6))
    with pytest.raises(KeyError):
        apple_state.attach("banana", "a_bot")
    with pytest.raises(ValueError):
        apple_state.detach("apple")
    held = apple_state.attach("apple", "b_bot")
    with pytest.raises(ValueError):
        held.attach("apple", "a_bot")
    with pytest.raises(ValueError):
        held.with_object_pose("apple", np.eye(4))
