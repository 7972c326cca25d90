"""MuJoCo geoms from the scene's shape vocabulary, and the colour helpers the builders share.

Every builder adds its geometry through `add_geom`, so what collides and what is decoration
(group VISUAL_GROUP, no contacts, no mass) is decided in one place.
"""

from __future__ import annotations

import math
from typing import Any, Sequence

import mujoco

from vilain_tamp.world.pose import quat_from_matrix, rot_x, rot_y

COLLIDE = 1  # contype/conaffinity bit of every collision geom
VISUAL_GROUP = 2  # geom group of decoration that never collides


def rgba_list(values: Sequence[float]) -> list[float]:
    """Colour components as the plain floats MjSpec wants."""
    return [float(v) for v in values]


def add_geom(body: mujoco.MjsBody, *, visual: bool = False, **kwargs: Any) -> mujoco.MjsGeom:
    """A geom that collides, or with `visual` a massless decoration that never does."""
    geom = body.add_geom(**kwargs)
    if visual:
        geom.contype = 0
        geom.conaffinity = 0
        geom.group = VISUAL_GROUP
        geom.mass = 0.0
        geom.density = 0.0
    else:
        geom.contype = COLLIDE
        geom.conaffinity = COLLIDE
    return geom


def shape_geom(
    body: mujoco.MjsBody,
    shape: str,
    size: Sequence[float],
    rgba: Sequence[float],
    offset: Sequence[float] = (0.0, 0.0, 0.0),
) -> mujoco.MjsGeom:
    """A MuJoCo geom for a scene shape given by its full bounding-box extents."""
    sx, sy, sz = (float(v) for v in size)
    quat = [1.0, 0.0, 0.0, 0.0]
    kwargs: dict = {"pos": list(offset), "rgba": rgba_list(rgba)}
    if shape == "box":
        kwargs.update(type=mujoco.mjtGeom.mjGEOM_BOX, size=[sx / 2, sy / 2, sz / 2])
    elif shape == "sphere":
        kwargs.update(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[sx / 2, 0, 0])
    elif shape == "ellipsoid":
        kwargs.update(type=mujoco.mjtGeom.mjGEOM_ELLIPSOID, size=[sx / 2, sy / 2, sz / 2])
    elif shape in ("cylinder", "capsule"):
        axis = shape_axis(size)
        length = (sx, sy, sz)[axis]
        radius = (sx, sy, sz)[(axis + 1) % 3] / 2
        if axis == 0:
            quat = list(quat_from_matrix(rot_y(math.pi / 2)[:3, :3]))
        elif axis == 1:
            quat = list(quat_from_matrix(rot_x(-math.pi / 2)[:3, :3]))
        if shape == "cylinder":
            kwargs.update(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius, length / 2, 0])
        else:
            kwargs.update(type=mujoco.mjtGeom.mjGEOM_CAPSULE, size=[radius, max(length / 2 - radius, 1e-5), 0])
        kwargs["quat"] = quat
    else:  # pragma: no cover - the scene parser only lets the five shapes through
        raise ValueError(f"unknown shape {shape!r}")
    return add_geom(body, **kwargs)


def shape_axis(size: Sequence[float]) -> int:
    """Axis of a cylinder or capsule: the extent that differs from the other two (z when all agree)."""
    x, y, z = size
    if math.isclose(x, y):
        return 2
    if math.isclose(x, z):
        return 1
    return 0


def lighter(rgba: Sequence[float], amount: float) -> tuple[float, float, float, float]:
    """The colour moved `amount` (0..1) towards white, opaque."""
    r, g, b = (v + (1 - v) * amount for v in rgba[:3])
    return (r, g, b, 1.0)


def darker(rgba: Sequence[float], amount: float) -> tuple[float, float, float, float]:
    """The colour moved `amount` (0..1) towards black, opaque."""
    r, g, b = (v * (1 - amount) for v in rgba[:3])
    return (r, g, b, 1.0)
