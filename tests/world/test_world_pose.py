"""4x4 transform helpers."""

from __future__ import annotations

import math

import numpy as np

from vilain_tamp.world import pose


def test_inverse_and_compose_round_trip():
    T = pose.from_xyz_rpy([0.1, -0.2, 0.3], [0.3, -0.5, 1.2])
    assert np.allclose(pose.compose(T, pose.inverse(T)), np.eye(4), atol=1e-15)
    assert np.allclose(pose.compose(pose.inverse(T), T), np.eye(4), atol=1e-15)


def test_quaternion_round_trip_and_mujoco_order():
    rng = np.random.default_rng(3)
    for _ in range(200):
        T = pose.from_xyz_rpy(rng.normal(size=3), rng.uniform(-math.pi, math.pi, 3))
        xyz, quat = pose.to_xyz_quat(T)
        assert quat[0] >= 0.0 and math.isclose(np.linalg.norm(quat), 1.0)
        assert np.allclose(pose.from_xyz_quat(xyz, quat), T, atol=1e-12)
    # (w, x, y, z): a quarter turn about z
    _, quat = pose.to_xyz_quat(pose.rot_z(math.pi / 2))
    assert np.allclose(quat, [math.cos(math.pi / 4), 0, 0, math.sin(math.pi / 4)])


def test_rpy_is_fixed_axes_xyz():
    T = pose.from_xyz_rpy([0, 0, 0], [0.2, 0.0, 0.0]) @ pose.rot_x(-0.2)
    assert np.allclose(T, np.eye(4))
    R = pose.from_xyz_rpy([0, 0, 0], [0.1, 0.2, 0.3])
    assert np.allclose(R, pose.rot_z(0.3) @ pose.rot_y(0.2) @ pose.rot_x(0.1))
    assert math.isclose(pose.yaw_of(pose.from_xyz_yaw([1, 2, 3], 0.7)), 0.7)


def test_look_at_points_minus_z_at_target():
    T = pose.look_at([2.0, 0.0, 1.0], [0.0, 0.0, 1.0])
    assert np.allclose(-T[:3, 2], [-1.0, 0.0, 0.0])
    assert np.allclose(T[:3, 1], [0.0, 0.0, 1.0])
