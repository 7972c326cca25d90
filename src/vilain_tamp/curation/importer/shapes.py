"""Shapes for the size estimate (sizes.py): points on the kitchen's solids, and their boxes.

A fixed location is its box; a plate or bowl its rims (a bowl wider at the top than at its foot);
a food its catalogue shape scaled by a factor, lying at a place and yaw on a surface. Their image
boxes are the boxes of the projected points: exact for a box's corners, within a pixel for the
round shapes at the authors' resolution (400 points on a sphere, 72 on a rim).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vilain_tamp.benchmark.catalogue import FOODS, LOCATION_SIZES
from vilain_tamp.perception.camera_geometry import CameraGeometry
from vilain_tamp.world.scene.types import BOWL_FLOOR_FRACTION


@dataclass(frozen=True)
class Box:
    """A normalised image box (x to the right, y down, both in [0, 1])."""

    xmin: float
    ymin: float
    xmax: float
    ymax: float

    def __str__(self) -> str:
        return "[" + ", ".join(f"{v:.3f}" for v in (self.xmin, self.ymin, self.xmax, self.ymax)) + "]"

TABLE_Z = 0.77


def box_of(camera: CameraGeometry, points: np.ndarray) -> np.ndarray | None:
    """The pixel box (x0, y0, x1, y1) of points, or None if any lies behind the camera."""
    pixels = camera.project(points)
    if pixels is None:
        return None
    return np.array([pixels[:, 0].min(), pixels[:, 1].min(), pixels[:, 0].max(), pixels[:, 1].max()])


_CIRCLE = np.linspace(0.0, 2 * math.pi, 72, endpoint=False)


def _fibonacci(n: int) -> np.ndarray:
    i = np.arange(n) + 0.5
    z = 1 - 2 * i / n
    r = np.sqrt(1 - z * z)
    a = math.pi * (3 - math.sqrt(5)) * i
    return np.stack([r * np.cos(a), r * np.sin(a), z], axis=-1)


_SPHERE = _fibonacci(400)


def solid_points(size: tuple[float, float, float], xy: tuple[float, float], base_z: float) -> np.ndarray:
    """The corners of an axis-aligned box standing at `xy` on `base_z`."""
    sx, sy, sz = size
    return np.array([[xy[0] + a * sx / 2, xy[1] + b * sy / 2, base_z + c * sz]
                     for a in (-1, 1) for b in (-1, 1) for c in (0, 1)])


def disc_points(kind: str, diameter: float, xy: tuple[float, float]) -> np.ndarray:
    """The rims of a plate (a flat disc) or a bowl (wider at the top than at its foot)."""
    height = LOCATION_SIZES[kind][2]
    bottom = diameter * (BOWL_FLOOR_FRACTION if kind == "bowl" else 1.0)
    rings = [(bottom / 2, TABLE_Z), (diameter / 2, TABLE_Z + height)]
    return np.concatenate([np.stack([xy[0] + r * np.cos(_CIRCLE), xy[1] + r * np.sin(_CIRCLE),
                                     np.full_like(_CIRCLE, z)], axis=-1) for r, z in rings])


def food_points(food: str, factor: float, xy: tuple[float, float], yaw: float, surface: float) -> np.ndarray:
    """Points on the surface of the catalogue food scaled by `factor`, lying at `xy`, `yaw` on `surface`."""
    shape, (sx, sy, sz) = FOODS[food]
    sx, sy, sz = sx * factor, sy * factor, sz * factor
    if shape == "capsule":
        radius = sy / 2
        stations = np.linspace(-(sx / 2 - radius), sx / 2 - radius, 9)
        local = np.concatenate([_SPHERE * radius + [s, 0.0, 0.0] for s in stations])
    else:  # sphere, ellipsoid: a scaled sphere
        local = _SPHERE * [sx / 2, sy / 2, sz / 2]
    c, s = math.cos(yaw), math.sin(yaw)
    x = xy[0] + c * local[:, 0] - s * local[:, 1]
    y = xy[1] + s * local[:, 0] + c * local[:, 1]
    return np.stack([x, y, surface + sz / 2 + local[:, 2]], axis=-1)
