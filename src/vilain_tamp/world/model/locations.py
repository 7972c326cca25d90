"""Fixtures and locations in the MuJoCo model: the table, trays, boards, plates, bowls, holders.

A location is two bodies: its own body is the support surface (what an item placed there may
touch), its `wall_name` body the walls or rim around it, which nothing may touch.
"""

from __future__ import annotations

import math

import mujoco

from vilain_tamp.world.model.geoms import add_geom, darker, lighter, rgba_list
from vilain_tamp.world.model.names import wall_name
from vilain_tamp.world.pose import from_xyz_yaw, quat_from_matrix, rot_y
from vilain_tamp.world.scene.types import (
    BOWL_FLOOR,
    BOWL_FLOOR_FRACTION,
    BOWL_WALL,
    TRAY_FLOOR,
    TRAY_WALL,
    Fixture,
    Location,
)

HOLDER_SLOT = 0.006  # width of a knife holder's slot (along x, centred)
HOLDER_FLOOR = 0.012  # the slot's bottom above the table


def add_fixture(spec: mujoco.MjSpec, fixture: Fixture) -> None:
    """A static obstacle: the table as a top slab on four legs, or a plain box."""
    x, y, z = fixture.pose.xyz
    body = spec.worldbody.add_body(name=fixture.name, pos=[x, y, z], quat=list(quat_from_matrix(from_xyz_yaw((0, 0, 0), fixture.pose.yaw)[:3, :3])))
    sx, sy, sz = fixture.size
    if fixture.kind == "table":
        top = 0.04
        add_geom(body, type=mujoco.mjtGeom.mjGEOM_BOX, pos=[0, 0, sz / 2 - top / 2], size=[sx / 2, sy / 2, top / 2], rgba=rgba_list(fixture.rgba))
        leg = 0.05
        legs_rgba = darker(fixture.rgba, 0.35)
        for lx in (-1, 1):
            for ly in (-1, 1):
                add_geom(
                    body,
                    type=mujoco.mjtGeom.mjGEOM_BOX,
                    pos=[lx * (sx / 2 - leg), ly * (sy / 2 - leg), -top / 2],
                    size=[leg / 2, leg / 2, (sz - top) / 2],
                    rgba=rgba_list(legs_rgba),
                )
    else:
        add_geom(body, type=mujoco.mjtGeom.mjGEOM_BOX, size=[sx / 2, sy / 2, sz / 2], rgba=rgba_list(fixture.rgba))


def add_location(spec: mujoco.MjSpec, loc: Location) -> None:
    """The support surface in the location's body, walls and rims in a child body (`wall_name`)."""
    cx, cy = loc.centre
    body = spec.worldbody.add_body(name=loc.name, pos=[cx, cy, loc.base_z])
    walls = body.add_body(name=wall_name(loc.name)) if loc.kind in ("tray", "bowl", "holder") else body
    sx, sy, h = loc.size
    rgba = rgba_list(loc.rgba)
    box = mujoco.mjtGeom.mjGEOM_BOX
    if loc.kind == "tray":
        floor = TRAY_FLOOR
        add_geom(body, type=box, pos=[0, 0, floor / 2], size=[sx / 2, sy / 2, floor / 2], rgba=rgba)
        wall = TRAY_WALL
        rim = rgba_list(darker(loc.rgba, 0.25))
        for sign in (-1, 1):
            add_geom(walls, type=box, pos=[sign * (sx / 2 - wall / 2), 0, h / 2], size=[wall / 2, sy / 2, h / 2], rgba=rim)
            add_geom(walls, type=box, pos=[0, sign * (sy / 2 - wall / 2), h / 2], size=[sx / 2 - wall, wall / 2, h / 2], rgba=rim)
    elif loc.kind == "bowl":
        radius = sx / 2
        floor_r = radius * BOWL_FLOOR_FRACTION
        add_geom(body, type=mujoco.mjtGeom.mjGEOM_CYLINDER, pos=[0, 0, BOWL_FLOOR / 2], size=[floor_r, BOWL_FLOOR / 2, 0], rgba=rgba)
        # the wall: a ring of slanted boxes, widening towards the rim
        n = 16
        wall = BOWL_WALL
        slant = math.atan2(radius - floor_r, h)
        mid_r = (radius + floor_r) / 2
        seg_len = 2 * math.pi * radius / n * 1.08
        half_height = math.hypot(h, radius - floor_r) / 2
        inside = rgba_list(darker(loc.rgba, 0.06))
        for k in range(n):
            ang = 2 * math.pi * k / n
            R = from_xyz_yaw((0, 0, 0), ang) @ rot_y(slant)
            add_geom(
                walls,
                type=box,
                pos=[mid_r * math.cos(ang), mid_r * math.sin(ang), h / 2],
                quat=list(quat_from_matrix(R[:3, :3])),
                size=[wall / 2, seg_len / 2, half_height],
                rgba=inside,
            )
    elif loc.kind == "plate":
        radius = sx / 2
        add_geom(body, type=mujoco.mjtGeom.mjGEOM_CYLINDER, pos=[0, 0, h / 2], size=[radius, h / 2, 0], rgba=rgba)
        # a faint ring so a plate reads as a plate from above
        add_geom(
            body,
            visual=True,
            type=mujoco.mjtGeom.mjGEOM_CYLINDER,
            pos=[0, 0, h + 0.0004],
            size=[radius * 0.72, 0.0004, 0],
            rgba=rgba_list(darker(loc.rgba, 0.07)),
        )
    elif loc.kind == "holder":
        # a block with a slot along y through its middle, open at the top and at both ends: a
        # blade standing in the slot touches nothing and lifts straight out
        floor = HOLDER_FLOOR
        add_geom(body, type=box, pos=[0, 0, floor / 2], size=[sx / 2, sy / 2, floor / 2], rgba=rgba)
        wall = (sx - HOLDER_SLOT) / 2
        for sign in (-1, 1):
            add_geom(walls, type=box, pos=[sign * (HOLDER_SLOT / 2 + wall / 2), 0, h / 2], size=[wall / 2, sy / 2, h / 2], rgba=rgba)
    else:  # board, region: a slab
        add_geom(body, type=box, pos=[0, 0, h / 2], size=[sx / 2, sy / 2, h / 2], rgba=rgba)
        if loc.kind == "board":
            add_geom(
                body,
                visual=True,
                type=box,
                pos=[0, 0, h + 0.0003],
                size=[sx / 2 - 0.015, sy / 2 - 0.015, 0.0003],
                rgba=rgba_list(lighter(loc.rgba, 0.12)),
            )
