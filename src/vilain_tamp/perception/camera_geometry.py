"""Where a camera pixel's depth puts a point in the world: the front camera's pinhole geometry.

The camera renders metric depth along its optical axis (world/camera.py). Lifting pixels to 3-D
needs the camera's pose (extrinsics) and its vertical field of view (intrinsics, square pixels,
principal point at the image centre, as MuJoCo renders). Perception of the planning scene
(perception/perceived_scene.py) lifts the pixels of a detector's box with it; the poses read
during execution (perception/pose_reading.py) lift every pixel with it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import mujoco
import numpy as np

from vilain_tamp.world.model.kitchen import KitchenModel
from vilain_tamp.world.model.scenery import CAMERA_NAME

__all__ = ["CameraGeometry"]


@dataclass(frozen=True, eq=False)
class CameraGeometry:
    """Pinhole model of one camera at one image size: rays per pixel, position and rotation."""

    position: np.ndarray  # (3,) world position of the camera
    rotation: np.ndarray  # (3, 3) camera axes in the world (x right, y up, looking along -z)
    width: int
    height: int
    focal: float  # in pixels

    @staticmethod
    def of(model: KitchenModel, size: tuple[int, int], camera: str = CAMERA_NAME) -> "CameraGeometry":
        """The geometry of `camera` in `model` for images of `size` = (width, height)."""
        m = model.mj
        cam = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_CAMERA, camera)
        if cam < 0:
            raise KeyError(f"no camera {camera!r} in the model")
        data = mujoco.MjData(m)
        mujoco.mj_kinematics(m, data)
        mujoco.mj_camlight(m, data)
        width, height = int(size[0]), int(size[1])
        focal = 0.5 * height / math.tan(math.radians(float(m.cam_fovy[cam])) / 2)
        return CameraGeometry(np.array(data.cam_xpos[cam]), np.array(data.cam_xmat[cam]).reshape(3, 3),
                              width, height, focal)

    def rays(self, us: np.ndarray, vs: np.ndarray) -> np.ndarray:
        """Camera-frame rays (z = -1) through pixel centres (column `us`, row `vs`, row 0 at the top)."""
        u = np.asarray(us, dtype=float) + 0.5
        v = np.asarray(vs, dtype=float) + 0.5
        return np.stack([(u - self.width / 2) / self.focal, -(v - self.height / 2) / self.focal, -np.ones_like(u)], axis=-1)

    def points(self, depth: np.ndarray, us: np.ndarray, vs: np.ndarray) -> np.ndarray:
        """World points (N x 3) of the pixels (`us`, `vs`) at their depth in `depth` (H x W, metres)."""
        d = np.asarray(depth, dtype=float)[vs, us]
        return self.position + (self.rays(us, vs) * d[:, None]) @ self.rotation.T

    def pixel(self, xyz: np.ndarray) -> tuple[float, float]:
        """Normalised image coordinates (x right, y down, 0..1) of a world point in front of the camera."""
        local = (np.asarray(xyz, dtype=float) - self.position) @ self.rotation
        depth = -local[2]
        u = self.width / 2 + self.focal * local[0] / depth
        v = self.height / 2 - self.focal * local[1] / depth
        return float(u / self.width), float(v / self.height)

    def project(self, points: np.ndarray) -> np.ndarray | None:
        """Pixel coordinates (N x 2: column, row, from the top left corner) of world points (N x 3);
        None if any lies behind the camera (or on its plane)."""
        local = (np.asarray(points, dtype=float) - self.position) @ self.rotation
        depth = -local[:, 2]
        if not np.all(depth > 1e-6):
            return None
        return np.stack([self.width / 2 + self.focal * local[:, 0] / depth,
                         self.height / 2 - self.focal * local[:, 1] / depth], axis=-1)
