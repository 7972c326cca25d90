"""The physical checks of one record: shapes that make sense, sizes the model can build, nothing floating.

They run while a scene is read (`reader.parse`), after each field has its type, and fail
with the JSON path of the record at fault, like the field checks. What relates records to each
other (nothing standing in anything) is `geometry`'s.
"""

from __future__ import annotations

import math
from typing import Mapping, Sequence

from vilain_tamp.world.scene.fields import MIN_EXTENT, FieldReader, join_path
from vilain_tamp.world.scene.types import BOWL_WALL, TRAY_FLOOR, TRAY_WALL, Fixture, Item, Location

REST_TOLERANCE = 0.015  # how far (m) a food's bottom may be from the surface it stands on
OVERLAP_TOLERANCE = 0.002  # how deep (m) two things may overlap before they count as interpenetrating
#: The fixed parts world/model/locations.py builds every table and holder with (the reader does not
#: import the model builders, which load MuJoCo; tests/world/test_scene_validation.py keeps them equal):
TABLE_TOP = 0.04  # a table's top slab: its legs are the height less this
HOLDER_SLOT = 0.006  # a holder's slot, between its two walls
HOLDER_FLOOR = 0.012  # the slot's floor above the holder's base
BOARD_INSET = 0.015  # a board's lighter top face is inset this much from each edge


def check_kind_size(reader: FieldReader, kind: str, size: tuple[float, float, float], path: str) -> None:
    """Sizes every part of the model of a location or fixture needs to exist: a geom of MuJoCo with a
    size of zero or less fails the compilation (a tray's walls, a holder's walls, a table's legs)."""
    sx, sy, h = size
    if kind in ("tray", "bowl") and h <= TRAY_FLOOR + 0.002:
        raise reader.fail(join_path(path, 2), f"expected a {kind} taller than its {TRAY_FLOOR} m floor, got {h}")
    if kind == "tray" and min(sx, sy) < 2 * TRAY_WALL + MIN_EXTENT:
        raise reader.fail(path, f"expected x and y extents of at least {2 * TRAY_WALL + MIN_EXTENT:g} m for a tray "
                                f"(its two {TRAY_WALL} m walls and room between them), got {list(size)}")
    if kind == "bowl" and sx < 2 * BOWL_WALL + MIN_EXTENT:
        raise reader.fail(path, f"expected a diameter of at least {2 * BOWL_WALL + MIN_EXTENT:g} m for a bowl "
                                f"(its {BOWL_WALL} m wall on both sides and room between), got {list(size)}")
    if kind == "board" and min(sx, sy) < 2 * BOARD_INSET + MIN_EXTENT:
        raise reader.fail(path, f"expected x and y extents of at least {2 * BOARD_INSET + MIN_EXTENT:g} m for a board "
                                f"(its top face is inset {BOARD_INSET} m from each edge), got {list(size)}")
    if kind == "holder" and sx < HOLDER_SLOT + 2 * MIN_EXTENT:
        raise reader.fail(path, f"expected an x extent of at least {HOLDER_SLOT + 2 * MIN_EXTENT:g} m for a holder "
                                f"(its {HOLDER_SLOT} m slot and two walls), got {list(size)}")
    if kind == "holder" and h < HOLDER_FLOOR + MIN_EXTENT:
        raise reader.fail(join_path(path, 2), f"expected a holder taller than its slot's {HOLDER_FLOOR} m floor "
                                              f"(at least {HOLDER_FLOOR + MIN_EXTENT:g} m), got {h}")
    if kind == "table" and h < TABLE_TOP + MIN_EXTENT:
        raise reader.fail(join_path(path, 2), f"expected a table taller than its {TABLE_TOP} m top "
                                              f"(at least {TABLE_TOP + MIN_EXTENT:g} m, for its legs), got {h}")


def check_shape(reader: FieldReader, shape: str, size: tuple[float, float, float], path: str) -> None:
    """Spheres need three equal extents, cylinders and capsules two (their diameter) and an axis."""
    if shape == "sphere" and not (math.isclose(size[0], size[1]) and math.isclose(size[1], size[2])):
        raise reader.fail(path, f"expected three equal extents (the diameter) for a sphere, got {list(size)}")
    if shape in ("cylinder", "capsule"):
        axis = axis_of(size)
        if axis is None:
            raise reader.fail(
                path, f"expected two equal extents (the diameter) and one along the axis for a {shape}, got {list(size)}"
            )
        if shape == "capsule":
            diameter = size[(axis + 1) % 3]
            if size[axis] < diameter - 1e-9:
                raise reader.fail(
                    path, f"expected the capsule's length ({size[axis]}) to be at least its diameter ({diameter})"
                )


def axis_of(size: Sequence[float]) -> int | None:
    """Axis index of a cylinder/capsule with these extents (None if no two extents are equal)."""
    x, y, z = size
    if math.isclose(x, y) and math.isclose(y, z):
        return 2
    if math.isclose(x, y):
        return 2
    if math.isclose(x, z):
        return 1
    if math.isclose(y, z):
        return 0
    return None


def location_box(loc: Location) -> tuple[float, float, float, float]:
    """The (xmin, ymin, xmax, ymax) rectangle a location covers (its bounding box when round)."""
    hx, hy = loc.size[0] / 2, loc.size[1] / 2
    return (loc.centre[0] - hx, loc.centre[1] - hy, loc.centre[0] + hx, loc.centre[1] + hy)


def footprints_overlap(a: Sequence[float], b: Sequence[float], tol: float = OVERLAP_TOLERANCE) -> bool:
    """True if two rectangles overlap by more than `tol` (touching edges do not count)."""
    return a[0] < b[2] - tol and b[0] < a[2] - tol and a[1] < b[3] - tol and b[1] < a[3] - tol


def check_support(
    r: FieldReader, item: Item, path: str, locations: Mapping[str, Location], fixtures: Mapping[str, Fixture]
) -> None:
    """Foods must stand on their support; every item must at least be over it."""
    x, y = item.pose.xyz[0], item.pose.xyz[1]
    bottom, _ = item.z_range()
    if item.on in locations:
        support = locations[item.on]
        surface = support.surface_z
        xmin, ymin, xmax, ymax = item.footprint()
        over = footprints_overlap((xmin, ymin, xmax, ymax), location_box(support), tol=0.0)
        inside = support.contains_xy(x, y)
    else:
        fixture = fixtures[item.on]
        surface = fixture.top_z
        over = inside = fixture.contains_xy(x, y)
    if item.kind == "food":
        if not inside:
            raise r.fail(join_path(path, "pose.xyz"), f"expected the centre inside {item.on!r}, got ({x:.3f}, {y:.3f})")
        if abs(bottom - surface) > REST_TOLERANCE:
            want = surface + (item.pose.xyz[2] - bottom)
            raise r.fail(
                join_path(path, "pose.xyz") + "[2]",
                f"expected the item to stand on {item.on!r} (surface z = {surface:.3f}, so centre z = {want:.4f}), "
                f"got centre z = {item.pose.xyz[2]:.4f}",
            )
    elif not over:
        raise r.fail(join_path(path, "pose.xyz"), f"expected the item over {item.on!r}, got ({x:.3f}, {y:.3f})")
    elif bottom < surface - 0.2 or bottom > surface + 0.2:
        raise r.fail(join_path(path, "pose.xyz") + "[2]", f"expected the item within 0.2 m of {item.on!r}'s surface z = {surface:.3f}")
