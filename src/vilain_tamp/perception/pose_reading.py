"""Poses read through the scene camera during execution: depth + segmentation -> position and yaw of each object.

The fixed front camera (world/camera.py) renders the *simulated* world: RGB, metric depth and
per-pixel labels. For every movable object seen, its pixels are lifted to 3-D points with the
camera's intrinsics and pose (perception/camera_geometry.py), and the object's known shape (the
collision geoms of its body, as a signed distance function) is fitted to them over (x, y, z, yaw)
by robust Gauss-Newton. Each estimate carries its error against the simulator's true pose, so
perception error is measured, never assumed away; the executor acts on the estimate, never on the
truth. The physics model and the simulation are met through the protocols of perception/senses.py.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Mapping, Sequence

import mujoco
import numpy as np

from vilain_tamp.perception.camera_geometry import CameraGeometry
from vilain_tamp.perception.senses import PhysicsScene, Sensors
from vilain_tamp.world.camera import Camera
from vilain_tamp.world.model.scenery import CAMERA_NAME
from vilain_tamp.world.pose import from_xyz_yaw, yaw_of

__all__ = ["PoseEstimate", "PoseReading", "PoseEstimator", "PhysicsCamera", "yaw_period", "OBSERVE_SIZE"]

OBSERVE_SIZE = (640, 360)
MIN_PIXELS = 30
MAX_POINTS = 700
_HUBER = 0.004  # m


def _wrap(angle: float, period: float) -> float:
    return (angle + period / 2) % period - period / 2


@dataclass
class PoseEstimate:
    """One object as the camera sees it, and (for the record) how far that is from the truth."""

    name: str
    pixels: int
    xyz: tuple[float, float, float]
    yaw: float
    residual_m: float  # rms distance of the points from the fitted shape
    error_m: float  # |estimated - true| position
    error_yaw: float | None  # |yaw error| modulo the shape's symmetry; None if yaw is unobservable

    def pose(self) -> np.ndarray:
        return from_xyz_yaw(self.xyz, self.yaw)

    def to_dict(self) -> dict:
        return {"name": self.name, "pixels": self.pixels, "xyz": [round(v, 5) for v in self.xyz],
                "yaw": round(self.yaw, 4), "residual_m": round(self.residual_m, 5), "error_m": round(self.error_m, 5),
                "error_yaw": None if self.error_yaw is None else round(self.error_yaw, 4)}


@dataclass
class PoseReading:
    """One look through the camera: when, why, what it cost, the poses it estimated, what it did not see."""

    label: str
    sim_time: float
    wall_s: float  # wall-clock seconds the look took (a timing: not fixed by the seed)
    estimates: dict[str, PoseEstimate] = field(default_factory=dict)
    unseen: list[str] = field(default_factory=list)

    def to_dict(self) -> dict:
        return {"label": self.label, "sim_time": round(self.sim_time, 4), "wall_s": round(self.wall_s, 4),
                "estimates": [e.to_dict() for e in self.estimates.values()], "unseen": list(self.unseen)}


class _DataWriter:
    """Lets the camera render a simulator's MjData instead of a WorldState."""

    def __init__(self, model: mujoco.MjModel) -> None:
        self.m = model

    def write(self, source: mujoco.MjData, data: mujoco.MjData) -> mujoco.MjData:
        data.qpos[:] = source.qpos
        mujoco.mj_kinematics(self.m, data)
        return data


class PhysicsCamera(Camera):
    """The front camera of the physics model, rendering the simulation's current MjData.

    `shadows` is the shadow-map size (0: none) and `samples` the multisampling of this renderer:
    depth and labels need neither, and without them a frame costs a third (CPU rendering)."""

    def __init__(self, physics: PhysicsScene, size: Sequence[int] = OBSERVE_SIZE, shadows: int = 0,
                 samples: int = 0) -> None:
        quality = physics.mj.vis.quality
        saved = (int(quality.shadowsize), int(quality.offsamples))
        quality.shadowsize, quality.offsamples = shadows, samples  # read when the GL context is made
        try:
            super().__init__(physics.kitchen, size, CAMERA_NAME)
        finally:
            quality.shadowsize, quality.offsamples = saved
        self._data_writer = _DataWriter(physics.mj)

    def _write(self, state: mujoco.MjData, data: mujoco.MjData) -> None:  # `render` is given the simulator's MjData
        self._data_writer.write(state, data)


