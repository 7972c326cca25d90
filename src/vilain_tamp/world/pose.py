"""Homogeneous 4x4 transforms: the one pose representation every layer passes around.

Everything geometric in vilain-tamp is a numpy float64 array of shape (4, 4) mapping child
coordinates to parent coordinates (``T_world_obj @ p_obj = p_world``). Quaternions appear only at
the MuJoCo boundary and use MuJoCo's order (w, x, y, z).
"""

from __future__ import annotations

import math
from typing import Sequence, TypeAlias

import numpy as np

__all__ = [
    "Floats",
    "identity",
    "translation",
    "rot_x",
    "rot_y",
    "rot_z",
    "from_xyz_rpy",
    "from_xyz_yaw",
    "from_xyz_quat",
    "from_rotation",
    "compose",
    "inverse",
    "to_xyz_quat",
    "quat_from_matrix",
    "matrix_from_quat",
    "yaw_of",
    "look_at",
    "read_only",
]

#: A vector or joint configuration: a sequence of numbers or a numpy array (both are read by index).
Floats: TypeAlias = Sequence[float] | np.ndarray


def identity() -> np.ndarray:
    """A fresh identity transform (callers may mutate it)."""
    return np.eye(4)


def translation(xyz: Floats) -> np.ndarray:
    """Pure translation."""
    T = np.eye(4)
    T[:3, 3] = xyz
    return T


def _rot(axis: int, angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    T = np.eye(4)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    T[i, i] = c
    T[j, j] = c
    T[i, j] = -s
    T[j, i] = s
    return T


def rot_x(angle: float) -> np.ndarray:
    """Rotation about x by `angle` radians."""
    return _rot(0, angle)


def rot_y(angle: float) -> np.ndarray:
    """Rotation about y by `angle` radians."""
    return _rot(1, angle)


def rot_z(angle: float) -> np.ndarray:
    """Rotation about z by `angle` radians."""
    return _rot(2, angle)


def from_xyz_rpy(xyz: Floats, rpy: Floats = (0.0, 0.0, 0.0)) -> np.ndarray:
    """Pose from position and roll-pitch-yaw (fixed axes x, then y, then z: R = Rz Ry Rx), as in URDF."""
    T = rot_z(rpy[2]) @ rot_y(rpy[1]) @ rot_x(rpy[0])
    T[:3, 3] = xyz
    return T


def from_xyz_yaw(xyz: Floats, yaw: float = 0.0) -> np.ndarray:
    """Pose from position and a rotation about the world z axis (how scene objects are placed)."""
    T = rot_z(yaw)
    T[:3, 3] = xyz
    return T


def from_rotation(R: np.ndarray, xyz: Floats = (0.0, 0.0, 0.0)) -> np.ndarray:
    """Pose from a 3x3 rotation matrix and a position."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = xyz
    return T


def matrix_from_quat(quat: Floats) -> np.ndarray:
    """3x3 rotation from a (w, x, y, z) quaternion (normalised here, so any non-zero one works)."""
    w, x, y, z = (float(v) for v in quat)
    n = math.sqrt(w * w + x * x + y * y + z * z)
    if n == 0.0:
        raise ValueError("zero quaternion")
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def from_xyz_quat(xyz: Floats, quat: Floats) -> np.ndarray:
    """Pose from position and (w, x, y, z) quaternion."""
    return from_rotation(matrix_from_quat(quat), xyz)


def quat_from_matrix(R: np.ndarray) -> np.ndarray:
    """(w, x, y, z) unit quaternion with w >= 0 from a 3x3 rotation (Shepperd's branch choice)."""
    m = np.asarray(R, dtype=float)[:3, :3]
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0.0:
        s = 2.0 * math.sqrt(1.0 + trace)
        q = [0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s]
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = [(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s]
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * math.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = [(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s]
    else:
        s = 2.0 * math.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = [(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s]
    quat = np.array(q)
    quat /= np.linalg.norm(quat)
    if quat[0] < 0.0:
        quat = -quat
    return quat


def to_xyz_quat(T: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Split a pose into position and (w, x, y, z) quaternion, the form MuJoCo wants."""
    return np.array(T[:3, 3], dtype=float), quat_from_matrix(T[:3, :3])


def compose(*transforms: np.ndarray) -> np.ndarray:
    """Product of transforms, left to right (``compose(A, B) = A @ B``)."""
    result = np.eye(4)
    for T in transforms:
        result = result @ T
    return result


def inverse(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform (uses the transpose, so it stays exactly rigid)."""
    R = T[:3, :3]
    out = np.eye(4)
    out[:3, :3] = R.T
    out[:3, 3] = -R.T @ T[:3, 3]
    return out


def yaw_of(T: np.ndarray) -> float:
    """Rotation about world z of a pose's x axis (meaningful for upright objects)."""
    return math.atan2(T[1, 0], T[0, 0])


def look_at(eye: Floats, target: Floats, up: Floats = (0.0, 0.0, 1.0)) -> np.ndarray:
    """Camera pose (MuJoCo/OpenGL convention: looks along its -z, x right, y up) at `eye` facing `target`."""
    eye_v = np.asarray(eye, dtype=float)
    forward = np.asarray(target, dtype=float) - eye_v
    forward /= np.linalg.norm(forward)
    right = np.cross(forward, np.asarray(up, dtype=float))
    if np.linalg.norm(right) < 1e-9:
        raise ValueError("look_at: view direction is parallel to up")
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    R = np.column_stack([right, true_up, -forward])
    return from_rotation(R, eye_v)


def read_only(T: Floats | np.ndarray) -> np.ndarray:
    """A float copy that cannot be written to: poses shared by frozen records stay as they were made."""
    out = np.array(T, dtype=float)
    out.setflags(write=False)
    return out
