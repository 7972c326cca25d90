"""Where things appear in the observation image, from the scene alone (no MuJoCo, no rendering).

The front camera (CAMERA_NAME) stands at CAMERA_EYE in front of the table and looks at
CAMERA_TARGET. What a person calls "the plate on the right" is right in that image, so the
words "left" and "right" are read from here: a point's horizontal image coordinate is its
offset along the camera's right axis divided by its depth along the view direction (a pinhole,
as perception/camera_geometry.py renders it; tests check the two agree). Plain math, so the
interpreter may use it without knowing MuJoCo.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Mapping, Sequence

__all__ = ["CAMERA_NAME", "CAMERA_EYE", "CAMERA_TARGET", "CAMERA_FOVY", "ImagePlace", "image_place", "image_places"]

CAMERA_NAME = "front"
# In front of the table (the +x side), above it, looking at the workspace centre: both arms
# appear side by side (a_bot on the left, b_bot on the right) like a photo of the kitchen.
CAMERA_EYE = (1.30, 0.0, 1.60)
CAMERA_TARGET = (-0.02, 0.0, 0.93)
CAMERA_FOVY = 45.0
#: the table top, where locations' centres are taken to be when a height is not given
TABLE_Z = 0.77


def _sub(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def _dot(a: Sequence[float], b: Sequence[float]) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def _unit(a: Sequence[float]) -> tuple[float, float, float]:
    norm = math.sqrt(_dot(a, a))
    return (a[0] / norm, a[1] / norm, a[2] / norm)


def _cross(a: Sequence[float], b: Sequence[float]) -> tuple[float, float, float]:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


_FORWARD = _unit(_sub(CAMERA_TARGET, CAMERA_EYE))
_RIGHT = _unit(_cross(_FORWARD, (0.0, 0.0, 1.0)))
_UP = _cross(_RIGHT, _FORWARD)


@dataclass(frozen=True)
class ImagePlace:
    """Where a point appears: `x` from the left edge (0) to the right edge (1) of a 16:9 image,
    `y` from the top (0) to the bottom (1), and its `depth` from the camera (m)."""

    x: float
    y: float
    depth: float


def image_place(xyz: Sequence[float], aspect: float = 16 / 9) -> ImagePlace:
    """The image place of a world point in front of the camera (`aspect`: width over height)."""
    offset = _sub(xyz, CAMERA_EYE)
    depth = _dot(offset, _FORWARD)
    if depth <= 1e-9:
        raise ValueError(f"the point {tuple(xyz)} is behind the camera")
    half_height = math.tan(math.radians(CAMERA_FOVY) / 2)
    u = _dot(offset, _RIGHT) / depth / half_height  # -aspect .. aspect across the image
    v = _dot(offset, _UP) / depth / half_height  # -1 .. 1 from bottom to top
    return ImagePlace(0.5 + u / (2 * aspect), 0.5 - v / 2, depth)


def image_places(centres: Mapping[str, Sequence[float]], z: float = TABLE_Z) -> dict[str, ImagePlace]:
    """The image places of named table points (name -> (x, y) or (x, y, z); z defaults to the table top)."""
    return {name: image_place((c[0], c[1], c[2] if len(c) > 2 else z)) for name, c in centres.items()}
