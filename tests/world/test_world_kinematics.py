"""Closed-form UR5e kinematics: exact round trips, agreement with MuJoCo, honest failures."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from vilain_tamp.world.kinematics import ARM_JOINT_LIMITS, UR5eKinematics
from vilain_tamp.world.pose import from_rotation, from_xyz_yaw, rot_x
from vilain_tamp.world.robots import GRIPPER_OPEN, TCP_OFFSET
from vilain_tamp.world.state import initial_state

A_BASE = from_xyz_yaw([0.0, -0.527, 0.75], math.pi / 2)
B_BASE = from_xyz_yaw([0.0, 0.525, 0.75], -math.pi / 2)


def _angle_diff(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.max(np.abs(np.angle(np.exp(1j * (np.asarray(a) - np.asarray(b)))))))


def test_fk_of_ik_reproduces_random_reachable_poses():
    kin = UR5eKinematics(A_BASE)
    rng = np.random.default_rng(42)
    counts = []
    for _ in range(3000):
        q = rng.uniform(-math.pi, math.pi, 6)
        T = kin.fk(q)
        solutions = kin.ik(T)
        assert 1 <= len(solutions) <= 8
        counts.append(len(solutions))
        for s in solutions:
            assert s.shape == (6,)
            assert np.max(np.abs(kin.fk(s) - T)) < 1e-9
            assert kin.within_limits(s)
        # the configuration we started from is one of the branches (up to 2 pi)
        assert min(_angle_diff(s, q) for s in solutions) < 1e-7
    assert max(counts) == 8


def test_tool_offset_puts_tcp_on_the_approach_axis():
    kin = UR5eKinematics(A_BASE)
    q = np.array([0.3, -1.2, 1.1, -1.4, -1.5, 0.2])
    flange, tcp = kin.flange(q), kin.fk(q)
    assert np.allclose(tcp[:3, :3], flange[:3, :3])
    assert np.allclose(tcp[:3, 3], flange[:3, 3] + TCP_OFFSET[2, 3] * flange[:3, 2])


def test_solutions_are_sorted_and_follow_the_reference():
    kin = UR5eKinematics(B_BASE)
    q = np.array([2.0, -2.1, 1.4, -0.9, -1.57, 0.4])
    T = kin.fk(q)
    first = kin.ik(T, q_ref=q)
    assert np.allclose(first[0], q, atol=1e-9)
    again = kin.ik(T, q_ref=q)
    assert all(np.array_equal(a, b) for a, b in zip(first, again))
    distances = [np.linalg.norm(s - q) for s in first]
    assert distances == sorted(distances)
    # a reference near -2 pi on joint 6 moves that joint by -2 pi (its range is +-2 pi) ...
    ref = q.copy()
    ref[5] -= 2 * math.pi
    shifted = kin.ik(T, q_ref=ref)[0]
    assert math.isclose(shifted[5], q[5] - 2 * math.pi, abs_tol=1e-9)
    # ... but never past the limit: the elbow (+-pi) cannot be shifted
    ref = q.copy()
    ref[2] += 2 * math.pi
    assert all(abs(s[2]) <= math.pi + 1e-12 for s in kin.ik(T, q_ref=ref))


def test_joint_limits_chosen():
    assert np.allclose(ARM_JOINT_LIMITS[:, 1], [2 * math.pi, 2 * math.pi, math.pi, 2 * math.pi, 2 * math.pi, 2 * math.pi])
    assert np.allclose(ARM_JOINT_LIMITS[:, 0], -ARM_JOINT_LIMITS[:, 1])


def test_unreachable_poses_give_no_solution():
    kin = UR5eKinematics(A_BASE)
    down = rot_x(math.pi)
    # far beyond the 0.85 m reach, and a wrist centre inside the base cylinder of radius d4
    assert kin.ik(from_xyz_yaw([0.0, 1.2, 0.9], 0.0) @ down) == []
    assert kin.ik(from_xyz_yaw([2.0, 0.0, 0.75], 0.0)) == []
    assert kin.ik(from_rotation(np.eye(3), [0.0, -0.527, 0.75 + 0.1625])) == []
    # the knife holder handle: every grasp around the handle axis (world y), along the handle
    b_kin = UR5eKinematics(B_BASE)
    reachable_b = 0
    for y in np.linspace(0.40, 0.48, 5):
        for angle in np.linspace(0.0, 2 * math.pi, 36, endpoint=False):
            approach = np.array([math.sin(angle), 0.0, -math.cos(angle)])
            closing = np.cross(approach, [0.0, 1.0, 0.0])
            R = np.column_stack([np.cross(closing, approach), closing, approach])
            T = from_rotation(R, [-0.30, y, 0.80])
            assert kin.ik(T) == []
            reachable_b += bool(b_kin.ik(T))
    assert reachable_b > 50


def test_fk_matches_mujoco_bodies(cucumber_model):
    model = cucumber_model
    data = mujoco.MjData(model.mj)
    rng = np.random.default_rng(7)
    for _ in range(50):
        qs = {robot: rng.uniform(-2 * math.pi, 2 * math.pi, 6) for robot in model.robots}
        for robot, q in qs.items():
            data.qpos[model.arm_qpos(robot)] = q
        mujoco.mj_kinematics(model.mj, data)
        for robot, q in qs.items():
            kin = model.kinematics(robot)
            frames = kin.link_frames(q)
            for frame, body in zip(frames, model.arm_links(robot)):
                b = model.body_id(body)
                assert np.max(np.abs(data.xpos[b] - frame[:3, 3])) < 1e-9, body
                assert np.max(np.abs(data.xmat[b].reshape(3, 3) - frame[:3, :3])) < 1e-9, body
            tcp = model.body_id(model.tcp_body(robot))
            T = kin.fk(q)
            assert np.max(np.abs(data.xpos[tcp] - T[:3, 3])) < 1e-9
            assert np.max(np.abs(data.xmat[tcp].reshape(3, 3) - T[:3, :3])) < 1e-9


def test_tcp_lies_between_the_finger_pads(cucumber_model):
    model = cucumber_model
    state = initial_state(model)
    data = mujoco.MjData(model.mj)
    for robot in model.robots:
        data.qpos[model.arm_qpos(robot)] = state.joint_values(robot)
        data.qpos[model.finger_qpos(robot)] = GRIPPER_OPEN / 2
    mujoco.mj_kinematics(model.mj, data)
    for robot in model.robots:
        tcp = state.tcp_pose(robot)
        left, right = (data.xpos[model.body_id(f)] for f in model.finger_links(robot))
        middle = (left + right) / 2
        # fingers sit symmetrically about the TCP along its y (closing) axis
        assert np.allclose((left - right) / np.linalg.norm(left - right), tcp[:3, 1], atol=1e-9)
        offset = middle - tcp[:3, 3]
        assert abs(offset @ tcp[:3, 1]) < 1e-9 and abs(offset @ tcp[:3, 0]) < 1e-9


def test_home_is_gripper_down_above_the_table(cucumber_model):
    for robot in cucumber_model.robots:
        T = cucumber_model.kinematics(robot).fk(cucumber_model.home(robot))
        assert T[2, 3] > 1.1
        assert np.allclose(T[:3, 2], [0, 0, -1], atol=1e-3)


@pytest.mark.parametrize("base", [A_BASE, B_BASE])
def test_ik_is_exact_near_wrist_singularity(base):
    kin = UR5eKinematics(base)
    q = np.array([0.4, -1.3, 1.2, -1.0, 1e-9, 0.3])  # theta5 ~ 0: joints 4 and 6 aligned
    T = kin.fk(q)
    solutions = kin.ik(T)
    assert solutions
    for s in solutions:
        assert np.max(np.abs(kin.fk(s) - T)) < 1e-9