def yaw_period(physics: PhysicsScene, name: str) -> float | None:
    """The yaw symmetry of an object's shape (None: yaw is unobservable, as for a ball)."""
    obj = physics.kitchen.objects[name]
    geoms = physics.object_geoms[name]
    sx, sy, _ = obj.size
    if obj.kind == "tool" and len(geoms) > 1:
        return 2 * math.pi
    if obj.shape == "sphere" or (obj.shape in ("cylinder", "capsule") and math.isclose(sx, sy)):
        return None
    if obj.shape in ("box", "ellipsoid") and math.isclose(sx, sy, rel_tol=0.05):
        return math.pi / 2
    return math.pi


class _Shape:
    """Union of an object's collision geoms as a signed distance function in the body frame."""

    def __init__(self, m: mujoco.MjModel, geoms: np.ndarray) -> None:
        self.parts = []
        for g in geoms:
            R = np.zeros(9)
            mujoco.mju_quat2Mat(R, m.geom_quat[g])
            self.parts.append((int(m.geom_type[g]), np.array(m.geom_size[g]), np.array(m.geom_pos[g]), R.reshape(3, 3)))

    def sdf(self, p: np.ndarray) -> np.ndarray:
        best = np.full(len(p), np.inf)
        for kind, size, pos, R in self.parts:
            q = (p - pos) @ R
            best = np.minimum(best, _geom_sdf(kind, size, q))
        return best


def _geom_sdf(kind: int, size: np.ndarray, q: np.ndarray) -> np.ndarray:
    G = mujoco.mjtGeom
    if kind == G.mjGEOM_SPHERE:
        return np.linalg.norm(q, axis=1) - size[0]
    if kind == G.mjGEOM_BOX:
        d = np.abs(q) - size[:3]
        return np.linalg.norm(np.maximum(d, 0.0), axis=1) + np.minimum(np.max(d, axis=1), 0.0)
    if kind == G.mjGEOM_CAPSULE:
        z = np.clip(q[:, 2], -size[1], size[1])
        return np.linalg.norm(q - np.column_stack([np.zeros_like(z), np.zeros_like(z), z]), axis=1) - size[0]
    if kind == G.mjGEOM_CYLINDER:
        d = np.column_stack([np.hypot(q[:, 0], q[:, 1]) - size[0], np.abs(q[:, 2]) - size[1]])
        return np.linalg.norm(np.maximum(d, 0.0), axis=1) + np.minimum(np.max(d, axis=1), 0.0)
    if kind == G.mjGEOM_ELLIPSOID:
        s = size[:3]
        return (np.linalg.norm(q / s, axis=1) - 1.0) * float(np.min(s))
    raise ValueError(f"no distance function for geom type {kind}")


