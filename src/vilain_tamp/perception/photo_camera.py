"""The camera an import fitted to a problem's photo, as the problem keeps it (`observation_camera`).

`dataset import` fits this kitchen's pinhole camera model (perception/camera_geometry.py) to the fixed
objects' boxes in the authors' photo (curation/importer/sizes.py) and places the foods by it. The
problem keeps that camera, where it stands and looks and its focal length, with where the fit put
the locations it could place (`places`, in the fitted camera's world; the plates' and bowls'
fitted diameters beside them), so that boxes a model later draws on the same photo can be placed
in this kitchen the same way (perception/photo_poses.py). Plain data, read strictly.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

__all__ = ["PhotoCamera"]


@dataclass(frozen=True)
class PhotoCamera:
    """A fitted photo camera: the photo's size, the camera's position and rotation (camera axes in the
    world, as CameraGeometry has them), its focal length in pixels, and the locations it placed."""

    photo: tuple[int, int]
    position: tuple[float, ...]  # x, y, z
    rotation: tuple[tuple[float, ...], ...]  # 3 rows of 3
    focal_px: float
    places: dict[str, tuple[float, ...]]  # name -> x, y
    diameters: dict[str, float]

    def to_record(self) -> dict[str, Any]:
        return {"photo": list(self.photo), "position": [round(v, 6) for v in self.position],
                "rotation": [[round(v, 6) for v in row] for row in self.rotation], "focal_px": round(self.focal_px, 3),
                "places": {k: [round(v[0], 5), round(v[1], 5)] for k, v in self.places.items()},
                "diameters_m": {k: round(v, 5) for k, v in self.diameters.items()}}

    @staticmethod
    def from_record(data: object) -> "PhotoCamera":
        """The camera a problem kept; ValueError saying what is malformed."""
        if not isinstance(data, dict) or not {"photo", "position", "rotation", "focal_px", "places"} <= set(data):
            raise ValueError("expected an object with photo, position, rotation, focal_px and places")
        photo, rotation = data["photo"], data["rotation"]
        if not isinstance(photo, list) or len(photo) != 2 or not all(isinstance(v, int) and v > 0 for v in photo):
            raise ValueError(f"photo must be [width, height] in pixels, got {photo!r}")
        if not isinstance(rotation, list) or len(rotation) != 3:
            raise ValueError("rotation must be three rows of three numbers")
        places, diameters = data["places"], data.get("diameters_m", {})
        if not isinstance(places, dict) or not isinstance(diameters, dict):
            raise ValueError("places must map names to [x, y] and diameters_m names to metres")
        focal = _number(data["focal_px"])
        if focal <= 0:
            raise ValueError("focal_px must be positive")
        return PhotoCamera((photo[0], photo[1]), _numbers(data["position"], 3),
                           tuple(_numbers(row, 3) for row in rotation), focal,
                           {str(k): _numbers(v, 2) for k, v in places.items()},
                           {str(k): _number(v) for k, v in diameters.items()})

    def ground_point(self, u: float, v: float, z: float) -> tuple[float, float] | None:
        """Where the ray through the photo's point (u, v), normalised (x right, y down), meets the
        plane at height z in the fitted camera's world; None when it does not (it looks away)."""
        width, height = self.photo
        local = ((u - 0.5) * width / self.focal_px, -(v - 0.5) * height / self.focal_px, -1.0)
        ray = [sum(self.rotation[i][j] * local[j] for j in range(3)) for i in range(3)]
        if ray[2] >= -1e-9:
            return None
        t = (z - self.position[2]) / ray[2]
        if t <= 0:
            return None
        return self.position[0] + t * ray[0], self.position[1] + t * ray[1]


def _number(value: object) -> float:
    if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value):
        raise ValueError(f"expected a number, got {value!r}")
    return float(value)


def _numbers(value: object, count: int) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) != count:
        raise ValueError(f"expected {count} numbers, got {value!r}")
    return tuple(_number(v) for v in value)