class PoseEstimator:
    """Camera + pose fitting for one physics model (reuse it: the renderer costs ~0.1 s to make)."""

    def __init__(self, physics: PhysicsScene, size: Sequence[int] = OBSERVE_SIZE) -> None:
        self.physics = physics
        self.camera = PhysicsCamera(physics, size)
        geometry = CameraGeometry.of(physics.kitchen, (self.camera.width, self.camera.height))
        self._cam_pos = geometry.position
        self._cam_rot = geometry.rotation
        vs, us = np.mgrid[0:geometry.height, 0:geometry.width]
        self._rays = geometry.rays(us, vs)
        m = physics.mj
        self._shapes = {name: _Shape(m, geoms) for name, geoms in physics.object_geoms.items()}
        self._label = {name: physics.kitchen.labels.index(name) for name in physics.kitchen.objects}

    def observe(self, sim: Sensors, label: str, beliefs: Mapping[str, np.ndarray],
                names: Sequence[str] | None = None, depth_noise: float = 0.0,
                rng: np.random.Generator | None = None) -> PoseReading:
        """Render the simulation and estimate every present object in `names` (default: all present).

        `beliefs` are the poses the executor expects (the fit starts there when the points agree);
        `depth_noise` (m) is the standard deviation of Gaussian noise on each depth pixel, drawn from `rng`."""
        began = time.perf_counter()
        frame = self.camera.render(sim.d)
        depth = frame.depth.astype(np.float64)
        if depth_noise > 0:
            depth = depth + (rng or np.random.default_rng(0)).normal(0.0, depth_noise, depth.shape)
        points_all = self._cam_pos + (self._rays * depth[..., None]) @ self._cam_rot.T
        record = PoseReading(label, sim.time, 0.0)
        wanted = sorted(sim.present()) if names is None else [n for n in names if n in sim.present()]
        for name in wanted:
            mask = frame.segmentation == self._label[name]
            count = int(mask.sum())
            if count < MIN_PIXELS:
                record.unseen.append(name)
                continue
            points = points_all[mask]
            if len(points) > MAX_POINTS:
                points = points[np.linspace(0, len(points) - 1, MAX_POINTS).astype(int)]
            guess = beliefs.get(name)
            xyz, yaw, rms = self._fit(name, points, guess)
            truth = sim.object_pose(name)
            period = yaw_period(self.physics, name)
            error_yaw = None if period is None else abs(_wrap(yaw - yaw_of(truth), period))
            x, y, z = (float(v) for v in xyz)
            record.estimates[name] = PoseEstimate(name, count, (x, y, z), float(yaw), rms,
                                                  float(np.linalg.norm(xyz - truth[:3, 3])), error_yaw)
        record.wall_s = time.perf_counter() - began
        return record

    def _fit(self, name: str, points: np.ndarray, guess: np.ndarray | None) -> tuple[np.ndarray, float, float]:
        shape = self._shapes[name]
        centroid = points.mean(axis=0)
        away = centroid[:2] - self._cam_pos[:2]
        away /= max(np.linalg.norm(away), 1e-9)
        size = self.physics.kitchen.objects[name].size
        pushed = np.array([*(centroid[:2] + away * 0.25 * min(size[0], size[1])), centroid[2]])
        starts = []
        if guess is not None and np.linalg.norm(guess[:3, 3] - centroid) < 0.05:
            starts.append((np.array(guess[:3, 3]), yaw_of(guess)))
        base_yaw = yaw_of(guess) if guess is not None else 0.0
        xy = points[:, :2] - points[:, :2].mean(axis=0)
        _, vecs = np.linalg.eigh(xy.T @ xy)
        pca = math.atan2(vecs[1, 1], vecs[0, 1]) - (0.0 if size[0] >= size[1] else math.pi / 2)
        for yaw in (base_yaw, base_yaw + math.pi / 2, pca):
            starts.append((pushed, yaw))
        fit_yaw = yaw_period(self.physics, name) is not None
        best: tuple[np.ndarray, float] | None = None
        for xyz0, yaw0 in starts:
            theta, cost = _gauss_newton(shape, points, np.array([*xyz0, yaw0]), fit_yaw)
            if best is None or cost < best[1]:
                best = (theta, cost)
        if best is None:  # never: `starts` holds at least the three pushed starts
            raise RuntimeError(f"no start to fit {name} from")
        theta, cost = best
        yaw = float(theta[3]) if fit_yaw else base_yaw  # a ball's yaw: whatever was believed
        return theta[:3], yaw, float(math.sqrt(cost))


def _residuals(shape: _Shape, points: np.ndarray, theta: np.ndarray) -> np.ndarray:
    c, s = math.cos(theta[3]), math.sin(theta[3])
    R = np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
    return shape.sdf((points - theta[:3]) @ R)


def _gauss_newton(shape: _Shape, points: np.ndarray, theta: np.ndarray, fit_yaw: bool,
                  iterations: int = 12) -> tuple[np.ndarray, float]:
    """Levenberg-Marquardt on Huber-weighted shape distances over (x, y, z[, yaw])."""
    n = 4 if fit_yaw else 3
    steps = np.array([1e-4, 1e-4, 1e-4, 1e-3])[:n]
    lam = 1e-3
    r = _residuals(shape, points, theta)
    for _ in range(iterations):
        w = np.where(np.abs(r) <= _HUBER, 1.0, _HUBER / np.maximum(np.abs(r), 1e-12))
        J = np.empty((len(points), n))
        for k in range(n):
            probe = theta.copy()
            probe[k] += steps[k]
            J[:, k] = (_residuals(shape, points, probe) - r) / steps[k]
        A = J.T @ (J * w[:, None]) + lam * np.eye(n)
        delta = -np.linalg.solve(A, J.T @ (w * r))
        candidate = theta.copy()
        candidate[:n] += delta
        r_new = _residuals(shape, points, candidate)
        if np.sum(w * r_new ** 2) < np.sum(w * r ** 2):
            theta, r, lam = candidate, r_new, lam * 0.3
            if np.max(np.abs(delta[:3])) < 1e-5:
                break
        else:
            lam *= 10.0
    return theta, float(np.mean(np.minimum(r ** 2, _HUBER ** 2)))
